"""Peak memory of whole commands at 3.7·10⁵ and 7.4·10⁵ faces, under bounds per face.

Each command runs in a fresh process started by a small launcher (a child's ``ru_maxrss``
counts the pages it shared with its parent before ``exec``, so the process that forks it
must be small, not this test's worker); the launcher reports that process's own
``ru_maxrss`` (``os.wait4``: the child alone, not the largest of every child it ran, as
``RUSAGE_CHILDREN`` would give). ``RLIMIT_AS`` is not used: numba's and OpenBLAS's
reservations of address space make it fail far from the real footprint.

The fixed cost of a process (Python, numpy, numba, the kernels: ~150 MB) is most of the
peak at these sizes, so the bound is on the *marginal* bytes per face, the growth of the
peak from one mesh to the other (twice its faces) divided by the faces added, and on the
peak at the larger mesh. Measured on the 2-core AMD EPYC of issue 33 (docs/benchmarks.md,
"Memory"; two runs, the same to 1 MiB): ``info`` 184 B per added face and 270 MiB,
``smooth --method dual`` 232 B and 305 MiB. The bounds are 1.5× those: a change that
makes either cost grow by half fails (before issue 33's changes ``smooth`` peaked at
606 B per face at 1.49M faces, 331 B after them).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mesh_duality.core import TriMesh
from mesh_duality.core.generators import random_edge_flips, subdivide
from mesh_duality.core.io import read_mesh, write_mesh
from tests.cli_process import headless_env
from tests.jit import needs_jit

pytestmark = needs_jit  # (the sizes here take the numba paths)

ROOT = Path(__file__).resolve().parent.parent

BOUNDS = {  # command: (marginal bytes per face, MiB at the larger mesh), 1.5× measured
    "info": (1.5 * 184, 1.5 * 270),
    "smooth": (1.5 * 232, 1.5 * 305),
}
ARGV = {
    "info": ["info", "--json"],
    "smooth": ["smooth", "--method", "dual", "-o", "{out}"],
}


LAUNCHER = """
import os, subprocess, sys
child = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
stderr = child.stderr.read()
_, status, usage = os.wait4(child.pid, 0)
sys.stderr.buffer.write(stderr)
print(os.waitstatus_to_exitcode(status), usage.ru_maxrss * 1024)  # (ru_maxrss: KiB)
"""


def peak_bytes(argv: list[str]) -> int:
    """Peak RSS in bytes of ``python -m mesh_duality.app.cli ARGV``, run to success."""
    cli = [sys.executable, "-m", "mesh_duality.app.cli", *argv]
    result = subprocess.run(
        [sys.executable, "-c", LAUNCHER, *cli],
        capture_output=True,
        text=True,
        encoding="utf-8",  # the commands print λ and μ; the floor run's locale is ASCII
        env=headless_env(),
        cwd=ROOT,
        timeout=120,
    )
    code, peak = result.stdout.split()
    assert code == "0", result.stderr[-400:]
    return int(peak)


def _two_copies(mesh: TriMesh) -> TriMesh:
    """Two disjoint copies of ``mesh`` side by side: twice the faces, the same local shape."""
    shift = np.array([2.0 * mesh.bounding_box_diagonal, 0.0, 0.0])
    points = np.vstack([mesh.points, mesh.points + shift])
    faces = np.vstack([mesh.faces, mesh.faces + mesh.n_vertices])
    return TriMesh(points, faces)


@pytest.fixture(scope="module")
def meshes(tmp_path_factory) -> dict[str, tuple[Path, int]]:
    folder = tmp_path_factory.mktemp("memory")
    cow = random_edge_flips(subdivide(read_mesh(ROOT / "assets" / "cow.off"), 3), 0.01, seed=0)
    paths = {}
    for name, mesh in (("one", cow), ("two", _two_copies(cow))):
        path = folder / f"{name}.ply"
        write_mesh(path, mesh)
        paths[name] = (path, mesh.n_faces)
    return paths


@pytest.mark.parametrize("command", sorted(BOUNDS))
def test_peak_memory_per_face(command, meshes, tmp_path):
    (small, n_small), (large, n_large) = meshes["one"], meshes["two"]
    assert (n_small, n_large) == (371_456, 742_912)  # cow ×4³ + 1 % flips, and twice it
    peaks = []
    for path in (small, large):
        argv = [a.format(out=tmp_path / "out.ply") for a in ARGV[command]]
        peaks.append(peak_bytes([*argv, str(path)]))
    marginal = (peaks[1] - peaks[0]) / (n_large - n_small)
    per_face_bound, mib_bound = BOUNDS[command]
    report = (
        f"{command}: {peaks[0] / 2**20:.0f} MiB at {n_small:,} faces, "
        f"{peaks[1] / 2**20:.0f} MiB at {n_large:,}: {marginal:.0f} B per added face"
    )
    assert marginal < per_face_bound, report
    assert peaks[1] < mib_bound * 2**20, report
    assert marginal > 0, report  # (a larger mesh that costs nothing: the run did no work)
