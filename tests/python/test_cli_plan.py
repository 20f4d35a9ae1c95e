"""`cablenav plan`: one JSON object on stdout, the path and atlas files, exit codes 0 / 1 / 2."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

import cablenav
from cablenav import planning
from conftest import (
    PROBLEMS,
    ROBOT1,
    ROBOT1_NOPATH,
    ROBOT2_Q1_Q2,
    ROBOT2_Q2_Q3,
    assert_one_line_error,
    parse_json_line,
    pose_steps,
)

PLAN_FIELDS = {
    "problem",
    "planner",
    "status",
    "message",
    "solved",
    "verified",
    "time",
    "states",
    "charts",
    "length",
    "violations",
    "samples",
    "min_margin",
    "min_margin_name",
    "min_tension_margin",
    "first_violation",
    "path_file",
    "path_poses",
    "atlas_file",
    "seed",
    "time_limit",
}


def read_path(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["x", "y", "z", "phi", "theta", "sigma"]
    return np.array([[float(v) for v in r] for r in rows[1:]])


def test_plan_prints_json_and_writes_the_path(robot1_planned, robot1):
    r, j = robot1_planned.result, robot1_planned.json
    assert set(j) >= PLAN_FIELDS
    assert j["problem"] == "robot1_qs_qg" and j["planner"] == "atlas-gbf"
    assert j["status"] == "Exact solution" and j["solved"] is True and j["verified"] is True
    assert j["min_margin"] > 0 and j["min_tension_margin"] > 0 and j["violations"] == 0 and j["first_violation"] is None
    assert j["charts"] > 0 and j["states"] >= 2 and j["time"] > 0 and j["length"] > 0 and j["seed"] == 1
    assert j["message"].startswith("goal reached")
    assert j["path_file"] == str(robot1_planned.path) and j["atlas_file"] == str(robot1_planned.atlas)
    # progress: one line on stderr, nothing else (OMPL at WARN)
    assert r.stderr_lines == ["plan: atlas-gbf on robot1_qs_qg, time limit 30 s"]

    q = read_path(robot1_planned.path)
    assert len(q) == j["path_poses"] > 2
    assert (np.abs(q[:, [3, 5]]) <= math.pi).all()  # angles wrapped
    np.testing.assert_allclose(q[0], robot1.start, atol=1e-9)
    # consecutive poses close: the path the verifier checked
    steps = np.abs(pose_steps(q))
    assert steps.max() <= cablenav.OUTPUT_STEP * (1 + 1e-9)
    # full precision: verifying the file gives exactly the reported numbers
    v = cablenav.verify_path(robot1, q)
    assert v.feasible and v.min_margin == pytest.approx(j["min_margin"], rel=1e-12)
    assert v.length == pytest.approx(j["length"], rel=1e-12)


def test_plan_atlas_csv(robot1_planned, robot1):
    text = robot1_planned.atlas.read_text().splitlines()
    assert text[0] == "id,x,y,z,phi,theta,sigma,radius,open,frontier,edges,polygon"
    assert len(text) - 1 == robot1_planned.json["charts"]
    a = planning.read_atlas_csv(robot1_planned.atlas, robot1)
    # the same atlas as the Python API builds with the same seed
    pl = cablenav.Planner(robot1, "atlas-gbf", seed=1)
    pl.plan()
    b = pl.atlas()
    assert len(a) == len(b)
    np.testing.assert_allclose(a.centres, b.centres, atol=1e-12)
    np.testing.assert_array_equal(a.radius, b.radius)
    np.testing.assert_array_equal(a.open, b.open)
    np.testing.assert_array_equal(a.frontier, b.frontier)
    assert a.edges == b.edges
    for p, q in zip(a.polygon_plane, b.polygon_plane):
        np.testing.assert_array_equal(p, q)
    fields = text[2].split(",")
    assert len(fields) == 12 and set(fields[8]) <= {"0", "1"}
    assert all(len(v.split()) == 2 for v in fields[11].split(";") if v)


def test_plan_no_path_exits_1(cablenav_cli, tmp_path):
    """No path (the continuation planner's proof of it is tested in test_plan.py; here a sampling planner with the
    pose-space motion validator runs out of time): exit 1, no path file, nulls for the path's numbers."""
    out = tmp_path / "p.csv"
    r = cablenav_cli(
        "plan", ROBOT1_NOPATH, "--planner", "rrtconnect:pointwise", "-t", "0.5", "--seed", "1", "-o", out,
        "--param", "precheck=false",  # the search itself (the det J certificate is tested in test_precheck.py)
    )
    assert r.returncode == 1, r.stderr
    j = parse_json_line(r.stdout)
    assert j["status"] in ("Approximate solution", "Timeout") and j["message"] == ""
    assert j["solved"] is False and j["verified"] is False
    assert j["min_margin"] is None and j["length"] is None and j["path_file"] is None and j["path_poses"] == 0
    assert j["charts"] == 0 and j["first_violation"] is None
    assert not out.exists()
    # the same planner solves a query without a singularity in the way: the exit 1 above is the pose-space
    # motion validator rejecting every crossing, not a planner that never solves (a longer limit than 0.5 s:
    # the bounded-step motion check needs more on a loaded machine)
    r = cablenav_cli("plan", PROBLEMS / "robot1_qs2_qg.cfg", "--planner", "rrtconnect:pointwise", "-t", "20",
                     "--seed", "1", "-o", out)
    assert r.returncode == 0, r.stderr
    j = parse_json_line(r.stdout)
    assert j["solved"] is True and j["verified"] is True and out.exists()


def test_plan_unverified_path_exits_1(cablenav_cli, tmp_path):
    out = tmp_path / "naive.csv"
    r = cablenav_cli(
        "plan", ROBOT1_NOPATH, "--planner", "rrtconnect:pointwise-naive", "--time-limit", "2", "--seed", "1", "-o", out,
        "--param", "precheck=false",
    )
    assert r.returncode == 1, r.stderr
    j = parse_json_line(r.stdout)
    assert j["solved"] is True and j["verified"] is False and j["violations"] > 0
    assert j["first_violation"] and j["min_margin"] < 0
    assert j["path_file"] == str(out) and out.exists()  # the false path is written, for inspection


def test_plan_sphere_with_params(cablenav_cli, tmp_path):
    def run(smoothing):
        atlas = tmp_path / f"atlas{smoothing}.csv"
        r = cablenav_cli(
            "plan",
            ROBOT2_Q1_Q2,
            "--planner",
            "atlas-astar",
            "--param",
            "radius=0.08",
            "--param",
            f"smoothing={smoothing}",
            "--seed",
            "3",
            "-t",
            "20",
            "--atlas-output",
            atlas,
        )
        assert r.returncode == 0, r.stderr
        return parse_json_line(r.stdout), planning.read_atlas_csv(atlas)

    j, atlas = run(0)
    assert j["verified"] is True and j["time_limit"] == 20 and j["path_file"] is None
    # the parameters reached the planner: every chart has radius 0.08 at most, and the largest is 0.08; without
    # smoothing the path keeps every chart centre of the graph path, with it fewer states remain
    assert atlas.radius.max() == 0.08
    smoothed, _ = run(1)
    assert smoothed["verified"] is True and smoothed["states"] < j["states"]


def test_plan_verbose_shows_ompl_info(cablenav_cli):
    r = cablenav_cli("plan", ROBOT2_Q2_Q3, "--seed", "1", "--verbose")
    assert r.returncode == 0, r.stderr
    assert r.stderr_lines[0].startswith("plan: rrtconnect:atlas on robot2_q2_q3")
    assert any(line.startswith("Info:") for line in r.stderr_lines)
    parse_json_line(r.stdout)  # OMPL's INFO lines go to stderr, not into the JSON on stdout


def test_plan_help_documents_the_formats(cablenav_cli):
    r = cablenav_cli("plan", "--help")
    assert r.returncode == 0
    text = " ".join(r.stdout.split())
    for fragment in (
        "id,x,y,z,phi,theta,sigma,radius,open,frontier,edges,polygon",
        "counterclockwise",
        "'a1 b1;a2 b2;...'",
        "Exit 0 when solved and verified, 1 when not solved or not verified, 2 on bad input",
        "header x,y,z,phi,theta,sigma",
    ):
        assert fragment in text, fragment


BAD_PLAN_ARGS = {
    "unknown_planner": (["--planner", "rrtfoo:atlas"], 'unknown planner "rrtfoo"'),
    "unknown_space": (["--planner", "rrtconnect:manifold"], 'unknown space "manifold"'),
    "unknown_parameter": (["--param", "rnage=0.1"], 'unknown parameter "rnage"'),
    "bad_parameter_value": (["--param", "range=abc"], 'parameter "range" of rrtconnect:atlas: expected a finite number, got "abc"'),
    "parameter_syntax": (["--param", "range"], "expected NAME=VALUE"),
    "parameter_twice": (["--param", "range=1", "--param", "range=2"], "range given twice"),
    "bad_time_limit": (["--time-limit", "-1"], "--time-limit"),
    "bad_seed": (["--seed", "x"], "--seed"),
    "atlas_output_without_continuation": (["--atlas-output", "{tmp}/a.csv"], "only the continuation planner"),
    "bad_output_name": (["--output", "{tmp}/p.txt"], "expected a file name ending in .csv"),
}


@pytest.mark.parametrize("case", sorted(BAD_PLAN_ARGS))
def test_plan_bad_arguments_exit_2(case, cablenav_cli, tmp_path):
    args, expected = BAD_PLAN_ARGS[case]
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    r = cablenav_cli("plan", ROBOT1, *args)
    assert_one_line_error(r, expected)
    assert r.stdout == ""
    assert not (tmp_path / "a.csv").exists()


BAD_QUERIES = {
    "infeasible_start": (
        dict(set_keys={"start": "0 0 350 0 2.5 0.593411945678"}),
        "start: not wrench-feasible: fmin1 - f_lo = -",
    ),
    "infeasible_goal": (dict(set_keys={"goal": "0 0 350 0 2.5 0.593411945678"}), "goal: not wrench-feasible"),
    "start_equals_goal": (dict(set_keys={"goal": "0 0 350 -2.3 1.6 0.593411945678"}), "start and goal are the same"),
    "goal_off_the_slice": (dict(set_keys={"goal": "0 10 350 1.7 1.7 0.593411945678"}), "goal: the goal pose is not on"),
    "sphere_start_off_the_sphere": (
        dict(set_keys={"start": "0 0 150 -2.5 0.8 0"}, drop=["start.lambda"], base=ROBOT2_Q2_Q3),
        "start: the start pose is not on the sphere task",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_QUERIES))
def test_plan_bad_queries_exit_2(case, write_problem, cablenav_cli):
    edits, expected = BAD_QUERIES[case]
    path = write_problem(f"{case}.cfg", **edits)
    r = cablenav_cli("plan", path, "--planner", "atlas-gbf")
    line = assert_one_line_error(r, expected)
    assert line.startswith(f"cablenav: error: {path}: ")
    assert r.stdout == ""


def test_plan_missing_problem(cablenav_cli, tmp_path):
    assert_one_line_error(cablenav_cli("plan", tmp_path / "none.cfg"), "cannot open")
