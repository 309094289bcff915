"""Which tab of the GUI shows each claim of :mod:`core.claims` (core knows no tabs).

Used by the Claims tab ("Show in tab") and by ``mesh-duality claims --json`` (each entry's
``view``); Qt-free so that the command can import it.
"""

from __future__ import annotations

VIEWS: tuple[str, ...] = ("mesh", "reconstruction", "noise", "smoothing", "inspector")
"""Tabs that show a claim (the panel module is ``app.gui.panels.<view>_panel``)."""

CLAIM_VIEWS: dict[str, str] = {
    "theorem1": "inspector",
    "genus_invariance": "mesh",
    "theorem2_condition": "reconstruction",
    "eq4_seed": "reconstruction",
    "footnote2_split": "reconstruction",
    "linear_cost": "reconstruction",
    "eq3_stability": "reconstruction",
    "noise_growth_ek": "noise",
    "lsq_noise_amplification": "noise",
    "lsq_cubic_cost": "reconstruction",
    "lsq_approximate": "reconstruction",
    "taubin_rule": "smoothing",
    "g_bound": "smoothing",
    "dual_taubin_convergence": "smoothing",
    "nff_storage": "inspector",
}
"""Claim id → the tab that shows it."""


def claim_view(claim_id: str) -> str:
    """The tab of ``claim_id``; a claim not listed is shown on the mesh tab."""
    return CLAIM_VIEWS.get(claim_id, "mesh")
