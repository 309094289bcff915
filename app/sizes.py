"""The sizes at which the application changes how it works: each threshold's one home.

==================  ============  ==========================================================
name                value         what changes at and above it
==================  ============  ==========================================================
LARGE_FILE_BYTES    4 MiB         a file is read, validated and given its relations and dual
                                  in a worker thread (File > Open, start-up), and the
                                  start-up imports numba before the 3D stack: such a file
                                  holds ~10⁵+ faces (binary PLY ~25 bytes a face), whose
                                  validation takes the compiled kernels
                                  (:data:`core.kernels.MIN_FACES`)
LARGE_MESH_FACES    250,000       a surface is drawn as a clustered proxy while the camera
                                  moves (:mod:`app.gui.interaction`); the overlays' arrays
                                  (dual graph, normals) are made only when switched on
                                  (:func:`app.loading.prepare_dual`); the start-up builds
                                  the dual's view dataset in the reader thread
FIGURES_MAX_FACES   200,000       ``figures MESH`` refuses the MESH (``--max-faces`` lifts
                                  it): Fig. 6 solves eq. (6) and its regularized form on the
                                  whole mesh for every method and every σ of its sweep
GENERATED_BACKGROUND_FACES  5,000  a generator spec (a lesson's, a session's, the command's
                                  ``mesh-duality gui icosphere:6``) is built, validated and
                                  given its dual in a worker thread with progress and
                                  Cancel (icosphere:6, 81,920 faces, froze the window 2 s)
window_face_limit()  ≤ 4·10⁶      a generator spec beyond it is refused in the window with a
                                  dialog naming the limit (a quarter of the machine's memory
                                  at :data:`WINDOW_BYTES_PER_FACE`)
==================  ============  ==========================================================
"""

from __future__ import annotations

import os
from pathlib import Path

LARGE_FILE_BYTES = 4 << 20
LARGE_MESH_FACES = 250_000
FIGURES_MAX_FACES = 200_000
GENERATED_BACKGROUND_FACES = 5_000
WINDOW_BYTES_PER_FACE = 2_000
"""Resident memory of the window per face of its mesh (primal, relations, dual, the views'
datasets): measured 1.35 kB at icosphere:7 and 0.96 kB at icosphere:8 over a small mesh,
Mesh tab shown (docs/benchmarks.md, "The window never dies"); 2 kB leaves room for the
other tabs' datasets."""
WINDOW_MAX_FACES = 4_000_000
"""The generated mesh's limit on a machine with 32 GB or more (icosphere:8, 1,310,720 faces,
fits; icosphere:9, 5,242,880, does not)."""


def physical_memory() -> int | None:
    """This machine's memory in bytes (None where the system does not say)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, OSError, ValueError):
        return None


def window_face_limit(memory: int | None = None) -> int:
    """The most faces a generated mesh may have in the window: a quarter of ``memory``
    (this machine's by default) at :data:`WINDOW_BYTES_PER_FACE`, rounded down to a
    multiple of 250,000, between :data:`LARGE_MESH_FACES` and :data:`WINDOW_MAX_FACES`."""
    memory = physical_memory() if memory is None else memory
    if memory is None:
        return WINDOW_MAX_FACES
    fits = memory // 4 // WINDOW_BYTES_PER_FACE // 250_000 * 250_000
    return int(min(WINDOW_MAX_FACES, max(LARGE_MESH_FACES, fits)))


def is_large_file(path: Path | str | None) -> bool:
    """Whether ``path`` is a file of :data:`LARGE_FILE_BYTES` or more (False when absent)."""
    try:
        return path is not None and Path(path).stat().st_size >= LARGE_FILE_BYTES
    except OSError:
        return False
