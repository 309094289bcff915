"""``mesh-duality figures``: every file it lists, what the images show, the numbers it writes.

One run of every figure on a small irregular sphere (written to a temporary file, so every
triangle figure uses it) is shared by most tests; a few tests run single figures on meshes
with other Table 1 classes, without a display, or twice with a seed.

Image regression: panels are compared with the references in tests/data/figure_refs with a
tolerance (mean absolute difference and share of very different pixels, like
pytest-pyvista's ``verify_image_cache``). Refresh them on purpose with
``MESH_DUALITY_UPDATE_FIGURE_REFS=1 pytest tests/test_figures.py`` and look at them.
"""

from __future__ import annotations

import io
import json
import os
import re
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
from PIL import Image

from mesh_duality.app.cli import main
from mesh_duality.app.commands.figures import ProgressBar
from mesh_duality.app.commands.gui import HEADLESS_HINT
from mesh_duality.app.csv_columns import read_columns_csv as read_csv
from mesh_duality.app.figures import FIGURE_NAMES
from mesh_duality.app.scene.palette import PAPER_PALETTE, hex_to_rgb
from mesh_duality.core import generators as g
from mesh_duality.core.claims import CLAIM_IDS
from mesh_duality.core.io import read_polygons, write_mesh
from mesh_duality.core.reconstruction.methods import odd_odd_edges
from tests.cli_process import run_cli
from tests.meshes import bipyramid

ROOT = Path(__file__).resolve().parent.parent
REFS = Path(__file__).resolve().parent / "data" / "figure_refs"
UPDATE_REFS = os.environ.get("MESH_DUALITY_UPDATE_FIGURE_REFS") == "1"
SIZE = "240x180"
SEED = 3
LAMBDA, MU = 0.6, -0.5640

CLASS_OF_K = {"yellow": (1, 1), "cyan": (2, 5), "blue": (6, 6), "red": (7, 9), "black": (10, 10**9)}
"""Table 1 by hand (PAPER-NOTES convention 5), independent of core.table1."""


def small_mesh():
    return g.random_edge_flips(g.icosphere(2), 0.1, 1)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """Every figure on the small mesh: (mesh, output directory, manifest)."""
    base = tmp_path_factory.mktemp("figures")
    mesh = small_mesh()
    path = base / "small.npz"
    write_mesh(path, mesh)
    out = base / "out"
    code = main(["figures", str(path), "--out", str(out), "--size", SIZE, "--seed", str(SEED)])
    assert code == 0
    manifest = json.loads((out / "manifest.json").read_text("utf-8"))
    return mesh, out, manifest


def rgb(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB")).astype(np.int16)


def pixels_near(image: np.ndarray, colour: np.ndarray, tolerance: int = 4) -> int:
    return int(np.all(np.abs(image - colour.astype(np.int16)) <= tolerance, axis=-1).sum())


def column(csv: dict[str, list[str]], name: str) -> np.ndarray:
    return np.array([float(x) for x in csv[name]])


def valences(faces: np.ndarray, n: int) -> np.ndarray:
    return np.bincount(np.asarray(faces).ravel(), minlength=n)


# ---------------------------------------------------------------------- files
def test_the_small_mesh_has_an_odd_odd_edge_so_every_figure_has_something_to_show():
    assert odd_odd_edges(small_mesh().topology).shape[0] > 0


def test_every_file_the_manifest_lists_exists_and_every_file_is_listed(small):
    _, out, manifest = small
    listed = {f["path"] for f in manifest["files"]}
    on_disk = {p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file()}
    assert listed == on_disk - {"manifest.json"}
    assert set(manifest["figures"]) == set(FIGURE_NAMES)
    for name in FIGURE_NAMES:
        if name != "claims":
            assert f"{name}.png" in listed, name  # one composed image per figure


def test_manifest_records_mesh_counts_parameters_and_figure_of_every_file(small):
    mesh, _, manifest = small
    assert manifest["settings"]["seed"] == SEED
    # the VTK window that rendered (EGL where available, VTK's default where it falls back)
    assert re.fullmatch(r"vtk\w*RenderWindow", manifest["renderer"]), manifest["renderer"]
    for record in manifest["files"]:
        assert record["figure"] in FIGURE_NAMES
        assert record["kind"] in {
            *("figure", "figure-pdf", "caption", "panel", "plot-svg", "plot-pdf"),
            *("csv", "markdown", "image"),
        }
        if record["figure"] == "fig5":  # the quad mesh: the small mesh has no quads
            assert record["mesh"]["name"] == "cross_quad.off"
            continue
        assert (record["mesh"]["n_vertices"], record["mesh"]["n_faces"]) == (162, 320)
        assert record["mesh"]["n_edges"] == mesh.n_edges
    params = manifest["figures"]["fig9"]["parameters"]
    assert (params["lambda"], params["mu"], params["k"], params["seed"]) == (LAMBDA, MU, 20, SEED)
    assert manifest["figures"]["fig10"]["parameters"]["k"] == 10


def test_captions_state_the_mesh_its_counts_and_the_parameters(small):
    _, _, manifest = small
    for name, figure in manifest["figures"].items():
        caption = figure["caption"]
        if name == "fig5":
            assert "cross_quad.off (40 vertices, 38 faces" in caption
        elif name != "claims":
            assert "small.npz (162 vertices, 320 faces, 480 edges, genus 0, closed)" in caption
    assert "λ = 0.6, μ = -0.564, k = 20" in manifest["figures"]["fig9"]["caption"]
    assert "e = 5.0·10⁻⁶" in manifest["figures"]["fig6"]["caption"]


def test_every_png_shows_something(small):
    _, out, manifest = small
    pngs = [out / f["path"] for f in manifest["files"] if f["path"].endswith(".png")]
    assert len(pngs) >= 40
    for path in pngs:
        image = rgb(path)
        non_white = np.any(image < 235, axis=-1).mean()
        assert image.std() > 8 and non_white > 0.02, path.name


def test_plots_are_also_svg(small):
    _, out, manifest = small
    svgs = [f for f in manifest["files"] if f["kind"] == "plot-svg"]
    panels = {(f["figure"], f["panel"]) for f in svgs}
    assert {("fig6", "a"), ("fig6", "b"), ("fig7", "e"), ("fig9", "h"), ("fig10", "g")} <= panels
    for f in svgs:
        text = (out / f["path"]).read_text("utf-8")
        assert text.lstrip().startswith("<?xml") and "<svg" in text


# ---------------------------------------------------------------------- images
@pytest.mark.parametrize(
    "mesh_factory, present",
    [
        (small_mesh, {"cyan", "blue", "red"}),
        (lambda: bipyramid(12), {"cyan", "black"}),
        (lambda: g.grid(5, 4), {"yellow", "cyan", "blue"}),
    ],
    ids=["sphere", "bipyramid", "grid"],
)
def test_fig4b_shows_exactly_the_table1_colours_the_mesh_has(tmp_path, mesh_factory, present):
    mesh = mesh_factory()
    k = valences(mesh.faces, mesh.n_vertices)
    by_hand = {name for name, (lo, hi) in CLASS_OF_K.items() if np.any((k >= lo) & (k <= hi))}
    assert by_hand == present  # the mesh is what the test thinks it is
    path = tmp_path / "mesh.npz"
    write_mesh(path, mesh)
    out = tmp_path / "out"
    assert main(["figures", str(path), "--only", "fig4", "--out", str(out), "--size", SIZE]) == 0
    image = rgb(out / "fig4" / "fig4b.png")
    for name, colour in PAPER_PALETTE.items():
        count = pixels_near(image, hex_to_rgb(colour))
        if name in present:
            assert count >= 12, f"{name} is missing from fig4b"
        else:
            assert count == 0, f"{name} appears in fig4b but the mesh has no such vertex"


def test_fig4_counts_an_open_dual_as_convention_6_does(tmp_path):
    # a 5 × 4 grid of split squares: 6 · 5 = 30 vertices, 18 of them on the boundary, 40
    # faces, 25 + 24 + 20 = 69 edges, 18 of them on the boundary (χ = 1); its dual: 40
    # vertices, 51 edges, 12 closed faces and 18 open chains (40 − 51 + 12 = 1)
    mesh = g.grid(5, 4)
    assert (mesh.n_vertices, mesh.n_faces, mesh.n_edges) == (30, 40, 69)
    path = tmp_path / "grid.npz"
    write_mesh(path, mesh)
    out = tmp_path / "out"
    assert main(["figures", str(path), "--only", "fig4", "--out", str(out), "--size", SIZE]) == 0
    manifest = json.loads((out / "manifest.json").read_text("utf-8"))
    caption = manifest["figures"]["fig4"]["caption"]
    assert "40 vertices (one per face of M), 12 faces (one per internal vertex of M)" in caption
    assert "and 18 open chains" in caption and "51 edges; χ(M′) = 1 = χ(M)" in caption


def _compare(actual: Path, name: str) -> None:
    ref = REFS / name
    if UPDATE_REFS or not ref.exists():
        if not UPDATE_REFS:
            pytest.fail(f"no reference {ref}; run with MESH_DUALITY_UPDATE_FIGURE_REFS=1")
        REFS.mkdir(parents=True, exist_ok=True)
        Image.open(actual).save(ref)
        return
    a, b = rgb(actual), rgb(ref)
    assert a.shape == b.shape, f"{name}: size {a.shape} != reference {b.shape}"
    diff = np.abs(a - b).max(axis=-1)
    mean_error = float(diff.mean())
    far = float((diff > 64).mean())
    assert mean_error < 3.0 and far < 0.02, (
        f"{name} differs from its reference: mean |Δ| = {mean_error:.2f}, "
        f"{100 * far:.2f} % of pixels off by > 64"
    )


def _matplotlib_version() -> tuple[int, ...]:
    import matplotlib

    return tuple(int(part) for part in matplotlib.__version__.split(".")[:2])


NEWEST_MATPLOTLIB = pytest.mark.skipif(
    _matplotlib_version() < (3, 10),
    reason="Fig. 6a's chart reference was approved as matplotlib >= 3.10 draws it; the floor "
    "3.8 draws it otherwise (mean |Δ| 13 of 255); its numbers are checked at every version",
)


@pytest.mark.parametrize(
    "path, ref",
    [
        ("fig2/fig2.png", "fig2.png"),
        ("fig4/fig4b.png", "fig4b.png"),
        ("fig5/fig5b.png", "fig5b.png"),
        pytest.param("fig6/fig6a.png", "fig6a.png", marks=NEWEST_MATPLOTLIB),
        ("table1/table1.png", "table1.png"),
    ],
)
def test_panels_match_their_reference_images(small, path, ref):
    _, out, _ = small
    _compare(out / path, ref)


def test_the_image_comparison_notices_a_changed_image(small, tmp_path):
    _, out, _ = small
    image = Image.open(out / "fig4" / "fig4b.png").convert("RGB")
    changed = np.asarray(image).copy()
    h, w, _ = changed.shape
    changed[h // 4 : 3 * h // 4, w // 4 : 3 * w // 4] = (255, 0, 255)
    path = tmp_path / "changed.png"
    Image.fromarray(changed).save(path)
    if UPDATE_REFS:
        pytest.skip("references are being refreshed")
    with pytest.raises(AssertionError, match="differs from its reference"):
        _compare(path, "fig4b.png")


# ---------------------------------------------------------------------- numbers
def _hand_paper_reconstruction(faces: np.ndarray, b: np.ndarray, seeds: dict, start: int):
    """Eq. (3) by hand, as the paper propagates: BFS layers of faces (sharing an edge) from
    the seed face ``start``, each layer in increasing face index; a face with one unknown
    vertex gives it u = 3 b − (its two known vertices) from the positions known when the
    layer begins, the first face of the layer that reaches a vertex giving it. Returns the
    points it determined and the faces in visiting order. Independent of core.reconstruction."""
    faces = [tuple(int(x) for x in f) for f in faces]
    by_edge: dict[frozenset, list[int]] = {}
    for f, tri in enumerate(faces):
        for i in range(3):
            by_edge.setdefault(frozenset((tri[i], tri[(i + 1) % 3])), []).append(f)
    points = {vertex: np.asarray(p, dtype=float) for vertex, p in seeds.items()}
    seen, layer, order = {start}, [start], []
    while layer:
        order += layer
        found: dict[int, np.ndarray] = {}
        for f in layer:
            unknown = [x for x in faces[f] if x not in points]
            if len(unknown) == 1 and unknown[0] not in found:
                p, q = (points[x] for x in faces[f] if x in points)
                found[unknown[0]] = 3.0 * b[f] - p - q
        points.update(found)
        reached = {
            g
            for f in layer
            for i in range(3)
            for g in by_edge[frozenset((faces[f][i], faces[f][(i + 1) % 3]))]
            if g not in seen
        }
        seen |= reached
        layer = sorted(reached)
    return points, order


def _hand_fan_sum(faces: np.ndarray, b: np.ndarray, v: int, w: int) -> np.ndarray:
    """α = Σ (−1)^(i+1) b_i over VF(v) in fan order from w (conventions 2–3): f_1 holds the
    oriented edge v → w, f_(i+1) the edge v → (the third vertex of f_i)."""
    face_of = {}
    for f, (x, y, z) in enumerate(np.asarray(faces).tolist()):
        for p, q, r in ((x, y, z), (y, z, x), (z, x, y)):
            face_of[(p, q)] = (f, r)
    total, sign, a = np.zeros(3), 1.0, w
    while True:
        f, a = face_of[(v, a)]
        total += sign * b[f]
        sign = -sign
        if a == w:
            return total


def _hand_normals(points: np.ndarray, faces: np.ndarray) -> np.ndarray:
    p = points[faces]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def _hand_noise(mesh, seed_edge, start: int, e: float, dual_vertex: int | None):
    """d_v, d_n of the paper's reconstruction with (a) both seeds + e (``dual_vertex``
    None) or (b) b_j + e, against the same reconstruction of the unperturbed input."""
    faces, v, w = np.asarray(mesh.faces), int(seed_edge[0]), int(seed_edge[1])
    b = mesh.points[faces].mean(axis=1)  # B = N_FV P (eq. 5), by hand

    def rebuilt(bary: np.ndarray, shift: float) -> np.ndarray:
        alpha, beta = _hand_fan_sum(faces, bary, v, w), _hand_fan_sum(faces, bary, w, v)
        seeds = {v: 2 * beta - alpha + shift, w: 2 * alpha - beta + shift}  # eq. (4)
        points, _ = _hand_paper_reconstruction(faces, bary, seeds, start)
        return np.array([points[i] for i in range(mesh.n_vertices)])

    clean = rebuilt(b, 0.0)
    if dual_vertex is None:
        noisy = rebuilt(b, e)
    else:
        moved = b.copy()
        moved[dual_vertex] += e
        noisy = rebuilt(moved, 0.0)
    d_v = np.linalg.norm(noisy - clean, axis=1)
    d_n = np.linalg.norm(_hand_normals(clean, faces) - _hand_normals(noisy, faces), axis=1)
    return np.sort(d_v), np.sort(d_n)


def test_fig6_csv_is_the_paper_experiment_computed_by_hand(small):
    """Fig. 6's numbers against eqs. (3)–(4) run by hand on positions (not on deviations,
    as core.reconstruction.noise does): the reconstruction of the perturbed input minus
    that of the clean one."""
    mesh, out, manifest = small
    record = manifest["figures"]["fig6"]
    params, measured = record["parameters"], record["measured"]
    v, w = params["seed_edge"]
    faces = np.asarray(mesh.faces)
    on_vw = [f for f, tri in enumerate(faces.tolist()) if v in tri and w in tri]
    start = min(on_vw)  # the seed face: the first face of the seed edge
    b = mesh.points[faces].mean(axis=1)
    _, order = _hand_paper_reconstruction(faces, b, {v: mesh.points[v], w: mesh.points[w]}, start)
    assert params["dual_vertex"] == order[1]  # "the first face visited after the seed face"
    e = params["epsilon"]
    for letter, dual_vertex, notes in (
        ("a", None, measured["seeds"]),
        ("b", params["dual_vertex"], measured["dual_vertex"]),
    ):
        csv = read_csv(out / "fig6" / f"fig6{letter}.csv")
        d_v, d_n = _hand_noise(mesh, (v, w), start, e, dual_vertex)
        assert d_v.max() > 10 * e  # amplified: a real experiment, not zeros
        np.testing.assert_allclose(column(csv, "d_v_sorted"), d_v, rtol=1e-6, atol=1e-12 * e)
        np.testing.assert_allclose(column(csv, "d_n_sorted"), d_n, rtol=1e-5, atol=1e-9 * e)
        assert notes["max_d_v"] == pytest.approx(d_v.max(), rel=1e-6)
        twice, _ = _hand_noise(mesh, (v, w), start, 2 * e, dual_vertex)
        assert twice.max() / d_v.max() == pytest.approx(2.0, rel=1e-6)  # linear in e
        assert notes["linearity_2e"] == pytest.approx(2.0, rel=1e-6)
    assert np.all(np.diff(column(read_csv(out / "fig6" / "fig6a.csv"), "d_v_sorted")) >= 0)


def _hand_operators(faces: np.ndarray, n_v: int):
    """N_FV, N_VF and L' = I − N_FF built here from F alone (eq. 5 ff., uniform weights)."""
    n_f = faces.shape[0]
    rows = np.repeat(np.arange(n_f), 3)
    fv = sp.csr_matrix((np.full(3 * n_f, 1 / 3), (rows, faces.ravel())), shape=(n_f, n_v))
    inc = sp.csr_matrix((np.ones(3 * n_f), (faces.ravel(), rows)), shape=(n_v, n_f))
    vf = sp.diags(1.0 / np.asarray(inc.sum(axis=1)).ravel()) @ inc
    shared = (sp.csr_matrix((np.ones(3 * n_f), (rows, faces.ravel()))) @ inc).tocoo()
    adjacent = (shared.data == 2) & (shared.row != shared.col)  # faces sharing an edge
    ff = sp.csr_matrix(
        (np.ones(adjacent.sum()), (shared.row[adjacent], shared.col[adjacent])), shape=(n_f, n_f)
    )
    ff = sp.diags(1.0 / np.asarray(ff.sum(axis=1)).ravel()) @ ff
    return fv, vf, sp.identity(n_f) - ff


def test_fig7_errors_are_eq8_and_taubin_computed_by_hand(small):
    mesh, out, _ = small
    fv, vf, dual_lap = _hand_operators(mesh.faces, mesh.n_vertices)
    b = fv @ mesh.points
    for _ in range(10):
        b = b - LAMBDA * (dual_lap @ b)
        b = b - MU * (dual_lap @ b)
    p_dual = vf @ b
    csv = read_csv(out / "fig7" / "fig7_vertex_errors.csv")
    np.testing.assert_allclose(
        column(csv, "d_v dual smoothing (eq. 8)"),
        np.linalg.norm(p_dual - mesh.points, axis=1),
        rtol=1e-9,
        atol=1e-14,
    )
    # Taubin by hand: L = I − N_VV with N_VV the neighbour average over the edges
    e = mesh.edges
    adj = sp.csr_matrix((np.ones(2 * len(e)), (np.r_[e[:, 0], e[:, 1]], np.r_[e[:, 1], e[:, 0]])))
    lap = sp.identity(mesh.n_vertices) - sp.diags(1.0 / np.asarray(adj.sum(1)).ravel()) @ adj
    p = mesh.points.copy()
    for _ in range(10):
        p = p - LAMBDA * (lap @ p)
        p = p - MU * (lap @ p)
    np.testing.assert_allclose(
        column(csv, "d_v Taubin λ|μ"),
        np.linalg.norm(p - mesh.points, axis=1),
        rtol=1e-9,
        atol=1e-14,
    )


def test_fig9_noise_is_normal_noise_of_the_seed(small):
    """The noisy input's d_v is |e_i| with e_i ~ N(0, (σℓ)²) drawn from the seed."""
    mesh, out, manifest = small
    sigma = manifest["figures"]["fig9"]["parameters"]["sigma_edge_lengths"]
    csv = read_csv(out / "fig9" / "fig9_vertex_errors.csv")
    amount = np.random.default_rng(SEED).normal(size=mesh.n_vertices) * sigma
    amount *= mesh.mean_edge_length
    np.testing.assert_allclose(column(csv, "d_v noisy input"), np.abs(amount), rtol=1e-9)


def test_fig9_sparsity_counts_are_those_of_l_and_l_dual(small):
    mesh, out, _ = small
    csv = read_csv(out / "fig9" / "fig9_sparsity.csv")
    # L has the diagonal and one entry per directed edge; L' the diagonal and 3 per face
    assert csv["nnz"] == [str(mesh.n_vertices + 2 * mesh.n_edges), str(4 * mesh.n_faces)]


def test_table1_counts_are_the_valence_classes(small):
    mesh, out, _ = small
    k = valences(mesh.faces, mesh.n_vertices)
    csv = read_csv(out / "table1" / "table1_counts.csv")
    counts = dict(zip(csv["class"], (int(c) for c in csv["count"]), strict=True))
    for name, (lo, hi) in CLASS_OF_K.items():
        assert counts[name] == int(((k >= lo) & (k <= hi)).sum())
    md = (out / "table1" / "table1.md").read_text("utf-8")
    assert "| Color |" in md and f"| blue | k = 6 | k = 6 | {counts['blue']} |" in md


def test_fig4_reconstruction_error_is_round_off_and_k_is_the_valence(small):
    mesh, out, manifest = small
    csv = read_csv(out / "fig4" / "fig4_vertices.csv")
    np.testing.assert_array_equal(column(csv, "k"), valences(mesh.faces, mesh.n_vertices))
    assert column(csv, "error").max() < 1e-12 * mesh.bounding_box_diagonal
    assert "the mesh is recovered from its dual alone" in manifest["figures"]["fig4"]["caption"]


def test_fig5_quads_stop_at_the_start_face_triangles_do_not(small):
    _, out, manifest = small
    csv = read_csv(out / "fig5" / "fig5_vertices.csv")
    quads = read_polygons(ROOT / "assets" / "cross_quad.off")
    # a quad next to the known one shares one edge (2 of its 4 vertices): nothing follows
    assert column(csv, "quad_determined").sum() == 4
    assert column(csv, "triangulated_determined").sum() == quads.n_points
    assert manifest["figures"]["fig5"]["measured"]["quad_rounds"] == 0


def test_fig2_signs_alternate_and_eq2_holds_at_v(small):
    mesh, out, manifest = small
    csv = read_csv(out / "fig2" / "fig2_barycenters.csv")
    params = manifest["figures"]["fig2"]["parameters"]
    v, w, k = params["vertex_v"], params["vertex_w"], params["k"]
    assert k % 2 == 1 and w in mesh.vertex_vertices.row(v)
    order = np.argsort(column(csv, "term"))
    signs = column(csv, "sign")[order]
    np.testing.assert_array_equal(signs, [(-1) ** i for i in range(k)])
    b = np.stack([column(csv, f"b_{a}") for a in "xyz"], axis=1)[order]
    np.testing.assert_allclose(
        3 * (signs[:, None] * b).sum(axis=0), mesh.points[v] + 2 * mesh.points[w], atol=1e-12
    )


def test_fig8_masks_are_the_uniform_rows(small):
    _, out, manifest = small
    csv = read_csv(out / "fig8" / "fig8_masks.csv")
    k = manifest["figures"]["fig8"]["parameters"]["k"]
    kinds = np.array(csv["mask"])
    weights = column(csv, "weight")
    np.testing.assert_allclose(weights[kinds == "primal"], 1.0 / k)
    np.testing.assert_allclose(weights[kinds == "dual"], 1.0 / 3.0)  # closed: 3 neighbours
    assert (kinds == "dual").sum() == 3 * k


def test_claims_report_every_claim_of_the_registry(small):
    mesh, out, _ = small
    text = (out / "claims.md").read_text("utf-8")
    for needle in ("Theorem 1", "eᵏ", "O(n_V³)", "−μ > λ > 0", "1/λ + 1/μ = 0.1", "N_FF"):
        assert needle in text
    # the counter-examples it points to are the project's own docs, cited inside the repository
    assert "docs/PAPER-NOTES.md, section “Counter-examples”" in text
    assert not re.search(r"\s/[a-z]+/", text)  # no absolute path (a file outside the project)
    notes = (ROOT / "docs" / "PAPER-NOTES.md").read_text(encoding="utf-8")
    assert "\n## Counter-examples\n" in notes
    csv = read_csv(out / "claims" / "claims.csv")
    assert csv["id"] == list(CLAIM_IDS)
    verdicts = dict(zip(csv["id"], csv["verdict"], strict=True))
    assert verdicts["theorem1"] == "holds"
    assert verdicts["taubin_rule"] == verdicts["g_bound"] == "fails"  # 0.6, −0.5640
    # a closed mesh: 3 n_F = 2 n_E non-zeros in N_FF and N_VV, no storage saving
    assert 3 * mesh.n_faces == 2 * mesh.n_edges and verdicts["nff_storage"] == "fails"


# ---------------------------------------------------------------------- command
@pytest.mark.slow
def test_runs_without_a_display(tmp_path):
    """pytest-xvfb sets DISPLAY for the session: the subprocess gets none."""
    path = tmp_path / "mesh.npz"
    write_mesh(path, small_mesh())
    out = tmp_path / "out"
    result = run_cli(  # (in a fresh process, without DISPLAY or WAYLAND_DISPLAY)
        "figures", str(path), "--only", "fig2,table1", "--out", str(out), "--size", "160x120"
    )
    assert result.returncode == 0, result.stderr
    manifest = json.loads((out / "manifest.json").read_text("utf-8"))
    # what matters without a display: a VTK window rendered real pictures (not blank)
    assert re.fullmatch(r"vtk\w*RenderWindow", manifest["renderer"]), manifest["renderer"]
    assert all((out / f["path"]).is_file() for f in manifest["files"])
    fig2 = Image.open(out / "fig2.png").convert("RGB")
    assert len(fig2.getcolors(maxcolors=1 << 16) or range(1 << 16)) > 10  # shaded, not empty
    # stderr is not a terminal: one plain progress line per figure, a line for each step
    # still running after a second (app.commands.slow_steps), no X warnings
    lines = result.stderr.strip().splitlines()
    done = [line for line in lines if line.startswith("figures [")]
    step = r"figures: \[[12]/2\] (fig2|table1): .+ …"
    slow = [line for line in lines if re.fullmatch(step, line)]
    assert len(done) == 2 and len(done) + len(slow) == len(lines), result.stderr
    assert "wrote" in result.stdout


def test_the_same_seed_gives_the_same_files_and_another_seed_other_noise(tmp_path):
    path = tmp_path / "mesh.npz"
    write_mesh(path, small_mesh())

    def fig9(seed: int, name: str) -> tuple[bytes, bytes]:
        out = tmp_path / name
        argv = ["figures", str(path), "--only", "fig9", "--out", str(out), "--size", "120x90"]
        assert main([*argv, "--seed", str(seed)]) == 0
        return (
            (out / "fig9" / "fig9_vertex_errors.csv").read_bytes(),
            (out / "fig9" / "fig9b.png").read_bytes(),
        )

    first, again, other = fig9(7, "a"), fig9(7, "b"), fig9(8, "c")
    assert first == again
    assert first[0] != other[0]


def test_bad_arguments_are_refused_with_one_line(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["figures", "--only", "fig4,fig99"])
    assert exit_info.value.code == 2
    assert "unknown figure fig99" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_info:
        main(["figures", "--size", "big"])
    assert exit_info.value.code == 2
    assert "expected WxH" in capsys.readouterr().err
    quads = ROOT / "assets" / "cross_quad.off"
    assert main(["figures", str(quads), "--only", "fig4", "--out", str(tmp_path)]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "only fig5 takes a polygon mesh" in err[0]
    assert main(["figures", "--size", "10x10", "--out", str(tmp_path)]) == 3


def test_headless_hint_says_how_to_render_the_figures():
    assert "scripts/run.sh figures --out" in HEADLESS_HINT
    assert (Path(__file__).resolve().parents[1] / "scripts" / "run.sh").is_file()


def test_progress_bar_redraws_one_line_on_a_terminal_and_prints_lines_otherwise():
    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    for stream, tty in ((Terminal(), True), (io.StringIO(), False)):
        bar = ProgressBar(2, stream)
        bar.begin("fig1", 0, 2)
        bar.status("rendering (a)")
        bar.done("fig1", 0, 2, 1.25)
        bar.begin("fig2", 1, 2)
        bar.done("fig2", 1, 2, 0.5)
        bar.finish()
        text = stream.getvalue()
        if tty:
            assert text.count("\n") == 1 and text.count("\r") >= 5
            last = text.rstrip("\n").split("\r")[-1]
            assert "[" + "#" * 28 + "] 2/2" in last and "fig2: done in 0.5 s" in last
            assert "rendering (a)" in text
        else:
            assert "\r" not in text
            lines = text.splitlines()
            assert len(lines) == 2 and lines[0].startswith("figures [ 1/2] fig1 done in 1.2 s")


def test_a_missing_mesh_file_is_refused(tmp_path, capsys):
    assert main(["figures", str(tmp_path / "nope.off"), "--out", str(tmp_path / "o")]) == 3
    assert capsys.readouterr().err.startswith("error:")
    assert not (tmp_path / "o").exists()


def test_a_mesh_without_seed_edge_still_gets_figs_3_and_6_saying_why(tmp_path):
    mesh = g.icosphere(2)  # valence-5 vertices are never adjacent: no odd–odd edge
    assert odd_odd_edges(mesh.topology).shape[0] == 0
    path = tmp_path / "sphere.npz"
    write_mesh(path, mesh)
    out = tmp_path / "out"
    argv = ["figures", str(path), "--only", "fig3,fig6", "--out", str(out), "--size", "160x120"]
    assert main(argv) == 0
    manifest = json.loads((out / "manifest.json").read_text("utf-8"))
    assert "eq. (4) has no seed" in manifest["figures"]["fig3"]["caption"]
    assert "neither experiment can run" in manifest["figures"]["fig6"]["caption"]
    assert (out / "fig6.png").is_file() and (out / "fig6" / "fig6a.svg").is_file()
