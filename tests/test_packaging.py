"""The wheel works for someone without a checkout.

From a copy of the tracked files (nothing the working tree happens to hold), build the wheel
with the oldest setuptools that ``[build-system]`` allows, install it into a fresh virtual
environment (no system site-packages, no ``PYTHONPATH``), and from a folder outside the
checkout run ``mesh-duality figures --only fig4,table1``, the window on its default mesh
under X, and the README's library example on plain arrays. About two minutes, most of it
pip installing the dependencies into the fresh environment.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
import tomllib
import zipfile
from pathlib import Path

import pytest

from tests.test_readme_library import check_output, library_example

ROOT = Path(__file__).resolve().parent.parent

pytestmark = pytest.mark.slow

GUI_CHECK = """
import sys
from PySide6.QtWidgets import QApplication
from mesh_duality.app.gui.main_window import MainWindow
from mesh_duality.app.lessons.loader import resolve_mesh
app = QApplication(sys.argv[:1])
window = MainWindow()
window.show()
assert window.open_default(), window.last_error
source = resolve_mesh("cow.off")  # a lesson's mesh by asset name
print(window.document.mesh.n_faces, source.path.parent.name, source.path.parent.parent.name)
window.close()
"""


def build_floor() -> str:
    """``setuptools==X.*`` for the ``setuptools>=X`` that pyproject declares."""
    requires = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["build-system"][
        "requires"
    ]
    found = [re.fullmatch(r"setuptools>=([\d.]+)", r) for r in requires]
    floors = [m.group(1) for m in found if m]
    assert floors, f"no setuptools>=X floor in {requires}"
    return f"setuptools=={floors[0]}.*"


def clean_env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env.update(extra)
    return env


def run(command: list[str], cwd: Path, env: dict[str, str], timeout: float = 300):
    result = subprocess.run(
        command, cwd=cwd, env=env, capture_output=True, text=True, encoding="utf-8", timeout=timeout
    )
    assert result.returncode == 0, f"{command}: {result.returncode}\n{result.stderr[-3000:]}"
    return result


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(venv python, its bin/, a working folder outside the checkout, timings)."""
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("needs a git checkout to know the tracked files")
    base = tmp_path_factory.mktemp("packaging")
    times: dict[str, float] = {}
    start = time.perf_counter()
    tracked = subprocess.run(
        ["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True
    ).stdout.split(b"\0")
    source = base / "source"
    for name in filter(None, tracked):
        path = Path(os.fsdecode(name))
        if (ROOT / path).is_file():
            (source / path).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / path, source / path)
    constraints = base / "build-floor.txt"
    constraints.write_text(build_floor() + "\n")
    wheel_command = [sys.executable, "-m", "pip", "wheel", "--no-deps", "-v"]
    wheel_command += ["--build-constraint", str(constraints), "-w", str(base / "dist"), "."]
    built = run(wheel_command, source, clean_env())
    floor = build_floor().split("==")[1].rstrip(".*")
    assert re.search(rf"setuptools-{re.escape(floor)}[.\d]*", built.stdout + built.stderr), (
        "the wheel was not built with the declared floor"
    )
    times["build"] = time.perf_counter() - start
    start = time.perf_counter()
    venv = base / "venv"
    run([sys.executable, "-m", "venv", str(venv)], base, clean_env())
    python = venv / "bin" / "python"
    (wheel,) = (base / "dist").glob("mesh_duality-*.whl")
    run([str(python), "-m", "pip", "install", "-q", str(wheel)], base, clean_env(), 900)
    times["install"] = time.perf_counter() - start
    work = base / "elsewhere"
    work.mkdir()
    yield python, venv / "bin", work, wheel, times
    print(f"\npackaging: {', '.join(f'{k} {v:.0f} s' for k, v in times.items())}")


def test_the_wheel_holds_the_packages_and_assets_but_no_tests(installed):
    *_, wheel, _times = installed
    names = zipfile.ZipFile(wheel).namelist()
    app, core = "mesh_duality/app", "mesh_duality/core"
    assert f"{app}/_assets/cow.off" in names and f"{app}/_assets/README.md" in names
    assert f"{app}/resources/mesh-duality.svg" in names and f"{app}/lessons/paper.toml" in names
    assert f"{core}/py.typed" in names and f"{core}/__init__.pyi" in names
    assert f"{core}/coerce.py" in names
    # one namespace of our own: no top-level core/ or app/ that another project could share
    top = {n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")}
    assert top == {"mesh_duality"}, top


def test_installed_figures_run_from_another_folder(installed):
    _python, bin_dir, work, _wheel, times = installed
    start = time.perf_counter()
    out = work / "figures"
    run(
        [str(bin_dir / "mesh-duality"), "figures", "--only", "fig4,table1", "--out", str(out)],
        work,
        clean_env(),
    )
    times["figures"] = time.perf_counter() - start
    assert (out / "fig4.png").stat().st_size > 10_000
    table = (out / "table1" / "table1.md").read_text("utf-8")
    for count in ("664", "1359", "879"):  # the cow's cyan, blue, red dual faces
        assert count in table


def test_installed_window_opens_on_its_default_mesh(installed):
    python, bin_dir, work, _wheel, times = installed
    start = time.perf_counter()
    display = [] if os.environ.get("DISPLAY") else ["xvfb-run", "-a"]
    env = clean_env(QT_QPA_PLATFORM="xcb")
    checked = run([*display, str(python), "-c", GUI_CHECK], work, env, 120)
    assert checked.stdout.split() == ["5804", "_assets", "app"]  # the installed package's cow
    # the command itself stays up a few seconds without a word on stderr
    window = subprocess.Popen(
        [*display, str(bin_dir / "mesh-duality")],
        cwd=work,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        encoding="utf-8",
        start_new_session=True,  # xvfb-run and its children end together
    )
    try:
        time.sleep(6)
        assert window.poll() is None, window.communicate()
    finally:
        os.killpg(window.pid, signal.SIGTERM)
        _, stderr = window.communicate(timeout=30)
    assert "error" not in stderr.lower() and "Traceback" not in stderr, stderr
    times["window"] = time.perf_counter() - start


def test_installed_library_example_on_plain_arrays(installed):
    python, _bin, work, _wheel, _times = installed
    code = "from mesh_duality import core; print(core.__file__)"
    where = run([str(python), "-c", code], work, clean_env())
    assert "site-packages" in where.stdout  # the installed copy, not the checkout
    script = work / "example.py"
    script.write_text(library_example(), encoding="utf-8")
    result = run([str(python), "-W", "error", str(script)], work, clean_env())
    assert result.stderr == ""
    check_output(result.stdout.splitlines())
