"""What a new user runs into: every mistake gets one ``error:`` line and the right exit.

Exit status (app/cli.py): 2 usage, 3 a refused mesh, file, parameter or a file the system
refused, 0 success (with ``warning:`` lines where the result is suspicious).
"""

from __future__ import annotations

import errno
import json
import math
import os
import stat
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from mesh_duality.app.cli import main
from mesh_duality.core import generators as g
from mesh_duality.core import io as core_io
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.errors import ParameterError
from mesh_duality.core.io import atomic_write, read_mesh, write_mesh
from mesh_duality.core.reconstruction.methods import odd_odd_edges, reconstruct
from tests.cli_process import run_cli

ROOT = Path(__file__).resolve().parent.parent
COW = ROOT / "assets" / "cow.off"


def run(capsys, *argv: str) -> tuple[int, str, list[str]]:
    """Exit code, stdout and the stderr lines of ``mesh-duality ARGV`` in this process."""
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err.splitlines()


def one_error(lines: list[str]) -> str:
    assert len(lines) == 1, lines
    assert lines[0].startswith("error: ") and "Traceback" not in lines[0]
    assert "internal error" not in lines[0]
    return lines[0]


@pytest.fixture(scope="module")
def sphere_file(tmp_path_factory) -> Path:
    """A small irregular sphere with odd–odd edges (seeds for eq. 4)."""
    mesh = g.jitter(g.random_edge_flips(g.icosphere(2), 0.1, 1), 0.1)
    assert odd_odd_edges(mesh.topology).shape[0] > 0
    path = tmp_path_factory.mktemp("in") / "sphere.npz"
    write_mesh(path, mesh)
    return path


@pytest.fixture
def read_only_dir(tmp_path) -> Path:
    """A directory this process cannot write into (skipped where permissions do not bind,
    e.g. as root)."""
    directory = tmp_path / "ro"
    directory.mkdir()
    directory.chmod(stat.S_IRUSR | stat.S_IXUSR)
    try:
        probe = directory / "probe"
        try:
            probe.write_text("x")
        except PermissionError:
            yield directory
            return
        probe.unlink()
        pytest.skip("permissions do not stop this process from writing (root?)")
    finally:
        directory.chmod(stat.S_IRWXU)


def no_temporaries(directory: Path) -> bool:
    return not [p for p in directory.rglob("*") if ".tmp" in p.name]


# ================================================================ 1. generator size limit
@pytest.mark.parametrize(
    ("argv", "faces"),
    [
        (["icosphere:11"], 20 * 4**11),
        (["icosphere:10", "--subdivide", "1"], 20 * 4**11),
        (["octasphere:13"], 8 * 4**13),
        (["torus:100000x1000"], 2 * 100000 * 1000),
        (["grid:20000x20000"], 2 * 20000 * 20000),
        ([str(COW), "--subdivide", "9"], 5804 * 4**9),
    ],
)
def test_generate_refuses_more_faces_than_the_limit_naming_both(capsys, tmp_path, argv, faces):
    out = tmp_path / "out.ply"
    tracemalloc.start()
    try:
        code, stdout, err = run(capsys, "generate", *argv, "-o", str(out))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert code == 3 and stdout == ""
    line = one_error(err)
    assert f"{faces:,} faces" in line and "limit of 50,000,000" in line
    assert not out.exists()
    assert peak < 64 * 2**20, f"peak {peak / 2**20:.0f} MiB: allocated before refusing"


def test_icosphere_99_is_refused_at_once_with_its_order_of_magnitude(capsys, tmp_path):
    out = tmp_path / "out.ply"
    started = time.perf_counter()
    code, _, err = run(capsys, "generate", "icosphere:99", "-o", str(out))
    # a hang guard, wide for a busy machine (building 10^61 faces would never end)
    assert code == 3 and time.perf_counter() - started < 30
    exponent = round(math.log10(20) + 99 * math.log10(4))  # 20·4^99 ≈ 10^61
    assert f"10^{exponent} faces" in one_error(err) and not out.exists()
    code, _, err = run(capsys, "claims", "icosphere:99")  # the same spec parser
    assert code == 3 and "limit of 50,000,000" in one_error(err)


@pytest.mark.parametrize(
    ("make", "faces", "largest", "smallest_refused"),
    [
        pytest.param(g.icosphere, lambda n: 20 * 4**n, 3, 4, id="icosphere(n)"),
        pytest.param(g.subdivided_octahedron, lambda n: 8 * 4**n, 3, 4, id="octahedron(n)"),
        pytest.param(lambda n: g.uv_torus(32, n), lambda n: 2 * 32 * n, 20, 21, id="torus(32,n)"),
        pytest.param(lambda n: g.grid(n, 20), lambda n: 2 * n * 20, 32, 33, id="grid(n,20)"),
        pytest.param(
            lambda n: g.subdivide(g.icosahedron(), n), lambda n: 20 * 4**n, 3, 4, id="subdivide"
        ),
        pytest.param(
            lambda n: g.split_faces(g.icosphere(n)), lambda n: 3 * 20 * 4**n, 2, 3, id="split"
        ),
    ],
)
def test_the_limit_applies_to_the_face_count_the_parameters_give(
    monkeypatch, make, faces, largest, smallest_refused
):
    """With a limit of 1,280 faces, the largest size within it is made (with the face count
    the construction gives) and the next one is refused, naming its face count."""
    monkeypatch.setattr(g, "MAX_FACES", 1280)
    assert faces(largest) <= 1280 < faces(smallest_refused)
    assert make(largest).n_faces == faces(largest)
    refused = faces(smallest_refused)
    with pytest.raises(ParameterError, match=f"{refused:,} faces, more than the limit of 1,280"):
        make(smallest_refused)


# ================================================================ 2. internal errors
@pytest.mark.parametrize("epsilon", ["0", "-1", "-0.0", "nan", "inf"])
def test_noise_refuses_an_epsilon_that_is_not_positive_before_any_output(
    capsys, sphere_file, epsilon
):
    code, stdout, err = run(capsys, "noise", str(sphere_file), f"--epsilon={epsilon}")
    assert code == 3 and stdout == ""
    assert "--epsilon must be a finite number > 0" in one_error(err)


@pytest.mark.parametrize("sigma", ["0", "-1e-3", "nan"])
def test_noise_refuses_a_sigma_that_is_not_positive(capsys, sphere_file, sigma):
    code, stdout, err = run(
        capsys, "noise", str(sphere_file), "--target", "all", f"--sigma={sigma}"
    )
    assert code == 3 and stdout == ""
    assert "--sigma must be a finite number > 0" in one_error(err)


def test_noise_csv_that_cannot_be_written_is_one_line_before_any_output(
    capsys, tmp_path, sphere_file
):
    a_file = tmp_path / "a_file"
    a_file.write_text("keep")
    cases = {
        tmp_path / "missing" / "x.csv": "No such file or directory",
        tmp_path: "Is a directory",
        a_file / "x.csv": "Not a directory",
    }
    for target, reason in cases.items():
        code, stdout, err = run(capsys, "noise", str(sphere_file), "--csv", str(target))
        assert code == 3 and stdout == ""
        assert one_error(err).startswith(f"error: {target}: cannot write: {reason}")
    assert a_file.read_text("utf-8") == "keep" and no_temporaries(tmp_path)


def test_noise_csv_into_a_read_only_directory(capsys, read_only_dir, sphere_file):
    target = read_only_dir / "x.csv"
    code, _, err = run(capsys, "noise", str(sphere_file), "--csv", str(target))
    assert code == 3
    assert one_error(err) == f"error: {target}: cannot write: Permission denied"
    assert list(read_only_dir.iterdir()) == []


def test_noise_csv_refused_by_the_file_system_names_the_csv(
    capsys, tmp_path, sphere_file, monkeypatch
):
    """A read-only file system (simulated: mkstemp refuses) is named on the CSV path."""

    def refuse(*args, dir=None, **kwargs):
        raise OSError(errno.EROFS, "Read-only file system", os.path.join(dir, ".x.csv.abc.tmp"))

    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    target = tmp_path / "x.csv"
    code, _, err = run(capsys, "noise", str(sphere_file), "--csv", str(target))
    assert code == 3
    assert one_error(err) == f"error: {target}: cannot write: Read-only file system"


def test_figures_out_an_existing_file_is_refused_and_left_alone(capsys, tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("# keep me\n")
    code, stdout, err = run(capsys, "figures", "--only", "fig4", "--out", str(readme))
    assert code == 3 and stdout == ""
    assert one_error(err) == f"error: {readme}: the output directory is an existing file"
    code, _, err = run(capsys, "figures", "--only", "fig4", "--out", str(readme / "sub"))
    assert code == 3 and "cannot create the output directory" in one_error(err)
    assert readme.read_text("utf-8") == "# keep me\n" and sorted(tmp_path.iterdir()) == [readme]


@pytest.mark.parametrize(
    ("size", "scale", "pixels"),
    [
        ("8192x8192", "8", "65536x65536"),
        ("2800x2800", "6.5", "18200x18200"),
        ("4000x100", "2.5", "10000x250"),
    ],
)
def test_figures_refuse_a_panel_larger_than_8192_pixels_after_scale(
    capsys, tmp_path, size, scale, pixels
):
    out = tmp_path / "figs"
    code, _, err = run(capsys, "figures", "--only", "fig2", "--out", str(out), "--size", size,
                       "--scale", scale)  # fmt: skip
    assert code == 3 and not out.exists()
    assert one_error(err) == (
        f"error: a {size} panel at scale {scale} is {pixels} pixels; at most 8192 on a side "
        "(a smaller --size or --scale)"
    )


def test_figures_out_a_read_only_directory(capsys, read_only_dir):
    for out in (read_only_dir, read_only_dir / "figs"):
        code, _, err = run(capsys, "figures", "--only", "fig4", "--out", str(out))
        assert code == 3 and "Permission denied" in one_error(err)
    assert list(read_only_dir.iterdir()) == []


def test_any_os_error_is_one_line_naming_the_file_with_exit_3(capsys, monkeypatch):
    """The generic guard of app/cli.py: an OSError a command did not expect."""
    from mesh_duality.app.commands import info

    def refused(_args):
        raise PermissionError(errno.EPERM, "Operation not permitted", "/some/where/fig4")

    monkeypatch.setattr(info, "run", refused)
    code, _, err = run(capsys, "info", str(COW))
    assert code == 3 and err == ["error: /some/where/fig4: Operation not permitted"]


# ================================================================ 3. write errors name the target
WRITERS = {
    "smooth": ["smooth", str(COW), "-k", "1"],
    "reconstruct": ["reconstruct", str(COW)],
    "repair": ["repair", str(COW)],
    "generate": ["generate", "icosphere:1"],
}


@pytest.mark.parametrize("command", sorted(WRITERS))
def test_write_errors_name_the_target_and_the_reason_only(capsys, tmp_path, command):
    a_file = tmp_path / "a_file"
    a_file.write_text("keep")
    (tmp_path / "dir.ply").mkdir()
    cases = {
        tmp_path / "missing" / "x.ply": "No such file or directory",
        tmp_path / "dir.ply": "Is a directory",
        a_file / "x.ply": "Not a directory",
    }
    for target, reason in cases.items():
        code, _, err = run(capsys, *WRITERS[command], "-o", str(target))
        lines = [line for line in err if not line.startswith(("note:", "warning:"))]
        assert code == 3
        assert one_error(lines) == f"error: {target}: cannot write: {reason}"
    assert no_temporaries(tmp_path) and a_file.read_text("utf-8") == "keep"


@pytest.mark.parametrize("command", sorted(WRITERS))
def test_a_refused_rename_names_the_target_not_the_temporary(
    capsys, tmp_path, monkeypatch, command
):
    real_replace = core_io.os.replace

    def read_only(src, dst):
        # only the command's output is refused: ``os`` is one module, and numba renames
        # its cache files with it when a kernel compiles during the run
        if Path(dst).parent != tmp_path:
            return real_replace(src, dst)
        raise OSError(errno.EROFS, "Read-only file system", src)

    monkeypatch.setattr(core_io.os, "replace", read_only)
    target = tmp_path / "x.ply"
    code, _, err = run(capsys, *WRITERS[command], "-o", str(target))
    lines = [line for line in err if not line.startswith(("note:", "warning:"))]
    assert code == 3
    assert one_error(lines) == f"error: {target}: cannot write: Read-only file system"
    assert list(tmp_path.iterdir()) == []


def test_write_into_a_read_only_directory(capsys, read_only_dir):
    target = read_only_dir / "x.ply"
    code, _, err = run(capsys, "generate", "icosphere:1", "-o", str(target))
    assert code == 3
    assert one_error(err) == f"error: {target}: cannot write: Permission denied"


def test_atomic_write_raises_the_same_os_error_naming_the_target(tmp_path):
    target = tmp_path / "out.txt"

    def no_space(tmp: Path) -> None:
        tmp.write_text("half")
        raise OSError(errno.ENOSPC, "No space left on device", str(tmp))

    with pytest.raises(OSError) as info:
        atomic_write(target, no_space)
    assert info.value.errno == errno.ENOSPC and info.value.filename == str(target)
    with pytest.raises(FileNotFoundError) as info:
        atomic_write(tmp_path / "no" / "out.txt", lambda tmp: tmp.write_text("x"))
    assert info.value.filename == str(tmp_path / "no" / "out.txt")
    with pytest.raises(IsADirectoryError) as info:
        atomic_write(tmp_path, lambda tmp: tmp.write_text("x"))
    assert info.value.filename == str(tmp_path)
    assert list(tmp_path.iterdir()) == [] and list(tmp_path.parent.glob(".*.tmp*")) == []


# ================================================================ 4. VTK outputs
@pytest.mark.parametrize(
    "argv",
    [
        ["smooth", "assets/cow.off", "-k", "2"],
        ["generate", "icosphere:3"],
        ["reconstruct", "assets/cow.off"],
        ["repair", "assets/cow.off"],
    ],
    ids=["smooth", "generate", "reconstruct", "repair"],
)
@pytest.mark.slow
@pytest.mark.parametrize("suffix", [".vtp", ".vtk"])
def test_every_mesh_writer_writes_vtk_formats_in_a_fresh_process(
    capsys, monkeypatch, tmp_path, argv, suffix
):
    out = tmp_path / f"x{suffix}"
    result = run_cli(*argv, "-o", str(out))
    assert result.returncode == 0, result.stderr
    assert "error" not in result.stderr
    # the same command writing lossless .npz in this process is the expectation
    monkeypatch.chdir(ROOT)
    assert main([*argv, "-o", str(tmp_path / "x.npz")]) == 0
    capsys.readouterr()
    import mesh_duality.app.meshio_vtk  # noqa: F401  (to read it back here)

    written, expected = read_mesh(out), read_mesh(tmp_path / "x.npz")
    np.testing.assert_array_equal(written.faces, expected.faces)
    np.testing.assert_allclose(written.points, expected.points, rtol=0, atol=1e-12)


# ================================================================ 5. seed edges counted once
def test_a_given_seed_edge_is_not_counted_twice(capsys):
    mesh = read_mesh(COW)
    automatic = odd_odd_edges(mesh.topology)  # every internal odd–odd edge, once
    assert [0, 106] in automatic.tolist()
    counts = {}
    for extra in ([], ["--seed-edge", "0", "106"], ["--seed-edge", "106", "0"]):
        code, out, _ = run(capsys, "reconstruct", str(COW), "--json", *extra)
        report = json.loads(out)
        assert code == 0 and report["reconstructed"]
        counts[tuple(extra)] = report["n_seeds"]
    assert set(counts.values()) == {automatic.shape[0]}, counts
    result = reconstruct(dual_mesh(mesh), "stable", seed_edge=(106, 0))
    assert result.seed_edges[0].tolist() == [106, 0]
    unordered = {tuple(sorted(e)) for e in result.seed_edges.tolist()}
    assert len(unordered) == result.seed_edges.shape[0] == automatic.shape[0]


# ================================================================ 6. noise labels
def test_target_all_is_described_with_sigma(capsys, sphere_file):
    code, out, err = run(capsys, "noise", str(sphere_file), "--target", "all", "--sigma", "1e-3")
    assert code == 0 and err == []
    lines = out.splitlines()
    assert lines[0].startswith("target            all") and "σ = 0.001" in lines[0]
    assert "e =" not in out and " e)" not in out and "linear in σ" in out
    code, js, _ = run(
        capsys, "noise", str(sphere_file), "--target", "all", "--sigma", "1e-3", "--json"
    )
    report = json.loads(js)
    assert report["sigma"] == 1e-3
    (dv_line,) = [line for line in lines if line.startswith("max d_v")]
    assert dv_line.endswith(f"({report['max_d_v'] / 1e-3:.3g} σ)")


def test_an_ignored_dual_vertex_is_not_described(capsys, sphere_file):
    code, out, err = run(capsys, "noise", str(sphere_file), "--dual-vertex", "5")
    assert code == 0
    assert err == ["warning: --dual-vertex applies to --target dual-vertex only; ignored"]
    assert "b_5" not in out and "dual vertex" not in out
    assert out.splitlines()[0].startswith("target            seeds (e = 5e-06")
    code, plain, _ = run(capsys, "noise", str(sphere_file))
    assert plain == out  # the same experiment as without the option
    code, js, _ = run(capsys, "noise", str(sphere_file), "--dual-vertex", "5", "--json")
    assert json.loads(js)["dual_vertex"] is None
    code, out, err = run(
        capsys, "noise", str(sphere_file), "--target", "dual-vertex", "--dual-vertex", "5"
    )
    assert code == 0 and err == [] and "dual vertex       b_5 (" in out


def test_an_ignored_sigma_is_said_and_not_reported(capsys, sphere_file):
    code, out, err = run(capsys, "noise", str(sphere_file), "--sigma", "1", "--json")
    assert code == 0 and err == ["warning: --sigma applies to --target all only; ignored"]
    assert json.loads(out)["sigma"] is None


# ================================================================ 7. divergence
def test_a_diverging_smoothing_is_written_with_one_warning(capsys, tmp_path):
    out = tmp_path / "x.ply"
    code, stdout, err = run(capsys, "smooth", str(COW), "--lam", "5", "-o", str(out), "--json")
    assert code == 0 and out.is_file()
    report = json.loads(stdout)
    assert report["bbox_diagonal_ratio"] > 1e6  # it did blow up
    warnings = [line for line in err if line.startswith("warning:")]
    assert len(warnings) == 1 and warnings[0].startswith("warning: the iteration diverged")
    # the largest gain of (1 − λt)(1 − μt) on [0, 2] is at t = 2: |(1 − 10)(1 + 2·0.564)|
    gain = abs((1 - 2 * 5) * (1 - 2 * -0.564))
    assert f"up to {gain:.4g} at t = 2" in warnings[0] and "λ = 5, μ = -0.564" in warnings[0]
    assert np.abs(read_mesh(out).points).max() > 1e6  # the faithful result, written


@pytest.mark.parametrize(
    "options",
    [
        [],
        ["--preset", "taubin"],
        ["--method", "laplacian", "--lam", "0.9", "-k", "3"],
        ["--method", "laplacian", "--lam", "1.5", "-k", "3"],
        ["--method", "laplacian", "--lam", "3", "-k", "5"],
        ["--lam", "2", "-k", "3"],
    ],
)
def test_the_warning_comes_exactly_when_the_diagonal_grows_more_than_10_times(
    capsys, tmp_path, options
):
    code, stdout, err = run(
        capsys, "smooth", str(COW), *options, "-o", str(tmp_path / "x.npz"), "--json"
    )
    assert code == 0
    ratio = json.loads(stdout)["bbox_diagonal_ratio"]
    diverged = [line for line in err if "diverged" in line]
    assert len(diverged) == (1 if ratio > 10 else 0), (ratio, err)


def test_an_overflowing_smoothing_is_refused_with_one_line(capsys, tmp_path):
    out = tmp_path / "x.ply"
    code, stdout, err = run(capsys, "smooth", str(COW), "--lam", "500", "-k", "200", "-o", str(out))
    lines = [line for line in err if not line.startswith("note:")]
    assert code == 3 and stdout == "" and not out.exists()
    line = one_error(lines)
    assert "the iteration diverged" in line and "nothing written" in line


# ================================================================ 8. mistyped commands
@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (["bogus"], "error: 'bogus' is neither a command nor a mesh file"),
        (
            ["recontruct", "assets/cow.off"],
            "error: 'recontruct' is neither a command nor a mesh file "
            "(did you mean 'reconstruct'?)",
        ),
        (["smoth"], "error: 'smoth' is neither a command nor a mesh file (did you mean 'smooth'?)"),
        (["nope/missing.off"], "error: 'nope/missing.off' is neither a command nor a mesh file"),
    ],
)
def test_a_first_word_that_is_neither_command_nor_file_is_a_usage_error(capsys, argv, line):
    code, stdout, err = run(capsys, *argv)
    assert code == 2 and stdout == "" and err == [line]


def test_an_existing_mesh_file_still_opens_the_gui():
    result = run_cli("assets/cow.off")
    assert result.returncode == 0 and result.stderr == ""
    assert "no display" in result.stdout and "scripts/run.sh figures --out" in result.stdout


# ================================================================ 9. figures --json
def test_figures_json_summarises_the_manifest(capsys, tmp_path):
    out = tmp_path / "figs"
    code, stdout, _ = run(
        capsys, "figures", "--only", "table1", "--out", str(out), "--size", "160x120", "--json"
    )
    assert code == 0
    summary = json.loads(stdout)
    manifest = json.loads((out / "manifest.json").read_text("utf-8"))
    assert summary["schema_version"] == 1 and list(summary["figures"]) == ["table1"]
    assert summary["n_files"] == len(manifest["files"]) + 1  # + manifest.json
    listed = summary["figures"]["table1"]["files"]
    assert listed == manifest["figures"]["table1"]["files"] and listed
    assert all((out / name).is_file() for name in listed)
    assert Path(summary["manifest"]) == out / "manifest.json"


def test_an_output_in_a_missing_folder_is_refused_before_any_note_or_work(capsys, tmp_path):
    """One stderr line, before the parameter note the paper's λ, μ would print."""
    out = tmp_path / "missing" / "x.ply"
    code, _, err = run(capsys, "smooth", str(COW), "-o", str(out))
    assert code == 3
    assert one_error(err) == f"error: {out}: cannot write: No such file or directory"
    folder = tmp_path / "looks-like.ply"
    folder.mkdir()
    code, _, err = run(capsys, "smooth", str(COW), "-o", str(folder))
    assert code == 3 and one_error(err).endswith("cannot write: Is a directory")


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        ("grid:axb", "cannot make 'grid:axb': it is written "
                     "grid[:NxM[:regular|alternating|union-jack]], with whole numbers"),
        ("torus:24", "cannot make 'torus:24': it is written torus[:NxM], with whole numbers"),
        ("icosahedron:2", "cannot make 'icosahedron:2': it is written icosahedron"),
        ("cube", "cube: no such file, and no generator of that name (generators: icosahedron, "
                 "octahedron, icosphere[:LEVEL], octasphere[:LEVEL], torus[:NxM], "
                 "grid[:NxM[:regular|alternating|union-jack]])"),
    ],
)  # fmt: skip
def test_a_source_that_is_neither_a_file_nor_a_well_written_generator_says_how_to_write_one(
    capsys, tmp_path, source, expected
):
    out = tmp_path / "x.ply"
    code, _, err = run(capsys, "generate", source, "-o", str(out))
    assert code == 3 and not out.exists()
    assert one_error(err) == f"error: {expected}"
