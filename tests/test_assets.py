"""Shipped meshes are found in a checkout and in a wheel; a missing one is one clear error."""

from __future__ import annotations

from pathlib import Path

import pytest

import mesh_duality.app.assets as assets
from mesh_duality.app.cli import main
from mesh_duality.core.errors import MeshFileError

ROOT = Path(__file__).resolve().parent.parent


def test_the_checkout_finds_the_top_level_assets_folder():
    # this test runs from the sources: no app/_assets/ there, so assets/ next to app/
    assert not (ROOT / "app" / assets.PACKAGED).exists()
    assert assets.ASSETS_DIR == ROOT / "assets"
    assert assets.default_mesh_path() == ROOT / "assets" / "cow.off"
    # the real cow of Figs. 4 and 7: OFF header counts 2,904 vertices and 5,804 faces
    header = assets.default_mesh_path().read_text("utf-8").split()[:4]
    assert header[0] == "OFF" and header[1:3] == ["2904", "5804"]


def test_a_packaged_assets_folder_comes_first(tmp_path, monkeypatch):
    packaged = tmp_path / "app" / assets.PACKAGED
    packaged.mkdir(parents=True)
    (packaged / "cow.off").write_text("OFF\n0 0 0\n")
    monkeypatch.setattr(assets.resources, "files", lambda _pkg: tmp_path / "app")
    assert assets.find_assets_dir() == packaged


def test_a_missing_asset_is_a_file_error_naming_it_and_where_it_looked(tmp_path, monkeypatch):
    monkeypatch.setattr(assets, "ASSETS_DIR", tmp_path)
    with pytest.raises(MeshFileError, match=r"'cow\.off' is missing .*looked in") as caught:
        assets.default_mesh_path()
    assert str(tmp_path) in str(caught.value) and "\n" not in str(caught.value)
    assert not assets.is_default_mesh(ROOT / "assets" / "cow.off")


def test_the_cli_says_one_line_when_an_asset_is_missing(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(assets, "ASSETS_DIR", tmp_path)
    code = main(["figures", "--only", "table1", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 3
    assert err.startswith("error: ") and err.count("\n") == 1
    assert "cow.off" in err and "Recursion" not in err and "internal" not in err
