"""The README's library example runs as written, from a folder that is not the checkout."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def library_example() -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("## Library\n") :]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def run_example(python: str, cwd: Path, env: dict[str, str]) -> list[str]:
    script = cwd / "example.py"
    script.write_text(library_example(), encoding="utf-8")
    result = subprocess.run(
        [python, "-W", "error", str(script)],
        capture_output=True,
        text=True,
        encoding="utf-8",
        cwd=cwd,
        env=env,
        timeout=120,
    )
    assert result.returncode == 0 and result.stderr == "", result.stderr
    return result.stdout.splitlines()


def check_output(lines: list[str]) -> None:
    # icosphere(3): 1,280 faces = dual vertices; Table 1 counts add up to its 642 vertices
    counts = dict(re.findall(r"'(\w+)': (\d+)", lines[0]))
    assert lines[0].startswith("1280 ") and sum(map(int, counts.values())) == 642
    assert lines[1] == "True True"  # rebuilt from the dual alone, to round-off
    noisy, smoothed = float(lines[2]), float(lines[3])
    assert 0.0 < smoothed < noisy  # normals closer to the clean sphere after eq. (8)


def test_the_readme_library_example_runs_from_any_folder(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    lines = run_example(sys.executable, tmp_path, env)
    assert len(lines) == 4, lines
    check_output(lines)
