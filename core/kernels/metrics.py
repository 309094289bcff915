"""The numba kernels of :func:`core.metrics.fast_error_arrays` (loaded by
:func:`core.kernels.load` on first use). Same formulas and operation order as the numpy path of
:func:`core.metrics.fast_error_arrays`, except that sums (volume, mean angle) accumulate
sequentially instead of pairwise (differences of ~1e-15 relative).

- ``vertex_pass``: ``d_v[i] = ‖p_i − p̃_i‖₂``, the sum of squares and the maximum of
  ``d_v / s`` and the bounding box of ``P / s`` over the referenced vertices.
- ``face_pass``: ``d_n[f] = ‖n_f − ñ_f‖₂`` (NaN where either face has no normal), the
  mean and largest normal angle, the count of compared faces and the enclosed volume of
  ``P / s`` (divergence theorem).

``inv = 1 / s`` with ``s`` a power of two (1 for ordinary meshes, the same bits as
unscaled); vertex and face indices are 0-based.
"""

from __future__ import annotations

import numpy as np

from ._compile import jit as _jit
from ._compile import scaled_point


@_jit
def vertex_pass(points, reference, referenced, inv, d_v, bounds):  # pragma: no cover - compiled
    # on P / s (inv = 1 / s, a power of two): d_v = s ‖·‖, total and top of ‖·‖ / s,
    # bounds of P / s; inv = 1 for ordinary meshes (the same bits as unscaled)
    s = 1.0 / inv
    total = 0.0
    top = 0.0
    for i in range(points.shape[0]):
        dx = (points[i, 0] - reference[i, 0]) * inv
        dy = (points[i, 1] - reference[i, 1]) * inv
        dz = (points[i, 2] - reference[i, 2]) * inv
        d = np.sqrt(dx * dx + dy * dy + dz * dz)
        d_v[i] = d * s
        total += d * d
        top = max(top, d)
        if referenced[i]:
            for c in range(3):
                q = points[i, c] * inv
                bounds[0, c] = min(bounds[0, c], q)
                bounds[1, c] = max(bounds[1, c], q)
    return total, top


@_jit
def face_pass(
    points, corners, ref_normals, ref_has, threshold, closed, inv, d_n
):  # pragma: no cover - compiled
    # on P / s (inv = 1 / s): cross products, threshold and volume of the scaled points
    angle_sum = 0.0
    angle_max = -1.0
    count = 0
    volume = 0.0
    for f in range(corners.shape[0]):
        a, b, c = corners[f, 0], corners[f, 1], corners[f, 2]
        pa0, pa1, pa2 = scaled_point(points, a, inv)
        pb0, pb1, pb2 = scaled_point(points, b, inv)
        pc0, pc1, pc2 = scaled_point(points, c, inv)
        e10 = pb0 - pa0
        e11 = pb1 - pa1
        e12 = pb2 - pa2
        e20 = pc0 - pa0
        e21 = pc1 - pa1
        e22 = pc2 - pa2
        c0 = e11 * e22 - e12 * e21
        c1 = e12 * e20 - e10 * e22
        c2 = e10 * e21 - e11 * e20
        length = np.sqrt(c0 * c0 + c1 * c1 + c2 * c2)
        if 0.5 * length > threshold and ref_has[f]:
            n0 = c0 / length - ref_normals[f, 0]
            n1 = c1 / length - ref_normals[f, 1]
            n2 = c2 / length - ref_normals[f, 2]
            d = np.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
            d_n[f] = d
            angle = np.degrees(2.0 * np.arcsin(min(max(d / 2.0, 0.0), 1.0)))
            angle_sum += angle
            angle_max = max(angle_max, angle)
            count += 1
        else:
            d_n[f] = np.nan
        if closed:
            volume += pa0 * (pb1 * pc2 - pb2 * pc1)
            volume += pa1 * (pb2 * pc0 - pb0 * pc2)
            volume += pa2 * (pb0 * pc1 - pb1 * pc0)
    return angle_sum, angle_max, count, volume / 6.0
