"""The mesh-duality command: info, dual, reconstruct, exit codes, the headless GUI message."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from mesh_duality.app.cli import main
from mesh_duality.core import TriMesh
from mesh_duality.core import generators as g
from mesh_duality.core.io import read_mesh, write_mesh
from mesh_duality.core.reconstruction.methods import odd_odd_edges
from tests.cli_process import headless_env, run_cli

ASSETS = Path(__file__).resolve().parent.parent / "assets"
MANIFEST = json.loads((ASSETS / "manifest.json").read_text("utf-8"))


def run_json(capsys, *argv) -> dict:
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_version(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--version"])
    assert exit_info.value.code == 0
    assert capsys.readouterr().out.startswith("mesh-duality 0.")


def test_info_on_the_default_cow_matches_known_counts(capsys):
    facts = run_json(capsys, "info", str(ASSETS / "cow.off"))
    assert facts["schema_version"] == 1
    assert (facts["n_vertices"], facts["n_faces"], facts["n_edges"]) == (2904, 5804, 8706)
    assert facts["euler_characteristic"] == 2 and facts["genus"] == 0 and facts["is_closed"]
    assert (facts["boundary_loops"], facts["components"], facts["n_boundary_edges"]) == (0, 1, 0)
    assert sum(facts["valence_classes"].values()) == 2904


TRIANGLE_ASSETS = [m for m in MANIFEST["meshes"] if m["all_triangles"]]


@pytest.mark.parametrize("entry", TRIANGLE_ASSETS, ids=[m["file"] for m in TRIANGLE_ASSETS])
def test_info_of_every_triangle_asset_matches_its_provenance_table(capsys, entry):
    """The manifest was computed by an independent checker when the assets were chosen."""
    facts = run_json(capsys, "info", str(ASSETS / entry["file"]))
    assert (facts["n_vertices"], facts["n_edges"], facts["n_faces"]) == (
        entry["V"],
        entry["E"],
        entry["F"],
    )
    assert facts["genus"] == entry["genus"]
    assert facts["boundary_loops"] == entry["boundary_loops"]
    assert facts["n_boundary_edges"] == entry["boundary_edges"]
    assert facts["euler_characteristic"] == 2 - 2 * facts["genus"] - facts["boundary_loops"]
    mesh = read_mesh(ASSETS / entry["file"])
    assert odd_odd_edges(mesh.topology).shape[0] == entry["odd_odd_internal_edges"]


def test_info_on_a_written_grid(tmp_path, capsys):
    path = tmp_path / "grid.npz"
    write_mesh(path, g.grid(4, 3))
    facts = run_json(capsys, "info", str(path))
    assert facts["n_boundary_edges"] == 14 and facts["boundary_loops"] == 1
    assert facts["euler_characteristic"] == 1


def test_bad_file_exits_3_with_one_line(tmp_path):
    bad = tmp_path / "bow-tie.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nf 1 2 3\nf 1 4 5\n")
    result = run_cli("info", str(bad))
    assert result.returncode == 3
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:") and "non-manifold" in lines[0]
    assert "Traceback" not in result.stderr


def test_missing_file_and_usage_errors(tmp_path, capsys):
    assert main(["info", str(tmp_path / "nope.ply")]) == 3
    assert capsys.readouterr().err.startswith("error:")
    with pytest.raises(SystemExit) as exit_info:
        main(["reconstruct", "x.ply", "--method", "magic"])
    assert exit_info.value.code == 2


def test_dual_reports_counts_and_chi_with_boundary(tmp_path, capsys):
    mesh = g.grid(5, 4, "alternating")
    path = tmp_path / "grid.ply"
    write_mesh(path, mesh)
    report = run_json(capsys, "dual", str(path))
    assert report["n_dual_vertices"] == 40
    assert report["n_dual_edges"] == mesh.n_edges - 18
    assert report["n_dual_faces"] == mesh.internal_vertices.shape[0] == 12
    assert report["euler_characteristic"] == report["primal_euler_characteristic"] == 1
    assert report["theorem1_max_relative_residual"] < 1e-14


@pytest.mark.slow
@pytest.mark.parametrize("suffix", [".npz", ".ply", ".obj", ".vtp"])
def test_dual_file_reconstructs_in_a_fresh_process(tmp_path, suffix):
    mesh = g.jitter(g.random_edge_flips(g.uv_torus(20, 9), 0.15, 3), 0.1, 3)
    primal = tmp_path / "torus.npz"
    write_mesh(primal, mesh)
    dual_file = tmp_path / f"torus-dual{suffix}"
    assert run_cli("dual", str(primal), "-o", str(dual_file)).returncode == 0
    out = tmp_path / "rebuilt.npz"
    result = run_cli("reconstruct", str(dual_file), "--from-dual", "-o", str(out), "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["reconstructed"] and report["kernel_dim"] == 0
    assert report["max_error"] is None  # no reference under --from-dual
    rebuilt = read_mesh(out)
    if suffix != ".obj":  # OBJ keeps no vertex labels: same mesh, other numbering
        np.testing.assert_allclose(rebuilt.points, mesh.points, atol=1e-12)
    else:
        got = np.sort(rebuilt.points.round(9), axis=0)
        np.testing.assert_allclose(got, np.sort(mesh.points.round(9), axis=0), atol=1e-9)


def test_reconstruct_json_keys_and_verdicts(tmp_path, capsys):
    path = tmp_path / "ico2.npz"
    write_mesh(path, g.jitter(g.icosphere(2), 0.1))
    paper = run_json(capsys, "reconstruct", str(path), "--method", "paper")
    assert not paper["reconstructed"] and paper["seed_edge"] is None
    assert "odd valence" in paper["reason"] and paper["steps"] is None
    auto = run_json(capsys, "reconstruct", str(path))
    assert auto["method"] == "least-squares" and auto["reconstructed"]
    assert auto["relative_error"] < 1e-12 and auto["kernel_dim"] == 0
    expected = {
        "method",
        "reconstructed",
        "reason",
        "seed_edge",
        "steps",
        "kernel_dim",
        "residual",
        "max_error",
        "relative_error",
        "seconds",
        "schema_version",
    }
    assert expected <= set(auto)
    octa = tmp_path / "oct.npz"
    write_mesh(octa, g.jitter(g.subdivided_octahedron(1), 0.1))
    kernel = run_json(capsys, "reconstruct", str(octa))
    assert not kernel["reconstructed"] and kernel["kernel_dim"] == 2


def test_no_display_prints_one_line_and_exits_0():
    result = run_cli(env=headless_env("QT_QPA_PLATFORM"))
    assert result.returncode == 0
    lines = result.stdout.strip().splitlines()
    assert len(lines) == 1 and "no display" in lines[0]
    assert result.stderr == ""


def test_noise_json_and_csv(tmp_path, capsys):
    path = tmp_path / "sphere.npz"
    write_mesh(path, g.jitter(g.random_edge_flips(g.icosphere(2), 0.1, 1), 0.1))
    csv = tmp_path / "fig6.csv"
    report = run_json(capsys, "noise", str(path), "--target", "seeds", "--csv", str(csv))
    keys = {
        "target",
        "epsilon",
        "dual_vertex",
        "used_by_propagation",
        "max_d_v",
        "max_d_n",
        "max_bfs_depth",
        "growth_per_ring",
    }
    assert keys <= set(report) and report["epsilon"] == 5e-6
    rows = csv.read_text("utf-8").splitlines()
    d_v = [float(r.split(",")[1]) for r in rows[1:] if r.split(",")[1]]
    assert len(d_v) == 162 and d_v == sorted(d_v) and max(d_v) == report["max_d_v"]


@pytest.mark.parametrize(
    ("source", "chi", "faces"),
    [("icosphere:1", 2, 80), ("torus:9x6", 0, 108), ("grid:4x3:union-jack", 1, 24)],
)
def test_generate_specs(tmp_path, capsys, source, chi, faces):
    out = tmp_path / "m.npz"
    facts = run_json(capsys, "generate", source, "-o", str(out))
    assert facts["euler_characteristic"] == chi and facts["n_faces"] == faces
    assert read_mesh(out).n_faces == faces


def test_generate_from_a_real_mesh_restores_seeds_with_flips(tmp_path, capsys):
    sub = tmp_path / "sub.npz"
    run_json(capsys, "generate", str(ASSETS / "elk.off"), "--subdivide", "1", "-o", str(sub))
    flipped = tmp_path / "flip.npz"
    run_json(capsys, "generate", str(sub), "--flip", "0.02", "--seed", "3", "-o", str(flipped))
    assert odd_odd_edges(read_mesh(sub).topology).shape[0] == 0  # subdivision kills seeds
    mesh = read_mesh(flipped)
    assert mesh.n_faces == 4 * 3290 and mesh.genus == 1
    assert odd_odd_edges(mesh.topology).shape[0] > 50


def _small_sphere(tmp_path) -> Path:
    path = tmp_path / "sphere.npz"
    write_mesh(path, g.jitter(g.random_edge_flips(g.icosphere(2), 0.1, 1), 0.1))
    return path


@pytest.mark.parametrize("method", ["paper", "stable", "least-squares", "regularized"])
def test_noise_json_carries_method_alpha_and_amplification(tmp_path, capsys, method):
    path = _small_sphere(tmp_path)
    report = run_json(capsys, "noise", str(path), "--target", "all", "--method", method)
    assert report["method"] == method
    assert report["amplification"] == pytest.approx(
        report["max_d_v"] / report["largest_input_perturbation"]
    )
    if method == "regularized":
        assert report["alpha_choice"] == "l-curve" and report["alpha"] > 0
    else:
        assert report["alpha"] is None
    if method in ("least-squares", "regularized"):
        assert report["max_bfs_depth"] is None and report["operator_bound"] > 1
    else:
        assert report["max_bfs_depth"] >= 1


def test_noise_regularized_uses_the_given_alpha_and_refuses_a_negative_one(tmp_path, capsys):
    path = _small_sphere(tmp_path)
    report = run_json(capsys, "noise", str(path), "--method", "regularized", "--alpha", "0.1")
    assert (report["alpha"], report["alpha_choice"]) == (0.1, "given")
    assert "VF(v) ∪ VF(w)" in report["perturbation"]
    assert main(["noise", str(path), "--method", "regularized", "--alpha", "-1"]) == 3
    err = capsys.readouterr().err
    assert err.startswith("error:") and "--alpha" in err


def test_noise_on_zero_area_faces_reports_them_and_null_max_d_n(tmp_path, capsys):
    ico = g.icosahedron()
    points = np.zeros_like(ico.points)
    points[:, 0] = ico.points[:, 0] + np.arange(12) * 1e-3
    path = tmp_path / "flat.npz"
    write_mesh(path, TriMesh(points, ico.faces))
    report = run_json(capsys, "noise", str(path))
    assert report["max_d_n"] is None and report["skipped_zero_area_faces"] == 20
    assert main(["noise", str(path)]) == 0
    out = capsys.readouterr().out
    assert "nan" not in out and "20 zero-area faces" in out


def test_noise_text_never_prints_nan_growth_on_a_shallow_bfs(tmp_path, capsys):
    tetra = TriMesh(
        np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]),
        np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]),
    )
    path = tmp_path / "tetra.npz"
    write_mesh(path, tetra)
    assert main(["noise", str(path)]) == 0
    out = capsys.readouterr().out
    assert "nan" not in out and "fewer than 3 BFS depths" in out


def test_noise_on_two_components_says_it_measures_only_the_seeds(tmp_path, capsys):
    one = g.jitter(g.random_edge_flips(g.icosphere(2), 0.1, 1), 0.1)
    two = TriMesh(
        np.vstack([one.points, one.points + 5.0]),
        np.vstack([one.faces, one.faces + one.n_vertices]),
    )
    path = tmp_path / "two.npz"
    write_mesh(path, two)
    report = run_json(capsys, "noise", str(path))
    assert (report["components"], report["components_measured"]) == (2, 1)
    assert main(["noise", str(path)]) == 0
    assert "measured only on the 1 the method reaches (the seed's component)" in (
        capsys.readouterr().out
    )


class _Exited(Exception):
    def __init__(self, code: int) -> None:
        self.code = code


@pytest.mark.parametrize(
    ("argv", "quick"),
    [(["info", "assets/cow.off"], True), (["gui"], False), ([], False), (["nope"], False)],
)
def test_console_script_ends_commands_at_once_but_not_the_gui(monkeypatch, argv, quick):
    """The console script's ``os._exit`` after a command (no interpreter teardown), the
    usual ``sys.exit`` for the GUI (bare, or a bare path) and for a routing error."""
    import mesh_duality.app.cli as cli

    monkeypatch.setattr(cli, "main", lambda: 7)
    monkeypatch.setattr(cli.sys, "argv", ["mesh-duality", *argv])

    def quick_exit(code: int) -> None:
        raise _Exited(code)

    monkeypatch.setattr(cli.os, "_exit", quick_exit)
    with pytest.raises(_Exited if quick else SystemExit) as caught:
        cli.console_main()
    assert caught.value.code == 7


def test_console_script_flushes_its_output_before_ending(tmp_path):
    """The output of a command that ends at once is all there (stdout is a pipe, so it is
    block-buffered: nothing would arrive without the flush), and so is the written file."""
    out = tmp_path / "smoothed.ply"
    result = run_cli("smooth", "assets/cow.off", "-o", str(out), "--json")
    assert result.returncode == 0, result.stderr
    facts = json.loads(result.stdout)
    assert facts["output"] == str(out)
    smoothed = read_mesh(out)
    assert smoothed.n_faces == read_mesh("assets/cow.off").n_faces == 5804
    refused = run_cli("info", str(tmp_path / "missing.ply"))
    assert refused.returncode == 3
    assert refused.stderr.count("\n") == 1 and refused.stderr.startswith("error:")


def test_reconstruct_refuses_to_report_success_when_the_file_asked_for_is_not_written(
    tmp_path, capsys
):
    """Every vertex of the octahedron has valence 4: no edge joins two vertices of odd
    valence, so the paper's method has no seed (eq. 4) and determines none of the 6."""
    out = tmp_path / "octahedron.ply"
    code = main(["reconstruct", "octahedron", "--method", "paper", "-o", str(out), "--json"])
    captured = capsys.readouterr()
    assert code == 3 and not out.exists()
    assert json.loads(captured.out)["reconstructed"] is False  # the report still comes
    lines = captured.err.strip().splitlines()
    assert (
        lines[-1]
        == f"error: not writing {out}: the method left 6 vertices undetermined (see the report)"
    )
    written = tmp_path / "icosphere.ply"  # a mesh the dual determines: written, exit 0
    assert main(["reconstruct", "icosphere:1", "-o", str(written)]) == 0
    assert read_mesh(written).n_faces == 80


@pytest.mark.parametrize("method", ["least-squares", "auto"])
def test_reconstruct_does_not_write_a_least_squares_answer_that_is_not_the_mesh(
    tmp_path, capsys, method
):
    """A lone triangle: one face equation (its barycenter) for three vertices, so N_FV's
    kernel has dimension 2 per coordinate; least squares (auto's choice: there is no seed)
    returns the smallest solution, the three points at the barycenter, which is not the
    triangle. It was written, with exit status 0."""
    triangle = tmp_path / "triangle.off"
    triangle.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    out = tmp_path / "back.ply"
    code = main(["reconstruct", str(triangle), "--method", method, "-o", str(out), "--json"])
    captured = capsys.readouterr()
    assert code == 3 and not out.exists()
    report = json.loads(captured.out)
    assert report["reconstructed"] is False and report["kernel_dim"] == 2
    assert report["max_error"] > 0.3  # the answer is not the triangle
    line = captured.err.strip().splitlines()[-1]
    assert line.startswith(f"error: not writing {out}: not reconstructed (") and "kernel" in line


def test_a_partial_reconstruction_says_its_error_covers_only_what_it_determined(tmp_path, capsys):
    """A tetrahedron (every vertex of valence 3: a seed, all 4 vertices determined) beside a
    lone triangle (no interior vertex: no seed, its 3 vertices are not)."""
    points = np.vstack([np.eye(4, 3), [[5.0, 0, 0], [6, 0, 0], [5, 1, 0]]])
    faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3], [4, 5, 6]]
    path = tmp_path / "two.off"
    write_mesh(path, TriMesh(points, faces))
    assert main(["reconstruct", str(path), "--method", "paper", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert not report["reconstructed"] and report["error_vertices"] == 4
    assert main(["reconstruct", str(path), "--method", "paper"]) == 0
    lines = capsys.readouterr().out.splitlines()
    error_line = next(line for line in lines if line.startswith("error "))
    assert error_line.endswith("of the diagonal; over the 4 vertices it determined)")
