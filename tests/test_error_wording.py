"""The one wording of every "N things do something (which ones)" message (core.errors)."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.core.errors import counted, describe, describe_indices, singular


@pytest.mark.parametrize(
    ("noun", "count", "first", "what", "expected"),
    [
        ("faces", 1, (20,), "repeat a vertex index",
         "1 face repeats a vertex index (face 20)"),
        ("faces", 3, (4, 9, 12), "repeat a vertex index",
         "3 faces repeat a vertex index (faces 4, 9, 12)"),
        ("faces", 7, (4, 9), "repeat a vertex index",
         "7 faces repeat a vertex index (faces 4, 9, …)"),
        ("non-manifold vertices", 1, (0,), "have faces forming a bow-tie",
         "1 non-manifold vertex has faces forming a bow-tie (vertex 0)"),
        ("non-manifold edges", 1, ("4-9",), "are shared by 3 faces",
         "1 non-manifold edge is shared by 3 faces (edge 4-9)"),
        ("OFF face lines", 1, (3,), "start with no count",
         "1 OFF face line starts with no count (line 3)"),
        ("vertices", 1, (7,), "were read inconsistently",
         "1 vertex was read inconsistently (vertex 7)"),
    ],
)  # fmt: skip
def test_one_offender_is_named_in_the_singular(noun, count, first, what, expected):
    assert describe(noun, count, first, what) == expected


def test_a_phrase_that_changes_beyond_its_verb_is_given_for_one():
    one = describe_indices(
        "faces", np.array([2]), "of 5 are not triangles", "of 5 is not a triangle"
    )
    assert one == "1 face of 5 is not a triangle (face 2)"
    two = describe_indices(
        "faces", np.array([2, 4]), "of 5 are not triangles", "of 5 is not a triangle"
    )
    assert two == "2 faces of 5 are not triangles (faces 2, 4)"


def test_counts_in_running_text():
    assert [counted(n, "boundary loops") for n in (0, 1, 2)] == [
        "0 boundary loops",
        "1 boundary loop",
        "2 boundary loops",
    ]
    assert singular("dual vertices") == "dual vertex" and singular("components") == "component"
