"""``mesh-duality study PATH… -o STUDY``: the single commands on every mesh of a corpus, on Dask.

    mesh-duality study assets/ .cache/cgal-data -o cgal-study
    mesh-duality study 'corpus/**/*.stl' -o big --scheduler tcp://10.0.0.5:8786 --csv
    mesh-duality study corpus/ -o quick --sections info,dual,reconstruct
    mesh-duality study --report cgal-study

One row per mesh with what info, dual, reconstruct (paper, stable, least-squares), noise
(--target all --sigma S, per method), smooth (dual and Taubin on a noisy copy) and claims
print for it (app.study.study_row; the same functions the commands call). STUDY is a
folder: rows.jsonl (the journal, one row per line as it finishes), rows.parquet (and
rows.csv with --csv), report.md and plots/ (PNG and SVG). Run the same command again after
Ctrl-C, a crash or a killed worker: rows already in the journal are not computed again
(key: path, content hash, parameters). A file that cannot be read, a mesh past the time
limit and a worker that died on it (crash or memory limit; retried first) are rows too.
The progress line (meshes done/total, rate, ETA, failures) goes to stderr.
"""

from __future__ import annotations

import argparse
import math
import signal
import sys

from ...core.errors import ParameterError
from . import options
from .output import emit_json

NAME = "study"
HELP = "run the commands on every mesh of a corpus (Dask): a Parquet table and a report"


def add_parser(sub: argparse._SubParsersAction) -> None:
    from ..study.runner import DEFAULT_MEMORY_LIMIT, DEFAULT_RETRIES, DEFAULT_TIMEOUT

    p = options.command_parser(sub, NAME, run, HELP, __doc__, keep_line_breaks=True)
    p.add_argument(
        "paths", nargs="*", metavar="PATH", help="mesh files, folders (recursive) or globs"
    )
    p.add_argument("-o", "--output", metavar="STUDY", help="the study's folder")
    p.add_argument(
        "--report",
        metavar="STUDY",
        help="remake STUDY's report from its table, computing nothing",
    )
    p.add_argument("--csv", action="store_true", help="also write STUDY/rows.csv")
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="an existing Dask scheduler (default: a LocalCluster on this machine)",
    )
    p.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="worker processes of the LocalCluster (default: one per core)",
    )
    p.add_argument(
        "--memory-limit",
        default=DEFAULT_MEMORY_LIMIT,
        metavar="SIZE",
        help=f"memory per LocalCluster worker, e.g. 4GiB (default: {DEFAULT_MEMORY_LIMIT})",
    )
    p.add_argument(
        "--timeout",
        type=float,
        default=DEFAULT_TIMEOUT,
        metavar="S",
        help=f"seconds per mesh before it is recorded as timed out (default: {DEFAULT_TIMEOUT:g})",
    )
    p.add_argument(
        "--retries",
        type=int,
        default=DEFAULT_RETRIES,
        metavar="N",
        help="times a mesh whose worker died is tried again before it is recorded as failed "
        f"(default: {DEFAULT_RETRIES})",
    )
    p.add_argument(
        "--sigma",
        type=float,
        default=None,
        metavar="S",
        help="σ of the noise experiment (noise --target all; default: the paper's 5e-6)",
    )
    p.add_argument(
        "--sections",
        metavar="NAMES",
        help="comma-separated sections of each row (default: all, "
        "info,dual,reconstruct,noise,smooth,claims); fewer is faster",
    )
    options.add_json_option(p, "print the summary (counts) as JSON")


def run(args: argparse.Namespace) -> int:
    from ..study import StudyParameters, expand_paths, run_study, write_report
    from ..study.report import claim_counts, failure_reasons
    from ..study.table import read_table, write_table

    if args.report:
        if args.paths or args.output:
            raise ParameterError("--report STUDY remakes a report: give no PATH and no -o")
        rows = read_table(args.report)
        if args.csv:
            write_table(args.report, rows, csv=True)
        path = write_report(args.report, rows)
        return _summary(args, rows, path, claim_counts, failure_reasons)
    if not args.output:
        raise ParameterError("-o STUDY is required (the folder of the study's table and report)")
    if not args.paths:
        raise ParameterError("no PATH: give mesh files, folders or globs")
    if args.timeout is not None and not args.timeout > 0:
        raise ParameterError(f"--timeout must be > 0, got {args.timeout:g}")
    if args.retries < 0:
        raise ParameterError(f"--retries must be >= 0, got {args.retries}")
    parameters = _parameters(args, StudyParameters)
    paths = expand_paths(args.paths)
    if not paths:
        raise ParameterError("no mesh files under the PATHs given")
    tty = sys.stderr.isatty()
    last = [0.0]

    def progress(p) -> None:
        import time

        now = time.monotonic()
        if tty:
            print(f"\r{p.line()}   ", end="", file=sys.stderr, flush=True)
        elif now - last[0] > 5 or p.done == p.total:  # a log: a line every 5 s at most
            print(p.line(), file=sys.stderr, flush=True)
            last[0] = now

    print(f"study: {len(paths)} meshes -> {args.output}", file=sys.stderr)
    # Ctrl-C as KeyboardInterrupt (not the commands' immediate exit): the study stops its
    # cluster and writes its table of the rows so far; the journal has them all anyway
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        rows = run_study(
            paths,
            args.output,
            parameters,
            scheduler=args.scheduler,
            n_workers=args.workers,
            memory_limit=args.memory_limit,
            timeout=args.timeout,
            retries=args.retries,
            progress=progress,
        )
    finally:
        signal.signal(signal.SIGINT, previous)
        if tty:
            print(file=sys.stderr)
    if args.csv:
        write_table(args.output, rows, csv=True)
    path = write_report(args.output, rows)
    return _summary(args, rows, path, claim_counts, failure_reasons)


def _parameters(args: argparse.Namespace, StudyParameters):
    """The rows' parameters from --sigma and --sections (each checked)."""
    given = {}
    if args.sigma is not None:
        if not (math.isfinite(args.sigma) and args.sigma > 0):
            raise ParameterError(f"--sigma must be a finite number > 0, got {args.sigma:g}")
        given["noise_sigma"] = args.sigma
    if args.sections is not None:
        known = StudyParameters().sections
        names = tuple(n.strip() for n in args.sections.split(",") if n.strip())
        unknown = [n for n in names if n not in known]
        if unknown or not names:
            raise ParameterError(
                f"--sections: unknown {', '.join(unknown) or '(none given)'}; "
                f"choose from {','.join(known)}"
            )
        given["sections"] = tuple(n for n in known if n in names)
    return StudyParameters(**given)


def _summary(args, rows, report_path, claim_counts, failure_reasons) -> int:
    failed = sum(r.get("status") == "failed" for r in rows)
    counts = {cid: dict(c) for cid, c in claim_counts(rows).items()}
    if args.json:
        emit_json(
            {
                "meshes": len(rows),
                "failed": failed,
                "report": str(report_path),
                "claims": counts,
                "failure_reasons": dict(failure_reasons(rows).most_common(15)),
            }
        )
        return 0
    print(f"{len(rows)} meshes, {failed} could not be measured")
    for cid, c in counts.items():
        print(
            f"  {cid:<28} {c.get('holds', 0):>5} hold  {c.get('fails', 0):>5} fail  "
            f"{c.get('not_applicable', 0):>5} n/a"
        )
    print(f"report          {report_path}")
    return 0
