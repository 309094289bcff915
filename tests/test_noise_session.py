"""The Noise tab's Qt-free model (app.scene.noise_session), driven without a window."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.app.scene.noise_session import (
    ROUND_OFF_FRACTION,
    NoiseRequest,
    colour_range,
    failure,
    picked_face_polydata,
    run_noise_experiment,
    seed_edge_polydata,
)
from mesh_duality.core.errors import MeshError, NotReconstructibleError
from mesh_duality.core.generators import icosphere
from mesh_duality.core.reconstruction.methods import NO_SEED_REASON


@pytest.fixture(scope="module")
def cow():
    from mesh_duality.app.assets import default_mesh_path
    from mesh_duality.core.io import read_mesh

    return read_mesh(default_mesh_path())


def test_a_request_passes_only_what_its_target_reads():
    seeds = NoiseRequest("paper", "seeds", 1e-3, sigma=0.5, seed=3, dual_vertex=7, alpha=2.0)
    assert seeds.kwargs() == {"target": "seeds", "epsilon": 1e-3}
    vertex = NoiseRequest("stable", "dual-vertex", 1e-3, dual_vertex=7)
    assert vertex.kwargs() == {"target": "dual-vertex", "epsilon": 1e-3, "dual_vertex": 7}
    every = NoiseRequest("regularized", "all", 0.25, sigma=0.25, seed=4, alpha=0.5)
    assert every.kwargs() == {
        "target": "all",
        "epsilon": 0.25,
        "sigma": 0.25,
        "seed": 4,
        "alpha": 0.5,
    }
    doubled = every.doubled(dual_vertex=None).kwargs()
    assert doubled["epsilon"] == 0.5 and doubled["sigma"] == 0.5 and doubled["seed"] == 4


@pytest.mark.parametrize("method", ["paper", "stable"])
def test_doubling_the_seed_displacement_doubles_the_error(cow, method):
    """The propagations of eqs. (3)–(4), as written and in the stable order, are linear in
    the perturbation: d_v(2e) / d_v(e) = 2 up to round-off (Sec. 4.3)."""
    steps: list[float] = []
    outcome = run_noise_experiment(cow, NoiseRequest(method, "seeds", 1e-4), steps.append)
    assert steps == [0.5, 1.0]
    assert outcome.mesh is cow and outcome.result.c_v > 0
    assert outcome.linearity == pytest.approx(2.0, rel=1e-6)
    assert outcome.result.d_v.shape == (cow.n_vertices,)


def test_the_compared_methods_get_the_same_dual_vertex(cow):
    outcome = run_noise_experiment(cow, NoiseRequest("paper", "dual-vertex", 1e-4))
    j = outcome.result.dual_vertex
    assert j is not None and 0 <= j < cow.n_faces
    mesh, method, result, same, alpha = outcome.compare_request
    assert mesh is cow and method == "paper" and result is outcome.result and alpha is None
    assert same == {"target": "dual-vertex", "epsilon": 1e-4, "dual_vertex": j}


def test_a_mesh_without_an_odd_odd_edge_is_refused_without_a_dialog():
    """icosphere(2)'s only odd vertices are its 12 valence-5 ones, which no edge joins: eq. (4)
    has no seed edge, the experiment raises and the tab shows a message, not a dialog."""
    with pytest.raises(NotReconstructibleError) as raised:
        run_noise_experiment(icosphere(2), NoiseRequest("paper", "seeds", 1e-4))
    shown = failure(raised.value)
    assert shown.dialog is None
    assert "No noise experiment" in shown.html and "odd" in shown.chart_message


def test_a_broken_mesh_or_a_bug_opens_a_dialog_that_names_it():
    broken = failure(MeshError("face 3 has a repeated vertex"))
    assert broken.dialog == "face 3 has a repeated vertex"
    bug = failure(ZeroDivisionError("division by zero"))
    assert bug.dialog is not None and "ZeroDivisionError: division by zero" in bug.dialog
    assert NO_SEED_REASON not in bug.html


def test_the_colour_range_by_hand():
    d_v = np.array([0.0, 1e-6, 1e-2, 1.0])
    linear = colour_range(d_v, log=False, perturbation=1e-2)
    assert linear.coloured and linear.clim == (0.0, 1.0) and not linear.log_scale
    assert not linear.zeros_below and linear.below_label == "0"
    log = colour_range(d_v, log=True, perturbation=1e-2)
    floor = ROUND_OFF_FRACTION * 1e-2  # 1e-5 > min positive 1e-6: round-off starts there
    assert log.log_scale and log.clim == (pytest.approx(floor), 1.0)
    assert log.zeros_below and log.below_label == "<1e-05"
    none = colour_range(np.zeros(4), log=True, perturbation=1e-2)
    assert not none.coloured and not none.zeros_below


def test_the_markers_are_built_from_the_mesh():
    mesh = icosphere(1)
    edge = seed_edge_polydata(mesh.points, (3, 5))
    np.testing.assert_array_equal(edge.points, mesh.points[[3, 5]])
    assert edge.n_lines == 1
    face = picked_face_polydata(mesh, 4)
    np.testing.assert_array_equal(face.points, mesh.points[mesh.faces[4]])
    assert face.n_lines == 1 and face.n_verts == 0
