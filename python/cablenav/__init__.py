"""cablenav: wrench-feasible motion planning for cable-driven hexapods.

The C++ core lives in the private extension ``cablenav._core``; this package re-exports it and adds the
friendly front ends:

- :func:`load_problem` reads a problem file (OMPL.app-style INI) into a :class:`Problem`;
- :func:`evaluate` runs the closed-form wrench-feasibility test (navigation-manifold.md §3) on N poses, the
  loop in C++, and returns an :class:`Evaluation` of numpy arrays;
- :func:`margin_names` names the 24 margin columns;
- :func:`plan` plans a problem's query with any planner (the continuation planner ``atlas-astar`` /
  ``atlas-gbf`` or an OMPL planner on a space, ``rrtconnect:atlas``, ...) and verifies the path;
  :class:`Planner` keeps the atlas across queries; :func:`verify_path` checks any path of poses;
- :class:`Constraint` is the navigation constraint F(x) = 0 (numpy in and out); the optional module
  :mod:`cablenav.ompl_interop` wraps it as an ``ompl.base.Constraint`` for the official ``ompl`` bindings.

Bad input raises :class:`InputError` (a ``ValueError``) or its subclass :class:`ProblemFileError`, whose
message names the file, the key and the expected form.
"""

from __future__ import annotations

from typing import Union

from . import _core
from ._core import (
    MOTION_RESOLUTION,
    OUTPUT_STEP,
    Evaluation,
    HexapodModel,
    InputError,
    Problem,
    ProblemFileError,
    SphereTask,
    get_log_level,
    load_problem,
    margin_names,
    parse_problem,
    pose_coordinate_names,
    problem_keys,
    rotation,
    wrap_angle,
)
from ._version import __version__
from .corridor import Corridor, det_j_certificate, widest_corridor
from .show import show  # 3-D view (the module stays importable as `from cablenav.show import ...`)
from .planning import (
    Atlas,
    Constraint,
    Planner,
    PlanResult,
    Verification,
    plan,
    planner_names,
    pose_array,
    set_log_level,
    space_names,
    verify_path,
)

__all__ = [
    "MOTION_RESOLUTION",
    "OUTPUT_STEP",
    "Atlas",
    "Constraint",
    "Corridor",
    "Evaluation",
    "HexapodModel",
    "InputError",
    "PlanResult",
    "Planner",
    "Problem",
    "ProblemFileError",
    "SphereTask",
    "Verification",
    "__version__",
    "det_j_certificate",
    "show",
    "evaluate",
    "get_log_level",
    "load_problem",
    "margin_names",
    "parse_problem",
    "plan",
    "planner_names",
    "pose_coordinate_names",
    "problem_keys",
    "rotation",
    "set_log_level",
    "space_names",
    "verify_path",
    "widest_corridor",
    "wrap_angle",
]

# tracebacks and reprs say cablenav.InputError, not cablenav._core.InputError
for _cls in (Evaluation, HexapodModel, InputError, Problem, ProblemFileError, SphereTask):
    try:
        _cls.__module__ = "cablenav"
    except (AttributeError, TypeError):  # pragma: no cover - immutable type on some Python versions
        pass
del _cls


def evaluate(problem: Union[Problem, HexapodModel], poses) -> Evaluation:
    """Evaluate the wrench feasibility of N poses.

    Parameters
    ----------
    problem:
        a :class:`Problem` (its robot and load are used) or a :class:`HexapodModel`.
    poses:
        array-like of shape (N, 6), rows (x, y, z, phi, theta, sigma) in the problem's length unit and rad;
        a single pose of shape (6,) is evaluated as N = 1.

    Returns
    -------
    Evaluation
        read-only numpy arrays ``lengths`` (N, 6), ``f0``, ``fmin``, ``fmax`` (N, 6), ``margins`` (N, 24),
        ``min_margin`` (N,), ``feasible`` (N,) bool and ``det_j`` (N,).

    Raises
    ------
    InputError
        (a ValueError) if the poses are not numbers of shape (N, 6) or (6,), or are not finite.
    """
    if isinstance(problem, Problem):
        model = problem.model
    elif isinstance(problem, HexapodModel):
        model = problem
    else:
        raise TypeError(f"evaluate: expected a cablenav.Problem or cablenav.HexapodModel, got {type(problem).__name__}")
    return _core.evaluate_poses(model, pose_array(poses, "poses", allow_empty=True))
