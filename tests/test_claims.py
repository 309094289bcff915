"""The claims registry on meshes whose answers are known by hand, and the claims command."""

from __future__ import annotations

import json

import numpy as np
import pytest

from mesh_duality.app.claim_views import CLAIM_VIEWS, VIEWS, claim_view
from mesh_duality.app.cli import main
from mesh_duality.core import generators as g
from mesh_duality.core.claims import (
    CLAIM_IDS,
    PARAMETER_CLAIM_IDS,
    VERDICTS,
    check_claims,
    claim,
    verdict_counts,
)
from mesh_duality.core.errors import MeshError, ParameterError
from mesh_duality.core.operators import average_fv
from tests.meshes import bipyramid

REQUIRED_IDS = {
    "theorem1",
    "theorem2_condition",
    "eq4_seed",
    "genus_invariance",
    "linear_cost",
    "noise_growth_ek",
    "eq3_stability",
    "lsq_cubic_cost",
    "taubin_rule",
    "g_bound",
    "dual_taubin_convergence",
    "nff_storage",
}
"""The brief's ids; the registry adds footnote2_split and lsq_approximate (PAPER-NOTES errata)."""


def verdicts(mesh, **kwargs) -> dict[str, str]:
    return {k: r.verdict for k, r in check_claims(mesh, **kwargs).items()}


@pytest.fixture(scope="module")
def icosahedron():
    return g.icosahedron()


@pytest.fixture(scope="module")
def icosphere2():
    return g.icosphere(2)


@pytest.fixture(scope="module")
def random_sphere():
    return g.random_edge_flips(g.icosphere(3), 0.1)


# ------------------------------------------------------------------------ the registry
def test_registry_has_every_claim_of_the_brief_and_the_errata():
    assert REQUIRED_IDS <= set(CLAIM_IDS)
    assert {"footnote2_split", "lsq_approximate"} <= set(CLAIM_IDS)
    assert len(set(CLAIM_IDS)) == len(CLAIM_IDS)
    assert set(PARAMETER_CLAIM_IDS) == {"taubin_rule", "g_bound", "dual_taubin_convergence"}
    for claim_id in CLAIM_IDS:
        assert claim(claim_id).id == claim_id and CLAIM_VIEWS[claim_id] in VIEWS


def test_unknown_claim_id_is_refused_by_name():
    with pytest.raises(ParameterError, match="no_such_claim"):
        check_claims(g.icosahedron(), ids=["no_such_claim"])


def test_every_result_has_a_verdict_statement_evidence_and_view(icosahedron):
    results = check_claims(icosahedron)
    assert list(results) == list(CLAIM_IDS)
    for r in results.values():
        assert r.verdict in VERDICTS
        assert r.statement and r.summary and r.source
        assert isinstance(r.evidence, dict) and r.evidence
        assert claim_view(r.id) in VIEWS
    assert sum(verdict_counts(results).values()) == len(CLAIM_IDS)


# ------------------------------------------------------------------------ known meshes
def test_icosahedron_has_seeds_and_theorem2_holds(icosahedron):
    results = check_claims(icosahedron)
    # every vertex has valence 5, so every one of the 30 edges is odd–odd
    assert results["eq4_seed"].verdict == "holds"
    assert results["eq4_seed"].evidence["odd_odd_internal_edges"] == 30
    assert results["theorem2_condition"].verdict == "holds"
    assert results["theorem2_condition"].evidence["steps"] == 20
    assert results["theorem1"].verdict == "holds"
    assert results["genus_invariance"].evidence["chi_dual"] == 12 - 30 + 20
    # no even vertex: footnote 2 has nothing to split
    assert results["footnote2_split"].verdict == "not_applicable"


def test_icosphere2_meets_theorem2s_hypothesis_yet_fails_it(icosphere2):
    results = check_claims(icosphere2)
    t2 = results["theorem2_condition"]
    assert t2.evidence["hypothesis_holds"] and t2.evidence["internal_vertices"] == 162
    assert t2.verdict == "fails"
    # its 12 valence-5 vertices are never adjacent: no seed for eq. (4)
    assert results["eq4_seed"].verdict == "fails"
    assert results["eq4_seed"].evidence["odd_internal_vertices"] == 12
    assert results["eq4_seed"].evidence["odd_odd_internal_edges"] == 0
    # no seed: the eq. (3)-based claims say nothing here
    for claim_id in ("linear_cost", "eq3_stability", "noise_growth_ek"):
        assert results[claim_id].verdict == "not_applicable"
    # kernel 0, so least squares is exact, not "a family of approximations"
    lsq = results["lsq_approximate"]
    assert lsq.evidence["kernel_dimension"] == 0 and lsq.evidence["exact"]
    assert lsq.evidence["max_vertex_error_relative"] < 1e-12
    assert lsq.verdict == "fails"


def test_octahedron_has_a_two_dimensional_kernel_and_fails_theorem2():
    mesh = g.octahedron()
    results = check_claims(mesh)
    # independent: nV − rank(N_FV) with a dense rank
    nullity = mesh.n_vertices - np.linalg.matrix_rank(average_fv(mesh).toarray())
    assert nullity == 2
    assert results["theorem2_condition"].evidence["kernel_dimension"] == 2
    assert results["theorem2_condition"].verdict == "fails"
    assert results["eq4_seed"].verdict == "fails"
    assert results["lsq_approximate"].verdict == "holds"
    assert not results["lsq_approximate"].evidence["exact"]


def test_random_sphere_holds_where_it_should(random_sphere):
    results = check_claims(random_sphere)
    for claim_id in ("theorem1", "genus_invariance", "theorem2_condition", "eq4_seed"):
        assert results[claim_id].verdict == "holds", claim_id
    assert results["theorem2_condition"].evidence["max_vertex_error_relative"] < 1e-12
    # the error is linear in e: 10 e gives exactly 10× the error, not (10 e)^k / e^k
    noise = results["noise_growth_ek"]
    assert noise.verdict == "fails"
    assert noise.evidence["ratio"] == pytest.approx(10.0, rel=1e-9)
    assert noise.evidence["max_bfs_depth"] >= 2
    # least squares is exact here too (kernel 0)
    assert results["lsq_approximate"].verdict == "fails"


def test_seed_edge_reported_joins_two_odd_internal_vertices(random_sphere):
    edge = check_claims(random_sphere, ids=["eq4_seed"])["eq4_seed"].evidence["first_seed_edge"]
    valence = random_sphere.vertex_valence
    assert valence[edge[0]] % 2 == 1 and valence[edge[1]] % 2 == 1
    assert edge[1] in random_sphere.vertex_vertices.row(edge[0])


def test_bipyramid_with_two_non_adjacent_odd_apexes_has_no_seed():
    mesh = bipyramid(5)  # apexes of valence 5, equator of valence 4
    results = check_claims(mesh, ids=["eq4_seed", "theorem2_condition"])
    assert results["eq4_seed"].evidence["odd_internal_vertices"] == 2
    assert results["eq4_seed"].verdict == "fails"
    assert results["theorem2_condition"].verdict == "fails"


def test_a_strip_without_internal_vertices_is_outside_theorems_1_and_2():
    mesh = g.grid(4, 1)  # every vertex on the boundary
    assert mesh.internal_vertices.shape[0] == 0
    v = verdicts(mesh, ids=["theorem1", "theorem2_condition", "eq4_seed"])
    assert v == dict.fromkeys(("theorem1", "theorem2_condition", "eq4_seed"), "not_applicable")


def test_genus_is_invariant_on_a_torus_and_a_disc():
    torus = g.uv_torus(9, 6)
    r = check_claims(torus, ids=["genus_invariance"])["genus_invariance"]
    assert r.verdict == "holds" and r.evidence["chi_primal"] == 0 == r.evidence["chi_dual"]
    disc = g.grid(5, 4)
    r = check_claims(disc, ids=["genus_invariance"])["genus_invariance"]
    n_interior = disc.n_edges - disc.boundary_edges.shape[0]
    # convention 6: nF − (interior edges) + (internal vertices)
    assert r.evidence["chi_dual"] == disc.n_faces - n_interior + disc.internal_vertices.shape[0]
    assert r.evidence["chi_dual"] == 1 and r.verdict == "holds"


def test_theorem1_holds_and_the_wrong_fan_start_is_measurably_wrong(random_sphere):
    r = check_claims(random_sphere, ids=["theorem1"])["theorem1"]
    assert r.verdict == "holds"
    assert r.evidence["max_relative_residual"] < 1e-14
    assert r.evidence["wrong_start_max_relative_residual"] > 1e-3


def test_reconstruction_visits_each_face_once(random_sphere):
    r = check_claims(random_sphere, ids=["linear_cost"])["linear_cost"]
    assert r.evidence["steps"] == random_sphere.n_faces
    assert r.evidence["each_face_once"]
    # the scaling pair is a mesh and its midpoint subdivision: 4× the faces, each visited
    # once, so the counted work grows with slope exactly 1
    assert r.evidence["scaling_faces_big"] == 4 * r.evidence["scaling_faces_small"]
    assert r.evidence["scaling_visits_big"] == r.evidence["scaling_faces_big"]
    assert r.evidence["scaling_visits_small"] == r.evidence["scaling_faces_small"]
    assert r.evidence["scaling_slope"] == pytest.approx(1.0, abs=1e-12)
    assert r.verdict == "holds"


def test_least_squares_scaling_run_reports_sizes_and_slope(icosphere2):
    r = check_claims(icosphere2, ids=["lsq_cubic_cost"])["lsq_cubic_cost"]
    small, big = r.evidence["scaling_vertices_small"], r.evidence["scaling_vertices_big"]
    # midpoint subdivision of a closed mesh: nV + nE new vertices = 4 nV − 6 for χ = 2
    assert big == 4 * small - 6
    # exact duals: no CG iteration, so the work is one pass over nnz(N_FV) = 3 n_F
    assert r.evidence["scaling_cg_iterations_small"] == 0 == r.evidence["scaling_cg_iterations_big"]
    n_faces_small = r.evidence["scaling_nnz_fv_small"] // 3
    assert r.evidence["scaling_work_big"] == 3 * 4 * n_faces_small
    expected = np.log(4.0) / np.log(big / small)  # 4× the faces against (4 nV − 6)/nV
    assert r.evidence["scaling_slope"] == pytest.approx(expected, rel=1e-12)
    assert r.verdict == "fails"  # ≈ 1, not the paper's cubic


def test_every_verdict_and_number_is_the_same_on_a_second_run():
    """No verdict rests on a stopwatch: two runs give identical evidence, costs included."""
    mesh = g.random_edge_flips(g.icosphere(2), 0.1, seed=3)
    first = check_claims(mesh, ids=["linear_cost", "lsq_cubic_cost"])
    second = check_claims(mesh, ids=["linear_cost", "lsq_cubic_cost"])
    for claim_id, r in first.items():
        assert r.evidence == second[claim_id].evidence and r.summary == second[claim_id].summary
        assert not any("second" in key for key in r.evidence), r.evidence


def test_judges_read_no_clock():
    import mesh_duality.core.claims.judges as judges_module
    import mesh_duality.core.claims.measurements as measurements_module

    for module in (judges_module, measurements_module):
        names = set(vars(module))
        assert "time" not in names and "perf_counter" not in names, module.__name__


# ------------------------------------------------------------------------ λ, μ claims
def test_taubin_rule_fails_for_the_papers_parameters_and_holds_for_taubins():
    mesh = g.icosahedron()
    paper = check_claims(mesh, ids=["taubin_rule"])["taubin_rule"]
    assert paper.verdict == "fails"
    # 1/0.6 − 1/0.564 < 0 and −μ = 0.564 < λ = 0.6: both rules broken
    assert paper.evidence["k_pb"] == pytest.approx(1 / 0.6 - 1 / 0.564)
    assert not paper.evidence["order_holds"] and not paper.evidence["passband_holds"]
    taubin = check_claims(mesh, 0.6307, -0.6732, ids=["taubin_rule"])["taubin_rule"]
    assert taubin.verdict == "holds"
    assert taubin.evidence["k_pb"] == pytest.approx(0.1, abs=1e-3)


@pytest.mark.parametrize("lam", [0.05, 0.33, 0.6, 0.6307, 0.99])
@pytest.mark.parametrize("mu", [-0.01, -0.5640, -0.6, -0.6732, -0.99])
def test_g_bound_fails_for_every_positive_lambda_and_negative_mu(lam, mu):
    r = check_claims(g.icosahedron(), lam, mu, ids=["g_bound"])["g_bound"]
    assert r.verdict == "fails"
    # by hand: g − 1 = (λ + μ)² / (−4λμ) ≥ 0
    assert r.evidence["g"] == pytest.approx(1 + (lam + mu) ** 2 / (-4 * lam * mu))
    assert r.evidence["t_bar_is_maximum"]


def test_g_bound_holds_for_same_sign_parameters_and_says_nothing_beyond_its_premise():
    mesh = g.icosahedron()
    r = check_claims(mesh, 0.5, 0.3, ids=["g_bound"])["g_bound"]
    assert r.evidence["g"] == pytest.approx((0.5 - 0.3) ** 2 / (-4 * 0.5 * 0.3))
    assert r.verdict == "holds"
    assert check_claims(mesh, 1.5, -0.5, ids=["g_bound"])["g_bound"].verdict == "not_applicable"


def test_dual_taubin_convergence_fails_because_g_is_at_least_one(icosphere2):
    r = check_claims(icosphere2, ids=["dual_taubin_convergence"], gap_iterations=8)
    r = r["dual_taubin_convergence"]
    assert r.verdict == "fails"
    assert r.evidence["g"] >= 1.0 and not r.evidence["bound_tends_to_zero"]
    assert r.evidence["bound_last"] >= r.evidence["bound_first"]


def test_zero_lambda_is_refused():
    with pytest.raises(ParameterError):
        check_claims(g.icosahedron(), 0.0, -0.5)


# ------------------------------------------------------------------------ storage
@pytest.mark.parametrize("make", [g.icosahedron, lambda: g.icosphere(2), lambda: g.uv_torus(9, 6)])
def test_nff_has_as_many_nonzeros_as_nvv_on_a_closed_mesh(make):
    mesh = make()
    r = check_claims(mesh, ids=["nff_storage"])["nff_storage"]
    # closed: every edge gives two entries of N_VV and two of N_FF (3 nF = 2 nE)
    assert r.evidence["nnz_ff"] == r.evidence["nnz_vv"] == 2 * mesh.n_edges
    assert r.evidence["max_nnz_per_row_ff"] == 3
    assert r.verdict == "fails"


def test_nff_saves_storage_only_through_the_boundary():
    mesh = g.grid(5, 4)
    r = check_claims(mesh, ids=["nff_storage"])["nff_storage"]
    interior = mesh.n_edges - mesh.boundary_edges.shape[0]
    assert r.evidence["nnz_ff"] == 2 * interior and r.evidence["nnz_vv"] == 2 * mesh.n_edges
    assert r.verdict == "holds"


# ------------------------------------------------------------------------ the command
def test_claims_json_is_keyed_by_claim_id(capsys):
    assert main(["claims", "icosphere:2", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["schema_version"] == 1
    assert set(data) == {"schema_version", *CLAIM_IDS}
    for claim_id in CLAIM_IDS:
        entry = data[claim_id]
        assert {"verdict", "statement", "evidence", "view"} <= set(entry)
        assert entry["verdict"] in VERDICTS and entry["view"] in VIEWS
    assert data["theorem2_condition"]["verdict"] == "fails"
    assert data["eq4_seed"]["verdict"] == "fails"
    assert data["taubin_rule"]["evidence"]["lambda"] == 0.6
    assert data["taubin_rule"]["evidence"]["mu"] == -0.564


def test_claims_command_takes_lambda_and_mu(capsys):
    argv = ["claims", "icosahedron", "--lam", "0.6307", "--mu", "-0.6732", "--json"]
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["taubin_rule"]["verdict"] == "holds"
    assert data["g_bound"]["verdict"] == "fails"


def test_claims_command_prints_a_table(capsys, tmp_path):
    from mesh_duality.core.io import write_mesh

    path = tmp_path / "octa.ply"
    write_mesh(path, g.octahedron())
    assert main(["claims", str(path)]) == 0
    out = capsys.readouterr().out
    lines = {line.split()[0]: line for line in out.splitlines() if line.split()}
    assert "FAILS" in lines["theorem2_condition"] and "holds" in lines["genus_invariance"]


def test_claims_command_refuses_zero_mu(capsys):
    assert main(["claims", "icosahedron", "--mu", "0"]) == 3
    assert "error:" in capsys.readouterr().err


def test_claims_command_refuses_a_missing_file(capsys, tmp_path):
    assert main(["claims", str(tmp_path / "nope.ply")]) == 3
    assert issubclass(ParameterError, MeshError)


def _all_finite(value) -> bool:
    if isinstance(value, dict):
        return all(_all_finite(v) for v in value.values())
    if isinstance(value, list | tuple):
        return all(_all_finite(v) for v in value)
    if value is None:
        return False
    if isinstance(value, float | np.floating):
        return bool(np.isfinite(value))
    return True


def _with_unreferenced_vertex(mesh):
    from mesh_duality.core import TriMesh

    return TriMesh(np.vstack([mesh.points, [[7.0, 7.0, 7.0]]]), mesh.faces)


def _two_components(a, b):
    from mesh_duality.core import TriMesh

    return TriMesh(
        np.vstack([a.points, b.points + 5.0]), np.vstack([a.faces, b.faces + a.n_vertices])
    )


FAST_IDS = [i for i in CLAIM_IDS if i not in ("linear_cost", "lsq_cubic_cost")]


def test_an_unreferenced_vertex_changes_no_verdict_and_no_evidence_is_infinite():
    mesh = g.jitter(g.random_edge_flips(g.icosphere(2), 0.1, seed=4), 0.1, seed=4)
    plain = check_claims(mesh, ids=FAST_IDS)
    extra = check_claims(_with_unreferenced_vertex(mesh), ids=FAST_IDS)
    assert {k: r.verdict for k, r in extra.items()} == {k: r.verdict for k, r in plain.items()}
    for r in extra.values():
        assert _all_finite(r.evidence), (r.id, r.evidence)
        assert "inf" not in r.summary and "overflow" not in r.summary, r.summary
    assert extra["theorem2_condition"].verdict == "holds"
    assert extra["lsq_approximate"].evidence["max_vertex_error_relative"] < 1e-9


def test_several_components_give_finite_evidence_under_every_verdict():
    seeded = g.jitter(g.random_edge_flips(g.icosphere(2), 0.1, seed=5), 0.1, seed=5)
    results = check_claims(_two_components(seeded, g.icosphere(2)), ids=FAST_IDS)
    for r in results.values():
        assert _all_finite(r.evidence), (r.id, r.evidence)
        assert "inf" not in r.summary and "overflow" not in r.summary, r.summary
    assert results["theorem2_condition"].verdict == "fails"
    assert results["theorem2_condition"].evidence["components_without_seed"] == 1


def test_claims_json_holds_no_nan_infinity_or_null_evidence(tmp_path, capsys):
    from mesh_duality.app.cli import main
    from mesh_duality.core.io import write_mesh

    mesh = g.jitter(g.random_edge_flips(g.icosphere(2), 0.1, seed=6), 0.1, seed=6)
    path = tmp_path / "extra.npz"
    write_mesh(path, _with_unreferenced_vertex(_two_components(mesh, g.icosphere(1))))
    assert main(["claims", str(path), "--json"]) == 0
    text = capsys.readouterr().out
    assert "NaN" not in text and "Infinity" not in text
    report = json.loads(text)
    for claim_id, entry in report.items():
        if claim_id != "schema_version" and entry["verdict"] in ("holds", "fails"):
            assert _all_finite(entry["evidence"]), (claim_id, entry["evidence"])


def test_least_squares_noise_is_measured_and_judged_not_applicable():
    mesh = g.jitter(g.random_edge_flips(g.icosphere(2), 0.1, seed=4), 0.1, seed=4)
    r = check_claims(mesh, ids=["lsq_noise_amplification"])["lsq_noise_amplification"]
    assert r.verdict == "not_applicable" and claim_view(r.id) == "noise"
    ev = r.evidence
    assert 0 < ev["least_squares_amplification"] < ev["paper_amplification"]
    assert ev["least_squares_amplification"] <= 1.5 * ev["operator_bound"]


def _counter_examples() -> list[tuple[str, str, str, list[str]]]:
    """The rows of docs/PAPER-NOTES.md's "Counter-examples" table: (claim id, the cow's
    verdict, the other verdict, the meshes that give it)."""
    import re
    from pathlib import Path

    notes = Path(__file__).resolve().parent.parent / "docs" / "PAPER-NOTES.md"
    section = notes.read_text(encoding="utf-8").split("## Counter-examples", 1)[1]
    rows = []
    for line in section.splitlines():
        match = re.match(r"\| `(\w+)` \| (holds|fails) \| (holds|fails): (.*?) \|", line)
        if match:
            claim_id, cow, other, meshes = match.groups()
            rows.append((claim_id, cow, other, re.findall(r"`([^`]+)`", meshes)))
    return rows


def test_the_counter_examples_of_the_docs_turn_the_cows_verdicts_around(capsys):
    """The meshes the Claims figure's caption sends a reader to (docs/PAPER-NOTES.md) give
    the verdicts the table says, and the cow the other one."""
    from tests.cli_process import ROOT

    rows = _counter_examples()
    assert {row[0] for row in rows} >= {"theorem2_condition", "eq4_seed"}

    def verdicts(spec: str) -> dict[str, str]:
        assert main(["claims", spec, "--json"]) == 0
        return {
            k: v["verdict"]
            for k, v in json.loads(capsys.readouterr().out).items()
            if k in CLAIM_IDS
        }

    cow = verdicts(str(ROOT / "assets" / "cow.off"))
    for claim_id, on_cow, other, meshes in rows:
        assert cow[claim_id] == on_cow, claim_id
        assert other != on_cow and meshes, claim_id
        for spec in meshes:
            assert verdicts(spec)[claim_id] == other, (claim_id, spec)


def test_claims_above_the_size_rule_are_refused_before_any_measurement(icosahedron):
    from mesh_duality.core.errors import MeshTooLargeError

    with pytest.raises(MeshTooLargeError, match=r"up to 19 faces and this one has 20"):
        check_claims(icosahedron, max_faces=19)
    assert len(check_claims(icosahedron, max_faces=20)) == len(CLAIM_IDS)  # 20 ≤ 20 runs


def test_claims_command_refuses_a_mesh_above_max_faces_in_one_line(capsys):
    assert main(["claims", "icosahedron", "--max-faces", "19"]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: claims takes meshes of up to 19 faces")
    assert "--max-faces 0" in err[0]
    assert main(["claims", "icosahedron", "--max-faces", "0", "--json"]) == 0


def test_figures_command_refuses_a_mesh_above_max_faces_before_any_figure(capsys, tmp_path):
    from mesh_duality.core.io import write_mesh

    path = tmp_path / "ico.ply"
    write_mesh(path, g.icosahedron())
    out = tmp_path / "figs"
    assert main(["figures", str(path), "--max-faces", "19", "-o", str(out)]) == 3
    err = capsys.readouterr().err
    assert "figures takes meshes of up to 19 faces and this one has 20" in err
    assert not out.exists()  # refused before the output directory was made


def test_the_commands_default_k_is_the_cores():
    from mesh_duality.app.commands import claims as command
    from mesh_duality.core.claims import GAP_ITERATIONS

    assert command.GAP_ITERATIONS == GAP_ITERATIONS
