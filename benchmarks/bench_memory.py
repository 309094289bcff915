"""Peak memory of every command as a whole process, beside Open3D and trimesh doing the same job.

    python benchmarks/bench_memory.py               # cow ×4², ×4⁴ + flips: 92,864, 1,485,824 faces
    python benchmarks/bench_memory.py --large       # also cow ×4⁵ + 1 % flips (5,943,296 faces)
    python benchmarks/bench_memory.py --repeat 3    # medians of 3 interleaved rounds
    python benchmarks/bench_memory.py --only smooth # one command (and its peer)

Each job is a fresh child process, measured as a user runs it (``mesh-duality info M``,
``/usr/bin/time -f %M``): its peak resident memory is the child's own ``ru_maxrss``
(``os.wait4``), so this process's size does not count. The meshes are made by ``mesh-duality
generate assets/cow.off --subdivide L --flip 0.01 --seed 0`` (the flips give eq. (4) its
odd–odd seeds, so ``reconstruct`` takes its full path), and that generation is itself the
``generate`` job. Within a round the jobs of one size alternate ours and the peers', so the
load of other jobs on the machine moves them alike.

The peers, on the same binary PLY file:

* ``open3d smooth``: ``read_triangle_mesh`` + ``filter_smooth_taubin(10)`` +
  ``write_triangle_mesh``, the job of ``smooth --method dual -o`` (10 iterations);
* ``trimesh smooth``: ``load(process=False)`` + ``smoothing.filter_taubin(iterations=10)`` +
  ``export``;
* ``trimesh info``: ``load(process=False)`` + Euler number, watertightness and winding
  consistency, the job of ``info``.

Printed per job and size: peak MiB, bytes per face, the ratio to Open3D's smoothing (for
``smooth``) or to trimesh's (the ``info`` job to trimesh's ``info``), and the log–log slope
of memory against faces between the two largest sizes (1 is linear; below 1, the fixed cost
of the interpreter and libraries still weighs). The CPU and the machine's memory are named.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from _common import cpu_name

ROOT = Path(__file__).resolve().parent.parent
CLI = [sys.executable, "-m", "mesh_duality.app.cli"]
COW = ROOT / "assets" / "cow.off"

OPEN3D_SMOOTH = """
import sys, open3d as o3d
mesh = o3d.io.read_triangle_mesh(sys.argv[1])
mesh = mesh.filter_smooth_taubin(number_of_iterations=10)
o3d.io.write_triangle_mesh(sys.argv[2], mesh)
"""
TRIMESH_SMOOTH = """
import sys, trimesh
mesh = trimesh.load(sys.argv[1], process=False)
trimesh.smoothing.filter_taubin(mesh, iterations=10)
mesh.export(sys.argv[2])
"""
TRIMESH_INFO = """
import sys, trimesh
mesh = trimesh.load(sys.argv[1], process=False)
print(mesh.euler_number, mesh.is_watertight, mesh.is_winding_consistent)
"""


def generate_argv(levels: int, out: Path) -> list[str]:
    return [
        *CLI,
        "generate",
        str(COW),
        "--subdivide",
        str(levels),
        "--flip",
        "0.01",
        "--seed",
        "0",
        "-o",
        str(out),
    ]


def jobs(mesh: Path, folder: Path, levels: int) -> dict[str, list[str]]:
    """The command lines of every job on ``mesh`` (ours, then the peers')."""
    out = str(folder / "out.ply")
    peer = [sys.executable, "-c"]
    return {
        "info": [*CLI, "info", "--json", str(mesh)],
        "dual -o": [*CLI, "dual", "-o", str(folder / "dual.ply"), str(mesh)],
        "smooth --method dual": [*CLI, "smooth", "--method", "dual", "-o", out, str(mesh)],
        "reconstruct": [*CLI, "reconstruct", "--method", "auto", "--json", str(mesh)],
        "noise": [*CLI, "noise", "--json", str(mesh)],
        "repair": [*CLI, "repair", "-o", out, str(mesh)],
        "generate": generate_argv(levels, folder / "generated.ply"),
        "open3d smooth": [*peer, OPEN3D_SMOOTH, str(mesh), out],
        "trimesh smooth": [*peer, TRIMESH_SMOOTH, str(mesh), out],
        "trimesh info": [*peer, TRIMESH_INFO, str(mesh)],
    }


PEER_OF = {"smooth --method dual": "open3d smooth", "info": "trimesh info"}


def selected(name: str, only: list[str]) -> bool:
    """Whether job ``name`` is asked for by ``--only`` (a job, or the peer of one)."""
    wanted = [job for job in PEER_OF if any(job.startswith(o) for o in only)]
    return any(name.startswith(o) for o in only) or name in {PEER_OF[j] for j in wanted}


def peak_mib(argv: list[str]) -> float:
    """Peak RSS (MiB) of one child process; raises if it fails."""
    child = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(child.pid, 0)
    stderr = child.stderr.read().decode(errors="replace") if child.stderr else ""
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(f"{' '.join(argv[:4])} … failed: {stderr[-400:]}")
    return usage.ru_maxrss / 1024.0


def memory_total() -> str:
    for line in Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemTotal:"):
            return f"{int(line.split()[1]) / 2**20:.1f} GiB"
    return "unknown"  # pragma: no cover - not Linux


def available(name: str) -> bool:
    code = f"import {name}"
    return subprocess.run([sys.executable, "-c", code], capture_output=True).returncode == 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--large", action="store_true", help="also cow ×4⁵ (5.9M faces)")
    parser.add_argument("--repeat", type=int, default=1, help="interleaved rounds (medians)")
    parser.add_argument("--only", action="append", help="only jobs starting with this")
    args = parser.parse_args()
    levels = [2, 4, 5] if args.large else [2, 4]
    print(f"CPU: {cpu_name()} ({os.cpu_count()} cores), memory {memory_total()}")
    have = {"open3d": available("open3d"), "trimesh": available("trimesh")}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        meshes: dict[int, tuple[Path, int]] = {}
        for level in levels:
            path = folder / f"cow{level}.ply"
            subprocess.run(generate_argv(level, path), check=True, stdout=subprocess.DEVNULL)
            meshes[level] = (path, 5804 * 4**level)
        peaks: dict[tuple[str, int], list[float]] = {}
        for _ in range(args.repeat):
            for level in levels:
                path, _faces = meshes[level]
                for name, argv in jobs(path, folder, level).items():
                    if args.only and not selected(name, args.only):
                        continue
                    if name.split()[0] in have and not have[name.split()[0]]:
                        continue
                    peaks.setdefault((name, level), []).append(peak_mib(argv))
    names = list(dict.fromkeys(name for name, _ in peaks))
    heads = "".join(f" | {meshes[lv][1]:>9,} faces" for lv in levels)
    print(f"\n{'job':<22}{heads} | slope")
    print(f"{'':<22}" + " | MiB  B/face (ratio)" * len(levels))
    for name in names:
        cells = []
        values = {}
        for level in levels:
            runs = peaks.get((name, level))
            if not runs:
                cells.append(f" | {'—':>15}")
                continue
            mib = statistics.median(runs)
            values[level] = mib
            per_face = mib * 2**20 / meshes[level][1]
            ratio = ""
            peer = PEER_OF.get(name)
            if peer and (peer, level) in peaks:
                ratio = f" ({mib / statistics.median(peaks[(peer, level)]):.2f}×)"
            cells.append(f" | {mib:6.0f} {per_face:5.0f}{ratio}")
        slope = ""
        if len(values) >= 2:
            (a, ma), (b, mb) = sorted(values.items())[-2:]
            slope = f"{math.log(mb / ma) / math.log(meshes[b][1] / meshes[a][1]):.2f}"
        print(f"{name:<22}{''.join(cells)} | {slope}")
    print(
        "\nratio: to open3d smooth (read + Taubin k = 10 + write) for smooth, to trimesh info "
        "for info; B/face = peak bytes / faces"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
