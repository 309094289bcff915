"""Which packages the wheel holds; everything else about the project is in pyproject.toml.

This file exists for one mapping that pyproject's ``[tool.setuptools]`` table cannot express
together with package discovery: the top-level ``assets/`` folder (where the repository keeps
the shipped meshes and their licences) is installed as ``app/_assets/`` inside the ``app``
package, so that ``app.assets`` finds it with :mod:`importlib.resources` in an installed wheel
and next to the sources in a checkout (editable install or ``PYTHONPATH``). ``tests/``,
``benchmarks/`` and ``screenshots/`` are not installed.
"""

from setuptools import find_packages, setup

setup(
    # (app/resources holds data only: it is listed as a package of its own for its files)
    packages=[
        *find_packages(include=["core", "core.*", "app", "app.*"]),
        "app.resources",
        "app._assets",
    ],
    package_dir={"app._assets": "assets"},
    package_data={
        "app": ["py.typed", "lessons/*.toml"],
        "app.resources": ["*"],
        "core": ["py.typed"],
        "app._assets": ["*.off", "*.json", "*.md"],
    },
)
