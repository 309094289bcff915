"""Dockable side panels of the main window: mesh information and the message log.

Like MeshLab's layer information and ParaView's Information and Output Messages panels:
each is a ``QDockWidget`` the user can move to any side, float or close, listed in
View → Panels, and remembered with the window state between runs.
"""

from __future__ import annotations

import time

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QDockWidget,
    QHBoxLayout,
    QHeaderView,
    QPlainTextEdit,
    QPushButton,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from ...core.table1 import CLASS_NAMES, CLASS_RANGES
from .document import Document
from .guard import qt_virtual


class InfoDock(QDockWidget):
    """The current mesh in numbers: counts, topology, size and its dual's Table 1 classes."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__("Mesh information", parent)
        self.setObjectName("infoDock")
        self.document = document
        self.table = QTableWidget(0, 2)
        self.table.setObjectName("infoTable")
        self.table.setHorizontalHeaderLabels(["Property", "Value"])
        self.table.verticalHeader().hide()
        self.table.horizontalHeader().setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        self.table.horizontalHeader().setSectionResizeMode(
            1, QHeaderView.ResizeMode.ResizeToContents
        )
        self.table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        self.table.setMinimumWidth(240)
        self.setWidget(self.table)
        self._stale = True
        document.mesh_changed.connect(self._changed)
        document.geometry_changed.connect(self._changed)

    def _changed(self) -> None:
        """Refresh now if shown; a hidden panel refreshes when it is next shown."""
        self._stale = True
        if self.isVisible():
            self.refresh()

    @qt_virtual()
    def showEvent(self, event) -> None:
        super().showEvent(event)
        if self._stale:
            self.refresh()

    def rows(self) -> list[tuple[str, str]]:
        """(property, value) pairs shown for the current mesh."""
        mesh = self.document.mesh
        if mesh is None:
            return [("mesh", "none")]
        rows = [
            ("file", self.document.file_name("(in memory)")),
            ("vertices", f"{mesh.n_vertices:,}"),
            ("edges", f"{mesh.n_edges:,}"),
            ("faces", f"{mesh.n_faces:,}"),
            ("Euler characteristic χ", str(mesh.euler_characteristic)),
            ("genus", str(mesh.genus)),
            ("boundary loops", str(mesh.n_boundary_loops)),
            ("connected components", str(mesh.n_components)),
            ("closed", "yes" if mesh.is_closed else "no"),
            ("zero-area faces", f"{mesh.zero_area_faces.shape[0]:,}"),
            ("bounding-box diagonal", f"{mesh.bounding_box_diagonal:.6g}"),
            ("mean edge length", f"{mesh.mean_edge_length:.6g}"),
        ]
        dual = self.document.dual
        if dual is not None:
            counts = dual.class_counts
            rows.append(("dual vertices (barycenters)", f"{dual.barycenters.shape[0]:,}"))
            rows += [
                (f"Table 1 {name} ({CLASS_RANGES[name]})", f"{counts.get(name, 0):,}")
                for name in CLASS_NAMES
            ]
        return rows

    def refresh(self) -> None:
        self._stale = False
        rows = self.rows()
        self.table.setRowCount(len(rows))
        for i, (name, value) in enumerate(rows):
            self.table.setItem(i, 0, QTableWidgetItem(name))
            item = QTableWidgetItem(value)
            item.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
            self.table.setItem(i, 1, item)

    def value(self, name: str) -> str | None:
        """The value shown for ``name`` (tests, and copying by hand)."""
        for i in range(self.table.rowCount()):
            if self.table.item(i, 0).text() == name:
                return self.table.item(i, 1).text()
        return None


class LogDock(QDockWidget):
    """What happened, with times: files opened, jobs finished, every error shown."""

    MAX_LINES = 2000

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__("Messages", parent)
        self.setObjectName("logDock")
        self.text = QPlainTextEdit()
        self.text.setObjectName("logText")
        self.text.setReadOnly(True)
        self.text.setMaximumBlockCount(self.MAX_LINES)
        self.text.setMinimumHeight(60)
        clear = QPushButton("Clear")
        clear.clicked.connect(self.text.clear)
        buttons = QHBoxLayout()
        buttons.addStretch(1)
        buttons.addWidget(clear)
        body = QWidget()
        layout = QVBoxLayout(body)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.text, 1)
        layout.addLayout(buttons)
        self.setWidget(body)

    def log(self, message: str, level: str = "info") -> None:
        """Append one line (``level``: info, warning or error)."""
        stamp = time.strftime("%H:%M:%S")
        tag = "" if level == "info" else f"{level.upper()}: "
        self.text.appendPlainText(f"{stamp}  {tag}{' '.join(message.split())}")
        self.scroll_to_newest()

    def scroll_to_newest(self) -> None:
        bar = self.text.verticalScrollBar()
        bar.setValue(bar.maximum())

    @qt_virtual()
    def showEvent(self, event) -> None:
        super().showEvent(event)
        self.scroll_to_newest()  # lines logged while hidden: show the latest

    def lines(self) -> list[str]:
        return self.text.toPlainText().splitlines()
