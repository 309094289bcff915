"""The start-up's import of PyVista without matplotlib's pyplot and Agg canvas and mypy."""

from __future__ import annotations

import pytest

from tests.cli_process import python_output

pytestmark = pytest.mark.slow


def test_pyvista_imports_without_pyplot_agg_or_mypy_and_finish_binds_the_real_ones():
    out = python_output(
        """
        import importlib.util, sys
        from mesh_duality.app.gui import deferred_imports
        mypy_installed = importlib.util.find_spec("mypy") is not None
        with deferred_imports.first_picture_imports():
            import pyvista.plotting.charts as charts
            import pyvista.plotting.colors as colors
        assert type(colors.plt).__name__ == "DeferredModule" and deferred_imports.pending()
        gone = ("matplotlib.pyplot", "matplotlib.backend_bases", "mypy.nodes", "mypy")
        assert [name for name in gone if name in sys.modules] == []  # mypy not hidden now
        assert (importlib.util.find_spec("mypy") is not None) == mypy_installed
        deferred_imports.finish()
        import matplotlib, matplotlib.pyplot
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        real = sys.modules["matplotlib.pyplot"]
        assert type(real).__name__ == "module" and real is matplotlib.pyplot
        assert colors.plt is real and charts.plt is real  # rebound where it was bound
        assert charts.FigureCanvasAgg is FigureCanvasAgg
        assert not deferred_imports.pending()
        deferred_imports.finish()  # again: nothing to do
        print(colors.get_matplotlib_theme_cycler() == real.rcParams["axes.prop_cycle"])
        """
    )
    assert out == "True"


def test_a_later_import_is_a_plain_one_even_before_finish():
    out = python_output(
        """
        import sys
        from mesh_duality.app.gui import deferred_imports
        with deferred_imports.first_picture_imports():
            import pyvista.plotting.charts as charts
        # a Qt canvas subclasses the Agg canvas: it must get the real class
        from matplotlib.backends.backend_qtagg import FigureCanvasQTAgg
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        assert issubclass(FigureCanvasQTAgg, FigureCanvasAgg)
        assert type(FigureCanvasAgg).__name__ == "type"
        assert type(charts.FigureCanvasAgg).__name__ == "DeferredName"
        deferred_imports.finish()
        print(charts.FigureCanvasAgg is FigureCanvasAgg)
        """
    )
    assert out == "True"


def test_the_stand_ins_import_the_real_module_when_used_before_finish():
    out = python_output(
        """
        import sys
        from mesh_duality.app.gui import deferred_imports
        with deferred_imports.first_picture_imports():
            import pyvista.plotting.charts as charts
            import pyvista.plotting.colors as colors
        cycler = colors.get_matplotlib_theme_cycler()  # reads plt.rcParams
        assert cycler == sys.modules["matplotlib.pyplot"].rcParams["axes.prop_cycle"]
        from matplotlib.figure import Figure
        canvas = charts.FigureCanvasAgg(Figure(figsize=(2, 1), dpi=50))  # a chart's canvas
        canvas.draw()
        print(len(list(cycler)), type(canvas).__name__, canvas.get_width_height())
        """
    )
    assert out == "10 FigureCanvasAgg (100, 50)"  # matplotlib's ten tableau colours


def test_modules_already_imported_are_left_as_they_are():
    out = python_output(
        """
        import matplotlib.pyplot as plt
        import pooch
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from mesh_duality.app.gui import deferred_imports
        with deferred_imports.first_picture_imports():
            import pyvista.plotting.charts as charts
            import pyvista.core.utilities.reader_registry as registry
        print(charts.plt is plt, charts.FigureCanvasAgg is FigureCanvasAgg,
              registry.pooch is pooch, deferred_imports.pending())
        """
    )
    assert out == "True True True False"


def test_pooch_is_a_stand_in_until_a_file_is_fetched_by_url():
    out = python_output(
        """
        import sys
        from mesh_duality.app.gui import deferred_imports
        with deferred_imports.first_picture_imports():
            import pyvista.core.utilities.reader_registry as registry
        assert type(registry.pooch).__name__ == "DeferredModule"
        assert [n for n in ("pooch", "pooch.core", "ftplib") if n in sys.modules] == []
        deferred_imports.finish()
        import pooch
        print(registry.pooch is pooch, callable(pooch.retrieve))
        """
    )
    assert out == "True True"
