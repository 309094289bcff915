"""Write a pip constraints file that pins every dependency to its declared floor.

The floors are read from pyproject.toml ([project].dependencies and the extras named on the
command line, ``test`` by default), so the constraints used by the floor run of
scripts/test.sh cannot drift from what the project declares:

    python scripts/floors.py                     # constraints on stdout
    python scripts/floors.py -o .venv-floor/constraints.txt
    python scripts/floors.py --extra test --extra bench

``name>=X`` becomes ``name==X``; an exact pin ``name==X`` is kept; an upper bound alone
(``<Y``) pins nothing. A runtime dependency without a floor is an error (exit status 1):
the floor run would then test whatever pip picks, not a declared range. Standard library
only (tomllib), so it runs before any virtual environment exists.
"""

from __future__ import annotations

import argparse
import re
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# name [extras] specifiers [; marker]  (PEP 508 without URLs, which the project does not use)
_REQUIREMENT = re.compile(
    r"^\s*(?P<name>[A-Za-z0-9][A-Za-z0-9._-]*)\s*(?:\[[^\]]*\])?\s*(?P<spec>[^;]*?)\s*"
    r"(?:;(?P<marker>.*))?$"
)
_CLAUSE = re.compile(r"^\s*(?P<op>===|==|>=|<=|~=|!=|<|>)\s*(?P<version>[^\s,]+)\s*$")


def floor_of(requirement: str) -> tuple[str, str | None, str | None]:
    """``(name, floor, marker)`` of one requirement string; floor None when it declares
    none (``==X`` and ``~=X`` count as floor X)."""
    match = _REQUIREMENT.match(requirement)
    if not match:
        raise ValueError(f"cannot read the requirement {requirement!r}")
    spec = match["spec"].strip().strip("()")
    floor = None
    for clause in filter(None, (c.strip() for c in spec.split(","))):
        part = _CLAUSE.match(clause)
        if not part:
            raise ValueError(f"cannot read {clause!r} in the requirement {requirement!r}")
        if part["op"] in ("==", "===", ">=", "~="):
            if part["version"].endswith(".*"):
                raise ValueError(f"a wildcard is no floor: {requirement!r}")
            floor = part["version"]
    marker = match["marker"].strip() if match["marker"] else None
    return match["name"], floor, marker


def constraints(pyproject: Path, extras: list[str]) -> list[str]:
    """The lines of the constraints file (a header comment first)."""
    project = tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"]
    optional = project.get("optional-dependencies", {})
    lines = [
        "# The declared floors of pyproject.toml, written by scripts/floors.py: do not edit.",
        f"# [project].dependencies and the extras: {', '.join(extras) or '(none)'}",
    ]
    missing = []
    for source, requirements in [("dependencies", project.get("dependencies", []))] + [
        (f"extra {name!r}", optional[name]) for name in extras
    ]:
        for requirement in requirements:
            name, floor, marker = floor_of(requirement)
            if floor is None:
                if source == "dependencies":
                    missing.append(name)
                continue
            lines.append(f"{name}=={floor}" + (f"; {marker}" if marker else ""))
    if missing:
        raise SystemExit(
            f"floors.py: no floor declared for {', '.join(missing)} in pyproject.toml "
            "(give each dependency a '>=' lower bound)"
        )
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pyproject", type=Path, default=ROOT / "pyproject.toml")
    parser.add_argument("--extra", action="append", help="an extra to include (default: test)")
    parser.add_argument("-o", "--output", type=Path, help="the file to write (default: stdout)")
    args = parser.parse_args(argv)
    extras = args.extra if args.extra is not None else ["test"]
    optional = tomllib.loads(args.pyproject.read_text(encoding="utf-8"))["project"].get(
        "optional-dependencies", {}
    )
    unknown = [name for name in extras if name not in optional]
    if unknown:
        parser.error(f"no such extra in {args.pyproject}: {', '.join(unknown)}")
    text = "\n".join(constraints(args.pyproject, extras)) + "\n"
    if args.output is None:
        sys.stdout.write(text)
    else:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        args.output.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
