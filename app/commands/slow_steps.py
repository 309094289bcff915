"""A stderr line for each step of a command that is still running after a second.

``claims`` and ``figures`` (when stderr is not a terminal, where the bar is redrawn
instead) name their current step here; a daemon thread prints ``<command>: <step> …`` once
the step has run for :data:`THRESHOLD` seconds, so a quick run prints nothing and a slow
one says where it is. The thread only writes: Ctrl-C is the command's own handler
(:mod:`app.cli`), which ends the process at once.
"""

from __future__ import annotations

import sys
import threading
import time
from typing import TextIO

THRESHOLD = 1.0
"""Seconds a step runs before its line is printed."""
POLL = 0.2
"""How often the thread looks (seconds)."""


class SlowSteps:
    """Name steps with :meth:`step`; each one still running after ``threshold`` s is printed."""

    def __init__(self, command: str, stream: TextIO | None = None, threshold: float = THRESHOLD):
        self.command = command
        self.stream = stream if stream is not None else sys.stderr
        self.threshold = threshold
        self._lock = threading.Lock()
        self._text: str | None = None
        self._started = 0.0
        self._printed = True
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._watch, name="slow-steps", daemon=True)
        self._thread.start()

    def step(self, text: str) -> None:
        """``text`` is the step now running (the previous one has ended)."""
        with self._lock:
            self._text, self._started, self._printed = text, time.perf_counter(), False

    def idle(self) -> None:
        """Nothing runs until the next :meth:`step` (the done line said what ended)."""
        with self._lock:
            self._text = None

    def _print_if_slow(self) -> None:
        with self._lock:
            slow = time.perf_counter() - self._started >= self.threshold
            if self._text is None or self._printed or not slow:
                return
            self._printed = True
            line = f"{self.command}: {self._text} …\n"
        self.stream.write(line)
        self.stream.flush()

    def _watch(self) -> None:
        while not self._stop.wait(POLL):
            self._print_if_slow()

    def close(self) -> None:
        """Stop watching (a step already over its threshold is still printed)."""
        self._stop.set()
        self._thread.join()
        self._print_if_slow()
