# %% [markdown]
# # Triangle mesh duality from Python
#
# A notebook-style tour of `core` (run it as a script, or cell by cell in Jupyter / VS Code):
# load the paper's cow, build its dual, colour it by Table 1, rebuild the mesh from the dual
# alone, perturb the reconstruction (Sec. 4.3) and smooth (Sec. 5, eq. 8). Every number is
# printed; nothing here needs a display, Qt or VTK. It uses the installed package
# (`pip install .`, or the checkout's editable install), so it runs from any folder:
#
#     python examples/notebook.py [MESH]

# %%
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from mesh_duality import core
from mesh_duality.app.assets import default_mesh_path  # the shipped cow, installed or in a checkout
from mesh_duality.core import table1

# the paper's parameters: the noise e (Sec. 4.3), lambda, mu and the iterations (Sec. 5)
from mesh_duality.core.reconstruction.noise import PAPER_EPSILON
from mesh_duality.core.smoothing import perturbation, transfer

PAPER_LAMBDA, PAPER_MU = core.smoothing.PAPER_LAMBDA, core.smoothing.PAPER_MU
PAPER_ITERATIONS = core.smoothing.PAPER_ITERATIONS

path = Path(sys.argv[1]) if len(sys.argv) > 1 else default_mesh_path()

# %% [markdown]
# ## The mesh and its dual (Sec. 3, Fig. 4a)

# %%
mesh = core.read_mesh(path)
print(
    f"mesh: {path.name}: {mesh.n_vertices} vertices, {mesh.n_faces} faces, "
    f"{mesh.n_edges} edges, genus {mesh.genus}"
)

dual = core.dual_mesh(mesh)
print(
    f"dual: {dual.n_dual_vertices} vertices, {dual.n_dual_faces} faces, "
    f"{dual.n_dual_edges} edges, chi {dual.euler_characteristic} "
    f"(primal chi {mesh.euler_characteristic})"
)

# %% [markdown]
# ## Table 1: dual faces by their number of vertices k (Fig. 4b)

# %%
for name in table1.CLASS_NAMES:
    print(f"table1 {name:6s} {table1.CLASS_RANGES[name]:10s} {dual.class_counts[name]}")

# %% [markdown]
# ## Theorem 1 (eqs. 1–2) and the reconstruction from the dual alone (Sec. 4.2, Fig. 4c)

# %%
residuals = core.theorem1_residuals(mesh)
print(f"theorem1 max relative residual {residuals.max_relative:.3e}")

for method in ("paper", "auto"):
    rec = core.reconstruct(dual, method)
    error = np.linalg.norm(rec.points - mesh.points, axis=1).max()
    print(
        f"reconstruct {method} -> {rec.method}: reconstructed {rec.reconstructed}, "
        f"max vertex error {error:.3e}, seeds {rec.seed_edges.shape[0]}"
    )

# %% [markdown]
# ## Noise on the reconstruction (Sec. 4.3, Fig. 6)

# %%
noise = core.noise_propagation(mesh, "seeds", epsilon=PAPER_EPSILON)
doubled = core.noise_propagation(mesh, "seeds", epsilon=2 * PAPER_EPSILON)
print(
    f"noise e {PAPER_EPSILON:g}: max d_v {noise.c_v:.6e}, max d_n {noise.c_n:.6e}, "
    f"depth {noise.max_bfs_depth}, growth per ring {noise.growth_per_ring:.4f}, "
    f"d_v(2e)/d_v(e) {doubled.c_v / noise.c_v:.6f}"
)

# %% [markdown]
# ## Dual Laplacian smoothing against Taubin (Sec. 5, eq. 8, Figs. 7, 9)

# %%
noisy = perturbation.normal_noise(mesh, 0.3, seed=0)
dual_smoothed = mesh.with_points(
    core.smooth(noisy, "dual", PAPER_LAMBDA, PAPER_MU, PAPER_ITERATIONS).points
)
taubin = mesh.with_points(
    core.smooth(noisy, "taubin", PAPER_LAMBDA, PAPER_MU, PAPER_ITERATIONS).points
)
for name, result in (("noisy", noisy), ("dual", dual_smoothed), ("taubin", taubin)):
    c = core.compare(result, mesh)
    print(
        f"smooth {name:6s} rms d_v {c.rms_vertex_error:.6e}, "
        f"mean normal angle {c.mean_normal_angle_deg:.3f} deg, volume ratio "
        f"{c.volume_ratio:.6f}"
    )

claims = transfer.parameter_claims(PAPER_LAMBDA, PAPER_MU)
print(
    f"paper lambda, mu: 1/l + 1/m = {claims.k_pb:.6f}, g = {claims.g:.6f}, failing: "
    f"{', '.join(c.name for c in claims.failing)}"
)

# %% [markdown]
# ## A mesh the dual cannot identify (PAPER-NOTES errata)

# %%
octahedron = core.octahedron()
rec = core.reconstruct(core.dual_mesh(octahedron), "auto")
print(f"octahedron: kernel dimension {rec.kernel.dimension}, reconstructed {rec.reconstructed}")
