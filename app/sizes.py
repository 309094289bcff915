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
==================  ============  ==========================================================
"""

from __future__ import annotations

from pathlib import Path

LARGE_FILE_BYTES = 4 << 20
LARGE_MESH_FACES = 250_000
FIGURES_MAX_FACES = 200_000


def is_large_file(path: Path | str | None) -> bool:
    """Whether ``path`` is a file of :data:`LARGE_FILE_BYTES` or more (False when absent)."""
    try:
        return path is not None and Path(path).stat().st_size >= LARGE_FILE_BYTES
    except OSError:
        return False
