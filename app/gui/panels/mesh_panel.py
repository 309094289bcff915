"""The "Mesh & dual" tab (Figs. 1, 4a–b): the primal mesh beside its dual by Table 1 class."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QCheckBox, QComboBox, QHBoxLayout, QLabel, QVBoxLayout

from ....core.table1 import valence_class
from ...lessons.loader import MESH_TOGGLES
from ...scene.dual import dual_edges_polydata, dual_polydata
from ...scene.palette import OUTLINE_ON_DARK, PALETTES, PAPER_PALETTE, legend_html
from ...scene.primal import boundary_polydata, normals_polydata, primal_polydata, vertices_polydata
from ...schema import Bool, Choice, Table
from ..back_faces import HiddenSide, hidden_side
from .base import Panel, ResultMesh

PROXIES_DELAY_MS = 100
"""How long after a large mesh's dual is drawn its views' proxies start being built."""
DUAL_POLL_MS = 20
"""How often a large mesh's first picture looks whether its dual is built."""
EDGES_OFF_FACES = 30_000
"""Above this many faces the edges and dual outlines start off (the toggles bring them
back): in a view of ~800 × 650 pixels a triangle of a larger mesh covers a few pixels, and
its edges paint the surface grey (a 75k-face bunny was all wire). MeshLab and Polyscope
draw no wireframe by default; the paper's meshes (the cow: 5,804 faces) keep theirs."""


class MeshPanel(Panel):
    """Primal view (edges, vertices, normals, boundary) and dual view (Table 1 colours)."""

    title = "Mesh && dual"
    edges_off_faces = EDGES_OFF_FACES

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.primal = self.add_view("Primal mesh M")
        self.dual_view = self.add_view("Dual mesh M' coloured by Table 1")
        controls = QHBoxLayout()
        self.show_edges = QCheckBox("Edges")
        self.show_edges.setChecked(True)
        self.show_vertices = QCheckBox("Vertices")
        self.show_normals = QCheckBox("Normals")
        self.show_boundary = QCheckBox("Boundary")
        self.show_boundary.setChecked(True)
        self.show_dual_edges = QCheckBox("Dual edges")
        self.show_dual_edges.setChecked(True)
        self.overlay = QCheckBox("Dual graph on primal (Fig. 1)")
        self.palette = QComboBox()
        self.palette.addItems(list(PALETTES))
        for box in (
            self.show_edges,
            self.show_vertices,
            self.show_normals,
            self.show_boundary,
            self.show_dual_edges,
            self.overlay,
        ):
            controls.addWidget(box)
            box.toggled.connect(lambda _checked: self.refresh_visibility())
        controls.addStretch(1)
        controls.addWidget(QLabel("Palette"))
        controls.addWidget(self.palette)
        self.palette.currentTextChanged.connect(lambda _: self.on_mesh_changed())
        views = QHBoxLayout()
        views.addWidget(self.primal, 1)
        views.addWidget(self.dual_view, 1)
        self.legend = QLabel()
        self.legend.setObjectName("table1Legend")
        self.controls = controls
        """The control row (the vertex editor adds its toggle here)."""
        layout = QVBoxLayout(self)
        layout.addLayout(controls)
        layout.addLayout(views, 1)
        layout.addWidget(self.legend)
        self._dual_generation = 0
        self._edges_before_dense: tuple[bool, bool] | None = None
        """The edge toggles as they were before a dense mesh turned them off (given back
        for the next sparse mesh), or None when the toggles are the user's own."""
        for box in (self.show_edges, self.show_dual_edges):
            box.clicked.connect(self._edges_chosen)  # (clicked: the user, not setChecked)

    @property
    def current_palette(self) -> dict[str, str]:
        return PALETTES[self.palette.currentText()]

    def on_geometry_changed(self) -> None:
        """Moved points (vertex editing): update the datasets in place, keep the camera."""
        self.on_mesh_changed(rebuild=False)

    def _edges_for_density(self) -> None:
        """Edges and dual outlines off for a dense mesh (they would paint its surface grey,
        as MeshLab and ParaView know: the toggles turn them back on), and back as they were
        for the next sparse one, unless the user has chosen them since."""
        boxes = (self.show_edges, self.show_dual_edges)
        if self.dense():
            if self._edges_before_dense is None:
                self._edges_before_dense = (boxes[0].isChecked(), boxes[1].isChecked())
            states: tuple[bool, bool] = (False, False)
        elif self._edges_before_dense is not None:
            states, self._edges_before_dense = self._edges_before_dense, None
        else:
            return
        for box, state in zip(boxes, states, strict=True):
            box.blockSignals(True)
            box.setChecked(state)
            box.blockSignals(False)

    def _edges_chosen(self) -> None:
        self._edges_before_dense = None  # the user's choice from now on

    def dense(self) -> bool:
        """Whether the mesh has more faces than :attr:`edges_off_faces` (or is large: above
        the level-of-detail threshold): its edges would hide its surface."""
        mesh = self.document.mesh
        return mesh is not None and (mesh.n_faces > self.edges_off_faces or self.large())

    def _hidden_side(self) -> HiddenSide | None:
        """The faces the views cull (:mod:`app.gui.back_faces`): large closed meshes only."""
        return hidden_side(self.document.mesh) if self.large() else None

    def on_mesh_changed(self, rebuild: bool = True) -> None:
        # the dual is read only once the primal is on screen: on a large mesh at start-up
        # it may still be being built in a thread
        mesh = self.document.mesh
        self._dual_generation += 1  # a dual still to come for an older mesh is dropped
        if rebuild:
            for view in (self.primal, self.dual_view):
                view.clear()
        if mesh is None:
            return
        if rebuild:
            self._edges_for_density()
        prebuilt = self.document.take_dataset("surface") if rebuild else None
        surface = self.primal.show(
            "surface",
            prebuilt if prebuilt is not None else primal_polydata(mesh),
            color="lightgray",
            show_edges=True,
            edge_color="#555555",
            smooth_shading=False,
        )
        self.cameras.culling.set(self.primal.plotter.renderer, surface, self._hidden_side())
        self._show_overlays()
        if rebuild and self.large():
            # the primal on screen first (a render of seconds in software OpenGL), the
            # dual in the next turn of the event loop, so the window answers in between
            self.refresh_visibility(render=False)
            self.primal.reset_camera()
            self.primal.render()
            generation = self._dual_generation
            QTimer.singleShot(10, lambda: self._show_dual_later(generation))
            return
        self._show_dual()
        self.refresh_visibility(render=not rebuild)  # a drag re-renders only these two views
        if rebuild:
            self.primal.reset_camera()
            self.cameras.render_all()  # once: every linked view has the new camera

    def dual_pending(self) -> bool:
        """Whether the dual view still waits for the dual of the mesh shown (large meshes)."""
        return self.document.mesh is not None and "dual faces" not in self.dual_view.actors

    def prepare_proxies(self) -> None:
        """Not while a large mesh's first picture is still being drawn: the proxies'
        pool thread would take a core from the software renderer (its two threads) and
        from the thread building the dual. They follow the dual's picture."""
        if not self.dual_pending():
            super().prepare_proxies()

    def _show_dual_later(self, generation: int) -> None:
        """The dual of a large mesh once its thread has built it (and its dataset): the
        event loop runs meanwhile, and is never held waiting for the thread."""
        document = self.document
        if generation != self._dual_generation or document.mesh is None:
            return
        if not document.dual_ready() or document.dataset_pending("dual faces"):
            QTimer.singleShot(DUAL_POLL_MS, lambda: self._show_dual_later(generation))
            return
        self._show_dual()
        self.refresh_visibility(render=False)
        self.dual_view.render()
        # after the window has shown the frame (its repaint is a posted event)
        QTimer.singleShot(PROXIES_DELAY_MS, self.prepare_proxies)

    def _show_dual(self) -> None:
        dual = self.document.dual
        self.legend.setText(legend_html(dual.class_counts, self.current_palette))
        poly = None
        if self.current_palette == PAPER_PALETTE:  # (the palette a worker builds it in)
            poly = self.document.take_dataset("dual faces")
        if poly is None:
            poly = dual_polydata(dual, self.current_palette, corners=True)  # (drawn faster)
        faces = self.dual_view.show(
            "dual faces",
            poly,
            scalars="rgb",
            rgb=True,
            show_edges=not self.dense(),
            edge_color=OUTLINE_ON_DARK,
            line_width=3,
            point_size=9,
            render_points_as_spheres=True,
            render_lines_as_tubes=False,
        )
        # the dual's polygons turn as the primal's faces (a closed mesh has a closed dual)
        self.cameras.culling.set(self.dual_view.plotter.renderer, faces, self._hidden_side())
        if self.show_dual_edges.isChecked():
            self.dual_view.show(
                "dual edges", dual_edges_polydata(dual), color="#444444", line_width=1
            )
        else:
            self.dual_view.remove("dual edges")  # built when first switched on

    def result_mesh(self) -> ResultMesh | None:
        mesh = self.document.mesh
        if mesh is None:
            return None
        k = mesh.vertex_valence
        return ResultMesh(
            "mesh",
            np.asarray(mesh.points),
            np.asarray(mesh.faces),
            point_data={"valence": k, "table1_class": valence_class(k)},
        )

    _TOGGLES = MESH_TOGGLES

    STATE_SCHEMA = Table(
        {**dict.fromkeys(_TOGGLES, Bool()), "palette": Choice(tuple(PALETTES))},
        what="a table of the Mesh & dual tab's parameters",
    )

    def get_state(self) -> dict:
        state = {name: getattr(self, name).isChecked() for name in self._TOGGLES}
        state["palette"] = self.palette.currentText()
        return state

    def set_state(self, state: dict) -> None:
        for name in self._TOGGLES:
            if name in state:
                getattr(self, name).setChecked(bool(state[name]))
        if state.get("palette") in PALETTES:
            self.palette.setCurrentText(state["palette"])

    def _overlays(self) -> dict[str, tuple[QCheckBox, object]]:
        """Primal overlays by key: their toggle and a builder of their dataset and style."""
        mesh, document = self.document.mesh, self.document
        return {
            "vertices": (
                self.show_vertices,
                lambda: (vertices_polydata(mesh), {"color": "black", "point_size": 4,
                                                   "render_points_as_spheres": True}),
            ),
            "normals": (
                self.show_normals,
                lambda: (normals_polydata(mesh), {"color": "#1f77b4", "line_width": 1}),
            ),
            "boundary": (
                self.show_boundary,
                lambda: (boundary_polydata(mesh), {"color": "#d62728", "line_width": 4}),
            ),
            "dual graph": (
                self.overlay,
                lambda: (dual_edges_polydata(document.dual),
                         {"color": "#2ca02c", "line_width": 2}),
            ),
        }  # fmt: skip

    def _show_overlays(self) -> None:
        """Build (or update in place) the overlays that are switched on; drop the others,
        which are built when first switched on: on a 10⁶-face mesh the normals and the
        dual graph alone are millions of segments nobody asked to see."""
        for key, (toggle, build) in self._overlays().items():
            if toggle.isChecked():
                dataset, style = build()
                self.primal.show(key, dataset, **style)
            else:
                self.primal.remove(key)

    def refresh_visibility(self, render: bool = True) -> None:
        mesh = self.document.mesh
        if mesh is not None:
            for key, (toggle, build) in self._overlays().items():
                if toggle.isChecked() and key not in self.primal.actors:
                    dataset, style = build()
                    self.primal.show(key, dataset, **style)
                self.primal.set_visible(key, toggle.isChecked())
            if self.show_dual_edges.isChecked() and "dual edges" not in self.dual_view.actors:
                self.dual_view.show(
                    "dual edges",
                    dual_edges_polydata(self.document.dual),
                    color="#444444",
                    line_width=1,
                )
        surface = self.primal.actors.get("surface")
        if surface is not None:
            surface.prop.show_edges = self.show_edges.isChecked()
        self.dual_view.set_visible("dual edges", self.show_dual_edges.isChecked())
        if render:
            self.primal.render()
            self.dual_view.render()
