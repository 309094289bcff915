"""app.sizes: the window's limit for a generated mesh follows the machine's memory."""

from __future__ import annotations

from mesh_duality.app.sizes import (
    LARGE_MESH_FACES,
    WINDOW_BYTES_PER_FACE,
    WINDOW_MAX_FACES,
    window_face_limit,
)

GIB = 2**30


def test_the_window_face_limit_is_a_quarter_of_the_memory_in_steps_of_250000():
    assert WINDOW_BYTES_PER_FACE == 2_000 and WINDOW_MAX_FACES == 4_000_000
    # 8 GiB / 4 / 2,000 B = 1,073,741 faces, rounded down to a multiple of 250,000
    assert window_face_limit(8 * GIB) == 1_000_000
    # 23.5 GiB (this project's test machine): 3,155,. -> 3,000,000
    assert window_face_limit(int(23.5 * GIB)) == 3_000_000
    assert window_face_limit(64 * GIB) == WINDOW_MAX_FACES  # capped
    assert window_face_limit(1 * GIB) == LARGE_MESH_FACES  # never below
    assert window_face_limit() >= LARGE_MESH_FACES
