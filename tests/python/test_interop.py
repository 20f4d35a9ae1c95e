"""cablenav.ompl_interop: our constraint inside the official ompl (2.x) Python bindings."""

from __future__ import annotations

import math

import numpy as np
import pytest

import cablenav
from conftest import ROBOT1, ROBOT2_Q2_Q3

pytest.importorskip("ompl")

from cablenav import ompl_interop  # noqa: E402

ob = pytest.importorskip("ompl.base")


def test_adapter_is_an_ompl_constraint_evaluating_ours(robot1):
    c = cablenav.Constraint(robot1)
    a = ompl_interop.NavigationConstraint(c)
    assert isinstance(a, ob.Constraint)
    assert (a.getAmbientDimension(), a.getCoDimension(), a.getManifoldDimension()) == (26, 24, 2)
    assert a.getTolerance() == c.tolerance and a.getMaxIterations() == c.max_iterations
    x = c.lift(robot1.goal) + 1e-3
    out = np.zeros(24)
    a.function(x, out)
    np.testing.assert_array_equal(out, c.function(x))
    J = np.zeros((24, 26), order="F")
    a.jacobian(x, J)
    np.testing.assert_array_equal(J, c.jacobian(x))
    # OMPL 2's own Newton projection, calling back into our C++ through the adapter, lands on M
    y = x.copy()
    assert a.project(y) and c.is_satisfied(y) and c.is_valid(y)
    assert a.isSatisfied(y) and a.distance(y) < 1e-8
    # the native projection (cablenav's C++: keeps the motion coordinates, lifts them in closed form) lands on M too
    n = ompl_interop.NativeProjectionConstraint(c)
    z = x.copy()
    assert n.project(z) and c.is_satisfied(z) and c.is_valid(z)
    np.testing.assert_array_equal(z[:2], x[:2])
    np.testing.assert_allclose(z, c.lift(c.pose(x)), rtol=1e-12)


def test_make_atlas_problem_structure(robot1):
    ip = ompl_interop.make_atlas_problem(robot1, seed=1)
    assert isinstance(ip.space, ob.AtlasStateSpace) and isinstance(ip.si, ob.ConstrainedSpaceInformation)
    assert ip.ambient_dimension == 26 and ip.space.getChartCount() >= 2  # anchored at start and goal copies
    assert ip.goal.getStateCount() == 3  # the goal and its phi -/+ 2 pi copies within +-3 pi
    phis = sorted(ip.state_vector(ip.goal.getState(k))[0] for k in range(3))
    np.testing.assert_allclose(phis, [1.7 - 2 * math.pi, 1.7, 1.7 + 2 * math.pi])
    np.testing.assert_allclose(ip.state_vector(ip.goal.getState(0)), ip.goal_vectors[0])
    s = ip.space.allocState()
    s.copy(ip.start_vector.tolist())
    assert ip.si.isValid(s)
    s.copy((ip.start_vector + 0.05).tolist())  # off the manifold
    assert not ip.si.isValid(s)
    with pytest.raises(cablenav.InputError, match="ompl.geometric planner name"):
        ompl_interop.make_atlas_problem(robot1, planner="warp")


def test_make_atlas_problem_takes_the_query_from_a_planning_context(robot1):
    """Start, goal copies and bounds are the C++ planning context's, in either formulation."""
    for manifold in ("reduced", "full"):
        ip = ompl_interop.make_atlas_problem(robot1, planner=None, manifold=manifold)
        ctx = cablenav._core.PlanningContext(robot1, "rrtconnect:atlas", {}, manifold)
        assert ip.constraint.formulation == ctx.constraint.formulation == manifold
        np.testing.assert_array_equal(ip.start_vector, ctx.start_vector)
        assert len(ip.goal_vectors) == len(ctx.goal_vectors) == 3
        for x, y in zip(ip.goal_vectors, ctx.goal_vectors):
            np.testing.assert_array_equal(x, y)
            assert ip.constraint.is_valid(x)
    with pytest.raises(cablenav.InputError, match="manifold"):
        ompl_interop.make_atlas_problem(robot1, planner=None, manifold="bent")


def test_rrtconnect_solves_robot1_and_the_path_verifies(robot1):
    ip = ompl_interop.make_atlas_problem(ROBOT1, planner="rrtconnect", seed=1)
    status = ip.solve(60.0)  # a bound, not an expectation: ~0.3 s here
    assert ip.solved(), str(status)
    raw = ip.solution_poses(interpolate=False)
    dense = ip.solution_poses()
    assert len(dense) > len(raw) >= 2
    assert np.abs(dense[0] - robot1.start).max() < 1e-6
    gap = dense[-1] - robot1.goal
    gap[[3, 5]] = (gap[[3, 5]] + np.pi) % (2 * np.pi) - np.pi
    assert np.abs(gap).max() < 1e-6
    # every state is on M+ (the validity checker) ...
    for x in ip.path_states(ip.ss.getSolutionPath()):
        assert ip.constraint.is_valid(x)
    # ... and densified along the manifold (discrete geodesic at the space's delta) the path verifies with the
    # closed form along every straight pose segment
    v = cablenav.verify_path(robot1, dense)
    assert v.feasible, v.first_violation
    assert v.min_margin > 0 and v.motion_residual < 1e-9
    # the raw states alone are too far apart: straight pose segments between them leave the feasible set
    # (OMPL's ConstrainedMotionValidator checks the geodesic, not the straight segment the robot would execute)
    assert not cablenav.verify_path(robot1, raw).feasible


def test_native_projection_on_the_sphere():
    p = cablenav.load_problem(ROBOT2_Q2_Q3)
    ip = ompl_interop.make_atlas_problem(p, native_projection=True, seed=2)
    assert isinstance(ip.ompl_constraint, ompl_interop.NativeProjectionConstraint)
    ip.solve(60.0)
    assert ip.solved()
    poses = ip.solution_poses()
    v = cablenav.verify_path(p, poses)
    assert v.motion_residual < 1e-6  # on the sphere of Eq. 17
    assert v.feasible, v.first_violation
