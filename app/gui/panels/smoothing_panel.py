"""The "Smoothing" tab (Sec. 5, eq. 8; Figs. 7, 9, 10): dual Laplacian smoothing vs Taubin.

The loaded mesh is the clean reference. It is perturbed (seeded "normal error" along the
vertex normals as in Figs. 9–10, or isotropic noise; σ in mean edge lengths, σ = 0 gives
Fig. 7's unperturbed input) and smoothed twice with the same λ, μ, k:

- dual (eq. 8): ``P^(k) = N_VF f_{λ,μ}^k(L′) N_FV P`` (Figs. 7c, 9d, 10d);
- Taubin λ|μ: ``P^(k) = f_{λ,μ}^k(L) P`` (Figs. 7d, 9e, 10e) — or, with the "Laplacian"
  method, the plain dual Laplacian (μ = 0) against eq. (7).

Three linked views show the input and the two results; the results are coloured by their
error against the clean mesh on vertices (d_v) or on normals (d_n) (Figs. 7e–f) through ONE
lookup table, ONE colour range and ONE scalar bar. Readouts give RMS d_v, mean normal
angle and volume ratio of each mesh, k_PB = 1/λ + 1/μ and g(λ, μ), with a warning when
the paper's own rules (−μ > λ > 0, 1/λ + 1/μ = 0.1) are broken — its λ = 0.6, μ = −0.5640
break both. Charts: the transfer function f_{λ,μ}^k(t) on t ∈ [0, 2], the measured gap
between the dual and Taubin results for k = 1..K next to Sec. 5's bound, and the sparsity
of L and L′ (Fig. 9h).

Responsiveness: smoothing runs in the task runner on :class:`core.smoothing.methods.SmoothingRun`
objects (checkpointed iterates), so moving k costs |Δk| iterations, never k; a new request
waits for the one in flight (the newest value wins, intermediate values are skipped) unless
that one runs longer than ``SUPERSEDE_MS``, when it is cancelled. Results are written into
the shown datasets in place and each changed view renders once; anti-aliasing is off while
a slider is held. Once the views are drawn, a second job computes the value the slider moves
to next if it keeps its last step (the same λ, μ or k step again, "computed ahead"); the
session keeps computed outcomes, so that step, or a step back to a value shown before, is
shown at once without a job.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QSizePolicy

from ....core import operators
from ....core.errors import MeshError
from ....core.mesh import TriMesh
from ....core.smoothing import perturbation
from ....core.smoothing.methods import (
    PAPER_ITERATIONS,
    PAPER_LAMBDA,
    PAPER_MU,
    TAUBIN_LAMBDA,
    TAUBIN_MU,
)
from ...scene import smoothing as scene
from ...scene.figure_layout import SURFACE
from ...scene.palette import ERROR_CMAP
from ...scene.smoothing_session import (
    SmoothingOutcome,
    SmoothingRequest,
    SmoothingSession,
    input_title,
    readout_html,
    rules_html,
)
from ...schema import Bool, Choice, Float, Int, Table
from ..guard import qt_virtual
from ..views import MeshView
from .base import Panel
from .base import guarded as _guarded
from .controls import ValueControl
from .smoothing_charts import GAP_KEY, SmoothingCharts
from .smoothing_layout import (
    K_MAX,
    LAMBDA_STEPS,
    METHOD_LABELS,
    SIGMA_MAX,
    SmoothingControls,
)

TASK_KEY = "smoothing"
AHEAD_KEY = "smoothing ahead"
"""The job computing the slider's predicted next value while the views render."""
AHEAD_FIELDS = {"lam": "lam", "mu": "mu", "k": "k"}
"""Controls whose steady steps are computed ahead, by the request field they set."""
SUPERSEDE_MS = 250
"""A job in flight longer than this is cancelled by a newer request instead of awaited."""
PRIMAL_TITLES = {"taubin": "Taubin λ|μ: f^k(L) P", "laplacian": "Laplacian, eq. (7): f_λ^k(L) P"}
DUAL_TITLES = {
    "taubin": "Dual smoothing, eq. (8): N_VF f^k(L′) N_FV P",
    "laplacian": "Dual Laplacian (μ = 0): N_VF f_λ^k(L′) N_FV P",
}


# --------------------------------------------------------------------------- widgets
# --------------------------------------------------------------------------- panel
class SmoothingPanel(SmoothingControls, SmoothingCharts, Panel):
    """Sec. 5: noise, dual Laplacian smoothing (eq. 8) against Taubin, errors, claims."""

    title = "Smoothing (Figs. 7, 9, 10)"

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.session: SmoothingSession | None = None
        self.outcome: SmoothingOutcome | None = None
        self.diverged: list[str] = []
        """Names of the compared results that blew up (readout alarm)."""
        self.gap: scene.GapSeries | None = None
        self.last_error: str | None = None
        self.last_traceback = ""
        self.clim = (0.0, 1.0)
        self._views_stale = True
        self._sparsity_for: object | None = None
        self._norms: dict[int, tuple[object, tuple[float, float]]] = {}
        self._inflight: SmoothingRequest | None = None
        self._pending: SmoothingRequest | None = None
        self._gap_key: tuple | None = None
        self._shown_noisy: TriMesh | None = None
        self._dragging = 0
        self._bar_title: str | None = None
        self._changed_views: list[MeshView] = []
        self._rules_key: tuple | None = None
        self._transfer_key: tuple | None = None
        self._positions: dict[str, int] = {}
        """Slider position of each control of :data:`AHEAD_FIELDS` at the last change."""
        self._step: tuple[str, int] | None = None
        """(field, slider steps) of the last change when one control of them moved alone."""
        self._steady: tuple[str, int] | None = None
        """:attr:`_step` when the change before it was the same step (a steady drag or key
        repeat: the next value is worth computing ahead; a guess after an irregular step
        is mostly wrong, and its job only takes the cores from the render)."""
        self._ahead: SmoothingRequest | None = None
        """The request the ahead job computes (None: no such job)."""
        self._adopted = False
        """Whether ``_inflight`` is the ahead job's request (the controls reached it)."""

        self.input_view = self.add_view("Noisy input")
        self.dual_view = self.add_view(DUAL_TITLES["taubin"])
        self.primal_view = self.add_view(PRIMAL_TITLES["taubin"])
        for view in self.views:
            view.title.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.lut = scene.error_lookup_table(ERROR_CMAP)

        self._build_controls()
        self._build_charts()
        self._build_layout()
        self._connect()

        self._supersede_timer = QTimer(self)
        self._supersede_timer.setSingleShot(True)
        self._supersede_timer.timeout.connect(self._supersede)
        self._gap_timer = QTimer(self)
        self._gap_timer.setSingleShot(True)
        self._gap_timer.timeout.connect(self._run_gap)
        self._update_rules()
        self._update_transfer()
        self._note_step()  # the sliders' first positions

    def _connect(self) -> None:
        for control in (self.sigma, self.lam, self.mu, self.k):
            control.changed.connect(self._parameters_changed)
            control.slider.sliderPressed.connect(self._drag_started)
            control.slider.sliderReleased.connect(self._drag_finished)
        for signal in (self.seed.valueChanged, self.fix_boundary.toggled):
            signal.connect(self._parameters_changed)
        for combo in (self.noise, self.method, self.weights):
            combo.currentIndexChanged.connect(self._parameters_changed)
        self.colour.currentIndexChanged.connect(self._colour_changed)
        for toggle in (self.hold_range, self.clip_range):
            toggle.toggled.connect(self._colour_changed)
        self.show_edges.toggled.connect(self._edges_changed)
        self.paper_button.clicked.connect(self.paper_preset)
        self.taubin_button.clicked.connect(self.taubin_preset)
        self.runner.finished.connect(self._job_finished)

    # ------------------------------------------------------------------ parameters
    def settled(self) -> bool:
        """Whether the views show the controls' current request, with no job left to run
        (not even the one computing the slider's next value ahead)."""
        return self.shows_request() and not self.runner.busy(AHEAD_KEY)

    def shows_request(self) -> bool:
        """Whether the views show the controls' current request and nothing runs for it
        (a job may compute the slider's next value ahead)."""
        outcome = self.outcome
        return (
            self._inflight is None
            and self._pending is None
            and not self.runner.busy(TASK_KEY)
            and outcome is not None
            and outcome.request == self.request()
        )

    def request(self) -> SmoothingRequest:
        """The request the controls stand for."""
        return SmoothingRequest(
            noise=str(self.noise.currentData()),
            sigma=self.sigma.value(),
            seed=int(self.seed.value()),
            method=str(self.method.currentData()),
            weights=str(self.weights.currentData()),
            fix_boundary=bool(self.fix_boundary.isChecked() and self.fix_boundary.isEnabled()),
            lam=self.lam.value(),
            mu=self.mu.value(),
            k=int(self.k.value()),
            colour=self.error_mode,
            percentile=self.percentile,
        )

    @property
    def error_mode(self) -> str:
        return str(self.colour.currentData())

    @property
    def percentile(self) -> float | None:
        """Top of the shared colour range: this percentile of the errors (None: the max)."""
        return scene.CLIP_PERCENTILE if self.clip_range.isChecked() else None

    def set_parameters(self, lam: float, mu: float, k: int | None = None) -> None:
        """Move λ, μ (and k) at once: one request, not three."""
        for control in (self.lam, self.mu, self.k):
            control.blockSignals(True)
        self.lam.set_value(lam)
        self.mu.set_value(mu)
        if k is not None:
            self.k.set_value(k)
        for control in (self.lam, self.mu, self.k):
            control.blockSignals(False)
        self._parameters_changed()

    def paper_preset(self) -> None:
        self.set_parameters(PAPER_LAMBDA, PAPER_MU, PAPER_ITERATIONS)

    def taubin_preset(self) -> None:
        self.set_parameters(TAUBIN_LAMBDA, TAUBIN_MU)

    @_guarded
    def _parameters_changed(self, *_args) -> None:
        self._note_step()
        self.update_views()  # first: the job computes while the texts and chart update
        self.mu.setEnabled(self.method.currentData() != "laplacian")
        if self._inflight is None:  # no job (hidden tab, no mesh): the texts and chart now
            self._update_rules()
            self._update_transfer()

    def _controls(self) -> dict[str, ValueControl]:
        return {"lam": self.lam, "mu": self.mu, "k": self.k}

    def _note_step(self) -> None:
        """Remember which of λ, μ, k moved alone, and by how many slider steps."""
        positions = {name: c.slider.value() for name, c in self._controls().items()}
        moved = [
            (name, positions[name] - self._positions[name])
            for name in positions
            if name in self._positions and positions[name] != self._positions[name]
        ]
        step = moved[0] if len(moved) == 1 else None
        self._steady = step if step is not None and step == self._step else None
        self._step = step
        self._positions = positions

    def _drag_started(self) -> None:
        self._dragging += 1
        if self._dragging == 1:
            for view in self.views:
                view.set_multisampling(False)

    @_guarded
    def _drag_finished(self) -> None:
        self._dragging = max(0, self._dragging - 1)
        if self._dragging:
            return
        for view in self.views:
            view.set_multisampling(not self.large())
        if self._inflight is None and self._pending is None:
            self._render(self.views)
        self._schedule_gap()

    # ------------------------------------------------------------------ document
    @_guarded
    def on_mesh_changed(self) -> None:
        self._reset(rebuild=True)

    @_guarded
    def on_geometry_changed(self) -> None:
        self._reset(rebuild=False)

    def _reset(self, rebuild: bool) -> None:
        mesh = self.document.mesh
        for key in (TASK_KEY, GAP_KEY, AHEAD_KEY):
            self.runner.cancel(key)
        self._inflight = self._pending = self._ahead = None
        self._adopted, self._step, self._steady = False, None, None
        self.outcome, self.gap, self._gap_key, self._shown_noisy = None, None, None, None
        self.session = SmoothingSession(mesh) if mesh is not None else None
        if rebuild:
            for view in self.views:
                view.clear()
            self._bar_title = None
            self._sparsity_for = None
        scene.update_gap(self.gap_canvas.figure, None, "measuring…")
        self.gap_canvas.draw_idle()
        if mesh is None:
            self.readout.setText("")
            return
        has_boundary = mesh.boundary_vertices.shape[0] > 0
        self.fix_boundary.setEnabled(has_boundary)
        self.fix_boundary.setToolTip(
            "Keep the boundary vertices at their input positions"
            if has_boundary
            else "The mesh is closed: it has no boundary vertex to fix"
        )
        if rebuild or "surface" not in self.dual_view.datasets:
            self._build_scene(mesh)
        self._views_stale = True
        if self.isVisible():
            self.update_views()
            self._update_sparsity()

    def _build_scene(self, mesh: TriMesh) -> None:
        edges = self.show_edges.isChecked()
        self.input_view.show(
            "surface", scene.smoothing_polydata(mesh), color=SURFACE, show_edges=edges,
            edge_color="#8a8478", smooth_shading=False,
        )  # fmt: skip
        for view in (self.dual_view, self.primal_view):
            view.show(
                "surface", scene.smoothing_polydata(mesh), scalars="d_v", cmap=ERROR_CMAP,
                clim=self.clim, show_scalar_bar=False, show_edges=edges, edge_color="#555555",
                smooth_shading=False, nan_color=scene.NAN_COLOUR,
            )  # fmt: skip
        scene.colour_by_error(self._mappers(), self.lut, self.error_mode, self.clim)
        self._update_scalar_bar()
        self.input_view.reset_camera()

    def _mappers(self) -> list:
        return [v.actors["surface"].mapper for v in (self.dual_view, self.primal_view)
                if "surface" in v.actors]  # fmt: skip

    def _update_scalar_bar(self) -> None:
        """The ONE scalar bar (in the right-hand compared view) for the shared table."""
        title = scene.ERROR_TITLES[self.error_mode]
        plotter = self.primal_view.plotter
        if self._bar_title == title or "surface" not in self.primal_view.actors:
            return
        for name in list(plotter.scalar_bars.keys()):
            plotter.remove_scalar_bar(name, render=False)
        plotter.add_scalar_bar(
            title=title, mapper=self.primal_view.actors["surface"].mapper, vertical=True,
            position_x=0.86, position_y=0.12, width=0.08, height=0.76, fmt="%.2g",
            n_labels=5, title_font_size=14, label_font_size=11, color="black",
            above_label="above",
        )  # fmt: skip
        self._bar_title = title

    @qt_virtual()
    def showEvent(self, event) -> None:
        super().showEvent(event)
        if self.document.mesh is not None:
            if self._views_stale:
                self.update_views()
            self._update_sparsity()

    # ------------------------------------------------------------------ running
    @_guarded
    def update_views(self) -> None:
        """Ask for the state of the controls: now, or after the job in flight."""
        if self.session is None:
            return
        if not self.isVisible():
            self._views_stale = True
            return
        self._views_stale = False
        request = self.request()
        if self._inflight is not None and self._busy():
            self._pending = request
            return
        outcome = self.session.cached(request)
        if outcome is not None:  # computed ahead, or shown before: no job
            self._inflight = self._pending = None
            self._show_now(outcome)
            return
        self._submit(request)

    def _busy(self) -> bool:
        """Whether the job of ``_inflight`` is still running."""
        return self.runner.busy(TASK_KEY) or (self._adopted and self.runner.busy(AHEAD_KEY))

    def _submit(self, request: SmoothingRequest) -> None:
        """Run ``request``, or wait for the ahead job if that computes it already."""
        session = self.session
        if request == self._ahead and self.runner.busy(AHEAD_KEY):
            self._inflight, self._pending, self._adopted = request, None, True
            return
        if self._ahead is not None:  # a wrong guess: it must not hold the session's lock
            self.runner.cancel(AHEAD_KEY)
            self._ahead = None
        self._adopted = False
        self._inflight, self._pending = request, None
        self.hold_repaints()  # the handle, texts and views appear together (update_hold)
        self.runner.submit(
            TASK_KEY,
            lambda progress: session.compute(request, progress),
            self._on_done,
            self._on_error,
        )
        self._supersede_timer.start(SUPERSEDE_MS)

    def _supersede(self) -> None:
        """The job in flight is long: cancel it in favour of the newest request."""
        if self._pending is not None:
            self._submit(self._pending)

    def _job_finished(self, key: str, _seconds: float) -> None:
        """A cancel from the status bar drops our job: forget it and run what waits."""
        if key in (TASK_KEY, AHEAD_KEY) and not self.runner.busy(key):
            QTimer.singleShot(0, self._after_finish)

    def _after_finish(self) -> None:
        if not self.runner.busy(AHEAD_KEY):
            self._ahead = None
        if self._inflight is not None and not self._busy():
            self._inflight, self._adopted = None, False
            if self._pending is not None:
                self._submit(self._pending)
            else:
                self.release_repaints()  # (cancelled from the status bar)

    # ------------------------------------------------------------------ ahead
    def _compute_ahead(self) -> None:
        """After two equal steps of one control, compute the request one more such step
        would make, once the
        views are drawn (software OpenGL renders on every core: a job beside a render
        slows the render by as much as it computes). A wrong guess is cancelled at the
        job's next progress report, which comes after each kernel."""
        step, outcome, session = self._steady, self.outcome, self.session
        if step is None or outcome is None or session is None:
            return
        name, delta = step
        control = self._controls()[name]
        value = control.value_at(control.slider.value() + delta)
        if value is None:
            return
        field = AHEAD_FIELDS[name]
        request = dataclasses.replace(
            outcome.request, **{field: int(value) if field == "k" else value}
        )
        if request == self._ahead or session.cached(request) is not None:
            return
        self._ahead = request
        self.runner.submit(
            AHEAD_KEY,
            lambda progress: session.compute(request, progress),
            self._ahead_done,
            self._ahead_error,
        )

    @_guarded
    def _ahead_done(self, outcome: SmoothingOutcome) -> None:
        self._ahead = None
        if self._adopted and outcome.request == self._inflight:
            self._on_done(outcome)

    def _ahead_error(self, exc: Exception) -> None:
        self._ahead = None
        if self._adopted:
            self._on_error(exc)

    @_guarded
    def _on_done(self, outcome: SmoothingOutcome) -> None:
        self._inflight, self._adopted = None, False
        pending, self._pending = self._pending, None
        current = self.session is not None and outcome.clean is self.session.clean
        if current and pending is not None and pending != outcome.request:
            newer = self.session.cached(pending)
            if newer is not None:  # the controls moved on to a value computed already
                outcome, pending = newer, None
        if current:
            self.show_outcome(outcome, render=False)
        if pending is not None and pending != outcome.request:
            self._submit(pending)  # computes while the views below render
        if current:
            self._render(self._changed_views)
            self._after_render()
        self.release_repaints()  # one repaint: the step's controls, charts and views
        if current and self._inflight is None:
            self._compute_ahead()

    def _show_now(self, outcome: SmoothingOutcome) -> None:
        """Show an outcome computed before (no job), then compute the next one ahead."""
        self.show_outcome(outcome, render=False)
        self._render(self._changed_views)
        self._after_render()
        self._compute_ahead()

    def _on_error(self, exc: Exception) -> None:
        self._inflight, self._adopted = None, False
        self.release_repaints()
        message = str(exc) or type(exc).__name__
        if not isinstance(exc, MeshError):
            message = f"{type(exc).__name__}: {message}"
        self._report(message, getattr(exc, "__traceback_text__", ""))
        self._update_rules()
        self._update_transfer()
        if self._pending is not None:
            self._submit(self._pending)

    def _report(self, message: str, details: str = "") -> None:
        self.last_error = message
        self.last_traceback = details
        window = self.window()
        if hasattr(window, "show_error"):
            window.show_error("Smoothing failed", message)

    # ------------------------------------------------------------------ showing
    def show_outcome(self, outcome: SmoothingOutcome, render: bool = True) -> None:
        """Write ``outcome`` into the shown datasets in place; render each changed view once."""
        self.outcome = outcome
        changed = [self.dual_view, self.primal_view]
        if outcome.noisy is not self._shown_noisy:
            noisy = outcome.noisy_errors
            scene.update_smoothing_polydata(
                self.input_view.datasets["surface"], outcome.noisy.points, noisy.d_v, noisy.d_n
            )
            self._shown_noisy = outcome.noisy
            self.input_view.title.setText(input_title(outcome.request))
            changed.insert(0, self.input_view)
        method = outcome.request.method
        for view, titles in ((self.dual_view, DUAL_TITLES), (self.primal_view, PRIMAL_TITLES)):
            if view.title.text() != titles[method]:  # a label repaint flushes the window
                view.title.setText(titles[method])
        # coloured by d_v, the views are drawn while the faces' pass (d_n, the readout's
        # angles and volumes) runs on the other core; d_n is written when it is shown
        for view, first in ((self.dual_view, outcome.dual_vertex),
                            (self.primal_view, outcome.primal_vertex)):  # fmt: skip
            scene.update_smoothing_polydata(view.datasets["surface"], first.points, first.d_v)
        self._show_face_errors()
        self._apply_colours()
        self._changed_views = changed
        if render:
            self._render(changed)
            self._after_render()

    def _after_render(self) -> None:
        """What can wait until the views show the result: the rules' text (its layout
        request would run beside the job), the charts and the gap chart's k marker."""
        outcome = self.outcome
        if outcome is None:
            return
        self._update_readout()  # (waits for the faces' pass, done during the renders)
        self._update_rules()
        self._update_transfer()  # after the renders: one window flush for both charts
        scene.set_gap_marker(self.gap_canvas.figure, outcome.request.k)
        self.gap_canvas.update_animated()
        self.document.set_result("smoothing", outcome)
        self._schedule_gap()

    def _render(self, views: list[MeshView]) -> None:
        for view in views:
            view.render()

    def _show_face_errors(self) -> None:
        """Write d_n into the compared views' datasets when they are coloured by it (it
        waits for the faces' pass of the outcome shown)."""
        outcome = self.outcome
        if outcome is None or self.error_mode != "normal":
            return
        for view, errors in ((self.dual_view, outcome.dual_errors),
                             (self.primal_view, outcome.primal_errors)):  # fmt: skip
            view.datasets["surface"].cell_data["d_n"][:] = errors.d_n

    def _apply_colours(self) -> None:
        outcome = self.outcome
        if outcome is not None and not self.hold_range.isChecked():
            self.clim = scene.shared_range(
                outcome.colour_errors(self.error_mode), self.error_mode, self.percentile
            )
        scene.colour_by_error(self._mappers(), self.lut, self.error_mode, self.clim)
        self._update_scalar_bar()

    @_guarded
    def _colour_changed(self, *_args) -> None:
        self._show_face_errors()  # (left out while the views were coloured by d_v)
        self._apply_colours()
        self._render([self.dual_view, self.primal_view])

    @_guarded
    def _edges_changed(self, checked: bool) -> None:
        for view in self.views:
            actor = view.actors.get("surface")
            if actor is not None:
                actor.prop.show_edges = bool(checked)
        self._render(self.views)

    # ------------------------------------------------------------------ readouts
    def _update_readout(self) -> None:
        if self.outcome is None:
            self.readout.setText("")
            return
        text, self.diverged = readout_html(self.outcome)
        self.readout.setText(text)

    def _update_rules(self) -> None:
        """k_PB, g and the paper's rules for the current λ, μ; the warning when broken."""
        lam, mu = self.lam.value(), self.mu.value()
        key = (lam, mu, self.method.currentData())
        if key == self._rules_key:
            return
        self._rules_key = key
        rules, warning = rules_html(lam, mu, self.method.currentData())
        self.rules.setText(rules)
        if warning is None:
            self.warning.hide()
        else:
            self.warning.setText(warning)
            self.warning.show()

    def _update_transfer(self) -> None:
        request = self.request()
        key = (request.lam, request.dual_mu, request.k)
        if key == self._transfer_key:
            return
        self._transfer_key = key
        scene.update_transfer(self.transfer_canvas.figure, request.lam, request.dual_mu, request.k)
        self.transfer_canvas.update_animated()

    def result_mesh(self):
        """The dual-smoothed mesh (eq. 8) with its errors (File → Save result)."""
        outcome = self.outcome
        if outcome is None:
            return None
        from .base import ResultMesh

        request = outcome.request
        return ResultMesh(
            f"dual-smoothed-k{request.k}",
            np.asarray(outcome.dual_points),
            np.asarray(outcome.clean.faces),
            point_data={"d_v": outcome.dual_errors.d_v, "d_v_primal": outcome.primal_errors.d_v},
            face_data={"d_n": outcome.dual_errors.d_n, "d_n_primal": outcome.primal_errors.d_n},
        )

    STATE_SCHEMA = Table(
        {
            "noise": Choice(perturbation.NOISE_KINDS),
            "sigma": Float(0.0, SIGMA_MAX),
            "seed": Int(0, 2**31 - 1),
            "method": Choice(tuple(METHOD_LABELS)),
            "weights": Choice(operators.WEIGHTS),
            "fix_boundary": Bool(),
            "lambda": Float(1.0 / LAMBDA_STEPS, 1.0),
            "mu": Float(-1.0, 0.0),
            "k": Int(0, K_MAX),
            "colour": Choice(("vertex", "normal")),
        },
        what="a table of the Smoothing tab's parameters",
    )

    def get_state(self) -> dict:
        r = self.request()
        return {"noise": r.noise, "sigma": r.sigma, "seed": r.seed, "method": r.method,
                "weights": r.weights, "fix_boundary": bool(self.fix_boundary.isChecked()),
                "lambda": r.lam, "mu": r.mu, "k": r.k, "colour": self.error_mode}  # fmt: skip

    @_guarded
    def set_state(self, state: dict) -> None:
        if not state:
            return
        widgets = (self.noise, self.method, self.weights, self.colour, self.seed,
                   self.fix_boundary, self.sigma)  # fmt: skip
        for widget in widgets:
            widget.blockSignals(True)
        try:
            for combo, key in ((self.noise, "noise"), (self.method, "method"),
                               (self.weights, "weights"), (self.colour, "colour")):  # fmt: skip
                index = combo.findData(state.get(key))
                if index >= 0:
                    combo.setCurrentIndex(index)
            self.seed.setValue(int(state.get("seed", self.seed.value())))
            self.fix_boundary.setChecked(bool(state.get("fix_boundary", False)))
            self.sigma.set_value(float(state.get("sigma", self.sigma.value())), emit=False)
        finally:
            for widget in widgets:
                widget.blockSignals(False)
        self._apply_colours()
        self.set_parameters(
            float(state.get("lambda", self.lam.value())),
            float(state.get("mu", self.mu.value())),
            int(state.get("k", self.k.value())),
        )

    def close_views(self) -> None:
        for timer in (self._supersede_timer, self._gap_timer):
            timer.stop()
        super().close_views()
