"""cablenav.plan / cablenav.Planner: the paper's queries solved and verified, the no-path query proved infeasible,
the discretisation baseline's false path caught by the verifier, atlas reuse across queries, and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

import cablenav
from cablenav import _core, planning
from conftest import ROBOT1, ROBOT1_NOPATH, ROBOT2_Q1_Q2, ROBOT2_Q2_Q3, pose_steps


def wrapped_gap(a, b) -> float:
    """Largest coordinate difference between two poses, phi and sigma modulo 2 pi."""
    d = np.asarray(a, float) - np.asarray(b, float)
    d[[3, 5]] = (d[[3, 5]] + np.pi) % (2 * np.pi) - np.pi
    return float(np.abs(d).max())


def assert_verified_path(problem, r):
    assert r.solved and r.verified, (r.status, r.message, r.first_violation)
    assert r.status == "Exact solution"
    assert r.path.ndim == 2 and r.path.shape[1] == 6 and len(r.path) >= 2
    assert wrapped_gap(r.path[0], problem.start) < 1e-6
    assert wrapped_gap(r.path[-1], problem.goal) < 1e-6
    assert r.min_margin > 0 and r.min_tension_margin > 0 and r.violations == 0 and r.first_violation is None
    assert r.length > 0 and r.samples >= len(r.path) - 1 and r.states >= 2
    # the result's verification is what verify_path says of the returned path
    v = cablenav.verify_path(problem, r.path)
    assert v.feasible and v.violations == 0
    assert v.min_margin == pytest.approx(r.min_margin) and v.length == pytest.approx(r.length)
    assert v.motion_residual < 1e-6  # on the slice / on the sphere
    # densified: consecutive poses close (ambient units: rad; positions / position scale)
    steps = np.abs(pose_steps(r.path))
    scale = _core.default_position_scale(problem)
    assert max(steps[:, 3:].max(), steps[:, :3].max() / scale) <= cablenav.OUTPUT_STEP * (1 + 1e-9)


def test_rrtconnect_atlas_solves_robot1(robot1):
    r = cablenav.plan(robot1, "rrtconnect:atlas", time_limit=60, seed=1)
    assert r.planner == "rrtconnect:atlas" and r.charts > 0
    assert_verified_path(robot1, r)


def test_rrtconnect_atlas_solves_robot2_on_the_sphere():
    p = cablenav.load_problem(ROBOT2_Q2_Q3)
    assert p.motion == "sphere"
    r = cablenav.plan(ROBOT2_Q2_Q3, "rrtconnect:atlas", time_limit=60, seed=1)  # a path works too
    assert_verified_path(p, r)
    # every pose on the sphere of Eq. 17
    radii = np.linalg.norm(r.path[:, :3] - np.asarray(p.sphere_center), axis=1)
    np.testing.assert_allclose(radii, p.sphere_radius, rtol=1e-9)


@pytest.mark.parametrize("planner", ["atlas-astar", "atlas-gbf"])
@pytest.mark.parametrize("path", [ROBOT1, ROBOT2_Q1_Q2], ids=["robot1", "robot2_q1_q2"])
def test_continuation_planner_solves(planner, path):
    p = cablenav.load_problem(path)
    r = cablenav.plan(p, planner, time_limit=60, seed=1)
    assert_verified_path(p, r)
    assert r.message.startswith("goal reached") and r.charts > 1
    assert f"{r.charts} charts ({r.charts} new)" in r.message


def test_gbf_needs_fewer_charts_than_astar(robot1):
    a = cablenav.plan(robot1, "atlas-astar", seed=1)
    g = cablenav.plan(robot1, "atlas-gbf", seed=1)
    assert a.verified and g.verified
    assert g.charts < a.charts  # the paper's §4.3: GBF explores far fewer charts (paths not optimal)


def test_no_path_query_is_proved_infeasible():
    # by exhaustion of the atlas: the det J certificate (test_precheck.py) would answer before any search; with
    # the sampled motion check (seconds); the same proof with the bounded-step check (the default, ~10x slower on
    # this corridor) is tests/cpp/test_continuation.cpp, PaperNoPath.AStarProvesNoPath...
    r = cablenav.plan(ROBOT1_NOPATH, "atlas-astar", time_limit=60, seed=1, precheck=False, motion_bounded_steps="false")
    assert r.status == "Infeasible"
    assert "no path with every tension margin" in r.message and "chart resolution r = " in r.message and "all closed" in r.message
    assert not r.solved and not r.verified
    assert r.path.shape == (0, 6) and math.isnan(r.min_margin) and math.isnan(r.length) and r.first_violation is None
    assert r.charts > 100


def test_covering_audit_of_a_proof():
    # the covering "no path" rests on (ContinuationPlanner::auditCovering): nearly every point sampled on the balls of
    # the closed charts lies in another chart (slivers where tangent spaces meet aside)
    pl = cablenav.Planner(ROBOT1_NOPATH, "atlas-astar", seed=1, precheck=False, motion_bounded_steps="false")
    assert pl.plan().status == "Infeasible"
    a = pl.context.audit_covering(16)
    assert set(a) == {"charts", "points", "uncovered", "charts_with_uncovered"}
    assert a["charts"] > 1000 and a["points"] > 10 * a["charts"]
    assert a["uncovered"] * 1000 <= a["points"] and a["charts_with_uncovered"] <= a["uncovered"]
    with pytest.raises(cablenav.InputError, match="samples_per_chart"):
        pl.context.audit_covering(0)
    other = cablenav.Planner(ROBOT1_NOPATH, "rrtconnect:pointwise", seed=1, precheck=False)
    with pytest.raises(cablenav.InputError, match="not the continuation planner"):
        other.context.audit_covering()


def test_naive_discretisation_returns_a_false_path():
    """The paper's point: checking the constraints at discrete points (1 % of the extent) links the two
    components separated by a det J = 0 curve. The verifier catches the path."""
    r = cablenav.plan(ROBOT1_NOPATH, "rrtconnect:pointwise-naive", time_limit=2, seed=1, precheck=False)
    assert r.solved, (r.status, r.message)  # the baseline believes it found a path ...
    assert not r.verified  # ... that is not wrench-feasible
    assert r.violations > 0 and r.min_margin < 0 and r.first_violation is not None
    v = cablenav.verify_path(ROBOT1_NOPATH, r.path)
    assert not v.feasible and v.violations == r.violations
    assert v.first_violation == r.first_violation and v.first_violation.startswith(
        f"segment {v.first_violation_segment} "
    )
    assert "<= 0" in v.first_violation or "singular" in v.first_violation
    # the pose-space motion validator does not accept that jump: the same planner on the pointwise space
    # (closed-form checks along every motion) finds no exact solution in the same time
    r2 = cablenav.plan(ROBOT1_NOPATH, "rrtconnect:pointwise", time_limit=1, seed=1, precheck=False)
    assert not r2.solved and not r2.verified


def test_reported_resolution_is_the_one_the_path_was_verified_at(robot1):
    """solve() verifies at the context's motion resolution (a motion_resolution parameter changes it): the result
    reports that one, and verify_path at it gives the same samples."""
    r = cablenav.plan(robot1, "atlas-gbf", seed=1, motion_resolution=0.05)
    assert r.verified and r.verification.resolution == 0.05
    v = cablenav.verify_path(robot1, r.path, resolution=0.05)
    assert v.samples == r.samples and v.min_margin == r.min_margin
    assert cablenav.Planner(robot1, "atlas-gbf", seed=1).plan().verification.resolution == cablenav.MOTION_RESOLUTION


def test_seed_makes_runs_repeatable():
    a = cablenav.plan(ROBOT2_Q2_Q3, "rrtconnect:atlas", seed=7)
    b = cablenav.plan(ROBOT2_Q2_Q3, "rrtconnect:atlas", seed=7)
    assert a.solved and b.solved
    np.testing.assert_array_equal(a.path, b.path)


def test_parameters_of_any_type(robot1):
    # every keyword reaches the planner: radius is the atlas' chart radius, smoothing=False keeps every chart
    # centre of the graph path (more states than the smoothed path), a tiny max_charts stops the search
    pl = cablenav.Planner(robot1, "atlas-gbf", seed=1, radius=0.08, smoothing=False)
    r = pl.plan()
    assert r.verified
    assert pl.atlas().radius.max() == 0.08
    smoothed = cablenav.plan(robot1, "atlas-gbf", seed=1, radius=np.float64(0.08), smoothing=True)
    assert smoothed.verified and smoothed.states < r.states
    capped = cablenav.plan(robot1, "atlas-gbf", seed=1, radius=0.08, max_charts=np.int64(5))
    assert not capped.solved and capped.status == "Timeout" and capped.charts <= 5
    assert planning.param_map({"a": True, "b": False, "c": 3, "d": 0.1, "e": "x", "f": np.float64(2.5)}) == {
        "a": "1",
        "b": "0",
        "c": "3",
        "d": "0.1",
        "e": "x",
        "f": "2.5",
    }
    with pytest.raises(cablenav.InputError, match="parameter f: expected a number, a bool or a string"):
        planning.param_map({"f": [1, 2]})
    with pytest.raises(cablenav.InputError, match="finite"):
        planning.param_map({"f": math.inf})


# ------------------------------------------------------------------------------------------- multi-query


def test_planner_reuses_its_atlas_across_queries(robot1):
    pl = cablenav.Planner(robot1, "atlas-astar", seed=1)
    assert pl.charts == 0 and pl.queries == 0
    r1 = pl.plan(time_limit=60)
    assert_verified_path(robot1, r1)
    n1 = pl.charts
    assert n1 == r1.charts and f"({n1} new)" in r1.message

    # a second start inside the atlas (a pose of the first path): no new chart
    start = r1.path[len(r1.path) // 3]
    r2 = pl.plan(start=start, time_limit=60)
    assert r2.verified and pl.charts == n1 and "(0 new)" in r2.message
    assert wrapped_gap(r2.path[0], start) < 1e-6 and wrapped_gap(r2.path[-1], robot1.goal) < 1e-6
    assert wrapped_gap(pl.problem.start, start) < 1e-12

    # back again (goal -> start): still covered
    r3 = pl.plan(start=robot1.goal, goal=robot1.start, time_limit=60)
    assert r3.verified and pl.charts == n1 and "(0 new)" in r3.message and pl.queries == 3

    pl.clear()
    assert pl.charts == 0 and pl.queries == 0
    assert wrapped_gap(pl.problem.start, robot1.start) == 0


def test_planner_atlas_table(robot1):
    pl = cablenav.Planner(robot1, "atlas-gbf", seed=1)
    pl.plan()
    a = pl.atlas()
    n = pl.charts
    assert len(a) == n and a.centres.shape == (n, 6) and a.y.shape == (n, 2) and a.ambient.shape == (n, 26)
    assert a.radius.shape == (n,) and (a.radius > 0).all() and (a.radius <= 0.1 + 1e-12).all()
    assert a.open.dtype == bool and a.frontier.dtype == bool and not (a.open & a.frontier).any()
    # each chart's parent was made before it (the start chart has none), and a radius only ever shrinks
    infos = [pl.context.chart_info(i) for i in range(n)]
    assert infos[0].parent == -1 and all(0 <= c.parent < i for i, c in enumerate(infos) if i > 0 and c.parent >= 0)
    assert sum(c.parent >= 0 for c in infos) >= n - 2  # all but the start and goal charts were expanded from one
    assert all(c.radius <= c.initial_radius <= 0.1 + 1e-12 for c in infos)
    assert any(c.radius < c.initial_radius for c in infos)  # Robot 1's atlas has charts that shrank
    assert a.plane_names == ("phi", "theta") and a.plane.shape == (n, 2)
    np.testing.assert_allclose(a.plane, a.y)  # the slice's motion coordinates are phi, theta
    # centres on the slice, wrapped, on the manifold
    np.testing.assert_allclose(a.centres[:, [0, 1, 2, 5]], np.tile(robot1.start[[0, 1, 2, 5]], (n, 1)))
    assert (np.abs(a.centres[:, 3]) <= math.pi).all()
    c = cablenav.Constraint(robot1)
    assert max(c.distance(x) for x in a.ambient) <= c.tolerance
    # edges symmetric, ids in range
    for i, es in enumerate(a.edges):
        for j in es:
            assert 0 <= j < n and i in a.edges[j]
    # polygons: convex, counter-clockwise (every turn to the left; degenerate slivers aside), near their centres
    polys = [(p, k) for k, p in enumerate(a.polygon_plane) if len(p) >= 3]
    assert len(polys) > n // 2
    for p, k in polys:
        e = np.roll(p, -1, axis=0) - p
        turns = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
        assert (turns >= -1e-9 * a.radius[k] ** 2).all(), k
        assert np.abs(p - a.plane[k]).max() <= 2 * a.radius[k]
        assert len(a.polygons[k]) == len(p)
    with pytest.raises(cablenav.InputError, match="not the continuation planner"):
        cablenav.Planner(robot1, "rrtconnect:atlas").atlas()


def test_planner_with_an_ompl_planner_reuses_its_context():
    pl = cablenav.Planner(ROBOT2_Q2_Q3, "rrtconnect:atlas", seed=3)
    p = pl.problem
    r1 = pl.plan()
    r2 = pl.plan(start=p.goal, goal=p.start)
    assert r1.verified and r2.verified
    assert wrapped_gap(r2.path[0], p.goal) < 1e-6


# -------------------------------------------------------------------------------------------------- names


def test_planner_and_space_names():
    names = cablenav.planner_names()
    assert names[:2] == ["atlas-astar", "atlas-gbf"]
    assert {"rrtconnect", "rrt", "kpiece1", "prm", "bitstar"} <= set(names)
    assert set(cablenav.space_names()) == {"atlas", "projected", "tangent-bundle", "pointwise", "pointwise-naive"}


def test_log_level():
    old = cablenav.get_log_level()
    assert old == "warn"  # the package's default: OMPL's INFO lines are chatter
    try:
        for level in ("info", "error", "none", "debug", "warn"):
            cablenav.set_log_level(level)
            assert cablenav.get_log_level() == level
        with pytest.raises(cablenav.InputError, match="expected debug, info, warn, error or none"):
            cablenav.set_log_level("loud")
    finally:
        cablenav.set_log_level(old)


# ---------------------------------------------------------------------------------------------- bad input

BAD_PLANS = {
    "unknown_planner": (dict(planner="rrtfoo:atlas"), 'unknown planner "rrtfoo"'),
    "unknown_space": (dict(planner="rrtconnect:manifold"), 'unknown space "manifold"'),
    "continuation_off_atlas": (dict(planner="atlas-astar:projected"), "atlas space only"),
    "unknown_parameter": (dict(planner="rrtconnect:atlas", params={"rnage": 0.1}), 'unknown parameter "rnage"'),
    "bad_parameter_value": (
        dict(planner="rrtconnect:atlas", params={"range": "abc"}),
        'parameter "range" of rrtconnect:atlas: expected a finite number, got "abc"',
    ),
    "bad_strategy": (dict(planner="atlas-astar", params={"strategy": "dfs"}), "strategy"),
    "negative_radius": (dict(planner="atlas-gbf", params={"radius": -1}), "radius"),
    "space_param_on_pointwise": (dict(planner="rrtconnect:pointwise", params={"rho": 0.1}), "does not apply to rrtconnect:pointwise"),
    "bad_time_limit": (dict(planner="rrtconnect:atlas", time_limit=0), "time limit"),
    "bad_seed": (dict(planner="rrtconnect:atlas", seed=-1), "seed"),
}


@pytest.mark.parametrize("case", sorted(BAD_PLANS))
def test_bad_plans_raise_input_error(case, robot1):
    kw, match = BAD_PLANS[case]
    kw = dict(kw)
    params = kw.pop("params", {})
    with pytest.raises(cablenav.InputError, match=match) as info:
        cablenav.plan(robot1, **kw, **params)
    assert "\n" not in str(info.value)


def test_infeasible_start_names_the_margins(write_problem):
    path = write_problem("infeasible.cfg", {"start": "0 0 350 0 2.5 0.593411945678"})
    with pytest.raises(cablenav.InputError) as info:
        cablenav.plan(path, "atlas-astar")
    msg = str(info.value)
    assert msg.startswith(f"{path}: start: not wrench-feasible: ") and "fmin1 - f_lo = -" in msg


def test_start_equal_to_goal(write_problem):
    path = write_problem("same.cfg", {"goal": "0 0 350 -2.3 1.6 0.593411945678"})
    with pytest.raises(cablenav.InputError, match="start and goal are the same pose"):
        cablenav.plan(path)


def test_sphere_start_off_the_sphere(write_problem):
    path = write_problem("off.cfg", {"start": "0 0 150 -2.5 0.8 0"}, drop=["start.lambda"], base=ROBOT2_Q2_Q3)
    with pytest.raises(cablenav.InputError, match="start: the start pose is not on the sphere task"):
        cablenav.plan(path, "atlas-gbf")


def test_planner_query_errors(robot1):
    pl = cablenav.Planner(robot1, "atlas-gbf")
    with pytest.raises(cablenav.InputError, match="not wrench-feasible"):
        pl.plan(start=[0, 0, 350, 0, 2.5, 0.593411945678])
    with pytest.raises(cablenav.InputError, match="not on the slice"):
        pl.plan(start=[10, 0, 350, -2.3, 1.6, 0.593411945678])
    with pytest.raises(cablenav.InputError, match="shape"):
        pl.plan(goal=[1, 2, 3])
    with pytest.raises(cablenav.InputError, match="theta in \\[0, pi\\]"):
        pl.plan(start=[0, 0, 350, -2.3, 4.0, 0.593411945678])
    # the context is still usable after rejected queries
    assert pl.plan().verified


def test_problem_argument_types():
    with pytest.raises(TypeError, match="cablenav.Problem or the path"):
        cablenav.plan(42)
    with pytest.raises(cablenav.ProblemFileError, match="cannot open"):
        cablenav.plan("no/such/file.cfg")
