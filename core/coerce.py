"""What a public function accepts as a mesh: a :class:`TriMesh` or a ``(points, faces)`` pair.

The front door of :mod:`core` takes plain arrays as gpytoolbox and igl do: ``points`` (nV, 3)
and ``faces`` (nF, 3) of any integer or float dtype, numpy arrays or nested lists, given as
one pair ``(points, faces)`` (a tuple or a list of two). A pair is validated like any mesh
(:class:`TriMesh`: a wrong shape, NaN or a non-manifold edge raises its
:class:`~core.errors.MeshError`). Anything else — a single array, a pyvista ``PolyData``, a
trimesh object, ``None`` — is refused with a :class:`TypeError` that names the function, the
argument and what it got (``app.interop`` converts pyvista, trimesh and Open3D meshes).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, TypeAlias

import numpy as np

from .mesh import TriMesh

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from .dual import DualMesh

MeshLike: TypeAlias = "TriMesh | tuple[ArrayLike, ArrayLike] | list[ArrayLike]"
"""A :class:`TriMesh` or a ``(points, faces)`` pair."""

DualLike: TypeAlias = "DualMesh | MeshLike"
"""A :class:`~core.dual.DualMesh`, or a mesh whose barycentric dual is meant."""


def _kind(value: object) -> str:
    """A short description of ``value`` for an error message: type, and shape if any."""
    if value is None:
        return "None"
    if isinstance(value, np.ndarray):
        return f"a numpy array of shape {value.shape} and dtype {value.dtype}"
    kind = type(value)
    name = (
        kind.__qualname__
        if kind.__module__ == "builtins"
        else f"{kind.__module__}.{kind.__qualname__}"
    )
    if isinstance(value, tuple | list):
        return f"a {name} of {len(value)} item{'s' if len(value) != 1 else ''}"
    return f"a {name}"


def _pair_problem(value: tuple | list) -> str | None:
    """Why a two-item tuple/list is not ``(points, faces)`` (None when it may be one)."""
    shapes: list[tuple[int, ...] | None] = []
    for item in value:
        if isinstance(item, str | bytes) or not isinstance(item, np.ndarray | tuple | list):
            return f"a pair of ({_kind(value[0])}, {_kind(value[1])})"
        try:
            array = np.asarray(item)
        except ValueError:  # ragged rows: TriMesh names it (faces that are not triangles)
            shapes.append(None)
            continue
        if array.size and not (
            np.issubdtype(array.dtype, np.integer) or np.issubdtype(array.dtype, np.floating)
        ):
            return f"a pair whose items hold {array.dtype} values, not numbers"
        shapes.append(array.shape)
    if any(shape is not None and len(shape) != 2 for shape in shapes):
        shown = ", ".join("ragged" if s is None else str(s) for s in shapes)
        return f"a {type(value).__qualname__} of 2 items of shapes {shown}, not 2-D arrays"
    return None


def as_mesh(mesh: object, function: str, argument: str = "mesh") -> TriMesh:
    """``mesh`` itself if it is a :class:`TriMesh`, else the validated mesh of a pair.

    Parameters
    ----------
    mesh : TriMesh or (points, faces)
        ``points`` (nV, 3) and ``faces`` (nF, 3), any int/float dtype, lists included.
    function, argument : str
        The public function and argument name, for the error message.

    Raises
    ------
    TypeError
        ``mesh`` is neither (it says what it got).
    core.errors.MeshError
        A pair that is not a valid mesh (as :class:`TriMesh` raises).

    Examples
    --------
    >>> from mesh_duality.core.coerce import as_mesh
    >>> as_mesh(([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]), "example").n_faces
    1
    >>> as_mesh([[0.0, 0.0, 0.0]], "example")
    Traceback (most recent call last):
    ...
    TypeError: example: mesh must be a TriMesh or a (points, faces) pair, got a list of 1 item
    """
    if isinstance(mesh, TriMesh):
        return mesh
    if isinstance(mesh, tuple | list) and len(mesh) == 2:
        problem = _pair_problem(mesh)
        if problem is None:
            return TriMesh(mesh[0], mesh[1])
        got = problem
    else:
        got = _kind(mesh)
    from .dual import DualMesh  # (here: core.dual imports this module)

    hint = ""
    if isinstance(mesh, DualMesh):  # e.g. write_mesh("d.ply", dual): duals have their own files
        hint = "; a dual is written by core.save_dual and read back by core.load_dual"
    raise TypeError(
        f"{function}: {argument} must be a TriMesh or a (points, faces) pair, got {got}{hint}"
    )


def as_dual(dual: object, function: str, argument: str = "dual") -> DualMesh:
    """``dual`` itself if it is a :class:`~core.dual.DualMesh`, else the dual of a mesh.

    A :class:`TriMesh` or ``(points, faces)`` pair stands for its barycentric dual (Sec. 3),
    so that ``reconstruct((points, faces))`` rebuilds the mesh from its dual alone.
    """
    from .dual import DualMesh, dual_mesh

    if isinstance(dual, DualMesh):
        return dual
    try:
        mesh = as_mesh(dual, function, argument)
    except TypeError:
        raise TypeError(
            f"{function}: {argument} must be a DualMesh, a TriMesh or a (points, faces) pair, "
            f"got {_kind(dual)}"
        ) from None
    return dual_mesh(mesh)
