"""The benchmark pipeline end to end: `cablenav bench` (C++ runner, OMPL logs) -> Planner Arena database (OMPL's
ompl_benchmark_statistics) -> figures and Markdown table. Checks the pipeline, not the timings."""

import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TABLE1 = ROOT / "benchmarks" / "table1"


def run_cli(*args, timeout=600):
    return subprocess.run(
        [sys.executable, "-m", "cablenav", *map(str, args)], capture_output=True, text=True, timeout=timeout
    )


def test_quick_table1_rows_log_db_plots_table(tmp_path):
    # the quick variant of two rows of Table 1 (one with a path, the no-path query), every planner of the table
    out = tmp_path / "logs"
    db = tmp_path / "bench.db"
    rep = tmp_path / "report"
    r = run_cli(
        "bench",
        TABLE1 / "robot1_qs2_qg.cfg",
        TABLE1 / "robot1_nopath.cfg",
        "--output", out, "--run-count", 2, "--time-limit", 1,
        "--db", db, "--report", rep, "--paper",
    )
    assert r.returncode == 0, r.stderr
    progress = [line for line in r.stdout.splitlines() if line.startswith("[")]
    assert len(progress) == 2 * 2 * 10  # rows x runs x planners, one line per run
    logs = sorted(out.glob("*.log"))
    assert {p.name for p in logs} >= {"robot1_qs2_qg_atlas.log", "robot1_nopath_pointwise-naive.log"}
    first = logs[0].read_text().splitlines()[0]
    assert first.startswith("OMPL version 1.5.2+cablenav.")

    con = sqlite3.connect(db)
    cols = {row[1] for row in con.execute("PRAGMA table_info(runs)")}
    assert {"verified", "min_margin", "violations", "pose_path_length", "charts", "planner_status"} <= cols
    planners = {row[0] for row in con.execute("SELECT name FROM plannerConfigs")}
    assert any("atlas-astar" in p for p in planners) and any("pointwise-naive" in p for p in planners)
    # the continuation planner never returns a path the verifier rejects
    bad = con.execute(
        "SELECT COUNT(*) FROM runs JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id "
        "WHERE plannerConfigs.name LIKE '%atlas-%star%' AND runs.solved = 1 AND runs.verified = 0"
    ).fetchone()[0]
    assert bad == 0
    con.close()

    md = (rep / "report.md").read_text()
    assert "robot1_qs2_qg" in md and "robot1_nopath" in md
    assert "rrtconnect:pointwise-naive" in md
    pngs = list(rep.glob("*.png"))
    assert len(pngs) >= 6
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs)


@pytest.mark.parametrize(
    "content, fragment",
    [
        ("[benchmark]\nproblem = nosuch.cfg\n[planner]\natlas-astar =\n", "nosuch.cfg"),
        ("[benchmark]\nproblem = ../problems/robot1_qs_qg.cfg\n", "no planners"),
        ("[benchmark]\nproblem = ../problems/robot1_qs_qg.cfg\n[planner]\nfoo:atlas =\n", "unknown planner"),
        ("[benchmark]\nproblem = ../problems/robot1_qs_qg.cfg\nrun_count = two\n[planner]\natlas-astar =\n",
         "run_count"),
    ],
)
def test_bad_benchmark_configs(tmp_path, content, fragment):
    cfg = TABLE1 / f"_test_{tmp_path.name}.cfg"  # beside the shipped ones, so that relative paths resolve
    cfg.write_text(content)
    try:
        r = run_cli("bench", cfg, "--output", tmp_path)
    finally:
        cfg.unlink()
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr
    assert fragment in lines[0]
