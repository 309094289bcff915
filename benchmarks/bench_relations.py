"""Time building every relation of TriMesh (issue 2 target: ≤ 3 s at 10^6 faces).

    python benchmarks/bench_relations.py [--faces 1000000]

Builds an irregular closed mesh (subdivided icosphere with 2 % random flips), then times
validation plus edges, FF, VF/VV in fan order, boundary, components and χ from scratch.
"""

from __future__ import annotations

import argparse
import time

from mesh_duality.core import TriMesh, generators


def build_all(mesh: TriMesh) -> dict[str, float]:
    times: dict[str, float] = {}
    t0 = time.perf_counter()
    fresh = TriMesh(mesh.points, mesh.faces)  # validation builds half-edges and fans
    times["validate (half-edges, orientation, fans)"] = time.perf_counter() - t0
    steps = {
        "edges + edge_faces": lambda: fresh.edge_faces,
        "FF": lambda: fresh.face_faces,
        "VF (fan order)": lambda: fresh.vertex_faces,
        "VV (fan order)": lambda: fresh.vertex_vertices,
        "boundary loops": lambda: fresh.boundary_loops,
        "components": lambda: fresh.face_components,
        "chi, genus": lambda: (fresh.euler_characteristic, fresh.genus),
    }
    for name, step in steps.items():
        t = time.perf_counter()
        step()
        times[name] = time.perf_counter() - t
    times["total"] = time.perf_counter() - t0
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--faces", type=int, default=1_000_000)
    args = parser.parse_args()
    level = 0
    while 20 * 4 ** (level + 1) <= args.faces * 1.5:
        level += 1
    base = generators.random_edge_flips(generators.icosphere(min(level, 5)), 0.02, seed=1)
    mesh = generators.subdivide(base, max(0, level - 5))
    mesh = generators.random_edge_flips(mesh, 0.02, seed=2)
    print(f"mesh: {mesh.n_vertices} vertices, {mesh.n_faces} faces")
    for name, seconds in build_all(mesh).items():
        print(f"  {name:<42} {seconds:7.3f} s")


if __name__ == "__main__":
    main()
