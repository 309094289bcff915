"""Ctrl-C in a command: ``error: interrupted``, exit status 130, no temporary file left,
whatever the command was doing (an import, a compiled pass, a write).

Deterministic: SIGINT is sent a delay after a marker the child prints (its handler
installed; or its first whole run done), and the commands cannot finish on their own
within the test (10⁵ Taubin steps; a reconstruction run again and again), so every run
must end interrupted: exit 0 is a failure, not a "fast machine"."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import pytest

from tests.cli_process import ROOT, headless_env

MARKER = "test-marker: ready for Ctrl-C"

AS_THE_COMMAND = textwrap.dedent(
    f"""
    import os, runpy, signal, sys

    real_signal = signal.signal

    def spied(signum, handler):  # the marker, the moment app.cli installs its handler
        previous = real_signal(signum, handler)
        if signum == signal.SIGINT and getattr(handler, "__name__", "") == "_end_interrupted":
            os.write(2, b"{MARKER}\\n")
        return previous

    signal.signal = spied
    sys.argv = ["mesh-duality", *sys.argv[1:]]
    runpy.run_module("mesh_duality.app.cli", run_name="__main__", alter_sys=True)
    """
)
"""``python -m mesh_duality.app.cli ARGV`` (run as ``__main__``, as the console script runs
it), printing the marker when the command's Ctrl-C handler is installed (before the
imports of app.cli)."""

AGAIN_AND_AGAIN = textwrap.dedent(
    f"""
    import os, signal, sys
    from mesh_duality.app import cli

    signal.signal(signal.SIGINT, cli._end_interrupted)  # as console_main installs it
    argv = sys.argv[1:]
    cli.main(argv)  # the first run: numba imported, its kernels loaded
    os.write(2, b"{MARKER}\\n")
    for _ in range(10_000):  # hours: the run the interrupt lands in is never the last
        cli.main(argv)
    os.write(2, b"never interrupted\\n")
    """
)
"""A command run again and again in one process, the marker after its first run."""


def interrupted(code: str, argv: list[str], after: float, cwd) -> subprocess.CompletedProcess:
    """Run ``code`` with ``argv``; once it prints :data:`MARKER`, wait ``after`` seconds and
    send SIGINT (as a terminal's Ctrl-C is: to its process group)."""
    child = subprocess.Popen(
        [sys.executable, "-c", code, *argv],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        encoding="utf-8",
        env=headless_env(),
        cwd=cwd,
        start_new_session=True,
    )
    lines: list[str] = []
    marked = threading.Event()

    def read() -> None:  # the whole of stderr, so that the child never blocks on a full pipe
        assert child.stderr is not None
        for line in child.stderr:
            if line.rstrip("\n") == MARKER:
                marked.set()
            else:
                lines.append(line)

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        deadline = time.monotonic() + 300
        while not marked.wait(0.05):
            if child.poll() is not None or time.monotonic() > deadline:
                reader.join(10)
                child.stderr.close()  # type: ignore[union-attr]
                pytest.fail(f"no marker (exit {child.returncode}): {''.join(lines)}")
        time.sleep(after)
        sent = time.perf_counter()
        os.killpg(child.pid, signal.SIGINT)
        child.wait(timeout=60)
    except subprocess.TimeoutExpired:
        child.kill()
        pytest.fail(f"still running 60 s after Ctrl-C {after} s after the marker")
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    seconds = time.perf_counter() - sent
    reader.join(10)
    child.stderr.close()  # type: ignore[union-attr]
    result = subprocess.CompletedProcess(child.args, child.returncode, "", "".join(lines))
    result.seconds_to_end = seconds  # type: ignore[attr-defined]
    return result


# just after the handler (app.cli's imports), then loading, then smoothing
@pytest.mark.parametrize("after", [0.0, 0.3, 1.0])
def test_ctrl_c_ends_a_command_with_one_line_and_status_130(tmp_path, after):
    # 10^5 Taubin steps on an icosphere: far longer than the test waits
    argv = ["smooth", "icosphere:5", "--method", "taubin", "--iterations", "100000"]
    result = interrupted(AS_THE_COMMAND, [*argv, "-o", str(tmp_path / "out.ply")], after, tmp_path)
    assert result.returncode == 130, result.stderr
    assert result.stderr.splitlines()[-1] == "error: interrupted"
    assert "Traceback" not in result.stderr
    assert result.seconds_to_end < 30  # at once; wide for a busy machine
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # nothing written, nothing left


@pytest.mark.parametrize("after", [0.0, 0.1, 0.2, 0.3, 0.45, 0.6, 0.8])
def test_ctrl_c_in_the_compiled_passes_of_a_large_mesh_is_no_internal_error(tmp_path, after):
    # 327,680 faces: validation and relations run numba's passes; an interrupt raised
    # inside their dispatch came out as "internal error (CPUDispatcher(...) returned a
    # result with an exception set)", or blamed the file, or crashed. The delays spread
    # over one run (the generator, the passes, the solve); the runs never end by themselves.
    argv = ["reconstruct", "icosphere:7", "--method", "least-squares", "--json"]
    result = interrupted(AGAIN_AND_AGAIN, argv, after, tmp_path)
    assert result.returncode == 130, result.stderr
    assert result.stderr.splitlines()[-1] == "error: interrupted"
    assert "internal error" not in result.stderr and "Traceback" not in result.stderr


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
        [sys.executable, "-c", code], capture_output=True, text=True, encoding="utf-8",
        env=headless_env(), cwd=ROOT, timeout=60,
    )  # fmt: skip
    assert result.returncode == 130 and result.stderr == "error: interrupted\n"
    assert target.read_text("utf-8") == "the user's file\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mesh.off"]
