"""The start-up's import of PyVista without matplotlib's pyplot and Agg canvas
(app._compat.imports), and PyVista's plain import outside the tested versions."""

from __future__ import annotations

import pytest

from tests.cli_process import python_output

pytestmark = pytest.mark.slow


def test_pyvista_imports_without_pyplot_or_agg_and_finish_binds_the_real_ones():
    out = python_output(
        """
        import sys
        from mesh_duality.app._compat import imports
        with imports.first_picture_imports():
            import pyvista.plotting.charts as charts
            import pyvista.plotting.colors as colors
        assert type(colors.plt).__name__ == "DeferredModule" and imports.pending()
        gone = ("matplotlib.pyplot", "matplotlib.backend_bases")
        assert [name for name in gone if name in sys.modules] == []
        imports.finish()
        import matplotlib, matplotlib.pyplot
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        real = sys.modules["matplotlib.pyplot"]
        assert type(real).__name__ == "module" and real is matplotlib.pyplot
        assert colors.plt is real and charts.plt is real  # rebound where it was bound
        assert charts.FigureCanvasAgg is FigureCanvasAgg
        assert not imports.pending()
        imports.finish()  # again: nothing to do
        print(colors.get_matplotlib_theme_cycler() == real.rcParams["axes.prop_cycle"])
        """
    )
    assert out == "True"


def test_a_later_import_is_a_plain_one_even_before_finish():
    out = python_output(
        """
        import sys
        from mesh_duality.app._compat import imports
        with imports.first_picture_imports():
            import pyvista.plotting.charts as charts
        # a Qt canvas subclasses the Agg canvas: it must get the real class
        from matplotlib.backends.backend_qtagg import FigureCanvasQTAgg
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        assert issubclass(FigureCanvasQTAgg, FigureCanvasAgg)
        assert type(FigureCanvasAgg).__name__ == "type"
        assert type(charts.FigureCanvasAgg).__name__ == "DeferredName"
        imports.finish()
        print(charts.FigureCanvasAgg is FigureCanvasAgg)
        """
    )
    assert out == "True"


def test_the_stand_ins_import_the_real_module_when_used_before_finish():
    out = python_output(
        """
        import sys
        from mesh_duality.app._compat import imports
        with imports.first_picture_imports():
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
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from mesh_duality.app._compat import imports
        with imports.first_picture_imports():
            import pyvista.plotting.charts as charts
        print(charts.plt is plt, charts.FigureCanvasAgg is FigureCanvasAgg, imports.pending())
        """
    )
    assert out == "True True False"


FAKE_VERSIONS = """
        import importlib.metadata, sys, types
        real = importlib.metadata.version
        fake = {fake!r}
        importlib.metadata.version = lambda name: fake.get(name) or real(name)
        from mesh_duality.app._compat import imports
        with imports.first_picture_imports():
            import pyvista.plotting.colors as colors
        print(type(colors.plt) is types.ModuleType, imports.pending())
        """


@pytest.mark.parametrize(
    "fake", [{"pyvista": "0.50.0"}, {"pyvista": "0.43.2"}, {"matplotlib": "3.12.0"}]
)
def test_outside_the_tested_versions_the_block_imports_plainly(fake):
    """A PyVista or matplotlib outside the tested range: the real pyplot, no stand-in."""
    assert python_output(FAKE_VERSIONS.format(fake=fake)) == "True False"


def test_in_the_tested_versions_pyplot_is_a_stand_in_unless_switched_off():
    import os

    assert python_output(FAKE_VERSIONS.format(fake={})) == "False True"
    env = dict(os.environ, MESH_DUALITY_NO_COMPAT="imports")
    assert python_output(FAKE_VERSIONS.format(fake={}), env=env) == "True False"
