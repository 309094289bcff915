"""No exception crosses a Qt virtual: every Python override Qt calls turns one into the
window's error dialog and a log line.

Qt calls Python from C++: event filters (presentation mode's filter is application-wide),
``showEvent``, paint and resize handlers, ``event``, drag and drop, and the slots connected
to signals. An exception that escapes one of them unwinds into C++: PySide prints it and
returns a default, or, inside nested filter calls, leaves an exception set that a later
call reports as ``SystemError: Error calling Python override …`` (a segfault in
libshiboken6 in issue 32). So:

* :func:`qt_virtual` wraps an override: an exception becomes :func:`report` and the
  override returns its default (``False`` for an event filter: the event goes on);
* :func:`install_excepthook` routes what still reaches ``sys.excepthook`` (a slot connected
  to a signal) to the same :func:`report`;
* :func:`report` shows the window's error dialog (:meth:`MainWindow.show_error`, one at a
  time for a repeated message) and logs the traceback (``logging`` and the Messages dock).

:data:`reported` keeps every report of the process, so a test (and the monkey) can see an
exception that a guard swallowed.
"""

from __future__ import annotations

import functools
import logging
import sys
import traceback
from collections.abc import Callable
from typing import Any

log = logging.getLogger("mesh_duality.gui")

TITLE = "Unexpected error"
reported: list[str] = []
"""Every message :func:`report` gave in this process (tests clear it)."""
_reporting = False


def _window():
    """The main window, if one is open (the dialog's parent)."""
    from PySide6.QtWidgets import QApplication

    app = QApplication.instance()
    if app is None:
        return None
    windows = [
        w for w in app.topLevelWidgets() if hasattr(w, "show_error") and hasattr(w, "log_dock")
    ]
    shown = [w for w in windows if w.isVisible()]  # (a closed window may linger a while)
    return (shown or windows or [None])[-1]


def describe(exc: BaseException) -> str:
    """The exception in one line: its message, with its type when that says more."""
    text = " ".join(str(exc).split())
    name = type(exc).__name__
    return f"{name}: {text}" if text else name


def report(exc: BaseException, where: str, tb=None) -> None:
    """Show ``exc`` (raised in ``where``) in the window's error dialog and log it."""
    global _reporting
    details = "".join(traceback.format_exception(type(exc), exc, tb or exc.__traceback__))
    message = f"{where} failed: {describe(exc)}"
    reported.append(message)
    log.error("%s\n%s", message, details)
    if _reporting:  # the dialog itself raised: the log line is all we can do
        return
    _reporting = True
    try:
        window = _window()
        if window is None:
            sys.stderr.write(f"mesh-duality: {message}\n{details}")
            return
        box = getattr(window, "error_dialog", None)
        if box is not None and box.isVisible() and box.text() == message:
            return  # the same error again (a paint handler at every frame): one dialog
        window.show_error(TITLE, message)
    except Exception:  # never let the report itself cross into Qt
        sys.stderr.write(f"mesh-duality: {message}\n{details}")
        traceback.print_exc()
    finally:
        _reporting = False


def qt_virtual(default: Any = None, where: str | None = None) -> Callable:
    """Decorate a Python override that Qt calls: an exception is reported (:func:`report`)
    and the override returns ``default`` instead of raising into C++."""

    def decorate(method: Callable) -> Callable:
        name = where or method.__qualname__

        @functools.wraps(method)
        def wrapper(*args, **kwargs):
            try:
                return method(*args, **kwargs)
            except Exception as exc:  # reported to the user, never into C++
                report(exc, name)
                return default

        wrapper.__qt_guarded__ = True  # type: ignore[attr-defined]
        return wrapper

    return decorate


def install_excepthook() -> Callable:
    """Route uncaught exceptions (a slot connected to a signal) to :func:`report`; returns
    the previous hook (KeyboardInterrupt and SystemExit keep it)."""
    previous = sys.excepthook

    def hook(kind, value, tb) -> None:
        if issubclass(kind, KeyboardInterrupt | SystemExit):
            previous(kind, value, tb)
            return
        where = "A slot"
        frames = traceback.extract_tb(tb)
        if frames:
            where = frames[-1].name if len(frames) == 1 else frames[0].name
        report(value, where, tb)

    sys.excepthook = hook
    return previous
