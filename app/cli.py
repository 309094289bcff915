"""The ``mesh-duality`` command.

With no sub-command it opens the GUI (on the built-in default mesh, or on ``MESH``);
sub-commands expose the core on the command line, each with ``--json`` for scripts.

Exit status: 0 success, 2 usage error (also a first argument that is neither a command nor
an existing file), 3 a mesh, file or parameter the core refused, or a file or directory
the system refused (one line on stderr starting ``error:``), 1 an unexpected internal
error.
"""

from __future__ import annotations

import argparse
import difflib
import os
import sys
from collections.abc import Sequence

from app import __version__
from app.commands import NAMES, load, load_all
from core.errors import MeshError

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_USAGE = 2
EXIT_REFUSED = 3


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The parser of every command, or of command ``only`` alone (imports only its module)."""
    parser = argparse.ArgumentParser(
        prog="mesh-duality",
        description=(
            "Triangle mesh duality (Patané): dual meshes, reconstruction from the dual, "
            "noise propagation and dual Laplacian smoothing. Without a command, opens the GUI."
        ),
    )
    parser.add_argument("--version", action="version", version=f"mesh-duality {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in load_all() if only is None else (load(only),):
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args_list = list(sys.argv[1:] if argv is None else argv)
    commands = list(NAMES)
    # `mesh-duality MESH` opens MESH in the GUI: route a bare path to the gui command.
    if args_list and not args_list[0].startswith("-") and args_list[0] not in commands:
        if not os.path.exists(args_list[0]):
            print(f"error: {not_a_command(args_list[0], commands)}", file=sys.stderr)
            return EXIT_USAGE
        args_list = ["gui", *args_list]
    if not args_list:
        args_list = ["gui"]
    parser = build_parser(args_list[0] if args_list[0] in commands else None)
    args = parser.parse_args(args_list)
    try:
        return int(args.run(args) or EXIT_OK)
    except MeshError as exc:
        print(f"error: {one_line(str(exc))}", file=sys.stderr)
        return EXIT_REFUSED
    except BrokenPipeError:  # e.g. `mesh-duality info --json m.ply | head`
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_INTERNAL
    except OSError as exc:  # a file or directory the system refused: name it, not a traceback
        print(f"error: {os_error_line(exc)}", file=sys.stderr)
        return EXIT_REFUSED
    except KeyboardInterrupt:
        print("error: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # the last guard: never a traceback for users
        if os.environ.get("MESH_DUALITY_DEBUG"):
            raise
        print(
            f"error: internal error ({type(exc).__name__}: {one_line(str(exc))}); "
            "set MESH_DUALITY_DEBUG=1 for the traceback",
            file=sys.stderr,
        )
        return EXIT_INTERNAL


def one_line(text: str) -> str:
    return " ".join(text.split())


def os_error_line(exc: OSError) -> str:
    """``<path>: <reason>`` (``exc.filename`` and ``exc.strerror``), e.g.
    ``out/fig4: Permission denied``; the plain message when the error names no file."""
    reason = exc.strerror or one_line(str(exc)) or type(exc).__name__
    name = exc.filename
    if name is None:
        return reason
    shown = os.fsdecode(name) if isinstance(name, str | bytes | os.PathLike) else str(name)
    return f"{shown}: {reason}"


def not_a_command(word: str, commands: Sequence[str]) -> str:
    """The one line for a first argument that is neither a command nor an existing file."""
    hint = difflib.get_close_matches(word, commands, n=1)
    did_you_mean = f" (did you mean {hint[0]!r}?)" if hint else ""
    return f"{word!r} is neither a command nor a mesh file{did_you_mean}"


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
