"""Pay once for what the first run would otherwise wait for: numba's compiles.

numba compiles each kernel of ``core.kernels`` the first time it is called and keeps the
machine code in its disk cache (``__pycache__`` beside the sources when that folder is
writable, else numba's user-wide cache folder, ``~/.cache/numba``): after a fresh install
the first smoothing of even a small mesh took 19.6 s instead of ~1 s. So the command
line compiles all of them at once, before the first command that runs after an install,
and says so in one line (:func:`ensure_kernels`); ``scripts/setup.sh`` does it at set-up
(``python -m mesh_duality.app.warmup``), together with matplotlib's font cache. A stamp in
the user's cache folder (``$XDG_CACHE_HOME/mesh-duality``, default ``~/.cache``) records
that it was done for these kernel sources, this numba and this Python; safe to run again,
it then only loads the caches.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import os
import sys
import time
from pathlib import Path


def warm_up() -> dict[str, float]:
    """Build the caches; return the seconds each step took."""
    seconds: dict[str, float] = {}

    start = time.perf_counter()
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import font_manager

    font_manager.findfont("DejaVu Sans")
    seconds["matplotlib font cache"] = time.perf_counter() - start
    seconds["numba kernels"] = compile_kernels()
    return seconds


def compile_kernels() -> float:
    """Compile (or load from numba's cache) every kernel of ``core.kernels``; the seconds
    it took. Records the stamp of :func:`stamp_path` when done."""
    start = time.perf_counter()
    from ..core import kernels
    from ..core.generators import icosphere
    from ..core.metrics import ErrorReference, fast_error_arrays
    from ..core.operators import WEIGHTS
    from ..core.smoothing.methods import SmoothingRun

    clean = icosphere(2)
    for method in ("dual", "taubin"):
        for weights in WEIGHTS:
            run = SmoothingRun(clean, method, 0.6307, -0.6732, weights=weights)
            fast_error_arrays(run.points(3), ErrorReference(clean))
    compiled = kernels.load("mesh")
    if compiled is not None:
        compiled.warm_up()  # relations, validation and geometry passes
        _write_stamp()
    return time.perf_counter() - start


def stamp_path() -> Path | None:
    """Where the stamp of a warm-up of these kernels is kept, or None without numba: one
    file per kernel sources (their folder and bytes), numba and Python version."""
    from ..core import kernels

    if not kernels.AVAILABLE:
        return None
    folder = Path(kernels.__file__).resolve().parent
    key = hashlib.sha256(str(folder).encode())
    for source in sorted(folder.glob("*.py")):
        key.update(source.read_bytes())
    key.update(importlib.metadata.version("numba").encode())
    key.update(sys.version.encode())
    cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return cache / "mesh-duality" / f"kernels-{key.hexdigest()[:16]}"


def _write_stamp() -> None:
    path = stamp_path()
    if path is None:
        return
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(time.strftime("%Y-%m-%d %H:%M:%S\n"))
    except OSError:  # no writable cache folder: the next run compiles (or loads) again
        pass


def ensure_kernels(say=lambda line: print(line, file=sys.stderr, flush=True)) -> bool:
    """Compile every kernel now, with a line before and after, unless this installation's
    stamp says it was done; returns whether it compiled."""
    path = stamp_path()
    if path is None or path.exists():
        return False
    say(
        "mesh-duality: compiling the numba kernels once for this installation "
        "(about 20 s; later runs load them from numba's cache)…"
    )
    took = compile_kernels()
    say(f"mesh-duality: kernels ready in {took:.1f} s")
    return True


def main() -> int:
    for step, took in warm_up().items():
        print(f"warm-up: {step} {took:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
