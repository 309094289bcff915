"""Sub-commands of ``mesh-duality``: each module has ``NAME``, ``add_parser`` and ``run``.

Modules are imported by name when needed: ``mesh-duality info M`` imports the ``info``
module alone, not the figures, claims or GUI machinery of the others (start-up time is
part of every command a user runs).
"""

from __future__ import annotations

import importlib
from types import ModuleType

NAMES = (
    "gui",
    "info",
    "dual",
    "reconstruct",
    "noise",
    "smooth",
    "generate",
    "figures",
    "claims",
    "repair",
    "study",
    "animate",
    "export-html",
)
"""Command names in the order ``--help`` lists them (each is a module of this package)."""


def load(name: str) -> ModuleType:
    """The module of command ``name`` (one of :data:`NAMES`; a dash in it is an
    underscore in the module's name)."""
    return importlib.import_module(f"mesh_duality.app.commands.{name.replace('-', '_')}")


def load_all() -> tuple[ModuleType, ...]:
    return tuple(load(name) for name in NAMES)
