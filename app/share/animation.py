"""Animations of the three replays, off-screen: frames from :mod:`app.scene.replay`, MP4 or GIF.

An :class:`Animation` is a list of distinct *states* (eq. (3) after s faces, smoothing at
k, the noise up to ring r) and, for each of ``fps × seconds`` frames, the state it shows
(spread evenly, first state on the first frame, last on the last). Each state is rendered
once by :meth:`Animation.frame`: the scene of :mod:`app.scene.replay` on an
:class:`app.figures.render.OffscreenRenderer`, with a header saying what is shown and a
colour bar where colours carry numbers. :func:`write` encodes the frames
(:mod:`app.share.encode`: MP4 through the ffmpeg of the ``imageio-ffmpeg`` wheel, GIF
through Pillow), atomically.

Cameras: :func:`app.scene.figure_layout.principal_view` of the input mesh, the same for
every frame (the scene moves, the camera does not).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pyvista as pv
from PIL import Image, ImageDraw

from ...core import metrics
from ...core.io.files import atomic_write
from ...core.mesh import TriMesh
from ...core.reconstruction.methods import reconstruct
from ...core.reconstruction.noise import PAPER_EPSILON, noise_propagation
from ...core.smoothing import perturbation
from ...core.smoothing.methods import PAPER_ITERATIONS, PAPER_LAMBDA, PAPER_MU, smooth
from ..figures.compose import BLACK, WHITE, colorbar, font, line_height
from ..figures.render import OffscreenRenderer
from ..scene import replay
from ..scene.figure_layout import principal_view
from ..scene.neighbourhood import CameraPose
from ..scene.palette import ERROR_CMAP
from ..scene.smoothing import error_lookup_table, nice_ceiling, smoothing_polydata
from .encode import FORMATS, EncodeError, encode

KINDS = ("reconstruction", "smoothing", "noise")
DEFAULT_SIZE = (960, 540)
DEFAULT_FPS = 15
DEFAULT_SECONDS = {"reconstruction": 8.0, "smoothing": 6.0, "noise": 6.0}
PALETTES = ("viridis", "cividis", "plasma", "inferno", "magma")
"""Colour maps of the errors (and the BFS depth) to choose from."""
DEPTH_CMAP = "plasma"
"""The GUI's colour map of the BFS depth (its errors' is :data:`ERROR_CMAP`)."""
HEADER_LINES = 2
SMOOTHING_PERCENTILE = metrics.CLIP_PERCENTILE


class AnimationError(ValueError):
    """An animation that cannot be made as asked (a format, a size, no propagation)."""


def frame_states(n_states: int, n_frames: int) -> np.ndarray:
    """The state of each of ``n_frames`` frames: 0 first, ``n_states - 1`` last, even spread.

    More frames than states hold each state for several frames; fewer frames skip states
    (the first and last are always shown)."""
    if n_states < 1 or n_frames < 1:
        raise AnimationError("an animation needs at least one state and one frame")
    if n_frames == 1:
        return np.array([n_states - 1])
    return np.rint(np.linspace(0, n_states - 1, n_frames)).astype(np.int64)


def even_size(size: tuple[int, int]) -> tuple[int, int]:
    """``size`` rounded down to even pixels (H.264 in yuv420p needs even sides)."""
    w, h = int(size[0]), int(size[1])
    if w < 160 or h < 120:
        raise AnimationError(f"the frame size {w}x{h} is too small (at least 160x120)")
    return w - w % 2, h - h % 2


@dataclass
class Animation:
    """Distinct states, which frame shows which, and how to draw one state."""

    kind: str
    size: tuple[int, int]
    states: list[object]
    frames: np.ndarray
    draw: Callable[[OffscreenRenderer, object], Image.Image]
    panel_size: tuple[int, int]
    describe: dict = field(default_factory=dict)
    _renderer: OffscreenRenderer | None = None
    _cache: dict[int, np.ndarray] = field(default_factory=dict)

    @property
    def n_frames(self) -> int:
        return int(self.frames.shape[0])

    def renderer(self) -> OffscreenRenderer:
        if self._renderer is None:
            self._renderer = OffscreenRenderer(self.panel_size)
        return self._renderer

    def state_image(self, index: int) -> np.ndarray:
        """The (h, w, 3) uint8 image of state ``index`` (rendered once, then kept while it
        is the last one asked: consecutive frames share states)."""
        if index not in self._cache:
            self._cache.clear()
            image = self.draw(self.renderer(), self.states[index])
            if image.size != self.size:
                image = image.resize(self.size, Image.Resampling.LANCZOS)
            self._cache[index] = np.asarray(image.convert("RGB"), dtype=np.uint8)
        return self._cache[index]

    def frame(self, i: int) -> np.ndarray:
        return self.state_image(int(self.frames[i]))

    def iter_frames(self) -> Iterator[np.ndarray]:
        for i in range(self.n_frames):
            yield self.frame(i)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


# ------------------------------------------------------------------ layout
def _header_height(size: tuple[int, int]) -> int:
    return HEADER_LINES * line_height(font(_text_px(size))) + round(0.6 * _text_px(size))


def _text_px(size: tuple[int, int]) -> float:
    """Header text size: readable on a projected slide (about 1/30 of the frame height)."""
    return max(11.0, size[1] / 30.0)


def _frame(
    size: tuple[int, int], header: list[str], panels: list[np.ndarray], bar: Image.Image | None
) -> Image.Image:
    """Header lines on top, ``panels`` side by side below, the colour bar at the right."""
    image = Image.new("RGB", size, WHITE)
    draw = ImageDraw.Draw(image)
    px = _text_px(size)
    margin = round(0.6 * px)
    y = round(0.3 * px)
    for i, line in enumerate(header[:HEADER_LINES]):
        face = font(px, bold=i == 0)
        width = draw.textlength(line, font=face)
        if width > size[0] - 2 * margin:  # a narrow frame: this line smaller, not cut
            face = font(px * (size[0] - 2 * margin) / width, bold=i == 0)
        draw.text((margin, y), line, font=face, fill=BLACK)
        y += line_height(font(px))
    top = _header_height(size)
    x = 0
    for panel in panels:
        image.paste(Image.fromarray(panel), (x, top))
        x += panel.shape[1]
    if bar is not None:
        image.paste(bar, (size[0] - bar.width, top + (size[1] - top - bar.height) // 2))
    return image


def _bar_width(size: tuple[int, int]) -> int:
    return round(max(90, size[0] * 0.11))


def _bar(cmap: str, clim: tuple[float, float], title: str, size: tuple[int, int], fmt: str):
    height = size[1] - _header_height(size)
    scale = max(0.8, size[1] / 600.0)
    lo, hi = clim
    if fmt == "decades":
        ticks = list(np.arange(np.ceil(lo), np.floor(hi) + 1))
        if len(ticks) > 7:
            ticks = ticks[:: int(np.ceil(len(ticks) / 6))]
        return colorbar(cmap, clim, title, height, scale, ticks, "{:.0f}")
    return colorbar(cmap, clim, title, height, scale, None, fmt)


def _panel_size(size: tuple[int, int], bar_width: int, n_panels: int = 1) -> tuple[int, int]:
    """Each of ``n_panels`` side by side below the header, beside a colour bar
    ``bar_width`` wide, rounded down to even pixels."""
    width, height = (size[0] - bar_width) // n_panels, size[1] - _header_height(size)
    return width - width % 2, height - height % 2


def _n_frames(kind: str, fps: float, seconds: float | None) -> int:
    """Frames of ``seconds`` at ``fps`` (the kind's :data:`DEFAULT_SECONDS` when None), at
    least 2."""
    return max(2, round(fps * (seconds or DEFAULT_SECONDS[kind])))


def _camera(points: np.ndarray, panel: tuple[int, int]) -> CameraPose:
    return principal_view(points, aspect=panel[0] / panel[1], fill=0.9)


# ------------------------------------------------------------------ reconstruction
def reconstruction_animation(
    mesh: TriMesh,
    size: tuple[int, int] = DEFAULT_SIZE,
    fps: float = DEFAULT_FPS,
    seconds: float | None = None,
    palette: str | None = None,
    mode: str = "newest faces",
    method: str = "paper",
) -> Animation:
    """Eq. (3) from the seed edge, face by face (the Reconstruction tab's step view)."""
    size = even_size(size)
    result = reconstruct(mesh, method, corner_order=np.asarray(mesh.faces))
    order = np.asarray(result.visiting_order)
    if order.shape[0] == 0:
        raise AnimationError(
            "nothing to replay: "
            + (result.reason or "the reconstruction visited no face (no seed edge)")
        )
    n_frames = _n_frames("reconstruction", fps, seconds)
    n_states = order.shape[0] + 1  # step 0 (seeds only) … every visited face
    if n_states > n_frames:  # states shown: the steps of the frames only
        steps = np.unique(np.rint(np.linspace(0, order.shape[0], n_frames)).astype(np.int64))
    else:
        steps = np.arange(n_states)
    frames = frame_states(steps.shape[0], n_frames)
    depth = np.asarray(result.face_depth)
    top_depth = int(depth[order].max(initial=0))
    with_bar = mode == "BFS depth"  # (the depth's colours carry numbers)
    panel = _panel_size(size, _bar_width(size) if with_bar else 0)
    points = np.asarray(mesh.points, dtype=np.float64)
    camera = _camera(points, panel)
    depth_cmap = palette or DEPTH_CMAP
    bar = (
        _bar(depth_cmap, (0, max(top_depth, 1)), "BFS depth", size, "{:.0f}") if with_bar else None
    )

    def draw(r: OffscreenRenderer, step: object) -> Image.Image:
        s = int(step)  # type: ignore[call-overload]
        lines = replay.Lines().scaled(r.px)

        def build(pl: pv.Plotter) -> None:
            replay.add_propagation_step(
                pl, points, mesh.faces, order, depth, result.seed_edges, s, mode, lines=lines,
                depth_cmap=depth_cmap,
            )  # fmt: skip

        image = r.render(build, camera)
        d = int(depth[order[s - 1]]) if s else 0
        header = [
            f"Propagation of eq. (3): {s} of {mesh.n_faces} faces visited",
            f"BFS depth {d} of {top_depth} · seed edge (v, w) in red, newest faces in orange"
            if mode != "BFS depth"
            else f"BFS depth {d} of {top_depth} · seed edge (v, w) in red",
        ]
        return _frame(size, header, [image], bar)

    return Animation(
        "reconstruction",
        size,
        [int(s) for s in steps],
        frames,
        draw,
        panel,
        {"faces": mesh.n_faces, "visited": int(order.shape[0]), "max_depth": top_depth},
    )


# ------------------------------------------------------------------ smoothing
def smoothing_animation(
    mesh: TriMesh,
    size: tuple[int, int] = DEFAULT_SIZE,
    fps: float = DEFAULT_FPS,
    seconds: float | None = None,
    palette: str | None = None,
    iterations: int = PAPER_ITERATIONS,
    lam: float = PAPER_LAMBDA,
    mu: float = PAPER_MU,
    noise: tuple[str, float] | None = ("normal", 0.3),
    seed: int = 0,
) -> Animation:
    """k = 0…K of the dual smoothing (eq. 8) beside Taubin, d_v against the clean mesh in one
    locked colour range (the largest 99th percentile over every k and both methods)."""
    size = even_size(size)
    palette = palette or ERROR_CMAP
    if iterations < 1:
        raise AnimationError("the smoothing animation needs --iterations >= 1")
    source = mesh if noise is None else perturbation.perturb(mesh, noise[0], noise[1], seed)
    results: list[tuple[np.ndarray, np.ndarray]] = []
    for k in range(iterations + 1):
        if k == 0:
            results.append((source.points, source.points))
            continue
        dual = smooth(source, "dual", lam, mu, k).points
        taubin = smooth(source, "taubin", lam, mu, k).points
        results.append((np.asarray(dual), np.asarray(taubin)))
    errors = [
        (metrics.vertex_errors(d, mesh.points), metrics.vertex_errors(t, mesh.points))
        for d, t in results
    ]
    top = max(metrics.upper_value(e, True, SMOOTHING_PERCENTILE) for pair in errors for e in pair)
    clim = (0.0, nice_ceiling(top))
    lut = error_lookup_table(palette)
    half = _panel_size(size, _bar_width(size), 2)
    camera = _camera(np.asarray(mesh.points), half)
    bar = _bar(palette, clim, "d_v", size, "{:.3g}")
    frames = frame_states(iterations + 1, _n_frames("smoothing", fps, seconds))
    noise_text = "no noise" if noise is None else f"{noise[0]} noise σ = {noise[1]:g} ℓ̄"

    def draw(r: OffscreenRenderer, k: object) -> Image.Image:
        k = int(k)  # type: ignore[call-overload]
        panels = []
        for side in (0, 1):
            poly = smoothing_polydata(mesh)
            poly.points[:] = results[k][side]
            poly.point_data["d_v"][:] = errors[k][side]
            panels.append(
                r.render(lambda pl, p=poly: replay.add_smoothed_surface(pl, p, lut, clim), camera)
            )
        header = [
            f"k = {k} of {iterations}: dual (eq. 8, left) and Taubin λ|μ (right)",
            f"λ = {lam:g}, μ = {mu:g}, {noise_text}; colour: d_v = ‖p − p_clean‖, "
            f"range locked at {clim[1]:.3g}",
        ]
        return _frame(size, header, panels, bar)

    return Animation(
        "smoothing",
        size,
        list(range(iterations + 1)),
        frames,
        draw,
        half,
        {"iterations": iterations, "clim": clim},
    )


# ------------------------------------------------------------------ noise
def noise_animation(
    mesh: TriMesh,
    size: tuple[int, int] = DEFAULT_SIZE,
    fps: float = DEFAULT_FPS,
    seconds: float | None = None,
    palette: str | None = None,
    epsilon: float = PAPER_EPSILON,
    method: str = "paper",
) -> Animation:
    """Sec. 4.3: v, w moved by e; the error of eq. (3) shown BFS ring by ring (log10 d_v)."""
    size = even_size(size)
    palette = palette or ERROR_CMAP
    result = noise_propagation(mesh, "seeds", epsilon, method=method)  # type: ignore[arg-type]
    depth = np.asarray(result.vertex_depth)
    rings = int(depth.max(initial=-1))
    if rings < 0:
        raise AnimationError("the noise experiment determined no vertex along a BFS")
    clim = replay.noise_clim(result.d_v, depth)
    panel = _panel_size(size, _bar_width(size))
    points = np.asarray(mesh.points, dtype=np.float64)
    camera = _camera(points, panel)
    bar = _bar(palette, clim, "log10 d_v", size, "decades")
    frames = frame_states(rings + 1, _n_frames("noise", fps, seconds))

    def draw(r: OffscreenRenderer, ring: object) -> Image.Image:
        ring = int(ring)  # type: ignore[call-overload]
        lines = replay.Lines().scaled(r.px)

        def build(pl: pv.Plotter) -> None:
            replay.add_noise_rings(
                pl, points, mesh.faces, result.d_v, depth, ring, clim, result.seed_edge,
                lines=lines, cmap=palette,
            )  # fmt: skip

        image = r.render(build, camera)
        shown = (depth >= 0) & (depth <= ring)
        largest = float(result.d_v[shown].max(initial=0.0))
        header = [
            f"Noise of eq. (3), BFS ring {ring} of {rings}: max d_v = {largest:.2e}",
            f"seeds v, w moved by e = {epsilon:g} ({method}); grey: not yet determined; "
            f"growth per ring ≈ {result.growth_per_ring:.3g}",
        ]
        return _frame(size, header, [image], bar)

    return Animation(
        "noise",
        size,
        list(range(rings + 1)),
        frames,
        draw,
        panel,
        {"rings": rings, "clim": clim, "amplification": result.amplification},
    )


BUILDERS = {
    "reconstruction": reconstruction_animation,
    "smoothing": smoothing_animation,
    "noise": noise_animation,
}


# ------------------------------------------------------------------ encoding
def write(
    animation: Animation,
    path: str | Path,
    fps: float = DEFAULT_FPS,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Encode every frame to ``path`` atomically (.mp4: H.264; .gif: looping): a failed
    or interrupted export leaves no partial file and an existing ``path`` untouched."""
    path = Path(path)
    if path.suffix.lower() not in FORMATS:
        raise AnimationError(f"unknown animation format {path.suffix!r}: use .mp4 or .gif")

    def write_to(tmp: Path) -> None:
        try:
            encode(animation.iter_frames(), animation.n_frames, animation.size, tmp, fps, progress)
        except EncodeError as exc:
            raise AnimationError(str(exc)) from None

    atomic_write(path, write_to)
    return path
