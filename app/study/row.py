"""One row of a study: what the single-mesh commands print for one mesh, in one dict.

:func:`study_row` calls the functions the commands build their ``--json`` with
(``info``'s :func:`~app.commands.info.mesh_info`, ``dual``'s
:func:`~app.commands.dual.dual_report`, ``reconstruct``'s
:func:`~app.commands.reconstruct.reconstruct_report`, ``noise``'s
:func:`~app.commands.noise.noise_report`, ``smooth``'s
:func:`~app.commands.smooth.smooth_report`, ``claims``'s
:func:`~app.commands.claims.claims_report`): each section of a row equals the command's
``--json`` for that file (without ``schema_version``; NaN and inf are ``None``), and there
is no second implementation to drift.

A failure never escapes: a file that cannot be read gives a row with ``status`` "failed"
and its error class and message; a section that fails (e.g. eq. (4) has no seed on this
mesh) holds its error class and message and the others are still measured.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...core.claims import GAP_ITERATIONS, check_claims
from ...core.dual import dual_mesh
from ...core.mesh import TriMesh
from ...core.reconstruction.noise import PAPER_EPSILON, noise_propagation
from ...core.smoothing import methods as smoothing
from ..json_values import plain

ROW_VERSION = 1
"""Bump when a row's meaning changes: it is part of the key, so old rows are recomputed."""


@dataclass(frozen=True)
class StudyParameters:
    """What every row is computed with (part of each row's key: change one, recompute).

    The noise experiment is ``noise --target all --sigma SIGMA --method M`` for each
    method; the smoothing is ``smooth --method M --noise KIND:SIGMA --seed S`` with the
    paper's λ, μ, k; the claims are ``claims --lam L --mu M --iterations K``.
    """

    reconstruct_methods: tuple[str, ...] = ("paper", "stable", "least-squares")
    noise_methods: tuple[str, ...] = ("paper", "stable", "least-squares")
    noise_sigma: float = PAPER_EPSILON
    noise_seed: int = 0
    smooth_methods: tuple[str, ...] = ("dual", "taubin")
    smooth_noise: tuple[str, float] = ("normal", 0.1)
    smooth_seed: int = 0
    lam: float = smoothing.PAPER_LAMBDA
    mu: float = smoothing.PAPER_MU
    iterations: int = smoothing.PAPER_ITERATIONS
    gap_iterations: int = GAP_ITERATIONS
    sections: tuple[str, ...] = ("info", "dual", "reconstruct", "noise", "smooth", "claims")
    extra: dict[str, Any] = field(default_factory=dict, compare=False, hash=False)

    def as_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d.pop("extra")
        return plain(d)

    def digest(self) -> str:
        """A short hash of the parameters (and :data:`ROW_VERSION`), for the row key."""
        text = json.dumps({"v": ROW_VERSION, **self.as_dict()}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def command_lines(self, mesh: str) -> dict[str, list[list[str]]]:
        """The single commands whose ``--json`` each section equals (for tests and docs)."""
        kind, sigma = self.smooth_noise
        return {
            "info": [["info", mesh, "--json"]],
            "dual": [["dual", mesh, "--json"]],
            "reconstruct": [
                ["reconstruct", mesh, "--method", m, "--json"] for m in self.reconstruct_methods
            ],
            "noise": [
                [
                    "noise",
                    mesh,
                    "--target",
                    "all",
                    "--sigma",
                    repr(self.noise_sigma),
                    "--seed",
                    str(self.noise_seed),
                    "--method",
                    m,
                    "--json",
                ]
                for m in self.noise_methods
            ],
            "smooth": [
                [
                    "smooth",
                    mesh,
                    "-o",
                    "OUT",
                    "--method",
                    m,
                    "--noise",
                    f"{kind}:{sigma!r}",
                    "--seed",
                    str(self.smooth_seed),
                    "--lam",
                    repr(self.lam),
                    "--mu",
                    repr(self.mu),
                    "-k",
                    str(self.iterations),
                    "--json",
                ]
                for m in self.smooth_methods
            ],
            "claims": [
                [
                    "claims",
                    mesh,
                    "--lam",
                    repr(self.lam),
                    "--mu",
                    repr(self.mu),
                    "--iterations",
                    str(self.gap_iterations),
                    "--json",
                ]
            ],
        }


MeshSource = str | Path | TriMesh | tuple


def content_hash(source: MeshSource) -> str:
    """sha256 of a file's bytes, or of a mesh's points and faces (the key's content part)."""
    h = hashlib.sha256()
    if isinstance(source, str | Path) and Path(source).is_file():
        with open(source, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
    elif isinstance(source, str | Path):  # a generator spec, or a missing file
        h.update(str(source).encode())
    else:
        points, faces = (source.points, source.faces) if isinstance(source, TriMesh) else source[:2]
        for a in (np.ascontiguousarray(points, float), np.ascontiguousarray(faces, np.int64)):
            h.update(str(a.shape).encode())
            h.update(a.tobytes())
    return h.hexdigest()


def source_name(source: MeshSource, index: int | None = None) -> str:
    """The ``path`` column: a file's absolute path, a spec as given, or ``mesh[i]``."""
    if isinstance(source, str | Path):
        p = Path(source)
        return str(p.resolve()) if p.exists() else str(source)
    return f"mesh[{index}]" if index is not None else "mesh"


def _load(source: MeshSource) -> TriMesh:
    if isinstance(source, TriMesh):
        return source
    if isinstance(source, str | Path):
        from ..commands.generate import source_mesh

        return source_mesh(str(source))
    return TriMesh(source[0], source[1])


def error_fields(exc: BaseException) -> dict[str, str]:
    return {"error_class": type(exc).__name__, "error_message": str(exc)}


def _section(compute: Callable[[], Any]) -> Any:
    try:
        return plain(compute())
    except Exception as exc:
        return error_fields(exc)


def study_row(
    source: MeshSource, parameters: StudyParameters | None = None, *, name: str | None = None
) -> dict[str, Any]:
    """The row of one mesh: a path (any format ``info`` reads, or a generator spec), a
    :class:`~core.mesh.TriMesh` or a ``(points, faces)`` pair.

    Returns a dict with ``path``, ``status`` ("ok" or "failed"), ``error_class``,
    ``error_message``, ``n_faces``, ``seconds``, ``warnings`` and ``sections``: ``info``,
    ``dual`` and ``claims`` as their commands print them, ``reconstruct``, ``noise`` and
    ``smooth`` keyed by method. Never raises for a bad mesh.
    """
    from ..commands.claims import claims_report
    from ..commands.dual import dual_report
    from ..commands.info import mesh_info
    from ..commands.noise import noise_report, operator_bound
    from ..commands.reconstruct import reconstruct_report
    from ..commands.smooth import smooth_report

    p = parameters or StudyParameters()
    start = time.perf_counter()
    row: dict[str, Any] = {
        "path": name if name is not None else source_name(source),
        "status": "ok",
        "error_class": None,
        "error_message": None,
        "n_vertices": None,
        "n_faces": None,
        "seconds": None,
        "warnings": [],
        "sections": {},
    }
    try:
        mesh = _load(source)
    except Exception as exc:
        row.update(status="failed", **error_fields(exc))
        row["seconds"] = time.perf_counter() - start
        return row
    row["n_vertices"], row["n_faces"] = mesh.n_vertices, mesh.n_faces
    row["warnings"] = [problem.message for problem in mesh.warnings()]
    sections = row["sections"]
    wanted = set(p.sections)
    dual = None
    if "info" in wanted:
        sections["info"] = _section(lambda: mesh_info(mesh))
    if wanted & {"dual", "reconstruct"}:
        try:
            dual = dual_mesh(mesh)
        except Exception as exc:
            sections["dual"] = error_fields(exc)
    if "dual" in wanted and dual is not None:
        sections["dual"] = _section(lambda: dual_report(mesh, dual))
    if "reconstruct" in wanted:
        sections["reconstruct"] = {
            m: (
                _section(lambda m=m: reconstruct_report(dual, m, None, mesh)[2])
                if dual is not None
                else sections["dual"]
            )
            for m in p.reconstruct_methods
        }
    if "noise" in wanted:

        def noise(m: str) -> dict:
            result = noise_propagation(
                mesh, "all", sigma=p.noise_sigma, seed=p.noise_seed, method=m
            )
            return noise_report(result, operator_bound(mesh, m))

        sections["noise"] = {m: _section(lambda m=m: noise(m)) for m in p.noise_methods}
    if "smooth" in wanted:

        def smooth(m: str) -> dict:
            mu = None if m == "laplacian" else p.mu
            smoothing.check_parameters(m, p.lam, mu, p.iterations)
            return smooth_report(
                mesh, m, p.lam, mu, p.iterations, noise=p.smooth_noise, seed=p.smooth_seed
            )

        sections["smooth"] = {m: _section(lambda m=m: smooth(m)) for m in p.smooth_methods}
    if "claims" in wanted:
        sections["claims"] = _section(
            lambda: claims_report(check_claims(mesh, p.lam, p.mu, gap_iterations=p.gap_iterations))
        )
    row["seconds"] = time.perf_counter() - start
    return row
