"""mesh-duality study (app.study): rows equal to the single commands' --json, on a Dask
LocalCluster of 2 workers; a hostile file's row; a worker killed mid-mesh; a timeout; an
interrupted run resumed with nothing computed twice; the report remade from the table."""

from __future__ import annotations

import json
import os
import sys
import threading
from pathlib import Path

import cloudpickle
import numpy as np
import pytest

from mesh_duality.app import cli
from mesh_duality.app.study import (
    StudyParameters,
    expand_paths,
    read_table,
    run_study,
    study_row,
    write_report,
)
from mesh_duality.app.study.runner import (
    JOURNAL,
    TABLE,
    largest_first,
    read_journal,
    source_bytes,
)
from mesh_duality.core import generators
from mesh_duality.core.io import write_mesh

cloudpickle.register_pickle_by_value(sys.modules[__name__])  # (workers cannot import tests)

ROOT = Path(__file__).resolve().parent.parent
TIMING = {"seconds", "seconds_operators", "seconds_smoothing", "output"}
INFO_ONLY = StudyParameters(sections=("info",))


@pytest.fixture(scope="module")
def corpus(tmp_path_factory) -> list[str]:
    """~10 small meshes: generated ones written as files, shipped ones, and hostile files."""
    d = tmp_path_factory.mktemp("corpus")
    meshes = {
        "icosahedron.off": generators.icosahedron(),
        "octahedron.ply": generators.octahedron(),
        "torus.off": generators.mesh_from_spec("torus:8x6"),
        "grid.obj": generators.mesh_from_spec("grid:4x4"),
        "flipped.off": generators.random_edge_flips(generators.icosphere(2), 0.08, seed=3),
        "sub/icosphere1.stl": generators.icosphere(1),
    }
    for name, mesh in meshes.items():
        (d / name).parent.mkdir(exist_ok=True)
        write_mesh(d / name, mesh)
    (d / "garbage.off").write_bytes(b"OFF\n3 1 0\n0 0 0\n1 nan 0\n\x00\xff\x13")
    (d / "huge-count.off").write_text("OFF\n999999999999 999999999999 0\n0 0 0\n")
    (d / "empty.ply").write_bytes(b"")
    return [
        *expand_paths([d]),
        str(ROOT / "assets" / "double-torus-example.off"),
        str(ROOT / "assets" / "cross_quad.off"),
    ]


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    cluster = LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        memory_limit="1GiB",
        dashboard_address=":0",
        silence_logs=50,
    )
    with Client(cluster) as c:
        yield c
    cluster.close()


GOOD = (
    "icosahedron.off",
    "octahedron.ply",
    "torus.off",
    "grid.obj",
    "flipped.off",
    "icosphere1.stl",
)
"""The corpus's meshes that are measured (the others are refused when read)."""


def named(corpus: list[str], *names: str) -> list[str]:
    return [p for name in names for p in corpus if Path(p).name == name]


def _without_timing(value):
    if isinstance(value, dict):
        return {k: _without_timing(v) for k, v in value.items() if k not in TIMING}
    if isinstance(value, list):
        return [_without_timing(v) for v in value]
    return value


def _command_json(argv: list[str], capsys, tmp_path: Path) -> dict:
    argv = [str(tmp_path / "out.ply") if a == "OUT" else a for a in argv]
    capsys.readouterr()
    code = cli.main(argv)
    out, err = capsys.readouterr()
    if code != 0:  # the section holds the same error the command printed
        return {"exit": code, "error": err.strip().splitlines()[-1]}
    data = json.loads(out)
    assert data.pop("schema_version") == 1
    return data


def _section_as_command(entry: dict) -> dict:
    if "error_class" in entry:
        return {"exit": 3, "error": "error: " + cli.one_line(entry["error_message"])}
    return entry


@pytest.mark.parametrize("mesh", ["torus.off", "flipped.off", "grid.obj"], ids=lambda m: m)
def test_rows_equal_the_commands_json(mesh, corpus, capsys, tmp_path):
    path = next(p for p in corpus if p.endswith(mesh))
    parameters = StudyParameters()
    row = study_row(path, parameters)
    assert row["status"] == "ok", row
    lines = parameters.command_lines(path)
    for section, argvs in lines.items():
        got = row["sections"][section]
        if section in ("reconstruct", "noise", "smooth"):
            methods = list(got)
            assert len(methods) == len(argvs)
            pairs = [(got[m], argv) for m, argv in zip(methods, argvs, strict=True)]
        else:
            pairs = [(got, argvs[0])]
        for entry, argv in pairs:
            expected = _without_timing(_command_json(argv, capsys, tmp_path))
            assert _without_timing(_section_as_command(entry)) == expected, argv


def test_study_on_a_local_cluster_of_two_workers(corpus, client, tmp_path):
    seen = []
    parameters = StudyParameters(sections=("info", "dual", "reconstruct"))
    rows = run_study(corpus, tmp_path / "s", parameters, client=client, progress=seen.append)
    assert [r["path"] for r in rows] == [str(Path(p).resolve()) for p in corpus]
    by_name = {Path(r["path"]).name: r for r in rows}
    assert {n for n, r in by_name.items() if r["status"] == "failed"} == {
        "garbage.off",
        "huge-count.off",
        "empty.ply",
        "cross_quad.off",
        "double-torus-example.off",
    }
    assert by_name["cross_quad.off"]["error_class"] == "NonTriangleFaceError"
    assert "repair" in by_name["cross_quad.off"]["error_message"]
    assert len({r["worker_pid"] for r in rows}) == 2  # both workers took meshes
    # the rows computed on the cluster are the rows of the per-mesh function
    local = study_row(by_name["torus.off"]["path"], parameters)
    assert _without_timing(local["sections"]) == _without_timing(by_name["torus.off"]["sections"])
    assert seen[-1].done == seen[-1].total == len(corpus) and seen[-1].rate > 0
    assert (tmp_path / "s" / TABLE).exists()
    assert [r["key"] for r in read_table(tmp_path / "s")] == [r["key"] for r in rows]


@pytest.mark.parametrize(
    ("content", "error_class"),
    [
        (b"OFF\n3 1 0\n0 0 0\n1 nan 0\n\x00\xff\x13", "MeshFileError"),
        (b"OFF\n999999999999 999999999999 0\n0 0 0\n", "MeshFileError"),
        (b"", "MeshFileError"),
        (b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "IndexOutOfRangeError"),
    ],
    ids=["binary-garbage", "huge-counts", "empty", "index-out-of-range"],
)
def test_a_hostile_file_gives_a_row_with_its_error(tmp_path, content, error_class):
    path = tmp_path / "hostile.off"
    path.write_bytes(content)
    row = study_row(path)
    assert row["status"] == "failed"
    assert row["error_class"] == error_class and row["error_message"]
    assert row["sections"] == {}


def test_a_mesh_given_as_arrays(client):
    mesh = generators.icosphere(1)
    rows = run_study([(mesh.points, mesh.faces), mesh], client=client, parameters=INFO_ONLY)
    assert [r["path"] for r in rows] == ["mesh[0]", "mesh[1]"]
    assert rows[0]["sections"] == rows[1]["sections"]
    assert rows[0]["content_hash"] == rows[1]["content_hash"]
    assert rows[0]["sections"]["info"]["n_faces"] == 80


def counting(log: Path, die_on: str = "", sleep_on: str = "", pause: float = 0.0):
    """A row function that notes each call in ``log`` (one line: the mesh), then dies with
    its worker on ``die_on``, sleeps on ``sleep_on``, else computes the row (after
    ``pause`` seconds: tasks that overlap, so that a worker has work to lose)."""

    def row_function(source, parameters, name=None):
        with open(log, "a", encoding="utf-8") as f:
            f.write(f"{name}\n")
        if die_on and die_on in name:
            os._exit(1)
        if sleep_on and sleep_on in name:
            threading.Event().wait()  # a mesh that never finishes
        threading.Event().wait(pause)
        return study_row(source, parameters, name=name)

    return row_function


def _calls(log: Path) -> list[str]:
    return log.read_text("utf-8").split() if log.exists() else []


def test_a_worker_killed_mid_mesh_is_retried_then_recorded(corpus, client, tmp_path):
    log = tmp_path / "calls"
    good = named(corpus, *GOOD)
    crash = tmp_path / "crash.off"
    write_mesh(crash, generators.icosphere(1))
    sources = [*good[:2], str(crash), *good[2:]]
    # (the runner submits the largest first: this one has meshes before and after it)
    order = [item[2] for item in largest_first([(s, s, s) for s in sources])]
    assert 0 < order.index(str(crash)) < len(sources) - 1
    rows = run_study(
        sources,
        tmp_path / "s",
        INFO_ONLY,
        client=client,
        retries=1,
        row_function=counting(log, die_on="crash", pause=0.3),
    )
    crashed = rows[2]
    assert crashed["status"] == "failed" and crashed["error_class"] == "KilledWorker"
    assert "died while computing this mesh" in crashed["error_message"]
    assert _calls(log).count(str(crash.resolve())) == 2  # tried, retried once, recorded
    # only that mesh: the others, queued or finished on the dying worker, are computed
    assert [r["status"] for r in rows[:2] + rows[3:]] == ["ok"] * len(good), [
        (r["path"], r.get("error_class")) for r in rows
    ]
    assert [r["sections"]["info"]["n_faces"] for r in rows[:2]] == [20, 8]
    # the crash is journaled: a rerun does not try it again
    again = tmp_path / "calls-again"
    run_study(sources, tmp_path / "s", INFO_ONLY, client=client, row_function=counting(again))
    assert _calls(again) == []


def crowded(source, parameters, name=None):
    """A row function that reports how many tasks its worker holds (running or waiting to
    run) while it runs, after a pause that lets the scheduler hand out what it would."""
    from distributed import get_worker

    threading.Event().wait(0.3)
    state = get_worker().state
    held = [k for k, ts in state.tasks.items() if ts.state in ("ready", "executing")]
    return {"status": "ok", "held": len(held), "sections": {}}


def test_a_worker_is_given_one_mesh_at_a_time(client):
    # a second task waiting on a worker dies with the mesh that kills it, charged as if it
    # had killed it: the scheduler must keep it in its queue (the runner's tasks are
    # queued "root-ish" tasks, and the saturation is 1)
    rows = run_study(
        [f"icosphere:1-{i}" for i in range(8)], None, client=client, row_function=crowded
    )
    assert [r["held"] for r in rows] == [1] * 8


def hungry(source, parameters, name=None):
    """A row function that takes 1.5 GiB (the fixture's workers have 1 GiB) and holds it."""
    if "hungry" in name:
        block = np.ones(3 << 27)  # 1.5 GiB, touched
        threading.Event().wait()
        return {"block": block}
    return study_row(source, parameters, name=name)


def test_a_mesh_past_the_memory_limit_is_recorded_and_the_study_goes_on(corpus, client):
    sources = ["icosphere:1-hungry", *named(corpus, *GOOD[:2])]
    rows = run_study(
        sources, None, INFO_ONLY, client=client, retries=0, timeout=120, row_function=hungry
    )
    assert rows[0]["status"] == "failed" and rows[0]["error_class"] == "KilledWorker"
    assert "memory limit" in rows[0]["error_message"]
    assert [r["status"] for r in rows[1:]] == ["ok", "ok"]


def test_a_mesh_past_the_time_limit_is_recorded_and_the_study_goes_on(corpus, client, tmp_path):
    log = tmp_path / "calls"
    sources = ["icosphere:1-slow", *named(corpus, *GOOD[:3])]
    rows = run_study(
        sources,
        None,
        INFO_ONLY,
        client=client,
        timeout=4,
        row_function=counting(log, sleep_on="slow"),
    )
    assert rows[0]["error_class"] == "TimeoutError"
    assert [r["status"] for r in rows[1:]] == ["ok"] * 3


def test_an_interrupted_study_resumes_computing_nothing_twice(corpus, client, tmp_path):
    sources = named(corpus, *GOOD, "garbage.off", "empty.ply")
    assert len(sources) == 8
    study = tmp_path / "s"

    def interrupt_after_three(progress):
        if progress.computed == 3:
            raise KeyboardInterrupt

    # each run notes its calls in its own log: a task still in flight when the first run
    # was interrupted (cancelled, but a running thread cannot be stopped) notes it there
    with pytest.raises(KeyboardInterrupt):
        run_study(
            sources,
            study,
            INFO_ONLY,
            client=client,
            row_function=counting(tmp_path / "calls1"),
            progress=interrupt_after_three,
        )
    journaled = {r["path"] for r in read_journal(study / JOURNAL).values()}
    assert len(journaled) == 3
    assert [r["path"] for r in read_table(study)] == [  # the table is written after Ctrl-C too
        str(Path(p).resolve()) for p in sources if str(Path(p).resolve()) in journaled
    ]
    rows = run_study(
        sources, study, INFO_ONLY, client=client, row_function=counting(tmp_path / "calls2")
    )
    assert [r["status"] for r in rows] == ["ok"] * 6 + ["failed"] * 2
    assert sorted(_calls(tmp_path / "calls2")) == sorted(
        str(Path(p).resolve()) for p in sources if str(Path(p).resolve()) not in journaled
    )
    # the same parameters again compute nothing; other parameters recompute
    run_study(sources, study, INFO_ONLY, client=client, row_function=counting(tmp_path / "calls3"))
    assert _calls(tmp_path / "calls3") == []
    other = StudyParameters(sections=("info", "dual"))
    rows = run_study(
        sources[:2], study, other, client=client, row_function=counting(tmp_path / "calls4")
    )
    assert len(_calls(tmp_path / "calls4")) == 2 and "dual" in rows[0]["sections"]
    # a file whose content changed is computed again, alone
    changed = next(p for p in sources if p.endswith("torus.off"))
    text = Path(changed).read_text("utf-8")
    try:
        Path(changed).write_text(text.replace("OFF", "OFF\n# changed", 1))
        run_study(
            sources, study, INFO_ONLY, client=client, row_function=counting(tmp_path / "calls5")
        )
    finally:
        Path(changed).write_text(text)
    assert _calls(tmp_path / "calls5") == [str(Path(changed).resolve())]
    # the table holds this run's rows only, one per source (not the journal's older ones)
    assert len(read_table(study)) == len(sources)


def test_the_report_is_remade_from_the_table(corpus, client, tmp_path, capsys, monkeypatch):
    study = tmp_path / "s"
    sources = named(corpus, "icosahedron.off", "garbage.off", "flipped.off")
    parameters = StudyParameters(sections=("info", "dual", "reconstruct", "noise", "claims"))
    rows = run_study(sources, study, parameters, client=client)
    write_report(study, rows)
    first = (study / "report.md").read_text("utf-8")
    journal = (study / JOURNAL).read_bytes()
    for f in [study / "report.md", *(study / "plots").iterdir()]:
        f.unlink()

    def no_computing(*args, **kwargs):
        raise AssertionError("--report computed something")

    from mesh_duality.app import study as package
    from mesh_duality.app.study import row, runner

    for module in (package, runner, row):
        for name in ("run_study", "make_client", "study_row"):
            if hasattr(module, name):
                monkeypatch.setattr(module, name, no_computing)
    assert cli.main(["study", "--report", str(study), "--csv", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["meshes"] == 3 and summary["failed"] == 1
    assert (study / JOURNAL).read_bytes() == journal
    assert (study / "report.md").read_text("utf-8") == first
    for plot in ("claims", "kernel_dim", "amplification", "failures"):
        assert (study / "plots" / f"{plot}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert "<svg" in (study / "plots" / f"{plot}.svg").read_text("utf-8")[:2000]
    # Theorem 1 holds on every mesh; neither mesh is 3-colourable (odd valences): kernel 0
    assert "| `theorem1` | 2 | 0 | 0 |" in first
    assert "| 0 | 2 |" in first.split("## Kernel dimension")[1].split("##")[0]
    assert "| 1 | mesh: MeshFileError:" in first
    header = (study / "rows.csv").read_text("utf-8").splitlines()[0]
    assert "info.genus" in header and "claims.theorem2_condition.verdict" in header


def test_study_command_end_to_end(tmp_path, capsys):
    mesh = tmp_path / "m.off"
    write_mesh(mesh, generators.icosahedron())
    code = cli.main(
        [
            *("study", str(mesh), "icosphere:1", "-o", str(tmp_path / "s"), "--workers", "1"),
            *("--sections", "info,reconstruct", "--json"),
        ]
    )
    out = capsys.readouterr()
    assert code == 0, out.err
    assert json.loads(out.out)["meshes"] == 2
    assert "2/2 meshes" in out.err
    rows = read_table(tmp_path / "s")
    assert rows[0]["sections"]["info"]["n_faces"] == 20
    assert set(rows[1]["sections"]) == {"info", "reconstruct"}
    # icosphere:1 is not 3-colourable (12 vertices of valence 5): N_FV's kernel is 0
    assert rows[1]["sections"]["reconstruct"]["least-squares"]["kernel_dim"] == 0


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--sections", "info,bogus"], "--sections: unknown bogus"),
        (["--sigma", "-1"], "--sigma must be a finite number > 0"),
        (["--timeout", "0"], "--timeout must be > 0"),
    ],
)
def test_bad_study_options_are_one_line_errors(argv, message, tmp_path, capsys):
    code = cli.main(["study", "icosphere:1", "-o", str(tmp_path / "s"), *argv])
    err = capsys.readouterr().err
    assert code != 0 and message in err and "Traceback" not in err
    assert not (tmp_path / "s").exists()  # refused before anything is computed


@pytest.mark.parametrize(
    "table", [None, b"PAR1 not parquet", b""], ids=["none", "garbage", "empty"]
)
def test_a_report_of_a_folder_without_a_table_is_a_one_line_error(table, tmp_path, capsys):
    if table is not None:
        (tmp_path / TABLE).write_bytes(table)
    code = cli.main(["study", "--report", str(tmp_path)])
    err = capsys.readouterr().err
    assert code != 0 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert "study table" in err and "internal error" not in err
    assert not (tmp_path / "report.md").exists()


def test_the_summary_table_counts_verdicts_per_claim():
    from mesh_duality.app.study.report import summary_table

    def claims(a: str, b: str, c: str) -> dict:
        return {
            "sections": {"claims": {"a": {"verdict": a}, "b": {"verdict": b}, "c": {"verdict": c}}}
        }

    rows = [
        claims("holds", "fails", "not_applicable"),
        claims("holds", "holds", "fails"),
        {"status": "failed", "sections": {}},  # not measured: counted nowhere
    ]
    assert summary_table(rows, per_line=2).splitlines()[2:] == [
        "| `a` | 2 | 0 | 0 | `b` | 1 | 1 | 0 |",
        "| `c` | 0 | 1 | 1 | | | | |",
    ]


def test_failure_reasons_count_alike_failures_together():
    from mesh_duality.app.study.report import failure_reasons

    def failed(message: str) -> dict:
        return {"status": "failed", "error_class": "MeshFileError", "error_message": message}

    rows = [
        failed("/a/x.off: line 12: 3 values, expected 4"),
        failed("/b/y.off: line 7: 2 values, expected 4"),
        {
            "status": "ok",
            "sections": {
                "reconstruct": {
                    "paper": {"reconstructed": False, "reason": "eq. (4) has no seed; 3-coloured"}
                }
            },
        },
    ]
    assert failure_reasons(rows) == {
        "mesh: MeshFileError: FILE: line N: N values, expected N": 2,
        "reconstruct[paper]: not reconstructed: eq. (4) has no seed; 3-coloured": 1,
    }


def test_a_cluster_without_workers_stops_the_study_with_its_rows_journaled(
    client, tmp_path, monkeypatch
):
    from distributed import Client, LocalCluster

    from mesh_duality.app.study import runner

    monkeypatch.setattr(runner, "NO_WORKERS_LIMIT", 1.0)
    run_study(["icosphere:1"], tmp_path / "s", INFO_ONLY, client=client)
    empty = LocalCluster(n_workers=0, dashboard_address=":0", silence_logs=50)
    with Client(empty) as c:  # a scheduler whose workers are all gone
        with pytest.raises(RuntimeError, match="no worker"):
            run_study(["icosphere:1", "icosphere:2"], tmp_path / "s", INFO_ONLY, client=c)
    empty.close()
    assert [r["path"] for r in read_journal(tmp_path / "s" / JOURNAL).values()] == ["icosphere:1"]
    assert [r["path"] for r in read_table(tmp_path / "s")] == ["icosphere:1"]


def test_the_progress_line_gives_done_total_rate_and_eta():
    from mesh_duality.app.study import Progress

    # 10 computed in 5 s: 2/s; 90 to go: 45 s
    assert Progress(10, 100, 10, 1, 5.0).line() == "10/100 meshes  2.00/s  ETA 0:45  (1 failed)"
    # 2 computed in 630 s (134 resumed): 0.19/min; 3 to go at 2/630 per s: 945 s
    assert Progress(136, 139, 2, 27, 630.0).line() == (
        "136/139 meshes  0.19/min  ETA 15:45  (27 failed)"
    )
    assert Progress(0, 5, 0, 0, 1.0).eta is None


def test_meshes_are_submitted_largest_first(tmp_path):
    small, large = tmp_path / "small.off", tmp_path / "large.off"
    small.write_bytes(b"x" * 10)
    large.write_bytes(b"x" * 1000)
    mesh = generators.icosphere(1)  # 42 points, 80 faces
    assert source_bytes((mesh.points, mesh.faces)) == 42 * 3 * 8 + 80 * 3 * mesh.faces.itemsize
    items = [
        ("a", "a", str(small)),
        ("b", "b", "icosphere:3"),  # a spec: its cost is unknown, it goes last
        ("c", "c", str(large)),
        ("d", "d", mesh),
        ("e", "e", str(tmp_path / "missing.off")),
    ]
    assert [key for key, _, _ in largest_first(items)] == ["d", "c", "a", "b", "e"]


def test_a_local_cluster_has_single_threaded_workers():
    from mesh_duality.app.study.runner import make_client

    names = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")
    before = {n: os.environ.get(n) for n in names}
    client, cluster = make_client(n_workers=1)
    try:
        (seen,) = client.run(lambda: {n: os.environ.get(n) for n in names}).values()
        assert seen == dict.fromkeys(names, "1")
        assert list(client.nthreads().values()) == [1]
    finally:
        client.close()
        cluster.close()
    assert {n: os.environ.get(n) for n in names} == before  # the caller's process untouched
