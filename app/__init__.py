"""mesh-duality application: command line, PyVista scenes, Qt GUI, off-screen figures.

Importing it, or any of its modules, changes nothing in the process: the patches to other
libraries (:mod:`app._compat`) are applied by the entry points only (the command line and
the window's ``run_application``), and nothing sets ``QT_API``."""

from ..core import __version__

__all__ = ["__version__"]
