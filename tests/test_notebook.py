"""examples/tour.ipynb runs in a Jupyter kernel (nbclient) and prints the right numbers.

Expected values are worked out by hand: the icosahedron's dual is the dodecahedron's
combinatorics; a 4 × 4 grid cut along one diagonal has 2 corners in one triangle, 2 in
two, 8 border vertices in three and 4 inner ones in six; a torus of 12 × 9 split squares
is 3-colourable (vertex (a, b) gets (a + b) mod 3), so ker N_FV has dimension >= 2 and no
method can reconstruct it; every reconstruction is linear in the perturbation; normal noise
of σ = 0.3 ℓ̄ has an rms of 0.3 ℓ̄.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
import pytest

from mesh_duality.core import generators as g

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

pytestmark = pytest.mark.slow  # starts a Jupyter kernel (a fresh Python process)
NOTEBOOK = Path(__file__).resolve().parent.parent / "examples" / "tour.ipynb"


@pytest.fixture(scope="module")
def executed(tmp_path_factory: pytest.TempPathFactory):
    nb = nbformat.read(NOTEBOOK, as_version=4)
    where = tmp_path_factory.mktemp("elsewhere")  # not the checkout: the installed package
    # the kernel renders off-screen as a notebook server without a display would (the
    # tests' Xvfb refuses GLX to a process it did not start)
    display = {k: os.environ.pop(k) for k in ("DISPLAY", "WAYLAND_DISPLAY") if k in os.environ}
    try:
        nbclient.NotebookClient(
            nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(where)}}
        ).execute()
    finally:
        os.environ.update(display)
    return nb


@pytest.fixture(scope="module")
def lines(executed) -> list[str]:
    text = "".join(
        o.get("text", "")
        for cell in executed.cells
        for o in cell.get("outputs", [])
        if o.get("output_type") == "stream" and o.get("name") == "stdout"
    )
    return text.splitlines()


def line(lines: list[str], prefix: str) -> str:
    found = [t for t in lines if t.startswith(prefix)]
    assert found, f"no line starting {prefix!r} in:\n" + "\n".join(lines)
    return found[0]


def numbers(text: str) -> list[float]:
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e[-+]\d+)?", text)]


def test_every_cell_ran_and_the_meshes_and_plot_are_shown_inline(executed):
    assert all(
        o.get("output_type") != "error" for c in executed.cells for o in c.get("outputs", [])
    )
    images = [
        o for c in executed.cells for o in c.get("outputs", []) if "image/png" in o.get("data", {})
    ]
    assert len(images) >= 3  # primal and dual, the noise chart, noisy and smoothed


def test_icosahedron_and_its_dual_the_dodecahedron(lines):
    assert numbers(line(lines, "icosahedron:")) == [12, 20, 30, 2]
    assert numbers(line(lines, "dual:")) == [20, 12, 30, 2]


def test_table1_counts(lines):
    ico = {n: numbers(line(lines, f"table1 ico {n}"))[-1] for n in ("yellow", "cyan", "blue")}
    assert ico == {"yellow": 0, "cyan": 12, "blue": 0}  # every vertex has valence 5
    grid = {
        n: numbers(line(lines, f"table1 grid {n}"))[-1]
        for n in ("yellow", "cyan", "blue", "red", "black")
    }
    assert grid == {"yellow": 2, "cyan": 10, "blue": 4, "red": 0, "black": 0}


def test_reconstruction_is_exact_on_the_icosahedron_and_fails_on_the_quad_torus(lines):
    ico = line(lines, "reconstruct ico paper")
    assert "reconstructed True" in ico and numbers(ico)[-1] < 1e-12
    assert numbers(line(lines, "torus:")) == [108, 216, 6]
    paper = line(lines, "reconstruct torus paper")
    assert "reconstructed False" in paper and "seeds 0" in paper  # no odd valence at all
    auto = line(lines, "reconstruct torus auto")
    assert "reconstructed False" in auto and numbers(auto)[-1] >= 2


def test_noise_is_linear_and_eq3_amplifies_it_most(lines):
    got = {m: numbers(line(lines, f"noise {m}:")) for m in ("paper", "stable", "least-squares")}
    for values in got.values():
        assert values[-1] == pytest.approx(2.0, abs=1e-5)
    assert got["paper"][0] > 10 * max(got["stable"][0], got["least-squares"][0])


def test_smoothing_removes_most_of_the_noise_and_shrinks(lines):
    ball = g.icosphere(3)
    p, f = np.asarray(ball.points), np.asarray(ball.faces)
    edges = np.unique(
        np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), 1), axis=0
    )
    mean_edge = np.linalg.norm(p[edges[:, 0]] - p[edges[:, 1]], axis=1).mean()
    noisy = numbers(line(lines, "smooth noisy"))
    assert noisy[0] == pytest.approx(0.3 * mean_edge, rel=0.1)
    for name in ("dual", "taubin"):
        rms, radius = numbers(line(lines, f"smooth {name}"))
        assert rms < 0.5 * noisy[0]
        assert radius < 1.0  # λ + μ > 0: the filters shrink the unit sphere a little
