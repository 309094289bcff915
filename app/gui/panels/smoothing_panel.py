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

Responsiveness: smoothing runs in the task runner on :class:`core.smoothing.SmoothingRun`
objects (checkpointed iterates), so moving k costs |Δk| iterations, never k; a new request
waits for the one in flight (the newest value wins, intermediate values are skipped) unless
that one runs longer than ``SUPERSEDE_MS``, when it is cancelled. Results are written into
the shown datasets in place and each changed view renders once; anti-aliasing is off while
a slider is held.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field

import numpy as np
from matplotlib.backends.backend_qtagg import FigureCanvasQTAgg
from matplotlib.figure import Figure
from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QFrame,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSizePolicy,
    QSlider,
    QSpinBox,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from app.gui.panels.base import Panel
from app.gui.panels.base import guarded as _guarded
from app.gui.views import MeshView
from app.scene import smoothing as scene
from app.scene.figure_layout import SURFACE
from app.scene.palette import ERROR_CMAP
from core import operators, perturbation, transfer
from core.errors import MeshError
from core.mesh import TriMesh
from core.smoothing import (
    PAPER_ITERATIONS,
    PAPER_LAMBDA,
    PAPER_MU,
    TAUBIN_LAMBDA,
    TAUBIN_MU,
    SmoothingRun,
)
from core.transfer import DIVERGENCE_RATIO, diverged

TASK_KEY = "smoothing"
GAP_KEY = "smoothing gap"
SPARSITY_KEY = "smoothing sparsity"
K_MAX = 100
"""Largest k of the slider, and the K of the gap chart (k = 1..K)."""
SIGMA_MAX = 2.0
DEFAULT_SIGMA = 0.3
"""Normal error σ (mean edge lengths) shown by default, as the Figs. 9–10 recipes use."""
LAMBDA_STEPS = 10000
"""λ and μ move in steps of 1e-4 (the paper gives 4 decimals)."""
SIGMA_STEPS = 100
CHUNK = 16
"""Iterations between two progress reports (a superseded job stops there)."""
SUPERSEDE_MS = 250
"""A job in flight longer than this is cancelled by a newer request instead of awaited."""
GAP_DELAY_MS = 400
"""The gap chart is recomputed this long after the last parameter change (not mid-drag)."""
NOISE_LABELS = {"normal": "normal error (Figs. 9–10)", "iso": "isotropic"}
METHOD_LABELS = {"taubin": "dual vs Taubin λ|μ", "laplacian": "dual vs Laplacian (μ = 0)"}
PRIMAL_TITLES = {"taubin": "Taubin λ|μ: f^k(L) P", "laplacian": "Laplacian, eq. (7): f_λ^k(L) P"}
DUAL_TITLES = {
    "taubin": "Dual smoothing, eq. (8): N_VF f^k(L′) N_FV P",
    "laplacian": "Dual Laplacian (μ = 0): N_VF f_λ^k(L′) N_FV P",
}
_WARNING_STYLE = "background:#fff6d5;border:1px solid #e0b000;color:#5c4700;padding:5px;"


def one_numba_thread() -> None:
    """Run the core's numba loops on the calling (pool) thread only.

    Numba's setting is per thread. A parallel loop that also needs a second core stalls
    whenever the GUI thread or the software rasteriser holds it; one thread per job keeps
    an iteration at its single-core cost (~0.5 ms per 10⁵ faces) while the views render.
    """
    try:
        import numba
    except ImportError:  # pragma: no cover - the core then uses its numpy path
        return
    numba.set_num_threads(1)


# --------------------------------------------------------------------------- requests
@dataclass(frozen=True)
class SmoothingRequest:
    """Everything the views depend on; the controls stand for one of these."""

    noise: str
    sigma: float
    seed: int
    method: str
    """``"taubin"`` or ``"laplacian"`` (the primal method; the dual uses the same λ, μ)."""
    weights: str
    fix_boundary: bool
    lam: float
    mu: float
    k: int
    colour: str = field(default="vertex", compare=False)
    """What the job prepares the colour range for (not part of the smoothing)."""
    percentile: float | None = field(default=None, compare=False)

    @property
    def dual_mu(self) -> float:
        return 0.0 if self.method == "laplacian" else self.mu

    @property
    def primal_mu(self) -> float | None:
        return None if self.method == "laplacian" else self.mu

    @property
    def noise_key(self) -> tuple:
        return (self.noise, self.sigma, self.seed) if self.sigma > 0 else ("none",)

    @property
    def run_key(self) -> tuple:
        return (*self.noise_key, self.method, self.weights, self.fix_boundary, self.lam,
                self.dual_mu)  # fmt: skip


@dataclass(frozen=True)
class SmoothingOutcome:
    """One computed state of the tab (made in a pool thread, shown on the GUI thread)."""

    request: SmoothingRequest
    clean: TriMesh
    noisy: TriMesh
    noisy_errors: scene.ErrorArrays
    dual_points: np.ndarray
    primal_points: np.ndarray
    dual_errors: scene.ErrorArrays
    primal_errors: scene.ErrorArrays
    seconds: float


class SmoothingSession:
    """The noisy input and the two :class:`SmoothingRun` of the current parameters.

    Used only inside task-runner jobs, one at a time (``lock``): the runs keep their
    checkpointed iterates between jobs, so a k move advances from the nearest one.
    """

    def __init__(self, clean: TriMesh) -> None:
        self.clean = clean
        self.lock = threading.Lock()
        self._noise_key: tuple | None = None
        self._noisy: TriMesh = clean
        self._noisy_errors: scene.ErrorArrays | None = None
        self._run_key: tuple | None = None
        self._runs: tuple[SmoothingRun, SmoothingRun] | None = None
        self._reference: scene.ErrorReference | None = None

    @property
    def reference(self) -> scene.ErrorReference:
        """The clean mesh's normals, volume and bbox, computed once (in a job)."""
        if self._reference is None:
            self._reference = scene.ErrorReference(self.clean)
        return self._reference

    def noisy(self, request: SmoothingRequest) -> tuple[TriMesh, scene.ErrorArrays]:
        if request.noise_key != self._noise_key or self._noisy_errors is None:
            if request.sigma > 0:
                noisy = perturbation.perturb(self.clean, request.noise, request.sigma, request.seed)
            else:
                noisy = self.clean
            self._noisy, self._noise_key = noisy, request.noise_key
            self._noisy_errors = scene.error_arrays(noisy, self.clean)
        return self._noisy, self._noisy_errors

    def runs(self, request: SmoothingRequest, noisy: TriMesh) -> tuple[SmoothingRun, SmoothingRun]:
        if request.run_key != self._run_key or self._runs is None:
            options = {"weights": request.weights, "fix_boundary": request.fix_boundary}
            dual = SmoothingRun(noisy, "dual", request.lam, request.dual_mu, **options)
            primal = SmoothingRun(noisy, request.method, request.lam, request.primal_mu, **options)
            self._runs, self._run_key = (dual, primal), request.run_key
        return self._runs

    def compute(self, request: SmoothingRequest, progress) -> SmoothingOutcome:
        one_numba_thread()
        with self.lock:
            start = time.perf_counter()
            progress(0.0)  # a superseded job stops here, before any work
            noisy, noisy_errors = self.noisy(request)
            runs = self.runs(request, noisy)
            k = int(request.k)
            for i, run in enumerate(runs):
                base = max(c for c in run.checkpoint_iterations if c <= k)
                for target in range(base + CHUNK, k, CHUNK):
                    run.state(target)
                    progress((i + target / max(k, 1)) / 2.5)
            dual_points, primal_points = (run.points(k) for run in runs)
            progress(0.85)
            reference = self.reference
            dual_errors = scene.fast_error_arrays(dual_points, reference)
            primal_errors = scene.fast_error_arrays(primal_points, reference)
            for errors in (dual_errors, primal_errors):  # the colour range, off the GUI thread
                errors.upper(request.colour, request.percentile)
            return SmoothingOutcome(request, self.clean, noisy, noisy_errors, dual_points,
                                    primal_points, dual_errors, primal_errors,
                                    time.perf_counter() - start)  # fmt: skip


# --------------------------------------------------------------------------- widgets
def _diverged(comparison) -> bool:
    return diverged(comparison.bounding_box_diagonal_ratio)


class ValueControl(QWidget):
    """A slider and a spin box for one number; ``changed(value)`` fires on either."""

    changed = Signal(float)

    def __init__(
        self,
        minimum: float,
        maximum: float,
        value: float,
        steps_per_unit: int = 1,
        decimals: int = 0,
        tooltip: str = "",
    ) -> None:
        super().__init__()
        self.scale = steps_per_unit
        self.slider = QSlider(Qt.Orientation.Horizontal)
        self.slider.setRange(round(minimum * self.scale), round(maximum * self.scale))
        self.slider.setMinimumWidth(70)
        if decimals > 0:
            self.spin: QDoubleSpinBox | QSpinBox = QDoubleSpinBox()
            self.spin.setDecimals(decimals)
            self.spin.setSingleStep(1.0 / self.scale if self.scale > 1 else 1.0)
        else:
            self.spin = QSpinBox()
        self.spin.setRange(minimum, maximum)
        self.spin.setKeyboardTracking(False)
        self.spin.setMinimumWidth(72)
        for widget in (self.slider, self.spin):
            widget.setToolTip(tooltip)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(3)
        layout.addWidget(self.slider, 1)
        layout.addWidget(self.spin)
        self.set_value(value, emit=False)
        self.slider.valueChanged.connect(self._from_slider)
        self.spin.valueChanged.connect(self._from_spin)

    def value(self) -> float:
        return float(self.spin.value())

    def set_value(self, value: float, emit: bool = True) -> None:
        for widget in (self.slider, self.spin):
            widget.blockSignals(True)
        self.spin.setValue(value)
        self.slider.setValue(round(float(self.spin.value()) * self.scale))
        for widget in (self.slider, self.spin):
            widget.blockSignals(False)
        if emit:
            self.changed.emit(self.value())

    def _from_slider(self, position: int) -> None:
        self.spin.blockSignals(True)
        self.spin.setValue(position / self.scale if self.scale > 1 else position)
        self.spin.blockSignals(False)
        self.changed.emit(self.value())

    def _from_spin(self, value: float) -> None:
        self.slider.blockSignals(True)
        self.slider.setValue(round(float(value) * self.scale))
        self.slider.blockSignals(False)
        self.changed.emit(self.value())


class ChartCanvas(FigureCanvasQTAgg):
    """A matplotlib canvas that redraws only what moves.

    The layout is solved once per size (constrained layout), not on every draw. Artists
    passed as ``animated`` are left out of full draws and drawn over a saved background by
    :meth:`update_animated` (blitting): a slider move redraws two lines and a text, not the
    axes, ticks and legend.
    """

    def __init__(self, figure: Figure, animated: list | None = None) -> None:
        super().__init__(figure)
        self._relayout = True
        self._background = None
        self.animated = list(animated or [])
        for artist in self.animated:
            artist.set_animated(True)
        self.setMinimumSize(200, 170)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.mpl_connect("draw_event", self._on_draw)

    def resizeEvent(self, event) -> None:
        self._relayout = True
        self._background = None
        super().resizeEvent(event)

    def draw(self) -> None:
        if self._relayout:
            self.figure.set_layout_engine("constrained")
            super().draw()
            self.figure.set_layout_engine("none")
            self._relayout = False
        super().draw()

    def _on_draw(self, _event) -> None:
        self._background = self.copy_from_bbox(self.figure.bbox)
        self._draw_animated()

    def _draw_animated(self) -> None:
        for artist in self.animated:
            self.figure.draw_artist(artist)

    def blit(self, bbox=None) -> None:
        """Like matplotlib's, but schedule the repaint instead of painting now: under Xvfb
        every synchronous repaint flushes the window (~20 ms); scheduled ones merge into
        one flush after the views have rendered."""
        if bbox is None:
            bbox = self.figure.bbox
        left, bottom, width, height = (int(v / self.device_pixel_ratio) for v in bbox.bounds)
        self.update(left, self.rect().height() - (bottom + height), width, height)

    def update_animated(self) -> None:
        """Redraw the animated artists over the background (a full draw if there is none)."""
        if self._background is None or self._relayout:
            self.draw_idle()
            return
        self.restore_region(self._background)
        self._draw_animated()
        self.blit(self.figure.bbox)


# --------------------------------------------------------------------------- panel
class SmoothingPanel(Panel):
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
        self._multi_samples: dict[int, int] = {}
        self._bar_title: str | None = None
        self._changed_views: list[MeshView] = []
        self._rules_key: tuple | None = None
        self._transfer_key: tuple | None = None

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

    # ------------------------------------------------------------------ building
    def _build_controls(self) -> None:
        self.noise = QComboBox()
        for name in perturbation.NOISE_KINDS:
            self.noise.addItem(NOISE_LABELS.get(name, name), name)
        self.noise.setToolTip(
            "Seeded Gaussian noise added to the loaded (clean) mesh: along the vertex normals "
            "(the 'normal error' of Figs. 9–10) or on x, y, z"
        )
        self.sigma = ValueControl(
            0.0, SIGMA_MAX, DEFAULT_SIGMA, SIGMA_STEPS, 2,
            "σ of the noise in mean edge lengths (0: smooth the loaded mesh itself, Fig. 7)",
        )  # fmt: skip
        self.seed = QSpinBox()
        self.seed.setRange(0, 2**31 - 1)
        self.seed.setKeyboardTracking(False)
        self.seed.setToolTip("Seed of the noise generator (the same seed gives the same noise)")
        self.method = QComboBox()
        for name in METHOD_LABELS:
            self.method.addItem(METHOD_LABELS[name], name)
        self.method.setToolTip(
            "λ|μ: eq. (8) with f_λ f_μ on L′ against Taubin's f_λ f_μ on L (same λ, μ, k)\n"
            "Laplacian: μ = 0, the plain dual Laplacian against eq. (7)"
        )
        self.weights = QComboBox()
        for name in operators.WEIGHTS:
            self.weights.addItem(name, name)
        self.weights.setToolTip(
            "uniform: eq. (7)'s constant weights; inverse-distance: 1/‖p_i − p_j‖ in N_VV and "
            "1/‖b_i − b_j‖ in N_FF, from the noisy input (PAPER-NOTES convention 8)"
        )
        self.fix_boundary = QCheckBox("Fix boundary")
        self.fix_boundary.setToolTip("Keep the boundary vertices at their input positions")
        self.colour = QComboBox()
        self.colour.addItem("d_v (Fig. 7e)", "vertex")
        self.colour.addItem("d_n (Fig. 7f)", "normal")
        self.colour.setToolTip(
            "d_v = ‖p_i − p̃_i‖ per vertex, d_n = ‖n_f − ñ_f‖ per face, against the clean mesh;"
            " one colour range for both compared views"
        )
        self.clip_range = QCheckBox("Clip at p99")
        self.clip_range.setChecked(True)
        self.clip_range.setToolTip(
            "End the shared colour range at the 99th percentile of both views' errors "
            "(larger ones in pink); off: at the largest error"
        )
        self.hold_range = QCheckBox("Hold range")
        self.hold_range.setToolTip(
            "Keep the current colour range while parameters change (compare across λ, μ, k)"
        )
        self.show_edges = QCheckBox("Edges")
        self.lam = ValueControl(
            1.0 / LAMBDA_STEPS, 1.0, PAPER_LAMBDA, LAMBDA_STEPS, 4,
            "λ > 0, the shrinking step f_λ(L) = I − λL",
        )  # fmt: skip
        self.mu = ValueControl(
            -1.0, 0.0, PAPER_MU, LAMBDA_STEPS, 4,
            "μ ≤ 0, the inflating step f_μ(L) = I − μL (Taubin: −μ > λ)",
        )  # fmt: skip
        self.k = ValueControl(0, K_MAX, PAPER_ITERATIONS, 1, 0, "k, the number of iterations")
        self.paper_button = QPushButton("Paper values")
        self.paper_button.setToolTip("λ = 0.6, μ = −0.5640, k = 10 (Figs. 7, 10)")
        self.taubin_button = QPushButton("Taubin preset")
        self.taubin_button.setToolTip(
            "λ = 0.6307, μ = −0.6732: −μ > λ > 0 and k_PB = 1/λ + 1/μ ≈ 0.1 (Taubin [17])"
        )

    def _build_charts(self) -> None:
        transfer = scene.transfer_figure(Figure(dpi=100), readout=False)  # k_PB, g: below
        gap = scene.gap_figure(Figure(dpi=100))
        self.transfer_canvas = ChartCanvas(
            transfer, scene.artists_by_gid(transfer, scene.TRANSFER_ANIMATED)
        )
        self.gap_canvas = ChartCanvas(gap, scene.artists_by_gid(gap, scene.GAP_ANIMATED))
        self.sparsity_canvas = ChartCanvas(Figure(dpi=100))
        scene.update_gap(self.gap_canvas.figure, None, "measuring…")

    def _build_layout(self) -> None:
        row1 = QHBoxLayout()
        row2 = QHBoxLayout()

        def add(row, label, widget, stretch=0):
            caption = QLabel(label)
            caption.setBuddy(widget)
            row.addWidget(caption)
            row.addWidget(widget, stretch)
            row.addSpacing(8)

        add(row1, "Noise", self.noise)
        add(row1, "σ", self.sigma, 1)
        add(row1, "Seed", self.seed)
        add(row1, "Method", self.method)
        add(row1, "Weights", self.weights)
        row1.addWidget(self.fix_boundary)
        row1.addSpacing(8)
        row1.addWidget(self.paper_button)
        row1.addWidget(self.taubin_button)
        row1.addStretch(1)
        add(row2, "λ", self.lam, 2)
        add(row2, "μ", self.mu, 2)
        add(row2, "k", self.k, 2)
        add(row2, "Colour", self.colour)
        row2.addWidget(self.clip_range)
        row2.addWidget(self.hold_range)
        row2.addWidget(self.show_edges)

        self.warning = QLabel()
        self.warning.setObjectName("smoothingWarning")
        self.warning.setWordWrap(True)
        self.warning.setTextFormat(Qt.TextFormat.RichText)
        self.warning.setStyleSheet(_WARNING_STYLE)
        self.warning.hide()

        views = QWidget()
        views_layout = QHBoxLayout(views)
        views_layout.setContentsMargins(0, 0, 0, 0)
        for view in self.views:
            views_layout.addWidget(view, 1)

        self.readout = QLabel("")
        self.readout.setObjectName("smoothingReadout")
        self.readout.setTextFormat(Qt.TextFormat.RichText)
        self.readout.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.readout.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.readout.setWordWrap(True)
        self.readout.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.rules = QLabel("")
        self.rules.setObjectName("smoothingRules")
        self.rules.setTextFormat(Qt.TextFormat.RichText)
        self.rules.setWordWrap(True)
        self.rules.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.rules.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        frame = QFrame()
        frame.setFrameShape(QFrame.Shape.StyledPanel)
        frame.setMinimumWidth(430)
        frame_layout = QVBoxLayout(frame)
        frame_layout.setContentsMargins(6, 4, 6, 4)
        frame_layout.addWidget(self.readout)
        frame_layout.addWidget(self.rules)
        frame_layout.addStretch(1)

        bottom = QSplitter(Qt.Orientation.Horizontal)
        bottom.addWidget(frame)
        for canvas in (self.transfer_canvas, self.gap_canvas, self.sparsity_canvas):
            bottom.addWidget(canvas)
        for i, stretch in enumerate((5, 4, 4, 4)):
            bottom.setStretchFactor(i, stretch)
        bottom.setChildrenCollapsible(False)

        main = QSplitter(Qt.Orientation.Vertical)
        main.addWidget(views)
        main.addWidget(bottom)
        main.setStretchFactor(0, 2)
        main.setStretchFactor(1, 1)
        main.setChildrenCollapsible(False)
        main.setSizes([560, 270])
        self.splitter = main

        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addLayout(row1)
        layout.addLayout(row2)
        layout.addWidget(self.warning)
        layout.addWidget(main, 1)

    def _connect(self) -> None:
        for control in (self.sigma, self.lam, self.mu, self.k):
            control.changed.connect(self._parameters_changed)
            control.slider.sliderPressed.connect(self._drag_started)
            control.slider.sliderReleased.connect(self._drag_finished)
        self.seed.valueChanged.connect(self._parameters_changed)
        for combo in (self.noise, self.method, self.weights):
            combo.currentIndexChanged.connect(self._parameters_changed)
        self.fix_boundary.toggled.connect(self._parameters_changed)
        self.colour.currentIndexChanged.connect(self._colour_changed)
        self.hold_range.toggled.connect(self._colour_changed)
        self.clip_range.toggled.connect(self._colour_changed)
        self.show_edges.toggled.connect(self._edges_changed)
        self.paper_button.clicked.connect(self.paper_preset)
        self.taubin_button.clicked.connect(self.taubin_preset)
        self.runner.finished.connect(self._job_finished)

    # ------------------------------------------------------------------ parameters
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
        self.update_views()  # first: the job computes while the texts and chart update
        self.mu.setEnabled(self.method.currentData() != "laplacian")
        self._update_rules()
        if self._inflight is None:  # no job (hidden tab, no mesh): draw the chart now
            self._update_transfer()

    def _drag_started(self) -> None:
        self._dragging += 1
        if self._dragging == 1:
            for view in self.views:
                window = view.plotter.render_window
                self._multi_samples.setdefault(id(view), window.GetMultiSamples())
                window.SetMultiSamples(0)

    @_guarded
    def _drag_finished(self) -> None:
        self._dragging = max(0, self._dragging - 1)
        if self._dragging:
            return
        for view in self.views:
            view.plotter.render_window.SetMultiSamples(self._multi_samples.get(id(view), 0))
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
        for key in (TASK_KEY, GAP_KEY):
            self.runner.cancel(key)
        self._inflight = self._pending = None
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
        self.input_view.plotter.reset_camera(render=False)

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
        if self._inflight is not None and self.runner.busy(TASK_KEY):
            self._pending = request
            return
        self._submit(request)

    def _submit(self, request: SmoothingRequest) -> None:
        session = self.session
        self._inflight, self._pending = request, None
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
        if key == TASK_KEY and not self.runner.busy(TASK_KEY):
            QTimer.singleShot(0, self._after_finish)

    def _after_finish(self) -> None:
        if self._inflight is not None and not self.runner.busy(TASK_KEY):
            self._inflight = None
            if self._pending is not None:
                self._submit(self._pending)

    @_guarded
    def _on_done(self, outcome: SmoothingOutcome) -> None:
        self._inflight = None
        pending, self._pending = self._pending, None
        current = self.session is not None and outcome.clean is self.session.clean
        if current:
            self.show_outcome(outcome, render=False)
        if pending is not None and pending != outcome.request:
            self._submit(pending)  # computes while the views below render
        if current:
            self._render(self._changed_views)
            self._after_render()

    def _on_error(self, exc: Exception) -> None:
        self._inflight = None
        message = str(exc) or type(exc).__name__
        if not isinstance(exc, MeshError):
            message = f"{type(exc).__name__}: {message}"
        self._report(message, getattr(exc, "__traceback_text__", ""))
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
            scene.update_smoothing_polydata(
                self.input_view.datasets["surface"], outcome.noisy.points, outcome.noisy_errors
            )
            self._shown_noisy = outcome.noisy
            self.input_view.title.setText(self._input_title(outcome.request))
            changed.insert(0, self.input_view)
        method = outcome.request.method
        for view, titles in ((self.dual_view, DUAL_TITLES), (self.primal_view, PRIMAL_TITLES)):
            if view.title.text() != titles[method]:  # a label repaint flushes the window
                view.title.setText(titles[method])
        scene.update_smoothing_polydata(
            self.dual_view.datasets["surface"], outcome.dual_points, outcome.dual_errors
        )
        scene.update_smoothing_polydata(
            self.primal_view.datasets["surface"], outcome.primal_points, outcome.primal_errors
        )
        self._apply_colours()
        self._update_readout()
        self._changed_views = changed
        if render:
            self._render(changed)
            self._after_render()

    def _after_render(self) -> None:
        """What can wait until the views show the result: the gap chart's k marker."""
        outcome = self.outcome
        if outcome is None:
            return
        self._update_transfer()  # after the renders: one window flush for both charts
        scene.set_gap_marker(self.gap_canvas.figure, outcome.request.k)
        self.gap_canvas.update_animated()
        self.document.set_result("smoothing", outcome)
        self._schedule_gap()

    def _render(self, views: list[MeshView]) -> None:
        for view in views:
            view.render()

    def _apply_colours(self) -> None:
        outcome = self.outcome
        if outcome is not None and not self.hold_range.isChecked():
            self.clim = scene.shared_range(
                [outcome.dual_errors, outcome.primal_errors], self.error_mode, self.percentile
            )
        scene.colour_by_error(self._mappers(), self.lut, self.error_mode, self.clim)
        self._update_scalar_bar()

    @_guarded
    def _colour_changed(self, *_args) -> None:
        self._apply_colours()
        self._render([self.dual_view, self.primal_view])

    @_guarded
    def _edges_changed(self, checked: bool) -> None:
        for view in self.views:
            actor = view.actors.get("surface")
            if actor is not None:
                actor.prop.show_edges = bool(checked)
        self._render(self.views)

    @staticmethod
    def _input_title(request: SmoothingRequest) -> str:
        if request.sigma <= 0:
            return "Input: the loaded mesh (no noise, Fig. 7)"
        kind = "normal error" if request.noise == "normal" else "isotropic noise"
        return f"Noisy input: {kind}, σ = {request.sigma:g} ℓ̄, seed {request.seed}"

    # ------------------------------------------------------------------ readouts
    def _update_readout(self) -> None:
        outcome = self.outcome
        if outcome is None:
            self.readout.setText("")
            return
        request = outcome.request
        primal_name = "Taubin λ|μ" if request.method == "taubin" else "Laplacian (7)"
        rows = (
            ("input" if request.sigma <= 0 else "noisy input", outcome.noisy_errors),
            ("dual (eq. 8)", outcome.dual_errors),
            (primal_name, outcome.primal_errors),
        )
        head = "".join(
            f"<th align='right' style='padding:0 6px'>{h}</th>"
            for h in ("RMS d<sub>v</sub>", "max d<sub>v</sub>", "mean ∠n", "vol. ratio")
        )
        body = ""
        for name, errors in rows:
            c = errors.comparison
            volume = "n/a" if c.volume_ratio is None else f"{c.volume_ratio:.6f}"
            cells = (
                f"{c.rms_vertex_error:.4e}",
                f"{c.max_vertex_error:.4e}",
                f"{c.mean_normal_angle_deg:.3f}°",
                volume,
            )
            body += f"<tr><td style='white-space:nowrap'><b>{name}</b></td>" + "".join(
                f"<td align='right' style='padding:0 6px'>{v}</td>" for v in cells
            ) + "</tr>"  # fmt: skip
        reference = "the loaded mesh" if request.sigma > 0 else "the input"
        if outcome.dual_errors.comparison.volume_ratio is None:
            reference += " (open mesh: no volume)"
        self.diverged = [name for name, errors in rows[1:] if _diverged(errors.comparison)]
        alarm = ""
        if self.diverged:
            alarm = (
                f"<div style='color:#b42318'><b>Diverged</b>: {' and '.join(self.diverged)} "
                f"grew over {DIVERGENCE_RATIO:g}× the input's size — f<sup>k</sup> amplifies "
                "the frequencies t where |f(t)| &gt; 1 (see the transfer plot); these numbers "
                "and colours describe a blow-up, not a smoothing.</div>"
            )
        self.readout.setText(
            f"{alarm}"
            f"<table cellspacing='0' cellpadding='1'><tr><th></th>{head}</tr>{body}</table>"
            f"<div style='color:#555'>errors against {reference}; k = {request.k}, "
            f"{request.weights} weights{', boundary fixed' if request.fix_boundary else ''}; "
            f"computed in {outcome.seconds * 1000:.0f} ms</div>"
        )

    def _update_rules(self) -> None:
        """k_PB, g and the paper's rules for the current λ, μ; the warning when broken."""
        lam, mu = self.lam.value(), self.mu.value()
        key = (lam, mu, self.method.currentData())
        if key == self._rules_key:
            return
        self._rules_key = key
        if self.method.currentData() == "laplacian" or mu == 0.0:
            self.rules.setText(
                f"Laplacian filter f<sub>λ</sub>(t) = 1 − λt, λ = {lam:g}: "
                "−μ &gt; λ &gt; 0 and 1/λ + 1/μ = 0.1 do not apply (μ = 0)."
            )
            self.warning.hide()
            return
        claims = transfer.parameter_claims(lam, mu)
        order, passband = claims.claim("taubin_order"), claims.claim("passband_rule")
        mark = {True: "<span style='color:#1a7f37'>✓</span>",
                False: "<span style='color:#b42318'>✗</span>"}  # fmt: skip
        self.rules.setText(
            f"k<sub>PB</sub> = 1/λ + 1/μ = <b>{claims.k_pb:+.4f}</b> {mark[passband.holds]} "
            f"(rule: 0.1) &nbsp; −μ − λ = {-mu - lam:+.4f} {mark[order.holds]} (rule: &gt; 0)"
            f"<br>g(λ, μ) = (λ − μ)²/(−4λμ) = <b>{claims.g:.6g}</b> at t̄ = {claims.t_bar:+.4f}: "
            "the maximum of f<sub>λ,μ</sub> (footnote 3 says minimum), and g ≥ 1 for every "
            "λ &gt; 0 &gt; μ, so Sec. 5's bound never shrinks"
        )
        broken = [c for c in (order, passband) if c.fails]
        if not broken:
            self.warning.hide()
            return
        paper = (lam, mu) == (PAPER_LAMBDA, PAPER_MU)
        which = " and ".join(c.statement.split(" (")[0] for c in broken)
        self.warning.setText(
            f"<b>λ = {lam:g}, μ = {mu:g}{' (the paper’s values)' if paper else ''} break the "
            f"paper’s own rule{'s' if len(broken) > 1 else ''} {which}</b>: "
            f"k<sub>PB</sub> = {claims.k_pb:+.4f}, −μ − λ = {-mu - lam:+.4f}. "
            "“Taubin preset” sets λ = 0.6307, μ = −0.6732 (k<sub>PB</sub> ≈ 0.1)."
        )
        self.warning.show()

    def _update_transfer(self) -> None:
        request = self.request()
        key = (request.lam, request.dual_mu, request.k)
        if key == self._transfer_key:
            return
        self._transfer_key = key
        scene.update_transfer(self.transfer_canvas.figure, request.lam, request.dual_mu, request.k)
        self.transfer_canvas.update_animated()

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
            one_numba_thread()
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

    def result_mesh(self):
        """The dual-smoothed mesh (eq. 8) with its errors (File → Save result)."""
        outcome = self.outcome
        if outcome is None:
            return None
        from app.gui.panels.base import ResultMesh

        request = outcome.request
        return ResultMesh(
            f"dual-smoothed-k{request.k}",
            np.asarray(outcome.dual_points),
            np.asarray(outcome.clean.faces),
            point_data={"d_v": outcome.dual_errors.d_v, "d_v_primal": outcome.primal_errors.d_v},
            face_data={"d_n": outcome.dual_errors.d_n, "d_n_primal": outcome.primal_errors.d_n},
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
