"""The "Claims" tab: every claim of the paper measured live on the current mesh.

One row per entry of :data:`core.claims.CLAIMS`: the claim, its verdict on this mesh
(holds / fails / not applicable, coloured), the paper's statement and the numbers measured.
The checks run in the task runner whenever the mesh changes (while the tab is shown, else
when it is next shown). λ and μ re-check the three claims of Sec. 5 only: Taubin's rules
and |g| < 1 at once (arithmetic), the measured dual–Taubin gap in the background.

Clicking a claim's name (first column), double-clicking a row or "Show in tab" switches to
the tab that shows the claim (:data:`app.claim_views.CLAIM_VIEWS`); a tab that does not
exist is left alone.
"""

from __future__ import annotations

import html
import json
import traceback

from PySide6.QtCore import Qt
from PySide6.QtGui import QBrush, QColor, QFont
from PySide6.QtWidgets import (
    QAbstractItemView,
    QDoubleSpinBox,
    QHBoxLayout,
    QHeaderView,
    QLabel,
    QPushButton,
    QSplitter,
    QTableWidget,
    QTableWidgetItem,
    QTextBrowser,
    QVBoxLayout,
    QWidget,
)

from ....core.claims import (
    CLAIMS,
    PARAMETER_CLAIM_IDS,
    ClaimResult,
    check_claims,
    verdict_counts,
)
from ....core.errors import MeshError
from ....core.smoothing.methods import PAPER_LAMBDA, PAPER_MU, TAUBIN_LAMBDA, TAUBIN_MU
from ...claim_views import claim_view
from ...schema import Float, Table
from ..guard import qt_virtual
from .base import Panel

TASK_KEY = "claims"
GAP_KEY = "claims (λ, μ)"
FAST_PARAMETER_IDS = ("taubin_rule", "g_bound")
"""λ, μ claims that are plain arithmetic: re-checked on the GUI thread."""

COLUMNS = ("Claim", "Verdict", "The paper says", "Measured on this mesh")
VERDICT_TEXT = {"holds": "holds", "fails": "fails", "not_applicable": "not applicable"}
VERDICT_COLOURS = {
    "holds": ("#1b5e20", "#d7efd8"),
    "fails": ("#9b1c1c", "#f8d3d3"),
    "not_applicable": ("#4d4d4d", "#e6e6e6"),
    "pending": ("#6b6b6b", "#f4f4f4"),
}
"""(text, background) of each verdict cell."""
VIEW_MODULES = {
    "mesh": "mesh_duality.app.gui.panels.mesh_panel",
    "reconstruction": "mesh_duality.app.gui.panels.reconstruction_panel",
    "noise": "mesh_duality.app.gui.panels.noise_panel",
    "smoothing": "mesh_duality.app.gui.panels.smoothing_panel",
    "inspector": "mesh_duality.app.gui.panels.inspector_panel",
}
LAMBDA_MIN, LAMBDA_MAX = 1e-4, 2.0
MU_MIN = -2.0
"""The λ and μ boxes: λ > 0 and μ ≤ 0, as core.smoothing.methods requires (a μ box that
let 2.0 through gave a "μ must be <= 0" dialog at every step; issue 32)."""
VIEW_NAMES = {
    "mesh": "Mesh & dual",
    "reconstruction": "Reconstruction",
    "noise": "Noise",
    "smoothing": "Smoothing",
    "inspector": "Inspector",
}


def _value_text(value) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if value is None:
        return "—"
    return html.escape(str(value))


class ClaimsPanel(Panel):
    """The registry of claims, measured on the document's mesh with the chosen λ, μ."""

    title = "Claims"

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.results: dict[str, ClaimResult] = {}
        self.last_error: str | None = None
        self._stale = True
        self._pending: set[str] = set()
        self._build()

    # ------------------------------------------------------------------ widgets
    def _spin(self, value: float, tooltip: str, minimum: float, maximum: float) -> QDoubleSpinBox:
        spin = QDoubleSpinBox()
        spin.setDecimals(4)
        spin.setRange(minimum, maximum)
        spin.setSingleStep(0.01)
        spin.setValue(value)
        spin.setKeyboardTracking(False)
        spin.setToolTip(tooltip)
        spin.valueChanged.connect(self._parameters_changed)
        return spin

    def _build(self) -> None:
        self.lam = self._spin(PAPER_LAMBDA, "λ > 0 of Sec. 5 (paper: 0.6)", LAMBDA_MIN, LAMBDA_MAX)
        self.mu = self._spin(PAPER_MU, "μ ≤ 0 of Sec. 5 (paper: −0.5640)", MU_MIN, 0.0)
        self.paper_button = QPushButton("Paper λ, μ")
        self.paper_button.setToolTip("λ = 0.6, μ = −0.5640, as in Figs. 7, 9, 10")
        self.paper_button.clicked.connect(lambda: self.set_parameters(PAPER_LAMBDA, PAPER_MU))
        self.taubin_button = QPushButton("Taubin λ, μ")
        self.taubin_button.setToolTip("λ = 0.6307, μ = −0.6732: −μ > λ > 0, 1/λ + 1/μ ≈ 0.1")
        self.taubin_button.clicked.connect(lambda: self.set_parameters(TAUBIN_LAMBDA, TAUBIN_MU))
        self.run_button = QPushButton("Check again")
        self.run_button.setToolTip("Measure every claim on the current mesh again")
        self.run_button.clicked.connect(self.run)
        self.status = QLabel("no mesh")
        self.status.setObjectName("claimsStatus")
        self.status.setTextFormat(Qt.TextFormat.RichText)
        controls = QHBoxLayout()
        for label, spin in (("λ", self.lam), ("μ", self.mu)):
            caption = QLabel(label)
            caption.setBuddy(spin)
            controls.addWidget(caption)
            controls.addWidget(spin)
        controls.addWidget(self.paper_button)
        controls.addWidget(self.taubin_button)
        controls.addSpacing(12)
        controls.addWidget(self.run_button)
        controls.addSpacing(12)
        controls.addWidget(self.status, 1)

        self.table = QTableWidget(len(CLAIMS), len(COLUMNS))
        self.table.setObjectName("claimsTable")
        self.table.setHorizontalHeaderLabels(COLUMNS)
        self.table.verticalHeader().setVisible(False)
        self.table.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.table.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.table.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.table.setWordWrap(True)
        self.table.setAlternatingRowColors(False)
        header = self.table.horizontalHeader()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.Interactive)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.Fixed)
        header.setSectionResizeMode(2, QHeaderView.ResizeMode.Stretch)
        header.setSectionResizeMode(3, QHeaderView.ResizeMode.Stretch)
        self.table.setColumnWidth(0, 290)
        self.table.setStyleSheet(
            "QTableWidget::item:selected { background: #cfe2f6; color: black; }"
        )
        self.table.setColumnWidth(1, 118)
        bold = QFont()
        bold.setBold(True)
        for row, c in enumerate(CLAIMS):
            name = QTableWidgetItem(f"{c.title}\n{c.source}  → {VIEW_NAMES[claim_view(c.id)]}")
            name.setData(Qt.ItemDataRole.UserRole, c.id)
            name.setToolTip(f"{c.id}: click to show it in the {VIEW_NAMES[claim_view(c.id)]} tab")
            name.setForeground(QBrush(QColor("#1a4f8b")))
            self.table.setItem(row, 0, name)
            verdict = QTableWidgetItem("")
            verdict.setFont(bold)
            verdict.setTextAlignment(Qt.AlignmentFlag.AlignCenter)
            self.table.setItem(row, 1, verdict)
            self.table.setItem(row, 2, QTableWidgetItem(c.statement))
            self.table.setItem(row, 3, QTableWidgetItem(""))
            self._set_verdict(row, "pending", "…")
        self.table.cellClicked.connect(self._cell_clicked)
        self.table.cellDoubleClicked.connect(lambda row, _col: self.show_claim(self.claim_id(row)))
        self.table.currentCellChanged.connect(lambda row, *_: self._show_details(row))

        self.details = QTextBrowser()
        self.details.setObjectName("claimDetails")
        self.details.setOpenLinks(False)
        self.show_button = QPushButton("Show in tab")
        self.show_button.clicked.connect(lambda: self.show_claim(self.current_claim()))
        details_box = QWidget()
        details_layout = QVBoxLayout(details_box)
        details_layout.setContentsMargins(0, 0, 0, 0)
        details_layout.addWidget(self.details, 1)
        details_layout.addWidget(self.show_button, 0, Qt.AlignmentFlag.AlignRight)

        splitter = QSplitter(Qt.Orientation.Vertical)
        splitter.addWidget(self.table)
        splitter.addWidget(details_box)
        splitter.setStretchFactor(0, 5)
        splitter.setStretchFactor(1, 2)
        splitter.setChildrenCollapsible(False)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addLayout(controls)
        layout.addWidget(splitter, 1)
        self._fit_rows()

    # ------------------------------------------------------------------ table
    def row_of(self, claim_id: str) -> int:
        return next(i for i, c in enumerate(CLAIMS) if c.id == claim_id)

    def claim_id(self, row: int) -> str:
        return str(self.table.item(row, 0).data(Qt.ItemDataRole.UserRole))

    def current_claim(self) -> str | None:
        row = self.table.currentRow()
        return self.claim_id(row) if row >= 0 else None

    def _set_verdict(self, row: int, verdict: str, text: str | None = None) -> None:
        item = self.table.item(row, 1)
        fg, bg = VERDICT_COLOURS[verdict]
        item.setText(VERDICT_TEXT.get(verdict, verdict) if text is None else text)
        item.setForeground(QBrush(QColor(fg)))
        item.setBackground(QBrush(QColor(bg)))

    def _fill(self, ids) -> None:
        for claim_id in ids:
            result = self.results.get(claim_id)
            if result is None:
                continue
            row = self.row_of(claim_id)
            self._set_verdict(row, result.verdict)
            evidence = self.table.item(row, 3)
            evidence.setText(result.summary)
            evidence.setToolTip(json.dumps(result.evidence, indent=1, default=str))
        self._fit_rows()
        self._update_status()
        self._show_details(self.table.currentRow())

    def _fit_rows(self) -> None:
        self.table.resizeRowsToContents()

    @qt_virtual()
    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        self._fit_rows()

    def _mark_pending(self, ids) -> None:
        self._pending.update(ids)
        for claim_id in ids:
            self._set_verdict(self.row_of(claim_id), "pending", "measuring…")

    def _update_status(self) -> None:
        mesh = self.document.mesh
        if mesh is None:
            self.status.setText("no mesh")
            return
        name = self.document.file_name("this mesh")
        if not self.results:
            self.status.setText(f"measuring the claims on {html.escape(name)}…")
            return
        counts = verdict_counts(self.results)
        parts = [
            f"<b style='color:{VERDICT_COLOURS[v][0]}'>{counts[v]} {VERDICT_TEXT[v]}</b>"
            for v in ("holds", "fails", "not_applicable")
        ]
        busy = " — measuring…" if self._pending else ""
        self.status.setText(
            f"{html.escape(name)} ({mesh.n_vertices} vertices, {mesh.n_faces} faces), "
            f"λ = {self.lam.value():g}, μ = {self.mu.value():g}: " + " · ".join(parts) + busy
        )

    def _show_details(self, row: int) -> None:
        if row < 0:
            self.details.setHtml("<i>Select a claim to see every number behind its verdict.</i>")
            self.show_button.setEnabled(False)
            return
        c = CLAIMS[row]
        result = self.results.get(c.id)
        self.show_button.setEnabled(self._tab_index(claim_view(c.id)) is not None)
        self.show_button.setText(f"Show in the {VIEW_NAMES[claim_view(c.id)]} tab")
        head = (
            f"<b>{html.escape(c.title)}</b> ({html.escape(c.source)}; id <code>{c.id}</code>)"
            f"<br><i>{html.escape(c.statement)}</i>"
        )
        if result is None:
            self.details.setHtml(head + "<p>not measured yet</p>")
            return
        fg, _ = VERDICT_COLOURS[result.verdict]
        rows = "".join(
            f"<tr><td><code>{html.escape(k)}</code></td><td>{_value_text(v)}</td></tr>"
            for k, v in result.evidence.items()
        )
        self.details.setHtml(
            f"{head}<p><b style='color:{fg}'>{VERDICT_TEXT[result.verdict]}</b> — "
            f"{html.escape(result.summary)}</p><table cellspacing='0' cellpadding='2'>"
            f"{rows}</table>"
        )

    # ------------------------------------------------------------------ tabs
    def _tab_index(self, view: str) -> int | None:
        window = self.window()
        tabs = getattr(window, "tabs", None)
        module = VIEW_MODULES.get(view)
        if tabs is None or module is None:
            return None
        for i in range(tabs.count()):
            widget = tabs.widget(i)  # a tab not built yet names its panel's module
            if getattr(widget, "module", type(widget).__module__) == module:
                return i
        return None

    def show_claim(self, claim_id: str | None) -> bool:
        """Switch to the tab that shows ``claim_id``; False (and nothing) if it is absent."""
        if claim_id is None:
            return False
        index = self._tab_index(claim_view(claim_id))
        if index is None:
            return False
        self.window().tabs.setCurrentIndex(index)
        return True

    def _cell_clicked(self, row: int, column: int) -> None:
        if column == 0:
            self.show_claim(self.claim_id(row))

    # ------------------------------------------------------------------ running
    def on_mesh_changed(self) -> None:
        self.results = {}
        self.runner.cancel(TASK_KEY)
        self.runner.cancel(GAP_KEY)
        self._pending.clear()
        for row in range(len(CLAIMS)):
            self._set_verdict(row, "pending", "…")
            self.table.item(row, 3).setText("")
        self._stale = True
        if self.document.mesh is not None and self.isVisible():
            self.run()
        else:
            self._update_status()

    @qt_virtual()
    def showEvent(self, event) -> None:
        super().showEvent(event)
        if self._stale and self.document.mesh is not None:
            self.run()

    def parameters(self) -> tuple[float, float]:
        return float(self.lam.value()), float(self.mu.value())

    def set_parameters(self, lam: float, mu: float) -> None:
        """Set λ, μ at once (one re-check, not two)."""
        for spin in (self.lam, self.mu):
            spin.blockSignals(True)
        self.lam.setValue(float(lam))
        self.mu.setValue(float(mu))
        for spin in (self.lam, self.mu):
            spin.blockSignals(False)
        self._parameters_changed()

    def run(self) -> None:
        """Measure every claim on the current mesh in the background."""
        mesh = self.document.mesh
        if mesh is None:
            return
        self._stale = False
        self.runner.cancel(GAP_KEY)
        lam, mu = self.parameters()
        self._mark_pending([c.id for c in CLAIMS])
        self._update_status()

        def job(progress):
            return check_claims(mesh, lam, mu, progress=progress)

        self.runner.submit(TASK_KEY, job, self._on_done, self._on_error)

    def _on_done(self, results: dict[str, ClaimResult]) -> None:
        used = results["taubin_rule"].evidence
        # λ, μ moved while the job ran: keep the mesh claims, redo those of λ, μ
        stale = (used["lambda"], used["mu"]) != self.parameters()
        self.results.update(results)
        self._pending.difference_update(results)
        self._fill(results)
        if stale:
            self._parameters_changed()

    def _on_error(self, exc: Exception) -> None:
        self._pending.clear()
        message = str(exc) if isinstance(exc, MeshError) else f"{type(exc).__name__}: {exc}"
        self.last_error = message
        details = getattr(exc, "__traceback_text__", "") or "".join(traceback.format_exception(exc))
        self.status.setText(
            f"<span style='color:#9b1c1c'>cannot measure: {html.escape(message)}</span>"
        )
        show = getattr(self.window(), "show_error", None)
        if show is not None:
            show("Cannot measure the claims", message if isinstance(exc, MeshError) else details)

    def _parameters_changed(self, *_args) -> None:
        mesh = self.document.mesh
        if mesh is None:
            return
        if self.runner.busy(TASK_KEY) or not self.results:
            self.run()  # the full check picks up the new λ, μ
            return
        lam, mu = self.parameters()
        try:
            fast = check_claims(mesh, lam, mu, ids=FAST_PARAMETER_IDS)
        except MeshError as exc:
            self._on_error(exc)
            return
        self.results.update(fast)
        self._fill(fast)
        slow = [i for i in PARAMETER_CLAIM_IDS if i not in FAST_PARAMETER_IDS]
        self._mark_pending(slow)
        self._update_status()

        def job(progress):
            return check_claims(mesh, lam, mu, ids=slow, progress=progress)

        self.runner.submit(GAP_KEY, job, self._on_parameters_done, self._on_error)

    def _on_parameters_done(self, results: dict[str, ClaimResult]) -> None:
        self.results.update(results)
        self._pending.difference_update(results)
        self._fill(results)

    # ------------------------------------------------------------------ export, sessions
    def plot_data(self) -> dict[str, list]:
        rows = [self.results[c.id] for c in CLAIMS if c.id in self.results]
        return {
            "claim": [r.id for r in rows],
            "verdict": [r.verdict for r in rows],
            "view": [claim_view(r.id) for r in rows],
            "measured": [r.summary.replace(",", ";") for r in rows],
        }

    STATE_SCHEMA = Table(
        {"lambda": Float(0.0, LAMBDA_MAX, low_open=True), "mu": Float(MU_MIN, 0.0)},
        what="a table of the Claims tab's parameters",
    )

    def get_state(self) -> dict:
        lam, mu = self.parameters()
        return {"lambda": lam, "mu": mu}

    def set_state(self, state: dict) -> None:
        if "lambda" in state and "mu" in state:
            self.set_parameters(float(state["lambda"]), float(state["mu"]))
