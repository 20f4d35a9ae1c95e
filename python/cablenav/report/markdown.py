"""Benchmark report Markdown: ``report.md`` (one table per problem, the machine, the figures) and the comparison
with the paper's Table 1 (:data:`PAPER_TABLE1`, :data:`REFERENCE_IMPL`); :func:`report` writes both."""

from __future__ import annotations

import os
import re
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

from .data import Benchmark, PathLike, _fmt, _input_error, _runs_caption, load_database, summarize_planner
from .figures import _save, length_figure, success_figure, time_figure

Seconds = Union[float, int, str, None]

# ------------------------------------------------------------------------------------ published numbers

#: The paper's Table 1: seconds to find a path with the continuation planner, greedy best-first (GBF) and A*,
#: on a 2.66 GHz Core i7 laptop, keyed by our problem names. A string is a bound (">6000": stopped after 6000 s
#: without a path); None: not in the paper.
PAPER_TABLE1: Dict[str, Optional[Dict[str, Seconds]]] = {
    "robot1_qs_qg": {"gbf": 29, "astar": 62},
    "robot1_qs1_qg": {"gbf": 6, "astar": 12},
    "robot1_qs2_qg": {"gbf": 5, "astar": 9},
    "robot2_q1_q2": {"gbf": 12, "astar": 2},
    "robot2_q2_q3": {"gbf": 30, "astar": 14},
    "robot2_q2_q3_sigma_free": {"gbf": 56, "astar": 166},
    "robot2_q2_q3_free": {"gbf": 40, "astar": ">6000"},
    "robot1_nopath": None,
}
PAPER_NOTES: Dict[str, str] = {
    "robot2_q2_q3_free": "paper: A* stopped after 6000 s without a path",
    "robot1_nopath": "not in the paper",
}
PAPER_HARDWARE = "2.66 GHz Intel Core i7 laptop"

#: The reference C implementation of the continuation planner, re-run on a 2-core machine (seconds).
REFERENCE_IMPL: Dict[str, Dict[str, Seconds]] = {
    "robot1_qs_qg": {"gbf": 10.7, "astar": 14.4},
    "robot1_nopath": {"gbf": None, "astar": 38.7},
    "robot2_q1_q2": {"gbf": 1.42, "astar": 0.29},
    "robot2_q2_q3": {"gbf": 1.71, "astar": 0.88},
    "robot2_q2_q3_sigma_free": {"gbf": 8.1, "astar": 6.9},
    "robot2_q2_q3_free": {"gbf": 3.7, "astar": None},
}
REFERENCE_NOTES: Dict[str, str] = {
    "robot1_nopath": "reference C: A* proved that no path exists (38.7 s)",
    "robot2_q2_q3_free": "reference C: no A* time",
}
REFERENCE_HARDWARE = "2-core machine"

#: our planners that correspond to the paper's two columns
PAPER_PLANNERS = {"gbf": "atlas-gbf", "astar": "atlas-astar"}


# ------------------------------------------------------------------------------------------------ Markdown


def _fmt_pct(x: Optional[float]) -> str:
    return "n/a" if x is None else (f"{x:.0f}" if abs(x - round(x)) < 0.05 else f"{x:.1f}")


def _file_stem(problem: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", problem).strip("._") or "problem"


TABLE_HEADER = (
    "| planner | runs | solved % | verified % | false paths | infeasible proofs | median time (s) | max time (s) "
    "| median charts | median pose path length | median min margin |"
)
TABLE_RULE = "|:--|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|"


def _table_row(planner: str, row: Mapping[str, Any]) -> str:
    false_paths = row["false_paths"]
    cells = [
        f"`{planner}`",
        str(row["runs"]),
        _fmt_pct(row["solved_pct"]),
        _fmt_pct(row["verified_pct"]),
        f"**{false_paths}**" if false_paths else "0",
        str(row["infeasible"]),
        _fmt(row["median_time"]),
        _fmt(row["max_time"]),
        _fmt(row["median_charts"]),
        _fmt(row["median_length"]),
        _fmt(row["median_min_margin"]),
    ]
    return "| " + " | ".join(cells) + " |"


def _parse_seconds(v: Seconds) -> Tuple[str, Optional[float]]:
    """(relation, seconds): 29 -> ('', 29.0); '>6000' -> ('>', 6000.0); None -> ('', None)."""
    if v is None:
        return "", None
    if isinstance(v, (int, float)):
        return "", float(v)
    m = re.fullmatch(r"\s*([<>]=?|~)?\s*([0-9.eE+-]+)\s*s?\s*", str(v))
    if not m:
        return "", None
    try:
        return (m.group(1) or ""), float(m.group(2))
    except ValueError:
        return "", None


def _fmt_seconds(v: Seconds) -> str:
    rel, x = _parse_seconds(v)
    return "—" if x is None else f"{rel}{_fmt(x)}"


def _ratio(theirs: Seconds, ours: Optional[float]) -> Tuple[str, Optional[float]]:
    rel, x = _parse_seconds(theirs)
    if x is None or ours is None or ours <= 0:
        return "—", None
    r = x / ours
    return f"{rel}{_fmt(r)}", r


def _our_time(bench: Benchmark, problem: str, planner: str) -> Tuple[str, Optional[float], Dict[str, Any]]:
    pd = bench.problems.get(problem)
    if pd is None or planner not in pd.runs:
        return "not run", None, {}
    row = summarize_planner(pd.runs[planner])
    t = row["median_time"]
    text = _fmt(t)
    n = row["runs"]
    if row["infeasible"] == n:
        text += " (proved infeasible)"
    elif row["verified"] is not None and row["verified"] < n:
        text += f" ({row['verified']}/{n} verified)"
    return text, t, row


def _paper_section(bench: Benchmark, paper_table: Mapping[str, Any], reference: Optional[Mapping[str, Any]]):
    """Markdown lines and data rows of the comparison with the paper's Table 1 (and the reference C code)."""
    problems = list(paper_table) + [p for p in bench.problems if p not in paper_table]
    if reference:
        problems += [p for p in reference if p not in problems and p in bench.problems]
    ref = reference or {}
    head = ["problem", "paper GBF (s)", "paper A* (s)"]
    if reference is not None:
        head += ["ref. C GBF (s)", "ref. C A* (s)"]
    head += ["ours atlas-gbf (s)", "ours atlas-astar (s)", "paper/ours GBF", "paper/ours A*"]
    if reference is not None:
        head += ["ref. C/ours GBF", "ref. C/ours A*"]
    lines = [
        "## Table 1 beside the paper",
        "",
        f"Seconds to a path (our columns: the median over all runs of `atlas-gbf` and `atlas-astar`). The paper's "
        f"times were measured on a {PAPER_HARDWARE}"
        + (f", the reference C implementation was re-run on a {REFERENCE_HARDWARE}" if reference is not None else "")
        + "; ours on the machine above. **The hardware differs**: the ratios compare implementations and machines "
        "together (ratio > 1: we are faster).",
        "",
        "| " + " | ".join(head) + " |",
        "|:--|" + "--:|" * (len(head) - 1),
    ]
    data: List[Dict[str, Any]] = []
    notes: List[str] = []
    for problem in problems:
        paper = paper_table.get(problem) or {}
        refs = ref.get(problem) or {}
        ours = {k: _our_time(bench, problem, planner) for k, planner in PAPER_PLANNERS.items()}
        cells = [
            f"`{problem}`",
            _fmt_seconds(paper.get("gbf")) if paper else "not in the paper",
            _fmt_seconds(paper.get("astar")) if paper else "not in the paper",
        ]
        if reference is not None:
            cells += [_fmt_seconds(refs.get("gbf")), _fmt_seconds(refs.get("astar"))]
        cells += [ours["gbf"][0], ours["astar"][0]]
        entry: Dict[str, Any] = {
            "problem": problem,
            "paper_gbf": paper.get("gbf") if paper else None,
            "paper_astar": paper.get("astar") if paper else None,
            "reference_gbf": refs.get("gbf"),
            "reference_astar": refs.get("astar"),
            "ours_gbf": ours["gbf"][1],
            "ours_astar": ours["astar"][1],
        }
        for key in ("gbf", "astar"):
            text, r = _ratio(paper.get(key) if paper else None, ours[key][1])
            cells.append(text)
            entry[f"paper_ratio_{key}"] = r
        if reference is not None:
            for key in ("gbf", "astar"):
                text, r = _ratio(refs.get(key), ours[key][1])
                cells.append(text)
                entry[f"reference_ratio_{key}"] = r
        lines.append("| " + " | ".join(cells) + " |")
        data.append(entry)
        here = [
            n
            for n in (
                PAPER_NOTES.get(problem) if paper_table is PAPER_TABLE1 else None,
                REFERENCE_NOTES.get(problem) if reference is REFERENCE_IMPL else None,
            )
            if n
        ]
        if here:
            notes.append(f"- `{problem}`: " + "; ".join(here) + ".")
    lines.append("")
    if notes:
        lines += ["Notes:", "", *notes, ""]
    return lines, data


class ReportSummary(dict):
    """``{problem: {planner: row}}`` (the numbers of the report's tables, see :func:`summarize_planner`), with
    attributes ``files`` (paths written), ``versions`` (OMPL version strings), ``machines`` ((hostname, CPU)
    pairs) and ``paper`` (the rows of the Table 1 comparison, or None)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.files: List[str] = []
        self.versions: List[str] = []
        self.machines: List[Tuple[str, str]] = []
        self.paper: Optional[List[Dict[str, Any]]] = None


def report(
    db: PathLike,
    output: PathLike,
    paper_table: Optional[Mapping[str, Any]] = None,
    *,
    reference: Optional[Mapping[str, Any]] = REFERENCE_IMPL,
) -> ReportSummary:
    """Write the figures and ``report.md`` of a benchmark database into the folder ``output`` (created).

    ``paper_table`` ({problem: {"gbf": s, "astar": s}}, e.g. :data:`PAPER_TABLE1`) adds the "Table 1 beside the
    paper" comparison, with the ``reference`` columns (default :data:`REFERENCE_IMPL`; None: left out).
    Returns ``{problem: {planner: row}}`` (a :class:`ReportSummary`)."""
    db = os.fspath(db)
    output = os.fspath(output)
    bench = load_database(db)
    if os.path.exists(output) and not os.path.isdir(output):
        raise _input_error(f"{output}: exists and is not a folder (expected the folder to write the report to)")
    os.makedirs(output, exist_ok=True)

    summary = ReportSummary()
    files: List[str] = []
    md: List[str] = ["# cablenav benchmark report", ""]
    n_exp = len(bench.experiments)
    md.append(
        f"Database `{os.path.basename(db)}`: {n_exp} experiment{'s' if n_exp != 1 else ''}, "
        f"{bench.run_count} runs, {len(bench.problems)} problem{'s' if len(bench.problems) != 1 else ''}."
    )
    md.append("")
    md.append("- OMPL version: " + (", ".join(f"`{v}`" for v in bench.versions) or "not recorded"))
    cablenav_versions = sorted({str(e["cablenav_version"]) for e in bench.experiments if e.get("cablenav_version")})
    if cablenav_versions:
        md.append("- cablenav version: " + ", ".join(f"`{v}`" for v in cablenav_versions))
    md.append("- Machine: " + "; ".join(f"`{h}`: {cpu}" for h, cpu in bench.machines))
    dates = sorted(str(e["date"]) for e in bench.experiments if e.get("date"))
    if dates:
        md.append(f"- Date: {dates[0]}" + (f" to {dates[-1]}" if dates[-1] != dates[0] else ""))
    md.append("")
    if bench.cpuinfo:
        kept = [
            line
            for line in bench.cpuinfo.splitlines()
            if line.strip() and not line.startswith(("Vulnerability", "Flags"))
        ]
        md += [
            "<details><summary>CPU information (as recorded)</summary>",
            "",
            "```",
            *kept,
            "```",
            "",
            "</details>",
            "",
        ]
    md += [
        "Columns: *solved* = exact solutions; *verified* = solved and accepted by cablenav's path verifier (the raw "
        "path); *false paths* = solved but rejected by the verifier; *infeasible proofs* = runs in which the "
        "continuation planner proved that no path exists. Times over all runs (a timeout counts with its time); "
        "the pose path length (the problem's cost metric) over the verified paths; the min margin over all "
        "exact solutions (negative: the path leaves the wrench-feasible set).",
        "",
    ]

    for name, pd in bench.problems.items():
        rows = {p: summarize_planner(runs) for p, runs in pd.runs.items()}
        summary[name] = rows
        stem = _file_stem(name)
        pngs = {
            "time": _save(time_figure(pd, bench.planners), os.path.join(output, f"{stem}_time.png")),
            "success": _save(success_figure(pd), os.path.join(output, f"{stem}_success.png")),
            "length": _save(length_figure(pd, bench.planners), os.path.join(output, f"{stem}_length.png")),
        }
        files.extend(pngs.values())
        md.append(f"## {name}")
        md.append("")
        hosts = sorted({str(e.get("hostname")) for e in pd.experiments if e.get("hostname")})
        md.append(
            f"Spaces: {', '.join(pd.spaces) or 'not recorded'}; {_runs_caption(pd)}"
            + (f"; host {', '.join(hosts)}" if hosts else "")
            + "."
        )
        md.append("")
        md.append(TABLE_HEADER)
        md.append(TABLE_RULE)
        md.extend(_table_row(p, row) for p, row in rows.items())
        md.append("")
        falses = [f"`{p}` ({row['false_paths']})" for p, row in rows.items() if row["false_paths"]]
        if falses:
            md.append("False paths (solved, rejected by the verifier): " + ", ".join(falses) + ".")
            md.append("")
        overran = [f"`{p}` ({row['overran']})" for p, row in rows.items() if row.get("overran")]
        if overran:
            md.append(
                "Runs that overran their time limit and were abandoned by the benchmark's watchdog (failed runs, "
                "their time is when they were abandoned): " + ", ".join(overran) + "."
            )
            md.append("")
        md.append(" ".join(f"![{name} {kind}]({os.path.basename(path)})" for kind, path in pngs.items()))
        md.append("")

    summary.paper = None
    if paper_table is not None:
        lines, data = _paper_section(bench, paper_table, reference)
        md += lines
        summary.paper = data

    report_md = os.path.join(output, "report.md")
    with open(report_md, "w", encoding="utf-8") as f:
        f.write("\n".join(md).rstrip() + "\n")
    files.insert(0, report_md)
    summary.files = files
    summary.versions = bench.versions
    summary.machines = bench.machines
    return summary
