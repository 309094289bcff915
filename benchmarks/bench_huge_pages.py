"""Whole commands with numpy's huge-page advice (numpy's default) and without it (what the
entry points choose on a kernel that would stall on it: :mod:`app.huge_pages`).

    python benchmarks/bench_huge_pages.py [--repeat 3] [--mesh BIG.ply]

Prints the kernel's transparent-huge-page settings, then, interleaved (A B A B …), the
wall time of ``mesh-duality info``, ``smooth --method dual`` and ``reconstruct --method
auto`` as whole processes on the cow subdivided 4× with 1 % of its edges flipped
(1,485,824 faces, binary PLY, made once in the temporary folder) or ``--mesh``: A with
``NUMPY_MADVISE_HUGEPAGE=1`` (a choice the entry points keep), B with the variable unset
(the entry points decide). Then, in this process, the first touch of fresh memory: a
36 MB array copied into new memory, five times each way. Medians, every run, the CPU.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from _common import cpu_name  # noqa: E402
from bench_wholejob import run_process  # noqa: E402

ENTRY = "import sys; from mesh_duality.app.cli import console_main; console_main()"


def big_mesh(folder: Path) -> Path:
    """The whole-job benchmark's mesh (made once per temporary folder)."""
    path = folder / "mesh-duality-bench-cow-x256.ply"
    if not path.exists():
        from mesh_duality.core import generators
        from mesh_duality.core.io import read_mesh, write_mesh

        cow = read_mesh(ROOT / "assets" / "cow.off")
        mesh = generators.random_edge_flips(generators.subdivide(cow, 4), 0.01, seed=0)
        write_mesh(path, mesh)
    return path


def fresh_copies(advice: bool, repeats: int = 5) -> list[float]:
    """Seconds to copy a 36 MB array into fresh memory (kept, so each copy is new memory)."""
    import numpy as np

    try:
        from numpy._core.multiarray import _set_madvise_hugepage
    except ImportError:
        from numpy.core.multiarray import _set_madvise_hugepage
    previous = _set_madvise_hugepage(advice)
    source = np.random.default_rng(0).random((1_500_000, 3))
    kept, times = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        kept.append(source.copy())
        times.append(time.perf_counter() - start)
    _set_madvise_hugepage(previous)
    return times


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--mesh", type=Path, default=None)
    args = parser.parse_args(argv)
    from mesh_duality.app import huge_pages

    enabled, defrag = huge_pages.kernel_setting("enabled"), huge_pages.kernel_setting("defrag")
    print(f"CPU: {cpu_name()}")
    print(f"transparent huge pages: enabled {enabled and enabled.strip()!r}, "
          f"defrag {defrag and defrag.strip()!r}; the advice stalls here: "
          f"{huge_pages.advice_stalls(enabled, defrag)}")  # fmt: skip
    mesh = args.mesh or big_mesh(Path(tempfile.gettempdir()))
    out = Path(tempfile.mkdtemp()) / "smoothed.ply"
    jobs = {
        "info": ["info", str(mesh), "--json"],
        "smooth": ["smooth", str(mesh), "--method", "dual", "-o", str(out)],
        "reconstruct": ["reconstruct", str(mesh), "--method", "auto", "--json"],
    }
    base = {k: v for k, v in os.environ.items() if k != huge_pages.ENVIRONMENT}
    base["PYTHONPATH"] = str(ROOT)
    ways = {"advice (numpy's default)": "1", "entry points' choice": None}
    times: dict[tuple[str, str], list[float]] = {}
    saved = dict(os.environ)
    try:
        for _ in range(args.repeat):
            for job, job_args in jobs.items():
                for way, value in ways.items():
                    os.environ.clear()
                    os.environ.update(base)
                    if value is not None:
                        os.environ[huge_pages.ENVIRONMENT] = value
                    seconds, _ = run_process([sys.executable, "-c", ENTRY, *job_args])
                    times.setdefault((job, way), []).append(seconds)
    finally:
        os.environ.clear()
        os.environ.update(saved)
    print(f"\n{mesh.name}, whole processes, {args.repeat} runs each, interleaved")
    for job in jobs:
        a, b = (times[(job, way)] for way in ways)
        print(f"{job:12s} advice {statistics.median(a):5.2f} s {[round(x, 2) for x in a]}   "
              f"entry points {statistics.median(b):5.2f} s {[round(x, 2) for x in b]}   "
              f"ratio {statistics.median(b) / statistics.median(a):.2f}×")  # fmt: skip
    print("\nfresh memory (36 MB copied into a new array), in this process:")
    for advice in (True, False):
        ms = [round(1000 * t, 1) for t in fresh_copies(advice)]
        print(f"  advice {'on ' if advice else 'off'}: median {statistics.median(ms):6.1f} ms {ms}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
