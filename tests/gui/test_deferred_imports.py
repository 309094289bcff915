"""The start-up's import of PyVista without matplotlib.pyplot and mypy, and their return."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.slow


def _fresh(code: str) -> str:
    """Run ``code`` in a fresh interpreter (modules imported once per process)."""
    result = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True
    )
    assert result.returncode == 0, result.stderr
    return result.stdout.strip()


def test_pyvista_imports_without_pyplot_or_mypy_and_finish_binds_the_real_pyplot():
    out = _fresh(
        """
        import importlib.util, sys
        from app.gui import deferred_imports
        mypy_installed = importlib.util.find_spec("mypy") is not None
        with deferred_imports.first_picture_imports():
            import pyvista.plotting.charts as charts
            import pyvista.plotting.colors as colors
        assert type(sys.modules["matplotlib.pyplot"]).__name__ == "DeferredModule"
        assert deferred_imports.pending() and "mypy.nodes" not in sys.modules
        assert "mypy" not in sys.modules  # absent again, not hidden any more
        assert (importlib.util.find_spec("mypy") is not None) == mypy_installed
        real = deferred_imports.finish()
        import matplotlib, matplotlib.pyplot
        assert type(real).__name__ == "module" and real.__name__ == "matplotlib.pyplot"
        assert real is sys.modules["matplotlib.pyplot"] is matplotlib.pyplot
        assert colors.plt is real and charts.plt is real  # rebound where it was bound
        assert not deferred_imports.pending() and deferred_imports.finish() is real
        print(colors.get_matplotlib_theme_cycler() == real.rcParams["axes.prop_cycle"])
        """
    )
    assert out == "True"


def test_the_stand_in_imports_pyplot_when_it_is_used_before_finish():
    out = _fresh(
        """
        import sys
        from app.gui import deferred_imports
        with deferred_imports.first_picture_imports():
            import pyvista.plotting.colors as colors
        stand_in = colors.plt
        cycler = colors.get_matplotlib_theme_cycler()  # reads plt.rcParams
        real = sys.modules["matplotlib.pyplot"]
        assert not deferred_imports.pending() and colors.plt is real
        assert stand_in.rcParams is real.rcParams  # a copy kept elsewhere still answers
        print(cycler == real.rcParams["axes.prop_cycle"], len(list(cycler)))
        """
    )
    assert out == "True 10"  # matplotlib's default cycle: ten tableau colours


def test_modules_already_imported_are_left_as_they_are():
    out = _fresh(
        """
        import sys
        import matplotlib.pyplot as plt
        from app.gui import deferred_imports
        with deferred_imports.first_picture_imports():
            import pyvista.plotting.colors as colors
        print(colors.plt is plt, deferred_imports.pending())
        """
    )
    assert out == "True False"
