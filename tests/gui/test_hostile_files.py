"""Shared files that cannot harm (issue 32): every hostile session and lesson of
``tests/data/hostile`` is opened through the real window's open-session / open-lesson path;
each gives the exact message of its manifest in the dialog, and the window is as it was."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

pytestmark = pytest.mark.gui

HOSTILE = Path(__file__).parents[1] / "data" / "hostile"
SESSIONS = json.loads((HOSTILE / "sessions" / "MANIFEST.json").read_text(encoding="utf-8"))
LESSONS = json.loads((HOSTILE / "lessons" / "MANIFEST.json").read_text(encoding="utf-8"))


def _snapshot(window) -> dict:
    """What a session or lesson could change: every tab's parameters, the current tab, the
    camera, the mesh, the lesson and its step."""
    from mesh_duality.app.gui.panels.learn_panel import LearnPanel

    learn = window.panel(LearnPanel)
    return {
        **window._applied_state(),
        "mesh": id(window.document.mesh),
        "path": window.document.path,
        "title": window.windowTitle(),
        "lesson": id(learn.lesson),
        "step": learn.index,
        "visible": [p.isVisible() for p in window.panels],
    }


def _dialog_text(window) -> str:
    assert window.error_dialog is not None and window.error_dialog.isVisible()
    return window.error_dialog.text()


def test_the_corpus_lists_every_file():
    for folder, manifest, suffix in (
        ("sessions", SESSIONS, ".json"),
        ("lessons", LESSONS, ".toml"),
    ):
        on_disk = {
            p.name for p in (HOSTILE / folder).glob(f"*{suffix}") if p.name != "MANIFEST.json"
        }
        assert on_disk == set(manifest)
    assert len(SESSIONS) >= 15 and len(LESSONS) >= 12


@pytest.mark.parametrize("name", sorted(SESSIONS))
def test_a_hostile_session_is_refused_whole_with_its_message(window, name):
    path = HOSTILE / "sessions" / name
    before = _snapshot(window)
    assert not window.open_session(path)
    expected = f"{path}: {SESSIONS[name]}"
    assert window.last_error == expected
    assert _dialog_text(window) == expected
    assert "Error:" not in expected and "Traceback" not in expected
    assert _snapshot(window) == before


@pytest.mark.parametrize("name", sorted(LESSONS))
def test_a_hostile_lesson_is_refused_with_its_line_and_step(window, name):
    from mesh_duality.app.gui.panels.learn_panel import LearnPanel

    learn = window.panel(LearnPanel)
    window.tabs.setCurrentWidget(learn)
    path = HOSTILE / "lessons" / name
    before = _snapshot(window)
    assert not learn.open_lesson(path)
    message = LESSONS[name]
    expected = f"{path}, {message}" if message.startswith("line ") else f"{path}: {message}"
    assert window.last_error == expected
    assert _dialog_text(window) == expected
    assert _snapshot(window) == before


def test_a_good_session_still_opens_and_applies_everything(window, tmp_path):
    from mesh_duality.app.gui.panels.claims_panel import ClaimsPanel
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    mesh_panel, claims = window.panel(MeshPanel), window.panel(ClaimsPanel)
    path = tmp_path / "good.json"
    assert window.save_session(path)
    state = json.loads(path.read_text("utf-8"))
    state["panels"]["MeshPanel"]["show_vertices"] = not mesh_panel.show_vertices.isChecked()
    state["panels"]["ClaimsPanel"] = {"lambda": 0.5, "mu": -0.55}
    state["camera"] = {"position": [3, 2, 1], "focal_point": [0, 0, 0], "up": [0, 0, 1],
                       "parallel": False}  # fmt: skip
    path.write_text(json.dumps(state))
    assert window.open_session(path), window.last_error
    assert mesh_panel.show_vertices.isChecked() == state["panels"]["MeshPanel"]["show_vertices"]
    assert claims.parameters() == (0.5, -0.55)
    assert tuple(window.cameras.views[0].plotter.camera.position) == (3.0, 2.0, 1.0)


def test_a_session_whose_lesson_is_hostile_is_refused_whole(window, tmp_path):
    path = tmp_path / "with_lesson.json"
    lesson = HOSTILE / "lessons" / "hide.toml"
    path.write_text(
        json.dumps(
            {
                "schema_version": 1,
                "panels": {
                    "MeshPanel": {"show_vertices": True},
                    "LearnPanel": {"lesson": str(lesson), "step": 0},
                },
            }
        )
    )
    before = _snapshot(window)
    assert not window.open_session(path)
    assert window.last_error.startswith(f"{path}: panels.LearnPanel.lesson: {lesson}, line 7")
    assert "'hide' is not a parameter of the mesh tab" in window.last_error
    assert _snapshot(window) == before


def test_a_session_file_of_many_megabytes_is_refused_before_it_is_read(window, tmp_path):
    path = tmp_path / "big.json"
    path.write_text('{"tab": "' + "x" * 2_000_000 + '"}')
    before = _snapshot(window)
    assert not window.open_session(path)
    assert window.last_error == (
        f"{path}: the file is 2,000,011 bytes, more than the limit of 1,000,000 for a session"
    )
    assert _snapshot(window) == before


@pytest.mark.parametrize(
    ("tab", "key", "value"),
    [("mesh", "deleteLater", True), ("mesh", "hide", True), ("mesh", "runner.cancel", "open")],
)
def test_apply_parameter_never_calls_a_method_that_is_not_listed(window, tab, key, value):
    """Past the loader too (a step made in code): an unlisted name is refused, the panel
    lives on and the runner keeps its jobs."""
    from mesh_duality.app.gui.panels.lesson_steps import ParameterRefused, apply_parameter
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    panel = window.panel(MeshPanel)
    cancelled = []
    window.runner.cancel = lambda *a: cancelled.append(a)
    with pytest.raises(
        ParameterRefused, match=re.escape(f"{key!r} is not a parameter of the mesh tab")
    ):
        apply_parameter(panel, tab, key, value)
    assert panel.isVisible() and cancelled == []
    assert panel in window.panels and window.tabs.indexOf(panel) == 0


def test_apply_parameter_checks_the_value_again(window):
    from mesh_duality.app.gui.panels.lesson_steps import apply_parameter
    from mesh_duality.app.gui.panels.reconstruction_panel import ReconstructionPanel
    from mesh_duality.app.schema import SchemaError

    panel = window.panel(ReconstructionPanel)
    with pytest.raises(SchemaError, match=r"params\.step_slider: must be a whole number"):
        apply_parameter(panel, "reconstruction", "step_slider", 1e30)
    assert apply_parameter(panel, "reconstruction", "show_seed", True)
    assert panel.show_seed.isChecked()


def test_every_listed_lesson_parameter_is_a_control_or_action_of_its_tab(window, wait_jobs):
    """app.lessons.loader.PARAMETERS against the real panels: each name is there, of the
    kind its checker says (a check box for true/false, a button to press, an action to
    call, a combo box for a choice, a number box or slider for a number), so the list
    cannot drift from the widgets."""
    from PySide6.QtWidgets import QAbstractButton, QAbstractSlider, QComboBox, QWidget

    from mesh_duality.app.gui.panels.lesson_steps import resolve
    from mesh_duality.app.gui.panels.reconstruction_panel import (
        KERNEL_STEPS,
        ReconstructionPanel,
    )
    from mesh_duality.app.lessons.loader import PARAMETERS, Call
    from mesh_duality.app.schema import Bool, Choice, Float, Int, Press

    panels = {p.__module__.rsplit(".", 1)[1].removesuffix("_panel"): p for p in window.panels}
    recon = window.panel(ReconstructionPanel)
    window.tabs.setCurrentWidget(recon)
    recon.run()
    wait_jobs(window)  # (its kernel sliders exist once a reconstruction has run)
    for tab, names in PARAMETERS.items():
        panel = panels[tab]
        for name, spec in names.items():
            obj = resolve(panel, name)
            if name.startswith("kernel_sliders.") and obj is None:
                continue  # (as many as the kernel's dimension)
            assert obj is not None, (tab, name)
            if isinstance(spec, Call):
                assert callable(obj) and not isinstance(obj, QWidget), (tab, name)
            elif isinstance(spec, Press):
                assert isinstance(obj, QAbstractButton) and not obj.isCheckable(), (tab, name)
            elif isinstance(spec, Bool):
                assert isinstance(obj, QAbstractButton) and obj.isCheckable(), (tab, name)
            elif isinstance(spec, Choice):
                assert isinstance(obj, QComboBox), (tab, name)
                items = {obj.itemData(i) or obj.itemText(i) for i in range(obj.count())}
                assert set(spec.choices) <= items | {obj.itemText(i) for i in range(obj.count())}
            else:
                assert isinstance(spec, Int | Float)
                assert (
                    isinstance(obj, QAbstractSlider)
                    or hasattr(obj, "setValue")
                    or hasattr(obj, "set_value")
                ), (tab, name)
    assert PARAMETERS["reconstruction"]["kernel_sliders.0"].maximum == KERNEL_STEPS
