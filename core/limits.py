"""The size rules of the library: each threshold's one home, and the refusal they share.

=====================  =========  ==========================================================
name                   value      what happens above it
=====================  =========  ==========================================================
CLAIMS_MAX_FACES       200,000    :func:`core.claims.check_claims` refuses the mesh
                                  (``max_faces`` lifts it): eq. (6), its noise and
                                  σ_min(N_FV) are sparse solves that grow faster than the mesh
=====================  =========  ==========================================================

The others live beside the code they govern and are listed in docs/architecture.md ("Size
rules"): ``L_CURVE_MAX_FACES`` and ``DIRECT_MAX_VERTICES``
(:mod:`core.reconstruction.regularized`). This module imports nothing, so a command can
refuse a large file before it loads the numerical stack.
"""

from __future__ import annotations

CLAIMS_MAX_FACES = 200_000
"""Meshes of more faces are refused by the claims: 13 s for every claim at 92,864 faces on
a 2-core EPYC, super-linear beyond (docs/benchmarks.md, "figures and claims against size")."""


def check_size(n_faces: int, max_faces: int | None, what: str, lift: str) -> None:
    """Refuse ``n_faces`` above ``max_faces`` (None: no limit) with what to do instead."""
    if max_faces is not None and n_faces > max_faces:
        from .errors import MeshTooLargeError

        raise MeshTooLargeError(
            f"{what} takes meshes of up to {max_faces:,} faces and this one has "
            f"{n_faces:,}: its sparse solves grow faster than the mesh (minutes to hours "
            f"above that); run it on a part or a coarser version of the mesh, or {lift}"
        )
