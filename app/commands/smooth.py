"""``mesh-duality smooth MESH -o OUT``: Laplacian, Taubin or dual Laplacian smoothing (Sec. 5).

The output keeps the input's vertex order and faces (``.npz`` is lossless) and is written
atomically by :func:`core.io.write_mesh`. With ``--noise`` the input is perturbed first
(seeded) and the result is also compared with the clean input.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from typing import Any

import numpy as np

from ...core import metrics, numeric, operators
from ...core.concurrency import side_by_side
from ...core.errors import ParameterError
from ...core.io import check_write_format, write_mesh
from ...core.mesh import MAX_COORDINATE, TriMesh, all_representable
from ...core.smoothing import methods as smoothing
from ...core.smoothing import perturbation
from ...core.smoothing.transfer import DIVERGENCE_RATIO, parameter_claims, transfer_function
from ..loading import ensure_vtk_formats, load_mesh
from . import options
from .output import emit_json, warn

NAME = "smooth"
HELP = "smooth a mesh: Laplacian (eq. 7), Taubin λ|μ or dual Laplacian (eq. 8)"
DESCRIPTION = (
    "Smooth MESH and write the result to OUT (same vertex order and faces). "
    "Defaults are the paper's λ = 0.6, μ = -0.5640, k = 10 (--preset paper)."
)

PRESETS: dict[str, tuple[float, float, int]] = {
    "paper": (smoothing.PAPER_LAMBDA, smoothing.PAPER_MU, smoothing.PAPER_ITERATIONS),
    "taubin": (smoothing.TAUBIN_LAMBDA, smoothing.TAUBIN_MU, smoothing.PAPER_ITERATIONS),
}


def note(message: str) -> None:
    print(f"note: {message}", file=sys.stderr)


def _noise(text: str) -> tuple[str, float]:
    kind, sep, value = text.partition(":")
    if not sep or kind not in perturbation.NOISE_KINDS:
        raise argparse.ArgumentTypeError(f"expected normal:SIGMA or iso:SIGMA, got {text!r}")
    try:
        sigma = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"SIGMA must be a number, got {value!r}") from None
    return kind, sigma


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = options.command_parser(sub, NAME, run, HELP, DESCRIPTION)
    options.add_mesh_argument(p)
    options.add_output_option(p, "output mesh file", required=True)
    p.add_argument(
        "--method",
        choices=smoothing.METHODS,
        default="dual",
        help="Laplacian (eq. 7) or Taubin on the mesh, or dual Laplacian (eq. 8: smoothed on "
        "the dual, mapped back by N_VF) (default: dual)",
    )
    p.add_argument(
        "--preset",
        choices=tuple(PRESETS),
        default="paper",
        help="paper: λ=0.6, μ=-0.5640, k=10; taubin: λ=0.6307, μ=-0.6732, k=10",
    )
    options.add_filter_options(
        p, "λ > 0", "μ <= 0 (0 with --method dual: the plain dual Laplacian)"
    )
    p.add_argument("--iterations", "-k", type=int, default=None, metavar="K", help="k >= 0")
    p.add_argument(
        "--weights",
        choices=operators.WEIGHTS,
        default="uniform",
        help="the Laplacian's weights: uniform (the paper's) or inverse edge length "
        "(default: uniform)",
    )
    p.add_argument(
        "--fix-boundary",
        action="store_true",
        help="keep the primal boundary vertices at their input positions",
    )
    p.add_argument(
        "--noise",
        type=_noise,
        default=None,
        metavar="normal:SIGMA|iso:SIGMA",
        help="perturb the input first (σ × mean edge length), seeded by --seed",
    )
    p.add_argument("--seed", type=int, default=0, metavar="S", help="noise seed (default 0)")
    options.add_json_option(p)


def _parameters(args: argparse.Namespace) -> tuple[float, float | None, int, list[str]]:
    """λ, μ (None for laplacian), k, checked, and the notes to print once the mesh loaded."""
    notes: list[str] = []
    lam, mu, k = PRESETS[args.preset]
    lam = lam if args.lam is None else args.lam
    mu_used: float | None = mu if args.mu is None else args.mu
    k = k if args.iterations is None else args.iterations
    if args.method == "laplacian":
        if args.mu is not None:
            notes.append("--mu does not apply to --method laplacian (ignored)")
        mu_used = None
    smoothing.check_parameters(args.method, lam, mu_used, k)
    if mu_used is not None and mu_used != 0.0:
        claims = parameter_claims(lam, mu_used)
        broken = [c for c in claims.claims if c.name in ("taubin_order", "passband_rule")]
        if all(c.fails for c in broken):
            origin = "the paper's values" if (lam, mu_used) == PRESETS["paper"][:2] else "these"
            notes.append(
                f"λ = {lam:g}, μ = {mu_used:g} ({origin}) break the paper's own rules "
                f"-μ > λ > 0 and 1/λ + 1/μ = 0.1 (k_PB = {claims.k_pb:+.3f}); "
                "--preset taubin (λ = 0.6307, μ = -0.6732, k_PB ≈ 0.1) is the classic choice"
            )
        elif any(c.fails for c in broken):
            failed = " and ".join(c.statement.split(" (")[0] for c in broken if c.fails)
            notes.append(
                f"λ = {lam:g}, μ = {mu_used:g} break the rule {failed} (k_PB = {claims.k_pb:+.3f})"
            )
    return float(lam), mu_used, int(k), notes


def run(args: argparse.Namespace) -> int:
    # parameters are checked before reading, but notes wait for the mesh: a file that
    # cannot be read gives its one error line and nothing else
    lam, mu, k, notes = _parameters(args)
    ensure_vtk_formats(args.output)
    check_write_format(args.output)
    if args.noise is not None:
        perturbation.check_sigma(args.noise[1])
    elif args.seed != 0:
        notes.append("--seed only applies with --noise (ignored)")
    clean = load_mesh(args.mesh)
    for message in notes:
        note(message)
    facts = smooth_report(
        clean,
        args.method,
        lam,
        mu,
        k,
        weights=args.weights,
        fix_boundary=bool(args.fix_boundary),
        noise=args.noise,
        seed=args.seed,
        output=args.output,
        on_problems=lambda problems: [warn(p.message) for p in problems],
    )
    if args.json:
        emit_json(facts)
        return 0
    _print_text(facts)
    return 0


def smooth_report(
    clean: TriMesh,
    method: str,
    lam: float,
    mu: float | None,
    k: int,
    *,
    weights: str = "uniform",
    fix_boundary: bool = False,
    noise: tuple[str, float] | None = None,
    seed: int = 0,
    output: str | None = None,
    on_problems: Callable[[list], object] | None = None,
) -> dict[str, Any]:
    """The facts ``smooth --json`` prints (parameters checked by the caller): ``clean``
    perturbed by ``noise`` (kind, σ) when given, smoothed, measured; written to ``output``
    when given (``"output"`` is then one of the facts). One implementation for the command
    and ``mesh-duality study`` (:mod:`app.study`)."""
    source = clean
    if noise is not None:
        source = perturbation.perturb(clean, noise[0], noise[1], seed)

    # the warnings' scans (zero-area faces, components) beside the operators' build: both
    # are compiled passes that release the GIL (method and weights are checked already)
    problems, seconds_prepare = side_by_side(
        clean.warnings, lambda: smoothing.prepare(source, method, weights)
    )
    if on_problems is not None:
        on_problems(problems)
    result = smoothing.smooth(  # (one-shot: the engine is freed before the writing)
        source, method, lam, mu, k, weights=weights, fix_boundary=fix_boundary, keep_engine=False
    )
    seconds_operators = seconds_prepare + result.seconds_operators
    if not all_representable(result.points):
        raise ParameterError(
            "the iteration diverged: the smoothed points overflowed (NaN, inf or beyond "
            f"±{MAX_COORDINATE:.0e}); {transfer_gain_text(lam, mu, k)}; nothing written"
        )
    smoothed = source.with_points(result.points, copy=False)  # (the result's own array)

    def reports() -> tuple[np.ndarray, float | None, float | None]:
        return (
            metrics.vertex_errors(smoothed.points, source.points),
            metrics.volume_ratio(smoothed, source),
            metrics.bounding_box_diagonal_ratio(smoothed, source),
        )

    if output is not None:  # the file is written while the reports are computed
        _, (displacement, volume_ratio, growth) = side_by_side(
            lambda: write_mesh(output, smoothed), reports
        )
    else:
        displacement, volume_ratio, growth = reports()
    if growth is not None and growth > DIVERGENCE_RATIO:
        warn(
            f"the iteration diverged: the bounding-box diagonal grew {growth:.3g}× "
            f"(more than {DIVERGENCE_RATIO:g}×); {transfer_gain_text(lam, mu, k)}"
        )

    facts: dict[str, Any] = {
        "method": method,
        "lam": lam,
        "mu": mu,
        "iterations": k,
        "weights": weights,
        "fix_boundary": bool(fix_boundary),
        "backend": result.backend,
        "seconds_operators": seconds_operators,
        "seconds_smoothing": result.seconds_smoothing,
        "volume_ratio": volume_ratio,
        "bbox_diagonal_ratio": growth,
        "rms_displacement": numeric.rms(displacement),
    }
    if output is not None:
        facts["output"] = str(output)
    if noise is not None:
        kind, sigma = noise
        after = metrics.compare(smoothed, clean)
        before = metrics.compare(source, clean)
        facts.update(
            {
                "noise": kind,
                "noise_sigma": sigma,
                "seed": seed,
                "rms_error": after.rms_vertex_error,
                "mean_normal_angle_deg": after.mean_normal_angle_deg,
                "noisy_rms_error": before.rms_vertex_error,
                "noisy_mean_normal_angle_deg": before.mean_normal_angle_deg,
            }
        )
    return facts


def transfer_gain_text(lam: float, mu: float | None, k: int) -> str:
    """Why: max |f(t)| on t ∈ [0, 2] (the spectrum of L and L') of the filter of one
    iteration, f(t) = (1 − λt)(1 − μt) (1 − λt for laplacian or μ = 0), and its k-th power."""
    mu_f = 0.0 if mu is None else float(mu)
    candidates = [0.0, 2.0]
    if mu_f != 0.0:
        t_bar = 0.5 * (1.0 / lam + 1.0 / mu_f)  # the vertex of the parabola
        if 0.0 < t_bar < 2.0:
            candidates.append(t_bar)
    t, values = transfer_function(lam, mu_f, 1, np.array(candidates))
    gains = np.abs(values)
    worst = int(np.argmax(gains))
    gain, at = float(gains[worst]), float(t[worst])
    formula = "|1 − λt|" if mu_f == 0.0 else "|(1 − λt)(1 − μt)|"
    params = f"λ = {lam:g}" + ("" if mu is None else f", μ = {mu_f:g}")
    if gain <= 1.0:
        return f"|f(t)| = {formula} <= 1 on [0, 2] ({params})"
    exponent = k * math.log10(gain)
    amplification = f"{10.0**exponent:.3g}" if exponent < 300 else f"10^{exponent:.0f}"
    return (
        f"|f(t)| = {formula} > 1 on part of [0, 2], up to {gain:.4g} at t = {at:.3g} "
        f"({params}), so k = {k} iterations can amplify by {gain:.4g}^{k} = {amplification}"
    )


def _fmt(value: float | None, spec: str = ".6g") -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    return format(value, spec)


def _print_text(facts: dict[str, Any]) -> None:
    mu = "n/a (laplacian)" if facts["mu"] is None else _fmt(facts["mu"])
    print(
        f"method          {facts['method']} ({facts['weights']} weights"
        f"{', boundary fixed' if facts['fix_boundary'] else ''})"
    )
    print(f"λ, μ, k         {_fmt(facts['lam'])}, {mu}, {facts['iterations']}")
    print(f"operators       {facts['seconds_operators']:.4f} s")
    print(f"smoothing       {facts['seconds_smoothing']:.4f} s ({facts['backend']})")
    print(f"volume ratio    {_fmt(facts['volume_ratio'])}  (smoothed / input, closed meshes)")
    print(f"bbox ratio      {_fmt(facts['bbox_diagonal_ratio'])}")
    print(f"RMS displacement {_fmt(facts['rms_displacement'])}")
    if "rms_error" in facts:
        print(
            f"vs clean input  RMS error {_fmt(facts['noisy_rms_error'])} -> "
            f"{_fmt(facts['rms_error'])}, mean normal angle "
            f"{_fmt(facts['noisy_mean_normal_angle_deg'], '.3f')}° -> "
            f"{_fmt(facts['mean_normal_angle_deg'], '.3f')}°"
        )
    print(f"wrote           {facts['output']}")
