"""app.malloc: with glibc's mmap threshold fixed, a freed array leaves the process."""

from __future__ import annotations

import platform
import subprocess
import sys

import pytest

from mesh_duality.app import malloc

glibc = pytest.mark.skipif(platform.libc_ver()[0] != "glibc", reason="glibc's allocator only")

CHILD = """
import sys
import numpy as np
from mesh_duality.app import malloc
print(malloc.return_freed_memory() if sys.argv[1] == "on" else False)
def rss():
    with open("/proc/self/status") as fh:
        return next(int(l.split()[1]) * 1024 for l in fh if l.startswith("VmRSS:"))
a = np.ones(3 * 2**20)  # 24 MiB, freed: glibc's threshold rises to its size
del a
before = rss()
b = np.ones(2**21)  # 16 MiB, filled, then freed
del b
print(rss() - before)
"""


def _freed_but_resident(mode: str) -> tuple[str, int]:
    out = subprocess.run(
        [sys.executable, "-c", CHILD, mode],
        capture_output=True,
        text=True,
        encoding="utf-8",
        check=True,
    ).stdout.split()
    return out[0], int(out[1])


@glibc
def test_a_freed_array_leaves_the_process_only_with_the_threshold_fixed():
    set_, kept_on = _freed_but_resident("on")
    _, kept_off = _freed_but_resident("off")
    assert set_ == "True"
    assert kept_off > 12 * 2**20  # glibc's own rule: the 16 MiB stay in the heap
    assert kept_on < 2 * 2**20  # fixed threshold: they were unmapped


def test_a_threshold_the_user_set_is_kept(monkeypatch):
    monkeypatch.setenv("MALLOC_MMAP_THRESHOLD_", "65536")
    assert malloc.return_freed_memory() is False


@pytest.mark.parametrize(("command", "fixed"), [("smooth", True), ("info", False)])
def test_the_cli_fixes_the_threshold_for_smooth_only(command, fixed, tmp_path, monkeypatch):
    """reconstruct, dual and info pay for the fixed threshold in page faults (docstring of
    app.malloc): only smooth, whose peak it lowers at no cost in time, sets it."""
    from mesh_duality.app import cli
    from mesh_duality.app.assets import asset_path

    calls: list[bool] = []
    monkeypatch.setattr(malloc, "return_freed_memory", lambda: calls.append(True) or True)
    mesh = str(asset_path("cow.off"))
    argv = {"smooth": ["smooth", mesh, "--method", "dual", "-o", str(tmp_path / "s.ply")]}
    assert cli.main(argv.get(command, [command, mesh])) == 0
    assert calls == ([True] if fixed else [])
