"""`cablenav params` and the parameter table seen from Python: the listing comes from the C++ declarations,
qualified names reach their owner, ambiguous bare names are errors naming the candidates."""

import json
from pathlib import Path

import pytest

import cablenav
from cablenav import _core

from conftest import PROBLEMS, assert_one_line_error

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def robot1_qs1():
    return cablenav.load_problem(PROBLEMS / "robot1_qs1_qg.cfg")


def test_params_lists_the_continuation_and_space_parameters(cablenav_cli):
    r = cablenav_cli("params", "atlas-astar", "--format", "json")
    assert r.returncode == 0, r.stderr
    names = {p["qualified_name"] for p in json.loads(r.stdout)}
    assert {"continuation.epsilon", "space.epsilon", "space.motion_resolution", "problem.clearance.tension"} <= names
    assert not any(n.startswith("rrtconnect.") for n in names)


def test_params_of_an_ompl_planner_come_from_its_paramset():
    rows = _core.parameters_for("rrtconnect:pointwise")
    names = {p["qualified_name"] for p in rows}
    assert "rrtconnect.range" in names
    assert "space.rho" not in names  # OMPL's atlas parameters only on atlas spaces


def test_params_markdown_is_the_readme_table(cablenav_cli):
    r = cablenav_cli("params", "--format", "markdown")
    assert r.returncode == 0, r.stderr
    readme = (REPO / "README.md").read_text()
    for line in r.stdout.splitlines()[2:]:
        assert line in readme, line


def test_unknown_spec_is_one_line_and_exit_2(cablenav_cli):
    assert_one_line_error(cablenav_cli("params", "nosuch:atlas"), "unknown planner")


def test_qualified_continuation_epsilon_reaches_the_planner(robot1_qs1):
    base = cablenav.plan(robot1_qs1, planner="atlas-gbf", seed=1, time_limit=30)
    finer = cablenav.plan(robot1_qs1, planner="atlas-gbf", seed=1, time_limit=30, **{"continuation.epsilon": 0.002})
    assert base.verified and finer.verified
    assert finer.charts != base.charts


def test_ambiguous_bare_name_names_the_candidates(robot1_qs1):
    with pytest.raises(cablenav.InputError, match="ambiguous") as info:
        cablenav.plan(robot1_qs1, planner="atlas-astar", epsilon=0.01)
    assert "continuation.epsilon" in str(info.value) and "space.epsilon" in str(info.value)
