"""Triangulating a polygon file whose polygons are mostly non-convex: ``core.mesh_repair``'s ear
clipping of many small polygons at once against one polygon at a time.

    python benchmarks/bench_repair_polygons.py [--polygons 100000] [--repeat 3]

Makes an OFF file (once, in the temporary folder) of ``--polygons`` separate flat
polygons, each with corners around a centre at random radii (star-shaped: simple, and
non-convex for most of them; sizes 4 to 8, three in four of them quads), then prints,
interleaved (A B A B …) and with the CPU's name:

- in this process, the triangulation step (``core.mesh_repair._triangulate``) with small
  polygons clipped together (A) and, for comparison, with every polygon clipped alone
  (B: :data:`core.mesh_repair.BATCH_SIZE_MAX` set to 0, the way every polygon was clipped
  before);
- ``mesh-duality repair FILE -o OUT`` as a whole process, and the triangles it wrote;
- what trimesh and Open3D make of the same file (the ``bench`` extra), once each: the
  triangles they read, or their last line of error.
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from _common import cpu_name  # noqa: E402
from bench_wholejob import run_process  # noqa: E402

ENTRY = "import sys; from mesh_duality.app.cli import console_main; console_main()"
PEERS = {
    "trimesh": "import trimesh; print(len(trimesh.load({path!r}).faces), 'triangles')",
    "open3d": (
        "import open3d; print(len(open3d.io.read_triangle_mesh({path!r}).triangles), 'triangles')"
    ),
}
"""The peers' readers on the same file, each printing the triangles it made (they fan
polygons; whether they can read the file at all is the point)."""
SIZES = (4, 4, 4, 4, 4, 4, 5, 6, 7, 8, 4, 4)
"""Corner counts drawn from (three in four polygons are quads)."""


def polygon_file(folder: Path, count: int, seed: int = 0) -> Path:
    """An ASCII OFF file of ``count`` star-shaped polygons in the plane z = 0, apart."""
    path = folder / f"mesh-duality-bench-star-polygons-{count}.off"
    if path.exists():
        return path
    rng = np.random.default_rng(seed)
    sizes = rng.choice(SIZES, count)
    corner = np.arange(sizes.sum()) - np.repeat(np.cumsum(sizes) - sizes, sizes)
    k = np.repeat(sizes, sizes)
    angle = 2 * np.pi * (corner + rng.uniform(0, 0.8, k.shape[0])) / k  # gaps < pi
    radius = rng.uniform(0.05, 1.0, k.shape[0])
    side = int(np.ceil(np.sqrt(count)))
    centre = np.repeat(np.arange(count), sizes)
    x = radius * np.cos(angle) + 3.0 * (centre % side)
    y = radius * np.sin(angle) + 3.0 * (centre // side)
    lines = [f"OFF\n{k.shape[0]} {count} 0\n"]
    lines += [f"{a:.9g} {b:.9g} 0\n" for a, b in zip(x, y, strict=True)]
    start = 0
    for n in sizes:
        lines.append(f"{n} " + " ".join(map(str, range(start, start + n))) + "\n")
        start += n
    path.write_text("".join(lines))
    return path


def triangulation_seconds(path: Path, batch_size_max: int) -> float:
    """Seconds of ``core.mesh_repair._triangulate`` on the file's polygons."""
    from mesh_duality.core import mesh_repair as repair
    from mesh_duality.core.io import read_polygons

    polygons = read_polygons(path)
    offsets, indices = repair._as_csr(polygons.faces)
    points = np.asarray(polygons.points, dtype=float)
    saved = repair.BATCH_SIZE_MAX
    repair.BATCH_SIZE_MAX = batch_size_max
    try:
        start = time.perf_counter()
        repair._triangulate(points, offsets, indices)
        return time.perf_counter() - start
    finally:
        repair.BATCH_SIZE_MAX = saved


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--polygons", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    folder = Path(tempfile.gettempdir())
    path = polygon_file(folder, args.polygons)
    print(f"CPU: {cpu_name()}; {path.name}: {args.polygons:,} polygons; {args.repeat} runs")

    runs: dict[str, list[float]] = {"together": [], "alone": []}
    for _ in range(args.repeat):
        runs["together"].append(triangulation_seconds(path, 32))
        runs["alone"].append(triangulation_seconds(path, 0))
    for name, label in (("together", "small polygons together"), ("alone", "one at a time")):
        times = ", ".join(f"{t:.2f}" for t in runs[name])
        print(f"triangulation, {label}: median {statistics.median(runs[name]):.2f} s [{times}]")
    ratio = statistics.median(runs["alone"]) / statistics.median(runs["together"])
    print(f"  together is {ratio:.1f}x faster")

    out = folder / "mesh-duality-bench-star-polygons-out.off"
    repair = [sys.executable, "-c", ENTRY, "repair", str(path), "-o", str(out)]
    times = [run_process(repair)[0] for _ in range(args.repeat)]
    listed = ", ".join(f"{t:.2f}" for t in times)
    print(
        f"mesh-duality repair (whole process): median {statistics.median(times):.2f} s [{listed}]"
    )
    from mesh_duality.core.io import read_mesh

    expected = read_mesh(out).n_faces
    print(f"  wrote {expected:,} triangles (each polygon of k corners: k - 2)")
    out.unlink(missing_ok=True)
    for name, code in PEERS.items():
        if importlib.util.find_spec(name) is None:
            print(f"{name} not installed (the bench extra): skipped")
            continue
        start = time.perf_counter()
        done = subprocess.run(
            [sys.executable, "-c", code.format(path=str(path))], capture_output=True, text=True
        )
        seconds = time.perf_counter() - start
        last = (done.stdout.strip() or done.stderr.strip() or "no output").splitlines()[-1]
        print(f"{name} reading the same file: {seconds:.2f} s, {last[:160]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
