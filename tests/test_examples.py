"""examples/notebook.py runs as a notebook user would, and prints the right numbers."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent

pytestmark = pytest.mark.slow  # runs the notebook example in a fresh process
EXAMPLE = ROOT / "examples" / "notebook.py"


@pytest.fixture(scope="module")
def output(tmp_path_factory: pytest.TempPathFactory) -> str:
    # from a folder outside the checkout: the example finds core and the cow as installed
    result = subprocess.run(
        [sys.executable, "-W", "error", str(EXAMPLE)],
        capture_output=True,
        text=True,
        encoding="utf-8",
        cwd=tmp_path_factory.mktemp("elsewhere"),
        timeout=180,
    )
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    return result.stdout


def line(output: str, prefix: str) -> str:
    found = [t for t in output.splitlines() if t.startswith(prefix)]
    assert found, f"no line starting {prefix!r} in:\n{output}"
    return found[0]


def numbers(text: str) -> list[float]:
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e[-+]\d+)?", text)]


def test_the_cow_and_its_dual_have_the_papers_counts(output):
    # Fig. 4/7: 2,904 vertices and 5,804 triangles; the dual swaps them
    assert numbers(line(output, "mesh: cow.off"))[:4] == [2904, 5804, 8706, 0]
    assert numbers(line(output, "dual:"))[:5] == [5804, 2904, 8706, 2, 2]


def test_table1_counts_add_up_to_the_vertices(output):
    counts = [
        int(numbers(line(output, f"table1 {n}"))[-1])
        for n in ("yellow", "cyan", "blue", "red", "black")
    ]
    assert sum(counts) == 2904 and counts[0] == 0  # closed mesh: no k = 1


def test_the_dual_alone_gives_the_mesh_back_and_the_paper_method_is_less_accurate(output):
    assert numbers(line(output, "theorem1"))[-1] < 1e-14
    auto = line(output, "reconstruct auto")
    assert "reconstructed True" in auto and numbers(auto)[-2] < 1e-13
    paper = numbers(line(output, "reconstruct paper"))[-2]
    assert paper > numbers(auto)[-2]  # eq. (3) along one BFS amplifies round-off


def test_noise_is_linear_in_e(output):
    ratio = numbers(line(output, "noise"))[-1]
    assert ratio == pytest.approx(2.0, abs=1e-6)


def test_smoothing_fixes_the_normals_and_shrinks_and_the_paper_parameters_fail(output):
    # columns: rms d_v, mean normal angle, volume ratio
    got = {n: numbers(line(output, f"smooth {n}")) for n in ("noisy", "dual", "taubin")}
    for name in ("dual", "taubin"):
        assert got[name][1] < 0.5 * got["noisy"][1]  # normals much closer to the clean ones
        assert got[name][2] < got["noisy"][2] < 1.0  # but the volume shrinks (λ + μ > 0)
    claims = line(output, "paper lambda, mu")
    k_pb = 1 / 0.6 + 1 / -0.5640
    printed = float(re.search(r"1/m = (-?\d+\.\d+)", claims).group(1))
    assert printed == pytest.approx(k_pb, abs=1e-6)
    assert "taubin_order" in claims and "passband_rule" in claims


def test_the_octahedron_cannot_be_identified_from_its_dual(output):
    assert np.array(numbers(line(output, "octahedron")))[0] == 2
    assert "reconstructed False" in line(output, "octahedron")
