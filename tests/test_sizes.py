"""app.sizes: the window's limit for a generated mesh follows the machine's memory."""

from __future__ import annotations

import pytest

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


def test_a_generator_spec_beyond_the_window_limit_is_refused_before_it_is_built(tmp_path):
    from mesh_duality.app.loading import check_window_size
    from mesh_duality.core.errors import ParameterError

    limit = window_face_limit()
    assert check_window_size("icosphere:2") == 320  # 20·4²
    assert check_window_size("torus:10x6") == 120  # 2·10·6
    assert check_window_size(tmp_path / "mesh.ply") is None  # a file: not a spec
    with pytest.raises(ParameterError) as caught:
        check_window_size("icosphere:30")  # 20·4³⁰ ≈ 2.3·10¹⁹ faces: never built
    assert str(caught.value) == (
        f"icosphere:30 would have {20 * 4**30:,} faces, more than the limit of {limit:,} for "
        "a generated mesh in the window (a quarter of this machine's memory); "
        "`mesh-duality generate` writes larger ones to a file"
    )
