"""Off-screen rendering without a display: one pyvista plotter on VTK's EGL window.

VTK picks its OpenGL window class when a window is created; ``VTK_DEFAULT_OPENGL_WINDOW``
set to ``vtkEGLRenderWindow`` at that moment makes it render through EGL (GPU or Mesa's
llvmpipe), so no X server or Xvfb is needed and no "bad X server connection" warning is
printed. The variable is set only while the window is created, so Qt views made later in
the same process are unaffected. If EGL is missing, VTK's default window is used.

One plotter renders every panel of a run (creating a window costs more than a frame):
:meth:`OffscreenRenderer.render` clears it, lets a recipe add its actors, sets the camera
and returns the image as an (h, w, 3) uint8 array.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterator

import numpy as np
import pyvista as pv

from ..scene.neighbourhood import CameraPose

EGL_WINDOW = "vtkEGLRenderWindow"
BACKGROUND = "white"


@contextlib.contextmanager
def _egl_window() -> Iterator[None]:
    previous = os.environ.get("VTK_DEFAULT_OPENGL_WINDOW")
    os.environ["VTK_DEFAULT_OPENGL_WINDOW"] = EGL_WINDOW
    try:
        yield
    finally:
        if previous is None:
            os.environ.pop("VTK_DEFAULT_OPENGL_WINDOW", None)
        else:
            os.environ["VTK_DEFAULT_OPENGL_WINDOW"] = previous


class OffscreenRenderer:
    """A reusable off-screen plotter of ``size`` = (width, height) pixels.

    Parameters
    ----------
    size : (int, int)
        Pixels of every rendered panel.
    scale : float
        Multiplies line widths, point sizes and label fonts (use with a larger ``size``).

    Line widths, point sizes and label fonts are given for an 800-pixel-wide panel and
    follow the panel's width (within 0.4–2 ×), so small panels are not crowded.
    """

    REFERENCE_WIDTH = 800

    def __init__(self, size: tuple[int, int], scale: float = 1.0) -> None:
        self.size = (int(size[0]), int(size[1]))
        width = self.size[0] / float(scale)
        self.scale = float(scale) * min(2.0, max(0.4, width / self.REFERENCE_WIDTH))
        with _egl_window():
            self.plotter = pv.Plotter(off_screen=True, window_size=list(self.size))
        self.plotter.set_background(BACKGROUND)
        self.plotter.enable_anti_aliasing("msaa", multi_samples=4)
        self.window_class = type(self.plotter.ren_win).__name__

    def px(self, value: float) -> float:
        """A line width or point size in pixels at this renderer's scale."""
        return float(value) * self.scale

    def font(self, value: float) -> int:
        return max(6, round(value * self.scale))

    def render(
        self,
        build: Callable[[pv.Plotter], None],
        camera: CameraPose,
        parallel: bool = False,
    ) -> np.ndarray:
        """Clear, let ``build(plotter)`` add actors, place the camera, return the RGB image."""
        pl = self.plotter
        pl.clear_actors()  # Plotter.clear() would also remove the light kit
        build(pl)
        cam = pl.camera
        cam.position = camera.position
        cam.focal_point = camera.focal_point
        cam.up = camera.up
        cam.view_angle = 30.0
        if parallel:
            cam.enable_parallel_projection()
            cam.parallel_scale = camera.parallel_scale
        else:
            cam.disable_parallel_projection()
        pl.renderer.ResetCameraClippingRange()
        # render explicitly: without it screenshot() may return the previous frame
        pl.render()
        image = pl.screenshot(return_img=True)
        return np.ascontiguousarray(image[..., :3])

    def close(self) -> None:
        self.plotter.close()

    def __enter__(self) -> OffscreenRenderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def coincident_offset(actor: pv.Actor, units: float = -2.0) -> None:
    """Draw ``actor``'s polygons slightly in front of coincident ones (no z-fighting)."""
    actor.mapper.SetResolveCoincidentTopologyToPolygonOffset()
    actor.mapper.SetRelativeCoincidentTopologyPolygonOffsetParameters(units, units)
    actor.mapper.SetRelativeCoincidentTopologyLineOffsetParameters(units, units)
