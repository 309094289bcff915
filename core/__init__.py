"""mesh-duality core: the mathematics of *Triangle mesh duality* (Patané), numpy/scipy only.

The front door: every function a user of the paper needs, in one flat namespace, each taking
a :class:`TriMesh` or a ``(points, faces)`` pair of plain arrays (:mod:`core.coerce`).

>>> import core
>>> mesh = core.icosphere(1)
>>> dual = core.dual_mesh((mesh.points.tolist(), mesh.faces.tolist()))  # plain lists work
>>> dual.n_dual_vertices, dual.n_dual_faces
(80, 42)
>>> core.reconstruct(dual, "least-squares").reconstructed
True

Only the errors and :class:`TriMesh` are imported with ``core``; the other names load their
module the first time they are used (``import core`` stays as fast as ``core.mesh``).
No Qt, VTK or plotting is imported here (``tests/test_architecture.py`` enforces it).
"""

import sys
import types
from typing import TYPE_CHECKING

from core.errors import (
    CoordinateTooLargeError,
    DegenerateFaceError,
    DuplicateFaceError,
    EmptyMeshError,
    InconsistentOrientationError,
    IndexOutOfRangeError,
    MeshError,
    MeshFileError,
    NonFiniteError,
    NonManifoldEdgeError,
    NonManifoldVertexError,
    NonTriangleFaceError,
    NotReconstructibleError,
    ParameterError,
    Problem,
    ShapeError,
)
from core.mesh import TriMesh, validate

if TYPE_CHECKING:  # what the lazy names are, for type checkers and IDEs
    from core import dual, generators, io, metrics, smoothing
    from core.coerce import MeshLike, as_mesh
    from core.dual import DualMesh, dual_mesh
    from core.generators import (
        grid,
        icosahedron,
        icosphere,
        jitter,
        octahedron,
        random_edge_flips,
        split_faces,
        subdivide,
        subdivided_octahedron,
        uv_torus,
    )
    from core.io import read_mesh, read_polygons, write_mesh
    from core.metrics import compare
    from core.noise_propagation import NoiseResult, noise_propagation
    from core.reconstruct import Reconstruction, reconstruct
    from core.smoothing import SmoothingResult, dual_smooth, laplacian_smooth, smooth, taubin_smooth
    from core.theorem import theorem1_residuals

__version__ = "0.1.0"

_LAZY = {
    # name: module that defines it (loaded on first use, PEP 562)
    "read_mesh": "core.io",
    "write_mesh": "core.io",
    "read_polygons": "core.io",
    "dual_mesh": "core.dual",
    "DualMesh": "core.dual",
    "reconstruct": "core.reconstruct",
    "Reconstruction": "core.reconstruct",
    "smooth": "core.smoothing",
    "laplacian_smooth": "core.smoothing",
    "taubin_smooth": "core.smoothing",
    "dual_smooth": "core.smoothing",
    "SmoothingResult": "core.smoothing",
    "noise_propagation": "core.noise_propagation",
    "NoiseResult": "core.noise_propagation",
    "theorem1_residuals": "core.theorem",
    "compare": "core.metrics",
    "MeshLike": "core.coerce",
    "as_mesh": "core.coerce",
    # generators (test meshes, Sec. 4.2's parity fixes)
    "icosahedron": "core.generators",
    "octahedron": "core.generators",
    "icosphere": "core.generators",
    "subdivided_octahedron": "core.generators",
    "uv_torus": "core.generators",
    "grid": "core.generators",
    "subdivide": "core.generators",
    "split_faces": "core.generators",
    "jitter": "core.generators",
    "random_edge_flips": "core.generators",
}
_SUBMODULES = ("generators", "io", "dual", "smoothing", "metrics")


def __getattr__(name: str) -> object:
    import importlib

    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
    elif name in _SUBMODULES:
        value = importlib.import_module(f"core.{name}")
    else:
        raise AttributeError(f"module 'core' has no attribute {name!r}")
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY, *_SUBMODULES})


def _function_over_module(name: str) -> property:
    """A property that is the function ``name`` of the module ``core.<name>``.

    Importing a submodule binds it as an attribute of its package, which would hide the
    lazily loaded function of the same name; a property of the module's class wins over
    that binding (and ``monkeypatch``-style assignments of non-modules still take effect).
    """
    override_key = f"_{name}_override"

    def get(self: types.ModuleType) -> object:
        override = self.__dict__.get(override_key)
        if override is not None:
            return override
        import importlib

        return getattr(importlib.import_module(f"core.{name}"), name)

    def set_(self: types.ModuleType, value: object) -> None:
        if not isinstance(value, types.ModuleType):
            self.__dict__[override_key] = value

    return property(get, set_)


class _FrontDoor(types.ModuleType):
    """``core.reconstruct`` and ``core.noise_propagation`` are the functions, although
    ``core/reconstruct.py`` and ``core/noise_propagation.py`` are modules."""

    reconstruct = _function_over_module("reconstruct")
    noise_propagation = _function_over_module("noise_propagation")


sys.modules[__name__].__class__ = _FrontDoor


__all__ = [
    "CoordinateTooLargeError",
    "DegenerateFaceError",
    "DualMesh",
    "DuplicateFaceError",
    "EmptyMeshError",
    "InconsistentOrientationError",
    "IndexOutOfRangeError",
    "MeshError",
    "MeshFileError",
    "MeshLike",
    "NoiseResult",
    "NonFiniteError",
    "NonManifoldEdgeError",
    "NonManifoldVertexError",
    "NonTriangleFaceError",
    "NotReconstructibleError",
    "ParameterError",
    "Problem",
    "Reconstruction",
    "ShapeError",
    "SmoothingResult",
    "TriMesh",
    "__version__",
    "as_mesh",
    "compare",
    "dual",
    "dual_mesh",
    "dual_smooth",
    "generators",
    "grid",
    "icosahedron",
    "icosphere",
    "io",
    "jitter",
    "laplacian_smooth",
    "metrics",
    "noise_propagation",
    "octahedron",
    "random_edge_flips",
    "read_mesh",
    "read_polygons",
    "reconstruct",
    "smooth",
    "smoothing",
    "split_faces",
    "subdivide",
    "subdivided_octahedron",
    "taubin_smooth",
    "theorem1_residuals",
    "uv_torus",
    "validate",
    "write_mesh",
]
