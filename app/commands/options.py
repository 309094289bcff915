"""What the commands' parsers share: the sub-parser, MESH, ``-o/--output``, λ|μ, ``--json``.

Every command module states its ``NAME``, ``HELP`` (its line in ``mesh-duality --help``) and
``DESCRIPTION``, calls :func:`command_parser` in its ``add_parser`` and adds its own
arguments between the shared ones, in the order ``--help`` lists them.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

from ...core import generators

MESH_HELP = "a triangle mesh (PLY, OBJ, STL, OFF, VTK, VTP, NPZ)"
"""The MESH argument of the commands that read a triangle mesh file."""

GENERATOR_SPECS = generators.spec_forms()
"""The generator specs (:data:`core.generators.SPECS`) a MESH may name instead of a file."""

JSON_HELP = "print JSON for scripts"


def command_parser(
    sub: argparse._SubParsersAction,
    name: str,
    run: Callable[[argparse.Namespace], int],
    help: str,
    description: str,
    *,
    epilog: str | None = None,
    keep_line_breaks: bool = False,
) -> argparse.ArgumentParser:
    """The sub-parser of command ``name``, whose parsed arguments go to ``run``.

    ``keep_line_breaks``: print ``description`` (and ``epilog``) as written (a module
    docstring with example command lines), not re-wrapped."""
    formatter = argparse.RawDescriptionHelpFormatter if keep_line_breaks else argparse.HelpFormatter
    p = sub.add_parser(
        name,
        help=help,
        description=_plain(description),
        epilog=None if epilog is None else _plain(epilog),
        formatter_class=formatter,
    )
    p.set_defaults(run=run)
    return p


def add_mesh_argument(
    p: argparse.ArgumentParser,
    help: str | None = MESH_HELP,
    *,
    dest: str = "mesh",
    metavar: str = "MESH",
) -> None:
    """The positional input mesh, ``args.mesh`` (or ``dest``)."""
    p.add_argument(dest, metavar=metavar, help=help)


def add_output_option(
    p: argparse.ArgumentParser,
    help: str | None = None,
    *,
    metavar: str = "OUT",
    required: bool = False,
) -> None:
    """``-o/--output``, ``args.output``: the file the command writes."""
    p.add_argument("-o", "--output", metavar=metavar, required=required, help=help)


def add_filter_options(
    p: argparse.ArgumentParser,
    lam_help: str,
    mu_help: str,
    *,
    lam: float | None = None,
    mu: float | None = None,
) -> None:
    """``--lam L`` and ``--mu M``, ``args.lam`` and ``args.mu``: the λ and μ of the smoothing
    filters (eqs. 7-8, Taubin's λ|μ); ``None`` by default, for a command with presets."""
    p.add_argument("--lam", type=float, default=lam, metavar="L", help=lam_help)
    p.add_argument("--mu", type=float, default=mu, metavar="M", help=mu_help)


def _plain(text: str) -> str:
    """``text`` (often a module docstring) without reStructuredText's literal quotes:
    ````--flip```` reads ``--flip`` in a terminal."""
    return text.replace("``", "")


def add_json_option(p: argparse.ArgumentParser, help: str | None = JSON_HELP) -> None:
    """``--json``: print the result as JSON (:func:`app.commands.output.emit_json`)."""
    p.add_argument("--json", action="store_true", help=help)
