"""The Noise tab's model, without Qt (Sec. 4.3, Fig. 6): its request, job, outcome and scene.

A :class:`NoiseRequest` holds what the controls stand for (method, what is perturbed, e or
σ, the dual vertex b_j, the random seed, α); :func:`run_noise_experiment` is the job the tab
submits to its task runner: the experiment of
:func:`core.reconstruction.noise.noise_propagation` and the same at 2e, whose ratio of
maximum errors d_v(2e)/d_v(e) is the tab's linearity check (Sec. 4.3 says the error grows
like e^k; it is linear in e with a multiplier that grows about r^k, docs/PAPER-NOTES.md).
:func:`failure` turns an exception of the job into the texts the tab shows;
:func:`colour_range` is the colour scale of d_v (linear, or log from the round-off floor);
the ``*_polydata`` builders make the tab's datasets, so that the panel only binds widgets.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pyvista as pv

from ...core.errors import MeshError, NotReconstructibleError
from ...core.mesh import TriMesh
from ...core.reconstruction.methods import NO_SEED_REASON
from ...core.reconstruction.noise import NoiseResult, noise_propagation

ROUND_OFF_FRACTION = 1e-3
"""Errors below this fraction of the input perturbation are round-off of cancellations (the
true error is the perturbation times integer multipliers, or exactly 0): log colours start
there and draw them in the grey of zero, labelled below the bar."""

D_V_BAR = {
    "title": "d_v",
    "fmt": "%.1e",
    "n_labels": 5,
    "vertical": True,
    "position_x": 0.86,
    "position_y": 0.12,
    "width": 0.07,
    "height": 0.76,
    "title_font_size": 14,
    "label_font_size": 12,
    "color": "black",
}
"""The scalar bar of d_v (right of the mesh, vertical)."""


@dataclass(frozen=True)
class NoiseRequest:
    """One experiment of Sec. 4.3: what the Noise tab's controls stand for."""

    method: str
    target: str
    """``"seeds"`` (v, w of eq. 4; Fig. 6a), ``"dual-vertex"`` (b_j; Fig. 6b) or ``"all"``."""
    epsilon: float
    """The displacement e of the seeds or of b_j (``"all"``: σ)."""
    sigma: float = 0.0
    seed: int = 0
    dual_vertex: int | None = None
    """b_j for ``"dual-vertex"`` (None: the experiment picks one the propagation uses)."""
    alpha: float | None = None
    """The regularization weight of eq. (6) (None: the L-curve's choice)."""

    def kwargs(self) -> dict:
        """The keyword arguments of :func:`noise_propagation` (without ``method``)."""
        params: dict = {"target": self.target, "epsilon": float(self.epsilon)}
        if self.target == "dual-vertex" and self.dual_vertex is not None:
            params["dual_vertex"] = int(self.dual_vertex)
        if self.target == "all":
            params["sigma"] = float(self.sigma)
            params["seed"] = int(self.seed)
        if self.method == "regularized" and self.alpha is not None:
            params["alpha"] = float(self.alpha)
        return params

    def doubled(self, dual_vertex: int | None) -> NoiseRequest:
        """The same perturbation at twice its size (the same b_j as the first run)."""
        return dataclasses.replace(
            self,
            epsilon=2.0 * self.epsilon,
            sigma=2.0 * self.sigma,
            dual_vertex=dual_vertex if dual_vertex is not None else self.dual_vertex,
        )


@dataclass(frozen=True)
class NoiseOutcome:
    """A finished experiment: its mesh, result and d_v(2e)/d_v(e)."""

    mesh: TriMesh
    request: NoiseRequest
    result: NoiseResult
    linearity: float
    """max d_v at 2e over max d_v at e (2 for a linear propagation; NaN when d_v ≡ 0)."""

    @property
    def compare_request(self) -> tuple:
        """What the every-method chart needs: the same perturbation (the same b_j)."""
        same = self.request.kwargs()
        same.pop("alpha", None)
        if self.result.dual_vertex is not None and self.request.target == "dual-vertex":
            same["dual_vertex"] = int(self.result.dual_vertex)
        return (self.mesh, self.request.method, self.result, same, self.request.alpha)


def run_noise_experiment(
    mesh: TriMesh, request: NoiseRequest, progress: Callable[[float], object] = lambda _: None
) -> NoiseOutcome:
    """Sec. 4.3 on ``mesh``: the experiment, then the same at 2e for the linearity readout."""
    method = request.method
    result = noise_propagation(mesh, method=method, **request.kwargs())
    progress(0.5)
    twice = noise_propagation(mesh, method=method, **request.doubled(result.dual_vertex).kwargs())
    progress(1.0)
    ratio = twice.c_v / result.c_v if result.c_v > 0 else float("nan")
    return NoiseOutcome(mesh, request, result, float(ratio))


@dataclass(frozen=True)
class NoiseFailure:
    """What the tab shows when the experiment raised."""

    html: str
    """The message above the views (rich text)."""
    chart_message: str
    """The text drawn in the chart in place of Fig. 6."""
    dialog: str | None
    """The text of an error dialog (None: an expected refusal, no dialog)."""


def failure(exc: Exception) -> NoiseFailure:
    """The texts of a failed experiment: a mesh with no seed edge of eq. (4) is a refusal of
    the method (no dialog); a broken mesh or an unexpected error opens a dialog too."""
    chart = "No experiment: see the message above the views"
    if isinstance(exc, NotReconstructibleError):
        reason = NO_SEED_REASON if NO_SEED_REASON in str(exc) else str(exc)
        html = (
            f"<b>No noise experiment on this mesh</b>: {reason}. Sec. 4.3 perturbs the "
            "input of the reconstruction, which starts from eq. (4) at such an edge "
            "(Theorem 2's condition is not sufficient; docs/PAPER-NOTES.md)."
        )
        chart = "No odd–odd seed edge (v, w) for eq. (4):\nno noise experiment on this mesh"
        return NoiseFailure(html, chart, None)
    if isinstance(exc, MeshError):
        return NoiseFailure(f"<b>Noise experiment failed:</b> {exc}", chart, str(exc))
    text = f"<b>Unexpected error in the noise experiment:</b> {type(exc).__name__}: {exc}"
    return NoiseFailure(text, chart, text)


def unused_dual_vertex_html(j: int) -> str:
    """The warning for a b_j that eq. (3) never reads (its error is zero everywhere)."""
    return (
        f"<b>b<sub>{j}</sub> is not used by the propagation</b>: eq. (3) determined every "
        f"vertex of face {j} from other faces and face {j} is in neither seed fan, so "
        "moving its barycenter changes nothing — <b>the error is zero everywhere</b>. "
        "(The BFS uses only about half of the barycenters; pick another face.)"
    )


@dataclass(frozen=True)
class ColourRange:
    """How d_v is coloured: whether at all, the range, the scale and what lies below it."""

    coloured: bool
    """False when there is no result or d_v ≡ 0 (plain grey, no bar)."""
    clim: tuple[float, float]
    log_scale: bool
    zeros_below: bool
    """Some vertices lie below the range (drawn in the grey of zero)."""
    below_label: str


def colour_range(d_v: np.ndarray, log: bool, perturbation: float) -> ColourRange:
    """The colour scale of d_v: linear from 0, or log from the larger of min d_v > 0 and the
    round-off floor ``ROUND_OFF_FRACTION · perturbation``."""
    positive = d_v[d_v > 0]
    if not positive.size:
        return ColourRange(False, (0.0, 1.0), False, False, "0")
    high = float(positive.max())
    if not log:
        return ColourRange(True, (0.0, high), False, False, "0")
    low = max(float(positive.min()), ROUND_OFF_FRACTION * perturbation)
    if high <= low:
        low = high / 10.0
    below = f"<{low:.0e}" if np.any(positive < low) else "0"
    return ColourRange(True, (low, high), True, bool(np.any(d_v < low)), below)


def seed_edge_polydata(points: np.ndarray, edge: tuple[int, int] = (0, 1)) -> pv.PolyData:
    """The seed edge (v, w) of eq. (4) as one line."""
    return pv.PolyData(np.asarray(points)[list(edge)].copy(), lines=np.array([2, 0, 1]))


def picked_face_polydata(mesh: TriMesh, face: int = 0) -> pv.PolyData:
    """The outline of the picked face j (a closed line through its three corners)."""
    corners = np.asarray(mesh.points)[mesh.faces[face]].copy()
    return pv.PolyData(corners, lines=np.array([4, 0, 1, 2, 0]))


def picked_barycenter_polydata(mesh: TriMesh, face: int = 0) -> pv.PolyData:
    """The perturbed dual vertex b_j, one point."""
    return pv.PolyData(mesh.face_barycenters[face : face + 1].copy())


def plot_columns(result: NoiseResult) -> dict[str, list]:
    """CSV columns of Fig. 6: sorted d_v (n_V rows), sorted d_n (n_F) and, per BFS depth
    k = 0..D, the max and mean of d_v (D + 1); the columns have their own lengths."""
    return {
        "d_v_sorted": result.d_v_sorted.tolist(),
        "d_n_sorted": result.d_n_sorted.tolist(),
        "depth": list(range(result.depth_max.shape[0])),
        "d_v_max_at_depth": result.depth_max.tolist(),
        "d_v_mean_at_depth": result.depth_mean.tolist(),
    }
