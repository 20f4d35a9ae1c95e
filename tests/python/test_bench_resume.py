"""Nothing lost: `cablenav bench` and the C++ runner cablenav_benchmark rewrite each log after every run, so that a
run killed midway (SIGKILL) leaves every finished run on disk, `--resume` runs only the missing runs, and Ctrl-C
(SIGINT) saves the finished runs and exits 130. The logs go through OMPL's ompl_benchmark_statistics."""

from __future__ import annotations

import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cablenav import report
from conftest import PROBLEMS, ROOT

RUNNER = ROOT / "build" / "cpp" / "benchmarks" / "cablenav_benchmark"
RUNS = 4
PLANNERS = ("rrtconnect:pointwise", "rrtconnect:atlas")


def write_config(tmp_path: Path) -> Path:
    """Robot 1's no-path query: the two sampling planners never solve it, so every run takes its time limit."""
    cfg = tmp_path / "resume.cfg"
    cfg.write_text(
        f"[benchmark]\nproblem = {PROBLEMS / 'robot1_nopath.cfg'}\ntime_limit = 0.25\nrun_count = {RUNS}\n"
        "output = logs\n[planner]\n" + "".join(f"{p} =\n" for p in PLANNERS)
    )
    return cfg


def command(runner: str, cfg: Path, *extra: str):
    if runner == "python":
        return [sys.executable, "-m", "cablenav", "bench", str(cfg), *extra]
    return [str(RUNNER), str(cfg), *extra]


def log_runs(log: Path) -> dict:
    """Runs per planner in a log, read as the statistics script reads it (the SQLite database)."""
    db = log.with_suffix(".db")
    if db.exists():
        db.unlink()
    report.make_database([log], db)
    con = sqlite3.connect(db)
    rows = con.execute(
        "SELECT plannerConfigs.name, COUNT(*) FROM runs JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id "
        "GROUP BY plannerConfigs.name"
    ).fetchall()
    times = con.execute("SELECT time FROM runs ORDER BY id").fetchall()
    con.close()
    return {"counts": {name.replace("geometric_", ""): n for name, n in rows}, "times": [t[0] for t in times]}


def finished_runs(log: Path) -> int:
    """Run rows of a log, counted from its text (while the benchmark writes it)."""
    if not log.exists():
        return 0
    n = 0
    for line in log.read_text().splitlines():
        if line.endswith(" runs") and line.split()[0].isdigit() and "per planner" not in line:
            n += int(line.split()[0])
    return n


def start_and_wait(runner: str, cfg: Path, log: Path, at_least: int) -> subprocess.Popen:
    p = subprocess.Popen(command(runner, cfg), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while finished_runs(log) < at_least:
        assert p.poll() is None, p.communicate()
        assert time.monotonic() < deadline, "the benchmark wrote no run"
        time.sleep(0.05)
    return p


RUNNERS = ["python", pytest.param("cpp", marks=pytest.mark.skipif(not RUNNER.exists(), reason="no C++ build"))]


@pytest.mark.parametrize("runner", RUNNERS)
def test_killed_benchmark_resumes_without_redoing_runs(tmp_path, runner):
    cfg = write_config(tmp_path)
    log = tmp_path / "logs" / "robot1_nopath_atlas.log"
    pointwise = tmp_path / "logs" / "robot1_nopath_pointwise.log"
    p = start_and_wait(runner, cfg, pointwise, 2)
    p.kill()  # SIGKILL: no chance to clean up
    p.communicate()
    before = log_runs(pointwise)
    done = before["counts"]["rrtconnect:pointwise"]
    assert 2 <= done <= RUNS
    assert not log.exists() or finished_runs(log) < RUNS  # killed midway

    r = subprocess.run(command(runner, cfg, "--resume"), capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    left = 2 * RUNS - done
    assert f"{done} runs already in the logs, {left} to run" in r.stdout
    assert len([line for line in r.stdout.splitlines() if line.startswith("[")]) == left
    after = log_runs(pointwise)
    assert after["counts"] == {"rrtconnect:pointwise": RUNS}
    assert after["times"][:done] == before["times"][:done]  # the finished runs were kept, not redone
    assert log_runs(log)["counts"] == {"rrtconnect:atlas": RUNS}

    # resuming a complete benchmark runs nothing
    r = subprocess.run(command(runner, cfg, "--resume"), capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and f"{2 * RUNS} runs already in the logs, 0 to run" in r.stdout, r.stdout + r.stderr


@pytest.mark.parametrize("runner", RUNNERS)
def test_ctrl_c_saves_the_finished_runs_and_exits_130(tmp_path, runner):
    cfg = write_config(tmp_path)
    pointwise = tmp_path / "logs" / "robot1_nopath_pointwise.log"
    p = start_and_wait(runner, cfg, pointwise, 1)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 130, (out, err)
    lines = err.splitlines()
    assert len(lines) == 1 and "interrupted" in lines[0] and "--resume" in lines[0], err
    assert "Traceback" not in err
    saved = log_runs(pointwise)["counts"]["rrtconnect:pointwise"]
    assert 1 <= saved < RUNS
    r = subprocess.run(command(runner, cfg, "--resume"), capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert log_runs(pointwise)["counts"] == {"rrtconnect:pointwise": RUNS}


@pytest.mark.parametrize("runner", RUNNERS)
def test_a_run_that_overruns_is_recorded_and_resume_goes_on(tmp_path, runner):
    # an overrun limit of a microsecond: the watchdog abandons the first run whose planner (with OMPL's harness
    # after it) is still going a microsecond past the 0.25 s limit, records it as "Overrun" and ends the process
    # with exit status 3; --resume with the default limit then runs the rest
    cfg = write_config(tmp_path)
    log = tmp_path / "logs" / "robot1_nopath_pointwise.log"
    first = subprocess.run(
        command(runner, cfg, "--overrun-limit", "0.000001"), cwd=tmp_path, capture_output=True, text=True, timeout=300
    )
    assert first.returncode == 3, first.stderr
    last = first.stderr.strip().splitlines()[-1]
    assert "still running" in last and "Overrun" in last and "--resume" in last, first.stderr
    text = log.read_text()
    assert text.count("Overrun") == 1, text[-2000:]
    before = log_runs(log)["counts"]
    assert before.get("rrtconnect:pointwise", 0) >= 1
    again = subprocess.run(command(runner, cfg, "--resume"), cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    after = log_runs(log)["counts"]
    assert after["rrtconnect:pointwise"] == RUNS, after  # the abandoned run counts as one of the RUNS
    assert log.read_text().count("Overrun") == 1
    # the report counts it as a failed run and names it
    db = tmp_path / "overrun.db"
    report.make_database([log], db)
    rep = report.report(db, tmp_path / "report")
    md = next(Path(f) for f in rep.files if str(f).endswith(".md")).read_text()
    assert "abandoned by the benchmark's watchdog" in md and "`rrtconnect:pointwise` (1)" in md, md


@pytest.mark.parametrize("runner", RUNNERS)
def test_a_bad_overrun_limit_is_one_line(tmp_path, runner):
    cfg = write_config(tmp_path)
    r = subprocess.run(command(runner, cfg, "--overrun-limit", "-1"), cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert "--overrun-limit" in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    bad = tmp_path / "bad.cfg"
    bad.write_text(cfg.read_text().replace("[planner]", "overrun_limit = soon\n[planner]"))
    r = subprocess.run(command(runner, bad), cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert "overrun_limit" in r.stderr and "bad.cfg" in r.stderr, r.stderr
