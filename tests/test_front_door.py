"""``from mesh_duality import core`` is the library: flat names, (points, faces) pairs, clear
TypeErrors."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mesh_duality import core
from mesh_duality.core import operators
from mesh_duality.core.errors import DuplicateFaceError, MeshError

ROOT = Path(__file__).resolve().parent.parent
FRONT_DOOR = (
    "read_mesh write_mesh TriMesh dual_mesh reconstruct smooth noise_propagation "
    "icosphere uv_torus grid octahedron icosahedron subdivide jitter random_edge_flips"
).split()

# a regular tetrahedron's corners, outward orientation: volume 1/3 of (2·2·2)/... = 8/3
TETRA_POINTS = [[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]
TETRA_FACES = [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]
OPERATORS = (
    "incidence_vf average_vf average_fv vertex_neighbours face_neighbours "
    "average_vv average_ff laplacian dual_laplacian"
).split()


def test_the_front_door_names_are_functions_of_their_modules():
    for name in FRONT_DOOR:
        assert callable(getattr(core, name)), name
    # binding the subpackage must not hide the function
    __import__("mesh_duality.core.reconstruction.methods")
    assert core.reconstruct is sys.modules["mesh_duality.core.reconstruction.methods"].reconstruct
    assert core.generators.icosphere is core.icosphere
    assert set(FRONT_DOOR) <= set(core.__all__) <= {*dir(core), "__version__"}


def test_every_public_name_is_what_its_name_says():
    """No public name of the front door is a module where a user expects a function
    (``core.dual(mesh)`` was a module): every name loads, and only the four listed
    submodules are modules."""
    import types

    modules = {n for n in core.__all__ if isinstance(getattr(core, n), types.ModuleType)}
    assert modules == {"generators", "io", "metrics", "smoothing"}
    assert "dual" not in core.__all__


def test_no_public_function_shares_its_name_with_a_module_of_core():
    """Importing ``core/<name>.py`` binds the module as ``core.<name>`` (the import system
    does it, whatever loaded it), hiding a function of that name: ``core.repair`` became
    the module at lazy_loader 0.4 once anything had imported it. So no such pair exists."""
    import types

    folder = Path(core.__file__).parent
    modules = {p.stem for p in folder.glob("*.py")} | {
        p.name for p in folder.iterdir() if p.is_dir()
    }
    functions = {n for n in core.__all__ if not isinstance(getattr(core, n), types.ModuleType)}
    assert functions & modules == set()
    __import__("mesh_duality.core.mesh_repair")  # imported first, the function still wins
    assert callable(core.repair) and not isinstance(core.repair, types.ModuleType)


def test_import_core_loads_only_the_mesh_model():
    code = (
        "import sys; from mesh_duality import core; "
        "print(sorted(m for m in sys.modules if m.startswith('mesh_duality')))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        encoding="utf-8",
        cwd=ROOT,
        check=True,
    ).stdout
    for heavy in (
        "mesh_duality.core.reconstruction.methods",
        "mesh_duality.core.smoothing.methods",
        "mesh_duality.core.io",
        "mesh_duality.core.reconstruction.noise",
    ):
        assert f"'{heavy}'" not in out


@pytest.mark.parametrize(
    "pair",
    [
        (TETRA_POINTS, TETRA_FACES),  # nested lists of int
        [np.array(TETRA_POINTS, np.float32), np.array(TETRA_FACES, np.uint16)],
        (np.array(TETRA_POINTS, np.int8), np.array(TETRA_FACES, np.float64)),
    ],
    ids=["lists", "float32-uint16", "int8-float64"],
)
def test_a_points_faces_pair_of_any_numeric_dtype_is_a_mesh(pair):
    # |det| of three edge vectors / 6: edges (0,-2,-2), (-2,0,-2), (-2,-2,0) → 16/6
    assert core.metrics.signed_volume(pair) == pytest.approx(8 / 3)
    dual = core.dual_mesh(pair)
    assert (dual.n_dual_vertices, dual.n_dual_faces) == (4, 4)  # self-dual: 4 triangles
    np.testing.assert_allclose(dual.barycenters[0], np.mean(TETRA_POINTS[:3], axis=0))
    rebuilt = core.reconstruct(pair, "least-squares")  # the dual of the pair
    assert rebuilt.reconstructed
    np.testing.assert_allclose(rebuilt.points, TETRA_POINTS, atol=1e-12)


def test_every_front_door_function_takes_a_pair():
    mesh = core.icosphere(1)
    pair = (mesh.points.tolist(), mesh.faces.tolist())
    np.testing.assert_array_equal(
        core.smooth(pair, "dual", 0.5, -0.53, 3, backend="numpy").points,
        core.smooth(mesh, "dual", 0.5, -0.53, 3, backend="numpy").points,
    )
    for run in (core.taubin_smooth, core.laplacian_smooth, core.dual_smooth):
        np.testing.assert_array_equal(
            run(pair, iterations=2).points, run(mesh, iterations=2).points
        )
    assert core.subdivide(pair).n_faces == 4 * mesh.n_faces
    assert core.jitter(pair, 0.01, seed=1).n_vertices == mesh.n_vertices
    assert core.random_edge_flips(pair, 0.1, seed=1).n_faces == mesh.n_faces
    assert core.generators.split_faces(pair).n_faces == 3 * mesh.n_faces
    assert core.theorem1_residuals(pair).relative_residual.max() < 1e-14
    assert core.compare(pair, mesh).rms_vertex_error == 0.0
    torus = core.random_edge_flips(core.icosphere(2), 0.1, seed=2)  # odd valences: seeds
    result = core.noise_propagation((torus.points, torus.faces), "seeds", 1e-6)
    assert result.d_v.shape == (torus.n_vertices,)


@pytest.mark.parametrize(
    ("value", "said"),
    [
        (np.zeros((4, 3)), "a numpy array of shape (4, 3) and dtype float64"),
        (None, "None"),
        ("cow.off", "a str"),
        ((TETRA_POINTS, TETRA_FACES, None), "a tuple of 3 items"),
        ([[0, 0, 0], [1, 0, 0]], "a list of 2 items of shapes (3,), (3,), not 2-D arrays"),
        ((TETRA_POINTS, "faces"), "a pair of (a list of 4 items, a str)"),
        ((TETRA_POINTS, [["a", "b", "c"]]), "hold <U1 values, not numbers"),
    ],
)
def test_anything_else_is_a_type_error_naming_what_it_got(value, said):
    for name in ("dual_mesh", "smooth", "taubin_smooth", "noise_propagation", "subdivide"):
        with pytest.raises(TypeError) as caught:
            getattr(core, name)(value)
        message = str(caught.value)
        assert message.startswith(f"{name}: mesh must be a TriMesh or a (points, faces) pair")
        assert said in message
    for name in OPERATORS:
        with pytest.raises(TypeError) as caught:
            getattr(operators, name)(value)
        message = str(caught.value)
        assert message.startswith(f"{name}: mesh must be a TriMesh or a (points, faces) pair")
        assert said in message
    with pytest.raises(TypeError, match=r"reconstruct: dual must be a DualMesh, a TriMesh"):
        core.reconstruct(value)


@pytest.mark.parametrize(
    ("value", "said"),
    [
        (np.zeros((4, 3)), "a numpy array of shape (4, 3) and dtype float64"),  # points alone
        (None, "None"),
        ("cow.off", "a str"),
        ((TETRA_POINTS, TETRA_FACES, None), "a tuple of 3 items"),
        ((TETRA_POINTS, "faces"), "a pair of (a list of 4 items, a str)"),
    ],
)
def test_write_mesh_refuses_anything_else_with_a_type_error_and_writes_nothing(
    tmp_path, value, said
):
    path = tmp_path / "out.ply"
    with pytest.raises(TypeError) as caught:
        core.write_mesh(path, value)
    message = str(caught.value)
    assert message.startswith("write_mesh: mesh must be a TriMesh or a (points, faces) pair")
    assert said in message
    assert list(tmp_path.iterdir()) == []


def test_write_mesh_given_a_dual_names_the_functions_that_write_and_read_duals(tmp_path):
    path = tmp_path / "d.ply"
    with pytest.raises(TypeError) as caught:
        core.write_mesh(path, core.dual_mesh(core.icosphere(1)))
    assert "core.save_dual" in str(caught.value) and "core.load_dual" in str(caught.value)
    assert not path.exists()


@pytest.mark.parametrize("suffix", [".off", ".ply", ".obj", ".stl", ".npz"])
@pytest.mark.parametrize(
    "pair",
    [
        (TETRA_POINTS, TETRA_FACES),
        [np.array(TETRA_POINTS, np.int8), np.array(TETRA_FACES, np.uint16)],
    ],
    ids=["lists", "int8-uint16"],
)
def test_write_mesh_takes_a_pair(tmp_path, suffix, pair):
    path = tmp_path / f"tetra{suffix}"
    core.write_mesh(path, pair)
    back = core.read_mesh(path)
    # the integer corners are exact in every format, float32 STL included
    np.testing.assert_array_equal(back.points, np.array(TETRA_POINTS, float))
    np.testing.assert_array_equal(back.faces, TETRA_FACES)
    assert back.euler_characteristic == 2


def test_write_mesh_validates_a_pair_and_writes_nothing_for_a_bad_one(tmp_path):
    path = tmp_path / "out.ply"
    with pytest.raises(DuplicateFaceError, match="1 face repeats an earlier face"):
        core.write_mesh(path, (TETRA_POINTS, [*TETRA_FACES, TETRA_FACES[0]]))
    assert not path.exists()


def _tetra_operators() -> dict[str, np.ndarray]:
    """The regular tetrahedron's operators by hand: each vertex is on 3 of the 4 faces and
    next to the 3 other vertices, each face borders the 3 other faces, and all edges (of the
    tetrahedron and of its barycenters) have one length, so 1/distance weights are uniform."""
    incidence = np.array([[float(v in face) for face in TETRA_FACES] for v in range(4)])
    ring = (np.ones((4, 4)) - np.eye(4)) / 3
    return {
        "incidence_vf": incidence,
        "average_vf": incidence / 3,
        "average_fv": incidence.T / 3,
        "average_vv": ring,
        "average_ff": ring,
        "laplacian": np.eye(4) - ring,
        "dual_laplacian": np.eye(4) - ring,
    }


@pytest.mark.parametrize(
    "pair",
    [
        (TETRA_POINTS, TETRA_FACES),
        [np.array(TETRA_POINTS, np.float32), np.array(TETRA_FACES, np.int64)],
    ],
    ids=["lists", "float32-int64"],
)
def test_every_operator_takes_a_pair(pair):
    weighted = {"average_vv", "average_ff", "laplacian", "dual_laplacian"}
    for name, expected in _tetra_operators().items():
        calls = [("uniform",), ("inverse-distance",)] if name in weighted else [()]
        for args in calls:
            matrix = getattr(operators, name)(pair, *args)
            np.testing.assert_allclose(
                matrix.toarray(), expected, atol=1e-15, err_msg=f"{name}{args}"
            )
    for name in ("vertex_neighbours", "face_neighbours"):  # every other element, once each
        indptr, indices = getattr(operators, name)(pair)
        np.testing.assert_array_equal(indptr, [0, 3, 6, 9, 12])
        for row in range(4):
            assert sorted(indices[indptr[row] : indptr[row + 1]]) == [
                i for i in range(4) if i != row
            ]


def test_a_pyvista_mesh_is_refused_by_core_and_converted_by_app():
    import pyvista as pv  # a dependency: a broken install fails here, it is not skipped

    from mesh_duality.app.interop import from_pyvista, to_pyvista

    sphere = pv.Icosphere(nsub=1)
    with pytest.raises(TypeError, match=r"got a pyvista\.\S*PolyData"):
        core.dual_mesh(sphere)
    mesh = from_pyvista(sphere)
    assert (mesh.n_vertices, mesh.n_faces, mesh.euler_characteristic) == (42, 80, 2)
    back = to_pyvista(mesh, point_data={"valence": mesh.vertex_valence})
    np.testing.assert_array_equal(back.points, sphere.points)
    np.testing.assert_array_equal(back.regular_faces, sphere.regular_faces)
    back.points[0] = 5.0  # pyvista owns writable copies
    assert mesh.points[0, 0] != 5.0
    with pytest.raises(MeshError, match="triangulate"):
        from_pyvista(pv.Plane(i_resolution=2, j_resolution=2))


def test_trimesh_and_open3d_style_objects_convert_both_ways():
    from mesh_duality.app.interop import from_arrays_of, to_arrays

    class Open3DLike:  # Open3D names the faces .triangles
        vertices = TETRA_POINTS
        triangles = TETRA_FACES

    mesh = from_arrays_of(Open3DLike())
    assert mesh.euler_characteristic == 2
    points, faces = to_arrays(mesh)
    points += 1.0  # writable, and the mesh's own arrays are untouched
    faces[:] = faces[:, ::-1]
    np.testing.assert_array_equal(mesh.points, TETRA_POINTS)
    trimesh = pytest.importorskip("trimesh")
    tm = trimesh.Trimesh(*to_arrays(mesh), process=False)
    assert from_arrays_of(tm).n_faces == 4 and tm.is_watertight
    with pytest.raises(TypeError, match="got int"):
        from_arrays_of(3)


def test_a_pair_with_the_wrong_shape_is_a_mesh_error_not_a_type_error():
    with pytest.raises(MeshError, match=r"points must have shape \(n, 3\)"):
        core.dual_mesh((np.zeros((4, 2)), TETRA_FACES))


@pytest.mark.parametrize(
    ("shortcut", "method"),
    [("laplacian_smooth", "laplacian"), ("taubin_smooth", "taubin"), ("dual_smooth", "dual")],
)
def test_a_method_has_one_result_type_and_one_set_of_defaults(shortcut, method):
    """``core.taubin_smooth(m)`` and ``core.smooth(m, "taubin")`` are the same call: the same
    SmoothingResult, the same λ, μ (the paper's 0.6, −0.5640: Figs. 7, 9, 10) and points."""
    mesh = core.random_edge_flips(core.icosphere(2), 0.1, seed=4)
    short = getattr(core, shortcut)(mesh, backend="numpy")
    full = core.smooth(mesh, method, backend="numpy")
    assert type(short) is type(full) is core.SmoothingResult
    assert short.parameters == full.parameters
    assert short.parameters.lam == 0.6
    assert short.parameters.mu == (None if method == "laplacian" else -0.5640)
    np.testing.assert_array_equal(short.points, full.points)


def test_repair_is_in_the_front_door_and_takes_a_pair():
    """``core.repair((points, faces))`` is ``core.repair(points, faces)``: two triangles of
    opposite orientation sharing an edge come back one flipped (counted by hand)."""
    points = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]
    faces = [[0, 1, 2], [1, 2, 3]]  # edge 1-2 used in the same direction twice
    as_pair = core.repair((points, faces))
    as_two = core.repair(points, faces)
    assert as_pair.report.flipped_faces == as_two.report.flipped_faces == 1
    np.testing.assert_array_equal(as_pair.faces, as_two.faces)
    core.TriMesh(as_pair.points, as_pair.faces)  # valid now
    with pytest.raises(TypeError, match="got int"):
        core.repair(42)


def test_reconstruction_in_the_input_corner_order_on_request():
    """The dual stores no first corner: on a random mesh some recovered faces start at
    another corner; with ``corner_order=`` every face equals the input's row by row."""
    mesh = core.random_edge_flips(core.icosphere(2), 0.1, seed=7)
    dual = core.dual_mesh(mesh)
    plain = core.reconstruct(dual)
    assert plain.reconstructed
    rows_equal = (plain.faces == mesh.faces).all(axis=1)
    assert not rows_equal.all()  # else this test shows nothing
    # the same oriented triangles: each row is a rotation of the input's row
    assert all(
        tuple(f) in {tuple(np.roll(g, r)) for r in range(3)}
        for f, g in zip(plain.faces, mesh.faces, strict=True)
    )
    ordered = core.reconstruct(dual, corner_order=mesh.faces)
    np.testing.assert_array_equal(ordered.faces, mesh.faces)
    with pytest.raises(core.ParameterError, match="shape"):
        core.reconstruct(dual, corner_order=mesh.faces[:-1])
