"""core.numeric's column bounds against numpy's reductions along axis 0."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.core.numeric import column_bounds


@pytest.mark.parametrize("shape", [(1, 3), (7, 3), (1000, 3), (50, 2), (9, 5)])
def test_column_bounds_equal_min_and_max_along_axis_0(shape):
    rows = np.random.default_rng(shape[0]).normal(size=shape) * 1e3
    lo, hi = column_bounds(rows)
    np.testing.assert_array_equal(lo, rows.min(axis=0))
    np.testing.assert_array_equal(hi, rows.max(axis=0))


def test_column_bounds_of_a_view_and_of_nan_and_infinities():
    rows = np.arange(30.0).reshape(10, 3)[::3]  # a strided view: rows 0, 3, 6, 9
    assert column_bounds(rows)[0].tolist() == [0.0, 1.0, 2.0]
    assert column_bounds(rows)[1].tolist() == [27.0, 28.0, 29.0]
    rows = np.array([[0.0, np.nan, -np.inf], [1.0, 2.0, 3.0]])
    lo, hi = column_bounds(rows)
    assert lo[0] == 0.0 and np.isnan(lo[1]) and lo[2] == -np.inf
    assert hi[0] == 1.0 and np.isnan(hi[1]) and hi[2] == 3.0
