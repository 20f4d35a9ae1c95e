"""The det J sign certificate and the widest corridor (issue 9, items 4 and 5).

- :func:`det_j_certificate`: rigorous (Arb ball-arithmetic) enclosures of det J at the query's start and goal;
  opposite proven signs mean that no wrench-feasible path exists (J is invertible on the feasible set and det J
  is continuous along any path). ``cablenav plan`` and :func:`cablenav.plan` try it before every search
  (parameter ``precheck``, default on) and answer "Infeasible" with its message.
- :func:`widest_corridor`: the largest tension clearance with which a path exists, bracketed by bisection with
  the complete search (atlas-astar / atlas-gbf).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

import numpy as np

from . import _core
from .planning import ProblemLike, _as_problem, param_map

#: defaults of :func:`widest_corridor` (the C++ ones, problem/Corridor.h)
CORRIDOR_TOLERANCE = 2.5e-4
CORRIDOR_MAX_SEARCHES = 12
CORRIDOR_TIME_LIMIT = 60.0


def det_j_certificate(problem: ProblemLike) -> Dict[str, Any]:
    """The det J sign certificate of the problem's query.

    Returns a dict: ``proves_infeasible`` (bool), ``start`` and ``goal`` (each ``lower``, ``upper``, ``mid``,
    ``sign`` (+1, -1, 0 = the enclosure contains 0), ``precision`` in bits) and ``message`` (the reason, with
    both enclosures, in the problem's length unit cubed).
    """
    return _core.det_j_certificate(_as_problem(problem))


@dataclass
class Corridor:
    """The bracket of the widest corridor (all clearances in N).

    ``clearance_with_path``: the largest clearance at which the search found a path (verified, sampled: not a
    certified path), None if none was found; ``clearance_without_path``: the smallest clearance proven to admit
    none, with ``without_proof``: "det J certificate" (no clearance has a path), "endpoint margin" (above the
    start's / goal's own tension margin) or "exhaustion" (the complete search's Infeasible, a proof at its chart
    resolution only: a corridor narrower than the charts can be missed) and ``without_reason`` (the statement); ``searches``: one dict per search (clearance, outcome "path" / "no path" /
    "undecided", status, message, time, charts); ``path``: (K, 6) poses at the lower end.
    """

    clearance_with_path: Optional[float]
    clearance_without_path: Optional[float]
    without_proof: str
    without_reason: str
    stop_reason: str
    time: float
    searches: List[Dict[str, Any]] = field(default_factory=list)
    path: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))
    path_verified: bool = False
    path_min_tension_margin: Optional[float] = None
    det_j_start: Dict[str, Any] = field(default_factory=dict)
    det_j_goal: Dict[str, Any] = field(default_factory=dict)
    atlas_reused: bool = False

    def as_dict(self) -> Dict[str, Any]:
        """The JSON fields of ``cablenav corridor`` (without the path itself)."""
        return {
            "clearance_with_path": self.clearance_with_path,
            "clearance_without_path": self.clearance_without_path,
            "without_proof": self.without_proof,
            "without_reason": self.without_reason,
            "stop_reason": self.stop_reason,
            "searches": len(self.searches),
            "search_log": self.searches,
            "time": self.time,
            "path_verified": self.path_verified,
            "path_check": "verified: sampled closed-form check of every segment (not certified)"
            if self.path_verified
            else None,
            "path_min_tension_margin": self.path_min_tension_margin,
            "det_j_start": self.det_j_start,
            "det_j_goal": self.det_j_goal,
            "atlas_reused": self.atlas_reused,
            "atlas_reuse": "not possible: the clearance c sets the barrier scale K = 1/c of the constraint, so the "
            "charts of one clearance are not charts of another",
        }


def _number(v: float) -> Optional[float]:
    return None if v is None or not math.isfinite(v) else float(v)


def widest_corridor(
    problem: ProblemLike,
    planner: str = "atlas-astar",
    tolerance: float = CORRIDOR_TOLERANCE,
    max_searches: int = CORRIDOR_MAX_SEARCHES,
    time_limit: float = CORRIDOR_TIME_LIMIT,
    **params,
) -> Corridor:
    """The widest corridor: the largest tension clearance (N) with which a path from start to goal exists.

    Bisection on ``clearance.tension`` with the complete search ``planner`` (atlas-astar or atlas-gbf: its
    exhaustion is an Infeasible proof at its resolution). It starts from the det J certificate (if it applies,
    no clearance has a path), the upper bound min(tension margin of start, of goal) and a first probe at the
    problem's own clearance, and stops when the bracket is narrower than ``tolerance`` (N), after
    ``max_searches`` searches, or at the first search that ends undecided (a TIMEOUT after ``time_limit`` s is
    neither bound). ``params``: space / planner parameters of every search, as for :func:`cablenav.plan`.

    Raises
    ------
    InputError
        a planner that is not a complete search, a non-positive tolerance / time limit, max_searches < 1.
    """
    pb = _as_problem(problem)
    if max_searches < 1:
        raise _core.InputError("corridor: max_searches: expected at least 1")
    if not (tolerance > 0 and math.isfinite(tolerance)):
        raise _core.InputError("corridor: tolerance: expected a positive number (N)")
    if not (time_limit > 0 and math.isfinite(time_limit)):
        raise _core.InputError("corridor: time_limit: expected a positive number of seconds")
    d = _core.widest_corridor(pb, str(planner), float(tolerance), int(max_searches), float(time_limit), param_map(params))
    path = np.asarray(d["path"], dtype=np.float64).reshape(-1, 6)
    return Corridor(
        clearance_with_path=_number(d["clearance_with_path"]),
        clearance_without_path=_number(d["clearance_without_path"]),
        without_proof=d["without_proof"],
        without_reason=d["without_reason"],
        stop_reason=d["stop_reason"],
        time=float(d["time"]),
        searches=list(d["searches"]),
        path=path,
        path_verified=bool(d["path_verified"]),
        path_min_tension_margin=_number(d["path_min_tension_margin"]),
        det_j_start=dict(d["det_j_start"]),
        det_j_goal=dict(d["det_j_goal"]),
        atlas_reused=bool(d["atlas_reused"]),
    )
