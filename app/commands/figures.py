"""``mesh-duality figures [MESH] --out DIR``: every figure and table of the paper, off-screen.

Renders through VTK's EGL window (no display, no Xvfb) and writes, per figure, the composed
image with panel letters and caption, the single panels, plots also as SVG, the plotted
data as CSV, and ``manifest.json`` listing every file with its figure, mesh, counts and
parameters. A progress bar goes to stderr (plain lines when stderr is not a terminal).
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import time
from pathlib import Path

from ...core.errors import MeshFileError
from ..figures import FIGURE_NAMES, FIGURES
from . import options
from .output import emit_json
from .slow_steps import SlowSteps

NAME = "figures"
HELP = "render every figure and table of the paper off-screen (no display needed)"
DESCRIPTION = (
    "Render the paper's figures and tables without a display and write, per figure, "
    "the composed figure laid out for an 85 or 178 mm print width as PNG (300 dpi) and "
    "PDF (vector plots and text), its caption as text, the single panels, plots as SVG "
    "and PDF, the plotted data as CSV, and manifest.json. Without MESH each figure uses the "
    "shipped asset that fits it (cow.off; cross_quad.off for fig5; knot1.off "
    "subdivided once for fig9, elk.off subdivided twice for fig10)."
)

BAR_WIDTH = 28
DEFAULT_SIZE = (1040, 780)
"""As :data:`app.figures.runner.DEFAULT_SIZE` (not imported: the parser stays light)."""


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WxH, e.g. 800x600, got {text!r}") from None
    return w, h


def _only(text: str) -> list[str]:
    from ...core.errors import ParameterError
    from ..figures.runner import parse_only

    try:
        return parse_only(text)
    except ParameterError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_parser(sub: argparse._SubParsersAction) -> None:
    listing = ", ".join(FIGURE_NAMES)
    p = options.command_parser(
        sub,
        NAME,
        run,
        HELP,
        DESCRIPTION,
        epilog="figures: " + "; ".join(f"{k}: {v}" for k, v in FIGURES.items()),
    )
    p.add_argument(
        "mesh", metavar="MESH", nargs="?", help="use this mesh for every figure that takes one"
    )
    p.add_argument("--out", "-o", metavar="DIR", default="figures", help="output directory")
    p.add_argument(
        "--only", metavar="LIST", type=_only, default=None, help=f"comma-separated: {listing}"
    )
    p.add_argument(
        "--size",
        metavar="WxH",
        type=_size,
        default=DEFAULT_SIZE,
        help="pixels of one rendered panel (default 1040x780: 300 dpi or more in print)",
    )
    p.add_argument(
        "--scale",
        metavar="S",
        type=float,
        default=1.0,
        help="multiply pixels, fonts and line widths (2 for print)",
    )
    p.add_argument(
        "--captions",
        choices=("file", "burn"),
        default="file",
        help="file: each caption in FIG.caption.txt and manifest.json (default); "
        "burn: also drawn below the panels, for slides",
    )
    p.add_argument("--seed", metavar="N", type=int, default=0, help="seed of the random noise")
    p.add_argument(
        "--max-faces",
        type=int,
        default=None,
        metavar="N",
        help="refuse a MESH of more faces (default: 200,000, app.sizes.FIGURES_MAX_FACES; "
        "0: no limit)",
    )
    options.add_json_option(
        p, "print a summary of manifest.json as JSON (figures, their files, seconds)"
    )


def check_output_directory(out: Path) -> None:
    """Refuse an output directory that cannot be made, before any figure is rendered.

    ``out`` must be a directory or not exist yet; its nearest existing ancestor must be
    a directory this process may write into (the kernel still has the last word: a
    refusal there is reported as ``error: <path>: <reason>``)."""
    if out.exists():
        if not out.is_dir():
            raise MeshFileError(f"{out}: the output directory is an existing file")
        if not os.access(out, os.W_OK | os.X_OK):
            raise MeshFileError(f"{out}: cannot write into the output directory: Permission denied")
        return
    ancestor = out.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise MeshFileError(f"{out}: cannot create the output directory: {ancestor} is a file")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise MeshFileError(
            f"{out}: cannot create the output directory: Permission denied ({ancestor})"
        )


def manifest_summary(manifest: dict, out: Path, n_files: int) -> dict:
    """What ``--json`` prints: where, how many files, and per figure its title and files."""
    return {
        "output_directory": str(out),
        "manifest": str(out / "manifest.json"),
        "n_files": n_files,
        "seconds": manifest["seconds"],
        "renderer": manifest["renderer"],
        "figures": {
            name: {
                "title": entry["title"],
                "seconds": entry["seconds"],
                "files": entry["files"],
            }
            for name, entry in manifest["figures"].items()
        },
    }


class ProgressBar:
    """The whole run on stderr: a redrawn bar on a terminal, one line per figure otherwise."""

    def __init__(self, total: int, stream=None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.total = total
        self.started = time.perf_counter()
        self.name = ""
        self.index = 0
        self.text = ""
        # without a terminal, a step still running after a second gets a line of its own
        self.slow = None if self.tty else SlowSteps(NAME, self.stream)

    def _bar(self, fraction: float) -> str:
        filled = round(BAR_WIDTH * fraction)
        return "[" + "#" * filled + "-" * (BAR_WIDTH - filled) + "]"

    def _draw(self) -> None:
        if not self.tty:
            return
        fraction = self.index / max(self.total, 1)
        elapsed = time.perf_counter() - self.started
        head = f"figures {self._bar(fraction)} {self.index}/{self.total} {elapsed:5.1f} s "
        # one terminal line, or the carriage return cannot redraw it
        width = max(40, shutil.get_terminal_size((80, 24)).columns - 1)
        line = (head + f"{self.name}: {self.text}")[:width]
        self.stream.write(f"\r{line:<{width}}")
        self.stream.flush()

    def begin(self, name: str, index: int, total: int) -> None:
        self.name, self.index, self.text = name, index, "starting"
        self._draw()
        if self.slow is not None:
            self.slow.step(f"[{index + 1}/{total}] {name}: starting")

    def status(self, text: str) -> None:
        self.text = text
        self._draw()
        if self.slow is not None:
            self.slow.step(f"[{self.index + 1}/{self.total}] {self.name}: {text}")

    def done(self, name: str, index: int, total: int, seconds: float) -> None:
        if self.slow is not None:
            self.slow.idle()
        self.index = index + 1
        if self.tty:
            self.text = f"done in {seconds:.1f} s"
            self._draw()
        else:
            elapsed = time.perf_counter() - self.started
            self.stream.write(
                f"figures [{self.index:>2}/{self.total}] {name} done in {seconds:.1f} s "
                f"(total {elapsed:.1f} s)\n"
            )
            self.stream.flush()

    def finish(self) -> None:
        if self.slow is not None:
            self.slow.close()
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


def run(args: argparse.Namespace) -> int:
    if args.mesh is not None:  # a file's header count refuses it before anything is loaded
        from ...core.io import claimed_face_count
        from ...core.limits import check_size
        from ..sizes import FIGURES_MAX_FACES

        limit = FIGURES_MAX_FACES if args.max_faces is None else args.max_faces or None
        claimed = claimed_face_count(args.mesh) or 0
        check_size(claimed, limit, "figures", "pass --max-faces 0 to run anyway")
    from ..figures.runner import Settings, run_figures

    names = args.only if args.only is not None else list(FIGURE_NAMES)
    settings = Settings(
        out=Path(args.out),
        size=args.size,
        scale=args.scale,
        seed=args.seed,
        mesh_path=None if args.mesh is None else Path(args.mesh),
        max_faces=args.max_faces,
        captions=args.captions,
    )
    check_output_directory(settings.out)
    bar = ProgressBar(len(names))
    argv = ["mesh-duality", "figures", *sys.argv[2:]] if sys.argv[1:2] == [NAME] else None
    try:
        manifest = run_figures(names, settings, bar, command=argv)
    finally:
        bar.finish()
    n_files = len(manifest["files"]) + 1
    if args.json:
        emit_json(manifest_summary(manifest, settings.out, n_files))
        return 0
    print(
        f"wrote {n_files} files for {len(names)} figures to {settings.out} in "
        f"{manifest['seconds']:.1f} s (list: {settings.out / 'manifest.json'})"
    )
    return 0
