"""The Noise tab's text (Qt-free): what was perturbed, and the readout under the view."""

from __future__ import annotations

import math

import numpy as np

from ....core.mesh import TriMesh
from ....core.reconstruction.noise import NoiseResult


def describe_result(result: NoiseResult, plain: bool) -> str:
    """What was perturbed, in words (HTML unless ``plain``)."""
    if result.target == "seeds":
        if result.method != "paper":
            return (
                f"the dual vertices of the seed fans moved by e = {result.epsilon:.3e} on x, y, z"
            )
        return f"seeds v, w moved by e = {result.epsilon:.3e} on x, y, z"
    if result.target == "dual-vertex":
        j = result.dual_vertex
        name = f"b_{j}" if plain else f"b<sub>{j}</sub>"
        return f"dual vertex {name} (face {j}) moved by e = {result.epsilon:.3e} on x, y, z"
    return f"every dual vertex, Gaussian σ = {result.sigma:.3e}"


def input_size(result: NoiseResult) -> float:
    """‖δ‖ of one perturbed point: √3·e for e on x, y, z; √3·σ for Gaussian noise."""
    size = result.sigma if result.target == "all" and result.sigma is not None else result.epsilon
    return math.sqrt(3.0) * float(size)


def readout_html(mesh: TriMesh, result: NoiseResult, linearity: float | None) -> str:
    """The readout table (HTML): seed edge, what was perturbed and whether the propagation
    uses it, method, max d_v in units of e, amplification, max d_n, BFS depth, growth per
    ring and the linearity check max d_v(2e) / max d_v(e)."""
    rows = [("Perturbed", describe_result(result, plain=False))]
    if result.seed_edge is not None:
        v, w = (int(i) for i in result.seed_edge)
        valence = mesh.vertex_valence
        seed = f"({v}, {w}); valences {valence[v]}, {valence[w]} (odd, internal)"
        rows.insert(0, ("Seed edge (v, w)", seed))
    if result.target == "dual-vertex":
        j = int(result.dual_vertex)
        in_fans = result.seed_edge is not None and j in (
            set(mesh.vertex_faces.row(v)) | set(mesh.vertex_faces.row(w))
        )
        if not result.used_by_propagation:
            used = "<b style='color:#a05a00'>not used</b> by the propagation: zero error"
        elif in_fans:
            used = "used: in the seed fans, so it moves v, w through eq. (4)"
        else:
            used = "used: its eq. (3) determines a vertex"
        rows.append((f"Dual vertex b<sub>{j}</sub>", used))
    amplification = ""
    if result.target != "all" and result.epsilon > 0:
        amplification = (  # in units of e, as the CLI and the Claims tab say it
            f" = {result.c_v / result.epsilon:.4g} e"
            f" ({result.c_v / (math.sqrt(3.0) * result.epsilon):.4g} × ‖e(1,1,1)‖)"
        )
    growth = result.growth_per_ring
    method = result.method
    if result.alpha is not None:
        method += f" (α = {result.alpha:.3g}, {result.alpha_choice})"
    d_n = f"{result.c_n:.4e}" if math.isfinite(result.c_n) else "— (no face with an area)"
    if result.skipped_faces:
        d_n += f"; {result.skipped_faces} zero-area faces skipped"
    rows += [
        ("Method", method),
        ("max d<sub>v</sub> (C<sub>V</sub>)", f"{result.c_v:.4e}{amplification}"),
        (
            "Amplification",
            f"{result.amplification:.4g} (max d_v / largest entry of the perturbation)",
        ),
        ("max d<sub>n</sub> (C<sub>N</sub>)", d_n),
        ("BFS depth", f"{result.max_bfs_depth} rings" if result.has_depth else "— (no BFS)"),
        (
            "Growth per ring r",
            (f"{growth:.4f} (fit of max d<sub>v</sub> ≈ C·r<sup>k</sup>)")
            if np.isfinite(growth)
            else "— (fewer than 3 depths with an error)",
        ),
    ]
    if result.components > 1:
        rows.append(
            ("Components", f"{result.components}; measured on {result.components_measured}")
        )
    if linearity is not None and np.isfinite(linearity):
        rows.append(
            (
                "Linearity",
                f"max d<sub>v</sub>(2e) / max d<sub>v</sub>(e) = {linearity:.6f}: the "
                "error is linear in e, not ∝ e<sup>k</sup> as Sec. 4.3 says",
            )
        )
    cells = "".join(
        f"<tr><td style='padding-right:10px'><b>{k}</b></td><td>{val}</td></tr>" for k, val in rows
    )
    return f"<table cellspacing='0' cellpadding='1'>{cells}</table>"
