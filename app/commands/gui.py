"""``mesh-duality [gui] [MESH]``: open the desktop window (the default without a command)."""

from __future__ import annotations

import argparse
import sys

from ..gui.display import display_problem

NAME = "gui"

HEADLESS_HINT = (
    "render the paper's figures off-screen instead: 'scripts/run.sh figures --out figures/' "
    "(or see 'scripts/run.sh --help')"
)
"""scripts/run.sh, not mesh-duality: after ``scripts/run.sh`` the command lives in .venv/bin,
which is not on PATH."""


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        NAME,
        help="open the GUI (the default when no command is given)",
        description="Open the mesh-duality window on MESH, or on the built-in default mesh.",
    )
    p.add_argument("mesh", metavar="MESH", nargs="?", help="mesh file to open")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    problem = display_problem()
    if problem is not None:
        print(f"mesh-duality: {problem}, so the GUI cannot open; {HEADLESS_HINT}")
        return 0
    from ..gui.application import run_application

    return run_application(args.mesh)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(run(argparse.Namespace(mesh=None)))
