"""A study's report: ``report.md`` with plots (PNG and SVG), made from its table alone.

- verdict counts per claim (and a Markdown table of them: the README's summary);
- the histogram of the kernel dimension of N_FV (summed over components);
- the noise amplification against the face count, per method, on log axes;
- the failure reasons ranked: rows that could not be measured, sections that failed, and
  reconstructions that did not rebuild the mesh (by method and reason).
"""

from __future__ import annotations

import re
import textwrap
from collections import Counter
from pathlib import Path
from typing import Any

from .table import read_table

VERDICTS = ("holds", "fails", "not_applicable", "error")
COLOURS = {"holds": "#4c9a5b", "fails": "#c8453b", "not_applicable": "#9a9a9a", "error": "#333"}
PLOTS = ("claims", "kernel_dim", "amplification", "failures")
REPORT = "report.md"
TOP_REASONS = 15


def claim_counts(rows: list[dict[str, Any]]) -> dict[str, Counter]:
    """Per claim id: how many measured meshes it holds / fails / does not apply on; "error"
    where the claims could not be measured."""
    counts: dict[str, Counter] = {}
    for row in rows:
        claims = row.get("sections", {}).get("claims")
        if not claims or "error_class" in claims:
            continue
        for cid, entry in claims.items():
            counts.setdefault(cid, Counter())[entry.get("verdict", "error")] += 1
    return counts


def kernel_dims(rows: list[dict[str, Any]]) -> Counter:
    """The kernel dimension of each mesh (the same whatever the method: N_FV's)."""
    dims: Counter = Counter()
    for row in rows:
        for entry in row.get("sections", {}).get("reconstruct", {}).values():
            if "kernel_dim" in entry:
                dims[int(entry["kernel_dim"])] += 1
                break
    return dims


def amplifications(rows: list[dict[str, Any]]) -> dict[str, list[tuple[int, float]]]:
    """Per noise method: (faces, amplification) of each mesh where it was measured."""
    out: dict[str, list[tuple[int, float]]] = {}
    for row in rows:
        for method, entry in row.get("sections", {}).get("noise", {}).items():
            a = entry.get("amplification")
            if a is not None and row.get("n_faces") and a > 0:
                out.setdefault(method, []).append((row["n_faces"], a))
    return out


NUMBER = re.compile(
    r"(?<!eq\. \()(?<!footnote )(?<!Theorem )(?<!Table )(?<!Fig\. )(?<![\w.])"
    r"\d+(\.\d+)?(e[-+]?\d+)?(?![\w-])"
)
"""A number in a message, not one that names the paper's equation, footnote, theorem,
table or figure, nor one in a word (N_FV, 3-coloured), nor in a file name."""


def _reason(text: str | None) -> str:
    """A reason with its measured numbers replaced by N and its file names cut, so that
    alike failures count together; the paper's own numbers ("eq. (4)") are kept."""
    text = (text or "").split("\n")[0]
    text = re.sub(r"^\S*/", "", text)
    text = re.sub(r"^[^\s:]+\.(off|obj|ply|stl|vtk|vtp|npz): ", "FILE: ", text)
    text = re.sub(r"`[^`]*`", "`…`", text)
    text = NUMBER.sub("N", text)
    return text[:160]


def failure_reasons(rows: list[dict[str, Any]]) -> Counter:
    """Why things failed, ranked: "row: Class: reason", "SECTION[method]: Class: reason",
    "reconstruct[method]: not reconstructed: reason"."""
    reasons: Counter = Counter()
    for row in rows:
        if row.get("status") == "failed":
            reasons[f"mesh: {row['error_class']}: {_reason(row['error_message'])}"] += 1
            continue
        for name, section in row.get("sections", {}).items():
            if "error_class" in section:
                reasons[
                    f"{name}: {section['error_class']}: {_reason(section['error_message'])}"
                ] += 1
                continue
            if name not in ("reconstruct", "noise", "smooth"):
                continue
            for method, entry in section.items():
                if "error_class" in entry:
                    reasons[
                        f"{name}[{method}]: {entry['error_class']}: "
                        f"{_reason(entry['error_message'])}"
                    ] += 1
                elif name == "reconstruct" and not entry.get("reconstructed"):
                    reasons[
                        f"reconstruct[{method}]: not reconstructed: {_reason(entry.get('reason'))}"
                    ] += 1
    return reasons


def summary_table(rows: list[dict[str, Any]], per_line: int = 1) -> str:
    """The Markdown table of verdict counts per claim; ``per_line`` claims side by side
    (the README's summary has 2)."""
    counts = list(claim_counts(rows).items())
    head = "| claim | holds | fails | n/a " * per_line + "|"
    rule = "| --- | ---: | ---: | ---: " * per_line + "|"
    lines = [head, rule]
    for i in range(0, len(counts), per_line):
        cells = [
            f"| `{cid}` | {c['holds']} | {c['fails']} | {c['not_applicable']} "
            for cid, c in counts[i : i + per_line]
        ]
        cells += ["| | | | "] * (per_line - len(cells))
        lines.append("".join(cells) + "|")
    return "\n".join(lines)


DPI = 110


def _save(fig, out_dir: Path, name: str) -> None:
    """``name.png`` and ``name.svg``, each written whole then renamed (atomic). The tight
    box around the figure's artists is measured once for both (``bbox_inches="tight"``
    measures it again in each ``savefig``: a layout pass per file, a quarter of the
    report's time, which a study pays after its last row, on one core)."""
    from matplotlib import rcParams
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig.set_dpi(DPI)
    box = fig.get_tightbbox(FigureCanvasAgg(fig).get_renderer())
    box = box.padded(rcParams["savefig.pad_inches"])  # (what "tight" pads by)
    for suffix in ("png", "svg"):
        target = out_dir / f"{name}.{suffix}"
        tmp = target.with_name(f".{target.name}.tmp")
        fig.savefig(tmp, format=suffix, dpi=DPI, bbox_inches=box)
        tmp.replace(target)


def make_plots(rows: list[dict[str, Any]], out_dir: Path) -> None:
    """The four plots of :data:`PLOTS` in ``out_dir``, PNG and SVG (matplotlib's
    ``Figure`` alone: no pyplot, no backend chosen, nothing global changed)."""
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    out_dir.mkdir(parents=True, exist_ok=True)
    counts = claim_counts(rows)
    ids = list(counts)
    fig = Figure(figsize=(8, 0.35 * max(len(ids), 3) + 1.2))
    ax = fig.subplots()
    left = [0] * len(ids)
    for v in VERDICTS:
        values = [counts[i][v] for i in ids]
        if any(values):
            ax.barh(ids, values, left=left, color=COLOURS[v], label=v.replace("_", " "))
            left = [a + b for a, b in zip(left, values, strict=True)]
    ax.invert_yaxis()
    ax.set_xlabel("meshes")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_title("Verdict of each claim", pad=24)
    if ids:  # above the bars, never over them
        ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=4, fontsize="small")
    _save(fig, out_dir, "claims")

    dims = kernel_dims(rows)
    fig = Figure(figsize=(5, 3.2))
    ax = fig.subplots()
    xs = sorted(dims)
    ax.bar([str(x) for x in xs], [dims[x] for x in xs], color="#4a78b0")
    ax.set_xlabel("dimension of the kernel of N_FV (per coordinate)")
    ax.set_ylabel("meshes")
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_title("Kernel dimension")
    _save(fig, out_dir, "kernel_dim")

    amps = amplifications(rows)
    fig = Figure(figsize=(6, 4))
    ax = fig.subplots()
    for method, points in amps.items():
        ax.scatter([p[0] for p in points], [p[1] for p in points], s=14, label=method, alpha=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("faces")
    ax.set_ylabel("amplification (max d_v / largest perturbation)")
    ax.set_title("Noise amplification")
    if amps:
        ax.legend(fontsize="small")
    _save(fig, out_dir, "amplification")

    reasons = failure_reasons(rows).most_common(TOP_REASONS)
    fig = Figure(figsize=(11, 0.55 * max(len(reasons), 3) + 1.2))
    ax = fig.subplots()
    labels = ["\n".join(textwrap.wrap(r, 80, max_lines=2, placeholder=" …")) for r, _ in reasons]
    ax.barh(range(len(reasons)), [n for _, n in reasons], color="#c8453b")
    ax.set_yticks(range(len(reasons)), labels)
    ax.invert_yaxis()
    ax.set_xlabel("count")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_title("Failure reasons")
    ax.tick_params(axis="y", labelsize=7)
    _save(fig, out_dir, "failures")


def write_report(study: str | Path, rows: list[dict[str, Any]] | None = None) -> Path:
    """Write ``STUDY/report.md`` and ``STUDY/plots/*.png|svg`` from the table (or ``rows``).
    Returns the report's path."""
    study = Path(study)
    rows = read_table(study) if rows is None else rows
    make_plots(rows, study / "plots")
    ok = sum(r.get("status") == "ok" for r in rows)
    dims = kernel_dims(rows)
    amps = amplifications(rows)
    reasons = failure_reasons(rows).most_common(TOP_REASONS)
    lines = [
        "# Study report",
        "",
        f"{len(rows)} meshes: {ok} measured, {len(rows) - ok} could not be measured.",
        "",
        "## Verdict counts per claim",
        "",
        summary_table(rows),
        "",
        "![verdicts](plots/claims.png) ([SVG](plots/claims.svg))",
        "",
        "## Kernel dimension of N_FV",
        "",
        "| dimension | meshes |",
        "| ---: | ---: |",
        *[f"| {d} | {dims[d]} |" for d in sorted(dims)],
        "",
        "![kernel](plots/kernel_dim.png) ([SVG](plots/kernel_dim.svg))",
        "",
        "## Noise amplification against face count",
        "",
        "| method | meshes | median | max |",
        "| --- | ---: | ---: | ---: |",
    ]
    for method, points in amps.items():
        values = sorted(p[1] for p in points)
        lines.append(
            f"| {method} | {len(values)} | {values[len(values) // 2]:.3g} | {values[-1]:.3g} |"
        )
    lines += [
        "",
        "![amplification](plots/amplification.png) ([SVG](plots/amplification.svg))",
        "",
        "## Failure reasons, ranked",
        "",
        "| count | reason |",
        "| ---: | --- |",
        *[f"| {n} | {r.replace('|', '/')} |" for r, n in reasons],
        "",
        "![failures](plots/failures.png) ([SVG](plots/failures.svg))",
        "",
    ]
    path = study / REPORT
    tmp = path.with_name(f".{REPORT}.tmp")
    tmp.write_text("\n".join(lines), encoding="utf-8")
    tmp.replace(path)
    return path
