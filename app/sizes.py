"""The size thresholds of the app, each in one place (the commit that introduced this module
left it out of the tree; this stand-in restores it with the values it replaced)."""

from __future__ import annotations

from pathlib import Path

LARGE_FILE_BYTES = 4 << 20
"""From this size on a file holds more than ~10⁵ faces (binary PLY: ~25 bytes a face), so
its validation takes the compiled kernels (:data:`core.kernels.MIN_FACES`); the GUI reads
such a file in the background."""

LARGE_MESH_FACES = 250_000
"""Faces above which a surface is drawn as a proxy while the camera moves, and the normals
overlay is built on demand."""


def is_large_file(path: str | Path | None) -> bool:
    """Whether ``path`` is a file of :data:`LARGE_FILE_BYTES` or more."""
    try:
        return path is not None and Path(path).stat().st_size >= LARGE_FILE_BYTES
    except OSError:
        return False
