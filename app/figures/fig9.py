"""Fig. 9: normal noise and dual smoothing on the larger genus-1 mesh, k = 20 (Sec. 5).

Default mesh: assets/knot1.off subdivided once (25,600 faces). See
:mod:`app.figures.noisy_smoothing`.
"""

from __future__ import annotations

from .noisy_smoothing import make_noisy

NAME = "fig9"
TITLE = "Normal noise, dual smoothing, k = 20"
ITERATIONS = 20
"""The paper's k for Fig. 9 (Figs. 7 and 10 use 10)."""


def make(run) -> None:
    make_noisy(run, NAME, ITERATIONS)
