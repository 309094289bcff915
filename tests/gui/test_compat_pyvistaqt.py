"""app._compat.pyvistaqt: the views' nearest blit, given only within pyvistaqt's tested
versions and when its private blit and filter name are there (the pixels it copies:
``test_view_repaint.py``)."""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.gui


@pytest.fixture
def compat():
    import mesh_duality.app.gui.views  # noqa: F401  (pyvistaqt, as the views import it)
    from mesh_duality.app._compat import pyvistaqt as compat

    return compat


def _fresh_class():
    from pyvistaqt import QtInteractor

    class Fresh(QtInteractor):
        pass

    return Fresh


def test_the_views_interactor_has_it_and_pyvistaqt_keeps_its_own(compat):
    from pyvistaqt import QtInteractor, rwi

    from mesh_duality.app.gui.views import _Interactor

    assert "_blit" in _Interactor.__dict__ and "_blit" not in QtInteractor.__dict__
    assert rwi.GL_LINEAR == 0x2601
    fresh = _fresh_class()
    assert compat.nearest_blit(fresh)
    assert not compat.nearest_blit(fresh)  # once is enough


@pytest.mark.parametrize("version", ["0.15.0", "0.12.3", "1.0"])
def test_outside_the_tested_versions_the_blit_stays_pyvistaqts(compat, monkeypatch, version):
    import pyvistaqt

    monkeypatch.setattr(pyvistaqt, "__version__", version)
    fresh = _fresh_class()
    assert not compat.nearest_blit(fresh)
    assert "_blit" not in fresh.__dict__


def test_without_the_private_names_or_switched_off_the_blit_stays_pyvistaqts(compat, monkeypatch):
    from pyvistaqt import rwi

    with monkeypatch.context() as patch:
        patch.delattr(rwi, "GL_LINEAR")
        fresh = _fresh_class()
        assert not compat.nearest_blit(fresh) and "_blit" not in fresh.__dict__
    monkeypatch.setenv("MESH_DUALITY_NO_COMPAT", "pyvistaqt")
    fresh = _fresh_class()
    assert not compat.nearest_blit(fresh) and "_blit" not in fresh.__dict__
