"""Undo / redo of parameter changes and vertex edits ("Teaching mode").

The history stores *recipes*, never whole meshes: a parameter change is
``(panel class name, old state, new state)`` of the panel's ``get_state()`` dict; a vertex
edit is the moved vertex indices with their old and new positions (the delta of one drag,
recorded once per drag, not per mouse move). Storing both ends instead of ``p + d`` makes
undo restore the positions bit for bit.

:class:`StateWatcher` notices parameter changes: every value-changing signal of a panel's
widgets schedules a debounced snapshot of all panels' ``get_state()``; a difference to the
last snapshot becomes one :class:`ParameterChange` per panel.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from PySide6.QtCore import QObject, QTimer, Signal
from PySide6.QtWidgets import QAbstractButton, QAbstractSlider, QComboBox, QDoubleSpinBox, QSpinBox

if TYPE_CHECKING:
    from .document import Document
    from .panels.base import Panel

PAPER_DEFAULTS: dict[str, dict] = {
    "SmoothingPanel": {"lambda": 0.6, "mu": -0.5640, "k": 10},
    "ClaimsPanel": {"lambda": 0.6, "mu": -0.5640},
    "ReconstructionPanel": {"method": "auto"},
}
"""The paper's parameters (Sec. 5: λ = 0.6, μ = −0.5640, k = 10; Fig. 6: e = 5e-6), as the
``set_state`` keys of the panels that expose them. The noise panel's e is set on its
``epsilon`` spin box (it has no state dict)."""

PAPER_EPSILON = 5e-6


@dataclass
class ParameterChange:
    """A panel's ``get_state()`` before and after one user action."""

    panel: str
    old: dict
    new: dict

    @property
    def text(self) -> str:
        keys = sorted(
            k for k in set(self.old) | set(self.new) if self.old.get(k) != self.new.get(k)
        )
        return f"{self.panel}: {', '.join(keys)}"


@dataclass
class VertexMove:
    """One drag (or typed displacement) of vertices: their indices, old and new positions."""

    indices: np.ndarray
    old: np.ndarray
    new: np.ndarray

    @property
    def delta(self) -> np.ndarray:
        return self.new - self.old

    @property
    def text(self) -> str:
        return f"move vertex {', '.join(str(int(i)) for i in self.indices[:3])}"


Change = ParameterChange | VertexMove


class History(QObject):
    """Undo and redo stacks of :data:`Change` entries, applied to the document and panels."""

    changed = Signal()

    def __init__(self, document: Document, panels: list[Panel], parent=None) -> None:
        super().__init__(parent)
        self.document = document
        self.panels = panels
        self.undo_stack: list[Change] = []
        self.redo_stack: list[Change] = []
        self.applying = False
        """True while undo/redo sets states or points (the watcher must not record that)."""
        self.watcher = StateWatcher(self)
        document.mesh_changed.connect(self.clear)

    # ------------------------------------------------------------------ recording
    def push(self, change: Change) -> None:
        self.undo_stack.append(change)
        self.redo_stack.clear()
        self.changed.emit()

    def record_move(self, indices, old, new) -> None:
        """Record one finished drag; a drag that ends where it began is not recorded."""
        old = np.array(old, dtype=np.float64).reshape(-1, 3)
        new = np.array(new, dtype=np.float64).reshape(-1, 3)
        if np.array_equal(old, new):
            return
        self.push(VertexMove(np.atleast_1d(np.asarray(indices, dtype=np.int64)).copy(), old, new))

    def clear(self) -> None:
        """A new mesh: vertex edits of the old one no longer apply."""
        self.undo_stack.clear()
        self.redo_stack.clear()
        self.watcher.rebase()
        self.changed.emit()

    # ------------------------------------------------------------------ undo / redo
    def can_undo(self) -> bool:
        return bool(self.undo_stack)

    def can_redo(self) -> bool:
        return bool(self.redo_stack)

    def undo(self) -> bool:
        return self._step(self.undo_stack, self.redo_stack, forward=False)

    def redo(self) -> bool:
        return self._step(self.redo_stack, self.undo_stack, forward=True)

    def _step(self, source: list[Change], target: list[Change], forward: bool) -> bool:
        """Apply the last change of ``source`` (backward for undo, forward for redo) and
        move it onto ``target``; False when ``source`` is empty."""
        self.watcher.flush()
        if not source:
            return False
        change = source.pop()
        self._apply(change, forward=forward)
        target.append(change)
        self.changed.emit()
        return True

    def _apply(self, change: Change, forward: bool) -> None:
        self.applying = True
        try:
            if isinstance(change, VertexMove):
                mesh = self.document.mesh
                if mesh is None:
                    return
                points = np.array(mesh.points, dtype=np.float64)
                points[change.indices] = change.new if forward else change.old
                self.document.move_points(points)
            else:
                panel = self._panel(change.panel)
                if panel is not None:
                    set_panel_state(panel, change.new if forward else change.old)
        finally:
            self.applying = False
            self.watcher.rebase()

    def _panel(self, name: str) -> Panel | None:
        return next((p for p in self.panels if type(p).__name__ == name), None)

    # ------------------------------------------------------------------ paper defaults
    def reset_to_paper_defaults(self) -> None:
        """λ = 0.6, μ = −0.5640, k = 10, e = 5e-6, method auto, on every panel that has them;
        recorded as ordinary parameter changes, so it can be undone."""
        self.watcher.flush()
        for panel in self.panels:
            defaults = PAPER_DEFAULTS.get(type(panel).__name__)
            if defaults:
                state = dict(panel.get_state())
                state.update(defaults)
                panel.set_state(state)
            epsilon = getattr(panel, "epsilon", None)
            if epsilon is not None and hasattr(epsilon, "setValue"):
                epsilon.setValue(PAPER_EPSILON)
        self.watcher.flush()


EXTRA_EPSILON = "_epsilon"
"""Key under which the history keeps a panel's ``epsilon`` spin box when its own state does
not include it (the noise panel's e of Fig. 6)."""


def panel_state(panel: Panel) -> dict:
    """``panel.get_state()``, plus its e spin box if the state lacks it."""
    state = copy.deepcopy(panel.get_state())
    epsilon = getattr(panel, "epsilon", None)
    if epsilon is not None and hasattr(epsilon, "value") and "epsilon" not in state:
        state[EXTRA_EPSILON] = float(epsilon.value())
    return state


def set_panel_state(panel: Panel, state: dict) -> None:
    """Inverse of :func:`panel_state`."""
    state = dict(state)
    epsilon = state.pop(EXTRA_EPSILON, None)
    panel.set_state(copy.deepcopy(state))
    if epsilon is not None:
        panel.epsilon.setValue(epsilon)


class StateWatcher(QObject):
    """Debounced snapshots of every panel's ``get_state()``; differences become history."""

    DEBOUNCE_MS = 250

    def __init__(self, history: History) -> None:
        super().__init__(history)
        self.history = history
        self.timer = QTimer(self)
        self.timer.setSingleShot(True)
        self.timer.setInterval(self.DEBOUNCE_MS)
        self.timer.timeout.connect(self.flush)
        self.states: dict[str, dict] = {}
        for panel in history.panels:
            self._connect(panel)
        self.rebase()

    def _connect(self, panel: Panel) -> None:
        schedule = self.schedule
        for w in panel.findChildren(QAbstractButton):
            w.toggled.connect(schedule)
        for w in panel.findChildren(QComboBox):
            w.currentIndexChanged.connect(schedule)
        for w in panel.findChildren(QSpinBox) + panel.findChildren(QDoubleSpinBox):
            w.valueChanged.connect(schedule)
        for w in panel.findChildren(QAbstractSlider):
            w.valueChanged.connect(schedule)
            w.sliderReleased.connect(schedule)

    def add_panel(self, panel: Panel) -> None:
        """Watch a panel built after the window (its state so far is the baseline)."""
        self._connect(panel)
        try:
            self.states[type(panel).__name__] = panel_state(panel)
        except Exception:  # as in snapshot: a panel mid-rebuild must not break undo
            pass

    def schedule(self, *_) -> None:
        if not self.history.applying:
            self.timer.start()

    def snapshot(self) -> dict[str, dict]:
        states = {}
        for panel in self.history.panels:
            try:
                states[type(panel).__name__] = panel_state(panel)
            except Exception:  # a panel mid-rebuild must not break undo
                continue
        return states

    def rebase(self) -> None:
        """Take the current states as the baseline without recording anything."""
        self.timer.stop()
        self.states = self.snapshot()

    def flush(self) -> None:
        """Record what changed since the last snapshot (one entry per changed panel)."""
        self.timer.stop()
        if self.history.applying:
            return
        current = self.snapshot()
        for name, new in current.items():
            old = self.states.get(name)
            if old is not None and old != new:
                self.history.push(ParameterChange(name, old, new))
        self.states = current
