"""Saving and opening a 10⁶-face mesh in each format, against trimesh and Open3D.

    python benchmarks/bench_file_formats.py [--repeat 3] [--mesh M.ply] [--formats off,stl]

For each format, one child process per tool and run, interleaved (ours, trimesh, Open3D,
ours, …): **save** reads the binary PLY (untimed) and writes it in the format; **open**
reads the file that tool saved. Each child prints the seconds of the save or open call
alone; the process's wall time (start-up, imports and the untimed read included) is
printed beside it. Opening means what each library's reader does by default with a mesh
file: ours ``core.io.read_polygons`` (the rows as written; STL's corners joined into
vertices), trimesh ``trimesh.load(..., process=False)`` except for STL, where trimesh's
default load is the one that joins corners (``process=True``: it also merges vertices of
every format, which is why it is not used for the others), Open3D
``read_triangle_mesh`` (joins STL corners). The mesh is the cow subdivided 4× with 1 %
of its edges flipped (1,485,824 faces, made once in the temporary folder) or ``--mesh``.
What each writes differs: ours 17 significant digits in text (read back bit for bit),
Open3D 10 decimals, trimesh 8; STL is float32 for all. Medians, every run, the CPU.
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

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from _common import cpu_name  # noqa: E402
from bench_huge_pages import big_mesh  # noqa: E402

FORMATS = ("off", "obj", "ply", "stl")
SAVE = {
    "mesh-duality": (
        "import warnings; warnings.simplefilter('ignore')\n"
        "from mesh_duality.app.huge_pages import avoid_compaction_stalls\n"
        "avoid_compaction_stalls()\n"
        "from mesh_duality.core.io import read_polygons, write_polygons\n"
        "mesh = read_polygons(SOURCE)\n"
        "start = time.perf_counter(); write_polygons(TARGET, mesh)\n"
    ),
    "trimesh": (
        "import trimesh\n"
        "mesh = trimesh.load(SOURCE, process=False)\n"
        "start = time.perf_counter(); mesh.export(TARGET)\n"
    ),
    "open3d": (
        "import open3d\n"
        "mesh = open3d.io.read_triangle_mesh(SOURCE)\n"
        "mesh.compute_triangle_normals()  # (STL stores them)\n"
        "start = time.perf_counter()\n"
        "open3d.io.write_triangle_mesh(TARGET, mesh, write_vertex_normals=False)\n"
    ),
}
OPEN = {
    "mesh-duality": (
        "from mesh_duality.app.huge_pages import avoid_compaction_stalls\n"
        "avoid_compaction_stalls()\n"
        "from mesh_duality.core.io import read_polygons\n"
        "start = time.perf_counter(); read_polygons(TARGET)\n"
    ),
    "trimesh": (
        "import trimesh\n"
        "start = time.perf_counter()\n"
        "trimesh.load(TARGET, process=TARGET.endswith('.stl'))\n"
    ),
    "open3d": (
        "import open3d\nstart = time.perf_counter(); open3d.io.read_triangle_mesh(TARGET)\n"
    ),
}
MODULE = {"mesh-duality": "core", "trimesh": "trimesh", "open3d": "open3d"}


def child(body: str, source: Path, target: Path) -> tuple[float, float]:
    """(seconds of the timed call, wall seconds of the process) of one child."""
    code = f"import time\nSOURCE, TARGET = {str(source)!r}, {str(target)!r}\n{body}"
    code += "print(time.perf_counter() - start)\n"
    started = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=False
    )
    wall = time.perf_counter() - started
    if done.returncode != 0:
        raise RuntimeError(done.stderr.strip().splitlines()[-1])
    return float(done.stdout.strip().splitlines()[-1]), wall


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--mesh", type=Path, default=None)
    parser.add_argument("--formats", default=",".join(FORMATS))
    args = parser.parse_args(argv)
    folder = Path(tempfile.mkdtemp(prefix="mesh-duality-formats-"))
    source = args.mesh or big_mesh(Path(tempfile.gettempdir()))
    tools = [t for t in SAVE if importlib.util.find_spec(MODULE[t]) is not None]
    missing = sorted(set(SAVE) - set(tools))
    print(f"CPU: {cpu_name()}; {source.name}; {args.repeat} runs each, interleaved")
    if missing:
        print(f"not installed (the bench extra): {', '.join(missing)}: skipped")
    for fmt in args.formats.split(","):
        for job, bodies in (("save", SAVE), ("open", OPEN)):
            runs: dict[str, list[tuple[float, float]]] = {t: [] for t in tools}
            for _ in range(args.repeat):
                for tool in tools:
                    target = folder / f"{tool}.{fmt}"
                    try:
                        runs[tool].append(child(bodies[tool], source, target))
                    except RuntimeError as exc:
                        runs[tool].append((float("nan"), float("nan")))
                        print(f"  {tool} {job} .{fmt} failed: {exc}")
            ours = statistics.median(r[0] for r in runs["mesh-duality"])
            for tool in tools:
                calls = [r[0] for r in runs[tool]]
                walls = [r[1] for r in runs[tool]]
                median = statistics.median(calls)
                ratio = "" if tool == "mesh-duality" else f"  (ours/{tool} {ours / median:.2f}x)"
                listed = ", ".join(f"{t:.2f}" for t in calls)
                print(
                    f"{job} .{fmt:3s} {tool:12s} call {median:5.2f} s [{listed}]; "
                    f"process {statistics.median(walls):5.2f} s{ratio}"
                )
    for path in folder.iterdir():
        path.unlink()
    folder.rmdir()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
