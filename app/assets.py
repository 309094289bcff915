"""Where the shipped meshes live, and which one is the built-in default.

The repository keeps them in the top-level ``assets/`` folder (with their provenance and
licences, ``assets/README.md``). The wheel installs that folder as ``app/_assets/`` inside the
``app`` package (the mapping is in ``setup.py``), so the first place looked at is that
resource directory of the package, found with :mod:`importlib.resources`; in a checkout
(an editable install, or ``PYTHONPATH`` pointing at it) it does not exist and the sources'
own ``assets/`` next to ``app/`` is used. A name found in neither raises
:class:`AssetMissingError`, one line that says where it looked — never a bare path that
fails later.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..core.errors import MeshFileError

DEFAULT_MESH = "cow.off"
"""The built-in default: a real closed genus-0 mesh like the paper's Fig. 4/7 mesh."""

PACKAGED = "_assets"
"""The directory inside the ``app`` package that the wheel fills from ``assets/``."""


class AssetMissingError(MeshFileError):
    """A shipped mesh is not where the installation should have put it."""


def _candidates() -> list[Path]:
    packaged = Path(str(resources.files(__package__).joinpath(PACKAGED)))
    checkout = Path(__file__).resolve().parent.parent / "assets"
    return [packaged, checkout]


def find_assets_dir() -> Path:
    """The folder holding the shipped meshes: the installed resource, else the checkout's.

    When neither exists the packaged location is returned (so that listing it gives
    nothing and :func:`asset_path` names it in its error)."""
    candidates = _candidates()
    for folder in candidates:
        if (folder / DEFAULT_MESH).is_file():
            return folder
    for folder in candidates:
        if folder.is_dir():
            return folder
    return candidates[0]


ASSETS_DIR = find_assets_dir()


def asset_path(name: str) -> Path:
    """Absolute path of a shipped mesh by file name (see assets/README.md).

    Raises :class:`AssetMissingError` (a :class:`~core.errors.MeshFileError`, so the
    command line prints one ``error:`` line and exits 3) when the file is not installed."""
    path = ASSETS_DIR / name
    if not path.is_file():
        looked = " or ".join(str(folder) for folder in dict.fromkeys([ASSETS_DIR, *_candidates()]))
        raise AssetMissingError(
            f"the shipped mesh {name!r} is missing from this installation (looked in {looked}); "
            "reinstall mesh-duality"
        )
    return path


def default_mesh_path() -> Path:
    """The built-in default mesh (:data:`DEFAULT_MESH`); :class:`AssetMissingError` if absent."""
    return asset_path(DEFAULT_MESH)


def is_default_mesh(path: Path) -> bool:
    """Whether ``path`` is the built-in default mesh (never raises)."""
    try:
        return Path(path).resolve() == (ASSETS_DIR / DEFAULT_MESH).resolve()
    except OSError:
        return False
