"""``mesh-duality smooth``: files read back equal the API, JSON keys, notes and refusals."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from mesh_duality.app.cli import main
from mesh_duality.core import generators
from mesh_duality.core.io import read_mesh, write_mesh
from mesh_duality.core.smoothing import perturbation
from mesh_duality.core.smoothing.methods import (
    PAPER_LAMBDA,
    PAPER_MU,
    TAUBIN_LAMBDA,
    TAUBIN_MU,
    smooth,
)
from tests.cli_process import run_cli

ROOT = Path(__file__).resolve().parent.parent
JSON_KEYS = {
    "method",
    "lam",
    "mu",
    "iterations",
    "weights",
    "fix_boundary",
    "seconds_operators",
    "seconds_smoothing",
    "volume_ratio",
    "rms_displacement",
}


@pytest.fixture(scope="module")
def sphere_file(tmp_path_factory) -> Path:
    mesh = generators.jitter(generators.random_edge_flips(generators.icosphere(2), 0.1, 1), 0.1)
    path = tmp_path_factory.mktemp("in") / "sphere.npz"
    write_mesh(path, mesh)
    return path


@pytest.fixture(scope="module")
def grid_file(tmp_path_factory) -> Path:
    mesh = generators.jitter(generators.grid(5, 4, pattern="alternating"), 0.1, seed=2)
    path = tmp_path_factory.mktemp("in") / "grid.npz"
    write_mesh(path, mesh)
    return path


def run_json(capsys, *argv: str) -> tuple[dict, str]:
    assert main(["smooth", *argv, "--json"]) == 0
    out = capsys.readouterr()
    return json.loads(out.out), out.err


@pytest.mark.parametrize(
    ("method", "extra", "lam", "mu", "k"),
    [
        ("dual", [], PAPER_LAMBDA, PAPER_MU, 10),
        ("taubin", ["--preset", "taubin"], TAUBIN_LAMBDA, TAUBIN_MU, 10),
        ("laplacian", ["--lam", "0.5", "--iterations", "4"], 0.5, None, 4),
        ("dual", ["--mu", "0", "--weights", "inverse-distance", "-k", "3"], PAPER_LAMBDA, 0.0, 3),
    ],
)
def test_output_file_reads_back_equal_to_the_api_result(
    capsys, tmp_path, sphere_file, method, extra, lam, mu, k
):
    out = tmp_path / "out.npz"
    facts, _ = run_json(capsys, str(sphere_file), "--method", method, *extra, "-o", str(out))
    source = read_mesh(sphere_file)
    weights = "inverse-distance" if "inverse-distance" in extra else "uniform"
    expected = smooth(source, method, lam, mu, k, weights=weights).points
    written = read_mesh(out)
    np.testing.assert_array_equal(written.faces, source.faces)
    np.testing.assert_array_equal(written.points, expected)
    assert JSON_KEYS <= set(facts)
    assert (facts["method"], facts["lam"], facts["mu"], facts["iterations"]) == (method, lam, mu, k)
    assert facts["weights"] == weights and facts["fix_boundary"] is False
    assert facts["schema_version"] == 1
    assert 0.5 < facts["volume_ratio"] < 1.1


def test_ply_output_keeps_vertex_order_and_faces(capsys, tmp_path, grid_file):
    out = tmp_path / "out.ply"
    facts, _ = run_json(capsys, str(grid_file), "--fix-boundary", "-o", str(out))
    source = read_mesh(grid_file)
    written = read_mesh(out)
    np.testing.assert_array_equal(written.faces, source.faces)
    expected = smooth(source, "dual", fix_boundary=True).points
    np.testing.assert_allclose(written.points, expected, rtol=0, atol=1e-12)
    assert facts["fix_boundary"] is True and facts["volume_ratio"] is None  # open mesh


def test_noise_adds_error_measures_against_the_clean_input(capsys, tmp_path, sphere_file):
    out = tmp_path / "out.npz"
    facts, _ = run_json(
        capsys,
        str(sphere_file),
        "--preset",
        "taubin",
        "--noise",
        "normal:0.2",
        "--seed",
        "4",
        "-o",
        str(out),
    )
    clean = read_mesh(sphere_file)
    noisy = perturbation.normal_noise(clean, 0.2, seed=4)
    expected = smooth(noisy, "dual", TAUBIN_LAMBDA, TAUBIN_MU, 10).points
    np.testing.assert_array_equal(read_mesh(out).points, expected)
    rms = np.sqrt(np.mean(np.sum((expected - clean.points) ** 2, axis=1)))
    assert facts["rms_error"] == pytest.approx(rms)
    assert facts["mean_normal_angle_deg"] < facts["noisy_mean_normal_angle_deg"]


def test_default_paper_values_come_with_a_note(capsys, tmp_path, sphere_file):
    _, err = run_json(capsys, str(sphere_file), "-o", str(tmp_path / "a.npz"))
    notes = [line for line in err.splitlines() if line.startswith("note:")]
    assert len(notes) == 1 and "--preset taubin" in notes[0] and "0.6307" in notes[0]
    _, err = run_json(capsys, str(sphere_file), "--preset", "taubin", "-o", str(tmp_path / "b.npz"))
    assert "note:" not in err


def test_mu_with_laplacian_is_reported_as_ignored(capsys, tmp_path, sphere_file):
    facts, err = run_json(
        capsys,
        str(sphere_file),
        "--method",
        "laplacian",
        "--mu",
        "-0.5",
        "-o",
        str(tmp_path / "a.npz"),
    )
    assert "--mu does not apply" in err and facts["mu"] is None


def test_text_output_names_the_method_and_file(capsys, tmp_path, sphere_file):
    out = tmp_path / "a.npz"
    assert main(["smooth", str(sphere_file), "--method", "taubin", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "taubin" in text and str(out) in text and out.exists()


@pytest.mark.parametrize(
    "bad",
    [
        ["--lam", "0"],
        ["--lam", "-0.5"],
        ["--lam", "nan"],
        ["--mu", "0.3"],
        ["--mu", "nan"],
        ["--iterations", "-1"],
        ["--noise", "iso:-1"],
    ],
)
def test_invalid_parameters_exit_3_with_one_line(capsys, tmp_path, sphere_file, bad):
    out = tmp_path / "never.npz"
    assert main(["smooth", str(sphere_file), *bad, "-o", str(out)]) == 3
    err = capsys.readouterr().err
    lines = err.splitlines()  # parameters are refused before any note is printed
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert "Traceback" not in err and not out.exists()


@pytest.mark.parametrize(
    "options",
    [
        [],  # the paper's λ, μ: a note about its own rules
        ["--seed", "5"],  # a note: --seed without --noise
        ["--method", "laplacian", "--mu", "-0.5"],  # a note: --mu ignored
        ["--lam", "0.6", "--mu", "-0.7"],  # a note: one rule broken
    ],
)
def test_a_bad_file_gives_one_error_line_and_no_note(capsys, tmp_path, options):
    """Notes wait until the mesh is read: an unreadable file gives exactly one line."""
    out = tmp_path / "never.npz"
    bad = ROOT / "tests" / "data" / "bad" / "bowtie.off"
    assert main(["smooth", str(bad), *options, "-o", str(out)]) == 3
    captured = capsys.readouterr()
    assert captured.err.splitlines() == [captured.err.strip()]
    assert captured.err.startswith("error: bowtie.off: ") and "bow-tie" in captured.err
    assert captured.out == "" and not out.exists()


@pytest.mark.parametrize(
    ("options", "phrase"),
    [
        ([], "--preset taubin"),
        (["--preset", "taubin", "--seed", "5"], "--seed only applies"),
        (["--method", "laplacian", "--mu", "-0.5"], "--mu does not apply"),
    ],
)
def test_the_same_notes_still_come_once_the_mesh_loaded(
    capsys, tmp_path, sphere_file, options, phrase
):
    _, err = run_json(capsys, str(sphere_file), *options, "-o", str(tmp_path / "a.npz"))
    notes = [line for line in err.splitlines() if line.startswith("note:")]
    assert len(notes) == 1 and phrase in notes[0]


@pytest.mark.parametrize(
    "bad",
    [["--iterations", "2.5"], ["--noise", "gauss:1"], ["--noise", "normal:abc"], ["--lam", "x"]],
)
def test_malformed_values_are_usage_errors(capsys, tmp_path, sphere_file, bad):
    with pytest.raises(SystemExit) as exit_info:
        main(["smooth", str(sphere_file), *bad, "-o", str(tmp_path / "x.npz")])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.strip().splitlines()[-1].startswith("mesh-duality")


def test_subprocess_refusal_prints_one_line_and_exits_3(tmp_path, sphere_file):
    result = run_cli("smooth", str(sphere_file), "--lam", "-1", "-o", str(tmp_path / "x.npz"))
    assert result.returncode == 3
    assert result.stderr.strip().splitlines() == [
        "error: λ must be > 0 (it scales the smoothing step), got -1.0"
    ]
    assert result.stdout == ""
