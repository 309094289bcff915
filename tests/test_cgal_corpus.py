"""`info` on every mesh of Debian's libcgal-demo data (fetched by scripts/setup.sh).

Each of the 139 ``.off`` files is read or refused with its expected error class. The
refusals were checked by hand, file by file: the ``*-shuffled`` files are CGAL's test data
for orientation repair (faces with flipped orientation), ``prim.off`` declares 7 faces but
lists 8, ``kitten.off`` is a point set (``data/points_3``), ``polygon_mesh.off`` has two
bow-tie vertices; the polygon files hold faces of 4+ vertices, counted here from the text
independently of the reader. Every other file must read.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from mesh_duality.app.cli import main
from mesh_duality.core import errors

ROOT = Path(__file__).resolve().parents[1] / ".cache" / "cgal-data"
FILES = sorted(ROOT.rglob("*.off")) if ROOT.is_dir() else []

EXPECTED_ERRORS = {
    "blobby-shuffled.off": "InconsistentOrientationError",
    "cube-shuffled.off": "InconsistentOrientationError",
    "oblong-shuffled.off": "InconsistentOrientationError",
    "tet-shuffled.off": "InconsistentOrientationError",
    "prim.off": "MeshFileError",
    "kitten.off": "EmptyMeshError",
    "polygon_mesh.off": "NonManifoldVertexError",
}


def has_polygons(path: Path) -> bool:
    """True when a face line of the (plain-text) OFF file lists 4+ vertices."""
    lines = [ln.split("#", 1)[0].split() for ln in path.read_text("utf-8").splitlines()]
    lines = [ln for ln in lines if ln]
    head = lines[0][1:] or lines[1]
    start = 1 if lines[0][1:] else 2
    n_vertices, n_faces = int(head[0]), int(head[1])
    faces = lines[start + n_vertices : start + n_vertices + n_faces]
    return any(int(f[0]) > 3 for f in faces)


def expected(path: Path) -> str | None:
    if path.name in EXPECTED_ERRORS:
        return EXPECTED_ERRORS[path.name]
    return "NonTriangleFaceError" if has_polygons(path) else None


@pytest.mark.skipif(not FILES, reason=f"no CGAL meshes in {ROOT} (run scripts/setup.sh as root)")
def test_every_cgal_mesh_is_read_or_refused_with_its_expected_error(capsys):

    assert len(FILES) >= 130
    wrong = []
    for path in FILES:
        code = main(["info", str(path), "--json"])
        _, err = capsys.readouterr()
        want = expected(path)
        if want is None:
            if code != 0:
                wrong.append(f"{path.name}: expected to read, got {err.strip()}")
            continue
        cls = getattr(errors, want)
        # the one stderr line names the problem; the class is checked through read_mesh
        try:
            from mesh_duality.core.io import read_mesh

            read_mesh(path)
            wrong.append(f"{path.name}: expected {want}, read")
        except errors.MeshError as exc:
            if type(exc) is not cls:
                wrong.append(f"{path.name}: expected {want}, got {type(exc).__name__}")
        if code != 3 or not err.startswith("error: "):
            wrong.append(f"{path.name}: exit {code}, stderr {err!r}")
    assert not wrong, "\n".join(wrong)
