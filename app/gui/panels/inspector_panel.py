"""The "Inspector" tab (Figs. 2, 3, 8): Theorem 1 and the topological masks at one vertex.

Click a vertex in any of the three views (a click without dragging; dragging still rotates)
or type its index. The main view shows the fan VF(v) = (f_1 .. f_k) tinted by the sign of
each face in the alternating sum, the barycenters numbered in fan order with their signs,
w = a_1 and the edge vw (PAPER-NOTES convention 2). The readout gives k, its parity, the sum
of eq. (1) or (2), the right-hand side and the residual from
:func:`core.theorem.theorem1_residuals`. The two small views are Fig. 8: the primal mask
(the N_VV row of v, Laplacian smoothing, eq. 7) and the dual mask (the N_FF rows of the faces
of VF(v), dual smoothing, eq. 8). "Start at the wrong face" starts the sum at f_2, which gives
v + 2 a_2 instead of v + 2 w for odd k.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv
from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QCheckBox,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSizePolicy,
    QSpinBox,
    QVBoxLayout,
    QWidget,
)
from vtkmodules.vtkRenderingCore import vtkCellPicker

from ....core.errors import MeshError
from ....core.theorem import Theorem1Residuals, theorem1_residuals
from ...scene.neighbourhood import (
    VertexNeighbourhood,
    barycenters_polydata,
    camera_pose,
    dual_face_polydata,
    dual_mask_faces,
    dual_mask_polydata,
    faces_polydata,
    markers_polydata,
    point_subset,
    primal_mask_polydata,
    ring_edges_polydata,
    ring_polydata,
    ring_radius,
    segment_polydata,
    vertex_neighbourhood,
)
from ...scene.palette import hex_to_rgb
from ...scene.primal import primal_polydata
from ..views import MeshView
from .base import Panel

PLUS_FACE, MINUS_FACE = "#f6c66b", "#8fc6ec"
"""Tints of the fan faces whose barycenter enters the sum with + and − (Okabe–Ito based)."""
PLUS_POINT, MINUS_POINT = "#e69f00", "#0072b2"
W_COLOUR = "#cc0066"
"""w = a_1 and the edge vw."""
TRAP_COLOUR = "#6a3d9a"
"""a_2 and the edge v a_2 when the sum starts at the wrong face."""
PRIMAL_MASK_COLOUR = "#009e73"
DUAL_MASK_COLOUR = "#0072b2"
OUTER_FACE, FAN_FACE = "#d9c2ef", "#b9def5"
FACE_LIFT = 0.01
"""Highlighted faces are drawn this many ring radii above the surface (no z-fighting)."""
MARKER_LIFT = 0.03
"""v, w and the edge vw are drawn this many ring radii above the surface."""
DUAL_LIFT = 4
"""The dual mask's barycenters and edges are lifted this many times ``FACE_LIFT``, so that a
dual edge crossing a convex crease is not hidden by the surface."""
_SPHERES = {"render_points_as_spheres": True}
CLICK_TOLERANCE = 4
"""Pixels the mouse may move between press and release for a click to pick."""

_SUB = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")


def _sub(i: int) -> str:
    return str(i).translate(_SUB)


def _by_sign(sign: np.ndarray, plus: str, minus: str) -> np.ndarray:
    """(n, 3) uint8 colours: ``plus`` where the sign is positive, else ``minus``."""
    return np.where(np.asarray(sign)[:, None] > 0, hex_to_rgb(plus), hex_to_rgb(minus))


def _legend_html() -> str:
    def swatch(colour: str, text: str) -> str:
        return (
            f'<span style="background:{colour};border:1px solid #888">&nbsp;&nbsp;&nbsp;</span>'
            f"&nbsp;{text}"
        )

    rows = [
        swatch(PLUS_FACE, "face / b<sub>i</sub> with + in the sum")
        + "&nbsp;&nbsp;"
        + swatch(MINUS_FACE, "with −"),
        swatch(W_COLOUR, "w = a₁ and the edge vw")
        + "&nbsp;&nbsp;"
        + swatch(TRAP_COLOUR, "a₂ (wrong start)"),
        swatch(PRIMAL_MASK_COLOUR, "primal mask: VV(v), the N_VV row"),
        swatch(DUAL_MASK_COLOUR, "dual mask: b<sub>f</sub>, f ∈ VF(v)")
        + "&nbsp;&nbsp;"
        + swatch(TRAP_COLOUR, "FF neighbours outside"),
    ]
    return "<br>".join(rows)


def _vec(x: np.ndarray) -> str:
    return "(" + ", ".join(f"{c:+.6g}" for c in np.asarray(x, dtype=float)) + ")"


class InspectorPanel(Panel):
    """Neighbourhood inspector: Theorem 1 at a picked vertex and the masks of Fig. 8."""

    title = "Inspector"

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.main = self.add_view("1-neighbourhood of v: fan VF(v), barycenters b_i, w (Figs. 2–3)")
        self.primal_mask = self.add_view("Primal mask: N_VV row of v (Laplacian, eq. 7)")
        self.dual_mask = self.add_view("Dual mask: N_FF rows of VF(v) (dual smoothing, eq. 8)")
        self.current: VertexNeighbourhood | None = None
        self._residuals: dict[int, Theorem1Residuals] = {}
        self._press: dict[int, tuple[int, int]] = {}
        self._pickers: dict[int, vtkCellPicker] = {}
        self._build_controls()
        for view in self.views:
            self._install_picking(view)
        # the views share one camera, so their scale follows their heights: the fan view
        # (with the labels) is 1.5 times as large as the masks
        masks = QHBoxLayout()
        masks.addWidget(self.primal_mask, 1)
        masks.addWidget(self.dual_mask, 1)
        rows = QVBoxLayout()
        rows.addWidget(self.main, 3)
        rows.addLayout(masks, 2)
        layout = QHBoxLayout(self)
        layout.addWidget(self.sidebar)
        layout.addLayout(rows, 1)

    # ------------------------------------------------------------------ widgets
    def _build_controls(self) -> None:
        self.sidebar = QWidget()
        self.sidebar.setFixedWidth(380)
        side = QVBoxLayout(self.sidebar)
        side.setContentsMargins(0, 0, 0, 0)
        hint = QLabel(
            "Click a vertex in a view (click without dragging; a drag rotates), or type its "
            "index. The 1-ring is tiny on the whole mesh: use Zoom to vertex."
        )
        hint.setWordWrap(True)
        side.addWidget(hint)
        row = QHBoxLayout()
        row.addWidget(QLabel("Vertex v"))
        self.vertex_spin = QSpinBox()
        self.vertex_spin.setRange(0, 0)
        self.vertex_spin.setKeyboardTracking(False)
        self.vertex_spin.valueChanged.connect(self._spin_changed)
        row.addWidget(self.vertex_spin, 1)
        side.addLayout(row)
        jumps = QGridLayout()
        self.next_odd = QPushButton("Next odd k")
        self.next_even = QPushButton("Next even k")
        self.next_boundary = QPushButton("Next boundary")
        self.next_odd.clicked.connect(lambda: self.jump("odd"))
        self.next_even.clicked.connect(lambda: self.jump("even"))
        self.next_boundary.clicked.connect(lambda: self.jump("boundary"))
        self.zoom_button = QPushButton("Zoom to vertex")
        self.zoom_button.clicked.connect(self.zoom_to_vertex)
        self.whole_button = QPushButton("Whole mesh")
        self.whole_button.clicked.connect(self.show_whole_mesh)
        jumps.addWidget(self.next_odd, 0, 0)
        jumps.addWidget(self.next_even, 0, 1)
        jumps.addWidget(self.next_boundary, 0, 2)
        jumps.addWidget(self.zoom_button, 1, 0, 1, 2)
        jumps.addWidget(self.whole_button, 1, 2)
        side.addLayout(jumps)
        self.zoom_on_pick = QCheckBox("Zoom to each picked vertex")
        self.show_labels = QCheckBox("Numbered barycenters with signs")
        self.show_labels.setChecked(True)
        self.show_labels.toggled.connect(self._refresh_visibility)
        self.wrong_start = QCheckBox("Start at the wrong face (f₂): convention 2's trap")
        self.wrong_start.toggled.connect(lambda _: self.refresh())
        for box in (self.zoom_on_pick, self.show_labels, self.wrong_start):
            side.addWidget(box)
        self.readout = QLabel("no mesh")
        self.readout.setObjectName("inspectorReadout")
        self.readout.setWordWrap(True)
        self.readout.setTextFormat(Qt.TextFormat.RichText)
        self.readout.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.readout.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.readout.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Expanding)
        side.addWidget(self.readout, 1)
        self.legend = QLabel(_legend_html())
        self.legend.setObjectName("inspectorLegend")
        self.legend.setWordWrap(True)
        side.addWidget(self.legend)

    @property
    def start(self) -> int:
        """Fan slot where the alternating sum starts: 0 (convention 2) or 1 (the trap)."""
        return 1 if self.wrong_start.isChecked() else 0

    # ------------------------------------------------------------------ document
    def on_mesh_changed(self) -> None:
        mesh = self.document.mesh
        self._residuals.clear()
        self.current = None
        for view in self.views:
            view.clear()
        if mesh is None:
            self.readout.setText("no mesh")
            return
        self._show_surfaces()
        self.vertex_spin.blockSignals(True)
        self.vertex_spin.setRange(0, mesh.n_vertices - 1)
        self.vertex_spin.setValue(self._first_vertex())
        self.vertex_spin.blockSignals(False)
        self.refresh()

    def on_geometry_changed(self) -> None:
        if self.document.mesh is None:
            return
        self._residuals.clear()
        self._show_surfaces()
        self.refresh()

    def _show_surfaces(self) -> None:
        poly = primal_polydata(self.document.mesh)
        self.main.show(
            "surface", poly, color="#e6e6e6", show_edges=True, edge_color="#9a9a9a", pickable=True
        )
        for view in (self.primal_mask, self.dual_mask):
            view.show(
                "surface",
                poly.copy(),
                color="#f0f0f0",
                show_edges=True,
                edge_color="#b0b0b0",
                pickable=True,
            )

    def _first_vertex(self) -> int:
        """An internal vertex of odd valence if any (eq. 2 is the interesting case), else 0."""
        mesh = self.document.mesh
        k = mesh.vertex_valence[mesh.internal_vertices]
        odd = mesh.internal_vertices[k % 2 == 1]
        return int(odd[0]) if odd.size else 0

    def residuals(self) -> Theorem1Residuals:
        """Theorem 1 at every internal vertex for the current start (cached per mesh)."""
        start = self.start
        if start not in self._residuals:
            self._residuals[start] = theorem1_residuals(self.document.mesh, start=start)
        return self._residuals[start]

    # ------------------------------------------------------------------ selection
    def _spin_changed(self, value: int) -> None:
        self.select_vertex(value)

    def select_vertex(self, vertex: int, zoom: bool | None = None) -> None:
        """Inspect ``vertex`` (the pick handler); ``zoom=None`` follows "Zoom to each pick"."""
        mesh = self.document.mesh
        if mesh is None:
            return
        if not 0 <= int(vertex) < mesh.n_vertices:
            self._error(f"vertex {vertex} is outside 0..{mesh.n_vertices - 1}")
            return
        if self.vertex_spin.value() != int(vertex):
            self.vertex_spin.blockSignals(True)
            self.vertex_spin.setValue(int(vertex))
            self.vertex_spin.blockSignals(False)
        self.refresh()
        if zoom or (zoom is None and self.zoom_on_pick.isChecked()):
            self.zoom_to_vertex()

    def jump(self, kind: str) -> None:
        """Select the next vertex (after the current one, cyclically) of ``kind``."""
        mesh = self.document.mesh
        if mesh is None:
            return
        k = mesh.vertex_valence
        internal = np.zeros(mesh.n_vertices, dtype=bool)
        internal[mesh.internal_vertices] = True
        wanted = {
            "odd": internal & (k % 2 == 1),
            "even": internal & (k % 2 == 0),
            "boundary": ~internal & (k > 0),
        }[kind]
        found = np.flatnonzero(wanted)
        if found.size == 0:
            self._status(f"the mesh has no {kind} vertex")
            return
        after = found[found > self.vertex_spin.value()]
        self.select_vertex(int(after[0] if after.size else found[0]))

    def refresh(self) -> None:
        """Recompute and redraw the inspected vertex (after a pick, a toggle or new points)."""
        mesh = self.document.mesh
        if mesh is None:
            return
        try:
            nb = vertex_neighbourhood(mesh, self.vertex_spin.value(), self.start)
        except MeshError as exc:
            self._error(str(exc))
            return
        self.current = nb
        self._draw_fan(nb)
        self._draw_masks(nb)
        self.readout.setText(self._readout_html(nb))
        self._refresh_visibility()

    def _status(self, message: str) -> None:
        window = self.window()
        if hasattr(window, "statusBar"):
            window.statusBar().showMessage(message, 5000)

    def _error(self, message: str) -> None:
        window = self.window()
        if hasattr(window, "show_error"):
            window.show_error("Inspector", message)

    # ------------------------------------------------------------------ drawing
    def _show_or_remove(self, view: MeshView, key: str, dataset: pv.DataSet, **kwargs) -> None:
        if dataset.n_points == 0:
            view.remove(key)
        else:
            view.show(key, dataset, **kwargs)

    def _labels(self, view: MeshView, key: str, points: pv.PolyData, colour: str, **kw) -> None:
        view.remove(key)
        if points.n_points == 0:
            return
        actor = view.plotter.add_point_labels(
            points,
            "label",
            font_size=kw.pop("font_size", 15),
            bold=True,
            text_color=kw.pop("text_color", "white"),
            shape_color=colour,
            shape_opacity=0.9,
            show_points=False,
            name=key,
            render=False,
            reset_camera=False,
            tolerance=0.01,
            **kw,
        )
        view.actors[key] = actor
        view.datasets[key] = points

    def _draw_fan(self, nb: VertexNeighbourhood) -> None:
        """Fig. 2: the fan tinted by sign, spokes and link, numbered b_i, v, w and vw."""
        mesh, view = self.document.mesh, self.main
        radius = ring_radius(mesh, nb.vertex)
        ring = ring_polydata(mesh, nb, lift=FACE_LIFT * radius)
        if ring.n_cells:
            ring.cell_data["rgb"] = _by_sign(ring.cell_data["sign"], PLUS_FACE, MINUS_FACE)
        self._show_or_remove(view, "ring", ring, scalars="rgb", rgb=True, show_edges=False)
        edges = ring_edges_polydata(mesh, nb, lift=2 * FACE_LIFT * radius)
        self._show_or_remove(view, "ring edges", edges, color="#303030", line_width=2)
        bary = barycenters_polydata(mesh, nb)
        if bary.n_points:
            bary.point_data["rgb"] = _by_sign(bary.point_data["sign"], PLUS_POINT, MINUS_POINT)
        self._show_or_remove(
            view, "barycenters", bary, scalars="rgb", rgb=True, **_SPHERES, point_size=13
        )
        sign = bary.point_data["sign"] if bary.n_points else np.zeros(0)
        for key, chosen, colour, text in (
            ("labels +", sign > 0, PLUS_POINT, "black"),
            ("labels -", sign < 0, MINUS_POINT, "white"),
        ):
            subset = point_subset(bary, chosen, ("label", "fan_slot", "face_index"))
            self._labels(view, key, subset, colour, text_color=text)
        if nb.k == 0:
            for key in ("vw", "v a2", "markers", "vertex labels"):
                view.remove(key)
            return
        lift = MARKER_LIFT * radius
        marks, names, colours = [nb.vertex, nb.w], ["v", "w = a1"], ["#000000", W_COLOUR]
        lifted = markers_polydata(mesh, marks, lift).points
        view.show("vw", segment_polydata(*lifted), color=W_COLOUR, line_width=7)
        view.actors["vw"].prop.render_lines_as_tubes = True
        if nb.internal and nb.start % nb.k:
            trap = nb.start_neighbour  # a_{1+start}: what the misplaced odd sum pairs with v
            ends = markers_polydata(mesh, [nb.vertex, trap], lift).points
            view.show("v a2", segment_polydata(*ends), color=TRAP_COLOUR, line_width=7)
            view.actors["v a2"].prop.render_lines_as_tubes = True
            marks.append(trap)
            names.append(f"a{1 + nb.start}")  # VTK labels are ASCII only
            colours.append(TRAP_COLOUR)
        else:
            view.remove("v a2")
        markers = markers_polydata(mesh, marks, lift)
        markers.point_data["label"] = np.array(names)
        markers.point_data["rgb"] = np.array([hex_to_rgb(c) for c in colours])
        self._show_or_remove(
            view, "markers", markers, scalars="rgb", rgb=True, **_SPHERES, point_size=18
        )
        self._labels(view, "vertex labels", markers, "#202020")

    def _draw_masks(self, nb: VertexNeighbourhood) -> None:
        """Fig. 8: the N_VV row of v (primal) and the N_FF rows of VF(v) (dual)."""
        mesh, v = self.document.mesh, nb.vertex
        lift = FACE_LIFT * ring_radius(mesh, v)
        centre = markers_polydata(mesh, [v], 2 * lift)
        # primal mask: v and the vertices its N_VV row reads
        fan = faces_polydata(mesh, nb.fan_faces, lift=lift)
        self._show_or_remove(self.primal_mask, "fan", fan, color=FAN_FACE, show_edges=False)
        primal = primal_mask_polydata(mesh, v, lift=2 * lift)
        self._show_or_remove(
            self.primal_mask, "mask spokes", primal, color=PRIMAL_MASK_COLOUR, line_width=5
        )
        ends = point_subset(primal, np.arange(primal.n_points) > 0, ("vertex", "weight"))
        self._show_or_remove(
            self.primal_mask,
            "mask vertices",
            ends,
            color=PRIMAL_MASK_COLOUR,
            **_SPHERES,
            point_size=15,
        )
        self.primal_mask.show("v", centre, color="black", **_SPHERES, point_size=18)
        self.primal_mask.title.setText(
            f"Primal mask (Laplacian, eq. 7): N_VV row of v = {v} reads {ends.n_points} vertices"
        )
        # dual mask: the barycenters of VF(v) and of their FF neighbours, with the dual edges
        faces = dual_mask_faces(mesh, v)
        role = (~np.isin(faces, nb.fan_faces)).astype(np.int64)
        tinted = faces_polydata(mesh, faces, role, lift=lift)
        if tinted.n_cells:
            tinted.cell_data["rgb"] = np.where(
                role[:, None] == 1, hex_to_rgb(OUTER_FACE), hex_to_rgb(FAN_FACE)
            )
        self._show_or_remove(self.dual_mask, "mask faces", tinted, scalars="rgb", rgb=True)
        dual = dual_mask_polydata(mesh, v, lift=DUAL_LIFT * lift)
        self._show_or_remove(
            self.dual_mask, "dual mask", dual, color=DUAL_MASK_COLOUR, line_width=4
        )
        barycenter = dual.point_data["role"] < 2 if dual.n_points else np.zeros(0, bool)
        nodes = point_subset(dual, barycenter, ("face_index", "role"))
        if nodes.n_points:
            nodes.point_data["rgb"] = np.where(
                np.asarray(nodes.point_data["role"])[:, None] == 1,
                hex_to_rgb(TRAP_COLOUR),
                hex_to_rgb(DUAL_MASK_COLOUR),
            )
        self._show_or_remove(
            self.dual_mask,
            "dual mask points",
            nodes,
            scalars="rgb",
            rgb=True,
            **_SPHERES,
            point_size=13,
        )
        outline = dual_face_polydata(mesh, nb, lift=DUAL_LIFT * lift)
        self._show_or_remove(self.dual_mask, "dual face", outline, color="#003f6b", line_width=2)
        self.dual_mask.show("v", centre.copy(), color="black", **_SPHERES, point_size=18)
        reach = np.unique(mesh.faces[faces]).size if faces.size else 0
        self.dual_mask.title.setText(
            f"Dual mask (eq. 8): N_FF rows of the {nb.k} faces of VF(v) read "
            f"{faces.size} barycenters ({int(role.sum())} outside), {reach} vertices"
        )

    def _refresh_visibility(self) -> None:
        labels = self.show_labels.isChecked()
        for key in ("labels +", "labels -", "vertex labels"):
            self.main.set_visible(key, labels)
        for view in self.views:
            view.render()

    # ------------------------------------------------------------------ readout
    def _readout_html(self, nb: VertexNeighbourhood) -> str:
        mesh = self.document.mesh
        v, k = nb.vertex, nb.k
        lines = [f"<b>v = {v}</b>, k = {k} faces"]
        if k == 0:
            lines.append("v belongs to no face: nothing to inspect.")
            return "<br>".join(lines)
        fan = ", ".join(
            f"f{_sub(i + 1)}={f}<sup>{'+' if s > 0 else '−'}</sup>"
            for i, (f, s) in enumerate(zip(nb.fan_faces, nb.signs, strict=True))
        )
        if not nb.internal:
            lines[0] += f" (boundary vertex, {nb.ring.size} neighbours)"
            lines.append(
                "<b>Theorem 1 does not apply</b>: v is a boundary vertex, its 1-ring is open "
                "(the theorem needs an internal vertex)."
            )
            lines.append(f"Fan VF(v): {fan}")
            lines.append(f"a{_sub(1)} = {nb.w} (first neighbour of the open fan)")
            return "<br>".join(lines)
        parity = "odd" if nb.odd else "even"
        eq = "eq. (2)" if nb.odd else "eq. (1)"
        lines[0] += f", <b>{parity}</b> → {eq}"
        lines.append(
            f'<span style="color:{W_COLOUR}"><b>w = a{_sub(1)} = {nb.w}</b></span> '
            f"(shared by f{_sub(1)} and f{_sub(k)}; edge vw in magenta)"
        )
        lines.append(f"Fan VF(v) in fan order, with signs: {fan}")
        if nb.start:
            lines.append(
                f'<span style="color:{TRAP_COLOUR}"><b>Sum started at f{_sub(1 + nb.start)}'
                "</b> (the wrong face): labels number the terms of that sum.</span>"
            )
        p = mesh.points
        if nb.odd:
            lines.append(f"3 Σ (−1)<sup>i+1</sup> b<sub>i</sub> = {_vec(nb.lhs)}")
            lines.append(f"v + 2w = {_vec(nb.target)}")
            if nb.start:
                a = nb.start_neighbour
                lines.append(
                    f"the sum gives v + 2·a{_sub(1 + nb.start)} = {_vec(p[v] + 2 * p[a])} "
                    f"(a{_sub(1 + nb.start)} = {a}), not v + 2w"
                )
        else:
            lines.append(f"Σ (−1)<sup>i</sup> b<sub>i</sub> = {_vec(nb.alternating_sum)}")
            lines.append("expected: 0 (up to the overall sign, whatever the start)")
        res = self.residuals()
        row = int(np.searchsorted(res.vertices, v))
        absolute, relative = float(res.residual[row]), float(res.relative_residual[row])
        what = "‖3Σ − v − 2w‖" if nb.odd else "‖Σ‖"
        ok = relative < 1e-12
        colour = "#1a7f37" if ok else "#b00020"
        lines.append(
            f'Theorem 1 residual {what}: <span style="color:{colour}"><b>'
            f"residual = {absolute:.3e}</b>, relative = {relative:.3e}</span> "
            "(÷ bounding-box diagonal)"
        )
        lines.append(
            f"Primal mask: {nb.ring.size} vertices (VV(v)), weight 1/{nb.ring.size} each. "
            f"Dual mask: {nb.k} faces of VF(v) and their FF neighbours."
        )
        return "<br>".join(lines)

    # ------------------------------------------------------------------ camera
    def zoom_to_vertex(self) -> None:
        """Point the (shared) camera at v along its normal, framing the masks (Fig. 8)."""
        mesh = self.document.mesh
        if mesh is None or self.current is None:
            return
        camera = self.main.plotter.camera
        pose = camera_pose(mesh, self.current.vertex, camera.up, view_angle=camera.view_angle)
        camera.focal_point = pose.focal_point
        camera.position = pose.position
        camera.up = pose.up
        camera.parallel_scale = pose.parallel_scale
        for view in self.views:
            view.plotter.renderer.ResetCameraClippingRange()
        self.cameras.render_all()

    def show_whole_mesh(self) -> None:
        self.main.reset_camera()
        self.cameras.render_all()

    # ------------------------------------------------------------------ picking
    def _install_picking(self, view: MeshView) -> None:
        picker = vtkCellPicker()
        picker.SetTolerance(1e-4)
        self._pickers[id(view)] = picker
        view.when_created(lambda: self._observe_clicks(view))

    def _observe_clicks(self, view: MeshView) -> None:
        iren = view.plotter.iren
        iren.add_observer("LeftButtonPressEvent", lambda *_: self._on_press(view))
        iren.add_observer("LeftButtonReleaseEvent", lambda *_: self._on_release(view))

    def _on_press(self, view: MeshView) -> None:
        self._press[id(view)] = tuple(view.plotter.iren.interactor.GetEventPosition())

    def _on_release(self, view: MeshView) -> None:
        start = self._press.pop(id(view), None)
        x, y = view.plotter.iren.interactor.GetEventPosition()
        if start is None or max(abs(x - start[0]), abs(y - start[1])) > CLICK_TOLERANCE:
            return  # a drag (rotation), not a click
        vertex = self.pick_vertex(view, x, y)
        if vertex is not None:
            self.select_vertex(vertex)

    def pick_vertex(self, view: MeshView, x: int, y: int) -> int | None:
        """The mesh vertex nearest to the surface point under display pixel ``(x, y)``."""
        mesh = self.document.mesh
        surface = view.actors.get("surface")
        if mesh is None or surface is None:
            return None
        picker = self._pickers[id(view)]
        picker.InitializePickList()
        picker.AddPickList(surface)
        picker.PickFromListOn()
        if not picker.Pick(x, y, 0, view.plotter.renderer) or picker.GetCellId() < 0:
            return None
        face = mesh.faces[picker.GetCellId()]
        hit = np.array(picker.GetPickPosition())
        return int(face[np.argmin(np.linalg.norm(mesh.points[face] - hit, axis=1))])

    # ------------------------------------------------------------------ export
    def plot_data(self) -> dict[str, list]:
        nb = self.current
        if nb is None or nb.k == 0:
            return {}
        return {
            "fan_slot": list(range(nb.k)),
            "paper_index": [i + 1 for i in range(nb.k)],
            "face": nb.fan_faces.tolist(),
            "term": nb.term.tolist(),
            "sign": nb.signs.tolist(),
            "b_x": nb.barycenters[:, 0].tolist(),
            "b_y": nb.barycenters[:, 1].tolist(),
            "b_z": nb.barycenters[:, 2].tolist(),
        }
