"""Sharing, timed as a user runs it: ``mesh-duality animate`` and ``export-html`` end to end.

    python benchmarks/bench_share.py                 # the cow and a 10^5-face cow
    python benchmarks/bench_share.py --frames 60     # frames of each animation (default 60)
    python benchmarks/bench_share.py --html-only     # the web page alone

Each figure is a whole process (``/usr/bin/time -f '%e %M'``: wall seconds and peak RSS),
with no display (VTK's EGL path). Peers, run interleaved with ours in the same loop:

- animations: a bare pyvista script rendering the same number of frames of the same mesh
  (one actor, the whole mesh, no header or colour bar) off-screen and piping them to the
  same ffmpeg (imageio-ffmpeg): the floor any off-screen movie of this mesh costs;
- the web page: Chromium's first render, timed from launch to its screenshot, against the
  same Chromium screenshotting an empty page (the browser's own start-up).

Prints one line per measurement and the ratios; the CPU is named.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import cpu_name

ROOT = Path(__file__).resolve().parent.parent
TIME = "/usr/bin/time"

PEER = textwrap.dedent(
    """
    import sys, numpy as np, pyvista as pv, imageio_ffmpeg, os
    os.environ["VTK_DEFAULT_OPENGL_WINDOW"] = "vtkEGLRenderWindow"
    from mesh_duality.core.io import read_mesh
    m = read_mesh(sys.argv[1]); n = int(sys.argv[3])
    poly = pv.PolyData.from_regular_faces(np.asarray(m.points), np.asarray(m.faces))
    pl = pv.Plotter(off_screen=True, window_size=[960, 540])
    pl.add_mesh(poly, color="#4a90c2")
    w = imageio_ffmpeg.write_frames(sys.argv[2], (960, 540), fps=15, codec="libx264",
                                    pix_fmt_out="yuv420p", quality=8, macro_block_size=2)
    w.send(None)
    for i in range(n):
        pl.camera.azimuth = 360.0 * i / n
        pl.render()
        w.send(np.ascontiguousarray(pl.screenshot(return_img=True)[..., :3]))
    w.close()
    """
)


def env() -> dict[str, str]:
    e = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    e["PYTHONPATH"] = str(ROOT) + os.pathsep + e.get("PYTHONPATH", "")
    return e


def timed(argv: list[str]) -> tuple[float, float]:
    """(wall seconds, peak RSS MB) of one process."""
    result = subprocess.run(
        [TIME, "-f", "%e %M", *argv], capture_output=True, text=True, env=env(), cwd=ROOT
    )
    if result.returncode != 0:
        raise SystemExit(f"failed: {' '.join(argv)}\n{result.stderr[-2000:]}")
    seconds, kb = result.stderr.strip().splitlines()[-1].split()
    return float(seconds), int(kb) / 1024.0


def browser() -> str | None:
    return next(
        (p for n in ("chromium-headless-shell", "chromium") if (p := shutil.which(n))), None
    )


def chromium(page: Path, shot: Path) -> float:
    command = [
        browser() or "chromium", "--headless", "--no-sandbox", "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader", "--window-size=1200,700", "--virtual-time-budget=8000",
        f"--screenshot={shot}", page.as_uri(),
    ]  # fmt: skip
    return timed(command)[0]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--frames", type=int, default=60)
    parser.add_argument("--html-only", action="store_true", help="only the web page's figures")
    args = parser.parse_args()
    py = sys.executable
    print(f"CPU: {cpu_name()}")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        big = out / "cow-93k.npz"  # the cow ×16 (92,864 faces) with flips: seeds for eq. (4)
        subprocess.run(
            [py, "-m", "mesh_duality.app.cli", "generate", "assets/cow.off", "--subdivide", "2",
             "--flip", "0.01", "-o", str(big)],
            check=True, env=env(), cwd=ROOT, capture_output=True,
        )  # fmt: skip
        seconds = args.frames / 15.0
        for name, mesh in (("cow 5,804 faces", "assets/cow.off"), ("cow 92,864 faces", big)):
            for kind in () if args.html_only else ("reconstruction", "smoothing", "noise"):
                ours = timed(
                    [py, "-m", "mesh_duality.app.cli", "animate", kind, str(mesh), "-o",
                     str(out / f"{kind}.mp4"), "--fps", "15", "--seconds", f"{seconds:g}"]
                )  # fmt: skip
                peer = timed([py, "-c", PEER, str(mesh), str(out / "peer.mp4"), str(args.frames)])
                print(
                    f"animate {kind:14s} {name}: {ours[0]:6.1f} s {ours[1]:6.0f} MB | bare "
                    f"pyvista movie {peer[0]:5.1f} s {peer[1]:5.0f} MB | ratio "
                    f"{ours[0] / peer[0]:.2f}"
                )
            page = out / "page.html"
            secs, mb = timed(
                [py, "-m", "mesh_duality.app.cli", "export-html", str(mesh), "-o", str(page)]
            )
            size = page.stat().st_size / 1e6
            if browser():
                blank = out / "blank.html"
                blank.write_text("<html><body></body></html>")
                first = chromium(page, out / "shot.png")
                empty = chromium(blank, out / "blank.png")
                shown = f"Chromium to screenshot {first:.1f} s, empty page {empty:.1f} s"
            else:
                shown = "no Chromium"
            print(f"export-html both {name}: {secs:.1f} s {mb:.0f} MB, {size:.1f} MB file; {shown}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
