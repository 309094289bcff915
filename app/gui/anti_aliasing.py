"""Whether the 3D views anti-alias (multisampling): the user's choice, else by the renderer.

Multisample anti-aliasing (MSAA, 4 samples) is nearly free on a graphics card. In software
OpenGL (Mesa's llvmpipe: a machine without a GPU, a virtual machine, a remote desktop) it
is not: each frame rasterizes four samples a pixel and resolves them with an extra copy,
and each view's first frame compiles that copy's shaders too. On the 2-core Xeon under
Xvfb a 700×700 off-screen view of a sphere drew its first frame in 74–113 ms with 4
samples and 32–50 ms without, and every later frame in 28 ms against 6–8 ms; the default
cow's window was shown 0.15 s sooner without (0.30 s instead of 0.45 s from the window
built to shown, six alternate start-ups each).

So, unless the user chose (View → Anti-aliasing, kept in the settings), the views
multisample on a hardware renderer and not on a software one, as MeshLab, ParaView and
Polyscope draw by default. The renderer is read from the first view's OpenGL context when
Qt makes it (``GL_RENDERER``), before that view's first frame. The paper's figures,
rendered off screen by :mod:`app.figures`, always multisample.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable

SAMPLES = 4
"""Multisamples a pixel when anti-aliasing is on."""
SOFTWARE_RENDERERS = (
    "llvmpipe",
    "softpipe",
    "swrast",
    "software rasterizer",
    "swiftshader",
    "gdi generic",
    "microsoft basic render",
)
"""Words in ``GL_RENDERER`` that name a software OpenGL (Mesa, SwiftShader, Windows)."""
GL_RENDERER = 0x1F01


def is_software(renderer: str) -> bool:
    """Whether the OpenGL ``renderer`` string names a software rasterizer."""
    name = renderer.lower()
    return any(word in name for word in SOFTWARE_RENDERERS)


class AntiAliasing:
    """The views' multisampling: ``choice`` (``None``: not chosen, the renderer decides).

    Views :meth:`attach` themselves; a change of choice or the renderer learnt from the
    first OpenGL context reaches every attached view (``apply_samples()``), then each of
    ``on_change`` (the View menu's check mark)."""

    def __init__(self, choice: bool | None = None) -> None:
        self.choice = choice
        self.renderer: str | None = None
        self.on_change: list[Callable[[], None]] = []
        self._views: weakref.WeakSet = weakref.WeakSet()

    @property
    def enabled(self) -> bool:
        """Whether the views anti-alias: the choice, else unless the renderer is software
        (on until the renderer is known)."""
        if self.choice is not None:
            return self.choice
        return self.renderer is None or not is_software(self.renderer)

    @property
    def samples(self) -> int:
        """The multisamples a view uses when nothing else turns them off."""
        return SAMPLES if self.enabled else 0

    def attach(self, view) -> None:
        self._views.add(view)

    def set_choice(self, on: bool | None) -> None:
        """The user's choice (``None``: back to the renderer's default), applied now."""
        self.choice = on
        self._apply()

    def note_renderer(self, renderer: str | None) -> None:
        """The ``GL_RENDERER`` of a view's new context; the first one decides the default."""
        if self.renderer is None and renderer:
            self.renderer = renderer
            self._apply()

    def _apply(self) -> None:
        for view in list(self._views):
            view.apply_samples()
        for callback in self.on_change:
            callback()
