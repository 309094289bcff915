"""``mesh-duality study`` on a corpus of 100+ meshes: meshes/s with 1 and 2 workers, and
the overhead per mesh against running the single commands in one process.

    python benchmarks/bench_study.py                  # CGAL's samples + assets + generated
    python benchmarks/bench_study.py --repeat 3       # more interleaved runs (medians)
    python benchmarks/bench_study.py --cgal DIR       # CGAL's .off files elsewhere
    python benchmarks/bench_study.py --sections info,dual,reconstruct   # lighter rows
    python benchmarks/bench_study.py --max-bytes 70000   # full rows on the files <= 70 kB

The corpus: the ``.off`` files of Debian's ``libcgal-demo`` (``scripts/setup.sh`` puts them
in ``.cache/cgal-data``, ignored by git; else ``apt-get download libcgal-demo`` and extract
``data.tar.gz``'s ``.off`` files there), the shipped ``assets/`` and generated meshes
written once into ``~/.cache/mesh-duality/study-generated``.

Four whole processes, each started the way a user starts it, run interleaved A B C D A B
C D …, wall time and peak RSS of that child (``os.wait4``; for a study that is the client
process: its Dask workers are its grandchildren and are not in it):

====  =====================================================================================
A     ``mesh-duality study CORPUS -o NEW --workers 1``
B     ``mesh-duality study CORPUS -o NEW --workers 2``
C     one Python process running, for every mesh, the single commands the study's row
      equals (``info``, ``dual``, ``reconstruct`` ×3, ``noise`` ×3, ``smooth`` ×2,
      ``claims``, each ``--json``; :meth:`StudyParameters.command_lines`), through
      ``cli.main`` (the peer of the issue: "the single commands in one process")
D     one Python process calling :func:`app.study.study_row` on every mesh, no Dask (the
      engine's own cost is A − D)
====  =====================================================================================

Printed: meshes/s of each (meshes over the process's wall time, so a cluster's start is
in it), B's speed-up over A (goal ≥ 1.8× on 2 cores), A over C and A over D (goal ≤ 1.2×)
in wall time and in CPU time (user + system of the process and the workers it waited
for: the figure other jobs on the machine disturb least), and the CPU's name. On a
machine shared with other jobs the 2-worker figure is bounded by the cores the others
leave free: the load average is printed with every run.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import cpu_name

ROOT = Path(__file__).resolve().parent.parent
CACHE = Path.home() / ".cache" / "mesh-duality" / "study-generated"

PEER_COMMANDS = """
import contextlib, io, sys, tempfile
from pathlib import Path
from mesh_duality.app import cli
from mesh_duality.app.study import StudyParameters, expand_paths
sections = tuple(sys.argv[1].split(","))
parameters = StudyParameters(sections=sections)
out = str(Path(tempfile.mkdtemp()) / "out.ply")
for path in expand_paths(sys.argv[2:]):
    for section, argvs in parameters.command_lines(path).items():
        if section not in sections:
            continue
        for argv in argvs:
            argv = [out if a == "OUT" else a for a in argv]
            sink = io.StringIO()
            with contextlib.redirect_stdout(sink), contextlib.redirect_stderr(sink):
                cli.main(argv)
"""

PEER_ROWS = """
import sys
from mesh_duality.app.study import StudyParameters, expand_paths, study_row
parameters = StudyParameters(sections=tuple(sys.argv[1].split(",")))
for path in expand_paths(sys.argv[2:]):
    study_row(path, parameters)
"""


def generated(folder: Path) -> Path:
    """Generated meshes, written once as files: spheres, tori, grids, with and without
    edge flips (odd valences), jittered (the dual's planarity no longer exact)."""
    from mesh_duality.core import generators
    from mesh_duality.core.io import write_mesh

    folder.mkdir(parents=True, exist_ok=True)
    meshes = {
        "icosahedron.off": generators.icosahedron(),
        "octahedron.off": generators.octahedron(),
        **{f"icosphere{k}.off": generators.icosphere(k) for k in (1, 2, 3)},
        **{f"octasphere{k}.off": generators.subdivided_octahedron(k) for k in (1, 2, 3)},
        **{
            f"torus{n}x{m}.off": generators.uv_torus(n, m) for n, m in ((12, 6), (24, 12), (48, 24))
        },
        **{f"grid{n}.off": generators.grid(n, n) for n in (5, 10, 20)},
        **{
            f"flipped-icosphere3-s{s}.off": generators.random_edge_flips(
                generators.icosphere(3), 0.05, seed=s
            )
            for s in range(3)
        },
        **{
            f"jittered-torus-s{s}.off": generators.jitter(generators.uv_torus(24, 12), 0.01, seed=s)
            for s in range(2)
        },
    }
    for name, mesh in meshes.items():
        if not (folder / name).exists():
            write_mesh(folder / name, mesh)
    return folder


def run_process(argv: list[str], env: dict[str, str]) -> tuple[float, float, float]:
    """Wall seconds, CPU seconds (user + system, with the descendants it waited for: a
    study's Dask workers) and peak RSS (MiB) of one child process; raises if it fails."""
    start = time.perf_counter()
    child = subprocess.Popen(
        argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, close_fds=False, env=env
    )
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - start
    code = os.waitstatus_to_exitcode(status)
    stderr = child.stderr.read().decode() if child.stderr else ""
    if code != 0:
        raise RuntimeError(f"{' '.join(argv[:4])}… failed ({code}): {stderr[-600:]}")
    return seconds, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cgal", type=Path, default=ROOT / ".cache" / "cgal-data")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--only", nargs="*", default=["A", "B", "C", "D"])
    ap.add_argument(
        "--sections",
        default="info,dual,reconstruct,noise,smooth,claims",
        help="the rows' sections (study --sections), the same for every process",
    )
    ap.add_argument(
        "--max-bytes",
        type=int,
        default=None,
        help="only the corpus's files of at most this many bytes (full rows on CGAL's "
        "largest samples take minutes each; 70000 keeps 107 of the 166 meshes, CGAL's up "
        "to ~2,400 faces)",
    )
    args = ap.parse_args()

    from mesh_duality.app.study import expand_paths

    corpus = [str(ROOT / "assets"), str(generated(CACHE))]
    if args.cgal.is_dir():
        corpus.insert(0, str(args.cgal))
    else:
        print(f"no CGAL meshes in {args.cgal}: run scripts/setup.sh as root", file=sys.stderr)
    if args.max_bytes is not None:
        corpus = [f for f in expand_paths(corpus) if os.path.getsize(f) <= args.max_bytes]
    n = len(expand_paths(corpus))
    print(f"CPU: {cpu_name()}  ({os.cpu_count()} cores)")
    shown = corpus if args.max_bytes is None else [f"files <= {args.max_bytes} bytes"]
    print(f"corpus: {n} meshes ({', '.join(shown)})")
    print(f"load average before: {os.getloadavg()}")
    # (this interpreter's module, not the console script beside it: a script's shebang may
    # name another environment's interpreter, and with it another checkout's code)
    exe = [sys.executable, "-m", "mesh_duality.app.cli"]
    env = dict(os.environ)
    runs: dict[str, list[tuple[float, float, float]]] = {k: [] for k in args.only}
    study = [*exe, "study", *corpus, "--sections", args.sections]
    print(f"sections: {args.sections}")
    with tempfile.TemporaryDirectory() as tmp:
        argvs = {
            "A": lambda i: [*study, "-o", f"{tmp}/a{i}", "--workers", "1"],
            "B": lambda i: [*study, "-o", f"{tmp}/b{i}", "--workers", "2"],
            "C": lambda i: [sys.executable, "-c", PEER_COMMANDS, args.sections, *corpus],
            "D": lambda i: [sys.executable, "-c", PEER_ROWS, args.sections, *corpus],
        }
        for i in range(args.repeat):
            for key in args.only:
                seconds, cpu, mib = run_process(argvs[key](i), env)
                runs[key].append((seconds, cpu, mib))
                print(
                    f"  run {i + 1} {key}: {seconds:7.1f} s  {n / seconds:5.2f} meshes/s  "
                    f"CPU {cpu:7.1f} s  {mib:6.0f} MiB  load {os.getloadavg()[0]:.1f}",
                    flush=True,
                )
    print(f"load average after: {os.getloadavg()}")
    wall = {k: statistics.median(w for w, _, _ in v) for k, v in runs.items()}
    cpu = {k: statistics.median(c for _, c, _ in v) for k, v in runs.items()}
    label = {
        "A": "study, 1 worker",
        "B": "study, 2 workers",
        "C": "single commands, one process",
        "D": "study_row loop, no Dask",
    }
    print(f"\nmedians of {args.repeat} interleaved runs, {n} meshes:")
    for k, w in wall.items():
        print(
            f"  {k} {label[k]:<30} {w:7.1f} s  {n / w:5.2f} meshes/s  "
            f"{w / n * 1000:6.0f} ms/mesh  CPU {cpu[k]:7.1f} s"
        )
    if "A" in wall and "B" in wall:
        print(f"  speed-up 2 workers / 1 worker: {wall['A'] / wall['B']:.2f}x (goal >= 1.8x)")
    for peer, what in (("C", "single commands (goal <= 1.2x)"), ("D", "study_row loop")):
        if "A" in wall and peer in wall:
            print(
                f"  study 1 worker / {what}: wall {wall['A'] / wall[peer]:.2f}x, "
                f"CPU {cpu['A'] / cpu[peer]:.2f}x"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
