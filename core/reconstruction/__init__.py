"""Reconstruction of a triangle mesh from its dual alone (Sec. 4.2–4.3, eqs. 3, 4 and 6).

================  ===========================================================================
module            what it holds
================  ===========================================================================
``methods``       :func:`reconstruct`: eq. (4)'s seeds, eq. (3)'s propagation, eq. (6)'s
                  least squares, the verdict and its reasons
``null_space``    the null space of N_FV per component and an exact solver of N_FV P = B
``regularized``   Laplacian-regularized least squares for a noisy B, with its L-curve
``corner_order``  which corner of each recovered face comes first
``noise``         noise propagation through every method (Sec. 4.3, Fig. 6)
================  ===========================================================================
"""

from .corner_order import match_corner_order
from .methods import METHODS, Reconstruction, reconstruct

__all__ = ["METHODS", "Reconstruction", "match_corner_order", "reconstruct"]
