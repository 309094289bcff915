"""Screenshots of the Claims and Learn tabs on the default cow mesh.

Run from the repository root under a virtual display:

    xvfb-run -a -s "-screen 0 1600x900x24" env PYTHONPATH=. python \
        screenshots/make_gui_screenshots_teaching.py [--extra DIR]

Writes screenshots/gui-claims.png (every claim measured on the cow, the stability of
eq. (3) selected to show its numbers) and screenshots/gui-learn.png (the built-in lesson at
its Theorem 1 step, back on the Learn tab). With ``--extra DIR`` also
DIR/gui-learn-bar.png: the reconstruction replay step with the lesson bar under the tab.
"""

from __future__ import annotations

import sys
from functools import partial
from pathlib import Path

from _window import extra_dir, open_window, run_steps, shot

HERE = Path(__file__).resolve().parent
SETTLE_MS = 1500


def main(argv: list[str]) -> int:
    from mesh_duality.app.gui.panels.claims_panel import ClaimsPanel
    from mesh_duality.app.gui.panels.learn_panel import LearnPanel

    extra = extra_dir(argv)
    app, window = open_window()
    claims = window.panel(ClaimsPanel)
    learn = window.panel(LearnPanel)
    steps = learn.lesson.steps
    odd_step = next(i for i, s in enumerate(steps) if s.tab == "inspector" and "odd" in s.title)
    replay = next(i for i, s in enumerate(steps) if "step_slider" in s.params)

    shoot = partial(shot, app, window)

    def show_claims():
        window.tabs.setCurrentWidget(claims)

    def select_claim():
        window.runner.wait(30000)
        app.processEvents()
        claims.table.setCurrentCell(claims.row_of("eq3_stability"), 2)

    def lesson_step():
        learn.go_to(odd_step)

    def back_to_learn():
        window.tabs.setCurrentWidget(learn)

    actions = [
        show_claims,
        select_claim,
        shoot(HERE / "gui-claims.png"),
        lesson_step,
        back_to_learn,
        shoot(HERE / "gui-learn.png"),
    ]
    if extra is not None:
        actions += [lambda: learn.go_to(replay), lambda: None, shoot(extra / "gui-learn-bar.png")]

    run_steps(app, window, actions, SETTLE_MS)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
