"""File → Export animation… and File → Export web page…: the sharing commands from the window.

The animation is the one of the current tab (Reconstruction: eq. (3) face by face by the
tab's method, in the step view's colouring; Smoothing: k = 0…K with the tab's noise, λ, μ
and K; Noise: the error ring by ring), made by :mod:`app.share.animation` exactly as ``mesh-duality
animate`` makes it, with a progress dialog whose Cancel stops it and leaves no file. On
another tab the user picks which (:mod:`app.share` is imported on first use, not at
start-up: it brings matplotlib and the renderers). The web page is
:mod:`app.share.web_page`'s, of the document's mesh and its dual. Errors come as a
dialog; the loaded mesh stays.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication, QFileDialog, QInputDialog, QProgressDialog

ANIMATION_FILTER = "Animations (*.mp4 *.gif)"


class ExportCancelled(Exception):
    """The user pressed Cancel in the progress dialog."""


def animation_kind(window) -> str | None:
    """The replay the current tab shows, or ``None`` when the tab has none."""
    panel = window.current_panel()
    name = type(panel).__name__ if panel is not None else ""
    return {
        "ReconstructionPanel": "reconstruction",
        "SmoothingPanel": "smoothing",
        "NoisePanel": "noise",
    }.get(name)


def animation_options(window, kind: str) -> dict:
    """The builder's keyword arguments that follow the tab's own controls."""
    panel = window.current_panel()
    if kind == "reconstruction" and hasattr(panel, "colour_by"):
        from ...core.reconstruction.methods import METHODS

        return {
            "mode": panel.colour_by.currentText(),
            "method": METHODS[panel.method.currentIndex()],
        }
    if kind == "smoothing" and hasattr(panel, "request"):
        request = panel.request()
        return {
            "iterations": max(1, request.k),
            "lam": request.lam,
            "mu": request.mu,
            "noise": (request.noise, request.sigma) if request.sigma > 0 else None,
            "seed": request.seed,
        }
    return {}


def export_animation_dialog(window) -> None:
    if window.document.mesh is None:
        return
    from ..share.animation import KINDS

    kind = animation_kind(window)
    if kind is None:
        kind, ok = QInputDialog.getItem(window, "Export animation", "Replay", KINDS, 0, False)
        if not ok:
            return
    path, _ = QFileDialog.getSaveFileName(
        window, "Export animation", f"{kind}.mp4", ANIMATION_FILTER
    )
    if path:
        export_animation(window, Path(path), kind)


def export_animation(
    window,
    path: Path,
    kind: str,
    size: tuple[int, int] = (960, 540),
    fps: float = 15.0,
    seconds: float | None = None,
) -> bool:
    """Render and encode the ``kind`` animation of the document's mesh to ``path``, with a
    progress dialog (Cancel: nothing written). Returns whether the file was written."""
    from ..share import animation

    mesh = window.document.mesh
    if mesh is None:
        return False
    options = animation_options(window, kind) if kind == animation_kind(window) else {}
    QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
    try:
        anim = animation.BUILDERS[kind](mesh, size=size, fps=fps, seconds=seconds, **options)
    except (animation.AnimationError, ValueError) as exc:
        window.show_error("Cannot export the animation", str(exc))
        return False
    finally:
        QApplication.restoreOverrideCursor()
    dialog = QProgressDialog(f"Rendering {path.name}…", "Cancel", 0, anim.n_frames, window)
    dialog.setWindowTitle("Export animation")
    dialog.setWindowModality(Qt.WindowModality.WindowModal)
    dialog.setMinimumDuration(0)
    window.export_progress = dialog  # (tests press its Cancel)

    def progress(i: int, n: int) -> None:
        dialog.setValue(i)
        QApplication.processEvents()
        if dialog.wasCanceled():
            raise ExportCancelled

    try:
        animation.write(anim, path, fps, progress)
    except ExportCancelled:
        window.statusBar().showMessage("animation export cancelled: nothing written", 5000)
        return False
    except (animation.AnimationError, OSError) as exc:
        window.show_error("Cannot export the animation", f"{path}: {exc}")
        return False
    finally:
        anim.close()
        dialog.reset()
    window.statusBar().showMessage(f"saved {path} ({anim.n_frames} frames)", 5000)
    return True


def export_web_page_dialog(window) -> None:
    if window.document.mesh is None:
        return
    path, _ = QFileDialog.getSaveFileName(
        window, "Export web page", "mesh.html", "Web page (*.html)"
    )
    if path:
        export_web_page(window, Path(path))


def export_web_page(window, path: Path, view: str = "both") -> bool:
    """The document's mesh and dual as one offline HTML page (see :mod:`app.share.web_page`)."""
    from ..share import web_page

    mesh = window.document.mesh
    if mesh is None:
        return False
    source = getattr(window.document, "path", None)
    title = Path(source).stem if source else path.stem
    QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
    try:
        web_page.write_page(mesh, path, view, title)
    except (web_page.WebPageError, OSError) as exc:
        window.show_error("Cannot export the web page", str(exc))
        return False
    finally:
        QApplication.restoreOverrideCursor()
    window.statusBar().showMessage(f"saved {path}", 5000)
    return True
