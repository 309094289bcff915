"""How the Smoothing tab is built: its controls, charts and layout (no behaviour).

:class:`SmoothingControls` is a mixin of :class:`app.gui.panels.smoothing_panel.SmoothingPanel`:
it makes the noise, method, weight and λ, μ, k controls, the transfer, gap and sparsity
(Fig. 9h) chart canvases, and lays them out with the three views; the panel connects and
drives them.
"""

from __future__ import annotations

from matplotlib.figure import Figure
from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QFrame,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSizePolicy,
    QSpinBox,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from ....core import operators
from ....core.smoothing import perturbation
from ....core.smoothing.methods import PAPER_ITERATIONS, PAPER_LAMBDA, PAPER_MU
from ...scene import smoothing as scene
from .controls import ChartCanvas, ValueControl
from .player import Player

K_MAX = 100
"""Largest k of the slider, and the K of the gap chart (k = 1..K)."""
SIGMA_MAX = 2.0
DEFAULT_SIGMA = 0.3
"""Normal error σ (mean edge lengths) shown by default, as the Figs. 9–10 recipes use."""
LAMBDA_STEPS = 10000
"""λ and μ move in steps of 1e-4 (the paper gives 4 decimals)."""
SIGMA_STEPS = 100
NOISE_LABELS = {"normal": "normal error (Figs. 9–10)", "iso": "isotropic"}
METHOD_LABELS = {"taubin": "dual vs Taubin λ|μ", "laplacian": "dual vs Laplacian (μ = 0)"}
_WARNING_STYLE = "background:#fff6d5;border:1px solid #e0b000;color:#5c4700;padding:5px;"


class SmoothingControls:
    """The widgets of the Smoothing tab (a mixin of its panel: ``self`` is the panel)."""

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
        self.k_player = Player(self.k.slider, "k = 0, 1, 2, …")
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
        row2.addWidget(self.k_player)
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
