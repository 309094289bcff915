"""The stderr line of a step still running after its threshold (app.commands.slow_steps)."""

from __future__ import annotations

import io

from mesh_duality.app.commands.slow_steps import SlowSteps


def test_a_step_over_its_threshold_gets_one_line_and_a_quick_one_none():
    stream = io.StringIO()
    steps = SlowSteps("claims", stream, threshold=0.0)
    steps.step("[9/15] LSQ noise")
    steps.close()
    assert stream.getvalue() == "claims: [9/15] LSQ noise …\n"  # once, though close looks too

    quiet = io.StringIO()
    steps = SlowSteps("claims", quiet, threshold=3600.0)
    steps.step("[1/15] Theorem 1")
    steps.close()
    assert quiet.getvalue() == ""


def test_an_idle_watcher_prints_nothing():
    stream = io.StringIO()
    steps = SlowSteps("figures", stream, threshold=3600.0)
    steps.step("[1/1] fig6: starting")
    steps.idle()  # fig6 is done
    steps.threshold = 0.0  # an hour later: still nothing running, nothing to say
    steps.close()
    assert stream.getvalue() == ""
