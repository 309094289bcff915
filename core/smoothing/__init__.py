"""Smoothing (Sec. 5): Laplacian (eq. 7), Taubin λ|μ and the dual Laplacian (eq. 8).

=================  ==========================================================================
module             what it holds
=================  ==========================================================================
``methods``        the smoothers, their parameters and results, the paper's λ, μ, k
``engines``        one implementation per domain (primal, dual) and backend (numba, numpy)
``filter_basis``   many λ, μ at one k from one Chebyshev basis (the GUI's sliders)
``transfer``       Sec. 5's parameter claims and the dual–Taubin gap, measured
``perturbation``   the "normal error" noise of Figs. 9–10 and isotropic noise
=================  ==========================================================================
"""

from .methods import (
    PAPER_ITERATIONS,
    PAPER_LAMBDA,
    PAPER_MU,
    TAUBIN_LAMBDA,
    TAUBIN_MU,
    SmoothingResult,
    dual_smooth,
    laplacian_smooth,
    smooth,
    taubin_smooth,
)

__all__ = [
    "PAPER_ITERATIONS",
    "PAPER_LAMBDA",
    "PAPER_MU",
    "TAUBIN_LAMBDA",
    "TAUBIN_MU",
    "SmoothingResult",
    "dual_smooth",
    "laplacian_smooth",
    "smooth",
    "taubin_smooth",
]
