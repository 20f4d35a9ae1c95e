"""The widest corridor (issue 9.5) from Python and the CLI: a bounded bisection (few searches, loose tolerance)
whose bracket is ordered, whose lower end plans and whose upper end is Infeasible; the det J short cut; a
chart-limited search that is neither bound; bad input."""

from __future__ import annotations

import math

import pytest

import cablenav
from conftest import ROBOT1, ROBOT1_NOPATH, assert_one_line_error, parse_json_line

CORRIDOR_FIELDS = {
    "problem", "planner", "clearance_with_path", "clearance_without_path", "without_proof", "without_reason", "stop_reason",
    "searches", "search_log", "time", "path_file", "path_verified", "path_check", "path_min_tension_margin",
    "det_j_start", "det_j_goal", "atlas_reused", "atlas_reuse",
}


def _plan_at(clearance: float) -> cablenav.PlanResult:
    text = ROBOT1.read_text() + f"clearance.tension = {clearance!r}\n"
    return cablenav.plan(cablenav.parse_problem(text, "robot1_at_clearance.cfg"), "atlas-gbf", time_limit=60,
                         precheck=False)


def test_cli_corridor_bounded_bracket_ends_hold(cablenav_cli, tmp_path):
    out = tmp_path / "corridor.csv"
    r = cablenav_cli("corridor", ROBOT1, "--planner", "atlas-gbf", "--searches", "2", "--tolerance", "0.001",
                     "-o", out, timeout=300)
    assert r.returncode == 0, r.stderr
    j = parse_json_line(r.stdout)
    assert set(j) == CORRIDOR_FIELDS
    lo, hi = j["clearance_with_path"], j["clearance_without_path"]
    assert 0 < lo < hi and j["searches"] == 2 and len(j["search_log"]) == 2
    assert [s["outcome"] for s in j["search_log"]] == ["path", "no path"]
    assert j["without_proof"] == "exhaustion" and "no path with every tension margin" in j["without_reason"]
    assert lo <= 0.004 <= hi  # the reference implementation: connected at 0.001 N, disconnected at 0.005 N
    assert j["path_file"] == str(out) and out.exists() and j["path_verified"] is True
    assert j["path_min_tension_margin"] >= lo * (1 - 1e-5)
    assert "not certified" in j["path_check"] and j["atlas_reused"] is False
    # the ends, by independent searches: a path at the lower end, Infeasible at the upper end
    p = _plan_at(lo)
    assert p.solved and p.verified
    assert _plan_at(hi).status == "Infeasible"


def test_python_corridor_det_j_short_cut():
    c = cablenav.widest_corridor(ROBOT1_NOPATH)
    assert c.clearance_with_path is None and c.clearance_without_path == 0.0
    assert c.searches == [] and "opposite signs" in c.without_reason and c.without_proof == "det J certificate"
    assert c.det_j_start["sign"] == -c.det_j_goal["sign"]
    assert c.path.shape == (0, 6)


def test_python_corridor_undecided_search_is_neither_bound(robot1):
    c = cablenav.widest_corridor(robot1, "atlas-astar", max_charts=50)
    assert len(c.searches) == 1 and c.searches[0]["outcome"] == "undecided"
    assert c.searches[0]["status"] == "Timeout"
    assert c.clearance_with_path is None
    assert c.clearance_without_path > c.searches[0]["clearance"] and "start and goal" in c.without_reason
    assert c.without_proof == "endpoint margin"
    assert "undecided" in c.stop_reason and math.isfinite(c.time)


@pytest.mark.parametrize(
    "args, fragments",
    [
        (["--planner", "rrtconnect:atlas"], ["invalid choice"]),
        (["--tolerance", "0"], ["expected a positive number"]),
        (["--searches", "0"], ["--searches"]),
        (["-o", "x.txt"], ["--output", ".csv"]),
        (["--param", "nonsense=1"], ["nonsense"]),
    ],
)
def test_cli_corridor_bad_input_exit_2(args, fragments, cablenav_cli, tmp_path):
    r = cablenav_cli("corridor", ROBOT1, *args, cwd=tmp_path)
    assert_one_line_error(r, *fragments)
