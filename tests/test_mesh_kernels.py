"""The numba kernels of core.kernels.mesh return what their numpy paths return: F from G
(valid and broken duals, same errors), eq. (4)'s rotated alternating sums, the operator
tables, the signed volume and the face cross products."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mesh_duality.core import dual as dual_module
from mesh_duality.core import kernels, metrics, theorem
from mesh_duality.core.dual import DualMesh, dual_mesh
from mesh_duality.core.errors import MeshError
from mesh_duality.core.generators import grid, icosphere, jitter, random_edge_flips, uv_torus
from mesh_duality.core.io import read_mesh
from mesh_duality.core.reconstruction.methods import dual_topology, rotated_alternating_sum
from tests.jit import needs_jit

KERNELS = kernels.load("mesh")
pytestmark = needs_jit

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(autouse=True)
def _kernels_at_every_size(monkeypatch):
    """The kernels serve meshes of 10^5+ faces; here they run on small ones too."""
    monkeypatch.setattr("mesh_duality.core.kernels.MIN_FACES", 0)


def _meshes():
    return {
        "cow": read_mesh(ROOT / "assets" / "cow.off"),
        "flipped": random_edge_flips(icosphere(3), 0.05, seed=3),
        "grid": jitter(grid(6, 4), 0.01),
        "torus": uv_torus(10, 7),
    }


MESHES = _meshes()


@pytest.mark.parametrize("name", sorted(MESHES))
def test_faces_from_fans_equals_numpy_path(name):
    d = dual_mesh(MESHES[name])
    fast = dual_module._faces_from_fans(d)
    slow = dual_module._faces_from_fans_numpy(d)
    np.testing.assert_array_equal(fast, slow)
    # and it is F up to a rotation of each face's corners
    f = np.asarray(MESHES[name].faces)
    rotations = np.stack([np.roll(f, -r, axis=1) for r in range(3)])
    assert np.all((rotations == fast[None]).all(axis=2).any(axis=0))


@pytest.mark.parametrize("name", sorted(MESHES))
@pytest.mark.parametrize("start", [0, 1])
def test_alternating_sums_equal_numpy_path_to_the_bit(name, start, monkeypatch):
    """Theorem 1's alternating sums (the compiled pass over the int32 fans) against the
    numpy path's bincount, on perturbed barycenters (where the sums do not cancel)."""
    mesh = MESHES[name]
    noise = np.random.default_rng(5).normal(scale=1e-3, size=(mesh.n_faces, 3))
    b = mesh.face_barycenters + noise
    fast = theorem.alternating_sums(mesh, b, start)
    monkeypatch.setattr("mesh_duality.core.kernels.MIN_FACES", 10**12)  # the numpy path
    slow = theorem.alternating_sums(mesh, b, start)
    assert fast.tobytes() == slow.tobytes()
    assert np.abs(fast).max() > 0.1 * mesh.bounding_box_diagonal / mesh.n_vertices


def test_broken_duals_give_the_same_errors():
    d = dual_mesh(MESHES["cow"])
    broken = d.face_indices.copy()
    broken[0] = broken[1]  # a dual vertex twice in one dual face, another in two only
    for variant in (broken, np.roll(d.face_indices, 1)):
        fans = (d.face_offsets, variant, d.face_closed, d.dual_face_vertex)
        messages = []
        for solver in (dual_module._faces_from_fans, dual_module._faces_from_fans_numpy):
            with pytest.raises(MeshError) as info:
                solver(DualMesh(d.barycenters, *fans, d.n_primal_vertices))
            messages.append(str(info.value))
        assert messages[0] == messages[1]


@pytest.mark.parametrize("name", ["cow", "flipped"])
def test_rotated_alternating_sums_equal_numpy_path(name, monkeypatch):
    topology = dual_topology(dual_mesh(MESHES[name]))
    internal = ~topology.is_boundary_vertex
    e = topology.edges[internal[topology.edges[:, 0]] & internal[topology.edges[:, 1]]]
    b = MESHES[name].face_barycenters
    fast = rotated_alternating_sum(topology, b, e[:, 0], e[:, 1])
    # (core.reconstruct is also the front door's function: patch the module itself)
    monkeypatch.setattr(kernels, "load", lambda *_: None)
    slow = rotated_alternating_sum(topology, b, e[:, 0], e[:, 1])
    np.testing.assert_array_equal(fast, slow)


@pytest.mark.parametrize("name", sorted(MESHES))
def test_geometry_kernels_equal_numpy(name, monkeypatch):
    mesh = MESHES[name]
    volume = metrics._scaled_volume(mesh, 1.0)
    cross, area = KERNELS.face_cross(mesh.points, mesh.faces, 1.0, True)
    monkeypatch.setattr(kernels, "load", lambda *_: None)
    np.testing.assert_allclose(metrics._scaled_volume(mesh, 1.0), volume, rtol=1e-13, atol=1e-15)
    p = mesh.points[mesh.faces]
    expected = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    np.testing.assert_array_equal(cross, expected)
    np.testing.assert_array_equal(area, 0.5 * np.linalg.norm(expected, axis=1))


def test_a_whole_reconstruction_is_the_same_with_and_without_kernels(monkeypatch):
    from mesh_duality.core.io import read_mesh as read
    from mesh_duality.core.reconstruction.methods import reconstruct

    results = []
    for minimum in (0, 10**12):
        monkeypatch.setattr("mesh_duality.core.kernels.MIN_FACES", minimum)
        mesh = read(ROOT / "assets" / "cow.off")
        assert (mesh.topology._one_pass is None) == (minimum > 0)
        results.append(reconstruct(dual_mesh(mesh), "stable"))
    np.testing.assert_array_equal(results[0].points, results[1].points)
    np.testing.assert_array_equal(results[0].faces, results[1].faces)
