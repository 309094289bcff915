"""The Reconstruction tab's readouts as text (Sec. 4.2, eq. 6; Fig. 4c), without Qt.

- :func:`verdict_html`: reconstructed or not, by which method, and why not (the core's
  reason), with the kernel dimension of ``N_FV`` (the family of meshes with this dual);
- :func:`stats_text`: seeds, BFS steps and depth of eq. (3), the largest error
  ``‖p − p_input‖`` against the bbox diagonal, the dual residual ``max‖N_FV P − B‖`` and
  what the views hide (undetermined, non-finite or pulled-in vertices);
- :func:`residual_text`: where the kernel sliders put the mesh (same dual or not).
"""

from __future__ import annotations

import numpy as np

from ...core.errors import counted
from ...core.reconstruction.methods import Reconstruction
from .reconstruction import DISPLAY_CAP, ERROR_FLOOR, ErrorDisplay


def format_number(value: float | None) -> str:
    """Three significant digits; ``n/a`` for None or NaN, ``inf`` for ±inf."""
    if value is None or np.isnan(value):
        return "n/a"
    if not np.isfinite(value):
        return "inf"
    return f"{value:.3g}"


def residual_text(
    result: Reconstruction,
    offsets: np.ndarray,
    errors: np.ndarray,
    residual: float,
    diagonal: float,
) -> str:
    """The kernel family's readout: the dual residual of the moved mesh (round-off means
    the same dual), its largest distance from the input, the kernel dimension."""
    moved = float(np.abs(offsets).max(initial=0.0)) > 0
    finite = errors[np.isfinite(errors)]
    max_error = float(finite.max()) if finite.size else float("nan")
    verdict = (
        "round-off: this mesh has the same dual"
        if residual <= 1e-9 * diagonal
        else "not round-off: this is not a mesh with the input dual"
    )
    return (
        f"dual residual max‖N_FV P − B‖ = {format_number(residual)} ({verdict}); "
        f"max ‖p − p_input‖ = {format_number(max_error)}"
        + (" — a different mesh, the same dual." if moved else ".")
        + f" Kernel dimension {result.kernel.dimension} per coordinate."
    )


def verdict_html(result: Reconstruction, asked: str) -> str:
    """Reconstructed or not (rich text), by the method used (``asked`` may be ``auto``)."""
    used = result.method if asked != "auto" else f"{result.method} (auto)"
    kernel = result.kernel.dimension
    if result.reconstructed:
        return (
            f"<b>Reconstructed</b> by {used}: the mesh is recovered from its dual alone "
            f"(kernel dimension {kernel}: the mesh is the only one with this dual)."
        )
    text = f"<b>Not reconstructed</b> by {used}: {result.reason}."
    if "kernel" not in (result.reason or ""):
        text += f" Kernel dimension {kernel} per coordinate."
    if kernel:
        text += " Move the kernel sliders to walk through meshes with this same dual."
    elif result.method != "least-squares":
        text += " Least squares (eq. 6) needs no seed: choose it, or auto."
    return text


def stats_text(
    result: Reconstruction,
    display: ErrorDisplay,
    diagonal: float,
    residual: float,
    n_pulled_in: int,
) -> str:
    """The statistics line of a reconstruction and the notes on what its views hide."""
    depth = int(np.max(result.face_depth, initial=-1))
    parts = [f"method used: {result.method}"]
    if result.method != "least-squares":
        parts.append(f"seed edges: {result.seed_edges.shape[0]}")
        if result.seed_edges.shape[0]:
            v, w = result.seed_edges[0]
            parts.append(f"first seed (v, w) = ({v}, {w})")
        parts.append(f"BFS steps: {result.visiting_order.shape[0]} of {result.faces.shape[0]}")
        parts.append(f"max BFS depth: {depth}" if depth >= 0 else "max BFS depth: none")
    else:
        parts.append(f"CG iterations: {result.details.get('cg_iterations', 0)}")
    if np.isfinite(display.max_error):
        parts.append(
            f"max error ‖p − p_input‖: {format_number(display.max_error)} "
            f"({format_number(display.max_error / diagonal)} × bbox diagonal)"
        )
    elif display.n_nonfinite:
        parts.append("max error ‖p − p_input‖: inf")
    else:
        parts.append("max error ‖p − p_input‖: n/a (no vertex determined)")
    parts.append(f"dual residual max‖N_FV P − B‖: {format_number(residual)}")
    parts.append(f"time: {result.seconds * 1000:.1f} ms")
    notes = []
    if display.n_undetermined:
        undetermined = counted(display.n_undetermined, "vertices")
        notes.append(f"{undetermined} undetermined (grey, at input position)")
    if display.n_nonfinite:
        notes.append(f"{counted(display.n_nonfinite, 'vertices')} non-finite (magenta)")
    if n_pulled_in:
        notes.append(
            f"{n_pulled_in} vertices off by more than {DISPLAY_CAP:g} × the bbox "
            "diagonal, drawn at that distance (colour shows the true error)"
        )
    exploded = display.n_nonfinite > 0 or (
        np.isfinite(display.max_error) and display.max_error > 1e-9 * diagonal
    )
    if result.method == "paper" and result.visiting_order.shape[0] and exploded:
        notes.append(
            f"eq. (3) amplified round-off over {depth} BFS layers: the paper's propagation "
            "is unstable on this mesh"
        )
    if display.log:
        notes.append(f"zero errors drawn as {ERROR_FLOOR:g}")
    return " | ".join(parts) + ("\n" + "; ".join(notes) if notes else "")
