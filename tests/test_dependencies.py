"""The start-up check of the installed dependencies (app.dependencies): one line naming the
package, the version found and the range needed, exit status 3, before any command runs;
and a library's own error inside a reader is not blamed on the user's file."""

from __future__ import annotations

import importlib.metadata
import io
import os
import time
from pathlib import Path

import numpy as np
import pytest

from mesh_duality.app import cli, dependencies
from mesh_duality.app.dependencies import installed_problems, problems, version_key
from mesh_duality.core import mesh as mesh_module
from mesh_duality.core.errors import DependencyError, MeshError, ShapeError
from mesh_duality.core.mesh import points_array
from tests.cli_process import headless_env, run_cli

ASSETS = Path(__file__).resolve().parent.parent / "assets"
REQUIRES = [
    "numpy>=1.26",
    "tinyobjloader==2.0.0rc13",
    "numba>=0.60,<0.69",
    'pytest==9.2.0; extra == "test"',
    'open3d; extra == "bench"',
]
GOOD = {"numpy": "1.26.0", "tinyobjloader": "2.0.0rc13", "numba": "0.68.1"}


def found(**changes: str | None):
    versions = {**GOOD, **changes}
    return lambda name: versions.get(name)


def test_all_in_range_is_no_problem():
    assert problems(REQUIRES, found()) == []


def test_too_old_names_package_found_and_needed():
    assert problems(REQUIRES, found(numpy="1.25.2")) == [
        "numpy 1.25.2 is installed; mesh-duality needs numpy>=1.26 (pip install 'numpy>=1.26')"
    ]


def test_too_new_names_the_whole_range():
    assert problems(REQUIRES, found(numba="0.69.0")) == [
        "numba 0.69.0 is installed; mesh-duality needs numba>=0.60,<0.69 "
        "(pip install 'numba>=0.60,<0.69')"
    ]


def test_missing_and_exact_pin():
    assert problems(REQUIRES, found(numpy=None, tinyobjloader="2.0.0rc12")) == [
        "numpy is not installed; mesh-duality needs numpy>=1.26 (pip install 'numpy>=1.26')",
        "tinyobjloader 2.0.0rc12 is installed; mesh-duality needs tinyobjloader==2.0.0rc13 "
        "(pip install 'tinyobjloader==2.0.0rc13')",
    ]


def test_extras_and_unreadable_versions_are_not_held_against_the_user():
    # the test and bench extras are absent here; a local build's odd version passes
    assert problems(REQUIRES, found(numpy="1.26-weird-build")) == []


@pytest.mark.parametrize(
    ("lower", "higher"),
    [
        ("1.25.2", "1.26"),
        ("0.68.1", "0.69"),
        ("2.0.0rc13", "2.0.0"),
        ("2.0.0rc12", "2.0.0rc13"),
        ("1.0.dev1", "1.0a1"),
        ("1.0a1", "1.0b1"),
        ("1.0", "1.0.post1"),
        ("9.4.0", "9.4.1"),
        ("6.6", "6.10"),
    ],
)
def test_version_order(lower, higher):
    assert version_key(lower) < version_key(higher)


def test_trailing_zeros_do_not_count():
    assert version_key("1.26") == version_key("1.26.0") == version_key("1.26.0.0")


def fake_site(root: Path, versions: dict[str, str], requires: list[str]) -> Path:
    """A folder of ``*.dist-info`` folders (mesh-duality's METADATA lists ``requires``)."""
    for name, version in versions.items():
        folder = root / f"{name.replace('-', '_')}-{version}.dist-info"
        folder.mkdir(parents=True)
        lines = [f"Name: {name}", f"Version: {version}"]
        if name == "mesh-duality":
            lines += [f"Requires-Dist: {line}" for line in requires]
        (folder / "METADATA").write_text("\n".join([*lines, "", "Long description."]) + "\n")
    return root


def test_versions_read_from_the_dist_info_folders(tmp_path):
    site = fake_site(
        tmp_path / "site",
        {"mesh-duality": "0.1.0", "numpy": "1.25.2", "tinyobjloader": "2.0.0rc13"},
        REQUIRES,
    )
    asked = []
    result = installed_problems([str(site)], fallback=lambda name: asked.append(name))
    assert result == [
        "numpy 1.25.2 is installed; mesh-duality needs numpy>=1.26 (pip install 'numpy>=1.26')",
        "numba is not installed; mesh-duality needs numba>=0.60,<0.69 "
        "(pip install 'numba>=0.60,<0.69')",
    ]
    assert asked == ["numba"]  # only what the folders do not show is asked of importlib


def test_first_on_the_path_wins(tmp_path):
    first = fake_site(tmp_path / "a", {"numpy": "1.25.2"}, [])
    second = fake_site(tmp_path / "b", {"mesh-duality": "0.1", "numpy": "2.1.0"}, ["numpy>=1.26"])
    assert installed_problems([str(first), str(second)], fallback=lambda name: None) == [
        "numpy 1.25.2 is installed; mesh-duality needs numpy>=1.26 (pip install 'numpy>=1.26')"
    ]


def test_this_installation_meets_its_requirements():
    assert installed_problems() == []


def test_agrees_with_importlib_metadata():
    """The folder names give the versions importlib.metadata reads from the files."""
    versions, _ = dependencies._dist_info_versions(__import__("sys").path)
    for line in importlib.metadata.requires("mesh-duality") or []:
        parsed = dependencies.parse_requirement(line)
        if parsed is not None:
            name = dependencies.normalize(parsed[0])
            assert versions[name] == importlib.metadata.version(parsed[0]), name


def test_costs_under_5_ms():
    installed_problems()  # (the first listing of each folder may hit a cold disk)
    best = min(_timed(installed_problems) for _ in range(5))
    assert best < 5e-3, f"{best * 1e3:.2f} ms"


def _timed(function) -> float:
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


def test_main_refuses_before_the_command(monkeypatch, capsys):
    line = "numpy 1.25.2 is installed; mesh-duality needs numpy>=1.26 (pip install 'numpy>=1.26')"
    monkeypatch.setattr(dependencies, "installed_problems", lambda: [line])
    assert cli.main(["info", str(ASSETS / "cow.off")]) == cli.EXIT_REFUSED
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err == f"error: {line}\n"


def test_check_writes_one_line_each(monkeypatch):
    monkeypatch.setattr(dependencies, "installed_problems", lambda: ["a 1 is installed", "b"])
    stream = io.StringIO()
    assert dependencies.check(stream) is False
    assert stream.getvalue() == "error: a 1 is installed\nerror: b\n"


@pytest.mark.slow
def test_command_with_an_old_numpy_on_the_path(tmp_path):
    """A real process: a ``numpy-1.25.2.dist-info`` first on the path (as an older numpy
    installed in front of the venv's) and ``mesh-duality info`` says so, naming no file."""
    site = fake_site(tmp_path / "site", {"numpy": "1.25.2"}, [])
    env = headless_env()
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(site), env.get("PYTHONPATH")]))
    result = run_cli("info", str(ASSETS / "cow.off"), env=env)
    assert result.returncode == 3, result.stderr
    assert result.stdout == ""
    assert result.stderr == (
        "error: numpy 1.25.2 is installed; mesh-duality needs numpy>=1.26 "
        "(pip install 'numpy>=1.26')\n"
    )


# ============== a library incompatibility is not blamed on the user's file (core.mesh)


def test_bad_points_are_the_files_fault():
    with pytest.raises(ShapeError, match="points cannot be read as numbers"):
        points_array([["a", "b", "c"]])


def test_numpys_own_error_is_not_the_files_fault(monkeypatch):
    """numpy refusing the call itself (numpy 1.x and numpy 2's ``copy=None`` once) is a
    DependencyError naming numpy, not ``points cannot be read as numbers``."""

    def incompatible(points, copy):
        raise ValueError("NoneType copy mode not allowed.")

    monkeypatch.setattr(mesh_module, "_float64", incompatible)
    with pytest.raises(DependencyError, match=f"numpy {np.__version__} cannot convert"):
        points_array([[0.0, 1.0, 2.0]])
    assert not issubclass(DependencyError, MeshError)


def test_command_names_no_file_for_an_incompatible_numpy(monkeypatch, capsys):
    def incompatible(points, copy):
        raise ValueError("NoneType copy mode not allowed.")

    monkeypatch.setattr(mesh_module, "_float64", incompatible)
    assert cli.main(["info", str(ASSETS / "cow.off")]) == cli.EXIT_INTERNAL
    err = capsys.readouterr().err
    assert "cow.off" not in err and "cannot be read as numbers" not in err
    assert err.startswith(
        f"error: internal error (DependencyError: numpy {np.__version__} cannot convert plain "
        "numbers to float64: NoneType copy mode not allowed.)"
    )


@pytest.mark.parametrize("copy", [True, False])
def test_points_array_on_this_numpy(copy):
    source = np.arange(9.0).reshape(3, 3)
    array = points_array(source, copy)
    assert array.dtype == np.float64 and np.array_equal(array, source)
    assert (array is not source) if copy else (array is source)
