"""mesh-duality core: the mathematics of *Triangle mesh duality* (Patané), numpy/scipy only.

The front door: every function a user of the paper needs, in one flat namespace, each taking
a :class:`TriMesh` or a ``(points, faces)`` pair of plain arrays (:mod:`core.coerce`).

>>> from mesh_duality import core
>>> mesh = core.icosphere(1)
>>> dual = core.dual_mesh((mesh.points.tolist(), mesh.faces.tolist()))  # plain lists work
>>> dual.n_dual_vertices, dual.n_dual_faces
(80, 42)
>>> core.reconstruct(dual, "least-squares").reconstructed
True

The names are listed once, in ``__init__.pyi`` beside this file; each loads its module the
first time it is used (scientific-python's lazy_loader), so ``import`` stays cheap. No Qt,
VTK or plotting is imported here (the import contracts in ``pyproject.toml`` enforce it).
"""

import lazy_loader

__version__ = "0.1.0"

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
__all__ = [*__all__, "__version__"]
