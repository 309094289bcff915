"""mesh-duality application: command line, PyVista scenes, Qt GUI, off-screen figures."""

import os

# pyvistaqt reads QT_API when it is first imported; we ship PySide6 only.
os.environ.setdefault("QT_API", "pyside6")

from ..core import __version__

__all__ = ["__version__"]
