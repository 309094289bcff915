"""Screenshots of what the sharing commands make, from the project's own code.

    python screenshots/make_share_screenshots.py

- ``share-reconstruction.png``, ``share-smoothing.png``, ``share-noise.png``: the first,
  middle and last frames of ``mesh-duality animate KIND assets/cow.off`` (960×540 frames,
  the frames the encoder is given), stacked;
- ``share-web-page.png``: ``mesh-duality export-html assets/cow.off`` opened offline in
  headless Chromium (its own screenshot, network namespace of its own).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def main() -> int:
    from mesh_duality.app.share.animation import BUILDERS
    from mesh_duality.app.share.web_page import write_page
    from mesh_duality.core.io import read_mesh

    cow = read_mesh(ROOT / "assets" / "cow.off")
    for kind, build in BUILDERS.items():
        anim = build(cow, size=(960, 540), fps=15)
        try:
            picks = (0, anim.n_frames // 2, anim.n_frames - 1)
            strip = np.concatenate([anim.frame(i) for i in picks], axis=0)
        finally:
            anim.close()
        Image.fromarray(strip).save(HERE / f"share-{kind}.png", optimize=True)
        print(f"wrote screenshots/share-{kind}.png (frames {picks} of {anim.n_frames})")
    browser = shutil.which("chromium-headless-shell") or shutil.which("chromium")
    if browser is None:
        print("no Chromium: share-web-page.png not made", file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        page = write_page(cow, Path(tmp) / "cow.html", "both", "cow")
        subprocess.run(
            ["unshare", "-n", browser, "--headless", "--no-sandbox", "--use-angle=swiftshader",
             "--enable-unsafe-swiftshader", "--hide-scrollbars", "--window-size=1200,700",
             "--virtual-time-budget=8000", f"--screenshot={HERE / 'share-web-page.png'}",
             page.as_uri()],
            check=True, capture_output=True, timeout=120,
        )  # fmt: skip
    print("wrote screenshots/share-web-page.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
