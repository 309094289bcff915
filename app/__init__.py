"""mesh-duality application: command line, PyVista scenes, Qt GUI, off-screen figures.

Importing it changes nothing in the process: the patches to other libraries
(:mod:`app._compat`) and ``QT_API`` (``app/gui/views.py``) are applied by the entry points
and the GUI only."""

from ..core import __version__

__all__ = ["__version__"]
