"""Benchmark report data: OMPL benchmark logs -> a Planner Arena SQLite database (:func:`make_database`, with
OMPL's own ``ompl_benchmark_statistics`` code), the database -> runs per problem and planner
(:func:`load_database`), and the numbers of one planner's table row (:func:`summarize_planner`)."""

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

PathLike = Union[str, "os.PathLike[str]"]


# -------------------------------------------------------------------------------------------------- errors


def _input_error(message: str) -> Exception:
    """cablenav.InputError (a ValueError) with a one-line message; ValueError when loaded standalone."""
    try:
        from .. import InputError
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


def _check_file(path: str, expected: str) -> None:
    """InputError unless ``path`` is an existing file (``expected``: what it should be, for the message)."""
    if not os.path.exists(path):
        raise _input_error(f"{path}: no such file (expected {expected})")
    if os.path.isdir(path):
        raise _input_error(f"{path}: is a directory (expected {expected})")


def _check_log(path: str) -> None:
    """A readable text file that starts like an OMPL benchmark log (an ``Experiment NAME`` line near the top)."""
    expected = "an OMPL benchmark log (from cablenav_benchmark)"
    _check_file(path, expected)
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
    _check_file(db, expected)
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
    rejected; infeasible = proofs that no path exists; overran = runs the watchdog abandoned (planner status
    "Overrun": still in the planner past the time limit and the overrun limit). Times over all runs; the pose path length over the
    verified paths; the min margin over all exact solutions (negative: the path leaves the feasible set)."""
    n = len(runs)
    solved = sum(r.exact for r in runs)
    recorded = [r for r in runs if r.verified is not None]
    verified = sum(bool(r.verified) for r in runs)
    false_paths = sum(r.exact and r.verified is False for r in runs)
    infeasible = sum(r.infeasible for r in runs)
    overran = sum(r.status == "Overrun" for r in runs)  # abandoned by the benchmark's watchdog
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
        "overran": overran,
        "failed": sum(r.outcome == "failed" for r in runs),
        "median_time": _median(times),
        "max_time": max(times) if times else None,
        "median_charts": _median([r.charts for r in runs]),
        "median_length": _median([r.length for r in runs if r.verified]),
        "median_min_margin": _median([r.min_margin for r in runs if r.exact]),
        "time_limit": max((r.time_limit for r in runs if r.time_limit is not None), default=None),
    }


# ------------------------------------------------------------------------------------- numbers as text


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


def _runs_caption(pd: ProblemData) -> str:
    n = pd.runs_per_planner
    runs = f"{n} run{'s' if n != 1 else ''} per planner" if n is not None else "runs per planner vary"
    limits = ", ".join(f"{_fmt(t)} s" for t in pd.time_limits)
    return runs + (f", time limit {limits}" if limits else "")
