"""The whole figure set on the default assets, timed: ``mesh-duality figures`` end to end.

    python benchmarks/bench_figures.py              # one cold run in a fresh process
    python benchmarks/bench_figures.py --repeat 3   # best of three (fresh process each)
    python benchmarks/bench_figures.py --out DIR    # keep the output

Each run is a fresh ``python -m app.cli figures --out DIR`` with DISPLAY removed (VTK's EGL
path), so interpreter start-up, imports, reading and subdividing the meshes, every
computation, every render, plot, CSV and the manifest are in the time. Prints the
wall-clock seconds of each run, the best, and the per-figure seconds of the best run from
its manifest. The target is 60 s on a 2-core machine.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGET_SECONDS = 60.0


def one_run(out: Path) -> tuple[float, dict]:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    start = time.perf_counter()
    result = subprocess.run(
        [sys.executable, "-m", "mesh_duality.app.cli", "figures", "--out", str(out)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
    )
    seconds = time.perf_counter() - start
    if result.returncode != 0:
        sys.exit(f"figures failed ({result.returncode}):\n{result.stderr}")
    return seconds, json.loads((out / "manifest.json").read_text())


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--out", type=Path, default=None, help="keep the output here")
    args = parser.parse_args()
    runs: list[tuple[float, dict]] = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(max(1, args.repeat)):
            out = args.out if args.out is not None else Path(tmp) / f"run{i}"
            seconds, manifest = one_run(out)
            runs.append((seconds, manifest))
            print(f"run {i + 1}: {seconds:.1f} s wall clock ({len(manifest['files'])} files)")
    best, manifest = min(runs, key=lambda r: r[0])
    print(f"cpus: {os.cpu_count()}, renderer: {manifest['renderer']}")
    for name, figure in manifest["figures"].items():
        mesh = figure["mesh"]
        print(
            f"  {name:7s} {figure['seconds']:6.2f} s  {mesh['name']} {mesh['derivation']}".rstrip()
        )
    verdict = "within" if best <= TARGET_SECONDS else "OVER"
    print(
        f"whole set: {best:.1f} s (best of {len(runs)}), {verdict} the "
        f"{TARGET_SECONDS:.0f} s target"
    )
    return 0 if best <= TARGET_SECONDS else 1


if __name__ == "__main__":
    sys.exit(main())
