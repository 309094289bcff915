"""``mesh-duality`` run in a fresh process, for the command-line tests."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def headless_env(*also: str) -> dict[str, str]:
    """This process's environment without a display (nor the variables ``also``)."""
    dropped = {"DISPLAY", "WAYLAND_DISPLAY", *also}
    return {k: v for k, v in os.environ.items() if k not in dropped}


def run_python(
    args: list[str], env: dict[str, str] | None = None, cwd: Path = ROOT, timeout: float = 180
) -> subprocess.CompletedProcess:
    """``python ARGS`` in a fresh process (this interpreter), its output read as UTF-8 text."""
    return subprocess.run(
        [sys.executable, *args],
        capture_output=True,
        text=True,
        encoding="utf-8",
        env=env,
        cwd=cwd,
        timeout=timeout,
    )


def run_cli(
    *argv: str, cwd: Path = ROOT, env: dict[str, str] | None = None, timeout: float = 180
) -> subprocess.CompletedProcess:
    """``python -m mesh_duality.app.cli ARGV`` in a fresh process: nothing registered by other tests
    (e.g. the VTK formats), no display unless ``env`` gives one."""
    return run_python(
        ["-m", "mesh_duality.app.cli", *argv],
        env=headless_env() if env is None else env,
        cwd=cwd,
        timeout=timeout,
    )


def python_output(code: str, env: dict[str, str] | None = None, timeout: float = 300) -> str:
    """The output of ``python -c CODE`` (dedented) in a fresh process started from this
    checkout (modules imported once per process), which must succeed."""
    result = run_python(["-c", textwrap.dedent(code)], env=env, timeout=timeout)
    assert result.returncode == 0, result.stderr
    return result.stdout.strip()
