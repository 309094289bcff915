"""Dual construction, operators and reconstruction from the dual at 10^4 – 10^6 faces.

    python benchmarks/bench_reconstruction.py [--max-faces 1600000]

Meshes are real ones (assets/cow.off) subdivided by midpoints, then lightly flipped (1 %
of the edges) so that odd–odd seed edges exist; the same subdivided meshes without flips
have no seed at all and go to least squares. Each row prints seconds and the maximum
vertex error relative to the bounding-box diagonal.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from mesh_duality.core import TriMesh, generators
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.io import read_mesh
from mesh_duality.core.operators import average_ff, average_fv, average_vf, average_vv
from mesh_duality.core.reconstruction.methods import reconstruct

ASSETS = Path(__file__).resolve().parent.parent / "assets"


def timed(fn):
    start = time.perf_counter()
    value = fn()
    return value, time.perf_counter() - start


def error(points: np.ndarray, mesh: TriMesh) -> float:
    with np.errstate(all="ignore"):
        e = np.abs(points - mesh.points).max() / mesh.bounding_box_diagonal
    return float(e) if np.isfinite(e) else float("inf")


def bench(mesh: TriMesh, label: str, methods: tuple[str, ...]) -> None:
    fresh = TriMesh(mesh.points, mesh.faces)
    dual, t_dual = timed(lambda: dual_mesh(fresh))

    def operators():
        return average_fv(fresh), average_vf(fresh), average_vv(fresh), average_ff(fresh)

    _, t_ops = timed(operators)
    print(f"{label:<28} {mesh.n_faces:>9} faces  dual {t_dual:6.2f} s  operators {t_ops:6.2f} s")
    for method in methods:
        dual._cache.clear()  # every method rebuilds F and its relations from G
        result, seconds = timed(lambda m=method: reconstruct(dual, m))
        status = "ok " if result.reconstructed else "NO "
        reason = "" if result.reason is None else f"  ({result.reason[:48]})"
        print(
            f"    {method:<14} {seconds:7.2f} s  {status} error {error(result.points, mesh):9.2e}"
            f"  BFS depth {int(result.face_depth.max(initial=-1)):>5}{reason}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--max-faces", type=int, default=1_600_000)
    args = parser.parse_args()
    cow = read_mesh(ASSETS / "cow.off")
    level = 0
    while cow.n_faces * 4**level <= args.max_faces:
        subdivided = generators.subdivide(cow, level)
        flipped = generators.random_edge_flips(subdivided, 0.01, seed=level)
        bench(flipped, f"cow x4^{level} + 1% flips", ("paper", "stable", "least-squares"))
        if level:
            bench(subdivided, f"cow x4^{level} (no seed)", ("paper", "least-squares"))
        level += 1
    irregular = generators.random_edge_flips(generators.icosphere(5), 0.3, seed=9)
    irregular = generators.jitter(generators.subdivide(irregular, 2), 0.05, seed=9)
    irregular = generators.random_edge_flips(irregular, 0.05, seed=10)
    bench(irregular, "random irregular sphere", ("paper", "stable", "least-squares"))


if __name__ == "__main__":
    main()
