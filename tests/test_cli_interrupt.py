"""Ctrl-C in a command: ``error: interrupted``, exit status 130, no temporary file left,
whatever the command was doing (an import, a compiled pass, a write)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from tests.cli_process import ROOT, headless_env


def interrupted(argv: list[str], after: float, cwd) -> subprocess.CompletedProcess:
    """``python -m app.cli ARGV`` sent SIGINT ``after`` seconds (as a terminal's Ctrl-C
    is: to its process group)."""
    child = subprocess.Popen(
        [sys.executable, "-m", "mesh_duality.app.cli", *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=headless_env(),
        cwd=cwd,
        start_new_session=True,
    )
    time.sleep(after)
    sent = time.perf_counter()
    os.killpg(child.pid, signal.SIGINT)
    try:
        out, err = child.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        child.kill()
        pytest.fail(f"still running 60 s after Ctrl-C at {after} s")
    result = subprocess.CompletedProcess(child.args, child.returncode, out, err)
    result.seconds_to_end = time.perf_counter() - sent  # type: ignore[attr-defined]
    return result


# importing (app.cli installs its handler before its imports: only Python's own start-up
# and the ``app`` package's import, ~0.1 s, come before it), loading, smoothing
@pytest.mark.parametrize("after", [0.3, 0.5, 1.2])
def test_ctrl_c_ends_a_command_with_one_line_and_status_130(tmp_path, after):
    # 10^5 Taubin steps on an icosphere: far longer than the test waits
    argv = ["smooth", "icosphere:5", "--method", "taubin", "--iterations", "100000"]
    result = interrupted([*argv, "-o", str(tmp_path / "out.ply")], after, tmp_path)
    assert result.returncode == 130, result.stderr
    assert result.stderr.splitlines()[-1] == "error: interrupted"
    assert "Traceback" not in result.stderr
    assert result.seconds_to_end < 10
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # nothing written, nothing left


@pytest.mark.parametrize("after", [0.4, 0.6, 0.7, 0.8, 0.9, 1.0, 1.2])
def test_ctrl_c_in_the_compiled_passes_of_a_large_mesh_is_no_internal_error(tmp_path, after):
    # 327,680 faces: validation and relations run numba's passes; an interrupt raised
    # inside their dispatch came out as "internal error (CPUDispatcher(...) returned a
    # result with an exception set)", or blamed the file, or crashed
    argv = ["reconstruct", "icosphere:7", "--method", "least-squares", "--json"]
    result = interrupted(argv, after, tmp_path)
    if result.returncode == 0:  # (a faster machine: done before the interrupt)
        return
    assert result.returncode == 130, result.stderr
    assert result.stderr.splitlines()[-1] == "error: interrupted"


def test_ctrl_c_during_a_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "mesh.off"
    target.write_text("the user's file\n")
    code = textwrap.dedent(
        f"""
        import os, signal, sys, time
        from pathlib import Path
        from mesh_duality.app import cli
        from mesh_duality.core.io import atomic_write

        signal.signal(signal.SIGINT, cli._end_interrupted)  # as console_main installs it

        def write(tmp: Path) -> None:
            tmp.write_text("half a mesh")
            os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C in the middle of the write
            time.sleep(30)

        atomic_write({str(target)!r}, write)
        """
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=headless_env(),
        cwd=ROOT, timeout=60,
    )  # fmt: skip
    assert result.returncode == 130 and result.stderr == "error: interrupted\n"
    assert target.read_text() == "the user's file\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mesh.off"]
