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

Functions by task (the classes and exceptions follow them in ``help``):

- meshes: ``read_mesh``, ``write_mesh``, ``read_polygons``, ``validate``, ``repair``,
  ``as_mesh`` and the generators (``icosphere``, ``uv_torus``, ``grid``, ``subdivide``, …);
- the dual (Sec. 3, Table 1, Theorem 1): ``dual_mesh``, ``save_dual``, ``load_dual``,
  ``theorem1_residuals``;
- reconstruction from the dual (Sec. 4.2, eq. 6): ``reconstruct``, ``match_corner_order``;
- noise propagation (Sec. 4.3, Fig. 6): ``noise_propagation``;
- smoothing (Sec. 5, eq. 8): ``smooth``, ``dual_smooth``, ``taubin_smooth``,
  ``laplacian_smooth`` (each returns a ``SmoothingResult``), ``compare``.

The names are listed once, in ``__init__.pyi`` beside this file; each loads its module the
first time it is used (scientific-python's lazy_loader), so ``import`` stays cheap. No Qt,
VTK or plotting is imported here (the import contracts in ``pyproject.toml`` enforce it).
"""

import lazy_loader

__version__ = "0.1.0"

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
__all__ = [*__all__, "__version__"]
