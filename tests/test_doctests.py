"""The docstring examples of every module of ``mesh_duality.core`` run and print what they
show (pyvista's habit: an example that runs cannot lie).

The modules are imported by their installed names, as a user imports them (a doctest
collected by file path would import ``core`` as a second, top-level copy).
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

from mesh_duality import core

MODULES = sorted(
    name
    for _, name, _ in pkgutil.walk_packages(core.__path__, prefix=f"{core.__name__}.")
    if ".kernels." not in name  # compiled kernels: no examples, and numba's import
)


def test_every_module_is_found():
    assert {"mesh_duality.core.mesh", "mesh_duality.core.smoothing.methods"} <= set(MODULES)


@pytest.mark.parametrize("name", [core.__name__, *MODULES])
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"
