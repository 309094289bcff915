"""The library leaves the process as it found it: importing ``mesh_duality.app`` (and its
command line, and the window's modules) sets no environment variable and puts no stand-in
into ``sys.modules`` or importer into ``sys.meta_path``: every other library's module and
importer there is the one a plain import of it gives. Nothing of ours sets QT_API: qtpy
takes PySide6 because the window imported it first. And app._compat's switch, by name."""

from __future__ import annotations

import json
import os

import pytest

from tests.cli_process import python_output

pytestmark = pytest.mark.slow

IMPORTED = """
import json, os, sys
environ, finders, before = dict(os.environ), list(sys.meta_path), dict(sys.modules)
import {modules}
print(json.dumps({{
    "environ": {{k: [environ.get(k), os.environ.get(k)]
                for k in set(environ) | set(os.environ) if environ.get(k) != os.environ.get(k)}},
    "finders": [type(f).__qualname__ for f in sys.meta_path if f not in finders],
    "replaced": sorted(n for n, m in before.items() if sys.modules.get(n) is not m),
    "new": {{n: type(m).__name__ for n, m in sys.modules.items()
            if n not in before and not n.startswith("mesh_duality")}},
}}))
"""
PLAIN = """
import importlib, json, sys
names = {names!r}
finders = list(sys.meta_path)
for name in names:  # in the order the first process imported them
    if name not in sys.modules:  # (not brought in by an earlier one, as aliases are)
        try:
            importlib.import_module(name)
        except ModuleNotFoundError:  # a name a later import registers (PySide's, say)
            pass
print(json.dumps({{
    "new": {{n: type(sys.modules.get(n)).__name__ for n in names}},
    "finders": [type(f).__qualname__ for f in sys.meta_path if f not in finders],
}}))
"""


def _clean_env() -> dict[str, str]:
    return {k: v for k, v in os.environ.items() if k not in ("QT_API", "MESH_DUALITY_NO_COMPAT")}


@pytest.mark.parametrize(
    "modules",
    [
        "mesh_duality.app, mesh_duality.app.cli",
        "mesh_duality.app.gui.application, mesh_duality.app.gui.startup",
        pytest.param("mesh_duality.app.gui.main_window", marks=pytest.mark.gui),
    ],
)
def test_importing_the_application_changes_no_variable_importer_or_other_librarys_module(
    modules,
):
    """The window's modules included: the GUI's patches are applied by its entry point
    (``run_application``), never by an import. Each other library's module that the import
    brought in is, name by name, the type a plain import of that name gives in a fresh
    process (a stand-in of app._compat's would be a DeferredModule or QtNames)."""
    env = _clean_env()
    seen = json.loads(python_output(IMPORTED.format(modules=modules), env=env).splitlines()[-1])
    # qtpy itself writes back the binding it took (its own behaviour, not ours)
    environ = {k: v for k, v in seen["environ"].items() if k != "QT_API"}
    assert environ == {}
    assert seen["replaced"] == []
    if "main_window" in modules:  # the views' 3D stack: qtpy, pyvistaqt, matplotlib
        assert {"qtpy.QtWidgets", "pyvistaqt", "matplotlib"} <= set(seen["new"])
        assert seen["environ"].get("QT_API", [None, "pyside6"]) == [None, "pyside6"]
    names = list(seen["new"])
    plain = json.loads(python_output(PLAIN.format(names=names), env=env).splitlines()[-1])
    assert seen["new"] == plain["new"]
    assert seen["finders"] == plain["finders"]  # (VTK's own VTKMetaHook, say: VTK's import)


@pytest.mark.gui
@pytest.mark.parametrize("given", [None, "pyqt5"])
def test_qtpy_takes_pyside6_whatever_qt_api_says_and_nothing_of_ours_sets_it(given):
    """qtpy picks the binding imported already (PySide6, by the window) unless FORCE_QT_API
    is set; it then writes the binding it took to QT_API (in lower case). Our views import
    qtpy and leave QT_API to it: right before qtpy's import it is what the user gave."""
    env = _clean_env()
    env.pop("FORCE_QT_API", None)
    if given:
        env["QT_API"] = given
    out = python_output(
        """
        import importlib.abc, os, sys
        seen = []

        class Watch(importlib.abc.MetaPathFinder):
            def find_spec(self, name, path, target=None):
                if name == "qtpy" and not seen:
                    seen.append(os.environ.get("QT_API"))
                return None

        sys.meta_path.insert(0, Watch())
        import mesh_duality.app.gui.views
        import qtpy
        print(seen[0], qtpy.API_NAME)
        """,
        env=env,
    ).split()
    assert out == [str(given), "PySide6"]


def test_the_switch_turns_off_all_patches_or_those_named(monkeypatch):
    from mesh_duality.app._compat import enabled

    for value, expected in [
        ("", (True, True, True)),
        ("1", (False, False, False)),
        ("yes", (False, False, False)),
        ("pyvistaqt", (True, False, True)),
        ("qtpy, pyvistaqt", (True, False, False)),
        ("imports", (True, True, True)),
    ]:
        monkeypatch.setenv("MESH_DUALITY_NO_COMPAT", value)
        assert (enabled(), enabled("pyvistaqt"), enabled("qtpy")) == expected, value
    monkeypatch.setenv("MESH_DUALITY_NO_COMPAT", "imports")
    assert not enabled("imports") and enabled("pyvistaqt")


PRIVATE = {
    "pyside": "PySide6-Essentials",
    "qtpy": "QtPy",
    "pyvistaqt": "pyvistaqt",
    "numba_startup": "numba",
}
"""Each patch of app._compat that relies on another library's private names or internal
layout, and the distribution it is pinned below. (``imports`` is not here: it only defers
imports through the import system, and a stand-in imports the real module on first use.)"""


def test_an_upper_bound_exactly_where_a_patch_touches_a_private_api():
    """pyproject declares ``<X`` for a distribution iff a patch touches its private names,
    and that bound is the end of the range the patch's guard accepts."""
    import importlib
    import re
    import tomllib

    from tests.cli_process import ROOT

    dependencies = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["project"][
        "dependencies"
    ]
    bounds = {}
    for requirement in dependencies:
        name = re.match(r"[A-Za-z0-9_.-]+", requirement).group()
        upper = re.search(r"<\s*([0-9.]+)", requirement)
        if upper:
            bounds[name] = tuple(int(part) for part in upper.group(1).split("."))
    assert set(bounds) == set(PRIVATE.values())
    for module, distribution in PRIVATE.items():
        compat = importlib.import_module(f"mesh_duality.app._compat.{module}")
        assert compat.TESTED[1] == bounds[distribution], module
