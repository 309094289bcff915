"""The study runner: one :func:`~app.study.row.study_row` per mesh, on Dask.

The engine is ``dask.distributed``: a :class:`~distributed.LocalCluster` of one
single-threaded worker process per core by default, or an existing cluster's scheduler
(``scheduler="tcp://host:8786"``), unchanged. Nothing here schedules work itself; it
submits the largest meshes first, keeps two tasks per cluster thread in flight (one
running, one queued on the scheduler), starts a task's clock when it may be running, and
writes every row as it arrives. A LocalCluster's workers run BLAS, OpenMP and numba on one
thread each (:data:`WORKER_ENV`).

Nothing is lost:

- a bad or hostile file gives a row with its error class and message (:func:`study_row`
  never raises for a mesh);
- each worker has a memory limit (its nanny restarts it past the limit) and each task a
  time limit (past it the task is cancelled, its worker restarted and the row recorded as
  a ``TimeoutError``);
- a worker that dies mid-mesh (a crash, the memory limit) is retried ``retries`` times by
  the scheduler (``distributed.scheduler.allowed-failures``), then the row is recorded as
  a ``KilledWorker``. Only that mesh: each single-threaded worker is given one task at a
  time (the tasks are queued on the scheduler, see :func:`_submit`), so a death is
  charged to the mesh that was running; a row that had finished on the dead worker but
  was not fetched yet is computed again by Dask and waited for; a task taken down by a
  restart the runner itself asked for (a time limit) is submitted again, uncharged;
- rows go to an append-only journal (``rows.jsonl``, one line each, flushed and synced),
  so a rerun after Ctrl-C, a crash or a killed run computes nothing twice: a row's key is
  the path, the content hash and the parameters' hash.

The Parquet table (``rows.parquet``) is written at the end, also after Ctrl-C: the rows of
this run's sources (resumed or computed), in their order.
"""

from __future__ import annotations

import glob
import json
import os
import time
import uuid
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..json_values import plain
from .row import MeshSource, StudyParameters, content_hash, source_name, study_row

JOURNAL = "rows.jsonl"
TABLE = "rows.parquet"
CSV = "rows.csv"

MESH_SUFFIXES = (".off", ".obj", ".ply", ".stl", ".vtk", ".vtp", ".npz")
"""What a folder given to a study contributes (recursively): files with these suffixes."""

DEFAULT_TIMEOUT = 600.0
DEFAULT_MEMORY_LIMIT = "2GiB"
DEFAULT_RETRIES = 1


@dataclass(frozen=True)
class Progress:
    """What the progress callback gets after each row: ``done`` of ``total`` (rows resumed
    from the journal included), ``computed`` in this run, its rate (rows/s) and ETA (s)."""

    done: int
    total: int
    computed: int
    failed: int
    elapsed: float

    @property
    def rate(self) -> float:
        return self.computed / self.elapsed if self.elapsed > 0 else 0.0

    @property
    def eta(self) -> float | None:
        rate = self.rate
        return (self.total - self.done) / rate if rate > 0 else None

    def line(self) -> str:
        eta = "—" if self.eta is None else _duration(self.eta)
        rate = self.rate
        speed = f"{rate:.2f}/s" if rate >= 0.1 or rate == 0 else f"{rate * 60:.2f}/min"
        return f"{self.done}/{self.total} meshes  {speed}  ETA {eta}  ({self.failed} failed)"


def _duration(seconds: float) -> str:
    seconds = round(seconds)
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


def expand_paths(paths: Iterable[str | Path]) -> list[str]:
    """Files, folders (recursive: :data:`MESH_SUFFIXES`) and globs, in a stable order, each
    once. A name that is none of these (a generator spec, a missing file) is kept as given:
    its row says what it is."""
    out: list[str] = []
    for given in paths:
        text = str(given)
        p = Path(text)
        if p.is_dir():
            out += sorted(
                str(f) for f in p.rglob("*") if f.is_file() and f.suffix.lower() in MESH_SUFFIXES
            )
        elif not p.exists() and glob.has_magic(text):
            out += sorted(f for f in glob.glob(text, recursive=True) if Path(f).is_file())
        else:
            out.append(text)
    seen: set[str] = set()
    unique = []
    for f in out:
        k = source_name(f)
        if k not in seen:
            seen.add(k)
            unique.append(f)
    return unique


def source_bytes(source: MeshSource) -> int:
    """A mesh's size in bytes, the runner's guess of its cost: a file's size, an array
    mesh's points and faces; 0 for a generator spec or a missing file."""
    if isinstance(source, str | Path):
        try:
            return os.path.getsize(source)
        except OSError:
            return 0
    points, faces = (source.points, source.faces) if hasattr(source, "faces") else source[:2]
    return int(getattr(points, "nbytes", 0)) + int(getattr(faces, "nbytes", 0))


def largest_first(items: list[tuple[str, str, MeshSource]]) -> list[tuple[str, str, MeshSource]]:
    """``(key, name, source)`` items in the order they are submitted: largest first (a
    stable sort by :func:`source_bytes`), so that the last task to finish is a small one,
    not a long tail that one worker runs while the others idle. The rows are returned and
    tabled in the order given all the same."""
    return sorted(items, key=lambda item: -source_bytes(item[2]))


def row_key(name: str, digest: str, parameters: StudyParameters) -> str:
    return f"{name}|{digest}|{parameters.digest()}"


def read_journal(path: str | Path) -> dict[str, dict[str, Any]]:
    """The rows of a journal by key (a later line wins; a torn last line is skipped)."""
    rows: dict[str, dict[str, Any]] = {}
    try:
        with open(path, encoding="utf-8") as f:
            for line in f:
                try:
                    row = json.loads(line)
                except json.JSONDecodeError:
                    continue
                if isinstance(row, dict) and "key" in row:
                    rows[row["key"]] = row
    except FileNotFoundError:
        pass
    return rows


class _Journal:
    def __init__(self, path: Path | None) -> None:
        self.file = None
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            self.file = open(path, "a", encoding="utf-8")

    def write(self, row: dict[str, Any]) -> None:
        if self.file is None:
            return
        self.file.write(json.dumps(plain(row), allow_nan=False) + "\n")
        self.file.flush()
        os.fsync(self.file.fileno())

    def close(self) -> None:
        if self.file is not None:
            self.file.close()


def _task(
    row_function: Callable[..., dict[str, Any]],
    source: MeshSource,
    parameters: StudyParameters,
    name: str,
) -> dict[str, Any]:
    """What runs on a worker: the row, with the worker's pid (for the record)."""
    row = row_function(source, parameters, name=name)
    row["worker_pid"] = os.getpid()
    return row


def failed_row(name: str, error_class: str, message: str) -> dict[str, Any]:
    return {
        "path": name,
        "status": "failed",
        "error_class": error_class,
        "error_message": message,
        "n_vertices": None,
        "n_faces": None,
        "seconds": None,
        "warnings": [],
        "sections": {},
    }


WORKER_ENV = {
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "NUMBA_NUM_THREADS": "1",
}
"""The environment of a LocalCluster's worker processes (set by their nannies before they
start; the caller's process is left as it is): one thread each for BLAS, OpenMP and
numba's parallel loops, since the cluster already runs one single-threaded worker per
core and a worker's second thread would only contend with the next worker's."""

LOST_WORKER_TIMEOUT = "3650 days"
"""``distributed.deploy.lost-worker-timeout`` while a study runs. A LocalCluster closes for
good a nanny whose worker is not registered 15 s (the default) after a death of that
worker: a nanny still restarting it after a later death (a second crash, a time limit's
restart) was closed, and on a corpus with crashes the cluster shrank to no worker at all.
Its nanny restarts a dead worker by itself; the cluster is closed at the study's end."""


def make_client(
    scheduler: str | None = None,
    n_workers: int | None = None,
    memory_limit: str | None = DEFAULT_MEMORY_LIMIT,
):
    """A Dask client: of the cluster at ``scheduler``, or of a new LocalCluster of
    ``n_workers`` single-threaded processes (default: one per core), each limited to
    ``memory_limit``. Returns ``(client, cluster or None)``."""
    from distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler), None
    n = n_workers or os.cpu_count() or 1
    cluster = LocalCluster(
        n_workers=n,
        threads_per_worker=1,
        processes=True,
        memory_limit=memory_limit or 0,
        env=WORKER_ENV,
        dashboard_address=":0",
        silence_logs=40,  # errors only: a restarted worker is reported in its row
    )
    return Client(cluster), cluster


def run_study(
    sources: Sequence[MeshSource],
    out: str | Path | None = None,
    parameters: StudyParameters | None = None,
    *,
    scheduler: str | None = None,
    client=None,
    n_workers: int | None = None,
    memory_limit: str | None = DEFAULT_MEMORY_LIMIT,
    timeout: float | None = DEFAULT_TIMEOUT,
    retries: int = DEFAULT_RETRIES,
    names: Sequence[str] | None = None,
    progress: Callable[[Progress], None] | None = None,
    row_function: Callable[..., dict[str, Any]] = study_row,
    write_table: bool = True,
) -> list[dict[str, Any]]:
    """Rows for ``sources`` (paths, generator specs, meshes or ``(points, faces)`` pairs),
    in their order; computed on Dask, journaled in ``out`` (a folder) when given.

    ``client``: an existing ``distributed.Client`` to use (it is left open); else one of
    ``scheduler``'s cluster, else a new LocalCluster of ``n_workers`` processes.
    ``row_function(source, parameters, name=...)`` is :func:`study_row` unless a test
    passes another. Rows already in ``out``'s journal (same key) are not recomputed.
    """
    parameters = parameters or StudyParameters()
    items = []
    for i, source in enumerate(sources):
        name = names[i] if names is not None else source_name(source, i)
        items.append((row_key(name, content_hash(source), parameters), name, source))
    out_dir = Path(out) if out is not None else None
    journal_path = out_dir / JOURNAL if out_dir is not None else None
    done = read_journal(journal_path) if journal_path is not None else {}
    todo = largest_first([item for item in items if item[0] not in done])
    todo_keys = {item[0] for item in todo}
    resumed = sum(1 for item in items if item[0] not in todo_keys)
    fresh: dict[str, dict[str, Any]] = {}
    journal = _Journal(journal_path)
    start = time.perf_counter()
    failed = sum(1 for item in items if done.get(item[0], {}).get("status") == "failed")

    def record(key: str, name: str, row: dict[str, Any]) -> None:
        nonlocal failed
        row = {"key": key, **row, "path": name}
        row["content_hash"], row["parameters_digest"] = key.split("|")[-2:]
        row["parameters"] = parameters.as_dict()
        fresh[key] = plain(row)
        journal.write(row)
        failed += row["status"] == "failed"
        if progress is not None:
            progress(
                Progress(
                    resumed + len(fresh),
                    len(items),
                    len(fresh),
                    failed,
                    time.perf_counter() - start,
                )
            )

    import dask  # (here: the other commands never import dask)

    own = client is None
    cluster = None
    try:
        if todo:
            with dask.config.set({"distributed.deploy.lost-worker-timeout": LOST_WORKER_TIMEOUT}):
                try:
                    if own:
                        client, cluster = make_client(scheduler, n_workers, memory_limit)
                    _set_allowed_failures(client, retries)
                    _drive(client, todo, parameters, row_function, timeout, record)
                finally:
                    if own and client is not None:
                        client.close()
                    if cluster is not None:
                        cluster.close()
    finally:
        journal.close()
        if out_dir is not None and write_table:
            from .table import write_table as write

            write(out_dir, _in_order(items, done, fresh))
    return _in_order(items, done, fresh)


def _in_order(items, done, fresh) -> list[dict[str, Any]]:
    """The rows of ``items`` that exist (all of them, unless interrupted), in their order:
    the table holds this run's rows, not the journal's older ones (other parameters, a
    file's earlier content)."""
    rows = {**done, **fresh}
    return [rows[key] for key, _, _ in items if key in rows]


def _set_allowed_failures(client, retries: int) -> None:
    """A task whose worker dies is tried ``retries`` more times, then ``KilledWorker``: the
    scheduler's ``allowed_failures``, set on the scheduler itself (a LocalCluster's or an
    existing one's: it reads its config once, when it starts).

    Its ``WORKER_SATURATION`` is set to 1 too: a worker is given only the tasks it can run
    at once (one per thread) and the others wait in the scheduler's queue (the default,
    1.1, gives a one-thread worker a second task in waiting). A worker killed past its
    memory limit would otherwise take the mesh waiting beside it down too, counted as that
    mesh's failure: on CGAL's corpus a mesh that needs 15 s and 0.45 GiB alone was
    recorded ``KilledWorker`` that way. The saturation applies only to queued ("root-ish")
    tasks: :func:`_submit` marks each task so."""

    def set_on(dask_scheduler, n=retries) -> None:
        dask_scheduler.allowed_failures = n
        dask_scheduler.WORKER_SATURATION = 1.0

    client.run_on_scheduler(set_on)


NO_WORKERS_LIMIT = 120.0
"""Seconds a study waits on a cluster with no worker at all before it stops (its rows so
far are journaled: a rerun resumes). A LocalCluster's nannies restart a dead worker in
seconds; a cluster that stays empty (every worker lost, a foreign cluster scaled to
zero) would otherwise be waited on for ever."""

PREFETCH = 2
"""Tasks in flight per cluster thread: one running, one queued on the scheduler, which
hands it to the thread the moment its row is done (no round trip to this process)."""


def _submit(client, function: Callable[..., Any], *args: Any, name: str):
    """``function(*args)`` as one task, a future of it. The task is marked a data producer,
    which makes the scheduler queue it ("root-ish") and hand a worker only as many tasks
    as it has threads (:func:`_set_allowed_failures`). ``client.submit`` cannot mark it:
    its task would be a group of one (the key's prefix names the group), which the
    scheduler never queues but sends to a worker at once, where it waits beside the
    running one and dies with it, charged as if it had killed the worker: the defect of
    a good mesh recorded ``KilledWorker`` beside a crashing one."""
    from dask._task_spec import Task

    key = f"study-row-{Path(name).stem[:40]}-{uuid.uuid4().hex[:12]}"
    return client.get({key: Task(key, function, *args, _data_producer=True)}, key, sync=False)


def _drive(client, todo, parameters, row_function, timeout, record) -> None:
    """Keep :data:`PREFETCH` tasks per cluster thread in flight; record each row as it
    finishes. On Ctrl-C or an error what is still in flight is cancelled (it is not
    journaled)."""
    running: dict[Any, list] = {}
    try:
        _loop(client, todo, parameters, row_function, timeout, record, running)
    finally:
        if running:
            client.cancel(list(running))


def _loop(client, todo, parameters, row_function, timeout, record, running) -> None:
    from distributed import KilledWorker, wait
    from distributed.client import FIRST_COMPLETED

    threads = max(1, sum(client.nthreads().values()))
    queue = list(reversed(todo))
    by_key = {item[0]: item for item in todo}
    restarted: set[str] = set()  # workers this run restarted (time limits)

    def submit() -> None:
        key, name, source = queue.pop()
        future = _submit(client, _task, row_function, source, parameters, name, name=name)
        running[future] = [key, name, None]  # its clock starts when it may be running

    def again(key: str) -> None:
        """Submit the mesh of ``key`` again, as a new task, next."""
        queue.append(by_key[key])

    def start_clocks() -> None:
        """The ``threads`` oldest tasks in flight are taken as running (the scheduler
        gives a free thread the oldest queued task): their time limit starts now."""
        now = time.perf_counter()
        for entry in list(running.values())[:threads]:
            if entry[2] is None:
                entry[2] = now

    empty_since: float | None = None
    finished: set = set()
    while queue or running:
        while queue and len(running) < PREFETCH * threads:
            submit()
        if finished or client.nthreads():  # (asked only when nothing finished: a round trip)
            empty_since = None
        elif empty_since is None:
            empty_since = time.perf_counter()
        elif time.perf_counter() - empty_since > NO_WORKERS_LIMIT:
            raise RuntimeError(
                f"the Dask cluster has had no worker for {NO_WORKERS_LIMIT:g} s; the rows so "
                "far are journaled: run the same study again to resume"
            )
        start_clocks()
        now = time.perf_counter()
        wait_for = 1.0
        if timeout is not None:
            starts = [t for *_, t in running.values() if t is not None]
            wait_for = min(wait_for, max(0.01, min(starts) + timeout - now))
        try:
            finished, _ = wait(list(running), timeout=wait_for, return_when=FIRST_COMPLETED)
        except TimeoutError:
            finished = set()
        done = [f for f in running if f in finished]  # in submission order
        results = _gather(client, [f for f in done if f.status == "finished"], running)
        for future in done:
            key, name, _ = running[future]
            status = future.status
            if future in results:
                running.pop(future)
                record(key, name, results[future])
            elif status == "cancelled":  # e.g. the cluster lost it: try again
                running.pop(future)
                again(key)
            elif status == "error":
                running.pop(future)
                exc = future.exception()
                if isinstance(exc, KilledWorker) and _worker_of(exc) in restarted:
                    again(key)  # taken down by a restart this run asked for: not its fault
                else:
                    record(key, name, _error_row(name, exc))
            else:
                # finished, then lost with its worker before it was fetched: Dask computes
                # it again (no fault of its own: not charged); it stays in flight
                running[future][2] = None
        if timeout is not None:
            now = time.perf_counter()
            for future, (key, name, t) in list(running.items()):
                if future in running and t is not None and now - t > timeout:
                    running.pop(future)
                    for other in _stop(client, future, running, restarted):  # they start again
                        again(running.pop(other)[0])
                    record(
                        key,
                        name,
                        failed_row(
                            name,
                            "TimeoutError",
                            f"no row within the time limit of {timeout:g} s; the task was "
                            "cancelled and its worker restarted",
                        ),
                    )


def _worker_of(exc) -> str | None:
    """The address of the worker whose death ended a ``KilledWorker``'s task."""
    return getattr(getattr(exc, "last_worker", None), "address", None)


def _error_row(name: str, exc: BaseException | None) -> dict[str, Any]:
    from distributed import KilledWorker

    if isinstance(exc, KilledWorker):
        message = (
            "the worker died while computing this mesh (a crash, or the memory limit), on "
            f"every attempt: {exc}"
        )
    else:
        message = str(exc)
    return failed_row(name, type(exc).__name__, message)


def _gather(client, futures, running) -> dict[Any, dict[str, Any]]:
    """The rows of finished ``futures``, fetched in one round trip. A future that cannot
    be fetched because it erred or was lost since is left out, for its status to tell the
    loop (a lost row is computed again by Dask, and fetched when it is); a row fetched
    but unreadable here is a failed row."""
    if not futures:
        return {}
    try:
        return dict(zip(futures, client.gather(futures), strict=True))
    except Exception:
        results = {}
        for future in futures:
            try:
                results[future] = future.result(timeout=GATHER_TIMEOUT)
            except Exception as exc:
                if future.status == "finished" and not isinstance(exc, TimeoutError):
                    results[future] = failed_row(running[future][1], type(exc).__name__, str(exc))
        return results


GATHER_TIMEOUT = 10.0
"""Seconds to wait for one row being fetched again after a failed fetch of several."""


def _stop(client, future, running, restarted: set[str]) -> list:
    """Cancel ``future`` and restart the worker running it (a thread cannot be stopped);
    that worker's address goes into ``restarted``. Returns the other tasks in flight that
    the scheduler had given that worker (a worker of several threads): they are cancelled
    too, to be submitted again as new tasks (a restart would otherwise count as a death
    of their worker, and a mesh in no fault be recorded as ``KilledWorker``). A task
    handed to it between the cancel and the restart dies with it: its ``KilledWorker``
    names a worker in ``restarted``, and the loop submits it again."""
    try:
        processing = client.processing()
        workers = [w for w, keys in processing.items() if future.key in keys]
    except Exception:
        processing, workers = {}, []
    keys = {k for w in workers for k in processing.get(w, ())}
    others = [f for f in running if f is not future and f.key in keys]
    restarted.update(workers)
    future.cancel()
    if others:
        client.cancel(others)
    if workers:
        try:
            client.restart_workers(workers, timeout=60, raise_for_error=False)
        except Exception:  # e.g. a worker without a nanny on a foreign cluster
            pass
    return others
