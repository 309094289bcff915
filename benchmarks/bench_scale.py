"""Scale: a 5-million-face mesh through load, relations, dual, smoothing and repair, in < 8 GB.

    python benchmarks/bench_scale.py                 # camel.off subdivided 4 times: 5,001,216 faces
    python benchmarks/bench_scale.py --levels 3      # 1.25 M faces (quicker)
    python benchmarks/bench_scale.py --json out.json

The mesh is a real one (``assets/camel.off``, 19,536 faces) refined by midpoint subdivision
(``core.generators.subdivide``, 4 levels: × 256) and written to an ``.npz`` in the temporary
directory. A fresh child process then reads it back and runs each stage once, timing it and
measuring its peak resident memory: Linux's ``VmHWM`` is reset before each stage by writing
5 to ``/proc/self/clear_refs``, so each figure is that stage's own high-water mark, with
everything the earlier stages cached still resident (as in an app session). The whole
child's peak (``ru_maxrss``) is checked against the 8 GB budget.

Stages: ``read`` (core.io.read_polygons: the NPZ), ``validate`` (TriMesh: every check of
core.errors, which builds the half-edges and fans), ``relations`` (edges, FF, VF and VV in
fan order, boundary loops, components), ``dual`` (core.dual.dual_mesh), ``smooth operators``
and ``smooth k=10`` (core.smoothing.methods.smooth, dual method, the paper's λ, μ), ``repair``
(core.mesh_repair.repair on the raw arrays: it finds nothing to change, but runs every step).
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
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

BUDGET_BYTES = 8 * 10**9


def _rss_peak_bytes() -> int:
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def _rss_bytes() -> int:
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    return 0


def _reset_peak() -> bool:
    try:
        with open("/proc/self/clear_refs", "w") as fh:
            fh.write("5")
        return True
    except OSError:
        return False


def make_mesh(levels: int, path: Path) -> dict:
    from mesh_duality.core.generators import subdivide
    from mesh_duality.core.io import read_mesh, write_mesh

    start = time.perf_counter()
    mesh = subdivide(read_mesh(ROOT / "assets" / "camel.off"), levels)
    write_mesh(path, mesh)
    return {
        "n_vertices": mesh.n_vertices,
        "n_faces": mesh.n_faces,
        "seconds": time.perf_counter() - start,
        "bytes": path.stat().st_size,
    }


def child(path: str) -> None:
    """Run every stage on ``path`` and print one JSON line of timings and peaks."""
    import numpy as np

    from mesh_duality.core import TriMesh
    from mesh_duality.core.dual import dual_mesh
    from mesh_duality.core.io import read_polygons
    from mesh_duality.core.mesh_repair import repair
    from mesh_duality.core.smoothing.methods import PAPER_LAMBDA, PAPER_MU, prepare, smooth

    stages: list[dict] = []
    state: dict = {}
    resettable = _reset_peak()

    def stage(name: str, fn) -> None:
        _reset_peak()
        before = _rss_bytes()
        start = time.perf_counter()
        fn()
        seconds = time.perf_counter() - start
        stages.append(
            {
                "stage": name,
                "seconds": seconds,
                "peak_rss": _rss_peak_bytes() if resettable else None,
                "rss_before": before,
                "rss_after": _rss_bytes(),
            }
        )

    def read() -> None:
        state["poly"] = read_polygons(path)

    def validate() -> None:
        poly = state.pop("poly")
        state["mesh"] = TriMesh(poly.points, poly.face_indices.reshape(-1, 3))

    def relations() -> None:
        m = state["mesh"]
        _ = (m.edges, m.face_faces, m.vertex_faces, m.vertex_vertices, m.boundary_loops)
        state["chi"] = m.euler_characteristic
        state["components"] = m.n_components

    def dual() -> None:
        state["dual"] = dual_mesh(state["mesh"])

    def operators() -> None:
        prepare(state["mesh"], "dual")

    def smoothing() -> None:
        result = smooth(state["mesh"], "dual", PAPER_LAMBDA, PAPER_MU, 10)
        state["backend"] = result.backend
        state["moved"] = float(np.abs(result.points - state["mesh"].points).max())

    def repairing() -> None:
        m = state["mesh"]
        state["repair_changed"] = repair(m.points, m.faces).report.changed

    for name, fn in (
        ("read", read),
        ("validate", validate),
        ("relations", relations),
        ("dual", dual),
        ("smooth operators", operators),
        ("smooth k=10", smoothing),
        ("repair", repairing),
    ):
        stage(name, fn)
    mesh = state["mesh"]
    print(
        json.dumps(
            {
                "n_vertices": mesh.n_vertices,
                "n_faces": mesh.n_faces,
                "euler_characteristic": state["chi"],
                "components": state["components"],
                "n_dual_faces": state["dual"].n_dual_faces,
                "smoothing_backend": state["backend"],
                "max_smoothing_displacement": state["moved"],
                "repair_changed_anything": state["repair_changed"],
                "stages": stages,
                "peak_rss_total": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
                "per_stage_peaks": resettable,
            }
        )
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--levels", type=int, default=4, help="subdivision levels (default 4)")
    parser.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    parser.add_argument("--child", metavar="NPZ", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        child(args.child)
        return 0
    path = Path(tempfile.gettempdir()) / f"bench_scale_camel_L{args.levels}.npz"
    made = make_mesh(args.levels, path)
    print(
        f"mesh      camel.off subdivided {args.levels}x: {made['n_vertices']:,} vertices, "
        f"{made['n_faces']:,} faces ({made['seconds']:.1f} s to make, "
        f"{made['bytes'] / 1e6:.0f} MB npz at {path})"
    )
    done = subprocess.run(
        [sys.executable, __file__, "--child", str(path)],
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        check=False,
    )
    if done.returncode != 0:
        print(done.stderr, file=sys.stderr)
        return 1
    figures = json.loads(done.stdout.strip().splitlines()[-1])
    print(
        f"checked   chi = {figures['euler_characteristic']}, "
        f"{figures['components']} component(s), {figures['n_dual_faces']:,} dual faces, "
        f"smoothing backend {figures['smoothing_backend']}, repair changed "
        f"{'something' if figures['repair_changed_anything'] else 'nothing'}"
    )
    print(f"{'stage':<18}{'seconds':>9}{'peak RSS (GB)':>15}{'RSS after (GB)':>16}")
    for s in figures["stages"]:
        peak = "n/a" if s["peak_rss"] is None else f"{s['peak_rss'] / 1e9:.2f}"
        print(f"{s['stage']:<18}{s['seconds']:>9.2f}{peak:>15}{s['rss_after'] / 1e9:>16.2f}")
    total = sum(s["seconds"] for s in figures["stages"])
    peak = figures["peak_rss_total"]
    verdict = "within" if peak <= BUDGET_BYTES else "OVER"
    print(f"{'total':<18}{total:>9.2f}{peak / 1e9:>15.2f}   ({verdict} the 8 GB budget)")
    if args.json:
        Path(args.json).write_text(json.dumps({"mesh": made, **figures}, indent=2) + "\n")
    os.unlink(path)
    return 0 if peak <= BUDGET_BYTES else 2


if __name__ == "__main__":
    sys.exit(main())
