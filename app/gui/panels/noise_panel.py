"""The "Noise" tab (Sec. 4.3, Fig. 6): perturb the reconstruction's input, watch the error grow.

The experiment of core.reconstruction.noise.noise_propagation: move the seeds v, w of eq. (4)
by e (on x, y and z), or one dual vertex b_j, or every dual vertex (Gaussian σ), propagate
by eqs. (3)–(4) and compare with the clean reconstruction. The tab shows

- the mesh coloured by d_v = ‖p_i − p̃_i‖ (linear or log colour scale), the seed edge and the
  picked dual vertex; clicking a face picks its barycenter b_j as the perturbed dual vertex;
- Fig. 6's sorted d_v and d_n (unnormalised, C_V = C_N = 1) and d_v against BFS depth with
  the fitted growth C·r^k (app.scene.charts, the same figure the off-screen renderer saves);
- in a second chart tab, every reconstruction method on the same perturbation and max d_v
  against σ (:mod:`app.gui.panels.noise_comparison`), computed in the background only once
  that tab is shown;
- readouts: seed edge, what was perturbed and whether the propagation uses it, max d_v,
  max d_n, BFS depth, growth per ring and the linearity check d_v(2e)/d_v(e).

Sec. 4.3 says the error after k steps is "proportional to e^k"; it is linear in e with a
multiplier that grows about r^k (PAPER-NOTES errata). The tab measures both on the user's mesh.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv
from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QFrame,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSpinBox,
    QSplitter,
    QTabWidget,
    QVBoxLayout,
    QWidget,
)
from vtkmodules.vtkRenderingCore import vtkCellPicker

from ....core.reconstruction.noise import NOISE_METHODS, PAPER_EPSILON, TARGETS, NoiseResult
from ...scene.charts import (
    noise_chart,
    noise_figure,
    noise_lines,
    update_noise_figure,
)
from ...scene.noise_session import (
    D_V_BAR,
    NoiseOutcome,
    NoiseRequest,
    colour_range,
    failure,
    picked_barycenter_polydata,
    picked_face_polydata,
    plot_columns,
    run_noise_experiment,
    seed_edge_polydata,
    unused_dual_vertex_html,
)
from ...scene.palette import ERROR_CMAP
from ...scene.primal import primal_polydata
from ..guard import qt_virtual
from ..views import MeshView
from .base import Panel, ResultMesh
from .noise_comparison import MethodComparison
from .noise_readout import describe_result, input_size, readout_html
from .noise_widgets import ScientificSpinBox

TARGET_LABELS = {
    "seeds": "seeds v, w (Fig. 6a)",
    "dual-vertex": "one dual vertex b_j (Fig. 6b; click a face)",
    "all": "all dual vertices (Gaussian σ)",
}
SEED_COLOUR = "#ff1f5b"
PICK_COLOUR = "#ff00ff"
ZERO_COLOUR = "#d9d9d9"
CLICK_TOLERANCE_PX = 4
"""A press and release closer than this (pixels) is a click (a pick), not a rotation."""

_MESSAGE_STYLE = {
    "error": "background:#fdecea;border:1px solid #d9534f;color:#7a1f1c;padding:6px;",
    "warning": "background:#fff6d5;border:1px solid #e0b000;color:#5c4700;padding:6px;",
}


class NoisePanel(Panel):
    """Sec. 4.3 / Fig. 6: error of the reconstruction caused by noise on its input."""

    title = "Noise (Fig. 6)"

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.result: NoiseResult | None = None
        self.linearity: float | None = None
        self.error_message: str | None = None
        self.chart_message = ""
        self._stale = True
        self._press: tuple[int, int] | None = None

        self.view = self.add_view(
            "Mesh coloured by the vertex error d_v — click a face to pick b_j"
        )
        self.chart_view = MeshView(
            "Fig. 6: sorted errors and error against BFS depth", self, self.cameras.anti_aliasing
        )
        self.views.append(self.chart_view)  # closed with the panel; no camera to link
        self.figure = noise_figure()
        self.chart: pv.ChartMPL | None = None  # drawn once the tab is first shown (0.5 s)
        self.chart_view.when_created(self._make_chart)
        self.chart_tabs = QTabWidget()
        self.chart_tabs.setObjectName("noiseChartTabs")
        self.chart_tabs.addTab(self.chart_view, "Fig. 6: this method")
        self.comparer = MethodComparison(self, self.chart_tabs)
        self._build_controls()
        self._build_layout()
        self._install_picking()
        self._draw_charts()

    # ------------------------------------------------------------------ widgets
    def _build_controls(self) -> None:
        self.epsilon = ScientificSpinBox(PAPER_EPSILON)
        self.epsilon.setToolTip(
            "e, added to x, y and z of what is perturbed (paper: 5e-6); arrows halve/double"
        )
        self.method = QComboBox()
        for name in NOISE_METHODS:
            self.method.addItem(name, name)
        self.method.setToolTip("The reconstruction the perturbed dual goes through")
        self.alpha = ScientificSpinBox(0.1, minimum=1e-12, maximum=1e3)
        self.alpha.setToolTip("α of the regularized least squares min ‖N_FV P − B‖² + α‖LP‖²")
        self.alpha_auto = QCheckBox("α by L-curve")
        self.alpha_auto.setChecked(True)
        self.method.currentIndexChanged.connect(self._target_changed)
        self.alpha.valueChanged.connect(self._parameters_changed)
        self.alpha_auto.toggled.connect(self._target_changed)
        self.target = QComboBox()
        for name in TARGETS:
            self.target.addItem(TARGET_LABELS.get(name, name), name)
        self.dual_vertex = QSpinBox()
        self.dual_vertex.setRange(-1, 0)
        self.dual_vertex.setSpecialValueText("auto")
        self.dual_vertex.setKeyboardTracking(False)
        self.dual_vertex.setToolTip(
            "j of the perturbed dual vertex b_j (= face j's barycenter); click a face to pick it."
            " auto: the first face the BFS visits after the seed face"
        )
        self.sigma = ScientificSpinBox(PAPER_EPSILON)
        self.sigma.setToolTip("Standard deviation of the Gaussian noise on every dual vertex")
        self.random_seed = QSpinBox()
        self.random_seed.setRange(0, 2**31 - 1)
        self.random_seed.setKeyboardTracking(False)
        self.random_seed.setToolTip("Seed of the random generator for the Gaussian noise")
        self.run_button = QPushButton("Run")
        self.run_button.setToolTip("Run core.noise_propagation with these parameters")
        self.log_colours = QCheckBox("Log colour scale")
        self.log_colours.setChecked(True)
        self.log_sorted = QCheckBox("Log y in (a), (b)")
        self.epsilon.valueChanged.connect(self._parameters_changed)
        self.target.currentIndexChanged.connect(self._target_changed)
        self.dual_vertex.valueChanged.connect(self._dual_vertex_changed)
        self.sigma.valueChanged.connect(self._random_changed)
        self.random_seed.valueChanged.connect(self._random_changed)
        self.run_button.clicked.connect(self.run)
        self.log_colours.toggled.connect(lambda _: self._colour_mesh())
        self.log_sorted.toggled.connect(lambda _: self._draw_charts())

    def _build_layout(self) -> None:
        # two rows, the perturbation then the method and the views, so that the tab fits a
        # 1600-px window with its side panels open
        perturbation_row, method_row = QHBoxLayout(), QHBoxLayout()
        for row, pairs in (
            (
                perturbation_row,
                (
                    ("e", self.epsilon),
                    ("Target", self.target),
                    ("j", self.dual_vertex),
                    ("σ", self.sigma),
                    ("Random seed", self.random_seed),
                ),
            ),
            (method_row, (("Method", self.method), ("α", self.alpha))),
        ):
            for label, widget in pairs:
                caption = QLabel(label)
                caption.setBuddy(widget)
                row.addWidget(caption)
                row.addWidget(widget)
                row.addSpacing(6)
        perturbation_row.addWidget(self.run_button)
        perturbation_row.addStretch(1)
        method_row.addWidget(self.alpha_auto)
        method_row.addStretch(1)
        method_row.addWidget(self.log_colours)
        method_row.addWidget(self.log_sorted)
        controls = QVBoxLayout()
        controls.addLayout(perturbation_row)
        controls.addLayout(method_row)

        self.message = QLabel()
        self.message.setObjectName("noiseMessage")
        self.message.setWordWrap(True)
        self.message.setTextFormat(Qt.TextFormat.RichText)
        self.message.hide()
        self.readout = QLabel()
        self.readout.setObjectName("noiseReadout")
        self.readout.setTextFormat(Qt.TextFormat.RichText)
        self.readout.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.readout.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.readout.setWordWrap(True)
        readout_frame = QFrame()
        readout_frame.setFrameShape(QFrame.Shape.StyledPanel)
        frame_layout = QGridLayout(readout_frame)
        frame_layout.setContentsMargins(6, 4, 6, 4)
        frame_layout.addWidget(self.readout, 0, 0)

        left = QWidget()
        left_layout = QVBoxLayout(left)
        left_layout.setContentsMargins(0, 0, 0, 0)
        left_layout.addWidget(self.view, 1)
        left_layout.addWidget(readout_frame)
        splitter = QSplitter(Qt.Orientation.Horizontal)
        splitter.addWidget(left)
        splitter.addWidget(self.chart_tabs)
        splitter.setStretchFactor(0, 1)
        splitter.setStretchFactor(1, 1)
        splitter.setChildrenCollapsible(False)
        layout = QVBoxLayout(self)
        layout.addLayout(controls)
        layout.addWidget(self.message)
        layout.addWidget(splitter, 1)
        self._update_enabled()

    def _update_enabled(self) -> None:
        target = self.current_target
        self.dual_vertex.setEnabled(target == "dual-vertex")
        self.sigma.setEnabled(target == "all")
        self.random_seed.setEnabled(target == "all")
        self.epsilon.setEnabled(target != "all")
        self.alpha_auto.setEnabled(self.current_method == "regularized")
        self.alpha.setEnabled(
            self.current_method == "regularized" and not self.alpha_auto.isChecked()
        )

    @property
    def current_method(self) -> str:
        return str(self.method.currentData())

    @property
    def current_target(self) -> str:
        return str(self.target.currentData())

    # ------------------------------------------------------------------ document
    def on_mesh_changed(self) -> None:
        mesh = self.document.mesh
        self.result, self.linearity, self.error_message = None, None, None
        self.comparer.clear()
        self.runner.cancel("noise")
        self.view.clear()
        self._set_message("")
        self.dual_vertex.blockSignals(True)
        self.dual_vertex.setRange(-1, (mesh.n_faces - 1) if mesh is not None else 0)
        self.dual_vertex.setValue(-1)
        self.dual_vertex.blockSignals(False)
        if mesh is None:
            self._draw_charts()
            self.readout.setText("")
            return
        surface = primal_polydata(mesh)
        surface.point_data["d_v"] = np.zeros(mesh.n_vertices)
        self.view.show(
            "surface",
            surface,
            scalars="d_v",
            cmap=ERROR_CMAP,
            clim=(0.0, 1.0),
            show_edges=False,
            smooth_shading=False,
            below_color=ZERO_COLOUR,
            scalar_bar_args=dict(D_V_BAR),
        )
        self._surface_actor = self.view.actors["surface"]
        self._picker.InitializePickList()
        self._picker.AddPickList(self._surface_actor)
        markers = {
            "seed edge": (seed_edge_polydata(mesh.points), SEED_COLOUR, 8, 18),
            "picked face": (picked_face_polydata(mesh), PICK_COLOUR, 5, None),
            "picked b_j": (picked_barycenter_polydata(mesh), PICK_COLOUR, None, 11),
        }
        for key, (poly, colour, line_width, point_size) in markers.items():
            style = {"pickable": False, "color": colour}
            if line_width is not None:
                style.update(line_width=line_width, render_lines_as_tubes=True)
            if point_size is not None:
                style.update(point_size=point_size, render_points_as_spheres=True)
            self.view.show(key, poly, **style)
        for key in ("seed edge", "picked face", "picked b_j"):
            self.view.set_visible(key, False)
        self._colour_mesh(render=False)
        self.view.reset_camera()
        self._stale = True
        self._draw_charts()
        self._update_readout()
        if self.isVisible():
            self.run()
        else:
            self.view.render()

    @qt_virtual()
    def showEvent(self, event) -> None:
        super().showEvent(event)
        if self._stale and self.document.mesh is not None:
            self.run()

    # ------------------------------------------------------------------ running
    def request(self) -> NoiseRequest:
        """The experiment the controls stand for (app.scene.noise_session)."""
        target, method = self.current_target, self.current_method
        sigma = float(self.sigma.value())
        manual_alpha = method == "regularized" and not self.alpha_auto.isChecked()
        return NoiseRequest(
            method=method,
            target=target,
            epsilon=sigma if target == "all" else float(self.epsilon.value()),
            sigma=sigma if target == "all" else 0.0,
            seed=int(self.random_seed.value()),
            dual_vertex=self.dual_vertex.value() if self.dual_vertex.value() >= 0 else None,
            alpha=float(self.alpha.value()) if manual_alpha else None,
        )

    def parameters(self) -> dict:
        """The keyword arguments of core.reconstruction.noise.noise_propagation that the controls
        stand for."""
        return self.request().kwargs()

    def run(self) -> None:
        """Run the experiment (and the same at 2e, for the linearity readout) in the background."""
        mesh = self.document.mesh
        if mesh is None:
            return
        self._stale = False
        request = self.request()

        def job(progress) -> NoiseOutcome:
            return run_noise_experiment(mesh, request, progress)

        self.readout.setText(self.readout.text() or "running…")
        self.hold_repaints()  # the controls, texts and view appear together (update_hold)
        self.runner.submit("noise", job, self._on_done, self._on_error)

    def _on_done(self, value) -> None:
        try:
            self._show_done(value)
        finally:
            self.release_repaints()

    def _show_done(self, outcome: NoiseOutcome) -> None:
        if outcome.mesh is not self.document.mesh:
            return  # a result for a mesh that has since been replaced
        result = outcome.result
        self.result, self.linearity, self.error_message = result, outcome.linearity, None
        if result.target == "dual-vertex" and result.dual_vertex is not None:
            self.dual_vertex.blockSignals(True)
            self.dual_vertex.setValue(int(result.dual_vertex))
            self.dual_vertex.blockSignals(False)
        self.document.set_result("noise", result)
        if result.target == "dual-vertex" and not result.used_by_propagation:
            self._set_message(unused_dual_vertex_html(int(result.dual_vertex)), "warning")
        else:
            self._set_message("")
        self._show_result()
        self.comparer.ask(outcome.compare_request)

    def _on_error(self, exc: Exception) -> None:
        self.release_repaints()  # (before a dialog opens)
        self.result, self.linearity = None, None
        self.comparer.clear()
        shown = failure(exc)
        self.chart_message = shown.chart_message
        if shown.dialog is not None:
            show_error = getattr(self.window(), "show_error", None)
            if show_error is not None:
                show_error("Noise experiment failed", shown.dialog)
        text = shown.html
        self.error_message = text
        self._set_message(text, "error")
        self._show_result()

    def _parameters_changed(self, *_) -> None:
        if self.document.mesh is not None and self.isVisible():
            self.run()
        else:
            self._stale = True

    def _target_changed(self, *_) -> None:
        self._update_enabled()
        self._parameters_changed()

    def _dual_vertex_changed(self, *_) -> None:
        if self.current_target == "dual-vertex":
            self._parameters_changed()

    def _random_changed(self, *_) -> None:
        if self.current_target == "all":
            self._parameters_changed()

    # ------------------------------------------------------------------ picking
    def _install_picking(self) -> None:
        self._picker = vtkCellPicker()
        self._picker.SetTolerance(0.0005)
        self._picker.PickFromListOn()
        self._surface_actor = None
        self.view.when_created(self._observe_clicks)

    def _observe_clicks(self) -> None:
        iren = self.view.plotter.iren
        iren.add_observer("LeftButtonPressEvent", self._on_press)
        iren.add_observer("LeftButtonReleaseEvent", self._on_release)

    def _on_press(self, *_) -> None:
        self._press = tuple(self.view.plotter.iren.interactor.GetEventPosition())

    def _on_release(self, *_) -> None:
        if self._press is None:
            return
        x, y = self.view.plotter.iren.interactor.GetEventPosition()
        x0, y0 = self._press
        self._press = None
        if abs(x - x0) > CLICK_TOLERANCE_PX or abs(y - y0) > CLICK_TOLERANCE_PX:
            return  # a drag: the camera moved
        face = self.face_at(x, y)
        if face is not None:
            self.pick_face(face)

    def face_at(self, x: int, y: int) -> int | None:
        """The face under display position (x, y) (VTK pixels, origin bottom left), if any."""
        if self._surface_actor is None:
            return None
        if not self._picker.Pick(x, y, 0.0, self.view.plotter.renderer):
            return None
        cell = int(self._picker.GetCellId())
        mesh = self.document.mesh
        return cell if mesh is not None and 0 <= cell < mesh.n_faces else None

    def pick_face(self, face: int) -> None:
        """Perturb the dual vertex b_face (Fig. 6b): set the target and run."""
        mesh = self.document.mesh
        if mesh is None or not 0 <= face < mesh.n_faces:
            return
        for widget in (self.target, self.dual_vertex):
            widget.blockSignals(True)
        self.target.setCurrentIndex(self.target.findData("dual-vertex"))
        self.dual_vertex.setValue(int(face))
        for widget in (self.target, self.dual_vertex):
            widget.blockSignals(False)
        self._update_enabled()
        self._show_markers(picked=int(face))
        self.view.render()
        self.run()

    # ------------------------------------------------------------------ drawing
    def _show_result(self) -> None:
        self._colour_mesh(render=False)
        self._show_markers()
        self.view.render()
        self._draw_charts()
        self._update_readout()

    def _colour_mesh(self, render: bool = True) -> None:
        surface = self.view.datasets.get("surface")
        mesh = self.document.mesh
        if surface is None or mesh is None:
            return
        d_v = self.result.d_v if self.result is not None else np.zeros(mesh.n_vertices)
        surface.point_data["d_v"] = d_v
        surface.Modified()
        actor = self.view.actors["surface"]
        lut = actor.mapper.lookup_table
        bars = self.view.plotter.scalar_bars
        bar = bars["d_v"] if "d_v" in bars.keys() else None
        perturbation = input_size(self.result) if self.result else 0.0
        scale = colour_range(d_v, self.log_colours.isChecked(), perturbation)
        coloured, clim, zeros = scale.coloured, scale.clim, scale.zeros_below
        actor.mapper.scalar_visibility = coloured  # no result, or d_v = 0: grey, no bar
        actor.prop.color = ZERO_COLOUR
        lut.log_scale = scale.log_scale
        # the below-range colour only when something is below: with it always on, values
        # exactly at the lower limit sample the grey texel along interpolation seams
        lut.below_range_color = ZERO_COLOUR if zeros else None
        actor.mapper.scalar_range = clim
        lut.scalar_range = clim
        if bar is not None:
            bar.SetVisibility(coloured)
            bar.SetDrawBelowRangeSwatch(zeros)
            bar.SetBelowRangeAnnotation(scale.below_label)
            bar.SetTitle("d_v (log)" if lut.log_scale else "d_v")
        if render:
            self.view.render()

    def _show_markers(self, picked: int | None = None) -> None:
        mesh = self.document.mesh
        if mesh is None or "seed edge" not in self.view.datasets:
            return
        points = np.asarray(mesh.points)
        result = self.result
        has_seed = result is not None and result.seed_edge is not None
        if has_seed:
            self.view.datasets["seed edge"].points[:] = points[result.seed_edge]
            self.view.datasets["seed edge"].Modified()
        self.view.set_visible("seed edge", has_seed)
        if picked is None and result is not None and result.target == "dual-vertex":
            picked = result.dual_vertex
        if picked is not None:
            self.view.datasets["picked face"].points[:] = points[mesh.faces[picked]]
            self.view.datasets["picked face"].Modified()
            self.view.datasets["picked b_j"].points[:] = mesh.face_barycenters[picked]
            self.view.datasets["picked b_j"].Modified()
        for key in ("picked face", "picked b_j"):
            self.view.set_visible(key, picked is not None)

    def _make_chart(self) -> None:
        self.chart = noise_chart(self.figure)
        self.chart_view.plotter.add_chart(self.chart)
        self._draw_charts()

    def _draw_charts(self) -> None:
        result = self.result
        if result is None:
            if self.error_message is not None:
                message = self.chart_message
            else:
                message = "No result yet: press Run" if self.document.mesh is not None else ""
            update_noise_figure(
                self.figure,
                None,
                None,
                None,
                None,
                message=message or None,
                title="Fig. 6: noise propagation",
            )
        else:
            update_noise_figure(
                self.figure,
                result.d_v_sorted,
                result.d_n_sorted,
                result.depth_max,
                result.depth_mean,
                result.growth_per_ring,
                linearity=self.linearity,
                title=f"Fig. 6: {describe_result(result, plain=True)}",
                log_sorted=self.log_sorted.isChecked(),
            )
        if self.chart is not None:
            self.figure.canvas.draw()
            self.chart_view.render()
        self.comparer.draw()

    # ------------------------------------------------------------------ every method
    @property
    def comparison(self) -> dict[str, NoiseResult]:
        """Method → result on the main run's perturbation (empty until the chart is shown)."""
        return self.comparer.results

    def show_comparison(self) -> None:
        """Bring the every-method chart to the front (it is computed when first shown)."""
        self.chart_tabs.setCurrentWidget(self.comparer.view)

    def comparison_lines(self) -> dict:
        """The lines of the methods-compared chart by gid (depth:M, sorted:M, sweep:M)."""
        return self.comparer.lines()

    def _update_readout(self) -> None:
        mesh, result = self.document.mesh, self.result
        if mesh is None:
            self.readout.setText("")
        elif result is None:
            self.readout.setText(
                "<i>no result</i>" if self.error_message is None else "<i>no experiment</i>"
            )
        else:
            self.readout.setText(readout_html(mesh, result, self.linearity))

    def show_message(self, html: str, kind: str = "warning") -> None:
        """The message above the views (empty: hidden)."""
        self._set_message(html, kind)

    def _set_message(self, html: str, kind: str = "warning") -> None:
        self.message.setText(html)
        self.message.setStyleSheet(_MESSAGE_STYLE.get(kind, ""))
        self.message.setVisible(bool(html))

    # ------------------------------------------------------------------ export
    def result_mesh(self) -> ResultMesh | None:
        """The mesh on screen with the run's deviations (File → Save result): per vertex
        ``d_v`` (‖p_i − p̃_i‖, the colours) and the BFS depth; per face ``d_n`` when every
        face has one (zero-area faces have none). None before a run (issue 32: Save result
        said "no computed mesh" while a run was on screen)."""
        mesh, result = self.document.mesh, self.result
        if mesh is None or result is None or result.d_v.shape[0] != mesh.n_vertices:
            return None
        point_data = {"d_v": np.asarray(result.d_v, dtype=float)}
        if result.vertex_depth.shape[0] == mesh.n_vertices:
            point_data["vertex_bfs_depth"] = np.asarray(result.vertex_depth)
        face_data = {}
        if result.d_n.shape[0] == mesh.n_faces:
            face_data["d_n"] = np.asarray(result.d_n, dtype=float)
        return ResultMesh(
            f"noise-{result.target}-{result.method}",
            np.asarray(mesh.points),
            np.asarray(mesh.faces),
            point_data=point_data,
            face_data=face_data,
        )

    def plot_data(self) -> dict[str, list]:
        """CSV columns of the charts: sorted d_v (n_V rows), sorted d_n (n_F) and per BFS depth
        k = 0..D the max and mean of d_v (D + 1); columns have their own lengths."""
        return plot_columns(self.result) if self.result is not None else {}

    def chart_lines(self) -> dict:
        """The matplotlib lines of the charts by name (d_v, d_n, depth_max, depth_mean, fit)."""
        return noise_lines(self.figure)
