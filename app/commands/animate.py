"""``mesh-duality animate reconstruction|smoothing|noise MESH -o OUT.mp4|.gif``: a replay as a
video for slides, rendered off-screen (no display) from the scenes of the GUI's tabs.

- reconstruction: eq. (3) from the seed edge, face by face, with the BFS depth and the
  count of visited faces on screen;
- smoothing: k = 0…K of the dual smoothing (eq. 8) beside Taubin's, coloured by d_v in one
  locked range;
- noise: Sec. 4.3's perturbed seeds, the error appearing BFS ring by ring.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ...core.errors import ParameterError
from ...core.reconstruction.methods import METHODS
from ...core.smoothing.methods import PAPER_LAMBDA, PAPER_MU
from ..loading import load_mesh
from . import options
from .output import emit_json

NAME = "animate"
HELP = "render a replay (reconstruction, smoothing, noise) to an MP4 or GIF, off-screen"
DESCRIPTION = __doc__.split("\n\n", 1)[1] if __doc__ else ""


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected WIDTHxHEIGHT, e.g. 960x540, got {text!r}"
        ) from None
    return w, h


def add_parser(sub: argparse._SubParsersAction) -> None:
    from ..share.animation import DEFAULT_FPS, KINDS, PALETTES

    p = options.command_parser(sub, NAME, run, HELP, DESCRIPTION)
    p.add_argument("kind", choices=KINDS, help="which replay")
    options.add_mesh_argument(p)
    options.add_output_option(p, "the video: .mp4 (H.264) or .gif", required=True)
    p.add_argument(
        "--fps", type=float, default=DEFAULT_FPS, help=f"frames a second ({DEFAULT_FPS})"
    )
    p.add_argument(
        "--seconds",
        type=float,
        default=None,
        help="length (reconstruction 8, smoothing and noise 6)",
    )
    p.add_argument(
        "--size", type=_size, default=(960, 540), metavar="WxH", help="frame size (960x540)"
    )
    p.add_argument(
        "--palette",
        choices=PALETTES,
        default=None,
        help="colour map of the errors and of the BFS depth (default: the GUI's, viridis "
        "for errors, plasma for the depth)",
    )
    p.add_argument(
        "--colour-by",
        choices=("newest", "depth"),
        default="newest",
        help="reconstruction: highlight the newest faces (the GUI's default) or colour by BFS "
        "depth",
    )
    p.add_argument(
        "--iterations", "-k", type=int, default=10, metavar="K", help="smoothing: K (10)"
    )
    p.add_argument(
        "--method",
        choices=METHODS,
        default="paper",
        help="reconstruction: the method whose propagation is replayed (paper)",
    )
    p.add_argument("--lam", type=float, default=PAPER_LAMBDA, help="smoothing: λ (0.6)")
    p.add_argument("--mu", type=float, default=PAPER_MU, help="smoothing: μ (-0.564)")
    p.add_argument(
        "--noise",
        default="normal:0.3",
        metavar="KIND:SIGMA",
        help="smoothing: the noise on the input, normal:S or iso:S (× the mean edge), or "
        "none (normal:0.3)",
    )
    p.add_argument("--seed", type=int, default=0, help="smoothing: the noise's seed (0)")
    # one "frame I N" line a frame on stderr, for the window's progress bar
    p.add_argument("--progress-lines", action="store_true", help=argparse.SUPPRESS)
    options.add_json_option(p)


def _noise(text: str) -> tuple[str, float] | None:
    if text.lower() == "none":
        return None
    kind, _, sigma = text.partition(":")
    try:
        value = float(sigma)
    except ValueError:
        value = -1.0
    if kind not in ("normal", "iso") or not value >= 0:
        raise ParameterError(f"--noise must be normal:S, iso:S (S >= 0) or none, got {text!r}")
    return kind, value


def run(args: argparse.Namespace) -> int:
    from ..share import animation

    if not args.fps > 0 or (args.seconds is not None and not args.seconds > 0):
        raise ParameterError("--fps and --seconds must be positive")
    suffix = Path(args.output).suffix.lower()
    if suffix not in animation.FORMATS:
        raise ParameterError(f"-o must end in .mp4 or .gif, got {args.output!r}")
    mesh = load_mesh(args.mesh)
    start = time.perf_counter()
    kwargs: dict = {"size": args.size, "fps": args.fps, "seconds": args.seconds,
                    "palette": args.palette}  # fmt: skip
    if args.kind == "reconstruction":
        kwargs["mode"] = "BFS depth" if args.colour_by == "depth" else "newest faces"
        kwargs["method"] = args.method
    if args.kind == "smoothing":
        kwargs.update(iterations=args.iterations, lam=args.lam, mu=args.mu, seed=args.seed,
                      noise=_noise(args.noise))  # fmt: skip
    try:
        anim = animation.BUILDERS[args.kind](mesh, **kwargs)
    except animation.AnimationError as exc:
        raise ParameterError(str(exc)) from None
    prepared = time.perf_counter() - start
    interactive = sys.stderr.isatty() and not args.json

    def progress(i: int, n: int) -> None:
        if args.progress_lines:
            print(f"frame {i} {n}", file=sys.stderr, flush=True)
        elif interactive:
            print(f"\rframe {i}/{n}", end="" if i < n else "\n", file=sys.stderr, flush=True)

    try:
        animation.write(anim, args.output, args.fps, progress)
    except animation.AnimationError as exc:
        raise ParameterError(str(exc)) from None
    finally:
        anim.close()
    shown = len(set(anim.frames.tolist()))
    seconds = time.perf_counter() - start
    report = {
        "kind": args.kind,
        "output": args.output,
        "frames": anim.n_frames,
        "states": shown,
        "size": list(anim.size),
        "fps": args.fps,
        "seconds_prepare": round(prepared, 3),
        "seconds_total": round(seconds, 3),
        **{k: v for k, v in anim.describe.items() if not isinstance(v, tuple)},
    }
    if args.json:
        emit_json(report)
    else:
        print(
            f"wrote {args.output}: {anim.n_frames} frames ({shown} distinct) of "
            f"{anim.size[0]}x{anim.size[1]} at {args.fps:g} fps in {seconds:.1f} s"
        )
    return 0
