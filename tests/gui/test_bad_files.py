"""Every invalid corpus file: a dialog naming the problem, and the loaded mesh stays."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

BAD = Path(__file__).resolve().parent.parent / "data" / "bad"
CORPUS = json.loads((BAD / "CORPUS.json").read_text("utf-8"))
INVALID = [entry for entry in CORPUS if not entry["valid"]]


def test_every_invalid_file_keeps_the_mesh_and_names_the_problem(window):
    mesh = window.document.mesh
    for entry in INVALID:
        assert not window.open_mesh(BAD / entry["file"]), entry["file"]
        assert window.document.mesh is mesh
        text = window.error_dialog.text()
        assert entry["keyword"].lower() in text.lower(), (entry["file"], text)
        window.error_dialog.close()
    assert "χ = 2" in window.counts_label.text()


@pytest.mark.parametrize("entry", [e for e in INVALID if e["repairable"]], ids=lambda e: e["file"])
def test_repairable_files_offer_repair_and_it_opens(window, entry):
    assert not window.open_mesh(BAD / entry["file"])
    labels = [b.text() for b in window.error_dialog.buttons()]
    assert "Repair…" in labels
    text = window.error_dialog.text()
    assert entry["keyword"].lower() in text.lower(), (entry["file"], text)  # the problem
    assert "mesh-duality repair" not in text and "core.io" not in text  # the button says it
    window.error_dialog.close()
    assert window.repair_and_open(BAD / entry["file"])
    assert window.document.mesh is not None and window.last_repair
    assert "repaired" in window.windowTitle()
