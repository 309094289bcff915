"""Run figure recipes and write ``manifest.json`` (what every file is, mesh, parameters).

:func:`run_figures` is the whole ``mesh-duality figures`` command without its argument
parsing and progress bar, callable from Python::

    from .runner import Settings, run_figures
    manifest = run_figures(["fig4", "table1"], Settings(out=Path("figures")))
"""

from __future__ import annotations

import importlib
import json
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from ...core.errors import ParameterError
from ...core.io import atomic_write
from .. import __version__
from ..json_values import plain
from ..sizes import FIGURES_MAX_FACES
from . import FIGURE_NAMES, FIGURES, recipe_module
from .base import FigureWriter, MeshInfo
from .meshes import MeshSource
from .page import CAPTION_MODES

MANIFEST_SCHEMA = 2
"""2: composed PDFs, caption files and each figure's ``print`` layout."""

DEFAULT_SIZE = (1040, 780)
"""Pixels of a panel: a 3D panel of a two-panel row on the 178 mm page prints at 305 dpi."""


MAX_FACES = FIGURES_MAX_FACES
"""The size rule of ``figures MESH`` (:data:`app.sizes.FIGURES_MAX_FACES`): a MESH of more
faces is refused before any figure is made. Fig. 6 solves eq. (6) and its regularized form
on the whole mesh for every method and every σ of its sweep (sparse factorisations and
conjugate gradients, super-linear in the faces; docs/benchmarks.md)."""

MAX_PANEL_PIXELS = 8192
"""Largest side of a rendered panel (after ``scale``): a larger one needs gigabytes and
more than many OpenGL drivers' largest framebuffer."""


@dataclass(frozen=True)
class Settings:
    """Everything a run depends on (the manifest records all of it)."""

    out: Path
    size: tuple[int, int] = DEFAULT_SIZE
    """Pixels of one panel before ``scale``."""
    scale: float = 1.0
    """Multiplies panel pixels, fonts and line widths (2 for print)."""
    seed: int = 0
    """Seeds every random choice (the normal noise of Figs. 9–10)."""
    mesh_path: Path | None = None
    max_faces: int | None = None
    """Refuse a MESH of more faces (None: :data:`MAX_FACES`; 0: no limit)."""
    captions: str = "file"
    """``file``: captions in ``<name>.caption.txt`` and the manifest; ``burn``: also drawn
    below the panels (for slides)."""

    def __post_init__(self) -> None:
        if self.captions not in CAPTION_MODES:
            raise ParameterError(
                f"captions must be one of {', '.join(CAPTION_MODES)}, got {self.captions!r}"
            )
        w, h = self.size
        if w < 64 or h < 48 or w > MAX_PANEL_PIXELS or h > MAX_PANEL_PIXELS:
            raise ParameterError(
                f"panel size must be between 64x48 and {MAX_PANEL_PIXELS}x{MAX_PANEL_PIXELS}, "
                f"got {w}x{h}"
            )
        if not 0.25 <= self.scale <= 8:
            raise ParameterError(f"scale must be in [0.25, 8], got {self.scale}")
        rendered = self.panel_size
        if max(rendered) > MAX_PANEL_PIXELS:
            raise ParameterError(
                f"a {w}x{h} panel at scale {self.scale:g} is {rendered[0]}x{rendered[1]} "
                f"pixels; at most {MAX_PANEL_PIXELS} on a side (a smaller --size or --scale)"
            )

    @property
    def panel_size(self) -> tuple[int, int]:
        return round(self.size[0] * self.scale), round(self.size[1] * self.scale)


class Progress(Protocol):
    def begin(self, name: str, index: int, total: int) -> None: ...

    def status(self, text: str) -> None: ...

    def done(self, name: str, index: int, total: int, seconds: float) -> None: ...


class _Silent:
    def begin(self, name: str, index: int, total: int) -> None:
        pass

    def status(self, text: str) -> None:
        pass

    def done(self, name: str, index: int, total: int, seconds: float) -> None:
        pass


@dataclass
class Run:
    """One run: settings, meshes, the shared off-screen renderer and the writers made."""

    settings: Settings
    progress: Progress = field(default_factory=_Silent)
    meshes: MeshSource = field(init=False)
    writers: list[FigureWriter] = field(default_factory=list)
    _renderer: Any = None

    def __post_init__(self) -> None:
        self.meshes = MeshSource(self.settings.mesh_path)

    @property
    def renderer(self):  # -> OffscreenRenderer (imported lazily: VTK)
        if self._renderer is None:
            from .render import OffscreenRenderer

            self._renderer = OffscreenRenderer(self.settings.panel_size, self.settings.scale)
        return self._renderer

    @property
    def scale(self) -> float:
        return self.settings.scale

    @property
    def panel_size(self) -> tuple[int, int]:
        return self.settings.panel_size

    @property
    def aspect(self) -> float:
        """Width / height of a panel (for camera fitting)."""
        return self.settings.size[0] / self.settings.size[1]

    @property
    def seed(self) -> int:
        return self.settings.seed

    def status(self, text: str) -> None:
        self.progress.status(text)

    def writer(
        self, name: str, mesh: MeshInfo | None, parameters: dict[str, Any] | None = None
    ) -> FigureWriter:
        out = Path(self.settings.out)
        w = FigureWriter(
            name,
            out,
            self.settings.scale,
            mesh,
            dict(parameters or {}),
            captions=self.settings.captions,
        )
        self.writers.append(w)
        return w

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


def parse_only(text: str | None) -> list[str]:
    """``"fig4,fig6"`` → the names in run order; all figures when ``None`` or empty."""
    if not text:
        return list(FIGURE_NAMES)
    wanted = [t.strip().lower() for t in text.split(",") if t.strip()]
    aliases = {"table": "table1", "tab1": "table1", "claim": "claims"}
    wanted = [aliases.get(w, w) for w in wanted]
    unknown = [w for w in wanted if w not in FIGURES]
    if unknown:
        raise ParameterError(
            f"unknown figure {', '.join(unknown)}; choose from {', '.join(FIGURE_NAMES)}"
        )
    return [n for n in FIGURE_NAMES if n in wanted]


def run_figures(
    names: Sequence[str],
    settings: Settings,
    progress: Progress | None = None,
    command: Sequence[str] | None = None,
) -> dict[str, Any]:
    """Make the figures ``names`` into ``settings.out`` and write ``manifest.json``.

    Returns the manifest (also written). Meshes are read and checked before any figure
    is made, so a bad MESH fails at once.
    """
    started = time.perf_counter()
    out = Path(settings.out)
    run = Run(settings, progress or _Silent())  # reads MESH: a bad file fails here
    run.meshes.check(list(names))
    limit = MAX_FACES if settings.max_faces is None else settings.max_faces or None
    run.meshes.check_size(limit)
    out.mkdir(parents=True, exist_ok=True)
    try:
        for index, name in enumerate(names):
            run.progress.begin(name, index, len(names))
            module = importlib.import_module(recipe_module(name))
            t0 = time.perf_counter()
            first_writer = len(run.writers)
            module.make(run)
            seconds = time.perf_counter() - t0
            for writer in run.writers[first_writer:]:
                writer.seconds = seconds
            run.progress.done(name, index, len(names), seconds)
    finally:
        renderer_class = run._renderer.window_class if run._renderer is not None else None
        run.close()
    manifest = _manifest(run, names, settings, command, renderer_class)
    manifest["seconds"] = round(time.perf_counter() - started, 3)
    text = json.dumps(manifest, indent=2, ensure_ascii=False) + "\n"
    atomic_write(out / "manifest.json", lambda tmp: tmp.write_text(text, encoding="utf-8"))
    return manifest


def _manifest(
    run: Run,
    names: Sequence[str],
    settings: Settings,
    command: Sequence[str] | None,
    renderer_class: str | None,
) -> dict[str, Any]:
    figures: dict[str, Any] = {}
    files: list[dict[str, Any]] = []
    for w in run.writers:
        mesh = w.mesh.as_dict() if w.mesh is not None else None
        figures[w.name] = {
            "title": FIGURES[w.name],
            "caption": w.caption,
            "caption_file": f"{w.name}.caption.txt" if w.print_info else None,
            "print": w.print_info or None,
            "mesh": mesh,
            "parameters": plain(w.parameters),
            "measured": plain(w.notes),
            "seconds": round(w.seconds, 3),
            "files": [r.path for r in w.records],
        }
        for r in w.records:
            files.append(
                {
                    "path": r.path,
                    "figure": r.figure,
                    "kind": r.kind,
                    "panel": r.panel,
                    "description": r.description,
                    "mesh": mesh,
                    "parameters": plain(w.parameters),
                }
            )
    return {
        "schema_version": MANIFEST_SCHEMA,
        "generator": f"mesh-duality {__version__} figures",
        "command": list(command) if command is not None else None,
        "settings": {
            "mesh": None if settings.mesh_path is None else str(settings.mesh_path),
            "size": list(settings.size),
            "scale": settings.scale,
            "panel_pixels": list(settings.panel_size),
            "seed": settings.seed,
            "captions": settings.captions,
            "figures": list(names),
        },
        "renderer": renderer_class,
        "figures": figures,
        "files": files,
    }
