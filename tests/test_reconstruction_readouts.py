"""The Reconstruction tab's readout texts (Qt-free): verdicts, statistics, kernel family."""

from __future__ import annotations

import numpy as np

from mesh_duality.app.scene.reconstruction import error_display, vertex_errors
from mesh_duality.app.scene.reconstruction_readouts import (
    format_number,
    residual_text,
    stats_text,
    verdict_html,
)
from mesh_duality.core import generators
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.reconstruction.methods import reconstruct


def test_numbers_say_n_a_and_inf_instead_of_nan():
    assert [format_number(v) for v in (None, float("nan"), -np.inf, 0.0012345)] == [
        "n/a", "n/a", "inf", "0.00123"
    ]  # fmt: skip


def test_the_icosahedron_is_reconstructed_and_the_octahedron_has_a_kernel_of_two():
    ico = generators.icosahedron()
    done = reconstruct(dual_mesh(ico), "auto")
    text = verdict_html(done, "auto")
    assert text.startswith("<b>Reconstructed</b> by ") and "(auto)" in text
    assert "kernel dimension 0" in text
    # the octahedron is 3-colourable: N_FV has a 2-dimensional kernel per coordinate
    octa = reconstruct(dual_mesh(generators.octahedron()), "least-squares")
    text = verdict_html(octa, "least-squares")
    assert text.startswith("<b>Not reconstructed</b> by least-squares")
    assert "kernel sliders" in text


def test_stats_and_residual_readouts_name_the_numbers_of_the_result():
    ico = generators.icosahedron()
    result = reconstruct(dual_mesh(ico), "paper")
    errors = vertex_errors(result.points, ico.points)
    stats = stats_text(result, error_display(errors), 2.0, 1e-17, 0)
    assert "method used: paper" in stats and "seed edges: 1" in stats
    assert f"BFS steps: {result.visiting_order.shape[0]} of 20" in stats
    still = residual_text(result, np.zeros((1, 3)), errors, 1e-17, 2.0)
    assert "round-off: this mesh has the same dual" in still and still.endswith(
        f"Kernel dimension {result.kernel.dimension} per coordinate."
    )
    moved = residual_text(result, np.ones((1, 3)), errors, 0.5, 2.0)
    assert "not round-off" in moved and "a different mesh, the same dual" in moved
