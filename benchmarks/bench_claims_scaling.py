"""Wall-clock times of the two cost claims, on the scaling pair the claims count work on.

    python benchmarks/bench_claims_scaling.py [MESH]   (default: assets/cow.off)

``core.claims`` judges "linear cost" (Sec. 4.2) and "least squares O(n_V³)" (Sec. 4.3)
from operation counts, which are the same on every run; this script times the same runs
(eq. (3) over every face, seeded at face 0; eq. (6) by ``least_squares_points`` from a fresh
topology) on the mesh and its 4× midpoint subdivision. Runs alternate within each of
``--repeat`` rounds and the best time is kept, so that other load slows both alike. A time
ratio near 4 is linear, near 64 cubic; the log–log slope is printed beside the counted one.
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Callable
from pathlib import Path

from mesh_duality.core.claims.measurements import (
    Measurements,
    log_slope,
    propagation_arguments,
    scaling_meshes,
)
from mesh_duality.core.io import read_mesh
from mesh_duality.core.reconstruction.methods import least_squares_points, propagate
from mesh_duality.core.smoothing.methods import PAPER_LAMBDA, PAPER_MU
from mesh_duality.core.topology import Topology

ASSETS = Path(__file__).resolve().parent.parent / "assets"


def interleaved_best(runs: dict[str, Callable[[], float]], repeat: int) -> dict[str, float]:
    """Best of ``repeat`` rounds of each run (each returns its own seconds)."""
    best = dict.fromkeys(runs, math.inf)
    for _ in range(repeat):
        for name, run in runs.items():
            best[name] = min(best[name], run())
    return best


def time_propagation(mesh) -> Callable[[], float]:
    args = propagation_arguments(mesh)

    def run() -> float:
        t0 = time.perf_counter()
        propagate(*args)
        return time.perf_counter() - t0

    return run


def time_least_squares(mesh) -> Callable[[], float]:
    def run() -> float:
        topo = Topology(mesh.faces, mesh.n_vertices)
        _ = topo.half_edges, topo.face_components  # set-up left out of the time
        t0 = time.perf_counter()
        least_squares_points(topo, mesh.face_barycenters)
        return time.perf_counter() - t0

    return run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", nargs="?", default=str(ASSETS / "cow.off"))
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    mesh = read_mesh(args.mesh)
    pair = scaling_meshes(mesh)
    if pair is None:
        raise SystemExit("error: no face-connected patch of this mesh is a valid mesh")
    small, big, how = pair
    counts = Measurements(mesh, PAPER_LAMBDA, PAPER_MU)
    name = Path(args.mesh).name
    print(f"{name}: scaling pair from {how}: {small.n_faces} and {big.n_faces} faces")
    rows = (
        ("eq. (3), every face", time_propagation, "n_F", lambda m: m.n_faces,
         counts.propagation_counts),
        ("eq. (6), least squares", time_least_squares, "n_V", lambda m: m.n_vertices,
         counts.least_squares_counts),
    )  # fmt: skip
    for label, make, size_name, size, counted in rows:
        best = interleaved_best({"small": make(small), "big": make(big)}, args.repeat)
        slope = log_slope(best["small"], best["big"], size(small), size(big))
        print(
            f"{label:<24} {best['small'] * 1e3:8.3f} ms at {size_name} = {size(small):>7}, "
            f"{best['big'] * 1e3:8.3f} ms at {size(big):>7}: ×{best['big'] / best['small']:.2f}, "
            f"time slope {slope:.2f} (counted work: slope {counted['slope']:.2f})"
        )


if __name__ == "__main__":
    main()
