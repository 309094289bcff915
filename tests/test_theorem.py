"""Theorem 1 (eqs. 1–2) on irregular meshes, in both parities, and its failure modes."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mesh_duality.core import generators as g
from mesh_duality.core.theorem import theorem1_residuals
from tests.meshes import bipyramid


@pytest.fixture(scope="module")
def irregular():
    return g.jitter(g.random_edge_flips(g.icosphere(3), 0.15, seed=8), 0.2, seed=9)


def test_both_parities_present_and_hold(irregular):
    r = theorem1_residuals(irregular)
    odd = r.valence % 2 == 1
    assert odd.sum() > 50 and (~odd).sum() > 50
    assert r.relative_residual[odd].max() < 1e-14
    assert r.relative_residual[~odd].max() < 1e-14


def test_hand_computed_odd_vertex_of_a_bipyramid():
    # apex of a 5-gon bipyramid: faces (i, i+1, top) around it; check eq. (2) by hand
    m = bipyramid(5)
    top = 5
    fan = m.vertex_faces.row(top)
    w = m.vertex_vertices.row(top)[0]
    b = m.face_barycenters[fan]
    lhs = 3 * (b[0] - b[1] + b[2] - b[3] + b[4])
    np.testing.assert_allclose(lhs, m.points[top] + 2 * m.points[w], atol=1e-14)
    # the other neighbours do not satisfy it
    others = m.vertex_vertices.row(top)[1:]
    assert np.all(np.linalg.norm(lhs - m.points[top] - 2 * m.points[others], axis=1) > 0.1)


def test_even_vertices_sum_to_zero_by_hand():
    m = bipyramid(6)
    for v in (6, 7, 0):  # apexes (k = 6) and an equator vertex (k = 4)
        b = m.face_barycenters[m.vertex_faces.row(v)]
        signs = (-1.0) ** np.arange(1, b.shape[0] + 1)
        np.testing.assert_allclose(signs @ b, 0.0, atol=1e-14)


def test_starting_at_the_wrong_face_breaks_eq2(irregular):
    r = theorem1_residuals(irregular, start=1)
    odd = r.valence % 2 == 1
    assert r.relative_residual[odd].min() > 1e-6  # gives v + 2 a_2, not v + 2 w
    assert r.relative_residual[~odd].max() < 1e-14  # eq. (1) is symmetric under the shift


def test_perturbed_barycenters_break_the_theorem(irregular):
    b = irregular.face_barycenters.copy()
    f = irregular.vertex_faces.row(int(irregular.internal_vertices[0]))[0]
    b[f] += 1e-3
    r = theorem1_residuals(irregular, barycenters=b)
    broken = r.relative_residual > 1e-8
    assert 1 <= broken.sum() <= 3  # exactly the vertices of the moved face


@settings(max_examples=25, deadline=None)
@given(
    level=st.integers(1, 3),
    fraction=st.floats(0.0, 0.3),
    seed=st.integers(0, 10_000),
    scale=st.floats(0.01, 100.0),
)
def test_theorem1_holds_on_random_meshes(level, fraction, seed, scale):
    m = g.jitter(g.random_edge_flips(g.icosphere(level, radius=scale), fraction, seed), 0.3, seed)
    assert theorem1_residuals(m).max_relative < 1e-13
