"""Area-weighted unit vertex normals, for every vertex or for a few (vectorised).

``n_v ∝ Σ_{f ∈ VF(v)} A_f n_f`` over the faces at ``v`` (0-based vertex ``v``), with the
weights :attr:`TriMesh.scaled_face_areas` (proportional to the areas, which underflow to 0
on a mesh at 1e-300): the same normals at every scale. Zero-area faces have a zero
``face_normals`` row and add nothing. Used by the noise along the normals of Figs. 9(b)
and 10(b) (:mod:`core.smoothing.perturbation`) and by the GUI's vertex neighbourhoods (Figs. 2, 3,
8).
"""

from __future__ import annotations

import numpy as np

from .mesh import TriMesh


def vertex_normals(
    mesh: TriMesh, vertices: object = None, *, fallback: object = None
) -> np.ndarray:
    """(n, 3) unit area-weighted vertex normals of ``vertices`` (None: all ``nV``).

    Parameters
    ----------
    mesh : TriMesh
    vertices : (n,) array_like of int, optional
        0-based vertex indices; None gives every vertex (one pass over the faces). A few
        vertices cost only their fans (``mesh.vertex_faces`` rows), not a pass over the mesh.
    fallback : (3,) array_like of float, optional
        The normal of a vertex whose weighted sum vanishes (no face, or only zero-area
        faces); None gives the zero vector.
    """
    if vertices is None:
        weighted = mesh.face_normals * mesh.scaled_face_areas[:, None]  # ∝ A_f, no underflow
        owners = mesh.faces.ravel()
        per_slot = np.repeat(weighted, 3, axis=0)
        n_rows = mesh.n_vertices
    else:
        chosen = np.asarray(vertices, dtype=np.int64).ravel()
        relation = mesh.vertex_faces
        starts = relation.offsets[chosen]
        counts = relation.offsets[chosen + 1] - starts
        n_rows = chosen.shape[0]
        owners = np.repeat(np.arange(n_rows), counts)
        first_slot = np.repeat(starts - (np.cumsum(counts) - counts), counts)
        fans = relation.indices[first_slot + np.arange(owners.shape[0])]
        per_slot = mesh.face_normals[fans] * mesh.scaled_face_areas[fans, None]
    sums = np.stack(
        [np.bincount(owners, per_slot[:, c], minlength=n_rows) for c in range(3)], axis=1
    ).reshape(n_rows, 3)
    length = np.linalg.norm(sums, axis=1)
    normals = np.zeros_like(sums)
    if fallback is not None:
        normals[:] = np.asarray(fallback, dtype=np.float64)
    ok = length > 0
    normals[ok] = sums[ok] / length[ok, None]
    return normals
