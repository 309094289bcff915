"""pyvistaqt's copy of VTK's frame into the widget, unfiltered when both are one size.

Upstream behaviour: ``pyvistaqt.rwi.QVTKRenderWindowInteractor._blit`` (a private
method; pyvistaqt's Python port of VTK's ``QVTKRenderWindowAdapter::blit``) copies VTK's
display framebuffer into the widget's with ``glBlitFramebuffer(…, GL_LINEAR)``, the
filter read from the module name ``pyvistaqt.rwi.GL_LINEAR`` at each call. Where the two
framebuffers are the same size (always, but at a fractional device pixel ratio) a
``GL_NEAREST`` blit copies the same pixels; under Mesa's llvmpipe (software OpenGL) it is
a memory copy, where a linear blit makes llvmpipe compile a blit shader in each view's
new OpenGL context: 33–38 ms of each view's first frame against 0.5 ms.

:func:`nearest_blit` gives a subclass of pyvistaqt's ``QtInteractor`` a ``_blit`` that
sets ``rwi.GL_LINEAR`` to ``GL_NEAREST`` around pyvistaqt's own blit when the sizes
match, and restores it (pyvistaqt's filter is left as it was; a different size keeps the
linear blit).

Written against pyvistaqt 0.13–0.14 (run with 0.14.1, whose ``rwi`` blits with
``BlitDisplayFramebuffer`` in ``_blit``, and with 0.13.0, the declared floor); outside
:data:`TESTED`, when ``_blit`` or ``rwi.GL_LINEAR`` is missing, or when
:func:`app._compat.enabled` says no, the subclass keeps pyvistaqt's blit. Applied by
``app/gui/views.py`` to its own interactor class only (never to pyvistaqt's classes; the
module name is swapped only around that class's blit, in the GUI thread). Measured gain
and the decision to keep it: ``docs/compat.md``.
"""

from __future__ import annotations

from . import enabled, within

TESTED = ((0, 13), (0, 15))
"""The pyvistaqt versions ``[low, high)`` the blit was written and tested against."""
GL_NEAREST = 0x2600


def nearest_blit(interactor_class: type) -> bool:
    """Give ``interactor_class`` (a subclass of ``pyvistaqt.QtInteractor``) the nearest
    blit; returns whether it did (False: switched off, outside :data:`TESTED`, or this
    pyvistaqt has no such blit, or the class has it already)."""
    import pyvistaqt
    from pyvistaqt import rwi

    if (
        not enabled("pyvistaqt")
        or not within(getattr(pyvistaqt, "__version__", "0"), *TESTED)
        or not callable(getattr(interactor_class, "_blit", None))
        or getattr(rwi, "GL_LINEAR", None) is None
        or "_blit" in interactor_class.__dict__
    ):
        return False

    def base_blit(self, target_id, rect) -> None:  # pyvistaqt's (looked up at each call)
        super(interactor_class, self)._blit(target_id, rect)

    def _blit(self, target_id, rect) -> None:
        render_window = getattr(self, "_RenderWindow", None)
        same_size = render_window is not None and tuple(render_window.GetSize()) == (
            rect.width(),
            rect.height(),
        )
        linear = getattr(rwi, "GL_LINEAR", None)
        if not same_size or linear is None:
            base_blit(self, target_id, rect)
            return
        rwi.GL_LINEAR = GL_NEAREST  # the filter pyvistaqt's blit reads (a module name)
        try:
            base_blit(self, target_id, rect)
        finally:
            rwi.GL_LINEAR = linear

    _blit.__doc__ = "pyvistaqt's blit, ``GL_NEAREST`` when both framebuffers are one size."
    interactor_class._blit = _blit
    return True
