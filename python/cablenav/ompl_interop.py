"""Use cablenav's navigation constraint from the official ``ompl`` Python bindings (PyPI ``ompl`` 2.x).

The two extension modules live side by side in one process but share no objects: ``ompl`` 2.x is its own OMPL
build (nanobind, another C++ string ABI), cablenav links Debian's OMPL 1.5.2. The bridge is numpy: the adapter
below is an ``ompl.base.Constraint`` subclass whose ``function`` and ``jacobian`` hand OMPL's arrays to
:class:`cablenav.Constraint` (C++, no copies), so that OMPL 2's own AtlasStateSpace, samplers and planners run
on our equations.

    >>> from cablenav import ompl_interop                                   # doctest: +SKIP
    >>> ip = ompl_interop.make_atlas_problem("benchmarks/problems/robot1_qs_qg.cfg", seed=1)
    >>> status = ip.solve(30.0)
    >>> poses = ip.solution_poses()            # densified along the manifold, (K, 6)
    >>> cablenav.verify_path(ip.problem, poses).feasible

What stays on the C++ side only: the pose-space motion validator (the straight pose segment between two states
certified with the closed-form margins, navigation-manifold.md §6) and the continuation planner. Here OMPL's
ConstrainedMotionValidator checks the discrete geodesic between states at the space's ``delta``; so
:meth:`InteropProblem.solution_poses` densifies the path along the manifold, and the result must go through
:func:`cablenav.verify_path` before anyone trusts it.

Importing this module imports ``ompl``; it raises ImportError when the package is missing.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Callable, List, Optional, Union

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou

from . import _core
from .planning import Constraint, _as_problem, param_map

__all__ = ["NavigationConstraint", "NativeProjectionConstraint", "InteropProblem", "make_atlas_problem", "state_vector"]


class NavigationConstraint(ob.Constraint):
    """An ``ompl.base.Constraint`` (ompl 2.x) evaluating cablenav's navigation constraint.

    ``function(x, out)`` and ``jacobian(x, out)`` write into OMPL's arrays through
    :meth:`cablenav.Constraint.function_into` / :meth:`~cablenav.Constraint.jacobian_into` (C++, no copy); the
    projection is OMPL's own Newton iteration, which calls them back (one Python call per evaluation). Tolerance
    and iteration count are cablenav's."""

    def __init__(self, constraint: Constraint):
        super().__init__(constraint.ambient_dimension, constraint.co_dimension, constraint.tolerance)
        self.setMaxIterations(constraint.max_iterations)
        self.cablenav_constraint = constraint
        self._function_into = constraint.function_into
        self._jacobian_into = constraint.jacobian_into

    def function(self, x, out) -> None:
        self._function_into(x, out)

    def jacobian(self, x, out) -> None:
        self._jacobian_into(x, out)


class NativeProjectionConstraint(NavigationConstraint):
    """:class:`NavigationConstraint` whose projection runs in cablenav's C++ (``NavigationConstraint::project``:
    the motion coordinates kept, every auxiliary variable lifted in closed form; exact), one Python round trip per
    projection instead of OMPL's Newton iteration with one round trip per F and per J evaluation and an SVD per
    step: about 2-3x the C++ cost instead of 50x (reduced) to 5000x (full formulation); see
    benchmarks/bench_constraint.py."""

    def project(self, x) -> bool:
        if isinstance(x, np.ndarray):
            return self.cablenav_constraint.project_in_place(x)
        # called from Python with an ompl State: project its values and write them back
        v = state_vector(x, self.getAmbientDimension())
        ok = self.cablenav_constraint.project_in_place(v)
        x.copy(v.tolist())
        return ok


def state_vector(state, n: int) -> np.ndarray:
    """The n values of an ompl (2.x) constrained / real-vector state as a numpy array."""
    return np.fromiter((state[i] for i in range(n)), dtype=float, count=n)


@dataclass
class InteropProblem:
    """A cablenav problem set up in ompl 2.x: the adapter constraint on an AtlasStateSpace, with start and goal
    (2-pi copies of the goal's angles within the bounds) lifted onto M+ and anchored, ambient bounds, and a
    validity checker calling :meth:`cablenav.Constraint.is_valid`. ``ss`` is ready to ``solve()``."""

    problem: object
    constraint: Constraint
    ompl_constraint: NavigationConstraint
    ambient_space: object
    space: object
    si: object
    ss: object
    goal: object
    start_vector: np.ndarray
    goal_vectors: List[np.ndarray]
    _states: list = field(default_factory=list, repr=False)

    @property
    def ambient_dimension(self) -> int:
        return self.constraint.ambient_dimension

    def state_vector(self, state) -> np.ndarray:
        return state_vector(state, self.ambient_dimension)

    def path_states(self, path) -> np.ndarray:
        """The states of an ompl PathGeometric as (K, n)."""
        n = self.ambient_dimension
        return np.array([state_vector(s, n) for s in path.getStates()]).reshape(-1, n)

    def path_poses(self, path) -> np.ndarray:
        """The poses (K, 6) of the states of an ompl PathGeometric (angles unwrapped, as the states hold them)."""
        return np.array([self.constraint.pose(x) for x in self.path_states(path)]).reshape(-1, 6)

    def solve(self, time_limit: float = 30.0):
        """``ss.solve(time_limit)``; returns OMPL's PlannerStatus."""
        return self.ss.solve(float(time_limit))

    def solved(self) -> bool:
        return bool(self.ss.haveExactSolutionPath())

    def solution_poses(self, interpolate: bool = True) -> np.ndarray:
        """Poses of the solution path; with ``interpolate``, densified first along the manifold (PathGeometric's
        interpolate(): the discrete geodesic between consecutive states, at the space's delta)."""
        path = og.PathGeometric(self.ss.getSolutionPath())
        if interpolate:
            path.interpolate()
        return self.path_poses(path)


def make_atlas_problem(
    problem: Union[object, str, os.PathLike[str]],
    planner: Union[None, str, Callable] = "rrtconnect",
    manifold: Optional[str] = None,
    native_projection: bool = False,
    seed: Optional[int] = None,
    delta: Optional[float] = None,
    lambda_: Optional[float] = None,
    rho: Optional[float] = None,
    epsilon: Optional[float] = None,
    alpha: Optional[float] = None,
    exploration: Optional[float] = None,
    max_charts_per_extension: Optional[int] = None,
    separated: Optional[bool] = None,
    position_bound: Optional[float] = None,
    log_level: Optional[str] = "warn",
) -> InteropProblem:
    """Build an ompl 2.x ``AtlasStateSpace`` + ``ConstrainedSpaceInformation`` + ``SimpleSetup`` for a cablenav
    problem (a :class:`cablenav.Problem` or the path of a problem file).

    ``planner``: "rrtconnect" (default), "rrt", "kpiece1", "prm", "est", "bitstar" ... (an ``ompl.geometric``
    class by lower-case name), a callable ``si -> planner``, or None (SimpleSetup's default). ``manifold``:
    "reduced" / "full" / None (the problem's). ``native_projection``: project in cablenav's C++
    (:class:`NativeProjectionConstraint`; much cheaper, recommended) instead of OMPL's generic Newton iteration
    (the default, so that OMPL runs its own algorithms on nothing but our F and J). ``seed``:
    ``ompl.util.RNG.setSeed`` before anything samples. ``delta`` ... ``separated``: the constrained / atlas space
    parameters (OMPL's defaults when None). ``log_level``: ompl 2.x's console level ("warn" default, "info",
    "error", "none"; None leaves it).
    """
    pb = _as_problem(problem)
    if log_level is not None:
        levels = {
            "debug": ou.LOG_DEBUG,
            "info": ou.LOG_INFO,
            "warn": ou.LOG_WARN,
            "error": ou.LOG_ERROR,
            "none": ou.LOG_NONE,
        }
        if log_level not in levels:
            raise _core.InputError(f"log_level: expected one of {', '.join(levels)}, got {log_level!r}")
        ou.setLogLevel(levels[log_level])
    if seed is not None:
        # quietly, as cablenav.seed_random: ompl logs an error when generators exist already (the seed still
        # applies to every generator made afterwards: this problem's samplers and planner)
        old = ou.getLogLevel()
        ou.setLogLevel(ou.LOG_NONE)
        ou.RNG.setSeed(int(seed) if int(seed) != 0 else 1)
        ou.setLogLevel(old)

    # the query as cablenav's own contexts see it (validated; start and goal lifted onto M+, the goal as every 2-pi
    # copy of its periodic coordinates within the bounds), and the same constraint for OMPL 2.x
    params = {} if position_bound is None else {"position_bound": position_bound}
    ctx = _core.PlanningContext(pb, "rrtconnect:atlas", param_map(params), manifold)
    c = Constraint(pb, ctx.constraint.formulation, ctx.constraint.position_scale, ctx.position_bound)
    adapter = (NativeProjectionConstraint if native_projection else NavigationConstraint)(c)
    n = c.ambient_dimension
    lo, hi = c.bounds()

    rv = ob.RealVectorStateSpace(n)
    bounds = ob.RealVectorBounds(n)
    for j in range(n):
        bounds.setLow(j, float(lo[j]))
        bounds.setHigh(j, float(hi[j]))
    rv.setBounds(bounds)

    space = ob.AtlasStateSpace(rv, adapter)
    for value, setter in (
        (delta, space.setDelta),
        (lambda_, space.setLambda),
        (rho, space.setRho),
        (epsilon, space.setEpsilon),
        (alpha, space.setAlpha),
        (exploration, space.setExploration),
        (max_charts_per_extension, space.setMaxChartsPerExtension),
        (separated, space.setSeparated),
    ):
        if value is not None:
            setter(value)
    si = ob.ConstrainedSpaceInformation(space)
    ss = og.SimpleSetup(si)

    is_valid = c.is_valid

    def valid(state) -> bool:
        return bool(is_valid(np.fromiter((state[i] for i in range(n)), dtype=float, count=n)))

    ss.setStateValidityChecker(valid)

    x_start = np.asarray(ctx.start_vector)
    x_goals = [np.asarray(x) for x in ctx.goal_vectors]

    # (states made by allocState() belong to their Python objects, which delete them: never freeState() them,
    # and never wrap a state owned by OMPL, such as ProblemDefinition.getStartState(), which would be deleted twice)
    start = space.allocState()
    start.copy(x_start.tolist())
    goal = ob.GoalStates(si)
    goal_states = []
    for x in x_goals:
        g = space.allocState()
        g.copy(x.tolist())
        goal.addState(g)  # copied
        goal_states.append(g)
    ss.setStartState(start)  # copied
    ss.setGoal(goal)
    # anchor charts at start and goal copies: after setting them, before setup()
    for s in [start, *goal_states]:
        space.anchorChart(s)

    if planner is not None:
        if isinstance(planner, str):
            cls = {name.lower(): getattr(og, name) for name in dir(og) if not name.startswith("_")}.get(planner.lower())
            if cls is None or not isinstance(cls, type):
                raise _core.InputError(
                    f"planner: expected an ompl.geometric planner name (rrtconnect, rrt, ...), got {planner!r}"
                )
            ss.setPlanner(cls(si))
        else:
            ss.setPlanner(planner(si))
    ss.setup()
    return InteropProblem(
        problem=pb,
        constraint=c,
        ompl_constraint=adapter,
        ambient_space=rv,
        space=space,
        si=si,
        ss=ss,
        goal=goal,
        start_vector=np.asarray(x_start),
        goal_vectors=x_goals,
        _states=[start, *goal_states],
    )
