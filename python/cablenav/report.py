"""Benchmark reports: OMPL benchmark logs -> a Planner Arena database -> figures and a Markdown summary.

The benchmark runner (``cablenav_benchmark``) writes one OMPL log per (problem, space). :func:`make_database`
turns logs into the standard Planner Arena SQLite schema with OMPL's own ``ompl_benchmark_statistics`` code
(from the PyPI ``ompl`` package); :func:`report` reads such a database and writes, per problem,

- ``<problem>_time.png``: planning time per planner (box plots, every run a marker coloured by its outcome,
  the time limit dashed);
- ``<problem>_success.png``: solved % (exact solutions), verified % (solved and accepted by cablenav's path
  verifier) and proved-infeasible % per planner; false paths (solved, rejected by the verifier) are the red
  hatched part of the solved bar and are counted in red;
- ``<problem>_length.png``: pose path length (the problem's cost metric) of the verified paths;

and ``report.md``: one table per problem, the machine and the OMPL version recorded in the database, the
figures, and optionally the paper's Table 1 beside our times (:data:`PAPER_TABLE1`, :data:`REFERENCE_IMPL`).

Drawing uses matplotlib's object API on an Agg canvas: no display, no pyplot state. Bad input (a missing log,
a file that is no SQLite database, a database without runs) raises :class:`cablenav.InputError` with a
one-line message naming the file and what was expected.
"""

from __future__ import annotations

import contextlib
import functools
import gc
import importlib.util
import io
import math
import os
import re
import shutil
import sqlite3
import statistics
import subprocess
import sys
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

__all__ = [
    "PAPER_TABLE1",
    "PAPER_NOTES",
    "PAPER_HARDWARE",
    "REFERENCE_IMPL",
    "REFERENCE_NOTES",
    "REFERENCE_HARDWARE",
    "Run",
    "ProblemData",
    "Benchmark",
    "ReportSummary",
    "make_database",
    "load_database",
    "summarize_planner",
    "time_figure",
    "success_figure",
    "length_figure",
    "report",
    "add_report_arguments",
    "run_report",
]

PathLike = Union[str, "os.PathLike[str]"]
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

# --------------------------------------------------------------------------------------------- styling

#: soft colours for the planners' boxes (Okabe-Ito, without its green and vermillion: those mean outcomes)
PLANNER_COLOURS = ("#0072B2", "#E69F00", "#56B4E9", "#CC79A7", "#F0E442", "#999999", "#8c564b", "#17becf")
#: run outcomes: marker colour and shape, legend label
OUTCOMES = {
    "verified": ("#1a9641", "o", "verified path"),
    "false": ("#d7191c", "X", "false path (rejected by the verifier)"),
    "unverified": ("#2b83ba", "s", "exact solution (not verified)"),
    "infeasible": ("#5e3c99", "D", "proved infeasible"),
    "failed": ("#404040", "v", "no exact solution (timeout, approximate, ...)"),
}
SOLVED_COLOUR, VERIFIED_COLOUR = "#4575b4", "#1a9641"
FALSE_COLOUR, INFEASIBLE_COLOUR = "#d7191c", "#5e3c99"
DPI = 120


# -------------------------------------------------------------------------------------------------- errors


def _input_error(message: str) -> Exception:
    """cablenav.InputError (a ValueError) with a one-line message; ValueError when loaded standalone."""
    try:
        from . import InputError
    except ImportError:  # this file imported outside the package (no compiled core)
        InputError = ValueError
    return InputError(" ".join(str(message).split()))


# ------------------------------------------------------------------------------------------- the database


@functools.lru_cache(maxsize=None)
def _load_ompl_statistics():
    """OMPL's benchmark statistics module (readBenchmarkLog, computeViews) from the PyPI ``ompl`` package.

    Loaded from its file, so that the ``ompl`` bindings (a second OMPL build) are not imported for it; falls
    back to a regular import. None when the package is missing."""
    try:
        spec = importlib.util.find_spec("ompl")
    except (ImportError, ValueError):
        spec = None
    for folder in (spec.submodule_search_locations or []) if spec is not None else []:
        for name in ("_benchmark_statistics.py", "ompl_benchmark_statistics.py"):
            path = os.path.join(folder, name)
            if not os.path.isfile(path):
                continue
            try:
                with open(path, encoding="utf-8") as f:
                    text = f.read()
            except OSError:
                continue
            if "def readBenchmarkLog" not in text:
                continue
            mod_spec = importlib.util.spec_from_file_location("cablenav._ompl_benchmark_statistics", path)
            if mod_spec is None or mod_spec.loader is None:
                continue
            module = importlib.util.module_from_spec(mod_spec)
            try:
                mod_spec.loader.exec_module(module)
            except Exception:  # noqa: BLE001 - a broken copy: try the next way
                continue
            return module
    try:
        from ompl import _benchmark_statistics as module  # type: ignore[import-not-found]

        return module
    except Exception:  # noqa: BLE001
        return None


def _statistics_script() -> Optional[str]:
    """The ``ompl_benchmark_statistics`` executable (next to this Python, else on PATH)."""
    here = os.path.join(os.path.dirname(sys.executable), "ompl_benchmark_statistics")
    if os.path.isfile(here) and os.access(here, os.X_OK):
        return here
    return shutil.which("ompl_benchmark_statistics")


def _check_log(path: str) -> None:
    """A readable text file that starts like an OMPL benchmark log (an ``Experiment NAME`` line near the top)."""
    expected = "an OMPL benchmark log (from cablenav_benchmark)"
    if not os.path.exists(path):
        raise _input_error(f"{path}: no such file (expected {expected})")
    if os.path.isdir(path):
        raise _input_error(f"{path}: is a directory (expected {expected})")
    try:
        with open(path, encoding="utf-8", errors="strict") as f:
            head = [f.readline() for _ in range(3)]
    except UnicodeDecodeError as e:
        raise _input_error(f"{path}: not text ({e.reason}); expected {expected}") from None
    except OSError as e:
        raise _input_error(f"{path}: cannot read the file ({e.strerror}); expected {expected}") from None
    if not any(line.startswith("Experiment ") for line in head):
        first = head[0].strip()
        got = f"the first line {first[:60]!r}" if first else "an empty first line" if any(head) else "an empty file"
        raise _input_error(f"{path}: expected {expected} (a line 'Experiment NAME' at the top), got {got}")


def _quiet_call(fn, *args) -> Optional[str]:
    """Call OMPL's script function with its progress prints swallowed; the error message, or None.

    Its connections are never closed explicitly: their ResourceWarning (newer Pythons) is silenced here, and
    the exception is dropped inside the block so that its frames (and the connection) die in it."""
    error = None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResourceWarning)
        try:
            with contextlib.redirect_stdout(io.StringIO()):
                fn(*args)
        except Exception as e:  # noqa: BLE001 - OMPL's parser raises bare Exceptions, IndexError, ValueError
            error = f"{type(e).__name__}: {e}" if str(e) else type(e).__name__
        if error is not None:
            gc.collect()  # the failed call's connection (in the traceback's frames): closed here, quietly
    return error


def make_database(logs: Sequence[PathLike], db: PathLike) -> str:
    """Build (or overwrite) the Planner Arena SQLite database ``db`` from OMPL benchmark logs with OMPL's own
    ``ompl_benchmark_statistics`` code (the views for the best planner configurations included); returns the
    database path. The database is written to a temporary file first: a bad log leaves ``db`` untouched.

    Raises InputError for a missing, unreadable or malformed log, naming the file."""
    logs = [os.fspath(p) for p in ([logs] if isinstance(logs, (str, os.PathLike)) else logs)]
    db = os.fspath(db)
    if not logs:
        raise _input_error(f"{db}: no benchmark logs given (expected one or more OMPL benchmark .log files)")
    for log in logs:
        _check_log(log)
    if os.path.isdir(db):
        raise _input_error(f"{db}: is a directory (expected the file name of the SQLite database to write)")
    folder = os.path.dirname(os.path.abspath(db))
    os.makedirs(folder, exist_ok=True)
    tmp = os.path.join(folder, f".{os.path.basename(db)}.{os.getpid()}.tmp")
    if os.path.exists(tmp):
        os.remove(tmp)
    try:
        stats = _load_ompl_statistics()
        if stats is not None:
            for log in logs:
                error = _quiet_call(stats.readBenchmarkLog, tmp, [log], False)
                if error is not None:
                    raise _input_error(f"{log}: not a valid OMPL benchmark log ({error})")
            error = _quiet_call(stats.computeViews, tmp, False)
            if error is not None:
                raise _input_error(f"{db}: cannot compute the Planner Arena views ({error})")
        else:
            script = _statistics_script()
            if script is None:
                raise _input_error(
                    f"{db}: cannot convert the logs: OMPL's benchmark statistics script is missing "
                    "(expected the PyPI package 'ompl', e.g. pip install ompl)"
                )
            for log in logs:  # one call per log: the error names the log
                p = subprocess.run([script, "-a", "-d", tmp, log], capture_output=True, text=True)
                if p.returncode != 0:
                    last = (p.stderr.strip().splitlines() or [f"exit code {p.returncode}"])[-1]
                    raise _input_error(f"{log}: not a valid OMPL benchmark log ({last})")
            subprocess.run([script, "-v", "-d", tmp], capture_output=True, text=True, check=False)
        os.replace(tmp, db)
    finally:
        for leftover in (tmp, tmp + "-journal", tmp + "-wal", tmp + "-shm"):
            if os.path.exists(leftover):
                os.remove(leftover)
    return db


@dataclass
class Run:
    """One run of one planner, as recorded in the database."""

    planner: str  # our spec, e.g. "rrtconnect:atlas" (OMPL's "geometric_" prefix dropped)
    space: Optional[str]
    time: Optional[float]  # s
    exact: bool  # an exact solution
    verified: Optional[bool]  # the raw path passed cablenav's verifier (None: not recorded)
    infeasible: bool  # the continuation planner proved that no path exists
    status: Optional[str]  # "Exact solution", "Approximate solution", "Timeout", "Infeasible", ...
    charts: Optional[float] = None
    length: Optional[float] = None  # pose path length, the problem's cost metric
    min_margin: Optional[float] = None
    violations: Optional[float] = None
    time_limit: Optional[float] = None

    @property
    def outcome(self) -> str:
        """verified, false, unverified (an exact solution, no verifier record), infeasible or failed."""
        if self.exact:
            if self.verified is None:
                return "unverified"
            return "verified" if self.verified else "false"
        return "infeasible" if self.infeasible else "failed"


@dataclass
class ProblemData:
    """The runs of one problem (all its spaces), grouped by planner in a fixed order."""

    name: str
    runs: Dict[str, List[Run]] = field(default_factory=dict)  # planner -> runs
    spaces: List[str] = field(default_factory=list)
    time_limits: List[float] = field(default_factory=list)
    experiments: List[Dict[str, Any]] = field(default_factory=list)

    @property
    def planners(self) -> List[str]:
        return list(self.runs)

    @property
    def runs_per_planner(self) -> Optional[int]:
        counts = {len(r) for r in self.runs.values()}
        return counts.pop() if len(counts) == 1 else None


@dataclass
class Benchmark:
    """What :func:`load_database` reads: problems (sorted by name), experiments, OMPL versions, machines."""

    path: str
    problems: Dict[str, ProblemData]
    experiments: List[Dict[str, Any]]
    versions: List[str]
    machines: List[Tuple[str, str]]  # (hostname, short description of the CPU)
    planners: List[str]  # every planner of the database, ordered (for colours)
    cpuinfo: Optional[str] = None

    @property
    def run_count(self) -> int:
        return sum(len(r) for p in self.problems.values() for r in p.runs.values())


def _planner_label(name: str) -> str:
    return re.sub(r"^(geometric|control)_", "", str(name))


def _planner_order(name: str) -> Tuple[int, str]:
    # the continuation planners first, then the OMPL planners by name (so by space)
    return (0 if ":" not in name else 1, name)


def _experiment_problem(exp: Mapping[str, Any]) -> str:
    """The ``problem`` experiment property; else the experiment name before " [space]"."""
    problem = exp.get("problem")
    if problem not in (None, ""):
        return str(problem)
    name = str(exp.get("name") or "").strip()
    # note: OMPL's script keeps only the last word of the "Experiment" line, e.g. "[atlas]"
    base = name.split(" [")[0].strip() if " [" in name else name
    if not base or base.startswith("["):
        return f"experiment {exp.get('id')}"
    return base


def _experiment_space(exp: Mapping[str, Any]) -> Optional[str]:
    space = exp.get("space")
    if space not in (None, ""):
        return str(space)
    m = re.search(r"\[([^\]]+)\]\s*$", str(exp.get("name") or ""))
    return m.group(1) if m else None


def _cpu_summary(cpuinfo: Optional[str]) -> str:
    """'Intel(R) Xeon(R) Processor, 2 CPUs, x86_64' from lscpu (or /proc/cpuinfo) text."""
    if not cpuinfo:
        return "CPU not recorded"
    fields: Dict[str, str] = {}
    for line in cpuinfo.splitlines():
        if ":" in line:
            key, _, value = line.partition(":")
            fields.setdefault(key.strip().lower(), value.strip())
    model = fields.get("model name") or fields.get("cpu") or "unknown CPU"
    parts = [model]
    cpus = fields.get("cpu(s)")
    if cpus is None and "processor" in fields:
        cpus = str(sum(1 for line in cpuinfo.splitlines() if line.lower().startswith("processor")))
    if cpus:
        parts.append(f"{cpus} CPU{'s' if cpus != '1' else ''}")
    mhz = fields.get("cpu max mhz") or fields.get("cpu mhz")
    if mhz:
        try:
            parts.append(f"{float(mhz) / 1000:.2f} GHz")
        except ValueError:
            pass
    if fields.get("architecture"):
        parts.append(fields["architecture"])
    return ", ".join(parts)


def _open_database(db: str) -> sqlite3.Connection:
    expected = "a Planner Arena SQLite database (made with 'ompl_benchmark_statistics' or make_database)"
    if not os.path.exists(db):
        raise _input_error(f"{db}: no such file (expected {expected})")
    if os.path.isdir(db):
        raise _input_error(f"{db}: is a directory (expected {expected})")
    try:
        with open(db, "rb") as f:
            magic = f.read(16)
    except OSError as e:
        raise _input_error(f"{db}: cannot read the file ({e.strerror}); expected {expected}") from None
    if magic != b"SQLite format 3\x00":
        what = "an empty file" if not magic else "not an SQLite database"
        raise _input_error(f"{db}: {what} (expected {expected})")
    try:
        conn = sqlite3.connect(Path(db).resolve().as_uri() + "?mode=ro", uri=True)
        tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type IN ('table', 'view')")}
    except sqlite3.Error as e:
        with contextlib.suppress(Exception):
            conn.close()
        raise _input_error(f"{db}: cannot read the SQLite database ({e}); expected {expected}") from None
    missing = [t for t in ("experiments", "plannerConfigs", "runs") if t not in tables]
    if missing:
        conn.close()
        raise _input_error(f"{db}: no table {', '.join(missing)} in this SQLite database (expected {expected})")
    return conn


def _columns(conn: sqlite3.Connection, table: str) -> List[str]:
    return [r[1] for r in conn.execute(f"PRAGMA table_info({table})")]


def _float(v: Any) -> Optional[float]:
    if v is None:
        return None
    try:
        x = float(v)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def _bool(v: Any) -> Optional[bool]:
    if v is None:
        return None
    if isinstance(v, str):
        s = v.strip().lower()
        if s in ("1", "true", "t", "yes"):
            return True
        if s in ("0", "false", "f", "no", ""):
            return False
        return None
    return bool(v)


def load_database(db: PathLike) -> Benchmark:
    """Read a Planner Arena database into per-problem runs. Missing cablenav columns (a plain OMPL database)
    read as NULL. Raises InputError when ``db`` is no such database or holds no runs."""
    db = os.fspath(db)
    conn = _open_database(db)
    try:
        conn.row_factory = sqlite3.Row
        try:
            experiments = [dict(r) for r in conn.execute("SELECT * FROM experiments ORDER BY id")]
            have = set(_columns(conn, "runs"))
            wanted = {
                "time": "time",
                "solved": "solved",
                "approximate_solution": "approximate_solution",
                "verified": "verified",
                "planner_status": "planner_status",
                "status": "status",
                "charts": "charts",
                "pose_path_length": "pose_path_length",
                "min_margin": "min_margin",
                "violations": "violations",
            }
            select = ", ".join(
                (f"runs.{col} AS {alias}" if col in have else f"NULL AS {alias}") for alias, col in wanted.items()
            )
            rows = list(
                conn.execute(
                    f"SELECT runs.experimentid AS experimentid, plannerConfigs.name AS planner, {select} "
                    "FROM runs JOIN plannerConfigs ON plannerConfigs.id = runs.plannerid ORDER BY runs.id"
                )
            )
            enums = {}
            if "enums" in {r[0] for r in conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}:
                enums = {r["value"]: r["description"] for r in conn.execute("SELECT * FROM enums WHERE name='status'")}
        except sqlite3.Error as e:
            raise _input_error(
                f"{db}: cannot read the benchmark tables ({e}); expected a Planner Arena database"
            ) from None
    finally:
        conn.close()
    if not rows:
        raise _input_error(f"{db}: no runs in this database (expected benchmark runs; was it made from empty logs?)")

    by_id = {e["id"]: e for e in experiments}
    problems: Dict[str, ProblemData] = {}
    for exp in experiments:
        name = _experiment_problem(exp)
        pd = problems.setdefault(name, ProblemData(name))
        pd.experiments.append(exp)
        space = _experiment_space(exp)
        if space is not None and space not in pd.spaces:
            pd.spaces.append(space)
        limit = _float(exp.get("timelimit"))
        if limit is not None and limit > 0 and limit not in pd.time_limits:
            pd.time_limits.append(limit)
    grouped: Dict[str, Dict[str, List[Run]]] = {}
    for r in rows:
        exp = by_id.get(r["experimentid"], {"id": r["experimentid"], "name": ""})
        problem = _experiment_problem(exp)
        if problem not in problems:
            problems[problem] = ProblemData(problem)
        planner = _planner_label(r["planner"])
        status = r["planner_status"]
        if status is None and r["status"] is not None:
            status = enums.get(r["status"])
        status = None if status is None else str(status)
        solved = bool(_bool(r["solved"]))
        exact = solved and not _bool(r["approximate_solution"])
        verified = _bool(r["verified"])
        run = Run(
            planner=planner,
            space=_experiment_space(exp),
            time=_float(r["time"]),
            exact=exact,
            verified=(bool(verified) and exact) if verified is not None else None,
            infeasible=status == "Infeasible",
            status=status,
            charts=_float(r["charts"]),
            length=_float(r["pose_path_length"]),
            min_margin=_float(r["min_margin"]),
            violations=_float(r["violations"]),
            time_limit=_float(exp.get("timelimit")),
        )
        grouped.setdefault(problem, {}).setdefault(planner, []).append(run)
    for name, planners in grouped.items():
        problems[name].runs = {p: planners[p] for p in sorted(planners, key=_planner_order)}
    problems = {k: problems[k] for k in sorted(problems) if problems[k].runs}
    for pd in problems.values():
        pd.time_limits.sort()

    versions = sorted({str(e["version"]) for e in experiments if e.get("version")})
    machines = []
    for e in experiments:
        m = (str(e.get("hostname") or "unknown host"), _cpu_summary(e.get("cpuinfo")))
        if m not in machines:
            machines.append(m)
    planners = sorted({p for pd in problems.values() for p in pd.runs}, key=_planner_order)
    cpuinfo = next((e["cpuinfo"] for e in experiments if e.get("cpuinfo")), None)
    return Benchmark(db, problems, experiments, versions, machines, planners, cpuinfo)


# ------------------------------------------------------------------------------------------------ numbers


def _median(values: Sequence[Optional[float]]) -> Optional[float]:
    xs = [v for v in values if v is not None]
    return float(statistics.median(xs)) if xs else None


def _pct(k: int, n: int) -> Optional[float]:
    return 100.0 * k / n if n else None


def summarize_planner(runs: Sequence[Run]) -> Dict[str, Any]:
    """The table row of one planner on one problem.

    solved = exact solutions; verified = solved and accepted by the path verifier; false_paths = solved and
    rejected; infeasible = proofs that no path exists. Times over all runs; the pose path length over the
    verified paths; the min margin over all exact solutions (negative: the path leaves the feasible set)."""
    n = len(runs)
    solved = sum(r.exact for r in runs)
    recorded = [r for r in runs if r.verified is not None]
    verified = sum(bool(r.verified) for r in runs)
    false_paths = sum(r.exact and r.verified is False for r in runs)
    infeasible = sum(r.infeasible for r in runs)
    times = [r.time for r in runs if r.time is not None]
    return {
        "runs": n,
        "spaces": sorted({r.space for r in runs if r.space}),
        "solved": solved,
        "solved_pct": _pct(solved, n),
        "verified": verified if recorded else None,
        "verified_pct": _pct(verified, n) if recorded else None,
        "false_paths": false_paths,
        "infeasible": infeasible,
        "infeasible_pct": _pct(infeasible, n),
        "failed": sum(r.outcome == "failed" for r in runs),
        "median_time": _median(times),
        "max_time": max(times) if times else None,
        "median_charts": _median([r.charts for r in runs]),
        "median_length": _median([r.length for r in runs if r.verified]),
        "median_min_margin": _median([r.min_margin for r in runs if r.exact]),
        "time_limit": max((r.time_limit for r in runs if r.time_limit is not None), default=None),
    }


# ----------------------------------------------------------------------------------------------- figures


def _figure(n_planners: int, height: float = 4.6):
    from matplotlib.figure import Figure

    return Figure(figsize=(max(7.6, 1.3 * n_planners + 4.2), height), layout="constrained")


def _planner_colour(planner: str, palette: Optional[Sequence[str]]) -> str:
    order = list(palette) if palette else []
    i = order.index(planner) if planner in order else sum(map(ord, planner))
    return PLANNER_COLOURS[i % len(PLANNER_COLOURS)]


def _spread(k: int, width: float = 0.36) -> List[float]:
    """Deterministic horizontal offsets for k markers within a box."""
    if k <= 1:
        return [0.0] * k
    return [-width / 2 + width * i / (k - 1) for i in range(k)]


def _planner_ticks(ax, labels: Sequence[str]) -> None:
    positions = list(range(1, len(labels) + 1))
    ax.set_xticks(positions, labels)
    ax.set_xlim(0.4, len(labels) + 0.6)
    if len(labels) > 3 or max((len(s) for s in labels), default=0) > 14:
        for t in ax.get_xticklabels():
            t.set_rotation(18)
            t.set_horizontalalignment("right")
            t.set_rotation_mode("anchor")
    ax.set_xlabel("planner")


def _boxes(ax, data: Sequence[Sequence[float]], planners: Sequence[str], palette) -> None:
    positions = list(range(1, len(data) + 1))
    bp = ax.boxplot(
        data,
        positions=positions,
        widths=0.55,
        patch_artist=True,
        showfliers=False,  # the runs are drawn as markers
        medianprops={"color": "black", "linewidth": 1.6},
        whiskerprops={"color": "0.35"},
        capprops={"color": "0.35"},
        boxprops={"edgecolor": "0.25"},
    )
    for patch, planner in zip(bp["boxes"], planners):
        patch.set_facecolor(_planner_colour(planner, palette))
        patch.set_alpha(0.45)


def _outcome_markers(ax, groups: Sequence[Sequence[Run]], values, used: set) -> None:
    for x, runs in enumerate(groups, start=1):
        pts = [(r, values(r)) for r in runs if values(r) is not None]
        for dx, (r, y) in zip(_spread(len(pts)), pts):
            colour, marker, _ = OUTCOMES[r.outcome]
            ax.scatter([x + dx], [y], s=30, c=colour, marker=marker, zorder=3, edgecolors="white", linewidths=0.5)
            used.add(r.outcome)


def _outcome_legend(ax, used: set, extra=()) -> None:
    from matplotlib.lines import Line2D

    handles = [
        Line2D(
            [], [], linestyle="none", marker=OUTCOMES[k][1], color=OUTCOMES[k][0], markersize=6.5, label=OUTCOMES[k][2]
        )
        for k in OUTCOMES
        if k in used
    ]
    handles.extend(extra)
    if handles:
        ax.legend(
            handles=handles,
            loc="upper left",
            bbox_to_anchor=(1.01, 1.0),
            borderaxespad=0.0,
            fontsize=8.5,
            frameon=False,
            title="runs",
            title_fontsize=9,
        )


def _use_log_scale(values: Sequence[float]) -> bool:
    """Log scale when the positive values span more than two decades."""
    xs = [v for v in values if v is not None and v > 0]
    return bool(xs) and max(xs) / min(xs) > 100.0


def _runs_caption(pd: ProblemData) -> str:
    n = pd.runs_per_planner
    runs = f"{n} run{'s' if n != 1 else ''} per planner" if n is not None else "runs per planner vary"
    limits = ", ".join(f"{_fmt(t)} s" for t in pd.time_limits)
    return runs + (f", time limit {limits}" if limits else "")


def time_figure(pd: ProblemData, palette: Optional[Sequence[str]] = None):
    """Planning time per planner: box plots (median, quartiles, whiskers at 1.5 IQR), every run a marker in the
    colour of its outcome, the time limit dashed; log scale when the times span more than two decades."""
    from matplotlib.lines import Line2D
    from matplotlib.ticker import LogLocator

    planners = pd.planners
    fig = _figure(len(planners))
    ax = fig.add_subplot()
    groups = [pd.runs[p] for p in planners]
    data = [[max(r.time, 1e-6) for r in runs if r.time is not None] for runs in groups]
    shown = [t for d in data for t in d] + list(pd.time_limits)
    log = _use_log_scale(shown)
    if log:
        ax.set_yscale("log")
    _boxes(ax, data, planners, palette)
    used: set = set()
    _outcome_markers(ax, groups, lambda r: None if r.time is None else max(r.time, 1e-6), used)
    extra = []
    for limit in pd.time_limits:
        ax.axhline(limit, color="0.3", linestyle="--", linewidth=1.2, zorder=1)
    if pd.time_limits:
        extra.append(
            Line2D(
                [],
                [],
                color="0.3",
                linestyle="--",
                linewidth=1.2,
                label="time limit (" + ", ".join(f"{_fmt(t)} s" for t in pd.time_limits) + ")",
            )
        )
    if log:
        lo, hi = min(shown), max(shown)
        ax.set_ylim(lo / 2.0, hi * 2.0)
        ax.yaxis.set_major_locator(LogLocator(base=10))
        ax.grid(True, which="major", axis="y", alpha=0.35)
        ax.grid(True, which="minor", axis="y", alpha=0.12)
    else:
        top = max(shown) if shown else 1.0
        ax.set_ylim(0, top * 1.08 if top > 0 else 1.0)
        ax.grid(True, axis="y", alpha=0.35)
    ax.set_axisbelow(True)
    _planner_ticks(ax, planners)
    ax.set_ylabel("planning time (s)" + (", log scale" if log else ""))
    ax.set_title(f"{pd.name}: planning time\n{_runs_caption(pd)}", fontsize=11)
    _outcome_legend(ax, used, extra)
    return fig


def success_figure(pd: ProblemData):
    """Grouped bars per planner: solved % (exact solutions; the false paths, solved but rejected by the verifier,
    are its red hatched top, counted above in red), verified %, and proved infeasible % where any."""
    from matplotlib.patches import Patch

    planners = pd.planners
    rows = [summarize_planner(pd.runs[p]) for p in planners]
    any_infeasible = any(r["infeasible"] for r in rows)
    bars = ["solved", "verified"] + (["infeasible"] if any_infeasible else [])
    width = 0.8 / len(bars)
    fig = _figure(len(planners), height=4.4)
    ax = fig.add_subplot()
    for x, row in enumerate(rows, start=1):
        n = row["runs"] or 1
        offsets = [x - 0.4 + width * (i + 0.5) for i in range(len(bars))]
        ok_pct = 100.0 * (row["solved"] - row["false_paths"]) / n
        false_pct = 100.0 * row["false_paths"] / n
        # solved: verified-or-unverified part solid, false paths hatched red on top
        xs = offsets[0]
        ax.bar(xs, ok_pct, width * 0.92, color=SOLVED_COLOUR, edgecolor="white", linewidth=0.5)
        if false_pct > 0:
            ax.bar(
                xs,
                false_pct,
                width * 0.92,
                bottom=ok_pct,
                facecolor="#fbe3e3",
                edgecolor=FALSE_COLOUR,
                hatch="////",
                linewidth=1.0,
            )
        values = {"solved": row["solved_pct"], "verified": row["verified_pct"], "infeasible": row["infeasible_pct"]}
        colours = {"verified": VERIFIED_COLOUR, "infeasible": INFEASIBLE_COLOUR}
        for name, xb in zip(bars, offsets):
            v = values[name]
            if name != "solved" and v is not None:
                ax.bar(xb, v, width * 0.92, color=colours[name], edgecolor="white", linewidth=0.5)
            label = "n/a" if v is None else f"{v:.0f}"
            colour = FALSE_COLOUR if name == "solved" and false_pct > 0 else colours.get(name, SOLVED_COLOUR)
            ax.text(xb, (v or 0) + 1.5, label, ha="center", va="bottom", fontsize=8, color=colour, fontweight="bold")
        if row["false_paths"]:
            k = row["false_paths"]
            ax.text(
                x,
                112,
                f"{k} false path{'s' if k != 1 else ''}",
                ha="center",
                va="center",
                fontsize=9,
                color=FALSE_COLOUR,
                fontweight="bold",
            )
    ax.set_ylim(0, 120)
    ax.set_yticks(range(0, 101, 20))
    ax.axhline(100, color="0.6", linewidth=0.8, zorder=0)
    ax.grid(True, axis="y", alpha=0.35)
    ax.set_axisbelow(True)
    _planner_ticks(ax, planners)
    ax.set_ylabel("share of runs (%)")
    ax.set_title(f"{pd.name}: success\n{_runs_caption(pd)}", fontsize=11)
    any_false = any(r["false_paths"] for r in rows)
    handles = [Patch(facecolor=SOLVED_COLOUR, label="solved (exact solution)")]
    if any_false:
        handles.append(
            Patch(
                facecolor="#fbe3e3",
                edgecolor=FALSE_COLOUR,
                hatch="////",
                label="  of which false paths\n  (rejected by the verifier)",
            )
        )
    handles.append(Patch(facecolor=VERIFIED_COLOUR, label="verified (solved and\naccepted by the verifier)"))
    if any_infeasible:
        handles.append(Patch(facecolor=INFEASIBLE_COLOUR, label="proved infeasible"))
    if not any_false:
        handles.append(Patch(facecolor="none", edgecolor="none", label="no false paths"))
    ax.legend(
        handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=8.5, frameon=False
    )
    return fig


def length_figure(pd: ProblemData, palette: Optional[Sequence[str]] = None):
    """Pose path length (the problem's cost metric) of the verified paths per planner; planners without any
    verified path are left out; "no verified path" when no planner has one."""
    planners = [p for p in pd.planners if any(r.verified and r.length is not None for r in pd.runs[p])]
    fig = _figure(max(len(planners), 3))
    ax = fig.add_subplot()
    ax.set_title(f"{pd.name}: pose path length of the verified paths\n{_runs_caption(pd)}", fontsize=11)
    ax.set_ylabel("pose path length (problem's cost metric)")
    if not planners:
        ax.text(
            0.5, 0.5, "no verified path", transform=ax.transAxes, ha="center", va="center", fontsize=14, color="0.35"
        )
        missing = ", ".join(pd.planners)
        ax.text(
            0.5,
            0.38,
            f"(planners: {missing})",
            transform=ax.transAxes,
            ha="center",
            va="center",
            fontsize=8.5,
            color="0.45",
            wrap=True,
        )
        ax.set_xticks([])
        ax.set_yticks([])
        return fig
    groups = [[r for r in pd.runs[p] if r.verified and r.length is not None] for p in planners]
    data = [[r.length for r in g] for g in groups]
    _boxes(ax, data, planners, palette)
    used: set = set()
    _outcome_markers(ax, groups, lambda r: r.length, used)
    lo = min(min(d) for d in data)
    hi = max(max(d) for d in data)
    pad = 0.08 * (hi - lo) if hi > lo else 0.1 * max(abs(hi), 1e-9)
    ax.set_ylim(max(0.0, lo - pad), hi + pad)
    ax.grid(True, axis="y", alpha=0.35)
    ax.set_axisbelow(True)
    _planner_ticks(ax, planners)
    skipped = [p for p in pd.planners if p not in planners]
    if skipped:
        ax.annotate(
            "no verified path: " + ", ".join(skipped),
            xy=(1.0, 1.0),
            xycoords="axes fraction",
            xytext=(-4, -4),
            textcoords="offset points",
            ha="right",
            va="top",
            fontsize=8,
            color="0.4",
        )
    return fig


def _save(fig, path: str) -> str:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=DPI)
    return path


# ------------------------------------------------------------------------------------------------ Markdown


def _fmt(x: Optional[float]) -> str:
    """Three significant digits without exponents in [1e-4, 1e6): 0.00113, 0.151, 4.91, 10.1, 1756."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    x = float(x)
    if x == 0:
        return "0"
    if x.is_integer() and abs(x) < 1e6:
        return str(int(x))
    a = abs(x)
    if a >= 1e6 or a < 1e-4:
        return f"{x:.2e}"
    if a >= 100:
        return f"{x:.0f}"
    return f"{x:.3g}"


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


# ---------------------------------------------------------------------------------------------------- CLI


def add_report_arguments(parser) -> None:
    """Add the ``report`` arguments to an argparse parser: DB, --output DIR, --paper (and run=run_report)."""
    parser.add_argument(
        "db", metavar="DB", help="Planner Arena SQLite database (ompl_benchmark_statistics LOG... -d DB)"
    )
    parser.add_argument(
        "--output",
        "-o",
        metavar="DIR",
        default=None,
        help="folder for report.md and the figures (default: the DB's folder/report)",
    )
    parser.add_argument(
        "--paper",
        action="store_true",
        help="add the paper's Table 1 (and the reference C implementation) beside our atlas-gbf/atlas-astar times",
    )
    parser.set_defaults(run=run_report)


def run_report(args) -> int:
    """Write the report of ``args.db`` into ``args.output`` (default: the DB's folder / "report"), print the
    paths written; 0. Bad input raises InputError."""
    db = os.fspath(args.db)
    output = getattr(args, "output", None) or os.path.join(os.path.dirname(os.path.abspath(db)), "report")
    paper = PAPER_TABLE1 if getattr(args, "paper", False) else None
    summary = report(db, output, paper)
    for path in summary.files:
        print(path)
    return 0
