"""The Learn tab: every step of the built-in lesson sets the state it declares; broken
lesson files give a clear message; teachers' files with their own meshes play."""

from __future__ import annotations

import textwrap

import pytest
from PySide6.QtWidgets import QAbstractButton, QAbstractSlider, QComboBox, QDoubleSpinBox, QSpinBox

from mesh_duality.app.lessons import builtin_lessons
from mesh_duality.app.lessons.loader import load_lesson
from mesh_duality.core.generators import octahedron
from mesh_duality.core.io import write_mesh


@pytest.fixture
def learn(window):
    from mesh_duality.app.gui.panels.learn_panel import LearnPanel

    panel = window.panel(LearnPanel)
    window.tabs.setCurrentWidget(panel)
    return panel


def _declared_value_shown(widget, value) -> bool:
    if isinstance(widget, QComboBox):
        return widget.currentData() == value or widget.currentText() == str(value)
    if isinstance(widget, QAbstractButton) and widget.isCheckable():
        return widget.isChecked() == bool(value)
    if isinstance(widget, QDoubleSpinBox):
        return widget.value() == pytest.approx(float(value))
    if isinstance(widget, QSpinBox | QAbstractSlider):
        return widget.value() == int(value)
    return True  # methods: their effect is the panel's business


def _lesson(path, text: str):
    """Write a lesson file (``text`` dedented, UTF-8) and return its path."""
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def _counts(mesh) -> dict[str, int]:
    return {"vertices": mesh.n_vertices, "faces": mesh.n_faces, "edges": mesh.n_edges}


@pytest.mark.parametrize("path", builtin_lessons(), ids=lambda p: p.name)
def test_every_step_loads_its_mesh_opens_its_tab_and_sets_its_parameters(
    window, learn, wait_jobs, qtbot, path
):
    from mesh_duality.app.gui.panels.learn_panel import panel_module, resolve

    assert learn.open_lesson(path)
    lesson = load_lesson(path)
    modules = {type(window.tabs.widget(i)).__module__ for i in range(window.tabs.count())}
    for i, step in enumerate(lesson.steps):
        assert learn.go_to(i)
        wait_jobs(window)
        qtbot.waitUntil(lambda: learn._settle_rounds == 0, timeout=10000)
        where = f"step {i + 1} ({step.title})"
        mesh = window.document.mesh
        have = _counts(mesh)
        assert {k: have[k] for k in step.counts} == step.counts, where
        assert learn.count_warning == "", where
        current = window.tabs.currentWidget()
        if panel_module(step.tab) in modules:
            assert type(current).__module__ == panel_module(step.tab), where
            assert learn.skipped == [], f"{where}: not set {learn.skipped}"
            for key, value in step.params.items():
                widget = resolve(current, key)
                assert _declared_value_shown(widget, value), f"{where}: {key}"
            assert learn.guide is not None and learn.guide.isVisible() == (current is not learn)
        else:  # the tab is not in this build: the lesson stays where it is
            assert current is learn, where
        assert f"Step {i + 1} of {len(lesson.steps)}" in learn.step_heading.text()


def test_steps_on_the_same_mesh_do_not_reload_it(window, learn, wait_jobs):
    steps = learn.lesson.steps
    cow = [i for i, s in enumerate(steps) if s.mesh == "cow.off"]
    learn.go_to(cow[0])
    wait_jobs(window)
    mesh = window.document.mesh
    learn.go_to(cow[1])
    assert window.document.mesh is mesh


def test_next_previous_and_restart(window, learn, wait_jobs):
    assert not learn.started and learn.next_button.text().startswith("Start")
    learn.next_step()  # Start: step 1
    assert learn.index == 0 and learn.started
    learn.next_step()
    learn.next_step()
    assert learn.index == 2
    learn.guide.previous_button.click()
    assert learn.index == 1
    learn.guide.next_button.click()
    assert learn.index == 2
    learn.restart()
    assert learn.index == 0
    wait_jobs(window)
    learn.guide.lesson_button.click()
    assert window.tabs.currentWidget() is learn and not learn.guide.isVisible()
    learn.previous_step()  # at the first step: stays
    assert learn.index == 0


def test_highlights_are_drawn_and_cleared(window, learn, wait_jobs):
    steps = learn.lesson.steps
    i = next(i for i, s in enumerate(steps) if s.tab == "mesh" and "overlay" in s.highlight)
    learn.go_to(i)
    wait_jobs(window)
    target = window.tabs.currentWidget()
    assert target.overlay in learn.highlighted and target.overlay.graphicsEffect() is not None
    j = next(j for j, s in enumerate(steps) if s.tab == "mesh" and "overlay" not in s.highlight)
    learn.go_to(j)
    assert target.overlay.graphicsEffect() is None


def test_a_lesson_file_with_an_error_names_the_file_and_line(window, learn, tmp_path):
    before = learn.lesson
    path = tmp_path / "broken.toml"
    path.write_text('title = "Broken"\n\n[[step]]\ntitle = "A"\nmesh = "cow.off\n')
    assert not learn.open_lesson(path)
    assert window.error_dialog is not None and window.error_dialog.isVisible()
    message = window.error_dialog.text()
    assert str(path) in message and "line 5" in message
    assert learn.lesson is before


def test_a_missing_key_is_reported_with_its_step(window, learn, tmp_path):
    path = _lesson(
        tmp_path / "missing.toml",
        """\
            title = "Missing"

            [[step]]
            title = "A"
            mesh = "cow.off"
            text = "One. Two."
            equation = "x"
        """,
    )
    assert not learn.open_lesson(path)
    assert "line 3 (step 1): missing required key 'tab'" in window.last_error


def test_a_teachers_lesson_with_its_own_mesh_and_a_generator_plays(
    window, learn, wait_jobs, tmp_path
):
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel
    from mesh_duality.app.gui.panels.reconstruction_panel import ReconstructionPanel

    write_mesh(tmp_path / "octa.ply", octahedron())
    path = _lesson(
        tmp_path / "mine.toml",
        """\
            title = "My lesson"

            [[step]]
            title = "An octahedron"
            mesh = "octa.ply"
            tab = "reconstruction"
            params = { method = "least-squares", show_seed = true }
            counts = { vertices = 6, faces = 8 }
            text = "Six vertices. Eight faces."
            equation = "χ = 6 − 12 + 8 = 2"

            [[step]]
            title = "An icosphere"
            mesh = "icosphere:1"
            tab = "mesh"
            camera = "iso"
            text = "From a generator. No file."
            equation = "$\\\\chi = 2$"
        """,
    )
    assert learn.open_lesson(path)
    assert learn.step_list.count() == 2
    learn.next_step()
    wait_jobs(window)
    assert (window.document.mesh.n_vertices, window.document.mesh.n_faces) == (6, 8)
    recon = window.panel(ReconstructionPanel)
    assert window.tabs.currentWidget() is recon and recon.method_name == "least-squares"
    assert learn.skipped == [] and learn.applied == ["method", "show_seed"]
    assert recon.show_seed.isChecked()
    learn.next_step()
    wait_jobs(window)
    assert window.document.mesh.n_faces == 80  # icosahedron subdivided once
    assert window.tabs.currentWidget() is window.panel(MeshPanel)
    assert learn.guide.equation.pixmap() is not None and not learn.guide.equation.pixmap().isNull()


def test_a_step_whose_mesh_cannot_be_loaded_keeps_the_current_mesh(
    window, learn, wait_jobs, tmp_path
):
    write_mesh(tmp_path / "octa.ply", octahedron())
    path = tmp_path / "vanishing.toml"
    path.write_text(
        'title = "T"\n[[step]]\ntitle = "A"\nmesh = "octa.ply"\ntab = "mesh"\n'
        'text = "One. Two."\nequation = "x"\n'
    )
    assert learn.open_lesson(path)
    (tmp_path / "octa.ply").unlink()
    before = window.document.mesh
    learn.next_step()
    wait_jobs(window)
    assert window.document.mesh is before
    assert "octa.ply" in window.last_error


def test_the_built_in_lesson_is_read_only_when_first_needed(window):
    """Start-up does not pay for checking the lesson's equations (0.3 s): the undo
    history's snapshot names the built-in lesson without reading it."""
    from mesh_duality.app.gui.panels.learn_panel import LearnPanel

    learn = window.panel(LearnPanel)
    assert learn._builtin_pending and learn._lesson is None
    assert learn.get_state()["lesson"] == str(builtin_lessons()[0])
    assert learn._lesson is None
    window.tabs.setCurrentWidget(learn)
    assert learn._lesson is not None and learn._lesson.path == builtin_lessons()[0]


def test_a_step_names_the_controls_it_sets_as_the_window_labels_them(window, learn):
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    learn.next_step()  # step 1 switches the dual graph and the dual edges on
    mesh_panel = window.panel(MeshPanel)
    step = learn.current_step
    assert {"overlay", "show_dual_edges"} <= set(step.params)
    text = learn.step_sets.text()
    assert f"{mesh_panel.overlay.text()} = on" in text  # "Dual graph on primal (Fig. 1)"
    assert f"{mesh_panel.show_dual_edges.text()} = on" in text
    assert "overlay =" not in text and "show dual edges" not in text
