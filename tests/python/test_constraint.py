"""cablenav.Constraint: the navigation constraint F(x) = 0 with numpy in and out (both formulations)."""

from __future__ import annotations

import numpy as np
import pytest

import cablenav
from cablenav import _core
from conftest import ROBOT2_Q2_Q3


@pytest.fixture(params=["reduced", "full"])
def formulation(request) -> str:
    return request.param


def test_dimensions(robot1):
    r = cablenav.Constraint(robot1)
    assert r.formulation == "reduced"  # the problem's manifold key is empty: the default
    assert (r.ambient_dimension, r.co_dimension, r.manifold_dimension) == (26, 24, 2)
    f = cablenav.Constraint(robot1, manifold="full")
    assert (f.ambient_dimension, f.co_dimension, f.manifold_dimension) == (86, 84, 2)
    assert r.motion_names == ["phi", "theta"] and r.periodic == [0] and r.motion_dimension == 2
    assert r.position_scale == pytest.approx(_core.default_position_scale(robot1))
    assert r.position_bound == pytest.approx(550.0)
    s = cablenav.Constraint(ROBOT2_Q2_Q3)  # a path works too
    assert s.motion_names == ["alpha1", "alpha2"] and s.ambient_dimension == 26
    assert "reduced" in repr(r) and "phi" in repr(r)
    with pytest.raises(cablenav.InputError, match="manifold: expected full | reduced"):
        cablenav.Constraint(robot1, manifold="tiny")
    with pytest.raises(cablenav.InputError, match="position_scale"):
        cablenav.Constraint(robot1, position_scale=0)


def test_lift_is_on_the_manifold_and_valid(robot1, formulation):
    c = cablenav.Constraint(robot1, formulation)
    x = c.lift(robot1.start)
    assert x.shape == (c.ambient_dimension,)
    np.testing.assert_allclose(x[:2], robot1.start[3:5])
    assert np.abs(c.function(x)).max() < 1e-9 and c.is_satisfied(x) and c.distance(x) < 1e-9
    assert c.in_positive_branch(x) and c.is_valid(x)
    np.testing.assert_allclose(c.pose(x), robot1.start)
    lo, hi = c.bounds()
    assert lo.shape == hi.shape == x.shape and (lo <= x).all() and (x <= hi).all()
    np.testing.assert_allclose([lo[0], hi[0], lo[1], hi[1]], [-3 * np.pi, 3 * np.pi, 0, np.pi])


def test_jacobian_matches_finite_differences(robot1, formulation):
    c = cablenav.Constraint(robot1, formulation)
    x = c.lift(robot1.goal)
    J = c.jacobian(x)
    assert J.shape == (c.co_dimension, c.ambient_dimension)
    h = 1e-6
    Jn = np.empty_like(J)
    for j in range(c.ambient_dimension):
        e = np.zeros_like(x)
        e[j] = h
        Jn[:, j] = (c.function(x + e) - c.function(x - e)) / (2 * h)
    np.testing.assert_allclose(J, Jn, rtol=1e-5, atol=1e-6 * np.abs(J).max())


def test_into_variants_write_ompl_style_arrays(robot1, formulation):
    c = cablenav.Constraint(robot1, formulation)
    x = c.lift(robot1.start) + 1e-3
    out = np.zeros(c.co_dimension)
    c.function_into(x, out)
    np.testing.assert_array_equal(out, c.function(x))
    Jf = np.zeros((c.co_dimension, c.ambient_dimension), order="F")  # Eigen's (column-major) layout, as OMPL passes
    c.jacobian_into(x, Jf)
    np.testing.assert_array_equal(Jf, c.jacobian(x))
    with pytest.raises(cablenav.InputError, match="expected"):
        c.function_into(x, np.zeros(c.co_dimension + 1))
    with pytest.raises(cablenav.InputError, match="ambient state of"):
        c.function(x[:-1])
    ro = np.zeros(c.co_dimension)
    ro.setflags(write=False)
    with pytest.raises(TypeError):
        c.function_into(x, ro)


def test_projection(robot1, rng, formulation):
    c = cablenav.Constraint(robot1, formulation)
    x0 = c.lift(robot1.start)
    m = c.motion_dimension
    for _ in range(5):
        y = x0 + 1e-3 * rng.standard_normal(x0.shape) * np.maximum(np.abs(x0), 1e-2)
        ok, x = c.project(y)
        assert ok and c.is_satisfied(x) and c.is_valid(x)
        # onto M+ at the same motion coordinates: every auxiliary variable is a function of the pose there
        np.testing.assert_array_equal(x[:m], y[:m])
        np.testing.assert_allclose(x, c.lift(c.pose(y)), rtol=1e-12)
        z = y.copy()
        assert c.project_in_place(z)
        np.testing.assert_array_equal(z, x)
    # no point of M+ has an infeasible pose
    bad = x0.copy()
    bad[:2] = [0.0, 2.5]
    assert not c.project(bad)[0]


def test_lift_errors(robot1):
    c = cablenav.Constraint(robot1)
    with pytest.raises(cablenav.InputError, match="not wrench-feasible: fmin1 - f_lo"):
        c.lift([0, 0, 350, 0, 2.5, 0.593411945678])
    assert "fmin1 - f_lo" in c.lift_failure([0, 0, 350, 0, 2.5, 0.593411945678])
    assert c.lift_failure(robot1.start) == ""
    with pytest.raises(cablenav.InputError, match="not on the motion constraint"):
        c.lift([5, 0, 350, -2.3, 1.6, 0.593411945678])
    bad = c.lift(robot1.start)
    bad[2] = 2.0  # a barrier above 1: inside the margins but closer to the border than the clearance
    assert not c.is_valid(bad)


def test_context_constraint_is_the_same(robot1):
    ctx = _core.PlanningContext(robot1, "rrtconnect:atlas", {})
    k = ctx.constraint
    c = cablenav.Constraint(robot1)
    x = c.lift(robot1.start)
    np.testing.assert_array_equal(k.function(x), c.function(x))
    np.testing.assert_allclose(ctx.start_vector, x)
    assert len(ctx.goal_vectors) == 3  # the goal and its copies at phi -/+ 2 pi within +-3 pi
    assert _core.PlanningContext(robot1, "rrtconnect:pointwise", {}).constraint is None


def test_timing_helper(robot1):
    c = cablenav.Constraint(robot1)
    x = c.lift(robot1.start)
    for what in ("function", "jacobian", "function+jacobian", "project"):
        t = _core._time_constraint(c, x, 50, what)
        assert 0 < t < 0.01
    with pytest.raises(cablenav.InputError, match="what: expected"):
        _core._time_constraint(c, x, 5, "hessian")
