"""What every format of :mod:`core.io` shares: atomic writes, header-size guards, error text.

* :func:`atomic_write` writes to a temporary file in the target's directory, fsyncs it and
  renames it over the target with :func:`os.replace` (the old file survives any failure).
* :func:`check_claims` refuses a header whose element counts need more bytes than the file
  has, before a reader allocates for them (a corrupt header claiming 10⁹ faces).
* :func:`write_error` is the one message for an OSError met while writing.
"""

from __future__ import annotations

import contextlib
import errno
import os
import stat
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import MeshFileError

__all__ = [
    "atomic_write",
    "check_claims",
    "remove_pending_writes",
    "require",
    "write_error",
    "write_index_rows",
    "write_point_rows",
]

PathLike = str | os.PathLike[str]


def write_error(path: PathLike, exc: OSError) -> MeshFileError:
    """``"<path>: cannot write: <reason>"`` for an OSError met while writing ``path``.

    The message names the target as given, never the temporary file next to it, and only
    the reason (``exc.strerror``), e.g. ``out/x.ply: cannot write: Permission denied``."""
    reason = exc.strerror or str(exc).strip() or type(exc).__name__
    error = MeshFileError(f"{path}: cannot write: {reason}")
    error.path = str(path)  # type: ignore[attr-defined]
    return error


def require(module: str, fmt: str) -> Any:
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise MeshFileError(f"{fmt} files need the Python package {module!r}") from None


def check_claims(size: int, claims: list[tuple[str, int, int]], start: int) -> None:
    """Refuse a header whose counts need more bytes than the file has (before allocating)."""
    needed = start + sum(count * min_bytes for _, count, min_bytes in claims)
    if needed > size:
        listed = " and ".join(label for label, _, _ in claims)
        raise MeshFileError(
            f"the header claims {listed}, which need at least {needed} bytes, but the file "
            f"has only {size} bytes (truncated or corrupt)"
        )


_UMASK: list[int] = []


def _new_file_mode(path: Path) -> int:
    try:
        return stat.S_IMODE(os.stat(path).st_mode)
    except OSError:
        pass
    if not _UMASK:  # the umask can only be read by setting it; done once
        mask = os.umask(0o022)
        os.umask(mask)
        _UMASK.append(mask)
    return 0o666 & ~_UMASK[0]


_PENDING: set[str] = set()
"""Temporary files of the atomic writes in progress (in any thread)."""


def remove_pending_writes() -> None:
    """Remove the temporary files of the atomic writes in progress, leaving their targets
    as they were: for a process about to end at once (an interrupted command), which
    would otherwise leave ``.NAME.*.tmp`` files beside them."""
    for name in list(_PENDING):
        with contextlib.suppress(OSError):
            os.unlink(name)


def atomic_write(path: PathLike, write: Callable[[Path], None]) -> None:
    """Call ``write(tmp)`` on a temporary file next to ``path``, fsync it, rename it over.

    On any error (or interrupt) the temporary file is removed and ``path`` is untouched; the
    exception propagates, except that an :class:`OSError` with an ``errno`` is raised again
    as the same OSError subclass naming ``path`` (as given), not the temporary file, so
    ``f"{exc.filename}: {exc.strerror}"`` describes the failure. A ``path`` that is a
    directory raises :class:`IsADirectoryError` before anything is created. A replaced
    file keeps its permission bits.
    """
    given = path
    path = Path(path)
    try:
        if path.is_dir():
            raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), str(path))
        if path.is_symlink():
            path = path.resolve()
        directory = path.parent
        fd, tmp_name = tempfile.mkstemp(
            prefix=f".{path.name}.", suffix=f".tmp{path.suffix}", dir=directory
        )
        _PENDING.add(tmp_name)
        os.close(fd)
    except OSError as exc:
        raise _naming(exc, given) from exc
    tmp = Path(tmp_name)
    try:
        write(tmp)
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.chmod(tmp, _new_file_mode(path))
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            tmp.unlink()
        if isinstance(exc, OSError):
            raise _naming(exc, given) from exc
        raise
    finally:
        _PENDING.discard(tmp_name)
    if hasattr(os, "O_DIRECTORY"):
        with contextlib.suppress(OSError):
            dir_fd = os.open(directory, os.O_RDONLY | os.O_DIRECTORY)
            try:
                os.fsync(dir_fd)
            finally:
                os.close(dir_fd)


def _naming(exc: OSError, path: PathLike) -> OSError:
    """``exc`` as the same OSError subclass naming ``path`` (unchanged without an errno)."""
    if exc.errno is None:
        return exc
    try:
        return type(exc)(exc.errno, exc.strerror or os.strerror(exc.errno), os.fspath(path))
    except TypeError:  # an OSError subclass with another signature: keep it as it is
        return exc


TEXT_ROWS_PER_WRITE = 1 << 16
"""Lines formatted and written at a time by the ASCII writers (bounds their strings)."""


def _formatted(line: str, rows: np.ndarray) -> str:
    """``line`` (a printf format ending in a newline) applied to each row of ``rows``: one
    string formatting of all of them (in C), not one call per line (numpy's ``savetxt``)."""
    return (line * rows.shape[0]) % tuple(rows.ravel().tolist())


def write_text_mesh(
    path: Path,
    header: str,
    points: np.ndarray,
    point_tag: str,
    index_rows: list[tuple[str, np.ndarray, np.ndarray]],
) -> None:
    """An ASCII mesh file (OBJ, OFF): ``header``, one line per point (``point_tag``, then
    its three coordinates to 17 digits, which read back bit for bit), then each
    ``(tag, offsets, indices)`` of ``index_rows`` as :func:`write_index_rows` writes it."""
    with open(path, "w", encoding="ascii", newline="\n") as fh:
        fh.write(header)
        write_point_rows(fh, point_tag, points)
        for tag, offsets, indices in index_rows:
            write_index_rows(fh, tag, offsets, indices)


def write_point_rows(fh: Any, tag: str, points: np.ndarray) -> None:
    """One line per point: ``tag`` (if any), then its coordinates to 17 significant digits
    (``%.17g``: read back bit for bit)."""
    line = (tag + " " if tag else "") + "%.17g %.17g %.17g\n"
    for start in range(0, points.shape[0], TEXT_ROWS_PER_WRITE):
        fh.write(_formatted(line, points[start : start + TEXT_ROWS_PER_WRITE]))


def write_index_rows(
    fh: Any,
    prefix: str | tuple[str, ...],
    offsets: np.ndarray,
    indices: np.ndarray,
    prefix_of_row: np.ndarray | None = None,
) -> None:
    """One line per row ``indices[offsets[r]:offsets[r + 1]]``: its prefix, then its
    indices, separated by spaces, in row order. ``prefix`` is every row's, or, with
    ``prefix_of_row`` (an index into the tuple ``prefix`` per row), each row's own (OBJ's
    ``f``, ``l`` and ``p`` rows mixed). Rows of one size and prefix are formatted together:
    no Python call per row."""
    m = offsets.shape[0] - 1
    prefixes = (prefix,) if isinstance(prefix, str) else prefix
    for start in range(0, m, TEXT_ROWS_PER_WRITE):
        stop = min(m, start + TEXT_ROWS_PER_WRITE)
        chosen = None if prefix_of_row is None else prefix_of_row[start:stop]
        fh.write(_index_text(prefixes, chosen, offsets[start : stop + 1], indices))


def _index_text(
    prefixes: tuple[str, ...],
    prefix_of_row: np.ndarray | None,
    offsets: np.ndarray,
    indices: np.ndarray,
) -> str:
    """The lines of :func:`write_index_rows` for the rows between ``offsets``."""
    sizes = np.diff(offsets)
    base = int(sizes.max()) + 1
    key = sizes if prefix_of_row is None else prefix_of_row * base + sizes
    kinds = np.flatnonzero(np.bincount(key))  # (np.unique: a hash of every row)
    lines = np.empty(sizes.shape[0], dtype=object)
    for kind in kinds.tolist():
        lead, k = prefixes[kind // base], kind % base
        line = " ".join(([lead] if lead else []) + ["%d"] * k) + "\n"
        rows = np.flatnonzero(key == kind) if kinds.size > 1 else np.arange(sizes.shape[0])
        text = _formatted(line, indices[offsets[rows][:, None] + np.arange(k)])
        if kinds.size == 1:
            return text
        lines[rows] = text.split("\n")[:-1]
    return "\n".join(lines.tolist()) + "\n"
