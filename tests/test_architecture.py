"""core never imports Qt, VTK, pyvista or plotting (the layers of docs/architecture.md)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

FORBIDDEN = (
    "PySide6",
    "PyQt5",
    "PyQt6",
    "qtpy",
    "pyvista",
    "pyvistaqt",
    "vtk",
    "vtkmodules",
    "matplotlib",
)
CORE = Path(__file__).resolve().parent.parent / "core"


def test_core_sources_import_no_gui_or_vtk_module():
    offenders = []
    for path in sorted(CORE.rglob("*.py")):
        tree = ast.parse(path.read_text("utf-8"), filename=str(path))
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names = [node.module]
            offenders += [f"{path.name}: {n}" for n in names if n.split(".")[0] in FORBIDDEN]
    assert offenders == []


def test_importing_all_of_core_loads_no_gui_or_vtk_module():
    code = (
        "import sys, pkgutil, importlib, core\n"
        "for m in pkgutil.walk_packages(core.__path__, 'core.'):\n"
        "    importlib.import_module(m.name)\n"
        f"bad = [m for m in sys.modules if m.split('.')[0] in {FORBIDDEN!r}]\n"
        "print(','.join(sorted(bad)))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, encoding="utf-8", check=True
    )
    assert out.stdout.strip() == ""


APP = CORE.parent / "app"
DATASET_BUILDERS = {"PolyData", "UnstructuredGrid", "from_regular_faces", "from_irregular_faces"}


def test_the_gui_builds_no_dataset_of_its_own():
    """PolyData is built in app.scene only (docs/architecture.md): a panel binds widgets to
    the scene's builders, so the headless figures and the window draw the same data."""
    found = []
    for path in sorted((APP / "gui").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Call):
                func = node.func
                name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
                if name in DATASET_BUILDERS:
                    found.append(f"{path.relative_to(APP)}:{node.lineno} {name}(...)")
    assert found == []
