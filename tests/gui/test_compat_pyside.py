"""PySide's per-import scan, swapped for a file read (app._compat.pyside): the same
answers as PySide's own, and ``from __feature__ import`` still works.

Each case runs in a fresh interpreter: the scan is process-wide state."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def run(code: str, tmp_path: Path) -> dict:
    out = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        cwd=tmp_path,
        env={"PYTHONPATH": f"{ROOT}:{tmp_path}", "PATH": "/usr/bin:/bin"},
        capture_output=True,
        text=True,
        encoding="utf-8",
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.splitlines()[-1])


@pytest.fixture
def modules(tmp_path: Path) -> Path:
    (tmp_path / "mentions_qt.py").write_text("# drawn with PySide6 widgets\nVALUE = 1\n")
    (tmp_path / "plain.py").write_text("VALUE = 2\n")
    (tmp_path / "snake.py").write_text(
        "from __feature__ import snake_case  # noqa\n"
        "from PySide6.QtCore import QObject\n"
        "o = QObject()\n"
        "o.set_object_name('named')\n"
        "NAME = o.object_name()\n"
    )
    return tmp_path


def test_the_scan_answers_as_pysides_own_on_the_applications_imports(tmp_path):
    code = """
        import json, sys
        import PySide6.QtCore
        from mesh_duality.app._compat import pyside
        swapped = {swap} and pyside.lighten()
        import pyvista, mesh_duality.app.gui.startup, mentions_qt, plain
        feature = sys.modules["shibokensupport.feature"]
        print(json.dumps({{"swapped": swapped, "table": dict(feature.pyside_feature_dict)}}))
        """
    (tmp_path / "mentions_qt.py").write_text("import PySide6\n")
    (tmp_path / "plain.py").write_text("VALUE = 2\n")
    own = run(code.format(swap=False), tmp_path)
    light = run(code.format(swap=True), tmp_path)
    assert light["swapped"] is True and own["swapped"] is False
    assert len(own["table"]) > 200  # VTK, PyVista, numpy, matplotlib's base (248 at the floors)
    assert light["table"] == own["table"]
    assert own["table"]["mentions_qt"] == 0 and own["table"]["plain"] == -1


def test_modules_are_marked_by_whether_their_source_mentions_pyside(modules):
    table = run(
        """
        import json, sys
        import PySide6.QtCore
        from mesh_duality.app._compat import pyside
        assert pyside.lighten()
        assert not pyside.lighten()  # once is enough
        import mentions_qt, plain, _bz2
        assert _bz2.__file__.endswith(".so")
        table = sys.modules["shibokensupport.feature"].pyside_feature_dict
        print(json.dumps({n: table[n] for n in ("mentions_qt", "plain", "_bz2")}))
        """,
        modules,
    )
    # PySide's rule: 0 ("uses PySide, no feature yet") when the source says PySide6,
    # -1 ("ignore in switching") otherwise, and for a compiled module (no source)
    assert table == {"mentions_qt": 0, "plain": -1, "_bz2": -1}


def test_a_module_can_still_select_a_pyside_feature(modules):
    result = run(
        """
        import json
        import PySide6.QtCore
        from mesh_duality.app._compat import pyside
        assert pyside.lighten()
        import snake
        print(json.dumps({"name": snake.NAME}))
        """,
        modules,
    )
    assert result == {"name": "named"}


def test_outside_the_tested_versions_pysides_own_scan_stays(tmp_path):
    result = run(
        """
        import json, sys
        import PySide6, PySide6.QtCore
        from mesh_duality.app._compat import pyside
        feature = sys.modules["shibokensupport.feature"]
        own = feature._mod_uses_pyside
        real = PySide6.__version__
        swapped = []
        for fake in ("6.13.0", "6.5.3", "7.0"):
            PySide6.__version__ = fake
            swapped.append(pyside.lighten())
        unchanged = feature._mod_uses_pyside is own
        PySide6.__version__ = real
        print(json.dumps({"swapped": swapped, "unchanged": unchanged,
                          "in range": pyside.lighten()}))
        """,
        tmp_path,
    )
    assert result == {"swapped": [False, False, False], "unchanged": True, "in range": True}


def test_switched_off_or_without_the_private_scan_nothing_is_swapped(tmp_path):
    result = run(
        """
        import json, os, sys, types
        import PySide6.QtCore
        from mesh_duality.app._compat import pyside
        os.environ["MESH_DUALITY_NO_COMPAT"] = "pyside"
        off = pyside.lighten()
        os.environ["MESH_DUALITY_NO_COMPAT"] = ""
        feature = sys.modules[pyside.FEATURE_MODULE]
        own = feature._mod_uses_pyside
        # a PySide whose feature module lacks the private name (PySide's own hook keeps
        # calling the real module's)
        sys.modules[pyside.FEATURE_MODULE] = types.ModuleType(pyside.FEATURE_MODULE)
        missing = pyside.lighten()
        sys.modules[pyside.FEATURE_MODULE] = feature
        print(json.dumps({"off": off, "missing": missing, "own": feature._mod_uses_pyside is own}))
        """,
        tmp_path,
    )
    assert result == {"off": False, "missing": False, "own": True}
