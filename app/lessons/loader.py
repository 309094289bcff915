"""Read and validate a lesson file (TOML, parsed with :mod:`tomllib`).

A lesson file::

    title = "Triangle mesh duality, step by step"
    description = "One or two sentences shown above the steps."   # optional

    [[step]]
    title = "A mesh and its dual (Sec. 3)"
    mesh = "cow.off"            # an asset, a path (relative to the lesson file) or a
                                # generator spec: icosahedron, octahedron, icosphere:2,
                                # octasphere:1, torus:9x6, grid:10x10[:pattern]
    tab = "mesh"                # mesh, reconstruction, noise, smoothing, inspector,
                                # claims, learn
    camera = "iso"              # optional: +X -X +Y -Y +Z -Z iso reset
    params = { overlay = true } # optional: widget-agnostic keys for the tab's panel
    highlight = ["overlay"]     # optional: the panel's controls to draw attention to
    counts = { vertices = 2904, faces = 5804 }   # optional: what the mesh must have
    text = "Two or three sentences."
    equation = "b = ⅓ (pᵢ + pⱼ + pₖ)"   # Unicode, or mathtext between $ … $

Keys of ``params`` come from :data:`PARAMETERS`, an explicit list per tab of what a
lesson may set (name, type, range): a control (a check box takes true or false, a combo
box one of its items, a spin box or slider a number in its range, a button ``true`` to
press it) or one of a few named actions called with a table of checked arguments
(``select_vertex = { vertex = 0, zoom = true }``). Anything else is refused when the file
is read: a lesson file is data shared between colleagues, and it can never call a method
of a panel by naming it. Sizes are bounded too (:data:`MAX_LESSON_BYTES`,
:data:`MAX_STEPS`, the lengths of texts and equations, :data:`MAX_GENERATED_FACES`), and so
is nesting (:data:`app.schema.MAX_DEPTH`).

Every problem is a :class:`LessonError` naming the file, the line (and column when TOML
reports one), the step number and the key.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ...core.errors import MeshError
from ...core.generators import SPEC_FACES, SPECS
from ...core.operators import WEIGHTS
from ...core.reconstruction.methods import METHODS as RECONSTRUCTION_METHODS
from ...core.reconstruction.noise import NOISE_METHODS, TARGETS
from ...core.smoothing.perturbation import NOISE_KINDS
from ..assets import ASSETS_DIR
from ..scene.palette import PALETTES
from ..schema import (
    Bool,
    Check,
    Choice,
    Float,
    Int,
    Press,
    SchemaError,
    Table,
    check_depth,
)

TABS: tuple[str, ...] = (
    "mesh",
    "reconstruction",
    "noise",
    "smoothing",
    "inspector",
    "claims",
    "learn",
)
"""Tab names a step may show (the panel module is ``app.gui.panels.<tab>_panel``)."""
CAMERA_PRESETS: tuple[str, ...] = ("+X", "-X", "+Y", "-Y", "+Z", "-Z", "iso", "reset")
GENERATORS: tuple[str, ...] = tuple(SPECS)
"""Generator names of ``mesh-duality generate``."""
COUNT_KEYS: tuple[str, ...] = ("vertices", "faces", "edges")

MAX_LESSON_BYTES = 1_000_000
"""Largest lesson file (the paper's lesson is 12 kB)."""
MAX_STEPS = 200
"""Most steps in a lesson (each one is a button and a list entry)."""
MAX_TITLE = 200
MAX_TEXT = 4000
MAX_EQUATION = 400
"""Longest equation: typesetting runs on the GUI thread (3,000 fractions froze it 18 s)."""
MAX_GENERATED_FACES = 250_000
"""Most faces a step's generator spec may make (it is built on the GUI thread; the cow
has 5,804, icosphere:6 81,920, icosphere:8 1.3 M)."""
INT32 = 2**31 - 1


@dataclass(frozen=True)
class Call(Table):
    """A named action of a panel, called with the (checked) keyword arguments of a table;
    ``true`` calls it without any when it needs none."""

    def check(self, value: Any, field: str) -> dict[str, Any]:
        if value is True and not self.required:
            return {}
        return super().check(value, field)

    def words(self) -> str:
        if not self.keys:
            return "true"
        return "a table of " + ", ".join(self.keys)


_LAMBDA = Float(1e-4, 1.0)
_MU = Float(-1.0, 0.0)
MESH_TOGGLES = (
    "show_edges",
    "show_vertices",
    "show_normals",
    "show_boundary",
    "show_dual_edges",
    "overlay",
)
"""The Mesh tab's check boxes, by the name a lesson or a session gives them."""
PARAMETERS: dict[str, dict[str, Check]] = {
    "mesh": {
        **{name: Bool() for name in MESH_TOGGLES},
        "palette": Choice(tuple(PALETTES)),
    },
    "reconstruction": {
        "method": Choice(RECONSTRUCTION_METHODS),
        **{n: Bool() for n in ("show_seed", "show_all_seeds", "show_edges", "log_scale")},
        "colour_by": Choice(("newest faces", "BFS depth")),
        "step_slider": Int(0, INT32),
        "axis": Choice(("x", "y", "z")),
        **{f"kernel_sliders.{i}": Int(-1000, 1000) for i in range(4)},
        **{n: Press() for n in ("run_button", "reset_kernel", "snap_kernel")},
    },
    "noise": {
        "target": Choice(TARGETS),
        "method": Choice(NOISE_METHODS),
        "epsilon": Float(1e-15, 1.0),
        "sigma": Float(1e-15, 1.0),
        "alpha": Float(1e-12, 1e3),
        "alpha_auto": Bool(),
        "dual_vertex": Int(-1, INT32),
        "random_seed": Int(0, INT32),
        "log_colours": Bool(),
        "log_sorted": Bool(),
        "run_button": Press(),
    },
    "smoothing": {
        "set_parameters": Call(
            {"lam": _LAMBDA, "mu": _MU, "k": Int(0, 100)}, required=("lam", "mu")
        ),
        "paper_preset": Call(),
        "taubin_preset": Call(),
        "noise": Choice(NOISE_KINDS),
        "sigma": Float(0.0, 2.0),
        "seed": Int(0, INT32),
        "method": Choice(("taubin", "laplacian")),
        "weights": Choice(WEIGHTS),
        **{n: Bool() for n in ("fix_boundary", "clip_range", "hold_range", "show_edges")},
        "colour": Choice(("vertex", "normal")),
        "lam": _LAMBDA,
        "mu": _MU,
        "k": Int(0, 100),
    },
    "inspector": {
        **{n: Bool() for n in ("wrong_start", "show_labels", "zoom_on_pick")},
        "select_vertex": Call({"vertex": Int(0, INT32), "zoom": Bool()}, required=("vertex",)),
        "vertex_spin": Int(0, INT32),
        **{
            n: Press()
            for n in ("next_odd", "next_even", "next_boundary", "zoom_button", "whole_button")
        },
    },
    "claims": {
        "set_parameters": Call(
            {"lam": Float(0.0, 2.0, low_open=True), "mu": Float(-2.0, 0.0)},
            required=("lam", "mu"),
        ),
        "lam": Float(1e-4, 2.0),
        "mu": Float(-2.0, 0.0),
        **{n: Press() for n in ("paper_button", "taubin_button", "run_button")},
    },
    "learn": {},
}
"""What a step's ``params`` may set, per tab: the control or action's name and the checker
of its value (type and range). The GUI applies exactly these (app.gui.panels.lesson_steps)
and nothing else."""

REQUIRED_TOP = ("title", "step")
OPTIONAL_TOP = ("description",)
REQUIRED_STEP = ("title", "mesh", "tab", "text", "equation")
OPTIONAL_STEP = ("camera", "params", "highlight", "counts")


class LessonError(MeshError):
    """A lesson file that cannot be read or does not describe a lesson.

    Attributes: ``path``, ``line`` and ``column`` (1-based, None when unknown), ``step``
    (1-based step number, None for the file's header) and ``key``.
    """

    def __init__(
        self,
        message: str,
        path: Path | None = None,
        line: int | None = None,
        column: int | None = None,
        step: int | None = None,
        key: str | None = None,
    ) -> None:
        where = str(path) if path is not None else "lesson"
        if line is not None:
            where += f", line {line}"
            if column is not None:
                where += f", column {column}"
        if step is not None:
            where += f" (step {step})"
        super().__init__(f"{where}: {message}")
        self.path, self.line, self.column, self.step, self.key = path, line, column, step, key
        self.reason = message


@dataclass(frozen=True)
class Step:
    """One step of a lesson (see the module docstring for the keys)."""

    title: str
    mesh: str
    tab: str
    text: str
    equation: str
    camera: str | None = None
    params: dict[str, Any] = field(default_factory=dict)
    highlight: tuple[str, ...] = ()
    counts: dict[str, int] = field(default_factory=dict)
    line: int | None = None
    """Line of the step's ``[[step]]`` header in its file."""


@dataclass(frozen=True)
class Lesson:
    title: str
    description: str
    path: Path | None
    steps: tuple[Step, ...]

    def __len__(self) -> int:
        return len(self.steps)


@dataclass(frozen=True)
class MeshSource:
    """Where a step's mesh comes from: a file, or a spec of core.generators.mesh_from_spec."""

    kind: str
    """``"file"`` or ``"generator"``."""
    spec: str
    path: Path | None = None


_AT = re.compile(r"\(at line (\d+), column (\d+)\)")
_HEADER = re.compile(r"^\s*\[\[\s*step\s*\]\]")


def _lines(text: str) -> list[str]:
    return text.splitlines()


def _step_lines(lines: list[str]) -> list[int]:
    """1-based line numbers of the ``[[step]]`` headers, in order."""
    return [i + 1 for i, line in enumerate(lines) if _HEADER.match(line)]


def _key_line(lines: list[str], key: str, start: int | None, stop: int | None) -> int | None:
    """The line of ``key = …`` between lines ``start`` and ``stop`` (1-based)."""
    first = (start or 1) - 1
    last = stop - 1 if stop is not None else len(lines)
    pattern = re.compile(rf"^\s*{re.escape(key)}\s*=")
    for i in range(first, last):
        if pattern.match(lines[i]):
            return i + 1
    return start


def resolve_mesh(spec: str, base: Path | None = None) -> MeshSource:
    """Decide what ``spec`` names: a generator spec, a file next to the lesson or an asset.

    Raises :class:`LessonError` (without location; the caller adds it) when it is none.
    """
    name = spec.split(":", 1)[0]
    if name in GENERATORS:
        return MeshSource("generator", spec)
    candidates = []
    path = Path(spec).expanduser()
    if path.is_absolute():
        candidates.append(path)
    else:
        if base is not None:
            candidates.append(base / path)
        candidates.append(ASSETS_DIR / path)
    for candidate in candidates:
        if candidate.is_file():
            return MeshSource("file", spec, candidate.resolve())
    raise LessonError(
        f"mesh {spec!r} is neither a file (next to the lesson or in assets/) nor a generator "
        f"spec ({', '.join(GENERATORS)})"
    )


def is_mathtext(equation: str) -> bool:
    """An equation between ``$ … $`` is matplotlib mathtext; anything else plain Unicode."""
    return equation.count("$") >= 2


def equation_problem(equation: str) -> str | None:
    """Why matplotlib cannot typeset ``equation`` (None if it can, or if it is plain text)."""
    if not is_mathtext(equation):
        return None
    from matplotlib.mathtext import MathTextParser

    try:
        MathTextParser("path").parse(equation)
    except ValueError as exc:
        return " ".join(str(exc).split()) or "cannot parse"
    return None


def parse_lesson(text: str, path: Path | None = None) -> Lesson:
    """Parse and validate the TOML ``text`` of a lesson (``path`` is used in messages and
    to find meshes named relative to the lesson)."""
    if len(text) > MAX_LESSON_BYTES:
        raise LessonError(
            f"the file is {len(text):,} characters long, more than the limit of "
            f"{MAX_LESSON_BYTES:,} for a lesson",
            path,
        )
    try:
        check_depth(text, toml=True)
    except SchemaError as exc:
        raise LessonError(exc.problem, path) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        message = str(exc)
        at = _AT.search(message)
        line = int(at.group(1)) if at else None
        column = int(at.group(2)) if at else None
        reason = _AT.sub("", message).strip() or "not valid TOML"
        raise LessonError(f"not valid TOML: {reason}", path, line, column) from None
    lines = _lines(text)
    headers = _step_lines(lines)
    base = path.parent if path is not None else None

    def fail(message, step=None, key=None) -> LessonError:
        if step is None:
            line = _key_line(lines, key, 1, headers[0] if headers else None) if key else None
            return LessonError(message, path, line, None, None, key)
        start = headers[step - 1] if step - 1 < len(headers) else None
        stop = headers[step] if step < len(headers) else None
        line = _key_line(lines, key, start, stop) if key else start
        return LessonError(message, path, line, None, step, key)

    for key in data:
        if key not in REQUIRED_TOP + OPTIONAL_TOP:
            raise fail(
                f"unknown key {key!r} (a lesson has {', '.join(REQUIRED_TOP + OPTIONAL_TOP)})",
                key=key,
            )
    for key in REQUIRED_TOP:
        if key not in data:
            what = "no [[step]] table" if key == "step" else f"missing required key {key!r}"
            raise LessonError(what, path, 1 if key == "title" else None, None, None, key)
    if not isinstance(data["title"], str) or not data["title"].strip():
        raise fail("'title' must be a non-empty string", key="title")
    if len(data["title"]) > MAX_TITLE:
        raise fail(f"'title' is longer than {MAX_TITLE} characters", key="title")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise fail("'description' must be a string", key="description")
    if len(description) > MAX_TEXT:
        raise fail(f"'description' is longer than {MAX_TEXT:,} characters", key="description")
    raw_steps = data["step"]
    if not isinstance(raw_steps, list) or not raw_steps:
        raise fail("'step' must be an array of [[step]] tables", key="step")
    if len(raw_steps) > MAX_STEPS:
        raise LessonError(
            f"the lesson has {len(raw_steps):,} steps, more than the limit of {MAX_STEPS}",
            path,
            headers[MAX_STEPS] if len(headers) > MAX_STEPS else None,
            None,
            MAX_STEPS + 1,
        )
    steps = []
    for number, raw in enumerate(raw_steps, start=1):
        if not isinstance(raw, dict):
            raise fail("a step must be a table", step=number)
        steps.append(_parse_step(raw, number, fail, base, headers))
    return Lesson(data["title"].strip(), description.strip(), path, tuple(steps))


def _parse_step(raw: dict, number: int, fail, base: Path | None, headers: list[int]) -> Step:
    for key in raw:
        if key not in REQUIRED_STEP + OPTIONAL_STEP:
            known = ", ".join(REQUIRED_STEP + OPTIONAL_STEP)
            raise fail(f"unknown key {key!r} (a step has {known})", number, key)
    for key in REQUIRED_STEP:
        if key not in raw:
            raise fail(f"missing required key {key!r}", number)
        if not isinstance(raw[key], str) or not raw[key].strip():
            raise fail(f"{key!r} must be a non-empty string", number, key)
        longest = {"text": MAX_TEXT, "equation": MAX_EQUATION}.get(key, MAX_TITLE)
        if len(raw[key]) > longest:
            raise fail(
                f"{key!r} is {len(raw[key]):,} characters long, more than the limit of {longest:,}",
                number,
                key,
            )
    tab = raw["tab"].strip()
    if tab not in TABS:
        raise fail(f"unknown tab {tab!r}; choose one of {', '.join(TABS)}", number, "tab")
    camera = raw.get("camera")
    if camera is not None and camera not in CAMERA_PRESETS:
        raise fail(
            f"unknown camera {camera!r}; choose one of {', '.join(CAMERA_PRESETS)}",
            number,
            "camera",
        )
    params = raw.get("params", {})
    if not isinstance(params, dict):
        raise fail(
            "'params' must be a table, e.g. params = { method = \"paper\" }", number, "params"
        )
    params = _check_params(params, tab, number, fail)
    highlight = raw.get("highlight", [])
    if isinstance(highlight, str):
        highlight = [highlight]
    if not isinstance(highlight, list) or not all(isinstance(h, str) for h in highlight):
        raise fail("'highlight' must be a string or an array of strings", number, "highlight")
    if len(highlight) > 20 or any(len(h) > 100 for h in highlight):
        raise fail("'highlight' names at most 20 controls", number, "highlight")
    counts = raw.get("counts", {})
    if not isinstance(counts, dict):
        raise fail("'counts' must be a table, e.g. counts = { vertices = 12 }", number, "counts")
    for key, value in counts.items():
        if key not in COUNT_KEYS:
            raise fail(
                f"unknown count {key!r}; choose from {', '.join(COUNT_KEYS)}", number, "counts"
            )
        if not isinstance(value, int) or isinstance(value, bool) or value < 0:
            raise fail(f"count {key!r} must be an integer >= 0, got {value!r}", number, "counts")
    problem = equation_problem(raw["equation"].strip())
    if problem:
        raise fail(f"the equation is not valid mathtext: {problem}", number, "equation")
    mesh = raw["mesh"].strip()
    try:
        source = resolve_mesh(mesh, base)
    except LessonError as exc:
        raise fail(exc.reason, number, "mesh") from None
    if source.kind == "generator":
        faces = generated_faces(mesh)
        if faces is not None and faces > MAX_GENERATED_FACES:
            raise fail(
                f"mesh {mesh!r} would have {faces:,} faces, more than the limit of "
                f"{MAX_GENERATED_FACES:,} for a lesson's generated mesh (save a large mesh "
                "to a file and name the file)",
                number,
                "mesh",
            )
    return Step(
        title=raw["title"].strip(),
        mesh=mesh,
        tab=tab,
        text=" ".join(raw["text"].split()),
        equation=raw["equation"].strip(),
        camera=camera,
        params=dict(params),
        highlight=tuple(highlight),
        counts=dict(counts),
        line=headers[number - 1] if number - 1 < len(headers) else None,
    )


def generated_faces(spec: str) -> int | None:
    """How many faces the generator ``spec`` makes (None when its form is not one
    core.generators counts: mesh_from_spec then says what is wrong)."""
    name, *args = spec.split(":")
    counter = SPEC_FACES.get(name)
    if counter is None:
        return None
    try:
        count = counter(*args)
    except (TypeError, ValueError):
        return None
    base, levels = count if isinstance(count, tuple) else (count, 0)
    if levels < 0:
        return None
    return int(base) * 4 ** min(int(levels), 64)


def _check_params(params: dict, tab: str, number: int, fail) -> dict[str, Any]:
    """``params`` checked against :data:`PARAMETERS` of ``tab``: every key known, every
    value of its type and in its range."""
    allowed = PARAMETERS.get(tab, {})
    checked = {}
    for key, value in params.items():
        spec = allowed.get(key)
        if spec is None:
            known = ", ".join(allowed) or "none"
            raise fail(
                f"params: {key!r} is not a parameter of the {tab} tab (a lesson may set: {known})",
                number,
                "params",
            )
        try:
            checked[key] = spec.check(value, f"params.{key}")
        except SchemaError as exc:
            raise fail(str(exc), number, "params") from None
    return checked


def load_lesson(path: str | Path) -> Lesson:
    """Read and validate the lesson file ``path``."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > MAX_LESSON_BYTES:
            raise LessonError(
                f"the file is {size:,} bytes, more than the limit of {MAX_LESSON_BYTES:,} for "
                "a lesson",
                path,
            )
        raw = path.read_bytes()
    except OSError as exc:
        raise LessonError(f"cannot read the file ({exc.strerror or exc})", path) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise LessonError("not UTF-8 text", path, line) from None
    return parse_lesson(text, path)
