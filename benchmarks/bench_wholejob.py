"""Whole jobs at 10⁶ faces, as a user runs them, against the peer doing the same job.

    python benchmarks/bench_wholejob.py              # cow ×4⁴ + flips, its permutation, a hull
    python benchmarks/bench_wholejob.py --repeat 5   # more runs per pair (medians)
    python benchmarks/bench_wholejob.py --quick      # smaller meshes (a minute)

Each pair is two whole processes started the same way (``python …``), run interleaved
A B A B …, and reported as medians of the wall time and of the peak resident memory
(``ru_maxrss`` of that child alone, from ``os.wait4``):

=============  =========================================  ==============================
job            mesh-duality                               peer, same job
=============  =========================================  ==============================
info           ``mesh-duality info M --json``             trimesh: load + is_watertight +
               (read, validate, relations, Table 1)       is_winding_consistent + euler
smooth         ``mesh-duality smooth M --method dual      Open3D: read +
               -o out.ply`` (λ = 0.6, μ = −0.564, k = 10) filter_smooth_taubin(10, 0.6,
                                                          −0.564) + write
reconstruct    ``mesh-duality reconstruct M --method      Open3D: read +
               auto --json`` (dual built and rebuilt)     compute_adjacency_list
=============  =========================================  ==============================

Meshes (written once into a temporary folder): the shipped cow subdivided 4× with 1 % of
its edges flipped (1,485,824 faces, binary PLY), the same mesh with its vertices and faces
randomly permuted (no locality to lean on), and the convex hull of 400,002 random points
on the sphere (800,000 faces) in random order. After the pairs, one in-process run of each
job prints where its time goes (read, validate, relations, dual, operators, kernel, write),
and the dual smoothing kernel (k = 10, operators built) is timed against Open3D's
``filter_smooth_taubin`` with its adjacency list built beforehand.

Ratios are what travels between machines (the CPU is printed beside them); absolute
seconds do not. The first run of each command also loads numba's cached kernels; every
run here does, as a user's process does.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np
from _common import cpu_name

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

LAM, MU, K = 0.6, -0.5640, 10

PEER_INFO = """
import sys, trimesh
m = trimesh.load(sys.argv[1], process=True)
print(m.is_watertight, m.is_winding_consistent, m.euler_number)
"""

PEER_SMOOTH = f"""
import sys, open3d as o3d
m = o3d.io.read_triangle_mesh(sys.argv[1])
s = m.filter_smooth_taubin(number_of_iterations={K}, lambda_filter={LAM}, mu={MU})
o3d.io.write_triangle_mesh(sys.argv[2], s)
"""

PEER_ADJACENCY = """
import sys, open3d as o3d
m = o3d.io.read_triangle_mesh(sys.argv[1])
m.compute_adjacency_list()
print(len(m.adjacency_list))
"""


def run_process(argv: list[str]) -> tuple[float, float]:
    """Wall seconds and peak RSS (MiB) of one child process; raises if it fails."""
    start = time.perf_counter()
    # close_fds=False lets subprocess use posix_spawn: a forked child would count the
    # parent's pages in its ru_maxrss until it execs
    child = subprocess.Popen(
        argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, close_fds=False
    )
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - start
    child.returncode = os.waitstatus_to_exitcode(status)
    stderr = child.stderr.read().decode() if child.stderr else ""
    if child.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} failed ({child.returncode}): {stderr[-400:]}")
    return seconds, usage.ru_maxrss / 1024.0


def interleaved(ours: list[str], peer: list[str], repeat: int) -> dict[str, list[float]]:
    runs: dict[str, list[float]] = {"ours_s": [], "ours_mib": [], "peer_s": [], "peer_mib": []}
    for _ in range(repeat):
        for key, argv in (("ours", ours), ("peer", peer)):
            seconds, mib = run_process(argv)
            runs[f"{key}_s"].append(seconds)
            runs[f"{key}_mib"].append(mib)
    return runs


def make_meshes(folder: Path, quick: bool) -> dict[str, Path]:
    from mesh_duality.core import generators
    from mesh_duality.core.io import read_mesh, write_mesh
    from mesh_duality.core.mesh import TriMesh

    cow = read_mesh(ROOT / "assets" / "cow.off")
    levels = 2 if quick else 4
    big = generators.random_edge_flips(generators.subdivide(cow, levels), 0.01, seed=0)
    rng = np.random.default_rng(1)
    paths = {"cow": folder / "cow.ply", "cow-permuted": folder / "cow-permuted.ply"}
    write_mesh(paths["cow"], big)
    relabel = rng.permutation(big.n_vertices)
    inverse = np.empty_like(relabel)
    inverse[relabel] = np.arange(relabel.shape[0])
    faces = inverse[np.asarray(big.faces)][rng.permutation(big.n_faces)]
    write_mesh(paths["cow-permuted"], TriMesh(np.asarray(big.points)[relabel], faces))

    from scipy.spatial import ConvexHull

    n = 25_002 if quick else 400_002
    p = rng.normal(size=(n, 3))
    p /= np.linalg.norm(p, axis=1)[:, None]
    f = ConvexHull(p).simplices.astype(np.int64)
    a, b, c = p[f[:, 0]], p[f[:, 1]], p[f[:, 2]]
    inward = (np.cross(b - a, c - a) * (a + b + c)).sum(axis=1) < 0
    f[inward] = f[inward][:, ::-1]
    relabel = rng.permutation(n)
    inverse = np.empty_like(relabel)
    inverse[relabel] = np.arange(n)
    paths["hull"] = folder / "hull.ply"
    write_mesh(paths["hull"], TriMesh(p[relabel], inverse[f][rng.permutation(f.shape[0])]))
    return paths


def stages(kind: str, path: Path, out: Path) -> dict[str, float]:
    """One in-process run of a job, timed stage by stage (a fresh interpreter each)."""
    code = textwrap.dedent(
        f"""
        import json, time, sys
        t = {{}}
        s = time.perf_counter()
        from mesh_duality.app.loading import load_mesh
        from mesh_duality.core import dual, io, metrics
        from mesh_duality.core.smoothing import methods as smoothing
        from mesh_duality.core.reconstruction.methods import dual_topology, reconstruct
        t["import"] = time.perf_counter() - s
        s = time.perf_counter()
        import mesh_duality.core.io as cio
        poly = cio.read_polygons({str(path)!r})
        t["read"] = time.perf_counter() - s
        s = time.perf_counter()
        mesh = poly.to_trimesh()
        t["validate (one topology pass)"] = time.perf_counter() - s
        s = time.perf_counter()
        _ = (mesh.vertex_vertices, mesh.n_boundary_loops, mesh.warnings())
        t["relations + warnings"] = time.perf_counter() - s
        kind = {kind!r}
        if kind == "smooth":
            s = time.perf_counter()
            smoothing.prepare(mesh, "dual")
            t["operators (tables, order)"] = time.perf_counter() - s
            s = time.perf_counter()
            r = smoothing.smooth(mesh, "dual", {LAM}, {MU}, {K})
            t["kernel (k = {K})"] = time.perf_counter() - s
            s = time.perf_counter()
            smoothed = mesh.with_points(r.points)
            metrics.volume_ratio(smoothed, mesh)
            t["reports"] = time.perf_counter() - s
            s = time.perf_counter()
            io.write_mesh({str(out)!r}, smoothed)
            t["write"] = time.perf_counter() - s
        if kind == "reconstruct":
            s = time.perf_counter()
            d = dual.dual_mesh(mesh)
            t["dual"] = time.perf_counter() - s
            s = time.perf_counter()
            top = dual_topology(d)
            t["F from G + its topology"] = time.perf_counter() - s
            s = time.perf_counter()
            res = reconstruct(d, "auto")
            t["seeds + propagation + check"] = time.perf_counter() - s
        print(json.dumps(t))
        """
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True
    )
    import json

    return json.loads(result.stdout.strip().splitlines()[-1])


def kernel_ratio(path: Path, repeat: int) -> tuple[float, float] | None:
    """Dual smoothing k = 10 (operators built) vs Open3D's Taubin (adjacency built)."""
    try:
        import open3d as o3d
    except ImportError:
        return None
    from mesh_duality.core.io import read_mesh
    from mesh_duality.core.smoothing.methods import prepare, smooth

    mesh = read_mesh(path)
    prepare(mesh, "dual")
    smooth(mesh, "dual", LAM, MU, K)
    peer = o3d.io.read_triangle_mesh(str(path))
    peer.compute_adjacency_list()
    ours, theirs = [], []
    for _ in range(repeat):
        s = time.perf_counter()
        smooth(mesh, "dual", LAM, MU, K)
        ours.append(time.perf_counter() - s)
        s = time.perf_counter()
        peer.filter_smooth_taubin(number_of_iterations=K, lambda_filter=LAM, mu=MU)
        theirs.append(time.perf_counter() - s)
    return statistics.median(ours), statistics.median(theirs)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per program and pair")
    parser.add_argument("--quick", action="store_true", help="smaller meshes")
    parser.add_argument("--only", default="", help="comma-separated jobs: info,smooth,reconstruct")
    parser.add_argument("--make", metavar="DIR", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.make:
        make_meshes(Path(args.make), args.quick)
        return 0
    jobs = set(args.only.split(",")) if args.only else {"info", "smooth", "reconstruct"}
    python = sys.executable
    command = [python, "-m", "mesh_duality.app.cli"]
    print(f"CPU: {cpu_name()} ({os.cpu_count()} logical cores); {args.repeat} runs per program")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        start = time.perf_counter()
        # in a child, so that this process stays small (see run_process)
        subprocess.run(
            [python, __file__, "--make", str(folder)] + (["--quick"] if args.quick else []),
            check=True,
        )
        paths = {name: folder / f"{name}.ply" for name in ("cow", "cow-permuted", "hull")}
        print(f"meshes written in {time.perf_counter() - start:.1f} s: {', '.join(paths)}")
        out = folder / "out.ply"
        peer_out = folder / "peer.ply"
        pairs = []
        for name in ("cow", "cow-permuted"):
            if "info" in jobs:
                pairs.append(("info", name, ["info", str(paths[name]), "--json"], PEER_INFO, []))
            if "smooth" in jobs:
                pairs.append(
                    (
                        "smooth",
                        name,
                        ["smooth", str(paths[name]), "--method", "dual", "-o", str(out)],
                        PEER_SMOOTH,
                        [str(peer_out)],
                    )
                )
        if "reconstruct" in jobs:
            for name in ("hull", "cow"):
                argv = ["reconstruct", str(paths[name]), "--method", "auto", "--json"]
                pairs.append(("reconstruct", name, argv, PEER_ADJACENCY, []))
        header = f"{'job':<12}{'mesh':<14}{'ours s':>8}{'peer s':>8}{'ratio':>7}"
        print(header + f"{'ours MiB':>10}{'peer MiB':>10}{'ratio':>7}")
        for job, name, ours, peer_code, peer_extra in pairs:
            peer = [python, "-c", peer_code, str(paths[name]), *peer_extra]
            try:
                runs = interleaved(command + ours, peer, args.repeat)
            except RuntimeError as exc:
                print(f"{job:<12}{name:<14}could not run: {exc}")
                continue
            ours_s, peer_s = (statistics.median(runs[k]) for k in ("ours_s", "peer_s"))
            ours_m, peer_m = (statistics.median(runs[k]) for k in ("ours_mib", "peer_mib"))
            print(
                f"{job:<12}{name:<14}{ours_s:>8.2f}{peer_s:>8.2f}{ours_s / peer_s:>7.2f}"
                f"{ours_m:>10.0f}{peer_m:>10.0f}{ours_m / peer_m:>7.2f}"
            )
        print("\nwhere the time goes (one in-process run each, seconds):")
        for job, name in (("info", "cow"), ("smooth", "cow"), ("reconstruct", "hull")):
            if job in jobs:
                parts = stages(job, paths[name], out)
                text = ", ".join(f"{k} {v:.2f}" for k, v in parts.items())
                print(f"  {job} {name}: {text}")
        if "smooth" in jobs:
            for name in ("hull", "cow-permuted"):
                ratio = kernel_ratio(paths[name], args.repeat)
                if ratio is None:
                    print("kernel: Open3D is not installed (pip install '.[bench]')")
                    break
                ours_k, peer_k = ratio
                print(
                    f"kernel k = {K} on {name}: ours {ours_k:.3f} s, Open3D Taubin "
                    f"{peer_k:.3f} s: {peer_k / ours_k:.1f}x faster"
                )
    return 0


if __name__ == "__main__":
    sys.exit(main())
