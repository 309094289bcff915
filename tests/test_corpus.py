"""The hostile-input corpus (tests/data/bad): every file refused exactly, or handled without NaN.

Peers drop bad input silently (trimesh's face adjacency ignores non-manifold edges, Open3D
reads a quad PLY as a mesh without triangles, VTK readers only warn); we name the problem.
For every invalid file of ``CORPUS.json`` the core raises the documented error class with
the keyword in its message, and every command exits 3 with one ``error:`` line. Every
valid-but-unusual file goes through every command (exit 0, or 3 with one line saying why
not) with no NaN in any JSON payload or written file.
"""

from __future__ import annotations

import importlib.util
import json
import math
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import mesh_duality.app.commands.output as output
from mesh_duality.app.cli import main
from mesh_duality.core import errors
from mesh_duality.core.errors import MeshError
from mesh_duality.core.io import read_mesh
from tests.cli_process import run_cli, run_python

ROOT = Path(__file__).resolve().parent.parent
BAD = ROOT / "tests" / "data" / "bad"
CORPUS = json.loads((BAD / "CORPUS.json").read_text(encoding="utf-8"))
INVALID = [e for e in CORPUS if not e["valid"]]
VALID = [e for e in CORPUS if e["valid"]]

MESH_COMMANDS = ("info", "dual", "reconstruct", "noise", "smooth")

DOCUMENTED_NAN = {
    "growth_per_ring": (
        "core.reconstruction.noise.NoiseResult: NaN when fewer than 3 BFS depths have d_v > 0"
    ),
    "max_d_n": "core.reconstruction.noise.NoiseResult.c_n: NaN when every face has zero area",
    "mean_normal_angle_deg": "core.metrics.MeshComparison: NaN when no face can be compared",
    "noisy_mean_normal_angle_deg": "core.metrics.MeshComparison: NaN when no face is compared",
}
"""Payload keys core documents as NaN for 'not defined' (printed as null / n/a)."""

KNOWN_ISSUES = {e["file"]: e["known_issue"] for e in CORPUS if e.get("known_issue")}
"""Files that fail their checks because of a bug in existing code (reported, xfail strict)."""


def _ids(entries):
    return [e["file"] for e in entries]


def _mark(entry):
    reason = KNOWN_ISSUES.get(entry["file"])
    marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
    return pytest.param(entry, id=entry["file"], marks=marks)


# ------------------------------------------------------------------------ the corpus itself
def test_corpus_files_are_exactly_what_make_corpus_builds():
    spec = importlib.util.spec_from_file_location("make_corpus", BAD / "make_corpus.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    files, corpus = module.build()
    for name, content in files.items():
        assert (BAD / name).read_bytes() == content, f"{name} differs: rerun make_corpus.py"
    assert (BAD / "CORPUS.json").read_text(encoding="utf-8") == module.corpus_json(corpus)
    on_disk = {p.name for p in BAD.iterdir()} - {"make_corpus.py", "CORPUS.json", "__pycache__"}
    assert on_disk == set(files)


def test_corpus_covers_every_case_the_issue_lists():
    names = " ".join(e["file"] for e in CORPUS)
    for word in (
        "truncated_binary.ply", "truncated_ascii.ply", "face_count_too_large",
        "negative_index.obj", "out_of_range_index.obj", "mixed_polygons", "zero_bytes",
        "text_renamed.stl", "nan_", "inf_", "bowtie", "three_faces_on_edge", "flipped_faces",
        "duplicate_vertices_and_faces", "zero_area_faces", "single_triangle", "two_components",
        "unreferenced_vertices", "billion_faces",
    ):  # fmt: skip
        assert word in names
    error_names = {e["error"] for e in INVALID}
    documented = {
        n
        for n, c in vars(errors).items()
        if isinstance(c, type)
        and issubclass(c, MeshError)
        and c.__module__ == "mesh_duality.core.errors"
    }
    assert error_names <= documented
    # every validation error TriMesh can raise for a file is exercised
    assert {
        "MeshFileError", "IndexOutOfRangeError", "NonTriangleFaceError", "NonFiniteError",
        "EmptyMeshError", "NonManifoldVertexError", "NonManifoldEdgeError",
        "InconsistentOrientationError", "DuplicateFaceError", "DegenerateFaceError",
        "CoordinateTooLargeError",
    } <= error_names  # fmt: skip


# ------------------------------------------------------------------------ invalid files: core
@pytest.mark.parametrize("entry", INVALID, ids=_ids(INVALID))
def test_core_raises_the_documented_error_naming_the_problem(entry):
    path = BAD / entry["file"]
    expected = getattr(errors, entry["error"])
    with pytest.raises(MeshError) as info:
        read_mesh(path)
    assert type(info.value) is expected, f"{type(info.value).__name__}: {info.value}"
    message = str(info.value)
    assert entry["keyword"].lower() in message.lower()
    assert message.startswith(f"{entry['file']}: ")
    assert "\n" not in message


def test_billion_face_headers_are_refused_without_allocating():
    huge = [e for e in INVALID if e["file"].startswith("billion_faces")]
    assert len(huge) == 4
    read_mesh(BAD / "single_triangle.obj")  # load every reader module before measuring
    tracemalloc.start()
    try:
        for entry in huge:
            with pytest.raises(errors.MeshFileError, match="claim"):
                read_mesh(BAD / entry["file"])
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 16 * 2**20  # 10^9 faces would be 12 GB


# ------------------------------------------------------------------------ invalid files: CLI
def _run(argv: list[str], capsys) -> tuple[int, str, str]:
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _command_argv(command: str, path: Path, tmp_path: Path) -> list[str]:
    extra = {
        "info": [],
        "dual": ["-o", str(tmp_path / "dual.npz")],
        "reconstruct": ["-o", str(tmp_path / "rec.npz")],
        "noise": ["--csv", str(tmp_path / "noise.csv")],
        # the paper's preset (the default) notes that its λ, μ break the paper's rules: only
        # once the mesh is read, so an unreadable file still gives exactly one line
        "smooth": ["-o", str(tmp_path / "smooth.npz")],
    }[command]
    return [command, str(path), *extra, "--json"]


@pytest.mark.parametrize("entry", INVALID, ids=_ids(INVALID))
def test_every_command_exits_3_with_one_line_naming_the_problem(entry, tmp_path, capsys):
    for command in MESH_COMMANDS:
        code, out, err = _run(_command_argv(command, BAD / entry["file"], tmp_path), capsys)
        assert code == 3, (command, err)
        assert out == ""
        lines = err.splitlines()
        assert len(lines) == 1, (command, err)
        assert lines[0].startswith(f"error: {entry['file']}: ")
        assert entry["keyword"].lower() in lines[0].lower()
        assert list(tmp_path.iterdir()) == []  # nothing half-written


@pytest.mark.slow
def test_the_installed_command_exits_3_without_traceback():
    """A real process (not main() in-process): exit status and stderr as a user sees them."""
    files = ["billion_faces.ply", "bowtie.off", "nan_coordinates.obj", "quads.ply"]
    code = (
        "import sys\n"
        "from mesh_duality.app.cli import main\n"
        "codes = [main(['info', f]) for f in sys.argv[1:]]\n"
        "sys.exit(0 if codes == [3] * len(codes) else 1)\n"
    )
    env = {"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}
    done = run_python(["-c", code, *[str(BAD / f) for f in files]], env=env, timeout=60)
    assert done.returncode == 0, done.stderr
    lines = done.stderr.splitlines()
    assert len(lines) == len(files)
    assert all(line.startswith("error: ") for line in lines)
    assert "Traceback" not in done.stderr
    single = run_cli("info", str(BAD / "three_faces_on_edge.off"), env=env, timeout=60)
    assert single.returncode == 3
    assert single.stderr.count("\n") == 1 and "3 or more faces" in single.stderr


# ------------------------------------------------------------------------ valid-but-unusual
@pytest.mark.parametrize("entry", [_mark(e) for e in VALID])
def test_valid_unusual_files_load_with_their_warning(entry):
    mesh = read_mesh(BAD / entry["file"])
    messages = " | ".join(p.message for p in mesh.warnings())
    if entry["warning"] is None:
        assert "components" not in messages and "no face" not in messages
    else:
        assert entry["warning"] in messages


def _non_finite_paths(value, path: str = "") -> list[str]:
    if isinstance(value, dict):
        return [p for k, v in value.items() for p in _non_finite_paths(v, f"{path}.{k}")]
    if isinstance(value, list | tuple):
        return [p for i, v in enumerate(value) for p in _non_finite_paths(v, f"{path}[{i}]")]
    if isinstance(value, np.ndarray) and value.dtype.kind in "fc":
        return [] if np.all(np.isfinite(value)) else [path]
    if isinstance(value, float | np.floating) and not math.isfinite(value):
        return [path]
    return []


def _assert_file_finite(path: Path) -> None:
    if path.suffix == ".npz":
        with np.load(path, allow_pickle=False) as data:
            for key in data.files:
                array = data[key]
                if array.dtype.kind in "fc":
                    assert np.all(np.isfinite(array)), f"{path.name}:{key} has NaN/inf"
    elif path.suffix == ".csv":
        lines = path.read_text("utf-8").splitlines()
        for line in lines[1:]:
            for cell in line.split(","):
                if cell:
                    assert math.isfinite(float(cell)), f"{path.name}: {line}"


COMMAND_VARIANTS = [
    ("info", []),
    ("dual", []),
    ("reconstruct", []),
    ("reconstruct", ["--method", "least-squares"]),
    ("noise", []),
    ("noise", ["--target", "all"]),
    ("smooth", []),
    ("smooth", ["--weights", "inverse-distance", "--method", "dual"]),
    ("smooth", ["--weights", "inverse-distance", "--method", "taubin", "--noise", "normal:0.1"]),
]


@pytest.mark.parametrize("entry", [_mark(e) for e in VALID])
def test_every_command_handles_valid_unusual_files_without_nan(
    entry, tmp_path, capsys, monkeypatch
):
    payloads: list = []
    plain = output.plain

    def recording_plain(value):
        if not payloads or payloads[-1] is not value:
            payloads.append(value)
        return plain(value)

    monkeypatch.setattr(output, "plain", recording_plain)
    for command, options in COMMAND_VARIANTS:
        payloads.clear()
        argv = [*_command_argv(command, BAD / entry["file"], tmp_path), *options]
        code, out, err = _run(argv, capsys)
        lines = err.splitlines()
        assert all(line.startswith(("warning: ", "note: ", "error: ")) for line in lines), err
        assert code in (0, 3), (command, options, err)
        if code == 3:
            assert len([line for line in lines if line.startswith("error: ")]) == 1
            if command == "reconstruct" and out:  # the report of a refused -o (README)
                refused = json.loads(out)
                assert refused["reconstructed"] is False and "output" not in refused
                assert "not writing" in err and not list(tmp_path.iterdir())
            else:
                assert out == ""
            continue
        assert payloads, (command, out)
        report = json.loads(out)
        bad = _non_finite_paths(payloads[0])
        undocumented = [p for p in bad if p.lstrip(".") not in DOCUMENTED_NAN]
        assert undocumented == [], (command, options, undocumented)
        for key in bad:
            assert report[key.lstrip(".")] is None  # NaN is printed as null, never as NaN
        for written in tmp_path.iterdir():
            _assert_file_finite(written)
            written.unlink()


# ------------------------------------------------------------------------ bugs found here
def test_tiny_coordinates_are_not_all_reported_as_zero_area():
    """An icosahedron scaled by 1e-300 has 20 faces of equal, non-zero area.

    ``TriMesh.zero_area_faces`` compared ``face_areas`` with 1e-14 × diagonal², and both
    underflowed to 0 (``np.cross`` of 1e-300 vectors, ``np.linalg.norm`` of the diagonal), so
    every face was reported as zero-area and ``face_normals`` were all zero. The geometry
    is now computed on the points divided by a power of two (``TriMesh.coordinate_scale``).
    """
    mesh = read_mesh(BAD / "tiny_coordinates.off")
    assert mesh.zero_area_faces.shape[0] == 0
    assert np.allclose(np.linalg.norm(mesh.face_normals, axis=1), 1.0)
    assert not [p for p in mesh.warnings() if p.kind == "zero_area_faces"]


def test_single_triangle_reconstructs_to_a_verdict_not_an_index_error():
    """Least squares on a mesh without interior edges
    (core.reconstruction.null_space.solve_from_dual)."""
    from mesh_duality.core.dual import dual_mesh
    from mesh_duality.core.reconstruction.methods import reconstruct

    mesh = read_mesh(BAD / "single_triangle.obj")
    result = reconstruct(dual_mesh(mesh), "least-squares")
    assert not result.reconstructed
    assert result.kernel.dimension == 2  # one equation, three unknown vertices
    # the least-norm offsets put every vertex at the barycenter, which satisfies eq. (6)
    assert np.allclose(result.points, mesh.points.mean(axis=0))


def test_inverse_distance_weights_of_coincident_points_are_finite_and_uniform():
    """All points equal: every distance is 0 and the weights must stay finite (no overflow)."""
    from mesh_duality.core import operators

    mesh = read_mesh(BAD / "all_coincident.off")
    for average in (operators.average_ff, operators.average_vv):
        weights = average(mesh, "inverse-distance").toarray()
        assert np.all(np.isfinite(weights))
        assert np.allclose(weights, average(mesh, "uniform").toarray())
