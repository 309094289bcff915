"""mesh-duality core: the mathematics of *Triangle mesh duality* (Patané), numpy/scipy only.

No Qt, VTK or plotting is imported here (``tests/test_architecture.py`` enforces it).
"""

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

__version__ = "0.1.0"

__all__ = [
    "CoordinateTooLargeError",
    "DegenerateFaceError",
    "DuplicateFaceError",
    "EmptyMeshError",
    "InconsistentOrientationError",
    "IndexOutOfRangeError",
    "MeshError",
    "MeshFileError",
    "NonFiniteError",
    "NonManifoldEdgeError",
    "NonManifoldVertexError",
    "NonTriangleFaceError",
    "NotReconstructibleError",
    "ParameterError",
    "Problem",
    "ShapeError",
    "TriMesh",
    "__version__",
    "validate",
]
