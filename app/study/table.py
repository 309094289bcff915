"""A study's table: the journal's rows, one flat record each, as Parquet (and CSV).

Columns: the row's own fields (``key``, ``path``, ``status``, ``error_class``,
``error_message``, ``n_vertices``, ``n_faces``, ``seconds``, ...), then each section's
numbers as ``SECTION.FIELD`` (``info.genus``, ``info.valence_classes.regular``,
``reconstruct.paper.kernel_dim``, ``noise.least-squares.amplification``,
``smooth.dual.rms_error``, ``claims.theorem2_condition.verdict`` ...). Lists and each
claim's evidence are JSON text; ``row_json`` holds the whole row, so the table alone
remakes the report and every command's ``--json``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ...core.errors import MeshFileError

CLAIM_FIELDS = ("verdict", "summary", "evidence")
"""What a claim contributes to the table (its statement, source and view are constants)."""


def flat_record(row: dict[str, Any]) -> dict[str, Any]:
    record: dict[str, Any] = {}
    for k, v in row.items():
        if k in ("sections", "parameters"):
            continue
        record[k] = json.dumps(v) if isinstance(v, list | dict) else v
    sections = row.get("sections") or {}
    for name, section in sections.items():
        if name == "claims" and "error_class" not in section:
            for cid, entry in section.items():
                for f in CLAIM_FIELDS:
                    v = entry.get(f)
                    record[f"claims.{cid}.{f}"] = json.dumps(v) if isinstance(v, dict) else v
            continue
        _flatten(section, name, record)
    record["row_json"] = json.dumps(row, allow_nan=False)
    return record


def _flatten(value: Any, prefix: str, out: dict[str, Any]) -> None:
    if isinstance(value, dict):
        for k, v in value.items():
            _flatten(v, f"{prefix}.{k}", out)
    elif isinstance(value, list):
        out[prefix] = json.dumps(value)
    else:
        out[prefix] = value


def to_arrow(rows: list[dict[str, Any]]):
    """The rows (as :func:`study_row` and the journal give them) as a pyarrow Table."""
    import pyarrow as pa

    records = [flat_record(r) for r in rows]
    names: dict[str, None] = {}
    for r in records:
        names.update(dict.fromkeys(r))
    columns = {}
    for name in names:
        values = [r.get(name) for r in records]
        columns[name] = _column(values)
    return pa.table(columns)


def _column(values: list[Any]):
    import pyarrow as pa

    kinds = {type(v) for v in values if v is not None}
    if kinds <= {int, float} and kinds:  # ints and floats together: float
        if kinds == {int}:
            return pa.array(values, pa.int64())
        return pa.array([None if v is None else float(v) for v in values], pa.float64())
    if kinds == {bool}:
        return pa.array(values, pa.bool_())
    if kinds <= {str}:
        return pa.array(values, pa.string())
    # mixed kinds (e.g. a number here, an error text there): text, JSON for non-strings
    return pa.array(
        [None if v is None else v if isinstance(v, str) else json.dumps(v) for v in values],
        pa.string(),
    )


def write_table(
    out_dir: str | Path, rows: list[dict[str, Any]] | None = None, csv: bool | None = None
) -> Path:
    """Write ``rows.parquet`` (and ``rows.csv`` when ``csv``, or when one exists already)
    in ``out_dir`` from ``rows``, else from the table already there, else from the
    journal; atomically. Returns the Parquet path."""
    import pyarrow.parquet as pq

    from .runner import CSV, JOURNAL, TABLE, read_journal

    out_dir = Path(out_dir)
    if rows is None:
        has_table = (out_dir / TABLE).exists()
        rows = read_table(out_dir) if has_table else list(read_journal(out_dir / JOURNAL).values())
    table = to_arrow(rows)
    target = out_dir / TABLE
    tmp = target.with_suffix(".parquet.tmp")
    pq.write_table(table, tmp)
    tmp.replace(target)
    if csv or (csv is None and (out_dir / CSV).exists()):
        write_csv(table, out_dir / CSV)
    return target


def write_csv(table, path: str | Path) -> None:
    import pyarrow.csv as pcsv

    path = Path(path)
    tmp = path.with_suffix(".csv.tmp")
    pcsv.write_csv(table.drop_columns(["row_json"]), tmp)
    tmp.replace(path)


def read_table(study: str | Path) -> list[dict[str, Any]]:
    """The rows of a study (a folder with ``rows.parquet``, or the file itself), nested as
    :func:`study_row` gives them (from each row's ``row_json``)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from .runner import TABLE

    path = Path(study)
    if path.is_dir():
        path = path / TABLE
    if not path.is_file():
        raise MeshFileError(
            f"{path}: no study table here; `mesh-duality study PATH… -o {study}` makes one"
        )
    try:
        table = pq.read_table(path, columns=["row_json"])
        return [json.loads(text) for text in table.column("row_json").to_pylist()]
    except (pa.ArrowException, KeyError, ValueError) as exc:
        raise MeshFileError(f"{path}: not a study table ({type(exc).__name__}: {exc})") from exc
