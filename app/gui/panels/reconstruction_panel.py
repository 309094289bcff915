"""The "Reconstruction" tab (Sec. 4.2, Fig. 4c): rebuild M from its dual M' alone.

Left view: the reconstructed mesh coloured by ‖p_reconstructed − p_input‖ per vertex (log10
by default: errors span round-off to overflow), with the seed edge (v, w) of eq. (4).
Right view: the propagation of eq. (3) replayed face by face in BFS order. Below: the
verdict in words, the instability readout (max BFS depth and error), and — when the kernel
of N_FV is not 0 — one slider per kernel direction that moves the mesh along the family
P + t·basis[:, j] of eq. (6) while the dual residual max‖N_FV P − B‖ stays at round-off.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QGridLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from ....core.dual import DualMesh
from ....core.reconstruction.methods import METHODS, Reconstruction, reconstruct
from ...scene import reconstruction_readouts as readouts
from ...scene.palette import ERROR_CMAP
from ...scene.reconstruction import (
    DISPLAY_CAP,
    bounding_box_diagonal,
    display_points,
    dual_residual,
    propagation_polydata,
    reconstruction_polydata,
    seed_polydata,
    set_propagation_step,
    vertex_errors,
)
from ...scene.reconstruction_session import (
    DEPTH_BAR,
    KERNEL_STEPS,
    KernelFamily,
    error_bar,
    kernel_family,
    plot_columns,
    replay_note,
    result_title,
    step_note,
    step_texts,
    surface_polydata,
)
from ...scene.replay import NEWEST_COLOUR, OTHER_SEEDS_COLOUR, SEED_COLOUR, VISITED_COLOUR
from ...scene.replay import PROPAGATION_MODES as COLOUR_MODES
from ...scene.smoothing import NAN_COLOUR  # (undetermined vertices: no seed reached them)
from ...schema import Choice, Table
from .base import Panel, ResultMesh
from .base import guarded as _guarded
from .player import Player

METHOD_LABELS = {
    "paper": "paper (eqs. 3–4, one seed)",
    "stable": "stable (every odd–odd seed)",
    "least-squares": "least squares (eq. 6)",
    "auto": "auto",
}
AXES = ("x", "y", "z")
MAX_KERNEL_SLIDERS = 8
NONFINITE_COLOUR = "#ff00ff"
"""Vertices whose reconstruction overflowed (drawn above the colour range)."""
TASK_KEY = "reconstruction"


class ReconstructionPanel(Panel):
    """Method, run, error view, propagation replay, kernel family and the verdict."""

    title = "Reconstruction"

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.result: Reconstruction | None = None
        self.result_dual: DualMesh | None = None
        self.reference: np.ndarray | None = None
        self.diagonal = 1.0
        self.family: KernelFamily | None = None  # same dual (eq. 6); the sliders' member
        self.residual = float("nan")
        self._reset_camera = True
        self._bar_titles: dict[str, str] = {}
        self.last_error: str | None = None
        self.last_traceback = ""
        self.errors = np.zeros(0)
        self.n_pulled_in = 0

        self.result_view = self.add_view("Reconstruction from the dual: error per vertex")
        self.step_view = self.add_view("Propagation of eq. (3) in BFS order")
        controls = self._build_controls()
        views = QHBoxLayout()
        views.addWidget(self.result_view, 1)
        views.addWidget(self.step_view, 1)
        layout = QVBoxLayout(self)
        layout.addLayout(controls)
        layout.addLayout(views, 1)
        layout.addWidget(self._build_bottom())
        self._connect()

    def _build_controls(self) -> QHBoxLayout:
        """Method, Reconstruct and the display toggles (the row above the views)."""
        self.method = QComboBox()
        for name in METHODS:
            self.method.addItem(METHOD_LABELS.get(name, name), name)
        self.method.setCurrentIndex(METHODS.index("auto"))
        self.method.setToolTip(
            "paper: eq. (4) at one seed edge, eq. (3) over the faces in BFS order (Sec. 4.2)\n"
            "stable: eq. (4) at every odd–odd edge, short BFS, exact polish\n"
            "least squares: N_FV P = B (eq. 6), no seed needed\n"
            "auto: stable if every component has a seed, else least squares"
        )
        self.run_button = QPushButton("Reconstruct")
        self.log_scale = QCheckBox("log10 error")
        self.log_scale.setChecked(True)
        self.show_edges = QCheckBox("Edges")
        self.show_seed = QCheckBox("Seed edge")
        self.show_seed.setChecked(True)
        self.show_all_seeds = QCheckBox("All seed edges")
        self.show_all_seeds.setToolTip("stable starts eq. (3) from every odd–odd edge at once")
        self.colour_by = QComboBox()
        self.colour_by.addItems(COLOUR_MODES)
        controls = QHBoxLayout()
        controls.addWidget(QLabel("Method"))
        controls.addWidget(self.method)
        controls.addWidget(self.run_button)
        controls.addSpacing(16)
        for box in (self.log_scale, self.show_edges, self.show_seed, self.show_all_seeds):
            controls.addWidget(box)
        controls.addStretch(1)
        controls.addWidget(QLabel("Propagation colour"))
        controls.addWidget(self.colour_by)
        return controls

    def _build_bottom(self) -> QWidget:
        """The step slider of the replay, the kernel family's box and the readouts."""
        self.step_slider = QSlider(Qt.Orientation.Horizontal)
        self.step_slider.setRange(0, 0)
        self.step_label = QLabel("step 0 / 0")
        self.step_label.setMinimumWidth(260)
        self.step_note = QLabel("")
        self.step_note.setObjectName("stepNote")
        self.step_player = Player(self.step_slider, "the propagation of eq. (3)")
        steps = QHBoxLayout()
        steps.addWidget(QLabel("Step"))
        steps.addWidget(self.step_player)
        steps.addWidget(self.step_slider, 1)
        steps.addWidget(self.step_label)

        bottom = QWidget()
        bottom_layout = QVBoxLayout(bottom)
        bottom_layout.setContentsMargins(0, 0, 0, 0)
        bottom_layout.addLayout(steps)
        bottom_layout.addWidget(self.step_note)
        bottom_layout.addWidget(self._build_kernel_box())
        # ---- readouts
        self.verdict = QLabel("no result")
        self.verdict.setObjectName("verdictReadout")
        self.verdict.setWordWrap(True)
        self.verdict.setTextFormat(Qt.TextFormat.RichText)
        self.stats = QLabel("")
        self.stats.setObjectName("instabilityReadout")
        self.stats.setWordWrap(True)
        bottom_layout.addWidget(self.verdict)
        bottom_layout.addWidget(self.stats)
        return bottom

    def _build_kernel_box(self) -> QGroupBox:
        """The kernel family: one slider per direction of ker N_FV (shown when d > 0)."""
        self.kernel_box = QGroupBox("Kernel of N_FV: different meshes, the same dual")
        self.axis = QComboBox()
        self.axis.addItems(AXES)
        self.reset_kernel = QPushButton("Reset")
        self.snap_kernel = QPushButton("Move to the input mesh")
        self.snap_kernel.setToolTip(
            "Set t to the projection of P_input − P onto the kernel: the input mesh is one "
            "member of the family"
        )
        self.kernel_grid = QGridLayout()
        self.kernel_sliders: list[QSlider] = []
        self.kernel_labels: list[QLabel] = []
        self.residual_label = QLabel("")
        self.residual_label.setObjectName("residualReadout")
        self.residual_label.setWordWrap(True)
        kernel_top = QHBoxLayout()
        kernel_top.addWidget(QLabel("Move coordinate"))
        kernel_top.addWidget(self.axis)
        kernel_top.addWidget(self.reset_kernel)
        kernel_top.addWidget(self.snap_kernel)
        kernel_top.addStretch(1)
        kernel_layout = QVBoxLayout(self.kernel_box)
        kernel_layout.addLayout(kernel_top)
        kernel_layout.addLayout(self.kernel_grid)
        kernel_layout.addWidget(self.residual_label)
        self.kernel_box.hide()
        return self.kernel_box

    def _connect(self) -> None:
        self.run_button.clicked.connect(self.run)
        self.method.currentIndexChanged.connect(lambda _: self.run())
        self.log_scale.toggled.connect(lambda _: self.refresh_geometry())
        self.show_edges.toggled.connect(lambda _: self.refresh_visibility())
        self.show_seed.toggled.connect(lambda _: self.refresh_visibility())
        self.show_all_seeds.toggled.connect(lambda _: self.refresh_visibility())
        self.colour_by.currentIndexChanged.connect(lambda _: self.refresh_propagation(True))
        self.step_slider.valueChanged.connect(self.set_step)
        self.step_slider.sliderPressed.connect(lambda: self._step_drag(True))
        self.step_slider.sliderReleased.connect(lambda: self._step_drag(False))
        self.axis.currentIndexChanged.connect(lambda _: self._sync_kernel_sliders())
        self.reset_kernel.clicked.connect(self.reset_kernel_offsets)
        self.snap_kernel.clicked.connect(self.snap_kernel_to_input)

    # ------------------------------------------------------------------ running
    @property
    def method_name(self) -> str:
        return str(self.method.currentData())

    @_guarded
    def on_mesh_changed(self) -> None:
        self.result = None
        self.result_dual = None
        self.family = None
        self._reset_camera = True
        for view in self.views:
            view.clear()
        self._bar_titles.clear()
        self._build_kernel_sliders(0)
        self.step_slider.setRange(0, 0)
        self.verdict.setText("no result")
        self.stats.setText("")
        self.step_note.setText("")
        self.run()

    @_guarded
    def run(self) -> None:
        """Reconstruct the current dual with the chosen method, in the task runner."""
        dual = self.document.dual
        if dual is None:
            return
        method = self.method_name
        self.verdict.setText(f"Reconstructing with <b>{method}</b>…")

        def job(progress):
            return reconstruct(dual, method, progress=progress)

        self.runner.submit(
            TASK_KEY,
            job,
            lambda result: self._on_done(dual, result),
            self._on_error,
        )

    @_guarded
    def _on_done(self, dual: DualMesh, result: Reconstruction) -> None:
        if dual is not self.document.dual:
            return  # a new mesh arrived meanwhile; its own job is on the way
        self.show_result(result, dual)

    def _on_error(self, exc: Exception) -> None:
        self._report(str(exc) or type(exc).__name__)

    def _report(self, message: str, details: str = "") -> None:
        self.last_error = message
        self.last_traceback = details
        self.verdict.setText(f"<b>Reconstruction failed</b>: {message}")
        window = self.window()
        if hasattr(window, "show_error"):
            window.show_error("Reconstruction failed", message)

    # ------------------------------------------------------------------ showing a result
    @_guarded
    def show_result(self, result: Reconstruction, dual: DualMesh | None = None) -> None:
        """Show ``result`` (of the current mesh's dual) in both views and the readouts."""
        mesh = self.document.mesh
        if mesh is None:
            return
        self.result = result
        self.result_dual = dual if dual is not None else self.document.dual
        self.reference = np.asarray(mesh.points, dtype=np.float64)
        self.diagonal = max(bounding_box_diagonal(self.reference), np.finfo(float).tiny)
        self.family = kernel_family(result, self.reference, self.diagonal)
        self._build_kernel_sliders(self.family.dimension)
        order = np.asarray(result.visiting_order)
        self.step_slider.blockSignals(True)
        self.step_slider.setRange(0, int(order.shape[0]))
        self.step_slider.setValue(int(order.shape[0]))
        self.step_slider.blockSignals(False)
        self.step_slider.setEnabled(order.shape[0] > 0)
        self.step_note.setText(step_note(result, mesh.n_faces))
        self.refresh_geometry(render=False)
        self.refresh_propagation(True, render=False)
        self._update_verdict()
        if self._reset_camera:
            bounds = np.column_stack([self.reference.min(0), self.reference.max(0)]).ravel()
            self.result_view.reset_camera(bounds=tuple(bounds))
            self._reset_camera = False
        self.refresh_visibility(render=False)
        self.result_view.render()
        self.step_view.render()
        self.document.set_result("reconstruction", result)

    def current_points(self) -> np.ndarray:
        """The reconstructed P moved along the kernel by the sliders (P + basis @ T)."""
        assert self.result is not None and self.family is not None
        return self.family.member()

    @property
    def offsets(self) -> np.ndarray:
        """T (d × 3), the sliders' member of the kernel family."""
        return self.family.offsets if self.family is not None else np.zeros((0, 3))

    def _show_with_bar(self, view, key: str, poly, style: str, **kwargs) -> object:
        """``view.show`` that re-adds the actor (and the view's only scalar bar) when the
        colouring ``style`` changes (log/linear, with or without an "inf" colour)."""
        if self._bar_titles.get(key) not in (None, style) and key in view.actors:
            view.remove(key)
            for title in list(view.plotter.scalar_bars.keys()):
                view.plotter.remove_scalar_bar(title, render=False)
        self._bar_titles[key] = style
        return view.show(key, poly, **kwargs)

    @_guarded
    def refresh_geometry(self, render: bool = True) -> None:
        """Recompute errors and positions (kernel sliders, log toggle) and update in place."""
        result = self.result
        if result is None or self.reference is None:
            return
        points = self.current_points()
        self.errors = vertex_errors(points, self.reference, result.determined)
        shown, self.n_pulled_in = display_points(
            points, self.reference, result.determined, DISPLAY_CAP * self.diagonal
        )
        poly, display = reconstruction_polydata(
            shown, result.faces, self.errors, self.log_scale.isChecked()
        )
        self.error_display = display
        has_values = display.n_undetermined < self.errors.shape[0]
        actor = self._show_with_bar(
            self.result_view,
            "reconstruction",
            poly,
            f"{display.title} inf={display.n_nonfinite > 0} bar={has_values}",
            show_scalar_bar=has_values,
            scalars="display",
            cmap=ERROR_CMAP,
            clim=display.clim,
            nan_color=NAN_COLOUR,
            **({"above_color": NONFINITE_COLOUR} if display.n_nonfinite else {}),
            show_edges=self.show_edges.isChecked(),
            edge_color="#444444",
            scalar_bar_args=error_bar(display),
        )
        actor.mapper.scalar_range = display.clim
        self.result_view.title.setText(result_title(display))
        lines, ends = seed_polydata(shown, result.seed_edges[:1])
        others, _ = seed_polydata(shown, result.seed_edges[1:])
        for view in (self.result_view, self.step_view):
            view.show("other seeds", others, color=OTHER_SEEDS_COLOUR, line_width=2)
            view.show("seed edge", lines, color=SEED_COLOUR, line_width=8)
            view.show(
                "seed vertices",
                ends,
                color=SEED_COLOUR,
                point_size=14,
                render_points_as_spheres=True,
            )
        # (in place only when the datasets are of this mesh: a job started while the tab
        # was hidden, e.g. by a session's method, delivers before the tab has redrawn for
        # a new mesh, whose views still hold the old one's; issue 32's monkey)
        ghost = self.step_view.datasets.get("ghost")
        if ghost is None or ghost.n_points != shown.shape[0]:
            ghost_poly = surface_polydata(shown, result.faces)
            self.step_view.remove("ghost")
            self.step_view.show(
                "ghost", ghost_poly, color="#d0d0d0", opacity=0.2, show_scalar_bar=False
            )
        else:
            ghost.points[:] = shown
            ghost.Modified()
        propagation = self.step_view.datasets.get("propagation")
        if propagation is not None and propagation.n_points != shown.shape[0]:
            self.step_view.remove("propagation")  # (drawn again for this mesh below)
        elif propagation is not None:
            propagation.points[:] = shown
            propagation.Modified()
        self.residual = dual_residual(points, result.faces, self._barycenters(), result.determined)
        self._update_residual_readout()
        self._update_stats()
        if render:
            self.result_view.render()
            self.step_view.render()

    def _barycenters(self) -> np.ndarray:
        dual = self.result_dual if self.result_dual is not None else self.document.dual
        return np.asarray(dual.barycenters)

    # ------------------------------------------------------------------ propagation replay
    @_guarded
    def refresh_propagation(self, rebuild: bool = False, render: bool = True) -> None:
        """(Re)build the propagation dataset; colour mode changes re-add its actor."""
        result = self.result
        if result is None:
            return
        view = self.step_view
        shown = self.result_view.datasets["reconstruction"].points
        mode = self.colour_by.currentText()
        step = self.step_slider.value()
        if rebuild or "propagation" not in view.datasets:
            view.remove("propagation")
            for title in list(view.plotter.scalar_bars.keys()):
                view.plotter.remove_scalar_bar(title, render=False)
            poly = propagation_polydata(
                shown, result.faces, result.visiting_order, result.face_depth, step
            )
            has_bfs = result.visiting_order.shape[0] > 0
            if mode == "BFS depth":
                top = max(int(np.max(result.face_depth, initial=0)), 1)
                view.show(
                    "propagation",
                    poly,
                    scalars="depth",
                    cmap="plasma",
                    clim=(0, top),
                    show_scalar_bar=has_bfs,
                    show_edges=self.show_edges.isChecked(),
                    edge_color="#444444",
                    scalar_bar_args=dict(DEPTH_BAR),
                )
            else:
                view.show(
                    "propagation",
                    poly,
                    scalars="newest",
                    cmap=[VISITED_COLOUR, NEWEST_COLOUR],
                    clim=(0, 1),
                    show_edges=self.show_edges.isChecked(),
                    edge_color="#444444",
                    show_scalar_bar=False,
                )
            view.set_visible("ghost", has_bfs)
            if "input" not in view.datasets and self.reference is not None:
                view.show(
                    "input",
                    surface_polydata(self.reference, result.faces),
                    color="#c6dbef",
                    show_edges=True,
                    edge_color="#6b8bb0",
                )
            view.set_visible("input", not has_bfs)
            if has_bfs:
                view.plotter.remove_actor("note", render=False)
            else:
                view.plotter.add_text(
                    replay_note(result),
                    name="note",
                    position="upper_left",
                    font_size=11,
                    color="#333333",
                )
        else:
            set_propagation_step(
                view.datasets["propagation"],
                result.faces,
                result.visiting_order,
                result.face_depth,
                step,
            )
        self._update_step_label()
        if render:
            view.render()

    def _step_drag(self, dragging: bool) -> None:
        """No multisampling in the step view while its slider is held (each step is then
        one plain render, ~2× cheaper in software OpenGL); back on release."""
        if self.step_view.is_created:
            self.step_view.set_multisampling(not dragging and not self.large())
            if not dragging:
                self.step_view.render()

    @_guarded
    def set_step(self, step: int) -> None:
        """Show exactly the first ``step`` faces of the BFS (in place)."""
        if self.result is None:
            return
        self.refresh_propagation(False)

    def _update_step_label(self) -> None:
        result = self.result
        if result is None:
            return
        label, title = step_texts(result, self.step_slider.value(), self.document.mesh.n_faces)
        self.step_label.setText(label)
        self.step_view.title.setText(title)

    # ------------------------------------------------------------------ kernel family
    def _build_kernel_sliders(self, dimension: int) -> None:
        for widget in self.kernel_sliders + self.kernel_labels:
            widget.setParent(None)
            widget.deleteLater()
        while self.kernel_grid.count():
            item = self.kernel_grid.takeAt(0)
            if item.widget() is not None:
                item.widget().setParent(None)
        self.kernel_sliders, self.kernel_labels = [], []
        self.kernel_box.setVisible(dimension > 0)
        for j in range(min(dimension, MAX_KERNEL_SLIDERS)):
            slider = QSlider(Qt.Orientation.Horizontal)
            slider.setRange(-KERNEL_STEPS, KERNEL_STEPS)
            slider.setValue(0)
            label = QLabel("t = 0")
            label.setMinimumWidth(160)
            self.kernel_grid.addWidget(QLabel(f"basis[:, {j}]"), j, 0)
            self.kernel_grid.addWidget(slider, j, 1)
            self.kernel_grid.addWidget(label, j, 2)
            slider.valueChanged.connect(lambda value, j=j: self.set_kernel_offset(j, value))
            self.kernel_sliders.append(slider)
            self.kernel_labels.append(label)
        if dimension > MAX_KERNEL_SLIDERS:
            self.kernel_grid.addWidget(
                QLabel(f"(first {MAX_KERNEL_SLIDERS} of {dimension} directions)"),
                MAX_KERNEL_SLIDERS,
                1,
            )

    @_guarded
    def set_kernel_offset(self, j: int, value: int) -> None:
        """Move the chosen coordinate along kernel direction j: P + t·basis[:, j]."""
        family = self.family
        if self.result is None or family is None or j >= family.dimension:
            return
        axis = self.axis.currentIndex()
        offset = family.set_offset(j, axis, value)
        self.kernel_labels[j].setText(f"t = {offset:.4g} ({AXES[axis]})")
        self.refresh_geometry()

    @_guarded
    def _sync_kernel_sliders(self) -> None:
        """Show the chosen coordinate's offsets on the sliders (no geometry change)."""
        axis = self.axis.currentIndex()
        if self.family is None:
            return
        for j, slider in enumerate(self.kernel_sliders):
            slider.blockSignals(True)
            slider.setValue(self.family.position(j, axis))
            slider.blockSignals(False)
            self.kernel_labels[j].setText(f"t = {self.family.offsets[j, axis]:.4g} ({AXES[axis]})")

    @_guarded
    def snap_kernel_to_input(self) -> None:
        """Move along the family to the member closest to the input mesh."""
        if self.result is None or self.family is None or self.family.dimension == 0:
            return
        self.family.offsets = self.family.input_offsets()
        self._sync_kernel_sliders()
        self.refresh_geometry()

    @_guarded
    def reset_kernel_offsets(self) -> None:
        if self.family is not None:
            self.family.offsets[:] = 0.0
        self._sync_kernel_sliders()
        self.refresh_geometry()

    def _update_residual_readout(self) -> None:
        text = ""
        if self.result is not None and self.offsets.shape[0]:
            text = readouts.residual_text(
                self.result, self.offsets, self.errors, self.residual, self.diagonal
            )
        self.residual_label.setText(text)

    # ------------------------------------------------------------------ readouts
    def _update_verdict(self) -> None:
        assert self.result is not None
        self.verdict.setText(readouts.verdict_html(self.result, self.method_name))

    def _update_stats(self) -> None:
        if self.result is None:
            return
        self.stats.setText(
            readouts.stats_text(self.result, self.error_display, self.diagonal, self.residual,
                                self.n_pulled_in)
        )  # fmt: skip

    @_guarded
    def refresh_visibility(self, render: bool = True) -> None:
        seed = self.show_seed.isChecked()
        for view in (self.result_view, self.step_view):
            for key in ("seed edge", "seed vertices"):
                view.set_visible(key, seed)
            view.set_visible("other seeds", self.show_all_seeds.isChecked())
            for key in ("reconstruction", "propagation"):
                actor = view.actors.get(key)
                if actor is not None:
                    actor.prop.show_edges = self.show_edges.isChecked()
        if render:
            self.result_view.render()
            self.step_view.render()

    # ------------------------------------------------------------------ export
    def result_mesh(self) -> ResultMesh | None:
        if self.result is None or not self.result.determined.any():
            return None
        result = self.result
        return ResultMesh(
            f"reconstruction-{result.method}",
            np.asarray(self.current_points()),
            np.asarray(result.faces),
            # (named apart: a VTK file holds point and cell arrays in one list by name)
            point_data={"error": self.errors, "vertex_bfs_depth": result.vertex_depth},
            face_data={"face_bfs_depth": result.face_depth},
        )

    STATE_SCHEMA = Table(
        {"method": Choice(METHODS)}, what="a table of the Reconstruction tab's parameters"
    )

    def get_state(self) -> dict:
        return {"method": self.method_name}

    def set_state(self, state: dict) -> None:
        index = self.method.findData(state.get("method"))
        if index >= 0:
            self.method.setCurrentIndex(index)

    def plot_data(self) -> dict[str, list]:
        """Per-vertex error and BFS depth of the current result (CSV columns)."""
        result = self.result
        if result is None:
            return {}
        return plot_columns(result, self.errors)
