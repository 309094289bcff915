"""The Reconstruction tab's model, without Qt (Sec. 4.2, eq. 6): kernel family, replay texts.

When the kernel of N_FV is not 0, every P + basis · T has the same dual (eq. 6's solutions
form an affine family); the tab moves the mesh along it with one slider per direction.
:class:`KernelFamily` holds that family's offsets T (d × 3), the reach of each slider and the
member closest to the input mesh. :func:`step_note` and :func:`step_texts` say what the
replay of eq. (3) shows at a step; :func:`plot_columns` gives the tab's CSV columns. The
datasets of the views are built by :mod:`app.scene.reconstruction`; the panel only binds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyvista as pv

from ...core.reconstruction.methods import Reconstruction
from .reconstruction import ERROR_FLOOR, ErrorDisplay, kernel_family_points, newest_count

KERNEL_STEPS = 1000
"""Slider positions on each side of 0."""
KERNEL_REACH = 0.25
"""A slider's end moves the mesh by this fraction of the bounding-box diagonal (at least;
further when the input mesh lies further along that direction)."""


def _bar(title: str, fmt: str) -> dict:
    return {
        "title": title,
        "fmt": fmt,
        "n_labels": 5,
        "vertical": True,
        "position_x": 0.86,
        "position_y": 0.1,
        "height": 0.8,
        "width": 0.08,
    }


def error_bar(display: ErrorDisplay) -> dict:
    """The scalar bar of the per-vertex error (log10 or linear; "inf" above when some
    coordinates overflowed)."""
    bar = _bar(display.title, "%.1f" if display.log else "%.2e")
    if display.n_nonfinite:
        bar["above_label"] = "inf"
    return bar


DEPTH_BAR = _bar("BFS depth", "%.0f")
"""The scalar bar of the replay coloured by BFS depth."""


@dataclass
class KernelFamily:
    """The family P + basis · T of meshes with the same dual (eq. 6), d = dim ker N_FV."""

    points: np.ndarray
    """The reconstruction's P (n_V × 3)."""
    basis: np.ndarray
    """An orthonormal basis of the kernel (n_V × d)."""
    reference: np.ndarray
    """The input mesh's points (the family holds it)."""
    amplitudes: np.ndarray
    """Per direction, the offset at a slider's end."""
    offsets: np.ndarray
    """T (d × 3): the current member."""

    @property
    def dimension(self) -> int:
        return int(self.offsets.shape[0])

    def member(self) -> np.ndarray:
        """The current mesh P + basis · T."""
        if self.dimension == 0:
            return np.asarray(self.points, dtype=np.float64)
        return kernel_family_points(self.points, self.basis, self.offsets)

    def input_offsets(self) -> np.ndarray:
        """T of the member closest to the input mesh: basisᵀ (P_input − P) (the basis is
        orthonormal); non-finite differences count as 0."""
        with np.errstate(all="ignore"):
            delta = self.reference - np.asarray(self.points, dtype=np.float64)
            return self.basis.T @ np.where(np.isfinite(delta), delta, 0.0)

    def set_offset(self, j: int, axis: int, position: int) -> float:
        """Move coordinate ``axis`` along direction j to a slider ``position``; the offset."""
        self.offsets[j, axis] = position / KERNEL_STEPS * self.amplitudes[j]
        return float(self.offsets[j, axis])

    def position(self, j: int, axis: int) -> int:
        """The slider position that shows offset T[j, axis] (clamped to the slider)."""
        amplitude = self.amplitudes[j] if self.amplitudes[j] > 0 else 1.0
        position = round(float(self.offsets[j, axis] / amplitude * KERNEL_STEPS))
        return max(-KERNEL_STEPS, min(KERNEL_STEPS, position))


def kernel_family(result: Reconstruction, reference: np.ndarray, diagonal: float) -> KernelFamily:
    """The family of ``result`` at T = 0, its sliders reaching at least KERNEL_REACH of the
    diagonal and at least 1.25 × the input mesh's offset (the input is one member)."""
    basis = np.asarray(result.kernel.basis, dtype=np.float64)
    d = int(basis.shape[1]) if basis.ndim == 2 else 0
    basis = basis if d else np.zeros((reference.shape[0], 0))
    family = KernelFamily(
        np.asarray(result.points, dtype=np.float64),
        basis,
        reference,
        np.zeros(d),
        np.zeros((d, 3)),
    )
    if d:
        peak = np.abs(basis).max(axis=0)
        with np.errstate(divide="ignore", invalid="ignore"):
            amplitudes = np.where(peak > 0, KERNEL_REACH * diagonal / peak, 0.0)
        reach = np.abs(family.input_offsets()).max(axis=1)
        reach = 1.25 * np.nan_to_num(reach)
        family.amplitudes = np.where(peak > 0, np.maximum(amplitudes, reach), 0.0)
    return family


def step_note(result: Reconstruction, n_faces: int) -> str:
    """What the replay of eq. (3) can show for ``result`` (the note under the slider)."""
    visited = int(np.asarray(result.visiting_order).shape[0])
    if result.method == "least-squares":
        return (
            "Least squares (eq. 6) solves every face equation at once: there is no "
            "propagation to replay, so the step slider is disabled."
        )
    if visited == 0:
        return "No seed edge, so eq. (3) never started: nothing to replay (step slider disabled)."
    if visited < n_faces:
        return (
            f"The BFS reached {visited} of {n_faces} faces "
            "(components without a seed are not visited)."
        )
    return (
        f"Replay eq. (3) face by face; the newest {newest_count(n_faces)} faces "
        "(~1 %) are highlighted."
    )


def step_texts(result: Reconstruction, step: int, n_faces: int) -> tuple[str, str]:
    """The slider's label and the replay view's title at ``step`` faces of the BFS."""
    order = result.visiting_order
    label = f"step {step} / {order.shape[0]}"
    if step:
        last = int(order[step - 1])
        label += f"  (face {last}, BFS depth {int(result.face_depth[last])})"
    if order.shape[0]:
        title = f"Propagation of eq. (3): {step} of {n_faces} faces visited"
    elif result.method == "least-squares":
        title = "No propagation (least squares): the input mesh M, for comparison"
    else:
        title = "No propagation (no seed edge): the input mesh M, for comparison"
    return label, title


def replay_note(result: Reconstruction) -> str:
    """The text in the replay view when there is nothing to replay."""
    if result.method == "least-squares":
        return "least squares (eq. 6): no propagation to replay; the input mesh is shown"
    return "no seed edge: eq. (3) never started; the input mesh is shown"


def result_title(display: ErrorDisplay) -> str:
    """The error view's title, with the grey and magenta vertices counted."""
    title = "Reconstruction from the dual: error ‖p − p_input‖ per vertex"
    if display.n_undetermined:
        title += f" (grey: {display.n_undetermined} undetermined)"
    if display.n_nonfinite:
        title += f" (magenta: {display.n_nonfinite} non-finite)"
    return title


def surface_polydata(points: np.ndarray, faces: np.ndarray) -> pv.PolyData:
    """A plain triangle surface (the replay's ghost, the input mesh for comparison)."""
    return pv.PolyData.from_regular_faces(points, np.asarray(faces))


def plot_columns(result: Reconstruction, errors: np.ndarray) -> dict[str, list]:
    """Per-vertex error, its log10 (floored at ERROR_FLOOR), BFS depth and whether eq. (3)
    determined the vertex (CSV columns)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        log10 = np.log10(np.maximum(errors, ERROR_FLOOR))
    return {
        "vertex": list(range(errors.shape[0])),
        "error": errors.tolist(),
        "log10_error": log10.tolist(),
        "vertex_bfs_depth": np.asarray(result.vertex_depth).tolist(),
        "determined": np.asarray(result.determined, dtype=int).tolist(),
    }
