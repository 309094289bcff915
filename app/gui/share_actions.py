"""File → Export animation… and File → Export web page…: the sharing commands from the window.

The animation is the one of the current tab (Reconstruction: eq. (3) face by face by the
tab's method, in the step view's colouring; Smoothing: k = 0…K with the tab's noise, λ, μ
and K; Noise: the error ring by ring), made by ``mesh-duality animate`` itself in a child process
(:class:`AnimationExport`), with a progress dialog whose Cancel stops it and leaves no file. On
another tab the user picks which (:mod:`app.share` is imported on first use, not at
start-up: it brings matplotlib and the renderers). The web page is
:mod:`app.share.web_page`'s, of the document's mesh and its dual. Errors come as a
dialog; the loaded mesh stays.
"""

from __future__ import annotations

import os
import shutil
import signal
import sys
import tempfile
from pathlib import Path

from PySide6.QtCore import QObject, QProcess, Qt, Signal
from PySide6.QtWidgets import QApplication, QInputDialog, QProgressDialog

from ...core.io import write_mesh
from .file_dialogs import save_dialog

ANIMATION_FILTER = "Animations (*.mp4 *.gif)"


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


def command_options(options: dict) -> list[str]:
    """:func:`animation_options` as ``mesh-duality animate`` options."""
    argv: list[str] = []
    if "mode" in options:
        argv += ["--colour-by", "depth" if options["mode"] == "BFS depth" else "newest"]
    if "method" in options:
        argv += ["--method", options["method"]]
    if "iterations" in options:
        noise = options["noise"]
        argv += [
            "--iterations", str(options["iterations"]), f"--lam={options['lam']!r}",
            f"--mu={options['mu']!r}", "--seed", str(options["seed"]),
            "--noise", "none" if noise is None else f"{noise[0]}:{noise[1]!r}",
        ]  # fmt: skip
    return argv


def export_animation_dialog(window) -> None:
    if window.document.mesh is None:
        return
    from ..share.animation import KINDS

    kind = animation_kind(window)
    if kind is None:
        kind, ok = QInputDialog.getItem(window, "Export animation", "Replay", KINDS, 0, False)
        if not ok:
            return
    save_dialog(
        window,
        "Export animation",
        f"{kind}.mp4",
        ANIMATION_FILTER,
        lambda path: export_animation(window, path, kind),
    )


class AnimationExport(QObject):
    """``mesh-duality animate`` in a child process, with a progress dialog and Cancel.

    A child process, not the window's thread: the window's views and an off-screen EGL
    window rendering by turns in one thread left the off-screen frames without their
    opaque actors (Mesa llvmpipe, VTK 9.7), and VTK is touched by the GUI thread only.
    The document's mesh (perhaps edited, unsaved) goes to the child as a temporary NPZ.
    Cancel sends SIGINT: the command removes its temporary file and exits 130, so
    nothing is written. ``finished(ok)`` fires once the child has ended.
    """

    finished = Signal(bool)

    def __init__(self, window, path: Path, kind: str, argv: list[str]) -> None:
        super().__init__(window)
        self.window, self.path, self.kind = window, path, kind
        self.cancelled = False
        self.errors: list[str] = []
        self.folder = Path(tempfile.mkdtemp(prefix="mesh-duality-export-"))
        mesh_file = self.folder / "mesh.npz"
        write_mesh(mesh_file, window.document.mesh.points, window.document.mesh.faces)
        self.dialog = QProgressDialog(f"Rendering {path.name}…", "Cancel", 0, 0, window)
        self.dialog.setWindowTitle("Export animation")
        self.dialog.setWindowModality(Qt.WindowModality.WindowModal)
        self.dialog.setMinimumDuration(0)
        self.dialog.canceled.connect(self.cancel)
        self.process = QProcess(self)
        self.process.setProgram(sys.executable)
        self.process.setArguments(
            ["-m", "mesh_duality.app.cli", "animate", kind, str(mesh_file), "-o", str(path),
             "--progress-lines", *argv]
        )  # fmt: skip
        self.process.readyReadStandardError.connect(self._read)
        self.process.finished.connect(self._finished)
        self.process.start()

    def cancel(self) -> None:
        if self.process.state() != QProcess.ProcessState.NotRunning:
            self.cancelled = True
            os.kill(self.process.processId(), signal.SIGINT)

    def running(self) -> bool:
        return self.process.state() != QProcess.ProcessState.NotRunning

    def _read(self) -> None:
        text = bytes(self.process.readAllStandardError().data()).decode(errors="replace")
        for line in text.splitlines():
            parts = line.split()
            if len(parts) == 3 and parts[0] == "frame" and parts[1].isdigit():
                self.dialog.setMaximum(int(parts[2]))
                self.dialog.setValue(int(parts[1]))
            elif line.strip():
                self.errors.append(line.strip())

    def _finished(self, code: int, _status) -> None:
        self._read()
        self.dialog.canceled.disconnect(self.cancel)
        self.dialog.reset()
        shutil.rmtree(self.folder, ignore_errors=True)
        window = self.window
        ok = code == 0 and not self.cancelled
        if ok:
            window.statusBar().showMessage(f"saved {self.path}", 5000)
        elif self.cancelled:
            window.statusBar().showMessage("animation export cancelled: nothing written", 5000)
        else:
            message = next((e for e in reversed(self.errors) if e.startswith("error:")), "")
            window.show_error(
                "Cannot export the animation",
                message.removeprefix("error: ") or f"the export ended with status {code}",
            )
        self.finished.emit(ok)


def export_animation(
    window,
    path: Path,
    kind: str,
    size: tuple[int, int] = (960, 540),
    fps: float = 15.0,
    seconds: float | None = None,
) -> AnimationExport | None:
    """Start rendering the ``kind`` animation of the document's mesh to ``path`` (see
    :class:`AnimationExport`), with the current tab's settings when it shows ``kind``."""
    if window.document.mesh is None:
        return None
    options = animation_options(window, kind) if kind == animation_kind(window) else {}
    argv = ["--fps", f"{fps:g}", "--size", f"{size[0]}x{size[1]}", *command_options(options)]
    if seconds is not None:
        argv += ["--seconds", f"{seconds:g}"]
    job = AnimationExport(window, path, kind, argv)
    window.export_job = job  # (kept alive while it runs; tests wait on it)
    return job


def export_web_page_dialog(window) -> None:
    if window.document.mesh is not None:
        save_dialog(
            window,
            "Export web page",
            "mesh.html",
            "Web page (*.html)",
            lambda path: export_web_page(window, path),
        )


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
