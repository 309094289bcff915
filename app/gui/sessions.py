"""Sessions: the mesh (path and hash), tab, panel parameters and camera, saved as JSON so
that teachers can prepare demos.

A session file is shared data: :meth:`Sessions.check_session` validates all of it against
:func:`session_schema` (types, ranges, finite numbers, sizes, nesting depth, a camera that
can look somewhere) before anything is applied, and a file is applied whole or not at
all: a refused file leaves the window as it was, with a dialog naming the field and the
problem.
"""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path

from ...core.io import atomic_write
from ..schema import (
    Bool,
    Choice,
    Int,
    Maybe,
    SchemaError,
    Table,
    Text,
    Vector3,
    check_depth,
)
from .file_dialogs import open_dialog, save_dialog

SESSION_FILTER = "Sessions (*.mdsession *.json)"
MAX_SESSION_BYTES = 1_000_000
"""Largest session file (a saved one is about 1 kB)."""
CAMERA = Table(
    {
        "position": Vector3(),
        "focal_point": Vector3(),
        "up": Vector3(non_zero=True),
        "parallel": Bool(),
    },
    required=("position", "focal_point", "up"),
    what="a table with position, focal_point, up and parallel",
)


def session_schema(tab_titles: tuple[str, ...], panels: dict[str, Table]) -> Table:
    """The schema of a session file of a window with these tabs and panels."""
    return Table(
        {
            "schema_version": Int(1, 1),
            "mesh": Maybe(Text(4096, non_empty=True)),
            "mesh_sha256": Maybe(Text(128)),
            "tab": Maybe(Choice(tab_titles)),
            "camera": Maybe(CAMERA),
            "panels": Table(panels, what="a table of the tabs' parameters by panel"),
        },
        what="a JSON object (a session file)",
    )


class SessionError(ValueError):
    """A session file that is refused (its message names the field and the problem)."""


class Sessions:
    """Session part of :class:`~app.gui.main_window.MainWindow` (a mixin)."""

    def session_state(self) -> dict:
        self.build_all_pending()  # every tab's parameters, also of tabs not built yet
        mesh_path = self.document.path
        return {
            "schema_version": 1,
            "mesh": str(mesh_path.resolve()) if mesh_path else None,
            "mesh_sha256": _sha256(mesh_path) if mesh_path else None,
            **self._applied_state(),
        }

    def save_session_dialog(self) -> None:
        save_dialog(self, "Save session", "demo.mdsession", SESSION_FILTER, self.save_session)

    def save_session(self, path: Path) -> bool:
        text = json.dumps(self.session_state(), indent=2)
        try:
            atomic_write(path, lambda tmp: tmp.write_text(text))
        except OSError as exc:
            self.show_error("Cannot save session", f"{path}: {exc}")
            return False
        return True

    def open_session_dialog(self) -> None:
        open_dialog(self, "Open session", SESSION_FILTER, self.open_session)

    def read_session(self, path: Path) -> dict:
        """The checked contents of the session file ``path`` (nothing is applied);
        :class:`SessionError` says what is wrong."""
        try:
            size = path.stat().st_size
            if size > MAX_SESSION_BYTES:
                raise SessionError(
                    f"the file is {size:,} bytes, more than the limit of "
                    f"{MAX_SESSION_BYTES:,} for a session"
                )
            raw = path.read_bytes()
        except OSError as exc:
            raise SessionError(f"cannot read the file ({exc.strerror or exc})") from None
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise SessionError("not a session file: it is not UTF-8 text") from None
        try:
            check_depth(text)
            state = json.loads(text)  # (NaN and Infinity are read: the schema names them)
        except SchemaError as exc:
            raise SessionError(f"not a session file: {exc}") from None
        except json.JSONDecodeError as exc:
            raise SessionError(
                f"not a session file: not valid JSON ({exc.msg}, line {exc.lineno}, "
                f"column {exc.colno})"
            ) from None
        except RecursionError:  # (check_depth stops this first; kept for safety)
            raise SessionError("not a session file: nested too deeply") from None
        return self.check_session(state)

    def check_session(self, state: object) -> dict:
        """``state`` (a parsed session file) checked whole against :func:`session_schema`;
        :class:`SessionError` names the first field that is wrong."""
        self.build_all_pending()  # every tab's schema
        titles = tuple(self.tabs.tabText(i) for i in range(self.tabs.count()))
        panels = {type(p).__name__: p.STATE_SCHEMA for p in self.panels}
        try:
            checked = session_schema(titles, panels).check(state, "")
            camera = checked.get("camera")
            if camera is not None:
                _check_camera(camera)
            lesson = checked.get("panels", {}).get("LearnPanel", {}).get("lesson")
            if lesson:
                _check_lesson(lesson)
        except SchemaError as exc:
            raise SessionError(str(exc)) from None
        return checked

    def open_session(self, path: Path) -> bool:
        """Load the session's mesh (warning if its file changed), tab, parameters and camera:
        all of them once the whole file has passed :meth:`read_session`, or none.

        A large mesh (a file or a generator spec, :meth:`open_mesh`) is loaded in the
        background; the rest of the session is applied once it is shown. Returns False
        when the session was refused, True when it was applied or its mesh is loading."""
        try:
            state = self.read_session(path)
        except SessionError as exc:
            self.show_error("Cannot open session", f"{path}: {exc}")
            return False
        mesh = Path(state["mesh"]) if state.get("mesh") else None
        if mesh is None:
            return self._apply_checked_session(path, state, None)
        outcome: list[bool] = []
        started = self.open_mesh(
            mesh, then=lambda: outcome.append(self._apply_checked_session(path, state, mesh))
        )
        if not started:
            return False  # (its own dialog; nothing else was applied)
        return outcome[0] if outcome else True

    def _apply_checked_session(self, path: Path, state: dict, mesh: Path | None) -> bool:
        """The rest of :meth:`open_session`, once its mesh is shown."""
        if mesh is not None and mesh.is_file():
            if state.get("mesh_sha256") and _sha256(mesh) != state["mesh_sha256"]:
                self.statusBar().showMessage(
                    f"warning: {mesh.name} changed since the session was saved", 10000
                )
        before = self._applied_state()
        try:
            self._apply_session(state)
        except Exception as exc:  # a bug past the schema: put back what was there
            self._apply_session(before)
            self.show_error(
                "Cannot open session",
                f"{path}: the session could not be applied ({type(exc).__name__}: {exc}); "
                "the previous parameters are back",
            )
            return False
        return True

    def _applied_state(self) -> dict:
        """The tab, camera and panel parameters: what :meth:`_apply_session` sets, as they
        are now (saved in a session, and kept to undo a session that fails)."""
        camera = self.cameras.views[0].plotter.camera if self.cameras.views else None
        return {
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

    def _apply_session(self, state: dict) -> None:
        panels = state.get("panels", {})
        for panel in self.panels:
            panel.set_state(panels.get(type(panel).__name__, {}))
        for i in range(self.tabs.count()):
            if self.tabs.tabText(i) == state.get("tab"):
                self.tabs.setCurrentIndex(i)
        camera = state.get("camera")
        if camera and self.cameras.views:
            cam = self.cameras.views[0].plotter.camera
            cam.position = camera["position"]
            cam.focal_point = camera["focal_point"]
            cam.up = camera["up"]
            cam.parallel_projection = camera.get("parallel", False)
            self.cameras.render_all()


def _check_camera(camera: dict) -> None:
    """A camera that looks somewhere: the focal point apart from the position, the view-up
    not along the direction of view."""
    position, focal, up = camera["position"], camera["focal_point"], camera["up"]
    direction = [f - p for f, p in zip(focal, position, strict=True)]
    length = math.sqrt(sum(d * d for d in direction))
    if length == 0 or not math.isfinite(length):
        raise SchemaError("camera.focal_point", "must differ from camera.position")
    cross = (
        direction[1] * up[2] - direction[2] * up[1],
        direction[2] * up[0] - direction[0] * up[2],
        direction[0] * up[1] - direction[1] * up[0],
    )
    up_length = math.sqrt(sum(u * u for u in up))
    if math.sqrt(sum(c * c for c in cross)) <= 1e-9 * length * up_length:
        raise SchemaError("camera.up", "must not point along the direction of view")


def _check_lesson(path: str) -> None:
    """The Learn tab's lesson must itself be a valid lesson file (or the session would be
    applied in part). Its equations are parsed here only when they are short
    (:data:`app.lessons.loader.SYNC_MATHTEXT_CHARS`); a long lesson's are parsed in a worker
    when the Learn tab opens it, and one that fails there leaves the previous lesson (the
    rest of the session applied)."""
    from ..lessons.loader import (
        SYNC_MATHTEXT_CHARS,
        LessonError,
        load_lesson,
        mathtext_characters,
    )

    try:
        lesson = load_lesson(path, check_equations=False)
        if mathtext_characters(lesson) <= SYNC_MATHTEXT_CHARS:
            load_lesson(path)
    except LessonError as exc:
        raise SchemaError("panels.LearnPanel.lesson", f"{exc}") from None


def _sha256(path: Path) -> str | None:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None
