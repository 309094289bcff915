"""The Smoothing tab's side charts (a mixin of its panel: ``self`` is the panel).

- the measured gap between the dual (eq. 8) and Taubin results for k = 1..K next to Sec. 5's
  bound (:func:`app.scene.smoothing.gap_series`), computed in the task runner
  ``GAP_DELAY_MS`` after the last parameter change, never mid-drag;
- the sparsity of L and L′ (Fig. 9h), once per mesh;
- their CSV columns with the transfer function's (File → Export plot data).
"""

from __future__ import annotations

import numpy as np

from ....core import operators
from ....core.kernels import one_thread_here
from ....core.smoothing import transfer
from ...scene import smoothing as scene
from .base import guarded as _guarded
from .smoothing_layout import K_MAX

GAP_KEY = "smoothing gap"
SPARSITY_KEY = "smoothing sparsity"
GAP_DELAY_MS = 400
"""The gap chart is recomputed this long after the last parameter change (not mid-drag)."""


class SmoothingCharts:
    """The gap and sparsity charts of the Smoothing tab and the tab's plot data."""

    # ------------------------------------------------------------------ gap chart
    def _schedule_gap(self) -> None:
        outcome = self.outcome
        if outcome is None:
            return
        key = outcome.request.run_key
        if key != self._gap_key:
            self._gap_timer.start(GAP_DELAY_MS)

    @_guarded
    def _run_gap(self) -> None:
        outcome, session = self.outcome, self.session
        if outcome is None or session is None or outcome.clean is not session.clean:
            return
        if self._dragging or self._inflight is not None:
            self._gap_timer.start(GAP_DELAY_MS)
            return
        request, noisy = outcome.request, outcome.noisy
        self._gap_key = request.run_key
        cached = self._norms.get(id(noisy.topology))
        norms = cached[1] if cached is not None and cached[0] is noisy.topology else None
        scene.update_gap(self.gap_canvas.figure, self.gap, "measuring…")
        self.gap_canvas.draw_idle()

        def job(progress):
            one_thread_here()
            found = norms
            if found is None and request.method == "taubin":
                found = (
                    transfer.spectral_norm(operators.average_fv(noisy)),
                    transfer.spectral_norm(operators.average_vf(noisy)),
                )
            progress(0.3)
            series = scene.gap_series(
                noisy, request.lam, request.mu, K_MAX, found or (float("nan"),) * 2,
                primal_method=request.method, weights=request.weights,
                fix_boundary=request.fix_boundary, progress=progress,
            )  # fmt: skip
            return request, noisy, found, series

        self.runner.submit(GAP_KEY, job, self._gap_done, self._gap_error)

    @_guarded
    def _gap_done(self, value) -> None:
        _request, noisy, norms, series = value
        if self.session is None or self.outcome is None or noisy is not self.outcome.noisy:
            return
        if norms is not None:
            self._norms[id(noisy.topology)] = (noisy.topology, norms)
        self.gap = series
        scene.update_gap(self.gap_canvas.figure, series)
        scene.set_gap_marker(self.gap_canvas.figure, self.outcome.request.k)
        self.gap_canvas.draw_idle()

    def _gap_error(self, exc: Exception) -> None:
        self._gap_key = None
        scene.update_gap(self.gap_canvas.figure, None, f"gap not measured: {exc}")
        self.gap_canvas.draw_idle()

    # ------------------------------------------------------------------ sparsity
    @_guarded
    def _update_sparsity(self) -> None:
        mesh = self.document.mesh
        if mesh is None or self._sparsity_for is mesh.topology:
            return
        self._sparsity_for = mesh.topology
        figure = self.sparsity_canvas.figure
        figure.clear()
        figure.text(0.5, 0.5, "sparsity of L and L′…", ha="center", va="center")
        self.sparsity_canvas.draw_idle()

        def job(progress):
            lap, dual_lap = operators.laplacian(mesh), operators.dual_laplacian(mesh)
            progress(0.5)
            images = (scene.sparsity_image(lap), scene.sparsity_image(dual_lap))
            return mesh, lap, dual_lap, images

        self.runner.submit(SPARSITY_KEY, job, self._sparsity_done, self._sparsity_error)

    @_guarded
    def _sparsity_done(self, value) -> None:
        mesh, lap, dual_lap, images = value
        if mesh is not self.document.mesh:
            return
        scene.draw_sparsity(self.sparsity_canvas.figure, lap, dual_lap, images)
        self.sparsity_canvas._relayout = True
        self.sparsity_canvas.draw_idle()

    def _sparsity_error(self, exc: Exception) -> None:
        self._sparsity_for = None
        self._report(f"sparsity of L and L′: {exc}")

    # ------------------------------------------------------------------ export
    def plot_data(self) -> dict[str, list]:
        """CSV columns: the transfer function (t, f^k), the gap chart (k, gap, bound) and
        the errors per vertex of the two compared meshes."""
        data: dict[str, list] = {}
        lines = scene.transfer_lines(self.transfer_canvas.figure)
        data["t"] = np.asarray(lines["f_k"].get_xdata(), dtype=float).tolist()
        data["f_k"] = np.asarray(lines["f_k"].get_ydata(), dtype=float).tolist()
        if self.gap is not None:
            data["gap_k"] = self.gap.iterations.tolist()
            data["gap"] = self.gap.gap.tolist()
            if self.gap.bound is not None:
                data["bound"] = self.gap.bound.tolist()
        if self.outcome is not None:
            data["d_v_dual"] = self.outcome.dual_errors.d_v.tolist()
            data["d_v_primal"] = self.outcome.primal_errors.d_v.tolist()
        return data
