"""Sessions: the mesh (path and hash), tab, panel parameters and camera, saved as JSON so
that teachers can prepare demos."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from PySide6.QtWidgets import (
    QFileDialog,
)

from ...core.io import atomic_write


class Sessions:
    """Session part of :class:`~app.gui.main_window.MainWindow` (a mixin)."""

    def session_state(self) -> dict:
        self.build_all_pending()  # every tab's parameters, also of tabs not built yet
        camera = self.cameras.views[0].plotter.camera if self.cameras.views else None
        mesh_path = self.document.path
        return {
            "schema_version": 1,
            "mesh": str(mesh_path.resolve()) if mesh_path else None,
            "mesh_sha256": _sha256(mesh_path) if mesh_path else None,
            "tab": self.tabs.tabText(self.tabs.currentIndex()),
            "camera": None
            if camera is None
            else {
                "position": list(camera.position),
                "focal_point": list(camera.focal_point),
                "up": list(camera.up),
                "parallel": bool(camera.parallel_projection),
            },
            "panels": {type(p).__name__: p.get_state() for p in self.panels},
        }

    def save_session_dialog(self) -> None:
        path, _ = QFileDialog.getSaveFileName(
            self, "Save session", "demo.mdsession", "Sessions (*.mdsession *.json)"
        )
        if path:
            self.save_session(Path(path))

    def save_session(self, path: Path) -> bool:
        text = json.dumps(self.session_state(), indent=2)
        try:
            atomic_write(path, lambda tmp: tmp.write_text(text))
        except OSError as exc:
            self.show_error("Cannot save session", f"{path}: {exc}")
            return False
        return True

    def open_session_dialog(self) -> None:
        path, _ = QFileDialog.getOpenFileName(
            self, "Open session", str(Path.cwd()), "Sessions (*.mdsession *.json)"
        )
        if path:
            self.open_session(Path(path))

    def open_session(self, path: Path) -> bool:
        """Load the session's mesh (warning if its file changed), tab, parameters and camera."""
        try:
            state = json.loads(path.read_text())
            mesh = Path(state["mesh"]) if state.get("mesh") else None
        except (OSError, ValueError, KeyError, TypeError) as exc:
            self.show_error("Cannot open session", f"{path}: not a session file ({exc})")
            return False
        if mesh is not None:
            if not self.open_mesh(mesh, background=False):
                return False
            if state.get("mesh_sha256") and _sha256(mesh) != state["mesh_sha256"]:
                self.statusBar().showMessage(
                    f"warning: {mesh.name} changed since the session was saved", 10000
                )
        self.build_all_pending()
        for panel in self.panels:
            panel.set_state(state.get("panels", {}).get(type(panel).__name__, {}))
        for i in range(self.tabs.count()):
            if self.tabs.tabText(i) == state.get("tab"):
                self.tabs.setCurrentIndex(i)
        camera = state.get("camera")
        if camera and self.cameras.views:
            cam = self.cameras.views[0].plotter.camera
            cam.position = camera["position"]
            cam.focal_point = camera["focal_point"]
            cam.up = camera["up"]
            cam.parallel_projection = camera["parallel"]
            self.cameras.render_all()
        return True


def _sha256(path: Path) -> str | None:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None
