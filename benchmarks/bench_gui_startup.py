"""From process start to the default cow on the screen, against MeshLab on the same file
and against the smallest Python + Qt + VTK viewer.

    python benchmarks/bench_gui_startup.py [--runs 5] [--shots DIR]

Starts a private Xvfb (1600×900×24, software OpenGL) and there, alternately (A B A B …),
the ``mesh-duality`` command's entry point (: the GUI on ``assets/cow.off``),
``meshlab assets/cow.off`` when MeshLab is installed (skipped with a line otherwise), and
``bare_qt_vtk_viewer.py`` on the file (one VTK view in a PySide6 window: what the stack
alone costs; OFF files only). All are timed by polling the screen the same way
(``bench_gui_screen.py``): **first window** (the first pixels that differ from the empty
screen) and **drawn** (the first grab equal to the settled picture, once the dual's
colours, or the grey mesh of MeshLab or the bare viewer, are on screen). Prints the
medians, their ratios and the CPU name. ``--off PATCHES`` (repeatable) adds the
``mesh-duality`` command run with ``MESH_DUALITY_NO_COMPAT=PATCHES`` (``1``: the plain
path, no patch of ``app._compat``; ``qtpy,pyvistaqt``: those off), interleaved with the others
(``docs/compat.md``); ``--only-app`` leaves MeshLab and the bare viewer out. ``--shots DIR``
keeps grabs at 0.5, 1.0, 2.0 s and the final picture of the first run of each, to check
that the early window is a real window with a progress line.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from _common import cpu_name  # noqa: E402
from bench_gui_screen import (  # noqa: E402
    Xvfb,
    bare_mesh_drawn,
    dual_drawn,
    interleaved,
    meshlab,
    meshlab_mesh_drawn,
    report,
)

ENTRY_POINT = "import sys; from mesh_duality.app.cli import main; sys.exit(main())"
"""What the ``mesh-duality`` console script runs."""
BARE_VIEWER = "bare_qt_vtk_viewer.py"
"""The smallest Python + Qt + VTK program showing the mesh: what the stack alone costs."""
FRESH_SETTINGS = ("env", f"XDG_CONFIG_HOME={tempfile.mkdtemp()}")
COMPAT_OFF = "MESH_DUALITY_NO_COMPAT"
"""Switches the patches of ``app._compat`` off: all (``1``) or those named."""
"""A first start: no window geometry or docks saved by an earlier session."""


def save_shots(name: str, run, folder: Path) -> None:
    from PIL import Image

    folder.mkdir(parents=True, exist_ok=True)
    for t, image in run.frames:
        Image.fromarray(image).save(folder / f"{name}-{t:.2f}s.png")
    if run.final is not None:
        Image.fromarray(run.final).save(folder / f"{name}-final.png")


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--mesh", default=str(ROOT / "assets" / "cow.off"))
    parser.add_argument("--shots", type=Path, default=None)
    parser.add_argument("--timeout", type=float, default=90.0)
    parser.add_argument(
        "--timeline", action="store_true", help="print every change of the screen of each run"
    )
    parser.add_argument("--off", action="append", default=[], metavar="PATCHES")
    parser.add_argument("--only-app", action="store_true")
    args = parser.parse_args(argv)
    command = [sys.executable, "-c", ENTRY_POINT, args.mesh]
    programs = {"mesh-duality": [*FRESH_SETTINGS, f"{COMPAT_OFF}=", *command]}
    for patches in args.off:
        programs[f"off: {patches}"] = [*FRESH_SETTINGS, f"{COMPAT_OFF}={patches}", *command]
    if args.only_app:
        pass
    elif args.mesh.endswith(".off"):  # the bare viewer reads OFF only
        programs["bare Qt+VTK"] = [sys.executable, str(ROOT / "benchmarks" / BARE_VIEWER)]
        programs["bare Qt+VTK"].append(args.mesh)
    lab = None if args.only_app else meshlab()
    if lab is None and not args.only_app:
        print("meshlab not installed (apt-get install meshlab): MeshLab comparison skipped")
    elif lab is not None:
        programs["MeshLab"] = [lab, args.mesh]
    print(f"CPU: {cpu_name()}; mesh {Path(args.mesh).name}; {args.runs} runs each, interleaved")
    env = {"PYTHONPATH": str(ROOT)}
    with Xvfb() as display:
        results = interleaved(
            programs,
            display,
            args.runs,
            env=env,
            timeout=args.timeout,
            keep=(0.5, 1.0, 2.0) if args.shots else (),
            ready={
                **{name: dual_drawn for name in programs if name.startswith(("mesh", "off"))},
                "MeshLab": meshlab_mesh_drawn,
                "bare Qt+VTK": bare_mesh_drawn,
            },
        )
    drawn = report(results, args.timeline)
    if args.shots:
        for name, runs in results.items():
            save_shots(name.replace(" ", "_"), runs[0], args.shots)
    if drawn.get("MeshLab") and drawn.get("mesh-duality"):
        print(f"drawn: mesh-duality / MeshLab = {drawn['mesh-duality'] / drawn['MeshLab']:.2f}×")
    if drawn.get("MeshLab") and drawn.get("bare Qt+VTK"):
        bare = drawn["bare Qt+VTK"]
        print(
            f"drawn: bare Qt+VTK / MeshLab = {bare / drawn['MeshLab']:.2f}× "
            f"(Python, Qt and VTK alone); mesh-duality / bare = {drawn['mesh-duality'] / bare:.2f}×"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
