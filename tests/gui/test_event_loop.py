"""Nothing heavy on the GUI thread (issue 32): a long lesson's equations, a generated mesh
and a session's large mesh are made in a worker while the event loop keeps ticking, with
progress and Cancel; a generated mesh beyond the window's limit is refused with a dialog
naming the limit; the newest open wins over a background one still running.

The event loop is watched by a 10 ms QTimer. Its longest gap is compared with a floor
measured in the same test (the same work done on the GUI thread here, or the job's own
duration), never with a fixed number of milliseconds: a busy machine slows both."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from mesh_duality.app.lessons.loader import SYNC_MATHTEXT_CHARS, equation_problem
from mesh_duality.app.sizes import GENERATED_BACKGROUND_FACES, window_face_limit
from mesh_duality.core.generators import icosahedron, octahedron
from mesh_duality.core.io import write_mesh

pytestmark = pytest.mark.gui
SMOOTHING = "Smoothing (Figs. 7, 9, 10)"


class Ticks:
    """A 10 ms timer on the GUI thread; ``max_gap`` is the longest time between two ticks."""

    def __init__(self) -> None:
        from PySide6.QtCore import QTimer

        self.last: float | None = None
        self.max_gap = 0.0
        self.count = 0
        self.timer = QTimer()
        self.timer.setInterval(10)
        self.timer.timeout.connect(self._tick)
        self.timer.start()

    def _tick(self) -> None:
        now = time.perf_counter()
        if self.last is not None:
            self.max_gap = max(self.max_gap, now - self.last)
        self.last = now
        self.count += 1

    def stop(self) -> None:
        self.timer.stop()


def _equation(i: int) -> str:
    """A mathtext equation of 380–400 characters, different for every ``i`` (no cache
    helps)."""
    body = ""
    for j in range(100):
        fraction = f"\\frac{{a_{{{i}}}}}{{b_{{{j}}}}}"
        if len(body) + len(fraction) > 398:
            break
        body += fraction
    return f"${body}$"


def _lesson(path: Path, equations: list[str], mesh: str = "cow.off", tab: str = "mesh") -> Path:
    parts = ['title = "A long lesson"\n']
    for i, equation in enumerate(equations):
        parts.append(
            f'\n[[step]]\ntitle = "S{i}"\nmesh = "{mesh}"\ntab = "{tab}"\n'
            f"text = \"One. Two.\"\nequation = '{equation}'\n"
        )
    path.write_text("".join(parts), encoding="utf-8")
    return path


@pytest.fixture
def learn(window):
    from mesh_duality.app.gui.panels.learn_panel import LearnPanel

    panel = window.panel(LearnPanel)
    window.tabs.setCurrentWidget(panel)
    return panel


def test_a_long_lesson_is_checked_in_a_worker_with_progress_and_cancel(
    window, learn, qtbot, tmp_path
):
    equations = [_equation(i) for i in range(200)]
    assert len(equations[0]) >= 380 and len(set(equations)) == 200
    path = _lesson(tmp_path / "long.toml", equations)
    floor_start = time.perf_counter()  # three of its equations parsed on this thread
    assert all(equation_problem(_equation(1000 + i)) is None for i in range(3))
    floor = time.perf_counter() - floor_start
    before = learn.lesson
    ticks = Ticks()
    start = time.perf_counter()
    assert learn.open_lesson(path)
    call = time.perf_counter() - start
    qtbot.wait(1200)
    ticks.stop()
    assert learn.lesson is before  # 200 equations are still being parsed
    assert window.progress.isVisible() and window.cancel_button.isVisible()
    assert call < floor, f"open_lesson took {call:.2f} s on the GUI thread (floor {floor:.2f} s)"
    assert ticks.max_gap < floor, f"a gap of {ticks.max_gap:.2f} s (floor {floor:.2f} s)"
    assert ticks.count > 10
    window.cancel_button.click()
    assert not window.runner.busy("lesson")
    assert window.runner.wait(30000)
    qtbot.wait(50)
    assert learn.lesson is before  # cancelled: nothing applied
    assert window.error_dialog is None or not window.error_dialog.isVisible()


def test_a_long_lesson_is_shown_once_its_equations_pass(window, learn, qtbot, wait_jobs, tmp_path):
    equations = [_equation(i) for i in range(2)]
    assert sum(map(len, equations)) > SYNC_MATHTEXT_CHARS
    path = _lesson(tmp_path / "two.toml", equations)
    assert learn.open_lesson(path)
    assert learn.step_list.count() != 2  # not yet: in the worker
    wait_jobs(window)
    assert learn.lesson.path == path and learn.step_list.count() == 2


def test_a_long_lessons_bad_equation_is_reported_with_its_line_and_step(
    window, learn, wait_jobs, tmp_path
):
    equations = [_equation(0), _equation(1), "$\\frac{a}{$"]
    path = _lesson(tmp_path / "bad.toml", equations)
    before = learn.lesson
    assert learn.open_lesson(path)
    wait_jobs(window)
    assert learn.lesson is before
    # the third [[step]] header is on line 17, its equation on line 22
    assert window.last_error.startswith(
        f"{path}, line 22 (step 3): the equation is not valid mathtext:"
    ), window.last_error
    assert window.error_dialog.isVisible()


def test_a_lessons_generated_mesh_is_built_in_a_worker(window, learn, qtbot, wait_jobs, tmp_path):
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    path = _lesson(tmp_path / "ico.toml", ["x"], mesh="icosphere:6")
    assert learn.open_lesson(path)
    jobs: list[tuple[str, float, float]] = []
    ticks = Ticks()
    window.runner.finished.connect(lambda key, seconds: jobs.append((key, seconds, ticks.max_gap)))
    learn.next_step()
    assert window.document.mesh.n_faces == 5804  # the cow, until the sphere is ready
    assert window.tabs.currentWidget() is window.panel(MeshPanel)  # the tab at once
    wait_jobs(window, timeout=120000)
    ticks.stop()
    mesh = window.document.mesh
    assert (mesh.n_vertices, mesh.n_faces) == (40962, 81920)  # 20·4⁶ faces, χ = 2
    assert mesh.euler_characteristic == 2
    assert window.document.path is None and window.windowTitle().endswith("icosphere:6")
    _key, seconds, gap = next(j for j in jobs if j[0] == "open")
    assert gap < seconds / 3, f"a gap of {gap:.2f} s while a {seconds:.2f} s job ran"


def test_a_generated_mesh_beyond_the_window_limit_is_refused_naming_it(window, tmp_path):
    limit = window_face_limit()
    level = next(level for level in range(20) if 20 * 4**level > limit)
    spec, faces = f"icosphere:{level}", 20 * 4**level
    before = window.document.mesh
    assert not window.open_mesh(Path(spec))
    expected = (
        f"{spec} would have {faces:,} faces, more than the limit of {limit:,} for a generated "
        "mesh in the window (a quarter of this machine's memory); `mesh-duality generate` "
        "writes larger ones to a file"
    )
    assert window.error_dialog.isVisible() and window.error_dialog.text() == expected
    assert window.document.mesh is before
    window.error_dialog.close()
    session = tmp_path / "s.json"
    assert window.save_session(session)
    state = json.loads(session.read_text())
    state.update(mesh=spec, mesh_sha256=None, tab=SMOOTHING)
    session.write_text(json.dumps(state))
    assert not window.open_session(session)
    assert window.error_dialog.text() == expected
    assert window.document.mesh is before
    assert window.tabs.tabText(window.tabs.currentIndex()) != SMOOTHING


def test_a_sessions_large_mesh_loads_in_a_worker_then_the_session_applies(
    window, wait_jobs, tmp_path
):
    assert 20 * 4**4 >= GENERATED_BACKGROUND_FACES
    session = tmp_path / "s.json"
    assert window.save_session(session)
    state = json.loads(session.read_text())
    state.update(mesh="icosphere:4", mesh_sha256=None, tab="Learn")
    session.write_text(json.dumps(state))
    assert window.open_session(session)
    assert window.document.mesh.n_faces == 5804  # the cow, until the sphere is ready
    wait_jobs(window)
    assert window.document.mesh.n_faces == 5120
    assert window.tabs.tabText(window.tabs.currentIndex()) == "Learn"


def test_an_open_started_later_wins_over_a_background_one(window, qtbot, wait_jobs, tmp_path):
    write_mesh(tmp_path / "octa.ply", octahedron())
    assert window.open_mesh(Path("icosphere:5"), background=True)
    assert window.open_mesh(tmp_path / "octa.ply", background=False)
    wait_jobs(window)
    assert window.runner.wait(30000)
    qtbot.wait(50)  # anything the pool posted is delivered
    assert window.document.path == tmp_path / "octa.ply"
    assert window.document.mesh.n_faces == 8


def test_a_hidden_noise_tab_draws_its_chart_when_shown_not_on_every_new_mesh(
    window, qtbot, wait_jobs, tmp_path
):
    """Fig. 6's figure takes 0.5–5 s of the GUI thread to draw (the monkey's longest gaps);
    a mesh opened on another tab no longer draws it there and then."""
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel
    from mesh_duality.app.gui.panels.noise_panel import NoisePanel

    noise = window.panel(NoisePanel)
    window.tabs.setCurrentWidget(noise)
    qtbot.waitUntil(lambda: noise.chart is not None, timeout=30000)
    wait_jobs(window)
    draws: list[int] = []
    noise.figure.canvas.mpl_connect("draw_event", lambda _event: draws.append(1))
    window.tabs.setCurrentWidget(window.panel(MeshPanel))
    write_mesh(tmp_path / "ico.ply", icosahedron())
    assert window.open_mesh(tmp_path / "ico.ply")
    wait_jobs(window)
    assert draws == []
    window.tabs.setCurrentWidget(noise)
    wait_jobs(window)
    qtbot.waitUntil(lambda: noise.result is not None and len(draws) >= 1, timeout=30000)
    assert noise.result.d_v_sorted.shape == (12,)  # the icosahedron's 12 vertices
