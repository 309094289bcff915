"""The Reconstruction tab's Qt-free model (app.scene.reconstruction_session), without a window."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.app.scene.reconstruction_session import (
    KERNEL_REACH,
    KERNEL_STEPS,
    kernel_family,
    plot_columns,
    step_note,
    step_texts,
)
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.generators import icosahedron, octahedron
from mesh_duality.core.reconstruction.methods import reconstruct


@pytest.fixture(scope="module")
def octahedron_family():
    """The octahedron's faces each hold one vertex of every antipodal pair, so N_FV x = 0
    means x_i = x_ī per pair and a + b + c = 0: a kernel of dimension 2 (by hand)."""
    mesh = octahedron()
    result = reconstruct(dual_mesh(mesh), "least-squares")
    diagonal = float(np.linalg.norm(np.ptp(mesh.points, axis=0)))
    return mesh, result, kernel_family(result, np.asarray(mesh.points), diagonal), diagonal


def test_the_octahedrons_family_has_two_directions_and_holds_the_input(octahedron_family):
    mesh, result, family, _ = octahedron_family
    assert family.dimension == 2 and family.offsets.shape == (2, 3)
    np.testing.assert_allclose(family.member(), result.points)  # T = 0 is the solution
    family.offsets = family.input_offsets()
    np.testing.assert_allclose(family.member(), mesh.points, atol=1e-12)
    family.offsets[:] = 0.0


def test_every_member_has_the_same_dual(octahedron_family):
    mesh, _, family, _ = octahedron_family
    family.set_offset(0, 2, KERNEL_STEPS)  # a slider at its end, on z
    family.set_offset(1, 0, -KERNEL_STEPS // 2)
    moved = family.member()
    assert not np.allclose(moved, family.points)
    barycenters = moved[np.asarray(mesh.faces)].mean(axis=1)
    np.testing.assert_allclose(barycenters, mesh.face_barycenters, atol=1e-12)
    family.offsets[:] = 0.0


def test_a_sliders_end_reaches_a_quarter_of_the_diagonal_and_the_input(octahedron_family):
    _, _, family, diagonal = octahedron_family
    peak = np.abs(family.basis).max(axis=0)
    reach = np.abs(family.input_offsets()).max(axis=1)
    assert np.all(family.amplitudes * peak >= KERNEL_REACH * diagonal - 1e-12)
    assert np.all(family.amplitudes >= 1.25 * reach - 1e-12)
    family.set_offset(1, 1, 250)
    assert family.position(1, 1) == 250 and family.position(0, 1) == 0
    family.offsets[:] = 0.0


def test_a_mesh_its_dual_determines_has_no_family():
    """The icosahedron's 12 vertices all have valence 5 (odd): ker N_FV = 0."""
    mesh = icosahedron()
    result = reconstruct(dual_mesh(mesh), "paper")
    family = kernel_family(result, np.asarray(mesh.points), 1.0)
    assert family.dimension == 0
    np.testing.assert_allclose(family.member(), mesh.points, atol=1e-12)


def test_the_replays_texts_follow_the_bfs():
    mesh = icosahedron()
    result = reconstruct(dual_mesh(mesh), "paper")
    order = np.asarray(result.visiting_order)
    assert order.shape[0] == 20  # the BFS visits every face of a closed mesh
    assert step_texts(result, 0, 20) == (
        "step 0 / 20",
        "Propagation of eq. (3): 0 of 20 faces visited",
    )
    label, title = step_texts(result, 3, 20)
    face = int(order[2])
    assert label == f"step 3 / 20  (face {face}, BFS depth {int(result.face_depth[face])})"
    assert title.endswith("3 of 20 faces visited")
    assert "face by face" in step_note(result, 20)
    squares = reconstruct(dual_mesh(octahedron()), "least-squares")
    assert "no propagation" in step_note(squares, 8).lower()
    assert "least squares" in step_texts(squares, 0, 8)[1]


def test_the_csv_columns_floor_the_log_and_mark_what_was_determined():
    mesh = icosahedron()
    result = reconstruct(dual_mesh(mesh), "paper")
    errors = np.zeros(12)
    errors[3] = 1e-3
    columns = plot_columns(result, errors)
    assert columns["vertex"] == list(range(12))
    assert columns["log10_error"][3] == pytest.approx(-3.0)
    assert all(np.isfinite(columns["log10_error"]))  # 0 is floored, not −inf
    assert columns["determined"] == [1] * 12
