"""The monkey in the suite (issue 32): scripts/monkey.py drives the real window with random
valid actions for ~30 s per seed, two fixed seeds. It fails on any Python exception
(excepthook, unraisable hook, a guard's report), any Qt warning, a dialog with Python's own
words, or an event-loop gap over a generous bound (a busy CI machine must not fail it; the
0.5 s goal is measured by the long mode, ``python scripts/monkey.py``)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.gui

SCRIPT = Path(__file__).parents[2] / "scripts" / "monkey.py"
SECONDS = 30.0
GAP_BOUND = 15.0
"""Seconds: several times the longest gap of the long mode on 2 shared cores."""


def _monkey_module():
    spec = importlib.util.spec_from_file_location("mesh_duality_monkey", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


# (matplotlib warns when a chart's view is resized to a few pixels and pyvista's own chart
# redraw hits it; a warning in a real session, an exception only under filterwarnings=error)
@pytest.mark.filterwarnings("ignore:constrained_layout not applied:UserWarning")
@pytest.mark.parametrize("seed", [7, 20251224])
def test_the_monkey_finds_nothing(window, wait_jobs, tmp_path, seed, capsys):
    monkey_module = _monkey_module()
    lines: list[str] = []
    monkey = monkey_module.Monkey(window, seed, tmp_path, log=lines.append)
    report = monkey.run(seconds=SECONDS)
    wait_jobs(window, timeout=60000)
    log = "\n".join(report.actions)
    with capsys.disabled():
        print(f"\n{report.summary()}")
    assert report.failures == [], f"seed {seed}\n{log}\n\n" + "\n\n".join(report.failures)
    assert len(report.actions) >= 20, log  # it really acted
    assert max(report.gaps) < GAP_BOUND, f"seed {seed}: a gap of {max(report.gaps):.1f} s\n{log}"
    assert window.isVisible()


def test_the_monkey_fails_on_an_exception_in_a_slot(window, tmp_path):
    """The monkey itself can fail: an exception raised inside a Qt slot is caught by its
    hooks and ends the run with the action log."""
    from PySide6.QtCore import QTimer

    monkey_module = _monkey_module()
    monkey = monkey_module.Monkey(window, 1, tmp_path, log=lambda line: None)

    def broken():
        raise RuntimeError("a slot broke")

    QTimer.singleShot(200, broken)
    report = monkey.run(seconds=5.0)
    assert any("RuntimeError: a slot broke" in f for f in report.failures), report.failures
    assert report.actions  # the log to replay it


def test_the_monkey_fails_on_a_qt_warning(window, tmp_path):
    from PySide6.QtCore import QTimer, qWarning

    monkey_module = _monkey_module()
    monkey = monkey_module.Monkey(window, 2, tmp_path, log=lambda line: None)
    QTimer.singleShot(200, lambda: qWarning("the monkey must see this"))
    report = monkey.run(seconds=5.0)
    assert any("the monkey must see this" in f for f in report.failures), report.failures
