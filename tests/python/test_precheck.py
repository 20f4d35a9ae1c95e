"""The det J sign certificate (issue 9.4) from Python and the CLI: `cablenav plan` answers Infeasible instantly
for the 2-D, 3-D and 6-D no-path queries with every planner, not for a same-sign query, not with precheck=false;
`cablenav bench --precheck on` records the runs so that OMPL's statistics script reads them."""

from __future__ import annotations

import sqlite3

import pytest

import cablenav
from conftest import PROBLEMS, ROBOT1, ROBOT1_NOPATH, ROOT, assert_one_line_error, parse_json_line

PRECHECK = ROOT / "benchmarks" / "precheck"
SPHERE_3D = PRECHECK / "robot2_sphere_detj.cfg"
FREE_6D = PRECHECK / "robot2_free_detj.cfg"


@pytest.mark.parametrize("path", [ROBOT1_NOPATH, SPHERE_3D, FREE_6D], ids=["2-D", "3-D", "6-D"])
def test_certificate_of_the_no_path_queries(path):
    p = cablenav.load_problem(path)
    assert p.motion_dimension == {ROBOT1_NOPATH: 2, SPHERE_3D: 3, FREE_6D: 6}[path]
    e = cablenav.evaluate(p, [p.start, p.goal])
    assert e.feasible.all()  # both ends are wrench-feasible: only the sign separates them
    c = cablenav.det_j_certificate(p)
    assert c["proves_infeasible"] is True
    s, g = c["start"], c["goal"]
    assert s["sign"] == -g["sign"] != 0
    for enc, det in ((s, e.det_j[0]), (g, e.det_j[1])):
        assert enc["lower"] <= det <= enc["upper"] or abs(det - enc["mid"]) < 1e-9 * abs(det)
        assert enc["lower"] > 0 or enc["upper"] < 0
    assert "opposite signs" in c["message"]


@pytest.mark.parametrize("name", ["robot1_qs_qg", "robot2_q2_q3_sigma_free", "robot2_q2_q3_free"])
def test_certificate_does_not_apply_to_same_sign_queries(name):
    c = cablenav.det_j_certificate(PROBLEMS / f"{name}.cfg")
    assert c["proves_infeasible"] is False and c["start"]["sign"] == c["goal"]["sign"] != 0
    assert "same sign" in c["message"]


@pytest.mark.parametrize("planner", ["atlas-astar", "atlas-gbf", "rrtconnect:pointwise"])
def test_cli_plan_answers_infeasible_on_robot1_nopath(planner, cablenav_cli, tmp_path):
    out = tmp_path / "p.csv"
    # a time limit far below what the exhaustion proof needs (seconds): only the certificate can answer
    r = cablenav_cli("plan", ROBOT1_NOPATH, "--planner", planner, "-t", "0.05", "-o", out)
    assert r.returncode == 1, r.stderr
    j = parse_json_line(r.stdout)
    assert j["status"] == "Infeasible" and j["solved"] is False and j["verified"] is False
    assert "opposite signs" in j["message"] and "det J(start) in [" in j["message"]
    assert "continuous" in j["message"]
    assert j["path_file"] is None and not out.exists()


@pytest.mark.parametrize("path", [SPHERE_3D, FREE_6D], ids=["3-D", "6-D"])
@pytest.mark.parametrize("planner", ["atlas-gbf", "rrtconnect:pointwise"])
def test_cli_plan_answers_infeasible_in_3d_and_6d(path, planner, cablenav_cli):
    r = cablenav_cli("plan", path, "--planner", planner, "-t", "0.05")
    assert r.returncode == 1, r.stderr
    j = parse_json_line(r.stdout)
    assert j["status"] == "Infeasible" and "opposite signs" in j["message"]


def test_precheck_false_searches_and_same_sign_queries_search():
    r = cablenav.plan(ROBOT1_NOPATH, "rrtconnect:pointwise", time_limit=0.05, seed=1, precheck=False)
    assert r.status != "Infeasible" and "det J" not in r.message
    same = cablenav.plan(ROBOT1, "atlas-gbf", seed=1)
    assert same.solved and same.verified and "det J" not in same.message


def test_bench_precheck_on_records_infeasible_for_the_statistics_script(cablenav_cli, tmp_path):
    cfg = tmp_path / "nopath.cfg"
    cfg.write_text(
        f"[benchmark]\nproblem = {ROBOT1_NOPATH}\ntime_limit = 0.2\nrun_count = 2\n"
        "[planner]\natlas-astar =\nrrtconnect:pointwise =\n"
    )
    db = tmp_path / "b.db"
    r = cablenav_cli("bench", cfg, "--output", tmp_path / "logs", "--db", db, "--precheck", "on", timeout=300)
    assert r.returncode == 0, r.stderr
    progress = [line for line in r.stdout.splitlines() if line.startswith("[")]
    assert len(progress) == 4 and all("Infeasible (det J sign certificate)" in line for line in progress)
    con = sqlite3.connect(db)
    rows = con.execute("SELECT planner_status, det_j_certificate, solved FROM runs").fetchall()
    assert len(rows) == 4 and all(row == ("Infeasible", 1, 0) for row in rows), rows
    assert con.execute("SELECT precheck FROM experiments").fetchone()[0] == 1
    con.close()
    # off (the benchmark default): nothing certified
    r = cablenav_cli("bench", cfg, "--output", tmp_path / "logs_off", "--run-count", 1, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "det J sign certificate" not in r.stdout


def test_bad_precheck_value_is_one_line_error(cablenav_cli):
    r = cablenav_cli("plan", ROBOT1_NOPATH, "--param", "precheck=maybe")
    assert_one_line_error(r, "precheck", "expected true or false")
