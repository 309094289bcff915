"""Shared fixtures (meshes with known answers) and the ``gui`` marker of tests/gui."""

from __future__ import annotations

from pathlib import Path

import pytest

from mesh_duality.core import generators

GUI_TESTS = Path(__file__).resolve().parent / "gui"


def pytest_collection_modifyitems(config, items):
    """Mark every test under tests/gui ``gui``, so ``-m "not gui"`` runs every other test.

    (A ``pytestmark`` in a conftest marks nothing: only test modules' own marks count.)
    """
    for item in items:
        if GUI_TESTS in Path(str(item.path)).resolve().parents:
            item.add_marker(pytest.mark.gui)


@pytest.fixture(scope="session")
def icosahedron():
    return generators.icosahedron()


@pytest.fixture(scope="session")
def flipped_sphere():
    """An irregular closed genus-0 mesh: icosphere level 3 with 8 % random edge flips."""
    return generators.random_edge_flips(generators.icosphere(3), 0.08, seed=3)


@pytest.fixture(scope="session")
def flipped_torus():
    return generators.random_edge_flips(generators.uv_torus(30, 14), 0.08, seed=5)


@pytest.fixture(scope="session")
def grid_disc():
    return generators.grid(8, 6, pattern="alternating")


@pytest.fixture(autouse=True, scope="session")
def _one_copy_of_the_project():
    """The project is imported by its installed names only: a module loaded as top-level
    ``core`` or ``app`` (the checkout's folders, on ``sys.path`` under pytest) would be a
    second copy whose classes are not the installed ones."""
    yield
    import sys

    strays = sorted(m for m in sys.modules if m.split(".")[0] in ("core", "app"))
    assert not strays, f"imported outside mesh_duality: {strays[:5]}"
