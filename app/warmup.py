"""Pay once, at set-up, for what the first session would otherwise wait for (a
first start-up and first slider move without compile pauses).

``scripts/setup.sh`` runs ``python -m app.warmup`` after installing: matplotlib builds its
font cache, and numba compiles the smoothing kernels of ``core`` and the Smoothing tab's
error kernels into its on-disk cache (``__pycache__`` beside the sources), so neither the
window's start-up nor the first slider move pays for them. Safe to run again: it then
only loads the caches.
"""

from __future__ import annotations

import sys
import time


def warm_up() -> dict[str, float]:
    """Build the caches; return the seconds each step took."""
    seconds: dict[str, float] = {}

    start = time.perf_counter()
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import font_manager

    font_manager.findfont("DejaVu Sans")
    seconds["matplotlib font cache"] = time.perf_counter() - start

    start = time.perf_counter()
    from ..core.generators import icosphere
    from ..core.metrics import ErrorReference, fast_error_arrays
    from ..core.operators import WEIGHTS
    from ..core.smoothing.methods import SmoothingRun

    clean = icosphere(2)
    for method in ("dual", "taubin"):
        for weights in WEIGHTS:
            run = SmoothingRun(clean, method, 0.6307, -0.6732, weights=weights)
            fast_error_arrays(run.points(3), ErrorReference(clean))
    from ..core import kernels

    compiled = kernels.load("mesh")
    if compiled is not None:
        compiled.warm_up()  # relations, validation and geometry passes
    seconds["numba kernels"] = time.perf_counter() - start
    return seconds


def main() -> int:
    for step, took in warm_up().items():
        print(f"warm-up: {step} {took:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
