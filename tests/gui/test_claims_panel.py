"""The Claims tab: verdicts measured live on the document's mesh, λ/μ, clicks to other tabs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QColor

from mesh_duality.core import generators

MANIFEST = json.loads(
    (Path(__file__).resolve().parents[2] / "assets" / "manifest.json").read_text("utf-8")
)
COW = next(m for m in MANIFEST["meshes"] if m["file"] == "cow.off")


@pytest.fixture
def panel(window, wait_jobs):
    from mesh_duality.app.gui.panels.claims_panel import ClaimsPanel

    panel = window.panel(ClaimsPanel)
    window.tabs.setCurrentWidget(panel)
    wait_jobs(window)
    assert panel.results, panel.status.text()
    return panel


def _row_verdict(panel, claim_id):
    row = panel.row_of(claim_id)
    item = panel.table.item(row, 1)
    return item.text(), item.background().color()


def test_every_claim_has_a_row_with_its_verdict_and_numbers(panel):
    from mesh_duality.app.gui.panels.claims_panel import VERDICT_COLOURS, VERDICT_TEXT
    from mesh_duality.core.claims import CLAIMS

    assert panel.table.rowCount() == len(CLAIMS)
    for row, claim in enumerate(CLAIMS):
        result = panel.results[claim.id]
        text, colour = _row_verdict(panel, claim.id)
        assert text == VERDICT_TEXT[result.verdict]
        assert colour == QColor(VERDICT_COLOURS[result.verdict][1])
        assert panel.table.item(row, 2).text() == claim.statement
        assert panel.table.item(row, 3).text() == result.summary
        assert json.loads(panel.table.item(row, 3).toolTip()) == json.loads(
            json.dumps(result.evidence, default=str)
        )


def test_cow_verdicts_match_what_is_known_of_the_cow(window, panel):
    mesh = window.document.mesh
    r = panel.results
    # the cow has odd–odd internal edges (counted when the asset was chosen)
    assert r["eq4_seed"].evidence["odd_odd_internal_edges"] == COW["odd_odd_internal_edges"]
    assert r["eq4_seed"].verdict == "holds" and r["theorem2_condition"].verdict == "holds"
    assert r["genus_invariance"].evidence["chi_dual"] == 2 - 2 * COW["genus"]
    # closed: N_FF and N_VV both have 2 nE non-zeros
    assert (
        r["nff_storage"].evidence["nnz_ff"]
        == 2 * mesh.n_edges
        == r["nff_storage"].evidence["nnz_vv"]
    )
    assert r["nff_storage"].verdict == "fails"
    assert r["taubin_rule"].verdict == "fails" and r["g_bound"].verdict == "fails"
    assert "5804" in panel.status.text() and "fail" in panel.status.text()


def test_a_new_mesh_is_measured_again(window, panel, wait_jobs):
    window.document.set_mesh(generators.icosphere(2))
    wait_jobs(window)
    assert panel.results["theorem2_condition"].evidence["internal_vertices"] == 162
    assert _row_verdict(panel, "theorem2_condition")[0] == "fails"
    assert _row_verdict(panel, "eq4_seed")[0] == "fails"
    assert _row_verdict(panel, "noise_growth_ek")[0] == "not applicable"


def test_the_tab_measures_only_once_shown(window, wait_jobs):
    from mesh_duality.app.gui.panels.claims_panel import ClaimsPanel
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    panel = window.panel(ClaimsPanel)
    window.tabs.setCurrentWidget(window.panel(MeshPanel))
    window.document.set_mesh(generators.octahedron())
    wait_jobs(window)
    assert panel.results == {}
    window.tabs.setCurrentWidget(panel)
    wait_jobs(window)
    assert panel.results["lsq_approximate"].evidence["kernel_dimension"] == 2


def test_lambda_and_mu_recheck_the_parameter_claims(window, panel, wait_jobs):
    before = panel.results["theorem1"]
    panel.set_parameters(0.6307, -0.6732)
    # Taubin's rules and g are plain arithmetic: at once
    assert _row_verdict(panel, "taubin_rule")[0] == "holds"
    assert panel.results["g_bound"].evidence["g"] == pytest.approx(
        1 + (0.6307 - 0.6732) ** 2 / (4 * 0.6307 * 0.6732)
    )
    wait_jobs(window)
    gap = panel.results["dual_taubin_convergence"]
    assert gap.evidence["lambda"] == 0.6307 and gap.evidence["mu"] == -0.6732
    assert panel.results["theorem1"] is before  # mesh claims are not measured again
    panel.mu.setValue(-0.5640)
    assert _row_verdict(panel, "taubin_rule")[0] == "fails"


def test_zero_mu_shows_an_error_and_keeps_the_verdicts(window, panel, wait_jobs):
    panel.mu.setValue(0.0)
    wait_jobs(window)
    assert window.error_dialog is not None and window.error_dialog.isVisible()
    assert "μ" in window.last_error
    assert _row_verdict(panel, "taubin_rule")[0] == "fails"


def test_clicking_a_claim_opens_the_tab_that_shows_it(window, panel, qtbot):
    from mesh_duality.app.gui.panels.inspector_panel import InspectorPanel
    from mesh_duality.app.gui.panels.reconstruction_panel import ReconstructionPanel

    row = panel.row_of("theorem2_condition")
    rect = panel.table.visualItemRect(panel.table.item(row, 0))
    qtbot.mouseClick(panel.table.viewport(), Qt.MouseButton.LeftButton, pos=rect.center())
    assert window.tabs.currentWidget() is window.panel(ReconstructionPanel)
    window.tabs.setCurrentWidget(panel)
    assert panel.show_claim("theorem1")
    assert window.tabs.currentWidget() is window.panel(InspectorPanel)


def test_a_claim_whose_tab_is_absent_changes_nothing(window, panel, monkeypatch):
    import mesh_duality.app.gui.panels.claims_panel as claims_panel

    monkeypatch.setitem(
        claims_panel.VIEW_MODULES, "noise", "mesh_duality.app.gui.panels.no_such_panel"
    )
    assert not panel.show_claim("noise_growth_ek")
    assert window.tabs.currentWidget() is panel


def test_selecting_a_claim_shows_every_number_behind_it(panel):
    row = panel.row_of("nff_storage")
    panel.table.setCurrentCell(row, 2)
    text = panel.details.toPlainText()
    evidence = panel.results["nff_storage"].evidence
    assert "nnz_ff" in text and str(evidence["nnz_ff"]) in text
    assert "Inspector" in panel.show_button.text() and panel.show_button.isEnabled()


def test_claims_export_as_csv_columns(panel):
    data = panel.plot_data()
    assert len(data["claim"]) == panel.table.rowCount()
    assert data["verdict"][data["claim"].index("taubin_rule")] == "fails"


def test_no_mu_box_takes_a_positive_value_and_no_lambda_box_a_negative_one(window):
    """Issue 32, defect 5: the Claims tab's μ box took 2.0 (then "μ must be <= 0" at every
    check); every tab's λ and μ boxes keep λ > 0 and μ <= 0."""
    from PySide6.QtWidgets import QDoubleSpinBox

    from mesh_duality.app.gui.panels.claims_panel import ClaimsPanel

    claims = window.panel(ClaimsPanel)
    claims.mu.setValue(2.0)
    claims.lam.setValue(-1.0)
    assert claims.mu.value() == 0.0 and claims.lam.value() > 0
    found = 0
    for panel in window.panels:
        for name in ("mu", "lam"):
            box = getattr(panel, name, None)
            if box is None:
                continue
            spin = box if isinstance(box, QDoubleSpinBox) else box.spin
            found += 1
            if name == "mu":
                assert spin.maximum() <= 0.0, type(panel).__name__
            else:
                assert spin.minimum() > 0.0, type(panel).__name__
    assert found >= 4  # Claims and Smoothing, λ and μ each
    assert window.last_error is None
