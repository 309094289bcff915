"""One exception hierarchy for everything ``core`` refuses.

Every message names the problem, how many elements have it and the first offending
indices, so the CLI can print it as one line and the GUI as one dialog.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class MeshError(ValueError):
    """Root of every error ``core`` raises about a mesh, a file or a parameter.

    ``problems`` lists every failure found (not only the first) when the error
    comes from validation.
    """

    def __init__(self, message: str, problems: list[Problem] | None = None) -> None:
        super().__init__(message)
        self.problems: list[Problem] = list(problems or [])


class EmptyMeshError(MeshError):
    """The mesh has no vertices or no faces."""


class ShapeError(MeshError):
    """Arrays of the wrong shape or dtype (points not (n,3), faces not (m,3))."""


class NonTriangleFaceError(ShapeError):
    """A polygon with more (or fewer) than three vertices where a triangle mesh is required."""


class IndexOutOfRangeError(MeshError):
    """A face refers to a negative vertex index or one past the last vertex."""


class NonFiniteError(MeshError):
    """A coordinate is NaN or infinite."""


class CoordinateTooLargeError(MeshError):
    """A finite coordinate beyond ±1e150 (``core.mesh.MAX_COORDINATE``): squares overflow.

    Squared lengths, face areas and the sums of squares in norms of such a mesh would
    overflow float64; the mesh has to be rescaled (nothing in ``core`` does it silently).
    """


class DegenerateFaceError(MeshError):
    """A face repeats a vertex index, e.g. (3, 3, 7)."""


class DuplicateFaceError(MeshError):
    """Two faces have the same three vertices."""


class NonManifoldEdgeError(MeshError):
    """An edge is shared by three or more faces."""


class NonManifoldVertexError(MeshError):
    """The faces around a vertex form more than one fan (a bow-tie)."""


class InconsistentOrientationError(MeshError):
    """Two faces sharing an edge traverse it in the same direction."""


class MeshFileError(MeshError):
    """A file cannot be read or written: unreadable, truncated, empty or of unknown format."""


class ParameterError(MeshError):
    """A parameter is out of its valid range (k < 0, λ ≤ 0, NaN, …)."""


class MeshTooLargeError(MeshError):
    """The mesh has more faces than a size rule allows for this computation (each rule is
    listed in docs/architecture.md, "Size rules"); the message says what to do instead."""


class NotReconstructibleError(MeshError):
    """The dual does not determine the mesh by the requested method (no seed, kernel ≠ 0)."""


class DependencyError(RuntimeError):
    """A library failed on input it must accept (plain numbers, say): its version or its
    installation is at fault, not the mesh or the file. Not a :class:`MeshError`, so that
    no reader reports it as the file's problem."""


@dataclass(frozen=True)
class Problem:
    """One validation finding: what, how many, the first offending indices, how serious."""

    kind: str
    count: int
    first: tuple[int, ...]
    message: str
    error: type[MeshError] | None
    """The exception class for a fatal problem; ``None`` for a warning."""

    @property
    def is_fatal(self) -> bool:
        return self.error is not None


def first_indices(indices: np.ndarray, limit: int = 5) -> tuple[int, ...]:
    """The first ``limit`` entries of an index array, as plain ints for messages."""
    return tuple(int(i) for i in np.asarray(indices).ravel()[:limit])


SINGULAR_VERBS = {
    "are": "is",
    "were": "was",
    "have": "has",
    "use": "uses",
    "repeat": "repeats",
    "belong": "belongs",
    "start": "starts",
    "declare": "declares",
}
"""The plural verbs the messages use, and their singular: ``1 face repeats a vertex index``."""
SINGULAR_NOUNS = {"vertices": "vertex", "indices": "index"}


def singular(noun: str) -> str:
    """``noun`` (plural, its last word the noun) for one: "dual vertices" → "dual vertex"."""
    head, _, last = noun.rpartition(" ")
    one = SINGULAR_NOUNS.get(last, last[:-1] if last.endswith("s") else last)
    return f"{head} {one}" if head else one


def counted(count: int, noun: str) -> str:
    """``count`` and ``noun`` (plural): "2 boundary loops", "1 boundary loop"."""
    return f"{count} {singular(noun) if count == 1 else noun}"


def _singular_phrase(what: str) -> str:
    """``what`` with its first plural verb made singular (``"of 8 are not triangles"`` →
    ``"of 8 is not triangles"``: give ``what_one`` where more than the verb changes)."""
    words = what.split(" ")
    for i, word in enumerate(words):
        if word in SINGULAR_VERBS:
            words[i] = SINGULAR_VERBS[word]
            break
    return " ".join(words)


def describe(
    noun: str, count: int, first: tuple[object, ...], what: str, what_one: str | None = None
) -> str:
    """Uniform wording: ``"3 faces repeat a vertex index (faces 4, 9, 12)"``, and for one
    ``"1 face repeats a vertex index (face 4)"``.

    ``noun`` is plural; ``what`` follows it, with its verb in the plural (made singular
    for one, or given as ``what_one``). ``first`` holds the first offenders as shown:
    indices, or labels such as ``"4-9"``, named by the noun's last word.
    """
    shown = ", ".join(str(i) for i in first)
    if count == 1:
        phrase = what_one if what_one is not None else _singular_phrase(what)
        return f"1 {singular(noun)} {phrase} ({singular(noun.rpartition(' ')[2])} {shown})"
    more = ", …" if count > len(first) else ""
    return f"{count} {noun} {what} ({noun.rpartition(' ')[2]} {shown}{more})"


def describe_indices(noun: str, indices: np.ndarray, what: str, what_one: str | None = None) -> str:
    """:func:`describe` for an array of offending indices: how many, and the first few."""
    return describe(noun, int(np.asarray(indices).size), first_indices(indices), what, what_one)


def describe_rows(noun: str, offsets: np.ndarray, positions: np.ndarray, what: str) -> str:
    """:func:`describe_indices` for the rows of a CSR array (row ``r`` holds the flat
    positions ``offsets[r]:offsets[r+1]``) that hold the offending ``positions``."""
    rows = np.unique(np.searchsorted(offsets, positions, side="right") - 1)
    return describe_indices(noun, rows, what)


def raise_first(problems: list[Problem], context: str = "") -> None:
    """Raise the first fatal problem's error, its message also naming the others."""
    fatal = [p for p in problems if p.is_fatal]
    if not fatal:
        return
    head = fatal[0]
    message = head.message
    if len(fatal) > 1:
        message += "; also: " + "; ".join(p.message for p in fatal[1:])
    if context:
        message = f"{context}: {message}"
    assert head.error is not None
    raise head.error(message, problems)
