"""The ``mesh-duality`` command.

With no sub-command it opens the GUI (on the built-in default mesh, or on ``MESH``);
sub-commands expose the core on the command line, each with ``--json`` for scripts.

Exit status: 0 success, 2 usage error (also a first argument that is neither a command nor
an existing file), 3 a mesh, file or parameter the core refused, or a file or directory
the system refused, or a missing or out-of-range dependency (app.dependencies; one line
on stderr starting ``error:``), 1 an unexpected internal error.
"""

from __future__ import annotations

import os
import signal
import sys
from typing import NoReturn


def _end_interrupted(signum: int, frame: object) -> NoReturn:
    """Ctrl-C in a command: the temporary files of its writes in progress removed (their
    targets untouched), ``error: interrupted``, exit status 130, at once.

    Raised as KeyboardInterrupt instead, the interrupt could land inside an import, a
    compiled kernel's dispatch or a worker pool and end in a SystemError blamed on the
    input file, a crash, or a hang; nothing a command does needs undoing but its temporary
    files. (The handler runs between two Python steps of the main thread: a compiled pass
    in progress, under a second at 10⁶ faces, finishes first.)"""
    files = sys.modules.get("mesh_duality.core.io.files")  # (not imported: no file being written)
    if files is not None:
        files.remove_pending_writes()
    os.write(2, b"error: interrupted\n")
    os._exit(130)


if __name__ == "__main__" or os.path.basename(sys.argv[0]) == "mesh-duality":
    # the command itself (not an import of this module): before the imports below, which
    # take a good part of a second without compiled bytecode (console_main gives the GUI
    # Python's own handler back)
    signal.signal(signal.SIGINT, _end_interrupted)
    from . import blas_threads

    blas_threads.one_thread(sys.argv)  # before numpy loads OpenBLAS (app.blas_threads)

import argparse  # noqa: E402
import difflib  # noqa: E402
import warnings  # noqa: E402
from collections.abc import Sequence  # noqa: E402

from ..core.errors import MeshError  # noqa: E402
from . import __version__, dependencies, huge_pages, malloc, warmup  # noqa: E402
from ._compat import numba_startup  # noqa: E402
from .commands import NAMES, load, load_all  # noqa: E402

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_USAGE = 2
EXIT_REFUSED = 3
USUAL_EXIT_COMMANDS = frozenset({"gui"})
"""Commands that end through the interpreter's usual teardown (see :func:`console_main`)."""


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
    parser.set_defaults(command_parsers=dict(sub.choices))
    return parser


def routed(argv: Sequence[str]) -> list[str] | None:
    """``argv`` with its command made explicit: none, or a bare mesh path, opens the GUI
    (``mesh-duality MESH`` = ``mesh-duality gui MESH``); None for a first argument that is
    neither a command nor an existing file."""
    args_list = list(argv)
    if not args_list:
        return ["gui"]
    if not args_list[0].startswith("-") and args_list[0] not in NAMES:
        if not os.path.exists(args_list[0]):
            return None
        return ["gui", *args_list]
    return args_list


def main(argv: Sequence[str] | None = None) -> int:
    if not dependencies.check():  # a missing or out-of-range library: one line each
        return EXIT_REFUSED
    huge_pages.avoid_compaction_stalls()  # before the first large array (app.huge_pages)
    numba_startup.install()  # when numba is first imported (app._compat.numba_startup)
    given = list(sys.argv[1:] if argv is None else argv)
    args_list = routed(given)
    if args_list is None:
        print(f"error: {not_a_command(given[0], list(NAMES))}", file=sys.stderr)
        return EXIT_USAGE
    parser = build_parser(args_list[0] if args_list[0] in NAMES else None)
    args, extra = parser.parse_known_args(args_list)
    if extra:  # the command's own usage line, not the top-level one
        command = args.command_parsers.get(args.command, parser)
        command.error(f"unrecognized arguments: {' '.join(extra)}")
    if args.command in malloc.COMMANDS:  # freed arrays leave the process (app.malloc)
        malloc.return_freed_memory()
    try:
        if args.command != "gui":  # (the window compiles its kernels as it needs them)
            warmup.ensure_kernels()  # once per installation: numba's compiles, announced
        with warnings.catch_warnings():
            warnings.showwarning = _warning_line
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


def console_main() -> NoReturn:
    """The ``mesh-duality`` console script: :func:`main`, then the process ends at once.

    A command has written its files (atomically, closed) and its output when :func:`main`
    returns; the interpreter's teardown would then free every module and array one by one
    (0.1–0.17 s after a 10⁶-face job, more than some whole commands take), which the
    system does anyway when the process ends. So the output streams are flushed and the
    process exits with :func:`os._exit`. The GUI, whose Qt objects save their settings
    as they are destroyed, exits the usual way.
    """
    args_list = routed(sys.argv[1:])
    if args_list is not None and args_list[0] not in USUAL_EXIT_COMMANDS:
        signal.signal(signal.SIGINT, _end_interrupted)
    else:  # the GUI: Python's own Ctrl-C (its event loop and Qt objects end as usual)
        signal.signal(signal.SIGINT, signal.default_int_handler)
    code = main()
    if args_list is None or args_list[0] in USUAL_EXIT_COMMANDS:
        sys.exit(code)
    try:
        sys.stdout.flush()
    except BrokenPipeError:  # e.g. `mesh-duality info --json m.ply | head`
        code = code or EXIT_INTERNAL
    try:
        sys.stderr.flush()
    except OSError:
        pass
    os._exit(code)


def _warning_line(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning as the commands print theirs: ``warning: <message>``, one line (Python's
    own format names the source line that warned, for a developer)."""
    print(f"warning: {one_line(str(message))}", file=sys.stderr)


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
    console_main()
