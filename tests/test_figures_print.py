"""``mesh-duality figures`` for print: the composed PDF (vector text), caption files, widths.

One run of Figs. 2, 6, 9 and Table 1 on a small irregular sphere (captions in files), and one
of Fig. 2 with ``--captions burn``. The PDFs are read with a few lines of parsing (their
streams are zlib; matplotlib writes Type 42 text as 2-byte codes, UTF-16 for DejaVu Sans'
characters), no PDF library: what a preflight would see, text operators and embedded images.
"""

from __future__ import annotations

import json
import re
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from mesh_duality.app.cli import main
from mesh_duality.core import generators as g
from mesh_duality.core.io import write_mesh

SIZE = "240x180"
FIGURES = "fig2,fig6,fig9,table1"
MM = 25.4
LABELS = {"fig2": "Figure 2.", "fig6": "Figure 6.", "fig9": "Figure 9.", "table1": "Table 1."}
"""How each caption starts, as the paper labels them."""


def _run(tmp: Path, *extra: str) -> tuple[Path, dict]:
    mesh = g.random_edge_flips(g.icosphere(2), 0.1, 1)
    path = tmp / "small.npz"
    write_mesh(path, mesh)
    out = tmp / "out"
    assert main(["figures", str(path), "--out", str(out), "--size", SIZE, *extra]) == 0
    return out, json.loads((out / "manifest.json").read_text("utf-8"))


@pytest.fixture(scope="module")
def printed(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("print"), "--only", FIGURES)


def png_size(path: Path) -> tuple[int, int]:
    with Image.open(path) as image:
        return image.size


def grey(path: Path) -> np.ndarray:
    with Image.open(path) as image:
        return np.asarray(image.convert("L"))


# ---------------------------------------------------------------------- PDF reading
def _streams(data: bytes) -> list[bytes]:
    out = []
    for raw in re.findall(rb"stream\r?\n(.*?)\r?\nendstream", data, re.S):
        try:
            out.append(zlib.decompress(raw))
        except zlib.error:
            out.append(raw)
    return out


_ESCAPES = {b"n": b"\n", b"r": b"\r", b"t": b"\t", b"b": b"\b", b"f": b"\f"}


def _literal_strings(block: bytes) -> list[bytes]:
    """The ``(...)`` strings of a content-stream fragment, escapes resolved."""
    strings, i = [], 0
    while (i := block.find(b"(", i)) >= 0:
        i += 1
        depth, buf = 1, bytearray()
        while depth:
            c = block[i : i + 1]
            if c == b"\\":
                nxt = block[i + 1 : i + 2]
                if nxt.isdigit():
                    octal = re.match(rb"[0-7]{1,3}", block[i + 1 : i + 4]).group()
                    buf.append(int(octal, 8))
                    i += 1 + len(octal)
                    continue
                buf += _ESCAPES.get(nxt, nxt)
                i += 2
                continue
            depth += c == b"("
            depth -= c == b")"
            if depth:
                buf += c
            i += 1
        strings.append(bytes(buf))
    return strings


def pdf_texts(path: Path) -> list[str]:
    """The text of every BT … ET block of the PDF's content streams (Type 42: UTF-16-BE)."""
    texts = []
    for content in _streams(path.read_bytes()):
        for block in re.findall(rb"\bBT\b(.*?)\bET\b", content, re.S):
            raw = b"".join(_literal_strings(block))
            texts.append(raw.decode("utf-16-be", errors="replace"))
    return texts


def pdf_font_sizes(path: Path) -> list[float]:
    return [
        float(x)
        for content in _streams(path.read_bytes())
        for x in re.findall(rb"/F\d+ ([0-9.]+) Tf", content)
    ]


def media_box_mm(path: Path) -> tuple[float, float]:
    box = re.search(rb"/MediaBox \[\s*([-0-9. ]+)\]", path.read_bytes()).group(1).split()
    return float(box[2]) / 72 * MM, float(box[3]) / 72 * MM


def image_widths(path: Path) -> list[int]:
    data = path.read_bytes()
    return [int(w) for w in re.findall(rb"/Subtype /Image[^>]*?/Width (\d+)", data, re.S)] + [
        int(w) for w in re.findall(rb"/Width (\d+)[^>]*?/Subtype /Image", data, re.S)
    ]


# ---------------------------------------------------------------------- tests
def test_every_composed_figure_has_a_pdf_listed_in_the_manifest(printed):
    out, manifest = printed
    for name in FIGURES.split(","):
        pdf = out / f"{name}.pdf"
        assert pdf.read_bytes().startswith(b"%PDF-"), name
        kinds = {(f["path"], f["kind"]) for f in manifest["files"] if f["figure"] == name}
        assert (f"{name}.pdf", "figure-pdf") in kinds
        assert (f"{name}.png", "figure") in kinds


def test_pdf_text_is_text_not_pixels(printed):
    """Axis labels and panel titles are text operators in Fig. 6's PDF; the plots are not
    embedded as images (only rendered 3D panels would be, and Fig. 6 has none)."""
    out, _ = printed
    pdf = out / "fig6.pdf"
    texts = pdf_texts(pdf)
    joined = "\n".join(texts)
    for label in ("vertex rank (sorted)", "face rank (sorted)", "BFS depth", "vertex rank / "):
        assert label in joined, f"{label!r} is not text in fig6.pdf"
    assert "(a)" in texts and "(b)" in texts and "(c)" in texts
    assert "every method, Gaussian" in joined  # (c)'s title, from the page
    assert image_widths(pdf) == []
    sizes = pdf_font_sizes(pdf)
    # 7 pt or more; mathtext's sub/superscripts are 0.7 of their base
    assert min(sizes) >= 0.7 * 7 - 1e-6 and np.median(sizes) >= 7


def test_3d_panels_are_embedded_at_their_rendered_pixels(printed):
    out, _ = printed
    width, _ = png_size(out / "fig9" / "fig9a.png")
    widths = image_widths(out / "fig9.pdf")
    assert widths.count(width) == 5  # (a)–(e), not resampled to the page


def test_captions_are_files_matching_the_manifest_and_not_burned_in(printed):
    out, manifest = printed
    for name, label in LABELS.items():
        entry = manifest["figures"][name]
        text = (out / f"{name}.caption.txt").read_text("utf-8")
        assert text == f"{label} {entry['caption']}\n"
        assert entry["caption_file"] == f"{name}.caption.txt"
        assert entry["print"]["captions"] == "file"
        start = " ".join(entry["caption"].split(" ")[4:8])
        assert not any(start in t for t in pdf_texts(out / f"{name}.pdf")), name


def test_each_figure_says_its_print_width_and_is_that_wide(printed):
    out, manifest = printed
    for name in FIGURES.split(","):
        info = manifest["figures"][name]["print"]
        width = info["width_mm"]
        assert width in (85.0, 105.0, 178.0)
        assert info["width"] == {85.0: "single column", 178.0: "two columns"}.get(
            width, "between one and two columns"
        )
        assert abs(png_size(out / f"{name}.png")[0] - width / MM * 300) <= 1.5, name  # 300 dpi
        assert abs(media_box_mm(out / f"{name}.pdf")[0] - width) < 0.01
    assert manifest["figures"]["fig6"]["print"]["width_mm"] == 178.0
    assert manifest["figures"]["fig2"]["print"]["width_mm"] == 85.0


def test_fig6_has_no_empty_quarter(printed):
    out, _ = printed
    image = grey(out / "fig6.png")
    h, w = image.shape
    quarter = image[h // 2 :, w // 2 :]
    assert (quarter < 200).mean() > 0.02  # (f) of the row (c) is drawn there


def test_fig9h_is_printed_two_cells_wide(printed):
    out, _ = printed
    width_h, height_h = media_box_mm(out / "fig9" / "fig9h.pdf")
    width_f, _ = media_box_mm(out / "fig9" / "fig9f.pdf")
    # the 178 mm page in 3 cells: (h) spans two and the gap between them
    assert width_h > 2 * width_f and width_h > 110 and height_h > 50


def test_burned_in_captions_are_drawn_below_the_panels(tmp_path, printed):
    out_file, manifest = printed
    out, burned = _run(tmp_path, "--only", "fig2", "--captions", "burn")
    caption = burned["figures"]["fig2"]["caption"]
    assert caption == manifest["figures"]["fig2"]["caption"]
    plain, burnt = grey(out_file / "fig2.png"), grey(out / "fig2.png")
    assert burnt.shape[1] == plain.shape[1] and burnt.shape[0] > plain.shape[0] + 60
    below = burnt[plain.shape[0] :]
    assert (below < 128).mean() > 0.01  # text
    texts = "\n".join(pdf_texts(out / "fig2.pdf"))
    assert "Figure 2." in texts and caption.split(" ")[0] in texts
    assert burned["figures"]["fig2"]["print"]["captions"] == "burn"
    assert (out / "fig2.caption.txt").read_text("utf-8") == f"Figure 2. {caption}\n"


def test_a_bad_captions_mode_is_refused(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["figures", "--out", str(tmp_path), "--captions", "slides"])
    assert "invalid choice: 'slides'" in capsys.readouterr().err
