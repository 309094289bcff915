"""The "Learn" tab: guided lessons through the paper, read from data files (app/lessons/).

A lesson is a sequence of steps (:mod:`app.lessons.loader`). Going to a step loads its
mesh (an asset, a file or a generator spec; not reloaded when it is already the current
one), switches to its tab, sets the parameters it declares on that tab's panel, applies
its camera preset and highlights the controls it names. Panels compute in the background,
so the parameters and the camera are applied again once the jobs the step started have
finished (a slider's range, say, exists only after the reconstruction ran); a panel that
lacks a parameter simply skips it.

While another tab is shown, a lesson bar docked at the bottom of the window carries the
step's text, its equation and Previous / Next, so the explanation stays next to the view.
Equations between ``$ … $`` are typeset with matplotlib mathtext, anything else is shown
as Unicode. "Open lesson file…" reads a teacher's own lesson; an error in it is shown with
its file, line, step and key, and the current lesson stays.
"""

from __future__ import annotations

import html
import time
import traceback
from pathlib import Path

from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (
    QAbstractButton,
    QGraphicsDropShadowEffect,
    QListWidgetItem,
    QWidget,
)

from ....core.errors import MeshError
from ....core.generators import mesh_from_spec
from ...lessons import builtin_lessons
from ...lessons.loader import (
    MAX_STEPS,
    SYNC_MATHTEXT_CHARS,
    Lesson,
    LessonError,
    Step,
    load_lesson,
    mathtext_characters,
    resolve_mesh,
)
from ...loading import load_mesh
from ...schema import Int, Maybe, Table, Text
from ..file_dialogs import open_dialog
from ..guard import qt_virtual
from ..views import MeshView
from .base import Panel
from .learn_layout import LearnLayout
from .lesson_guide import LessonGuide
from .lesson_steps import (
    apply_parameter,
    describe_value,
    panel_module,
    resolve,
    set_equation,
)

LESSON_FILTER = "Lessons (*.toml);;All files (*)"
SETTLE_ROUNDS = 3
"""How many times a step's parameters are applied again as its background jobs finish."""
SETTLE_SECONDS = 8.0
"""… and only within this time after the step was entered (never fight the user)."""
HIGHLIGHT_COLOUR = "#ff8c00"
TAB_LABELS = {
    "mesh": "Mesh & dual",
    "reconstruction": "Reconstruction",
    "noise": "Noise",
    "smoothing": "Smoothing",
    "inspector": "Inspector",
    "claims": "Claims",
    "learn": "Learn",
}


def control_name(panel, key: str) -> str:
    """What the window calls the control ``key`` of ``panel`` (a lesson names controls by
    attribute): a check box's or button's own text, else the key in words."""
    widget = getattr(panel, key, None) if panel is not None else None
    if isinstance(widget, QAbstractButton) and widget.text():
        return widget.text().replace("&&", "\0").replace("&", "").replace("\0", "&")
    return key.replace("_", " ")


# ---------------------------------------------------------------------- the panel


class LearnPanel(LearnLayout, Panel):
    """Plays a lesson: mesh, tab, parameters, camera and highlights of each step."""

    title = "Learn"

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self._lesson: Lesson | None = None
        self.index = 0
        self.started = False
        self.last_error: str | None = None
        self.applied: list[str] = []
        """Parameter keys of the current step that its panel took."""
        self.skipped: list[str] = []
        """Parameter keys of the current step that its panel does not have."""
        self.count_warning = ""
        self.mesh_loaded = True
        self.guide: LessonGuide | None = None
        self._loaded: tuple[str, str] | None = None
        self._loaded_mesh = None
        self._pending: object | None = None
        """The step whose mesh is loading in the background (its token)."""
        self._lesson_job: Path | None = None
        """A lesson file whose equations a worker is checking."""
        self._active: set[str] = set()
        self._settle_rounds = 0
        self._settle_until = 0.0
        self._effects: list[QWidget] = []
        self._tabs_connected = False
        self._build()
        self.runner.started.connect(self._job_started)
        self.runner.finished.connect(self._job_finished)
        self._builtin_pending = True
        """The built-in lesson is read when first needed — the tab shown or ``lesson``
        asked for — not at start-up (checking its equations with matplotlib takes 0.3 s)."""

    @property
    def lesson(self) -> Lesson | None:
        """The lesson being played (the built-in one until another is opened)."""
        if self._builtin_pending:
            self._builtin_pending = False
            if self._lesson is None:
                self._open_builtin()
        return self._lesson

    @qt_virtual()
    def showEvent(self, event) -> None:
        _ = self.lesson  # reads the built-in lesson the first time the tab is shown
        super().showEvent(event)

    # ------------------------------------------------------------------ lessons
    def _window(self):
        window = self.window()
        return window if hasattr(window, "tabs") else None

    def _error(self, title: str, message: str) -> None:
        self.last_error = message
        window = self._window()
        if window is not None and hasattr(window, "show_error"):
            window.show_error(title, message)
        else:
            self.step_status.setText(f"<span style='color:#9b1c1c'>{html.escape(message)}</span>")

    def open_dialog(self) -> None:
        start = self.lesson.path.parent if self.lesson and self.lesson.path else None
        open_dialog(self, "Open lesson", LESSON_FILTER, self.open_lesson, start)

    def _open_builtin(self) -> None:
        lessons = builtin_lessons()
        if lessons:
            self.open_lesson(lessons[0], builtin=True)

    def open_lesson(self, path: str | Path, builtin: bool = False, then=None) -> bool:
        """Read the lesson file ``path``; on an error show it and keep the current lesson.

        Everything but its equations is checked here; a lesson with more than
        :data:`~app.lessons.loader.SYNC_MATHTEXT_CHARS` characters of mathtext has them
        checked in a worker, with progress and Cancel, and is shown once they pass.
        The built-in lessons' equations are not parsed (``builtin``, or ``path`` is one of
        :func:`app.lessons.builtin_lessons`: the suite parses them; 1.1 s on a busy core).
        Returns False when it was refused here, True when it is shown or being checked;
        ``then()`` runs once it is shown."""
        path = Path(path)
        builtin = builtin or path.resolve() in {p.resolve() for p in builtin_lessons()}
        try:
            lesson = load_lesson(path, check_equations=False)
        except LessonError as exc:
            self._error("Cannot open lesson", str(exc))
            return False
        if builtin:
            self.set_lesson(lesson)
            if then is not None:
                then()
            return True
        if mathtext_characters(lesson) <= SYNC_MATHTEXT_CHARS:
            try:
                lesson = load_lesson(path)
            except LessonError as exc:
                self._error("Cannot open lesson", str(exc))
                return False
            self.set_lesson(lesson)
            if then is not None:
                then()
            return True
        window = self._window()
        if window is None:
            return False
        self._lesson_job = path
        window.statusBar().showMessage(f"checking the equations of {path.name}…")

        def done(checked: Lesson) -> None:
            self._lesson_job = None
            window.statusBar().clearMessage()
            self.set_lesson(checked)
            if then is not None:
                then()

        def failed(exc: Exception) -> None:
            self._lesson_job = None
            window.statusBar().clearMessage()
            if isinstance(exc, LessonError):
                self._error("Cannot open lesson", str(exc))
            else:
                self._error("Cannot open lesson", f"{path}: {type(exc).__name__}: {exc}")

        self.runner.submit(
            "lesson",
            lambda progress: load_lesson(path, progress=progress),
            on_done=done,
            on_error=failed,
        )
        return True

    def set_lesson(self, lesson: Lesson) -> None:
        self._builtin_pending = False
        self._lesson = lesson
        self.index = 0
        self.started = False
        self._clear_highlights()
        self.lesson_title.setText(lesson.title)
        self.lesson_description.setText(lesson.description)
        self.lesson_description.setVisible(bool(lesson.description))
        self.lesson_file.setText(f"{lesson.path}" if lesson.path else "")
        self.step_list.clear()
        for i, step in enumerate(lesson.steps, start=1):
            item = QListWidgetItem(f"{i:2d}. {step.title}")
            item.setToolTip(f"{TAB_LABELS.get(step.tab, step.tab)} tab, mesh {step.mesh}")
            self.step_list.addItem(item)
        self._show_text()
        if self.guide is not None:
            self.guide.hide()

    # ------------------------------------------------------------------ navigation
    @property
    def current_step(self) -> Step | None:
        if self.lesson is None or not self.lesson.steps:
            return None
        return self.lesson.steps[self.index]

    def next_step(self) -> None:
        if self.lesson is None:
            return
        if not self.started:
            self.go_to(self.index)
        elif self.index + 1 < len(self.lesson.steps):
            self.go_to(self.index + 1)

    def previous_step(self) -> None:
        if self.lesson is not None and self.index > 0:
            self.go_to(self.index - 1)

    def restart(self) -> None:
        self.go_to(0)

    def show_learn_tab(self) -> None:
        window = self._window()
        if window is not None:
            window.tabs.setCurrentWidget(self)

    def go_to(self, index: int) -> bool:
        """Enter step ``index`` (0-based): mesh, tab, parameters, camera, highlights.

        A mesh loaded in the background (a large file, a generator spec) is shown first;
        the step's tab, parameters, camera and highlights follow once it is there (the
        tab is shown at once). The newest step wins: entering another one drops a mesh
        still loading for this one."""
        if self.lesson is None or not 0 <= index < len(self.lesson.steps):
            return False
        step = self.lesson.steps[index]
        self.index = index
        self.started = True
        self._clear_highlights()
        window = self._window()
        if self._pending is not None and window is not None and window.runner.busy("open"):
            window.runner.cancel("open")  # a mesh of the step we left
        token = self._pending = object()

        def enter() -> None:  # the mesh is shown
            if self._pending is token:
                self._pending = None
                self._enter(step, True)

        try:
            loaded = self._load_mesh(step, enter)
        except Exception as exc:  # never let a lesson break the event loop
            loaded = False
            self._error(
                "Lesson step failed",
                f"step {index + 1} ({step.title}): {type(exc).__name__}: {exc}\n"
                + traceback.format_exc(),
            )
        if loaded == "pending":
            target = self.target_panel(step)
            if window is not None and target is not None:
                window.tabs.setCurrentWidget(target)
            self.mesh_loaded = True
            self._show_text()
            return True
        if self._pending is token:
            self._pending = None
            self._enter(step, bool(loaded))
        return True

    def _enter(self, step: Step, loaded: bool) -> None:
        """The step once its mesh is in place (or failed to load)."""
        self._check_counts(step)
        target = self.target_panel(step)
        window = self._window()
        if window is not None and target is not None:
            window.tabs.setCurrentWidget(target)
        self._apply(step, quiet=False)
        self._highlight(step)
        self.mesh_loaded = loaded
        self._settle_rounds = SETTLE_ROUNDS
        self._settle_until = time.monotonic() + SETTLE_SECONDS
        QTimer.singleShot(0, self._settle)
        self._show_text()

    # ------------------------------------------------------------------ step actions
    def target_panel(self, step: Step) -> QWidget | None:
        """The panel of the step's tab in this window, or None if it does not exist."""
        window = self._window()
        if window is None:
            return None
        module = panel_module(step.tab)
        for i in range(window.tabs.count()):
            widget = window.tabs.widget(i)
            if type(widget).__module__ == module:
                return widget
            if getattr(widget, "module", None) == module:  # a tab not built yet: build it
                return window.build_pending(i)
        return None

    def _load_mesh(self, step: Step, then) -> bool | str:
        """Load the step's mesh: True when it is shown, False when it failed (its dialog
        is up), ``"pending"`` when it loads in the background (``then()`` runs once it is
        shown; never when it fails)."""
        base = self.lesson.path.parent if self.lesson and self.lesson.path else None
        try:
            source = resolve_mesh(step.mesh, base)
        except LessonError as exc:
            self._error("Lesson step failed", f"step {self.index + 1}: {exc.reason}")
            return False
        key = (source.kind, str(source.path) if source.path else source.spec)
        if key == self._loaded and self.document.mesh is self._loaded_mesh:
            return True
        window = self._window()
        if window is not None and hasattr(window, "open_mesh"):
            shown: list[bool] = []

            def opened() -> None:
                self._loaded = key
                self._loaded_mesh = self.document.mesh
                shown.append(True)
                then()

            path = source.path if source.kind == "file" else Path(source.spec)
            if not window.open_mesh(path, then=opened):
                return False
            return True if shown else "pending"
        try:  # a panel outside a window: here and now
            if source.kind == "file":
                self.document.set_mesh(load_mesh(source.path), source.path)
            else:
                self.document.set_mesh(mesh_from_spec(source.spec), None)
        except MeshError as exc:
            self._error("Cannot open mesh", f"step {self.index + 1}: {exc}")
            return False
        self._loaded = key
        self._loaded_mesh = self.document.mesh
        return True

    def _check_counts(self, step: Step) -> None:
        mesh = self.document.mesh
        self.count_warning = ""
        if mesh is None or not step.counts:
            return
        have = {"vertices": mesh.n_vertices, "faces": mesh.n_faces, "edges": mesh.n_edges}
        wrong = [
            f"{k} {v} (the mesh has {have[k]})" for k, v in step.counts.items() if have[k] != v
        ]
        if wrong:
            self.count_warning = "this step expects " + ", ".join(wrong)

    def _apply(self, step: Step, quiet: bool) -> None:
        target = self.target_panel(step)
        if not quiet:
            self.applied, self.skipped = [], []
        if target is not None:
            for key, value in step.params.items():
                try:
                    ok = apply_parameter(target, step.tab, key, value)
                except Exception as exc:  # a panel refused the value: say so, carry on
                    ok = False
                    if not quiet:
                        self._error(
                            "Lesson step failed",
                            f"step {self.index + 1}: cannot set {key} = {value!r} on the "
                            f"{TAB_LABELS.get(step.tab, step.tab)} tab: {exc}",
                        )
                if not quiet:
                    (self.applied if ok else self.skipped).append(key)
                elif ok and key in self.skipped:  # its control exists now (after a job)
                    self.skipped.remove(key)
                    self.applied.append(key)
        elif not quiet:
            self.skipped = list(step.params)
        self._apply_camera(step)

    def _apply_camera(self, step: Step) -> None:
        window = self._window()
        if step.camera is None or window is None or self.target_panel(step) is None:
            return
        if step.camera == "reset":
            window.reset_camera()
        else:
            window.view_preset(step.camera)

    def _highlight(self, step: Step) -> None:
        target = self.target_panel(step)
        if target is None:
            return
        for name in step.highlight:
            widget = resolve(target, name)
            if not isinstance(widget, QWidget) or isinstance(widget, MeshView):
                continue  # OpenGL views do not take graphics effects
            if widget.graphicsEffect() is not None:
                continue
            glow = QGraphicsDropShadowEffect(widget)
            glow.setColor(QColor(HIGHLIGHT_COLOUR))
            glow.setBlurRadius(26)
            glow.setOffset(0, 0)
            widget.setGraphicsEffect(glow)
            self._effects.append(widget)

    def _clear_highlights(self) -> None:
        for widget in self._effects:
            try:
                widget.setGraphicsEffect(None)
            except RuntimeError:  # the widget was deleted (rebuilt sliders)
                pass
        self._effects = []

    @property
    def highlighted(self) -> list[QWidget]:
        return list(self._effects)

    # ------------------------------------------------------------------ background jobs
    def _job_started(self, key: str) -> None:
        if key:
            self._active.add(key)

    def _job_finished(self, key: str, _seconds: float) -> None:
        self._active.discard(key)
        if not self._active and self._settle_rounds > 0:
            QTimer.singleShot(0, self._settle)

    def _settle(self) -> None:
        """Apply the step again once the jobs it started are done (see the module doc)."""
        step = self.current_step
        if step is None or self._active or self._settle_rounds <= 0:
            return
        if time.monotonic() > self._settle_until:
            self._settle_rounds = 0
            return
        self._settle_rounds -= 1
        self._apply(step, quiet=True)
        if not self._active:  # nothing new started: the step is in place
            self._settle_rounds = 0
            self._highlight(step)
        self._show_text()

    # ------------------------------------------------------------------ text
    def _show_text(self) -> None:
        step = self.current_step
        n = len(self.lesson.steps) if self.lesson else 0
        if step is None:
            self.step_heading.setText("no lesson")
            return
        self.step_list.blockSignals(True)
        self.step_list.setCurrentRow(self.index)
        self.step_list.blockSignals(False)
        self.step_heading.setText(f"Step {self.index + 1} of {n} — {step.title}")
        tab = TAB_LABELS.get(step.tab, step.tab)
        exists = self.target_panel(step) is not None or self._window() is None
        meta = f"Mesh <b>{html.escape(step.mesh)}</b> · tab <b>{html.escape(tab)}</b>"
        if not exists:
            meta += " <span style='color:#9b1c1c'>(not in this build: the step stays here)</span>"
        if step.camera:
            meta += f" · view <b>{html.escape(step.camera)}</b>"
        self.step_meta.setText(meta)
        panel = self.target_panel(step)
        sets = [f"{control_name(panel, k)} = {describe_value(v)}" for k, v in step.params.items()]
        looks = [control_name(panel, h) for h in step.highlight]
        sets_text = ("Sets " + ", ".join(sets) + ". ") if sets else ""
        sets_text += ("Look at: " + ", ".join(looks) + ".") if looks else ""
        self.step_sets.setText(html.escape(sets_text))
        self.step_text.setText(html.escape(step.text))
        set_equation(self.step_equation, step.equation, dpi=170)
        status = []
        mesh = self.document.mesh
        if self.started and mesh is not None:
            status.append(
                f"Loaded: {mesh.n_vertices} vertices, {mesh.n_edges} edges, {mesh.n_faces} faces."
            )
        if self.started and not self.mesh_loaded:
            status.append("<span style='color:#9b1c1c'>the step's mesh could not be loaded</span>")
        if self.count_warning:
            status.append(f"<span style='color:#9b1c1c'>{html.escape(self.count_warning)}</span>")
        if self.started and self.skipped:
            status.append(
                "Not set (the tab has no such control): " + html.escape(", ".join(self.skipped))
            )
        self.step_status.setText("<br>".join(status))
        self.previous_button.setEnabled(self.started and self.index > 0)
        self.next_button.setText("Start ▶" if not self.started else "Next ▶")
        self.next_button.setEnabled(not self.started or self.index + 1 < n)
        self._update_guide()

    def _ensure_guide(self) -> LessonGuide | None:
        window = self._window()
        if window is None:
            return None
        if self.guide is None:
            self.guide = LessonGuide(self)
            window.addDockWidget(Qt.DockWidgetArea.BottomDockWidgetArea, self.guide)
            self.guide.hide()
        if not self._tabs_connected:
            window.tabs.currentChanged.connect(lambda _i: self._update_guide())
            self._tabs_connected = True
        return self.guide

    def _update_guide(self) -> None:
        guide = self._ensure_guide()
        step = self.current_step
        if guide is None or step is None:
            return
        window = self._window()
        on_other_tab = window.tabs.currentWidget() is not self
        if not (self.started and on_other_tab):
            guide.hide()
            return
        n = len(self.lesson.steps)
        guide.setWindowTitle(f"Lesson: {self.lesson.title}")
        warning = (
            f" <span style='color:#9b1c1c'>({html.escape(self.count_warning)})</span>"
            if self.count_warning
            else ""
        )
        guide.text.setText(
            f"<b>Step {self.index + 1} of {n} — {html.escape(step.title)}.</b>{warning} "
            + html.escape(step.text)
        )
        set_equation(guide.equation, step.equation, dpi=125)
        guide.previous_button.setEnabled(self.index > 0)
        guide.next_button.setEnabled(self.index + 1 < n)
        guide.show()

    # ------------------------------------------------------------------ sessions
    STATE_SCHEMA = Table(
        {"lesson": Maybe(Text(4096, non_empty=True)), "step": Int(0, MAX_STEPS - 1)},
        what="a table of the Learn tab's parameters",
    )

    def get_state(self) -> dict:
        if self._builtin_pending:  # not read yet (the undo history asks at start-up)
            lessons = builtin_lessons()
            path = lessons[0] if lessons else None
        else:
            path = self._lesson.path if self._lesson else None
        return {"lesson": str(path) if path else None, "step": self.index}

    def set_state(self, state: dict) -> None:
        path = state.get("lesson")
        step = state.get("step")

        def go() -> None:
            if isinstance(step, int) and self.lesson and 0 <= step < len(self.lesson.steps):
                self.index = step
                self._show_text()

        if path and (self.lesson is None or str(self.lesson.path) != path):
            self.open_lesson(Path(path), then=go)  # (a long lesson is shown later)
        else:
            go()
