"""Time and peak memory of ``claims`` and ``figures`` against the size of the mesh.

    python benchmarks/bench_scaling.py              # cow, ×4, ×16 (+ 1 % flips), 1 round
    python benchmarks/bench_scaling.py --repeat 3   # medians of 3 interleaved rounds
    python benchmarks/bench_scaling.py --refusal    # also the 1,485,824-face size rule

Whole processes as a user runs them (``mesh-duality claims M``, ``mesh-duality figures M
-o DIR``), peak RSS of the child alone (``os.wait4``). The meshes: the shipped cow (5,804
faces), and the cow subdivided once and twice with 1 % of the edges flipped (23,216 and
92,864 faces; the flips give eq. (4) its odd–odd seeds, so every figure and claim takes its
full path). Within a round the sizes alternate, so load from other jobs slows them alike.
Printed per command: seconds and MiB per size, the ratio to the cow, and the log–log slope
of time against faces (1 is linear). ``--refusal`` times the refusal of both commands on
the cow ×4⁴ + 1 % flips (1,485,824 faces, above the 200,000-face size rule).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import cpu_name

ROOT = Path(__file__).resolve().parent.parent
COMMAND = [sys.executable, "-m", "mesh_duality.app.cli"]


def run_process(argv: list[str], expect: int = 0) -> tuple[float, float]:
    """Wall seconds and peak RSS (MiB) of one child process."""
    start = time.perf_counter()
    child = subprocess.Popen(
        argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, close_fds=False
    )
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - start
    code = os.waitstatus_to_exitcode(status)
    stderr = child.stderr.read().decode() if child.stderr else ""
    if code != expect:
        raise RuntimeError(f"{' '.join(argv)} exited {code}: {stderr[-400:]}")
    return seconds, usage.ru_maxrss / 1024.0


def make_meshes(folder: Path, refusal: bool) -> dict[str, Path]:
    """The meshes, made by ``mesh-duality generate`` in child processes (so that this
    process stays small: a child's ``ru_maxrss`` must not start from its parent's)."""
    cow = ROOT / "assets" / "cow.off"
    paths = {"cow": cow}
    for levels in (1, 2, 4) if refusal else (1, 2):
        path = folder / f"cow{levels}.ply"
        subprocess.run(
            [
                *COMMAND,
                "generate",
                str(cow),
                "--subdivide",
                str(levels),
                "--flip",
                "0.01",
                "--seed",
                "0",
                "-o",
                str(path),
            ],
            check=True,
            stdout=subprocess.DEVNULL,
        )
        paths[f"cow x{4**levels}"] = path
    return paths


def n_faces(path: Path) -> int:
    from mesh_duality.core.io import claimed_face_count

    return int(claimed_face_count(path) or 0)


def jobs(path: Path, out: Path) -> dict[str, list[str]]:
    return {
        "claims": [*COMMAND, "claims", str(path)],
        "figures": [*COMMAND, "figures", str(path), "-o", str(out)],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--refusal", action="store_true")
    args = parser.parse_args()
    print(f"CPU: {cpu_name()}; {os.cpu_count()} logical cores; load {os.getloadavg()[0]:.1f}")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        paths = make_meshes(folder, args.refusal)
        sizes = {name: n_faces(path) for name, path in paths.items()}
        measured = [name for name in paths if name != "cow x256"]
        runs: dict[tuple[str, str], list[tuple[float, float]]] = {}
        for _ in range(args.repeat):
            for command in ("claims", "figures"):
                for name in measured:
                    argv = jobs(paths[name], folder / "figs")[command]
                    runs.setdefault((command, name), []).append(run_process(argv))
                    s, mib = runs[(command, name)][-1]
                    print(f"  {command} {name}: {s:.1f} s, {mib:.0f} MiB", flush=True)
        print(f"\n{'command':<9}{'mesh':<10}{'faces':>9}{'s':>9}{'× cow':>8}{'MiB':>8}")
        for command in ("claims", "figures"):
            base = statistics.median(s for s, _ in runs[(command, "cow")])
            for name in measured:
                s = statistics.median(x for x, _ in runs[(command, name)])
                mib = statistics.median(m for _, m in runs[(command, name)])
                print(
                    f"{command:<9}{name:<10}{sizes[name]:>9,}{s:>9.1f}{s / base:>8.1f}{mib:>8.0f}"
                )
            big = statistics.median(s for s, _ in runs[(command, measured[-1])])
            slope = math.log(big / base) / math.log(sizes[measured[-1]] / sizes["cow"])
            print(f"{command}: log–log slope of time against faces, cow → ×16: {slope:.2f}")
        if args.refusal:
            print(f"\nsize rule at {sizes['cow x256']:,} faces (exit status 3 expected):")
            for command, argv in jobs(paths["cow x256"], folder / "figs-big").items():
                s, mib = run_process(argv, expect=3)
                print(f"  {command}: refused in {s:.2f} s, {mib:.0f} MiB")


if __name__ == "__main__":
    main()
