"""Noise for smoothing inputs: the "normal error" of Figs. 9–10 and isotropic noise.

Both kinds are Gaussian with standard deviation ``σ · ℓ``, where ℓ is the mesh's mean
edge length, drawn from ``numpy.random.default_rng(seed)``, so the same ``(σ, seed)``
gives the same mesh. Only vertices that belong to a face move. (These perturb the primal
vertices for Sec. 5; the Sec. 4.3 experiment adds a scalar e to one dual vertex and lives
elsewhere.)
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from ..errors import ParameterError
from ..mesh import TriMesh
from ..normals import vertex_normals

NoiseKind = Literal["normal", "iso"]
NOISE_KINDS: tuple[str, ...] = ("normal", "iso")


def check_sigma(sigma: float) -> float:
    """σ as a float; :class:`~core.errors.ParameterError` unless finite and >= 0."""
    if isinstance(sigma, bool) or not isinstance(sigma, int | float | np.integer | np.floating):
        raise ParameterError(f"noise sigma must be a number, got {sigma!r}")
    if not math.isfinite(float(sigma)) or float(sigma) < 0:
        raise ParameterError(f"noise sigma must be finite and >= 0, got {sigma}")
    return float(sigma)


def normal_noise(mesh: TriMesh, sigma: float, seed: int = 0) -> TriMesh:
    """Move each vertex along its normal: ``p_i + e_i n_i``, ``e_i ~ N(0, (σℓ)²)``.

    The "normal error" of Figs. 9(b) and 10(b). Returns a mesh sharing ``mesh``'s faces
    and cached relations (``TriMesh.with_points``).
    """
    scale = check_sigma(sigma) * mesh.mean_edge_length
    rng = np.random.default_rng(seed)
    amount = rng.normal(scale=1.0, size=mesh.n_vertices) * scale
    amount[~mesh.topology.is_referenced] = 0.0
    return mesh.with_points(mesh.points + amount[:, None] * vertex_normals(mesh))


def isotropic_noise(mesh: TriMesh, sigma: float, seed: int = 0) -> TriMesh:
    """Add ``N(0, (σℓ)²)`` independently to x, y and z of every vertex in a face."""
    scale = check_sigma(sigma) * mesh.mean_edge_length
    rng = np.random.default_rng(seed)
    noise = rng.normal(scale=1.0, size=mesh.points.shape) * scale
    noise[~mesh.topology.is_referenced] = 0.0
    return mesh.with_points(mesh.points + noise)


def perturb(mesh: TriMesh, kind: NoiseKind, sigma: float, seed: int = 0) -> TriMesh:
    """``normal_noise`` or ``isotropic_noise`` by name (``"normal"`` or ``"iso"``)."""
    if kind == "normal":
        return normal_noise(mesh, sigma, seed)
    if kind == "iso":
        return isotropic_noise(mesh, sigma, seed)
    raise ParameterError(f"unknown noise kind {kind!r}; choose one of {', '.join(NOISE_KINDS)}")
