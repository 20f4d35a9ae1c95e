"""cablenav.report: OMPL benchmark logs -> Planner Arena database -> figures and report.md.

The logs in data/ are real logs of build/cpp/benchmarks/cablenav_benchmark (2 runs per planner):
robot1_qs2_qg on the atlas, pointwise and pointwise-naive spaces, and robot1_nopath (no path exists) on the
atlas and pointwise-naive spaces.
"""

from __future__ import annotations

import argparse
import re
import shutil
import sqlite3
import statistics
from contextlib import closing
from pathlib import Path

import pytest

import cablenav

try:
    from cablenav import report as rp
except ImportError:  # an installed copy older than report.py: use the source tree's module (and its _core)
    cablenav.__path__.append(str(Path(__file__).resolve().parents[2] / "python" / "cablenav"))
    from cablenav import report as rp

DATA = Path(__file__).resolve().parent / "data"
LOGS = sorted(str(p) for p in DATA.glob("*.log"))
PROBLEMS_DIR = Path(__file__).resolve().parents[2] / "benchmarks" / "problems"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def db(tmp_path_factory) -> str:
    path = tmp_path_factory.mktemp("bench") / "bench.db"
    assert rp.make_database(LOGS, path) == str(path)
    return str(path)


@pytest.fixture(scope="module")
def written(db, tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    summary = rp.report(db, out, rp.PAPER_TABLE1)
    return out, summary


def db_planner_stats(db):
    """Independent numbers straight from SQL: {(problem, planner): dict}."""
    with closing(sqlite3.connect(db)) as conn:
        rows = conn.execute(
            "SELECT e.problem, p.name, r.solved, r.verified, r.planner_status, r.time, r.pose_path_length "
            "FROM runs r JOIN plannerConfigs p ON p.id = r.plannerid JOIN experiments e ON e.id = r.experimentid"
        ).fetchall()
    out = {}
    for problem, name, solved, verified, status, time, length in rows:
        s = out.setdefault(
            (problem, name.replace("geometric_", "")),
            {"runs": 0, "solved": 0, "verified": 0, "false": 0, "infeasible": 0, "times": [], "lengths": []},
        )
        s["runs"] += 1
        s["solved"] += bool(solved)
        s["verified"] += bool(solved and verified)
        s["false"] += bool(solved and not verified)
        s["infeasible"] += status == "Infeasible"
        s["times"].append(time)
        if solved and verified:
            s["lengths"].append(length)
    return out


def md_tables(text: str):
    """{section title: [first cells of the table rows]} of report.md."""
    tables, section = {}, None
    for line in text.splitlines():
        if line.startswith("## "):
            section = line[3:].strip()
            tables[section] = []
        elif section and line.startswith("| ") and not line.startswith(("| planner ", "| problem ")):
            tables[section].append([c.strip() for c in line.strip("|").split("|")])
    return tables


# ----------------------------------------------------------------------------------------------- database


def test_database_has_the_planner_arena_schema(db):
    with closing(sqlite3.connect(db)) as conn:
        tables = {r[0] for r in conn.execute("SELECT name FROM sqlite_master")}
        assert {"experiments", "plannerConfigs", "runs", "enums", "bestPlannerConfigs"} <= tables
        assert conn.execute("SELECT COUNT(*) FROM experiments").fetchone()[0] == len(LOGS)
        assert conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 16
        cols = {r[1] for r in conn.execute("PRAGMA table_info(runs)")}
        assert {"verified", "min_margin", "violations", "pose_path_length", "charts", "planner_status"} <= cols


def test_make_database_overwrites(db, tmp_path):
    path = tmp_path / "again.db"
    shutil.copy(db, path)
    rp.make_database(LOGS[:1], path)
    with closing(sqlite3.connect(path)) as conn:
        assert conn.execute("SELECT COUNT(*) FROM experiments").fetchone()[0] == 1
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


# ------------------------------------------------------------------------------------------------- report


def test_files_are_pngs_and_report_md(written):
    out, summary = written
    assert set(summary) == {"robot1_nopath", "robot1_qs2_qg"}
    expected = {"report.md"} | {f"{p}_{k}.png" for p in summary for k in ("time", "success", "length")}
    assert {Path(f).name for f in summary.files} == expected
    for name in expected - {"report.md"}:
        data = (out / name).read_bytes()
        assert data[:8] == PNG_MAGIC, name
        width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
        assert width >= 600 and height >= 400, (name, width, height)


def test_report_md_tables_list_every_planner(written, db):
    out, summary = written
    text = (out / "report.md").read_text(encoding="utf-8")
    tables = md_tables(text)
    stats = db_planner_stats(db)
    for problem in ("robot1_nopath", "robot1_qs2_qg"):
        rows = {r[0].strip("`"): r for r in tables[problem]}
        assert set(rows) == {p for (q, p) in stats if q == problem} == set(summary[problem])
        for kind in ("time", "success", "length"):
            assert f"]({problem}_{kind}.png)" in text
    nopath = {r[0].strip("`"): r for r in tables["robot1_nopath"]}
    assert nopath["rrtconnect:pointwise-naive"][2:6] == ["100", "0", "**2**", "0"]
    assert nopath["atlas-astar"][5] == "2"
    assert "`OMPL 1.5.2+cablenav.0.1.0`" in text
    assert "`vm`: Intel(R) Xeon(R) Processor, 2 CPUs" in text
    assert "Table 1 beside the paper" in text


def test_summary_matches_the_database(written, db):
    _, summary = written
    stats = db_planner_stats(db)
    for (problem, planner), s in stats.items():
        row = summary[problem][planner]
        assert row["runs"] == s["runs"]
        assert row["solved"] == s["solved"] and row["solved_pct"] == pytest.approx(100 * s["solved"] / s["runs"])
        assert row["verified"] == s["verified"]
        assert row["verified_pct"] == pytest.approx(100 * s["verified"] / s["runs"])
        assert row["false_paths"] == s["false"] and row["infeasible"] == s["infeasible"]
        assert row["median_time"] == pytest.approx(statistics.median(s["times"]))
        assert row["max_time"] == pytest.approx(max(s["times"]))
        if s["lengths"]:
            assert row["median_length"] == pytest.approx(statistics.median(s["lengths"]))
        else:
            assert row["median_length"] is None
    naive = summary["robot1_nopath"]["rrtconnect:pointwise-naive"]
    assert naive["verified_pct"] == 0 and naive["false_paths"] == 2 and naive["median_min_margin"] < 0
    astar = summary["robot1_nopath"]["atlas-astar"]
    assert astar["infeasible"] == 2 and astar["solved"] == 0 and astar["median_charts"] == 4806
    assert summary["robot1_qs2_qg"]["atlas-astar"]["verified_pct"] == 100
    assert summary["robot1_qs2_qg"]["atlas-astar"]["time_limit"] == 2.0
    assert summary["robot1_nopath"]["rrtconnect:atlas"]["failed"] == 2  # approximate solutions at the limit
    assert summary.versions == ["OMPL 1.5.2+cablenav.0.1.0"]


def test_paper_comparison(written):
    out, summary = written
    text = (out / "report.md").read_text(encoding="utf-8")
    assert "hardware differs" in text
    rows = {r["problem"]: r for r in summary.paper}
    assert set(rp.PAPER_TABLE1) <= set(rows)
    ours = summary["robot1_qs2_qg"]
    qs2 = rows["robot1_qs2_qg"]
    assert qs2["paper_gbf"] == 5 and qs2["paper_astar"] == 9
    assert qs2["paper_ratio_gbf"] == pytest.approx(5 / ours["atlas-gbf"]["median_time"])
    assert qs2["paper_ratio_astar"] == pytest.approx(9 / ours["atlas-astar"]["median_time"])
    nopath = rows["robot1_nopath"]
    assert nopath["paper_astar"] is None and nopath["reference_astar"] == 38.7
    assert nopath["reference_ratio_astar"] == pytest.approx(
        38.7 / summary["robot1_nopath"]["atlas-astar"]["median_time"]
    )
    assert rows["robot2_q2_q3_free"]["paper_astar"] == ">6000" and rows["robot2_q2_q3_free"]["ours_gbf"] is None
    table = {r[0].strip("`"): r for r in md_tables(text)["Table 1 beside the paper"]}
    assert table["robot2_q2_q3_free"][2] == ">6000"
    assert table["robot1_qs_qg"][1:5] == ["29", "62", "10.7", "14.4"]
    assert table["robot1_nopath"][6] == "4.97 (proved infeasible)"


def test_published_tables_name_our_problems():
    names = {p.stem for p in PROBLEMS_DIR.glob("*.cfg")}
    # the geometry cases of issue 12 (obstacles, cable interference) are ours, not the paper's
    geometry = {p.stem for p in PROBLEMS_DIR.glob("*.cfg") if cablenav._core.collision_geometry(cablenav.load_problem(p))}
    assert geometry == {"robot1_box_blocked", "robot1_box_clear", "robot1_box_impossible", "robot1_cable_interference",
                        "robot2_box_blocked"}
    assert set(rp.PAPER_TABLE1) == names - geometry
    assert set(rp.REFERENCE_IMPL) <= names
    assert rp.PAPER_TABLE1["robot1_nopath"] is None
    assert rp.PAPER_TABLE1["robot2_q1_q2"] == {"gbf": 12, "astar": 2}


def test_figures(db):
    bench = rp.load_database(db)
    qs2, nopath = bench.problems["robot1_qs2_qg"], bench.problems["robot1_nopath"]
    assert qs2.planners == [
        "atlas-astar",
        "atlas-gbf",
        "rrtconnect:atlas",
        "rrtconnect:pointwise",
        "rrtconnect:pointwise-naive",
    ]
    ax = rp.time_figure(qs2, bench.planners).axes[0]
    assert ax.get_yscale() == "log"  # 0.35 ms to the 2 s limit
    assert any(tuple(line.get_ydata()) == (2.0, 2.0) and line.get_linestyle() == "--" for line in ax.get_lines())
    assert [t.get_text() for t in ax.get_xticklabels()] == qs2.planners
    assert "robot1_qs2_qg" in ax.get_title() and "(s)" in ax.get_ylabel()
    texts = [t.get_text() for t in rp.success_figure(nopath).axes[0].texts]
    assert "2 false paths" in texts
    ax = rp.length_figure(nopath).axes[0]
    assert "no verified path" in [t.get_text() for t in ax.texts]
    # a linear time axis when the times and the limit stay within two decades
    runs = [rp.Run("atlas-gbf", "atlas", t, True, True, False, "Exact solution", time_limit=10.0) for t in (1, 2, 5)]
    linear = rp.ProblemData("p", {"atlas-gbf": runs}, ["atlas"], [10.0])
    assert rp.time_figure(linear).axes[0].get_yscale() == "linear"


def test_cli_helpers(db, capsys):
    parser = argparse.ArgumentParser()
    rp.add_report_arguments(parser)
    args = parser.parse_args([db])
    assert args.output is None and not args.paper and args.run is rp.run_report
    assert rp.run_report(args) == 0
    out = Path(db).parent / "report"
    printed = capsys.readouterr().out.split()
    assert str(out / "report.md") in printed and len(printed) == 7
    text = (out / "report.md").read_text(encoding="utf-8")
    assert "## robot1_qs2_qg" in text and "Table 1 beside the paper" not in text


def test_cli_paper_flag(db, monkeypatch, capsys):
    calls = []

    def fake_report(db, output, paper_table=None):
        calls.append((db, output, paper_table))
        summary = rp.ReportSummary()
        summary.files = [str(Path(output) / "report.md")]
        return summary

    monkeypatch.setattr(rp, "report", fake_report)
    parser = argparse.ArgumentParser()
    rp.add_report_arguments(parser)
    assert rp.run_report(parser.parse_args([db, "--paper", "-o", "elsewhere"])) == 0
    assert calls == [(db, "elsewhere", rp.PAPER_TABLE1)]
    assert capsys.readouterr().out == str(Path("elsewhere") / "report.md") + "\n"


# ------------------------------------------------------------------------------------------------- errors


def test_bad_logs_raise_input_error(tmp_path):
    target = tmp_path / "out.db"
    missing = tmp_path / "missing.log"
    with pytest.raises(cablenav.InputError, match=re.escape(str(missing)) + ".*no such file"):
        rp.make_database([LOGS[0], str(missing)], target)
    text = tmp_path / "notes.log"
    text.write_text("hello\nworld\n")
    with pytest.raises(cablenav.InputError, match="notes.log: expected an OMPL benchmark log"):
        rp.make_database([text], target)
    with pytest.raises(cablenav.InputError, match="is a directory"):
        rp.make_database([tmp_path], target)
    truncated = tmp_path / "truncated.log"
    truncated.write_text("".join(Path(LOGS[-1]).read_text().splitlines(keepends=True)[:120]))
    with pytest.raises(cablenav.InputError, match="truncated.log: not a valid OMPL benchmark log"):
        rp.make_database([truncated], target)
    with pytest.raises(cablenav.InputError, match="no benchmark logs"):
        rp.make_database([], target)
    assert not target.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["notes.log", "truncated.log"]


def test_bad_databases_raise_input_error(tmp_path, db):
    out = tmp_path / "out"
    with pytest.raises(cablenav.InputError, match="nothing.db: no such file"):
        rp.report(tmp_path / "nothing.db", out)
    not_db = tmp_path / "bench.log"
    shutil.copy(LOGS[0], not_db)
    with pytest.raises(cablenav.InputError, match="bench.log: not an SQLite database"):
        rp.report(not_db, out)
    empty = tmp_path / "empty.db"
    empty.write_bytes(b"")
    with pytest.raises(cablenav.InputError, match="empty.db: an empty file"):
        rp.report(empty, out)
    other = tmp_path / "other.db"
    with closing(sqlite3.connect(other)) as conn:
        conn.execute("CREATE TABLE t (x)")
        conn.commit()
    with pytest.raises(cablenav.InputError, match="other.db: no table experiments, plannerConfigs, runs"):
        rp.report(other, out)
    no_runs = tmp_path / "no_runs.db"
    shutil.copy(db, no_runs)
    with closing(sqlite3.connect(no_runs)) as conn:
        conn.execute("DELETE FROM runs")
        conn.commit()
    with pytest.raises(cablenav.InputError, match="no_runs.db: no runs"):
        rp.report(no_runs, out)
    file_out = tmp_path / "file_out"
    file_out.write_text("")
    with pytest.raises(cablenav.InputError, match="file_out: exists and is not a folder"):
        rp.report(db, file_out)
    parser = argparse.ArgumentParser()
    rp.add_report_arguments(parser)
    with pytest.raises(cablenav.InputError) as e:
        rp.run_report(parser.parse_args([str(not_db), "--paper"]))
    assert "\n" not in str(e.value) and str(not_db) in str(e.value)
    assert not out.exists()
