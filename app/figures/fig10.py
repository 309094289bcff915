"""Fig. 10: normal noise and dual smoothing on the largest genus-1 mesh, k = 10 (Sec. 5).

Default mesh: assets/elk.off subdivided twice (52,640 faces). See
:mod:`app.figures.noisy_smoothing`.
"""

from __future__ import annotations

from ...core.smoothing.methods import PAPER_ITERATIONS
from .noisy_smoothing import make_noisy

NAME = "fig10"
TITLE = "Normal noise, dual smoothing, k = 10"


def make(run) -> None:
    make_noisy(run, NAME, PAPER_ITERATIONS)
