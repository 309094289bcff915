"""Dual Laplacian smoothing (eq. 8) at 10^6+ faces, against peers and the memory floor.

    python benchmarks/bench_smoothing.py            # everything (a few minutes)
    python benchmarks/bench_smoothing.py --quick    # smaller meshes, fewer repeats

Prints, measured side by side in one run:

* the memory bandwidth of this machine (a large copy, read + write bytes) and the
  memory-bandwidth floor of one λ|μ iteration: the fewest bytes it must move, over it;
* our dual smoothing with k = 10 on ``subdivide(icosphere(5), 3)`` + 1 % flips
  (1,310,720 faces), operators built beforehand, uniform and inverse-distance weights,
  fast path (numba) and pure numpy/scipy path, and our primal Taubin;
* Open3D's ``filter_smooth_taubin`` with the same k (adjacency list built beforehand and
  not timed; it recomputes inverse-distance weights every step), trimesh's
  ``filter_taubin`` (Laplacian built beforehand) and pymeshlab's
  ``apply_coord_taubin_smoothing``, or why a peer could not be run;
* peak memory of load + operators + smoothing at that size (a child process);
* how each cost grows from 10^4 to 2·10^6 faces (log-log slope; 1 is linear).

Timings are the best of several runs (other work on the machine only adds time).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from mesh_duality.core import TriMesh, generators, kernels
from mesh_duality.core.smoothing.engines import engine as _engine
from mesh_duality.core.smoothing.methods import BACKEND, prepare, smooth

LAM, MU, K = 0.6, -0.5640, 10
WEIGHTS = ("uniform", "inverse-distance")
BYTES_UNIFORM_PASS = 2 * 24 + 12
"""Per face and pass of I − cL': read and write B (2 × 3 float64) + 3 int32 neighbours."""
BYTES_WEIGHTED_PASS = BYTES_UNIFORM_PASS + 24
"""… plus 3 float64 stored weights (inverse distance)."""


def best(fn: Callable[[], object], repeat: int, budget: float = 1.0) -> float:
    """Fastest of at least ``repeat`` runs, more (up to 50) while under ``budget`` seconds."""
    times: list[float] = []
    spent = 0.0
    while len(times) < repeat or (spent < budget and len(times) < 50):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
        spent += times[-1]
    return min(times)


# ----------------------------------------------------------------------------- bandwidth
def bandwidth(n_bytes: int = 512 * 2**20, repeat: int = 5) -> dict[str, float]:
    """Copy bandwidth in bytes/s counting read + write (numpy, and numba with all threads)."""
    src = np.ones(n_bytes // 8)
    dst = np.empty_like(src)
    np.copyto(dst, src)
    result = {"numpy copy": 2 * src.nbytes / best(lambda: np.copyto(dst, src), repeat)}
    if kernels.AVAILABLE:
        import numba

        @numba.njit(parallel=True)
        def parallel_copy(a, b):  # pragma: no cover - compiled
            for i in numba.prange(a.shape[0]):
                b[i] = a[i]

        parallel_copy(src, dst)
        seconds = best(lambda: parallel_copy(src, dst), repeat)
        result[f"numba copy, {numba.get_num_threads()} threads"] = 2 * src.nbytes / seconds
    return result


def dual_bytes(mesh: TriMesh, k: int, per_pass: int) -> tuple[int, int]:
    """Fewest bytes of eq. (8) with k λ|μ iterations: (iterations alone, whole call).

    Whole call adds B = N_FV P (read P, 3 int32 corners, write B) and P = N_VF B (read B,
    3 nF int32 face indices and nV + 1 offsets, write P).
    """
    nf, nv = mesh.n_faces, mesh.n_vertices
    iterations = 2 * k * per_pass * nf
    ends = (24 * nv + 12 * nf + 24 * nf) + (24 * nf + 12 * nf + 4 * nv + 24 * nv)
    return iterations, iterations + ends


# ----------------------------------------------------------------------------- meshes
def sphere_mesh() -> TriMesh:
    return generators.random_edge_flips(generators.subdivide(generators.icosphere(5), 3), 0.01)


def torus_mesh(faces: int) -> TriMesh:
    m = max(3, round((faces / 4) ** 0.5))
    n = max(3, round(faces / (2 * m)))
    return generators.random_edge_flips(generators.uv_torus(n, m), 0.01, seed=1)


# ----------------------------------------------------------------------------- peers
Timer = Callable[[], float]
"""Runs one timed operation (setup excluded) and returns its seconds."""


def timed(fn: Callable[[], object]) -> Timer:
    def run() -> float:
        start = time.perf_counter()
        fn()
        return time.perf_counter() - start

    return run


def race(timers: dict[str, Timer], rounds: int, budget: float = 20.0) -> dict[str, float]:
    """Best time of each timer, run round-robin so that outside load hits all alike."""
    results = {name: float("inf") for name in timers}
    spent, done = 0.0, 0
    while done < rounds or (spent < budget and done < 50):
        for name, timer in timers.items():
            seconds = timer()
            spent += seconds
            results[name] = min(results[name], seconds)
        done += 1
    return results


def peer_open3d(mesh: TriMesh) -> tuple[Timer | None, str]:
    try:
        import open3d as o3d
    except Exception as exc:  # ImportError, or OSError for a missing libusb
        return None, f"Open3D not available ({type(exc).__name__}: {exc})"
    o3d_mesh = o3d.geometry.TriangleMesh(
        o3d.utility.Vector3dVector(np.array(mesh.points)),
        o3d.utility.Vector3iVector(mesh.faces.astype(np.int32)),
    )
    o3d_mesh.compute_adjacency_list()  # not timed
    return timed(lambda: o3d_mesh.filter_smooth_taubin(K, LAM, MU)), (
        f"Open3D {o3d.__version__} filter_smooth_taubin"
    )


def peer_trimesh(mesh: TriMesh) -> tuple[Timer | None, str]:
    try:
        import trimesh
        from trimesh.smoothing import filter_taubin, laplacian_calculation
    except Exception as exc:
        return None, f"trimesh not available ({type(exc).__name__}: {exc})"
    tm = trimesh.Trimesh(mesh.points.copy(), mesh.faces.copy(), process=False)
    laplacian = laplacian_calculation(tm)  # not timed

    def run() -> float:
        tm.vertices = mesh.points.copy()  # not timed
        start = time.perf_counter()
        filter_taubin(tm, lamb=LAM, nu=-MU, iterations=K, laplacian_operator=laplacian)
        return time.perf_counter() - start

    return run, f"trimesh {trimesh.__version__} filter_taubin"


def peer_pymeshlab(mesh: TriMesh) -> tuple[Timer | None, str]:
    try:
        import pymeshlab
    except Exception as exc:
        return None, f"pymeshlab not available ({type(exc).__name__}: {exc})"

    def run() -> float:
        ms = pymeshlab.MeshSet()  # loading is not timed
        ms.add_mesh(pymeshlab.Mesh(mesh.points, mesh.faces.astype(np.int32)))
        start = time.perf_counter()
        ms.apply_coord_taubin_smoothing(lambda_=LAM, mu=MU, stepsmoothnum=K)
        return time.perf_counter() - start

    version = getattr(pymeshlab, "__version__", "")
    return run, f"pymeshlab {version} apply_coord_taubin_smoothing".replace("  ", " ")


PEERS = (peer_open3d, peer_trimesh, peer_pymeshlab)


# ----------------------------------------------------------------------------- memory
def peak_rss() -> int:
    """This process's peak resident set in bytes (VmHWM: unlike ru_maxrss, not inherited
    from the parent across fork + exec)."""
    try:
        with open("/proc/self/status") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def memory_probe(path: str, weights: str) -> None:
    """Child process: load, build operators, smooth k = 10; print peak RSS as JSON."""
    start = peak_rss()
    data = np.load(path)
    mesh = TriMesh(data["points"], data["faces"])
    after_mesh = peak_rss()
    smooth(mesh, "dual", LAM, MU, K, weights=weights)
    print(json.dumps({"start": start, "after_mesh": after_mesh, "peak": peak_rss()}))


def measure_memory(mesh: TriMesh, weights: str) -> dict[str, int] | None:
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "mesh.npz")
        np.savez(path, points=mesh.points, faces=mesh.faces)
        out = subprocess.run(
            [sys.executable, __file__, "--memory-probe", path, weights],
            capture_output=True,
            text=True,
        )
    if out.returncode != 0:
        print(f"    memory probe failed: {out.stderr.strip().splitlines()[-1:]}")
        return None
    return json.loads(out.stdout)


# ----------------------------------------------------------------------------- report
def headline(mesh: TriMesh, bandwidths: dict[str, float], repeat: int, peers: bool) -> None:
    print(f"\n== {mesh.n_faces:,} faces, {mesh.n_vertices:,} vertices; λ={LAM}, μ={MU}, k={K}")
    for method, weights in (
        ("dual", "uniform"),
        ("dual", "inverse-distance"),
        ("taubin", "uniform"),
    ):
        seconds = prepare(mesh, method, weights)  # type: ignore[arg-type]
        print(f"  build operators ({method}, {weights}, {BACKEND}): {seconds:7.3f} s")
    if BACKEND == "numba":
        prepare(mesh, "dual", "uniform", "numpy")
        prepare(mesh, "taubin", "uniform", "numpy")
    rows = [
        ("dual", "uniform", BACKEND),
        ("dual", "inverse-distance", BACKEND),
        ("taubin", "uniform", BACKEND),
        ("taubin", "inverse-distance", BACKEND),
    ]
    if BACKEND == "numba":
        rows += [("dual", "uniform", "numpy"), ("taubin", "uniform", "numpy")]
    timers: dict[str, Timer] = {}
    for method, weights, backend in rows:
        prepare(mesh, method, weights, backend)  # type: ignore[arg-type]
        timers[f"{method} {weights} {backend}"] = timed(
            lambda m=method, w=weights, b=backend: smooth(mesh, m, LAM, MU, K, weights=w, backend=b)
        )
    engine = _engine(mesh, True, "uniform", BACKEND)
    state = engine.initial(mesh.points)
    scratch = np.empty_like(state)
    timers["iterations alone"] = timed(lambda: engine.iterate(state, scratch, (LAM, MU), K, None))
    labels: dict[str, str] = {}
    if peers:
        for make in PEERS:
            timer, label = make(mesh)
            if timer is None:
                print(f"  {label}")
            else:
                timers[label] = timer
                labels[label] = label
    times = race(timers, repeat)
    ours = {name: times[name] for name in timers if name not in labels}
    print(f"  ours, k iterations incl. B = N_FV P and N_VF B (best of ≥ {repeat}, round-robin):")
    for name, seconds in ours.items():
        print(f"    {name:<36} {seconds:8.4f} s")
    seconds_iter = ours.pop("iterations alone")

    for label, per_pass, total in (
        ("uniform", BYTES_UNIFORM_PASS, ours[f"dual uniform {BACKEND}"]),
        ("inverse-distance", BYTES_WEIGHTED_PASS, ours[f"dual inverse-distance {BACKEND}"]),
    ):
        it_bytes, all_bytes = dual_bytes(mesh, K, per_pass)
        print(
            f"  floor, dual {label}: {2 * per_pass} B/face per λ|μ iteration; k={K}: "
            f"{it_bytes / 1e9:.3f} GB iterations, {all_bytes / 1e9:.3f} GB whole call"
        )
        for name, bw in bandwidths.items():
            iterations = (
                f"iterations alone {seconds_iter:.4f} s = "
                f"{seconds_iter / (it_bytes / bw):.2f}× floor ({it_bytes / bw:.4f} s); "
                if label == "uniform"
                else ""
            )
            print(
                f"    at {bw / 1e9:.1f} GB/s ({name}): {iterations}whole call {total:.4f} s "
                f"= {total / (all_bytes / bw):.2f}× floor ({all_bytes / bw:.4f} s)"
            )

    per_million = 1e6 / mesh.n_faces
    print(
        f"  scaled to 10^6 faces (linear): dual uniform "
        f"{ours[f'dual uniform {BACKEND}'] * per_million:.4f} s, target ≤ 0.1 s"
    )
    if peers:
        print("  peers, same k, same rounds:")
        for label in labels:
            seconds = times[label]
            print(f"    {label:<50} {seconds:8.4f} s")
            for key in (
                f"dual uniform {BACKEND}",
                f"dual inverse-distance {BACKEND}",
                f"taubin uniform {BACKEND}",
                f"taubin inverse-distance {BACKEND}",
            ):
                print(f"      / ours {key:<34} = {seconds / ours[key]:6.1f}×")

    for weights in ("uniform", "inverse-distance"):
        mem = measure_memory(mesh, weights)
        if mem:
            print(
                f"  peak RSS, load + TriMesh + operators + dual {weights} k={K}: "
                f"{mem['peak'] / 2**30:.3f} GiB (after imports {mem['start'] / 2**30:.3f}, "
                f"after TriMesh {mem['after_mesh'] / 2**30:.3f})"
            )


def scaling(sizes: list[int], repeat: int, peers: bool) -> None:
    print(f"\n== growth with size (tori + 1 % flips), k={K}, best of {repeat}")
    columns = ["build ops", f"dual {BACKEND}", "dual numpy", f"taubin {BACKEND}", "Open3D"]
    print("  " + f"{'faces':>10}" + "".join(f"{c:>14}" for c in columns))
    table: dict[str, list[float]] = {c: [] for c in columns}
    faces: list[int] = []
    o3d_ok = peers
    memory_at_million: dict[str, dict[str, int] | None] = {}
    for target in sizes:
        mesh = torus_mesh(target)
        faces.append(mesh.n_faces)
        fresh = TriMesh(mesh.points, mesh.faces)
        start = time.perf_counter()
        prepare(fresh, "dual", "uniform")
        table["build ops"].append(time.perf_counter() - start)
        prepare(fresh, "dual", "uniform", "numpy")
        prepare(fresh, "taubin", "uniform")
        timers = {
            f"dual {BACKEND}": timed(lambda f=fresh: smooth(f, "dual", LAM, MU, K)),
            "dual numpy": timed(lambda f=fresh: smooth(f, "dual", LAM, MU, K, backend="numpy")),
            f"taubin {BACKEND}": timed(lambda f=fresh: smooth(f, "taubin", LAM, MU, K)),
        }
        o3d_timer = peer_open3d(fresh)[0] if o3d_ok else None
        o3d_ok = o3d_ok and o3d_timer is not None
        if o3d_timer is not None:
            timers["Open3D"] = o3d_timer
        times = race(timers, repeat, budget=5.0)
        for name in columns[1:]:
            table[name].append(times.get(name, float("nan")))
        row = "".join(f"{table[c][-1]:14.4f}" for c in columns)
        print(f"  {mesh.n_faces:>10,}" + row)
        if target == 1_000_000:
            memory_at_million = {w: measure_memory(fresh, w) for w in WEIGHTS}
    for weights, mem in memory_at_million.items():
        if mem:
            print(
                f"  peak RSS at {faces[sizes.index(1_000_000)]:,} faces, load + TriMesh + "
                f"operators + dual {weights} k={K}: {mem['peak'] / 2**30:.3f} GiB "
                f"(after TriMesh {mem['after_mesh'] / 2**30:.3f}); target ≤ 1 GB"
            )
    x = np.log(np.array(faces, dtype=float))
    slopes = []
    for c in columns:
        y = np.array(table[c])
        if np.all(np.isfinite(y)):
            slopes.append(f"{c} {np.polyfit(x, np.log(y), 1)[0]:.2f}")
            big = x >= np.log(1e5)
            if big.sum() >= 2:
                slopes[-1] += f" (≥10^5: {np.polyfit(x[big], np.log(y[big]), 1)[0]:.2f})"
    print("  log-log slope: " + "; ".join(slopes))


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--quick", action="store_true", help="small meshes, fewer repeats")
    parser.add_argument("--no-peers", action="store_true", help="skip Open3D, trimesh, pymeshlab")
    parser.add_argument(
        "--only", choices=("headline", "scaling"), help="run one part (default: both)"
    )
    parser.add_argument(
        "--memory-probe", nargs=2, metavar=("NPZ", "WEIGHTS"), help=argparse.SUPPRESS
    )
    args = parser.parse_args()
    if args.memory_probe:
        memory_probe(*args.memory_probe)
        return
    repeat = 2 if args.quick else 5
    threads = ""
    if kernels.AVAILABLE:
        import numba

        threads = f", {numba.get_num_threads()} threads, numba {numba.__version__}"
    print(f"backend: {BACKEND}{threads}; numpy {np.__version__}; {os.cpu_count()} CPUs")
    print(
        f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())} "
        "(other work on the machine slows the 2-thread kernels most)"
    )
    bws = bandwidth(128 * 2**20 if args.quick else 512 * 2**20)
    for name, value in bws.items():
        print(f"bandwidth ({name}, read + write): {value / 1e9:.1f} GB/s")
    if args.only != "scaling":
        start = time.perf_counter()
        mesh = (
            sphere_mesh()
            if not args.quick
            else generators.random_edge_flips(
                generators.subdivide(generators.icosphere(5), 1), 0.01
            )
        )
        print(f"built the test mesh in {time.perf_counter() - start:.1f} s")
        headline(mesh, bws, repeat, not args.no_peers)
    if args.only != "headline":
        sizes = (
            [10_000, 30_000, 100_000]
            if args.quick
            else [10_000, 30_000, 100_000, 300_000, 1_000_000, 2_000_000]
        )
        scaling(sizes, 2 if args.quick else 3, not args.no_peers)
    print(f"\nload average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
