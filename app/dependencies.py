"""The installed dependencies against the ranges mesh-duality declares, checked at start-up.

A missing or out-of-range library would otherwise surface deep inside a command, as a
message about the user's mesh (numpy 1.x refusing numpy 2's ``copy=None`` once read
``error: cow.off: points cannot be read as numbers``). :func:`problems` compares the
installed versions with the ``Requires-Dist`` lines of the installed ``mesh-duality``
distribution (the ranges of pyproject.toml, so one list) and says what is wrong in one
line per package::

    numpy 1.25.2 is installed; mesh-duality needs numpy>=1.26 (pip install 'numpy>=1.26')

Cost: the versions are read from the names of the ``*.dist-info`` folders on
:data:`sys.path` (``numpy-1.26.0.dist-info``: one directory listing per path entry, no
file opened but mesh-duality's own METADATA), well under a millisecond; importing
:mod:`importlib.metadata` alone takes longer than that. A package found no other way (an
egg, an unusual installer) is asked of :mod:`importlib.metadata`. Only the operators
the project uses are read (``>=``, ``<``, ``==``, and ``<=``, ``>``, ``!=``); a version or
requirement this tiny parser cannot read is not held against the user. Standard library
only: it must work when the dependencies do not.
"""

from __future__ import annotations

import os
import re
import sys
from collections.abc import Callable, Iterable

DISTRIBUTION = "mesh-duality"

_NAME = re.compile(r"^\s*([A-Za-z0-9][A-Za-z0-9._-]*)\s*(?:\[[^\]]*\])?\s*([^;]*?)\s*(;.*)?$")
_CLAUSE = re.compile(r"^\s*(==|>=|<=|!=|<|>)\s*([^\s,]+)\s*$")
_VERSION = re.compile(
    r"^v?(\d+(?:\.\d+)*)(?:[-_.]?(a|b|c|rc|alpha|beta|pre|preview)[-_.]?(\d*))?"
    r"(?:[-_.]?(?:post|rev|r)[-_.]?(\d*))?(?:[-_.]?dev[-_.]?(\d*))?(?:\+[a-z0-9.]*)?$",
    re.IGNORECASE,
)
_SEPARATORS = re.compile(r"[-_.]+")
_PRE = {"a": 0, "alpha": 0, "b": 1, "beta": 1, "c": 2, "rc": 2, "pre": 2, "preview": 2}


def normalize(name: str) -> str:
    """A distribution name as PEP 503 compares them (``PySide6_Essentials`` is
    ``pyside6-essentials``)."""
    return _SEPARATORS.sub("-", name).lower()


def version_key(version: str) -> tuple | None:
    """A sort key of a PEP 440 version (dev < pre-release < release < post-release), or
    None when it cannot be read. Trailing zeros do not count: ``1.26`` = ``1.26.0``."""
    match = _VERSION.match(version.strip())
    if not match:
        return None
    release_text, pre_kind, pre_n, post_n, dev_n = match.groups()
    release = tuple(int(part) for part in release_text.split("."))
    while len(release) > 1 and release[-1] == 0:
        release = release[:-1]
    if pre_kind is not None:
        pre = (0, _PRE[pre_kind.lower()], int(pre_n or 0))
    elif dev_n is not None and post_n is None:
        pre = (-1, 0, 0)  # 1.0.dev1 comes before 1.0a1
    else:
        pre = (1, 0, 0)
    post = -1 if post_n is None else int(post_n or 0)
    dev = float("inf") if dev_n is None else int(dev_n or 0)
    return (release, pre, post, dev)


def _satisfies(version: str, clauses: list[tuple[str, str]]) -> bool:
    have = version_key(version)
    if have is None:
        return True  # a version this parser cannot read: not the user's fault
    for op, bound in clauses:
        want = version_key(bound)
        if want is None:
            continue
        ok = {
            ">=": have >= want,
            "<": have < want,
            "==": have == want,
            "<=": have <= want,
            ">": have > want,
            "!=": have != want,
        }[op]
        if not ok:
            return False
    return True


def parse_requirement(line: str) -> tuple[str, str, list[tuple[str, str]]] | None:
    """``(name, specifier text, [(operator, version), ...])`` of one ``Requires-Dist``
    value, or None for one that does not apply to every installation (an extra's, or any
    other environment marker) or that this parser cannot read."""
    match = _NAME.match(line)
    if not match or match.group(3):
        return None
    name, spec = match.group(1), match.group(2).strip().strip("()").replace(" ", "")
    clauses = []
    for clause in filter(None, spec.split(",")):
        part = _CLAUSE.match(clause)
        if not part or part.group(2).endswith(".*"):
            return None
        clauses.append((part.group(1), part.group(2)))
    return name, spec, clauses


def problems(requirements: Iterable[str], installed: Callable[[str], str | None]) -> list[str]:
    """One line for each requirement that ``installed`` (name → version, None if absent)
    does not meet, in the order of ``requirements``."""
    lines = []
    for line in requirements:
        parsed = parse_requirement(line)
        if parsed is None:
            continue
        name, spec, clauses = parsed
        wanted = f"{name}{spec}"
        hint = f"mesh-duality needs {wanted} (pip install '{wanted}')"
        version = installed(name)
        if version is None:
            lines.append(f"{name} is not installed; {hint}")
        elif not _satisfies(version, clauses):
            lines.append(f"{name} {version} is installed; {hint}")
    return lines


def _dist_info_versions(paths: Iterable[str]) -> tuple[dict[str, str], dict[str, str]]:
    """``({normalized name: version}, {normalized name: dist-info folder})`` from the
    folder names on ``paths``; the first on the path wins, as for imports."""
    versions: dict[str, str] = {}
    folders: dict[str, str] = {}
    for entry in paths:
        try:
            with os.scandir(entry or ".") as items:
                names = [item.name for item in items if item.name.endswith(".dist-info")]
        except OSError:
            continue
        for folder in names:
            name, _, version = folder[: -len(".dist-info")].partition("-")
            key = normalize(name)
            if version and key not in versions:
                versions[key] = version
                folders[key] = os.path.join(entry or ".", folder)
    return versions, folders


def _requires_of(folder: str | None) -> list[str] | None:
    """The ``Requires-Dist`` values of a dist-info folder's METADATA (None if unreadable)."""
    if folder is None:
        return None
    try:
        with open(os.path.join(folder, "METADATA"), encoding="utf-8") as file:
            text = file.read()
    except OSError:
        return None
    head = text.split("\n\n", 1)[0]  # the headers end at the first blank line
    return [line[len("Requires-Dist:") :].strip() for line in head.splitlines()
            if line.startswith("Requires-Dist:")]  # fmt: skip


def _metadata_version(name: str) -> str | None:
    import importlib.metadata

    try:
        return importlib.metadata.version(name)
    except importlib.metadata.PackageNotFoundError:
        return None


def installed_problems(
    paths: Iterable[str] | None = None,
    fallback: Callable[[str], str | None] = _metadata_version,
) -> list[str]:
    """The :func:`problems` of this installation (none when mesh-duality itself is not
    installed, e.g. run from a source tree without ``pip install``)."""
    versions, folders = _dist_info_versions(sys.path if paths is None else paths)
    requirements = _requires_of(folders.get(DISTRIBUTION))
    if requirements is None:
        import importlib.metadata

        try:
            requirements = importlib.metadata.requires(DISTRIBUTION) or []
        except importlib.metadata.PackageNotFoundError:
            return []

    def installed(name: str) -> str | None:
        found = versions.get(normalize(name))
        return found if found is not None else fallback(name)

    return problems(requirements, installed)


def check(stream=None) -> bool:
    """Print ``error: <problem>`` on ``stream`` (stderr) for each problem of this
    installation (:func:`installed_problems`); True when there is none."""
    found = installed_problems()
    for line in found:
        print(f"error: {line}", file=sys.stderr if stream is None else stream)
    return not found
