"""``mesh-duality export-html``: one offline page, opened in a real headless Chromium.

The browser runs in a network namespace of its own (``unshare -n``: no network at all),
loads the file, and its screenshot is classified by Table 1 colour. The expected
proportions come from an independent renderer: VTK's own off-screen render of the same
scene (OpenGL through EGL, not vtk.js through WebGL), and from the class counts of the
mesh (the cow has no yellow face and 2 black ones; the icosphere only cyan and blue).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess

import numpy as np
import pytest
from PIL import Image

from mesh_duality.app.assets import asset_path
from mesh_duality.app.cli import main
from mesh_duality.app.share import web_page
from mesh_duality.core import generators as g
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.io import read_mesh

BROWSERS = ("chromium-headless-shell", "chromium", "chromium-browser")
COLOURS = {"yellow": (1, 1, 0), "cyan": (0, 1, 1), "blue": (0, 0, 1), "red": (1, 0, 0)}


def browser() -> str:
    for name in BROWSERS:
        path = shutil.which(name)
        if path:
            return path
    pytest.skip(
        "no headless Chromium (scripts/setup.sh installs Debian's chromium-headless-shell; "
        "it could not be installed here)"
    )


def offline_prefix() -> list[str]:
    """``unshare -n`` (a network namespace with no interface up) where it works."""
    unshare = shutil.which("unshare")
    if unshare and subprocess.run([unshare, "-n", "true"], capture_output=True).returncode == 0:
        return [unshare, "-n"]
    pytest.skip("cannot take the network away from the browser (unshare -n is not permitted)")


def screenshot(page, out, size=(1200, 700)) -> np.ndarray:
    command = [
        *offline_prefix(), browser(), "--headless", "--no-sandbox", "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader", "--hide-scrollbars", f"--window-size={size[0]},{size[1]}",
        "--virtual-time-budget=8000", f"--screenshot={out}", page.as_uri(),
    ]  # fmt: skip
    subprocess.run(command, capture_output=True, timeout=120, check=True)
    return np.asarray(Image.open(out).convert("RGB"))


def class_fractions(image: np.ndarray) -> dict[str, float]:
    """Share of each Table 1 hue among the clearly coloured pixels (shading only darkens a
    colour: dividing by the brightest channel gives its hue back)."""
    f = image.astype(np.float64)
    top = f.max(axis=2)
    lit = top > 60
    hue = f[lit] / top[lit][:, None]
    counts = {}
    for name, rgb in COLOURS.items():
        counts[name] = int((np.abs(hue - np.array(rgb)).max(axis=1) < 0.3).sum())
    total = max(sum(counts.values()), 1)
    return {name: n / total for name, n in counts.items()} | {"_pixels": total}


def test_page_is_offline_and_renders_table1_colours_as_vtk_does(tmp_path, capsys):
    cow = asset_path("cow.off")
    page = tmp_path / "cow.html"
    assert main(["export-html", str(cow), "-o", str(page), "--view", "dual", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    text = page.read_text(encoding="utf-8")
    assert report["bytes"] == page.stat().st_size
    # self-contained: no script, style sheet or image is fetched from anywhere
    assert not re.search(r"""<(script|link|img|iframe)[^>]+(src|href)=["']?(https?:)?//""", text)
    shot = screenshot(page, tmp_path / "shot.png")
    seen = class_fractions(shot)
    # the same scene through VTK's off-screen OpenGL window, at the page's window size
    mesh = read_mesh(cow)
    pl = web_page._scene(mesh, dual_mesh(mesh), "dual")
    try:
        reference = class_fractions(pl.screenshot(return_img=True)[..., :3])
    finally:
        pl.close()
    assert seen["_pixels"] > 0.04 * 1200 * 700  # the dual fills a good part of the window
    assert seen["yellow"] < 0.01  # the cow has no yellow class (k = 1)
    for name in ("cyan", "blue", "red"):
        assert reference[name] > 0.05
        assert abs(seen[name] - reference[name]) < 0.25 * reference[name] + 0.02, (
            name,
            seen,
            reference,
        )
    # the legend is drawn over the canvas (dark text on its light box, top left)
    assert shot[10:150, 10:480].min() < 60


def test_icosphere_page_shows_cyan_pentagons_among_blue_hexagons(tmp_path):
    page = tmp_path / "ico.html"
    web_page.write_page(g.icosphere(2), page, "dual", "icosphere")
    seen = class_fractions(screenshot(page, tmp_path / "ico.png"))
    # 12 pentagons of valence 5 and 150 hexagons; about half of each is in sight
    assert seen["red"] < 0.005 and seen["yellow"] < 0.005
    assert 0.02 < seen["cyan"] < 0.15 and seen["blue"] > 0.85


def test_too_large_and_bad_requests_exit_with_one_line(tmp_path, capsys, monkeypatch):
    page = tmp_path / "x.html"
    assert main(["export-html", "icosphere:2", "-o", str(tmp_path / "x.png")]) == 3
    assert ".html" in capsys.readouterr().err
    monkeypatch.setattr(web_page, "MAX_FACES", 100)
    assert main(["export-html", "icosphere:2", "-o", str(page)]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "320 faces is above the web page's limit of 100" in err[0]
    assert not page.exists() and not list(tmp_path.iterdir())
