"""Schemas of the files people share (sessions, lessons): data checked before anything is
applied, never code.

A schema is a tree of small checkers (:class:`Bool`, :class:`Int`, :class:`Float`,
:class:`Choice`, :class:`Text`, :class:`Vector3`, :class:`Table`, :class:`Maybe`); each
``check(value, field)`` returns the value in its plain Python form or raises
:class:`SchemaError` naming the field (``camera.up``, ``panels.SmoothingPanel.k``) and the
problem in plain words. Nothing here knows Qt; the GUI and the lesson loader apply a file
only once its whole schema has passed.

:func:`nesting_depth` measures how deeply a JSON or TOML text nests its arrays and tables
before a parser recurses into them (5,000 nested ``[`` would exhaust Python's stack).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

MAX_DEPTH = 16
"""Deepest nesting of arrays and tables a shared file may have (the real ones have 3)."""


class SchemaError(ValueError):
    """A value that does not fit its schema: ``field`` (dotted path) and ``problem``."""

    def __init__(self, field: str, problem: str) -> None:
        super().__init__(f"{field}: {problem}" if field else problem)
        self.field, self.problem = field, problem


def _join(parent: str, key: object) -> str:
    return f"{parent}.{key}" if parent else str(key)


def describe(value: Any, limit: int = 40) -> str:
    """``value`` as a file would write it, cut to ``limit`` characters."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif value is None:
        text = "null"
    elif isinstance(value, float):
        text = repr(value)
    elif isinstance(value, str):
        text = repr(value)
    elif isinstance(value, list | tuple):
        text = "an array"
    elif isinstance(value, Mapping):
        text = "a table"
    else:
        text = repr(value)
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _range_words(minimum, maximum, whole: bool, low_open: bool = False) -> str:
    kind = "a whole number" if whole else "a number"
    if whole:  # every digit: 2147483647, not 2.14748e+09
        minimum = None if minimum is None else _Whole(minimum)
        maximum = None if maximum is None else _Whole(maximum)
    if minimum is not None and maximum is not None:
        if low_open:
            return f"{kind} above {minimum:g} and at most {maximum:g}"
        return f"{kind} from {minimum:g} to {maximum:g}"
    if minimum is not None:
        return f"{kind} {'above' if low_open else 'of at least'} {minimum:g}"
    if maximum is not None:
        return f"{kind} of at most {maximum:g}"
    return kind


class _Whole(int):
    def __format__(self, spec: str) -> str:
        return str(int(self))


class Check:
    """A checker: ``check(value, field)`` returns the plain value or raises SchemaError."""

    def check(self, value: Any, field: str) -> Any:  # pragma: no cover (abstract)
        raise NotImplementedError

    def words(self) -> str:
        """What the value must be, for messages and the lesson format's help."""
        return "a value"


@dataclass(frozen=True)
class Bool(Check):
    def check(self, value: Any, field: str) -> bool:
        if not isinstance(value, bool):
            raise SchemaError(field, f"must be true or false, got {describe(value)}")
        return value

    def words(self) -> str:
        return "true or false"


@dataclass(frozen=True)
class Press(Check):
    """A button or action: only ``true`` (press it) is a value."""

    def check(self, value: Any, field: str) -> bool:
        if value is not True:
            raise SchemaError(field, f"can only be true (press it), got {describe(value)}")
        return True

    def words(self) -> str:
        return "true"


@dataclass(frozen=True)
class Int(Check):
    minimum: int | None = None
    maximum: int | None = None

    def check(self, value: Any, field: str) -> int:
        whole = _is_number(value) and math.isfinite(value) and float(value).is_integer()
        inside = whole and (
            (self.minimum is None or value >= self.minimum)
            and (self.maximum is None or value <= self.maximum)
        )
        if not inside:
            raise SchemaError(field, f"must be {self.words()}, got {describe(value)}")
        return int(value)

    def words(self) -> str:
        return _range_words(self.minimum, self.maximum, True)


@dataclass(frozen=True)
class Float(Check):
    minimum: float | None = None
    maximum: float | None = None
    low_open: bool = False
    """Whether ``minimum`` itself is refused (λ > 0)."""

    def check(self, value: Any, field: str) -> float:
        if not _is_number(value):
            raise SchemaError(field, f"must be {self.words()}, got {describe(value)}")
        number = float(value)
        if not math.isfinite(number):
            raise SchemaError(field, f"must be a finite number, got {describe(value)}")
        low_ok = self.minimum is None or (
            number > self.minimum if self.low_open else number >= self.minimum
        )
        if not low_ok or (self.maximum is not None and number > self.maximum):
            raise SchemaError(field, f"must be {self.words()}, got {describe(value)}")
        return number

    def words(self) -> str:
        return _range_words(self.minimum, self.maximum, False, self.low_open)


@dataclass(frozen=True)
class Choice(Check):
    choices: tuple[str, ...]

    def check(self, value: Any, field: str) -> str:
        if not isinstance(value, str) or value not in self.choices:
            raise SchemaError(field, f"must be {self.words()}, got {describe(value)}")
        return value

    def words(self) -> str:
        return "one of " + ", ".join(repr(c) for c in self.choices)


@dataclass(frozen=True)
class Text(Check):
    max_length: int = 4096
    non_empty: bool = False

    def check(self, value: Any, field: str) -> str:
        if not isinstance(value, str):
            raise SchemaError(field, f"must be a string, got {describe(value)}")
        if self.non_empty and not value.strip():
            raise SchemaError(field, "must not be empty")
        if len(value) > self.max_length:
            raise SchemaError(
                field, f"is {len(value):,} characters long, more than the limit of "
                f"{self.max_length:,}"
            )  # fmt: skip
        if "\x00" in value:
            raise SchemaError(field, "contains a NUL character")
        return value

    def words(self) -> str:
        return "a string"


@dataclass(frozen=True)
class Vector3(Check):
    """Three finite numbers of at most ``bound`` in absolute value (a camera position)."""

    bound: float = 1e15
    non_zero: bool = False

    def check(self, value: Any, field: str) -> tuple[float, float, float]:
        if not isinstance(value, list | tuple) or len(value) != 3:
            raise SchemaError(field, f"must be an array of 3 numbers, got {describe(value)}")
        numbers = []
        for i, x in enumerate(value):
            if not _is_number(x):
                raise SchemaError(_join(field, i), f"must be a number, got {describe(x)}")
            if not math.isfinite(float(x)):
                raise SchemaError(_join(field, i), f"must be a finite number, got {describe(x)}")
            if abs(float(x)) > self.bound:
                raise SchemaError(
                    _join(field, i), f"must be at most {self.bound:g} in size, got {describe(x)}"
                )
            numbers.append(float(x))
        if self.non_zero and not any(numbers):
            raise SchemaError(field, "must not be the zero vector")
        return tuple(numbers)  # type: ignore[return-value]

    def words(self) -> str:
        return "an array of 3 numbers"


@dataclass(frozen=True)
class Maybe(Check):
    """``null`` (None) or what ``inner`` accepts."""

    inner: Check

    def check(self, value: Any, field: str) -> Any:
        return None if value is None else self.inner.check(value, field)

    def words(self) -> str:
        return f"null or {self.inner.words()}"


@dataclass(frozen=True)
class Table(Check):
    """A table (JSON object) with known keys; unknown keys are refused unless ``open``."""

    keys: Mapping[str, Check] = field(default_factory=dict)
    required: tuple[str, ...] = ()
    open: bool = False
    what: str = "a table"

    def check(self, value: Any, field: str) -> dict[str, Any]:
        if not isinstance(value, Mapping):
            raise SchemaError(field, f"must be {self.what}, got {describe(value)}")
        for key in self.required:
            if key not in value:
                raise SchemaError(_join(field, key), "is missing")
        out = {}
        for key, item in value.items():
            checker = self.keys.get(key)
            if checker is None:
                if self.open:
                    continue
                known = ", ".join(self.keys) or "none"
                raise SchemaError(_join(field, key), f"is not a known key (known: {known})")
            out[key] = checker.check(item, _join(field, key))
        return out

    def words(self) -> str:
        return self.what


def nesting_depth(text: str, toml: bool = False, limit: int = MAX_DEPTH) -> int:
    """How deeply ``text`` (JSON, or TOML when ``toml``) nests ``[`` and ``{``, ignoring
    strings (and TOML comments); the scan stops as soon as ``limit`` is passed."""
    depth = deepest = 0
    i, n = 0, len(text)
    quotes = "\"'" if toml else '"'
    while i < n:
        c = text[i]
        if c in "[{":
            depth += 1
            if depth > deepest:
                deepest = depth
                if deepest > limit:
                    return deepest
        elif c in "]}":
            depth = max(depth - 1, 0)
        elif c in quotes:
            triple = toml and text.startswith(c * 3, i)
            end = c * 3 if triple else c
            j = i + len(end)
            while j < n:
                if c == '"' and text[j] == "\\":
                    j += 2
                    continue
                if text.startswith(end, j) or (not triple and text[j] == "\n"):
                    break
                j += 1
            i = j + len(end)
            continue
        elif toml and c == "#":
            newline = text.find("\n", i)
            i = n if newline < 0 else newline
            continue
        i += 1
    return deepest


def check_depth(text: str, toml: bool = False, limit: int = MAX_DEPTH) -> None:
    """Raise :class:`SchemaError` when ``text`` nests deeper than ``limit`` levels."""
    depth = nesting_depth(text, toml, limit)
    if depth > limit:
        raise SchemaError(
            "", f"arrays and tables are nested more than {limit} levels deep (a real file has 3)"
        )
