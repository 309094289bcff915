"""The project's documents belong to it: every link and cited path resolves inside the
repository, nothing cites a file outside it, and the README stays a short user's guide."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCUMENTS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
CITED_PATH = re.compile(r"`((?:core|app|tests|scripts|benchmarks|docs|assets|examples)/[\w./-]+)`")
"""A path of the repository quoted as code, e.g. `core/topology.py` or `app/_compat/`."""
OUTSIDE = re.compile(r"/work/|\.\./shared|(?<![\w/])DESIGN\.md")
"""What a citation of a file outside the repository looked like."""


def _tracked_text_files() -> list[Path]:
    try:
        names = subprocess.run(
            ["git", "ls-files"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            encoding="utf-8",
            check=True,
        ).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("needs a git checkout to know the tracked files")
    suffixes = {".py", ".pyi", ".md", ".toml", ".sh", ".txt", ".cfg", ".json"}
    return [ROOT / n for n in names if Path(n).suffix in suffixes and (ROOT / n).is_file()]


@pytest.mark.parametrize("document", DOCUMENTS, ids=lambda p: p.name)
def test_every_link_and_cited_path_of_a_document_exists(document):
    text = document.read_text(encoding="utf-8")
    missing = []
    for target in re.findall(r"\]\(([^)\s]+)\)", text):  # Markdown links and images
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue
        if not (document.parent / target.split("#", 1)[0]).exists():
            missing.append(target)
    for path in CITED_PATH.findall(text):
        if not (ROOT / path.rstrip(".")).exists():
            missing.append(path)
    assert missing == [], f"{document.name} cites what the repository does not hold"


def test_nothing_cites_a_file_outside_the_repository():
    offenders = []
    for path in _tracked_text_files():
        if path == Path(__file__).resolve():
            continue
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if OUTSIDE.search(line):
                offenders.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()[:80]}")
    assert offenders == []


def test_the_readme_is_a_short_users_guide():
    lines = (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 205, "history and per-round figures belong in docs/benchmarks.md"
    headings = [line for line in lines if line.startswith("## ")]
    for needed in ("## The two commands", "## Command line", "## Library"):
        assert needed in headings
    text = "\n".join(lines)
    assert "scripts/run.sh" in text and "scripts/test.sh" in text
    # one table of ratios against peers, and the CPU they were measured on
    assert text.count("## Speed against peers") == 1
    speed = text[text.index("## Speed against peers") :].split("\n## ")[0]
    assert re.search(r"\*\*(Intel|AMD)[^*]+\*\*", speed), "the CPU the ratios were measured on"
