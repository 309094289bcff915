"""Which packages the wheel holds; everything else about the project is in pyproject.toml.

The repository keeps the design card's top-level folders ``core/`` and ``app/``; they are
installed under one namespace of their own, ``mesh_duality.core`` and ``mesh_duality.app``,
so that a user's ``core.py`` or ``app.py`` (or another project's ``core`` package) can shadow
neither. The top-level ``assets/`` folder (the shipped meshes and their licences) is
installed as ``mesh_duality/app/_assets/``, so that ``app.assets`` finds it with
:mod:`importlib.resources` in an installed wheel and next to the sources in a checkout (an
editable install). pyproject's ``[tool.setuptools]`` table cannot map discovered packages
under a prefix, hence this file. ``tests/``, ``benchmarks/`` and ``screenshots/`` are not
installed.
"""

from setuptools import find_packages, setup

NAMESPACE = "mesh_duality"
FOLDERS = ("core", "app")

setup(
    # (app/resources holds data only: it is listed as a package of its own for its files)
    packages=[
        *(f"{NAMESPACE}.{name}" for name in find_packages(include=[f"{f}*" for f in FOLDERS])),
        f"{NAMESPACE}.app.resources",
        f"{NAMESPACE}.app._assets",
    ],
    package_dir={
        **{f"{NAMESPACE}.{folder}": folder for folder in FOLDERS},
        f"{NAMESPACE}.app._assets": "assets",
    },
    package_data={
        f"{NAMESPACE}.app": ["py.typed", "lessons/*.toml"],
        f"{NAMESPACE}.app.resources": ["*"],
        # __init__.pyi is read at run time: the front door's one list of names (lazy_loader)
        f"{NAMESPACE}.core": ["py.typed", "__init__.pyi"],
        f"{NAMESPACE}.app._assets": ["*.off", "*.json", "*.md"],
    },
)
