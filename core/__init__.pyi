# The public names of mesh_duality.core: the one list. core/__init__.py reads this file
# (lazy_loader.attach_stub), so each name's module is imported the first time it is used,
# and type checkers read it as the package's interface (``X as X``: a stub's re-export).

from . import generators as generators
from . import io as io
from . import metrics as metrics
from . import smoothing as smoothing
from .coerce import MeshLike as MeshLike
from .coerce import as_mesh as as_mesh
from .dual import DualMesh as DualMesh
from .dual import dual_mesh as dual_mesh
from .errors import CoordinateTooLargeError as CoordinateTooLargeError
from .errors import DegenerateFaceError as DegenerateFaceError
from .errors import DuplicateFaceError as DuplicateFaceError
from .errors import EmptyMeshError as EmptyMeshError
from .errors import InconsistentOrientationError as InconsistentOrientationError
from .errors import IndexOutOfRangeError as IndexOutOfRangeError
from .errors import MeshError as MeshError
from .errors import MeshFileError as MeshFileError
from .errors import NonFiniteError as NonFiniteError
from .errors import NonManifoldEdgeError as NonManifoldEdgeError
from .errors import NonManifoldVertexError as NonManifoldVertexError
from .errors import NonTriangleFaceError as NonTriangleFaceError
from .errors import NotReconstructibleError as NotReconstructibleError
from .errors import ParameterError as ParameterError
from .errors import Problem as Problem
from .errors import ShapeError as ShapeError
from .generators import grid as grid
from .generators import icosahedron as icosahedron
from .generators import icosphere as icosphere
from .generators import jitter as jitter
from .generators import octahedron as octahedron
from .generators import random_edge_flips as random_edge_flips
from .generators import split_faces as split_faces
from .generators import subdivide as subdivide
from .generators import subdivided_octahedron as subdivided_octahedron
from .generators import uv_torus as uv_torus
from .io import read_mesh as read_mesh
from .io import read_polygons as read_polygons
from .io import write_mesh as write_mesh
from .io.dual import load_dual as load_dual
from .io.dual import save_dual as save_dual
from .mesh import TriMesh as TriMesh
from .mesh import validate as validate
from .mesh_repair import RepairResult as RepairResult
from .mesh_repair import repair as repair
from .metrics import (
    compare as compare,
)
from .reconstruction.corner_order import (
    match_corner_order as match_corner_order,
)
from .reconstruction.methods import Reconstruction as Reconstruction
from .reconstruction.methods import reconstruct as reconstruct
from .reconstruction.noise import NoiseResult as NoiseResult
from .reconstruction.noise import noise_propagation as noise_propagation
from .smoothing.methods import SmoothingResult as SmoothingResult
from .smoothing.methods import dual_smooth as dual_smooth
from .smoothing.methods import laplacian_smooth as laplacian_smooth
from .smoothing.methods import smooth as smooth
from .smoothing.methods import taubin_smooth as taubin_smooth
from .theorem import (
    theorem1_residuals as theorem1_residuals,
)

__version__: str
