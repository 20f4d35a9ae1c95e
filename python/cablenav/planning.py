"""Planning and path verification: the friendly front ends of the C++ problem layer.

- :func:`plan` solves a problem's query with one planner ("planner:space" or a continuation planner), in C++,
  and returns a :class:`PlanResult` whose path (densified, poses) has been verified;
- :func:`verify_path` checks any path of poses with the closed-form margins along every straight pose
  segment (the same verifier every planner's output goes through) and returns a :class:`Verification`;
- :class:`Planner` keeps one planning context across queries (the continuation planner's atlas is reused),
  and exposes the atlas as an :class:`Atlas` table;
- :class:`Constraint` is the navigation constraint F(x) = 0 of a problem, numpy in and out;
- :func:`planner_names`, :func:`space_names` list the accepted names.

Bad input (unknown planner, space or parameter; an infeasible start; start == goal; ...) raises
:class:`cablenav.InputError` with a one-line message naming what is wrong.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field
from typing import Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._core import InputError, Problem

__all__ = [
    "Atlas",
    "Constraint",
    "PlanResult",
    "Planner",
    "Verification",
    "continuation_planners",
    "plan",
    "plane_coordinates",
    "read_atlas_csv",
    "write_atlas_csv",
    "plane_names",
    "planner_names",
    "set_log_level",
    "space_names",
    "verify_path",
]

#: the continuation planner's names (they need no ":space")
CONTINUATION_PLANNERS = ("atlas-astar", "atlas-gbf")

ProblemLike = Union[Problem, str, "os.PathLike[str]"]


def planner_names() -> List[str]:
    """Planner names: ``atlas-astar``, ``atlas-gbf`` (the continuation planner, no space) and OMPL's geometric
    planners by their lower-case names (each followed by ``:space``)."""
    return list(_core.planner_names())


def space_names() -> List[str]:
    """Space names accepted after ``planner:`` (atlas, projected, tangent-bundle, pointwise, pointwise-naive)."""
    return list(_core.space_names())


def continuation_planners() -> Tuple[str, ...]:
    """The continuation planner's names."""
    return CONTINUATION_PLANNERS


def set_log_level(level: str) -> None:
    """Level of OMPL's console messages on stderr: "debug", "info", "warn" (the default), "error" or "none"."""
    _core.set_log_level(str(level))


def _as_problem(problem: ProblemLike) -> Problem:
    if isinstance(problem, Problem):
        return problem
    if isinstance(problem, (str, os.PathLike)):
        return _core.load_problem(os.fspath(problem))
    raise TypeError(f"expected a cablenav.Problem or the path of a problem file, got {type(problem).__name__}")


def _param_value(name: str, value) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "1" if value else "0"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if not math.isfinite(v):
            raise InputError(f"parameter {name}: expected a finite number, got {v!r}")
        return repr(v)
    if isinstance(value, str):
        return value
    raise InputError(f"parameter {name}: expected a number, a bool or a string, got {type(value).__name__} {value!r}")


def param_map(params: Mapping[str, object]) -> Dict[str, str]:
    """Parameters as the C++ map of strings: numbers as shortest round-trip decimals, bools as "1" / "0"."""
    return {str(k): _param_value(str(k), v) for k, v in params.items()}


def pose_array(poses, what: str = "path", allow_empty: bool = False) -> np.ndarray:
    """Poses as a C-contiguous float64 (N, 6) array, as the C++ takes them: any array-like of shape (N, 6), or one
    pose of shape (6,) as N = 1. Raises InputError naming ``what`` for other shapes, non-numbers, non-finite
    values, and (unless ``allow_empty``) for no pose at all."""
    try:
        q = np.asarray(poses, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise InputError(f"{what}: expected an array of numbers of shape (N, 6) or (6,) ({e})") from None
    if q.ndim == 1 and q.shape[0] == 6:
        q = q.reshape(1, 6)
    if q.ndim != 2 or q.shape[1] != 6:
        raise InputError(
            f"{what}: expected an array of shape (N, 6) or (6,) (x, y, z, phi, theta, sigma), got shape {q.shape}"
        )
    if len(q) == 0 and not allow_empty:
        raise InputError(f"{what}: expected at least one pose, got none")
    if not np.isfinite(q).all():
        row = int(np.flatnonzero(~np.isfinite(q).all(axis=1))[0])
        raise InputError(f"{what}: expected finite numbers, got {q[row].tolist()} in row {row}")
    return np.ascontiguousarray(q)


def _wrap(a) -> np.ndarray:
    """Angles wrapped to [-pi, pi) (model::wrapAngle), any shape."""
    a = np.asarray(a, dtype=np.float64)
    return _core.wrap_angles(a.ravel()).reshape(a.shape)


# ------------------------------------------------------------------------------------------- verification


@dataclass(frozen=True)
class Verification:
    """Result of :func:`verify_path`: every straight pose segment of a path checked with the closed-form margins.

    Margins are raw (mixed units: the problem's length unit for the 12 length margins, N for the 12 tension
    margins). Places along the path are given as (segment k, parameter t in [0, 1]) and as the path parameter
    ``k + t`` (``*_at``; pose index units)."""

    feasible: bool
    min_margin: float
    min_margin_index: int
    min_margin_name: str
    min_margin_pose: np.ndarray
    min_margin_segment: int
    min_margin_t: float
    min_margin_at: float
    min_tension_margin: float
    first_violation: Optional[str]
    first_violation_index: Optional[int]
    first_violation_name: Optional[str]
    first_violation_segment: Optional[int]
    first_violation_t: Optional[float]
    first_violation_at: Optional[float]
    first_violation_pose: Optional[np.ndarray]
    violations: int
    samples: int
    length: float
    poses: int
    motion_residual: float
    resolution: float
    # geometry (problems with obstacle.* / platform.shape / cable keys): every segment proven collision-free by
    # conservative advancement, or the first collision (its description, segment, pose, bodies); feasible then
    # also requires collision_free
    collision_checked: bool = False
    collision_free: bool = True
    first_collision: Optional[str] = None
    first_collision_segment: Optional[int] = None
    first_collision_pose: Optional[np.ndarray] = None
    first_collision_bodies: Optional[List[str]] = None
    min_obstacle_distance: Optional[float] = None
    # certification (certify=True): None when not asked for
    certified: Optional[bool] = None
    certified_min_margin: Optional[float] = None
    certified_min_margin_name: Optional[str] = None
    undecided_segments: Optional[int] = None
    certify_time: Optional[float] = None
    certify_threshold: Optional[float] = None
    refuted: Optional[str] = None

    @property
    def verified(self) -> bool:
        """Same as ``feasible``."""
        return self.feasible

    def as_dict(self) -> Dict[str, object]:
        """Plain Python values (lists for arrays), for JSON."""
        out = {}
        for k, v in self.__dict__.items():
            out[k] = v.tolist() if isinstance(v, np.ndarray) else v
        return out


def _verification(v) -> Verification:
    c = v.check
    seg = int(v.min_margin_segment)
    if c.valid:
        fv = fvi = fvn = fvs = fvt = fva = fvp = None
    else:
        fvs = int(v.first_violation_segment)
        fvt = float(c.first_violation_at)
        fva = fvs + fvt
        fvi = int(c.first_violation_index)
        fvn = _core.margin_names()[fvi] if fvi >= 0 else "singular screw Jacobian"
        fvp = np.array(c.first_violation_pose)
        fv = v.describe_violation()
    return Verification(
        feasible=bool(v.feasible),
        min_margin=float(c.min_margin),
        min_margin_index=int(c.min_margin_index),
        min_margin_name=c.min_margin_name,
        min_margin_pose=np.array(c.min_margin_pose),
        min_margin_segment=seg,
        min_margin_t=float(c.min_margin_at),
        min_margin_at=seg + float(c.min_margin_at),
        min_tension_margin=float(c.min_tension_margin),
        first_violation=fv,
        first_violation_index=fvi,
        first_violation_name=fvn,
        first_violation_segment=fvs,
        first_violation_t=fvt,
        first_violation_at=fva,
        first_violation_pose=fvp,
        violations=int(c.violations),
        samples=int(c.samples),
        length=float(v.length),
        poses=int(v.poses),
        motion_residual=float(v.motion_residual),
        resolution=float(v.resolution),
        **_collision_fields(v),
    )


def _collision_fields(v) -> Dict[str, object]:
    """The verifier's collision result (see Verification)."""
    if not v.collision_checked:
        return {}
    c = v.collision
    hit = not v.collision_free
    return dict(
        collision_checked=True,
        collision_free=bool(v.collision_free),
        first_collision=f"segment {int(v.collision_segment)}: {c['description']}" if hit else None,
        first_collision_segment=int(v.collision_segment) if hit else None,
        first_collision_pose=np.array(c["pose"]) if hit else None,
        first_collision_bodies=list(c["bodies"]) if hit else None,
        min_obstacle_distance=float(v.min_obstacle_distance) if math.isfinite(v.min_obstacle_distance) else None,
    )


def certification(problem: Problem, q: np.ndarray, threshold: float = 0.0) -> Dict[str, object]:
    """Certify a pose array (see :func:`verify_path`); the certification fields of :class:`Verification`."""
    c = _core.certify_path(problem, q, float(threshold))
    refuted = None
    if c.refuted:
        refuted = (
            f"segment {c.refuted_segment} (t = {c.violation_t:.6g}) at pose ({', '.join(f'{v:.6g}' for v in c.violation_pose)}): "
            f"{c.violation_name} < {c.violation_upper_bound:.6g} (proved)"
        )
    return dict(
        certified=bool(c.certified),
        certified_min_margin=float(c.certified_min_margin) if c.certified else None,
        certified_min_margin_name=c.certified_min_margin_name if c.certified else None,
        undecided_segments=int(c.undecided_segments),
        certify_time=float(c.time),
        certify_threshold=float(threshold),
        refuted=refuted,
    )


def verify_path(
    problem: ProblemLike, path, resolution: Optional[float] = None, certify: bool = False, threshold: float = 0.0
) -> Verification:
    """Verify a path of poses, and with ``certify=True`` certify it.

    Verification is a sample test ("verified at resolution rho"). Certification is a proof: every margin >=
    ``threshold`` (its unit; 0: wrench feasibility) for every pose of every straight segment, by interval
    enclosures with outward rounding and bisection. ``certified`` is True only when every segment is proven;
    ``refuted`` describes a pose proven below the threshold; ``undecided_segments`` counts segments left
    undecided at the bisection limits (never certified). ``certified_min_margin`` is a proven lower bound of
    the smallest margin (its name in ``certified_min_margin_name``).

    Every straight segment between consecutive poses (phi, sigma the short way round) is checked with the
    closed-form wrench-feasibility margins, with adaptive steps of at most ``resolution`` ambient units (rad, or
    position / position scale; default: the problem's ``space.motion_resolution``, else
    :data:`cablenav.MOTION_RESOLUTION`), every infeasible sample counted; ``resolution`` of the result is the one
    used.

    Parameters
    ----------
    problem:
        a :class:`Problem` or the path of a problem file.
    path:
        array-like (K, 6) of poses (x, y, z, phi, theta, sigma).

    Returns
    -------
    Verification
        ``feasible``, the smallest margin and where it is, the first violation (a description, or None),
        ``violations``, ``samples``, ``length`` (in the problem's cost metric), ...
    """
    pb = _as_problem(problem)
    q = pose_array(path)
    r = None if resolution is None else float(resolution)
    if r is not None and not (math.isfinite(r) and r > 0):
        raise InputError(f"resolution: expected a positive number, got {resolution!r}")
    v = _core.verify_path(pb, q, r, True)
    out = _verification(v)
    if certify:
        if not math.isfinite(float(threshold)):
            raise InputError(f"threshold: expected a finite number, got {threshold!r}")
        cert = certification(pb, q, threshold)
        # with geometry, "certified" also needs the verifier's collision proof (conservative advancement)
        if out.collision_checked and not out.collision_free:
            cert["certified"] = False
        out = dataclasses.replace(out, **cert)
    return out


# ----------------------------------------------------------------------------------------------- planning


@dataclass(frozen=True)
class PlanResult:
    """What one planning run produced.

    ``solved``: the planner returned an exact solution; ``verified``: and its path passed :func:`verify_path`.
    ``path`` is the densified path, (K, 6) poses (consecutive poses at most :data:`cablenav.OUTPUT_STEP` ambient
    units apart), empty (0, 6) when not solved. ``min_margin``, ``length``, ... come from the verification (NaN
    when there is no path). ``status`` is OMPL's planner status ("Exact solution", "Timeout", ...), or
    "Infeasible" when the continuation planner proved that no path exists at its resolution; ``message`` the
    continuation planner's own explanation ("goal reached: ...", "no path at resolution r = ...")."""

    planner: str
    status: str
    message: str
    solved: bool
    verified: bool
    time: float
    states: int
    charts: int
    path: np.ndarray
    length: float
    violations: int
    samples: int
    min_margin: float
    min_margin_name: Optional[str]
    min_tension_margin: float
    first_violation: Optional[str]
    verification: Optional[Verification] = field(repr=False, default=None)

    def as_dict(self) -> Dict[str, object]:
        """The scalar fields as plain Python values (no path, no verification), for JSON."""
        return {k: v for k, v in self.__dict__.items() if k not in ("path", "verification")}


def _plan_result(r, charts: Optional[int] = None) -> PlanResult:
    """The PlanResult of a solve(); its verification reports the resolution it ran at (the context's)."""
    path = np.array(r.path).reshape(-1, 6)
    nan = float("nan")
    ver = _verification(r.verification) if r.solved and len(path) else None
    return PlanResult(
        planner=r.planner,
        status=r.status,
        message=r.message,
        solved=bool(r.solved),
        verified=bool(r.verified),
        time=float(r.time),
        states=int(r.states),
        charts=int(r.charts if charts is None else charts),
        path=path,
        length=ver.length if ver else nan,
        violations=ver.violations if ver else 0,
        samples=ver.samples if ver else 0,
        min_margin=ver.min_margin if ver else nan,
        min_margin_name=ver.min_margin_name if ver else None,
        min_tension_margin=ver.min_tension_margin if ver else nan,
        first_violation=ver.first_violation if ver else None,
        verification=ver,
    )


def _check_time_limit(time_limit) -> float:
    try:
        t = float(time_limit)
    except (TypeError, ValueError):
        raise InputError(f"time limit: expected a positive number of seconds, got {time_limit!r}") from None
    if not (math.isfinite(t) and t > 0):
        raise InputError(f"time limit: expected a positive number of seconds, got {time_limit!r}")
    return t


def _seed(seed) -> None:
    if seed is None:
        return
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= int(seed) < 2**32:
        raise InputError(f"seed: expected an integer in [0, 2^32), got {seed!r}")
    _core.seed_random(int(seed))


def plan(
    problem: ProblemLike,
    planner: str = "rrtconnect:atlas",
    time_limit: float = 30.0,
    seed: Optional[int] = None,
    **params,
) -> PlanResult:
    """Plan the problem's query (start → goal) with one planner, in C++, and verify the path.

    Parameters
    ----------
    problem:
        a :class:`Problem` or the path of a problem file.
    planner:
        "planner:space" (e.g. "rrtconnect:atlas", "kpiece1:projected", "rrtconnect:pointwise") or a continuation
        planner, "atlas-astar" / "atlas-gbf"; see :func:`planner_names`, :func:`space_names`.
    time_limit:
        seconds.
    seed:
        seeds OMPL's random number generators before the planner is built (deterministic runs).
    params:
        space parameters (rho, epsilon, alpha, exploration, delta, lambda, max_charts_per_extension, separated,
        backoff, position_scale, position_bound, motion_resolution) and planner parameters by their OMPL names
        (range, ...; for atlas-astar / atlas-gbf: radius, epsilon, alpha, beta, max_charts, smoothing,
        lazy_confirmation, partial_expansion, lazy_polytopes, goal_steps). Values may
        be numbers, bools or strings. They override the problem file's [space] and [planner] sections.

    Raises
    ------
    InputError
        unknown planner, space or parameter, a bad parameter value, an infeasible start or goal (naming the
        violated margins), start == goal, a start off the motion constraint.
    """
    pb = _as_problem(problem)
    t = _check_time_limit(time_limit)
    p = param_map(params)
    _seed(seed)
    ctx = _core.PlanningContext(pb, str(planner), p)
    r = _core.solve(ctx, t)
    return _plan_result(r, ctx.chart_count if ctx.has_continuation else None)


# -------------------------------------------------------------------------------------------------- atlas


def plane_names(problem: Problem) -> Optional[Tuple[str, str]]:
    """The two coordinates of the picture plane of a 2-D motion: the two free pose coordinates of a slice, or
    ("alpha1", "alpha2") for the sphere task with fixed torsion; None for other motions."""
    names = _core.pose_coordinate_names()
    if problem.motion == "slice" and problem.motion_dimension == 2:
        free = [n for n in names if n not in problem.fixed]
        return (free[0], free[1])
    if problem.motion == "sphere" and problem.motion_dimension == 2:
        return ("alpha1", "alpha2")
    return None


def plane_coordinates(problem: Problem, poses, unwrap: bool = False) -> np.ndarray:
    """Picture-plane coordinates (K, 2) of poses for a 2-D motion (see :func:`plane_names`): the slice's free pose
    coordinates, or (alpha1, alpha2) of the sphere task (from the angles: alpha1 = phi + pi, alpha2 = pi/2 -
    theta); periodic ones wrapped to [-pi, pi), or unwrapped along the sequence with ``unwrap``."""
    plane = plane_names(problem)
    if plane is None:
        raise InputError(
            f"{problem.name}: the motion ({problem.motion}, dimension {problem.motion_dimension}) is not 2-D"
        )
    q = np.ascontiguousarray(np.asarray(poses, dtype=np.float64).reshape(-1, 6))
    if problem.motion == "sphere":
        # (alpha1, alpha2) from the angles (Eq. 17, in the C++ motion map: also past the pole alpha2 = pi/2, where
        # the position alone no longer tells alpha1); alpha1 comes wrapped
        out = np.array(_core.motion_map(problem).coordinates_of(q)).reshape(len(q), -1)[:, :2]
        if unwrap:
            out[:, 0] = np.unwrap(out[:, 0])
        return out
    names = _core.pose_coordinate_names()
    i, j = names.index(plane[0]), names.index(plane[1])
    out = q[:, [i, j]].copy()
    for c, n in enumerate(plane):
        if n in ("phi", "sigma"):
            out[:, c] = np.unwrap(out[:, c]) if unwrap else _wrap(out[:, c])
    return out


def _ccw(points: np.ndarray) -> np.ndarray:
    """Vertices of a convex polygon ordered counter-clockwise around their mean (always inside; the chart centre
    need not be: a neighbour with a larger ball can cut it off its own cell)."""
    if len(points) < 3:
        return points
    m = points.mean(axis=0)
    ang = np.arctan2(points[:, 1] - m[1], points[:, 0] - m[0])
    return points[np.argsort(ang, kind="stable")]


@dataclass(frozen=True)
class Atlas:
    """The continuation planner's atlas, one entry per chart.

    ``centres`` (N, 6) are the chart centres as poses (angles as the planner keeps them: wrapped), ``y`` their
    motion coordinates, ``ambient`` (N, n) the manifold states; ``radius``, ``open``, ``frontier`` (N,);
    ``edges`` the atlas-graph neighbours of each chart. ``polygons`` are the vertices of each chart's polytope
    mapped to poses (unordered, (V, 6)). For 2-D motions, ``plane`` (N, 2) and ``polygon_plane`` (list of (V, 2),
    counter-clockwise, contiguous around the centre: may reach past +-pi) are the picture-plane
    coordinates (:func:`plane_names`); None otherwise."""

    centres: np.ndarray
    y: np.ndarray
    ambient: np.ndarray
    radius: np.ndarray
    open: np.ndarray
    frontier: np.ndarray
    edges: List[Tuple[int, ...]]
    polygons: List[np.ndarray]
    plane_names: Optional[Tuple[str, str]]
    plane: Optional[np.ndarray]
    polygon_plane: Optional[List[np.ndarray]]

    def __len__(self) -> int:
        return len(self.radius)

    @classmethod
    def from_context(cls, problem: Problem, ctx) -> Atlas:
        t = ctx.atlas_table()
        plane = plane_names(problem)
        centres = np.array(t["poses"]).reshape(-1, 6)
        ys = np.array(t["y"]).reshape(len(centres), -1)
        plane_xy = poly_xy = None
        if plane is not None:
            if problem.motion == "sphere":
                plane_xy = ys[:, :2].copy()
                polys = [np.array(p).reshape(-1, ys.shape[1])[:, :2] for p in t["polygon_y"]]
            else:
                names = _core.pose_coordinate_names()
                idx = [names.index(plane[0]), names.index(plane[1])]
                plane_xy = centres[:, idx].copy()
                polys = [np.array(p).reshape(-1, 6)[:, idx] for p in t["polygon_poses"]]
            poly_xy = [_ccw(p) for p in polys]
        return cls(
            centres=centres,
            y=ys,
            ambient=np.array(t["centres"]).reshape(len(centres), -1),
            radius=np.array(t["radius"], dtype=float).reshape(-1),
            open=np.array(t["open"], dtype=bool).reshape(-1),
            frontier=np.array(t["frontier"], dtype=bool).reshape(-1),
            edges=[tuple(int(e) for e in es) for es in t["edges"]],
            polygons=[np.array(p).reshape(-1, 6) for p in t["polygon_poses"]],
            plane_names=plane,
            plane=plane_xy,
            polygon_plane=poly_xy,
        )


#: columns of an atlas CSV (see write_atlas_csv)
ATLAS_COLUMNS = ("id", "x", "y", "z", "phi", "theta", "sigma", "radius", "open", "frontier", "edges", "polygon")


def write_atlas_csv(path, atlas: Atlas) -> None:
    """Write an atlas as CSV, one chart per line, columns :data:`ATLAS_COLUMNS`: chart id (0-based, the ids
    edges refer to), its centre as a pose (x, y, z, phi, theta, sigma; angles wrapped), radius (ambient units),
    open and frontier (1 / 0), edges (space-separated ids of its atlas-graph neighbours) and, for 2-D motions,
    the polygon: the vertices' picture-plane coordinates (:func:`plane_names`) as "a1 b1;a2 b2;...",
    counter-clockwise and contiguous around the centre (they may reach past +-pi); empty otherwise.
    Numbers at full precision (shortest round-trip decimals)."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        f.write(",".join(ATLAS_COLUMNS) + "\n")
        for i in range(len(atlas)):
            q = atlas.centres[i].copy()
            q[3], q[5] = _core.wrap_angle(q[3]), _core.wrap_angle(q[5])
            poly = ""
            if atlas.polygon_plane is not None:
                poly = ";".join(f"{float(a)!r} {float(b)!r}" for a, b in atlas.polygon_plane[i])
            row = [
                str(i),
                *(repr(float(v)) for v in q),
                repr(float(atlas.radius[i])),
                "1" if atlas.open[i] else "0",
                "1" if atlas.frontier[i] else "0",
                " ".join(str(e) for e in atlas.edges[i]),
                poly,
            ]
            f.write(",".join(row) + "\n")


def _atlas_number(path, no: int, fields: List[str], k: int) -> float:
    try:
        v = float(fields[k])
    except ValueError:
        v = math.nan
    if not math.isfinite(v):
        raise InputError(f"{path}: line {no}: column {ATLAS_COLUMNS[k]}: expected a finite number, got {fields[k]!r}")
    return v


def _atlas_flag(path, no: int, fields: List[str], k: int) -> bool:
    if fields[k] not in ("0", "1"):
        raise InputError(f"{path}: line {no}: column {ATLAS_COLUMNS[k]}: expected 1 or 0, got {fields[k]!r}")
    return fields[k] == "1"


def csv_records(path, columns: Sequence[str], what: str, noun: str = "values") -> Iterator[Tuple[int, List[str]]]:
    """The data rows of a CSV file whose header is ``columns`` (blank lines and lines starting with # skipped), as
    (line number, fields); every row has len(columns) fields. Raises InputError naming the file, the line and what
    was expected (``what``: e.g. "a poses CSV")."""
    header = ",".join(columns)
    try:
        with open(path, encoding="utf-8-sig", newline="") as f:
            lines = f.read().splitlines()
    except FileNotFoundError:
        raise InputError(f"{path}: cannot open the file (expected {what}, header {header})") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a directory (expected {what}, header {header})") from None
    except UnicodeDecodeError as e:
        raise InputError(f"{path}: not UTF-8 text ({e.reason}); expected {what}, header {header}") from None
    except OSError as e:
        raise InputError(f"{path}: cannot read the file ({e.strerror})") from None
    seen_header = False
    for no, raw in enumerate(lines, start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        fields = [t.strip() for t in line.split(",")]
        if not seen_header:
            if fields != list(columns):
                raise InputError(f"{path}: line {no}: expected the header {header}, got {line!r}")
            seen_header = True
            continue
        if len(fields) != len(columns):
            raise InputError(
                f"{path}: line {no}: expected {len(columns)} comma-separated {noun} ({header}), "
                f"got {len(fields)} fields: {line!r}"
            )
        yield no, fields
    if not seen_header:
        raise InputError(f"{path}: expected the header {header}, got an empty file")


def read_atlas_csv(path, problem: Optional[Problem] = None) -> Atlas:
    """Read an atlas CSV written by :func:`write_atlas_csv` (``cablenav plan --atlas-output``). With a 2-D
    ``problem``, ``plane`` holds the centres' picture-plane coordinates. Raises InputError naming the file, the
    line and what was expected."""
    centres, radius, is_open, frontier, edges, polys = [], [], [], [], [], []
    for no, fields in csv_records(path, ATLAS_COLUMNS, "an atlas CSV", "fields"):
        try:
            ident = int(fields[0])
        except ValueError:
            ident = -1
        if ident != len(centres):
            raise InputError(
                f"{path}: line {no}: column id: expected {len(centres)} (ids in order from 0), got {fields[0]!r}"
            )
        centres.append([_atlas_number(path, no, fields, k) for k in range(1, 7)])
        radius.append(_atlas_number(path, no, fields, 7))
        is_open.append(_atlas_flag(path, no, fields, 8))
        frontier.append(_atlas_flag(path, no, fields, 9))
        try:
            edges.append(tuple(int(e) for e in fields[10].split()))
        except ValueError:
            raise InputError(
                f"{path}: line {no}: column edges: expected space-separated chart ids, got {fields[10]!r}"
            ) from None
        poly = []
        for vertex in filter(None, (v.strip() for v in fields[11].split(";"))):
            try:
                a, b = (float(t) for t in vertex.split())
            except ValueError:
                raise InputError(
                    f"{path}: line {no}: column polygon: expected vertices \"a b\" separated by ';', got {vertex!r}"
                ) from None
            if not (math.isfinite(a) and math.isfinite(b)):
                raise InputError(f"{path}: line {no}: column polygon: expected finite numbers, got {vertex!r}")
            poly.append((a, b))
        polys.append(np.array(poly, dtype=float).reshape(-1, 2))
    n = len(centres)
    for i, es in enumerate(edges):
        bad = [e for e in es if not 0 <= e < n]
        if bad:
            raise InputError(f"{path}: chart {i}: edges: expected chart ids in [0, {n}), got {bad[0]}")
    cq = np.array(centres, dtype=float).reshape(-1, 6)
    plane = plane_names(problem) if problem is not None else None
    has_polys = any(len(p) for p in polys)
    return Atlas(
        centres=cq,
        y=np.empty((n, 0)),
        ambient=np.empty((n, 0)),
        radius=np.array(radius, dtype=float),
        open=np.array(is_open, dtype=bool),
        frontier=np.array(frontier, dtype=bool),
        edges=edges,
        polygons=[np.empty((0, 6)) for _ in range(n)],
        plane_names=plane,
        plane=plane_coordinates(problem, cq) if plane is not None else None,
        polygon_plane=polys if (has_polys or plane is not None) else None,
    )


# ------------------------------------------------------------------------------------------------ Planner


class Planner:
    """One planning context kept across queries.

    With the continuation planner (``atlas-astar``, ``atlas-gbf``, the default) the atlas built by earlier
    queries is reused: a query whose start and goal are already covered creates no new charts. Any other
    "planner:space" works too (each query then starts afresh, except for the atlas space's own charts).

    >>> p = Planner("benchmarks/problems/robot1_qs_qg.cfg", "atlas-gbf")   # doctest: +SKIP
    >>> r1 = p.plan()                      # the problem's start and goal
    >>> r2 = p.plan(start=some_pose)       # the same goal, another start: set_query, atlas kept
    """

    def __init__(self, problem: ProblemLike, planner: str = "atlas-astar", seed: Optional[int] = None, **params):
        self._problem = _as_problem(problem)
        self._spec = str(planner)
        self._params = param_map(params)
        self._seed = seed
        self._build()

    def _build(self) -> None:
        _seed(self._seed)
        self._ctx = _core.PlanningContext(self._problem, self._spec, self._params)
        self._queries = 0

    @property
    def problem(self) -> Problem:
        """The problem, with the start and goal of the current query."""
        return self._ctx.problem

    @property
    def planner(self) -> str:
        return self._spec

    @property
    def context(self):
        """The C++ planning context (cablenav._core.PlanningContext)."""
        return self._ctx

    @property
    def charts(self) -> int:
        """Charts of the atlas (the continuation planner's, else the atlas space's; 0 for other spaces)."""
        return int(self._ctx.chart_count if self._ctx.has_continuation else self._ctx.charts)

    @property
    def queries(self) -> int:
        """Number of plan() calls since construction or clear()."""
        return self._queries

    def plan(self, start=None, goal=None, time_limit: float = 30.0) -> PlanResult:
        """Solve a query: the problem's start and goal on the first call when None; later calls re-target the same
        context (start / goal default to the current ones), keeping the atlas."""
        t = _check_time_limit(time_limit)
        if self._queries > 0 or start is not None or goal is not None:
            cur = self._ctx.problem
            s = cur.start if start is None else pose_array(start, "start")[0]
            g = cur.goal if goal is None else pose_array(goal, "goal")[0]
            self._ctx.set_query(s, g)
        r = _core.solve(self._ctx, t)
        self._queries += 1
        return _plan_result(r, self.charts if self._ctx.has_continuation else None)

    def atlas(self) -> Atlas:
        """The continuation planner's atlas (raises InputError for other planners)."""
        return Atlas.from_context(self._problem, self._ctx)

    def clear(self) -> None:
        """Drop the atlas and every query: a fresh context on the original problem."""
        self._build()

    def __repr__(self) -> str:
        return f"Planner({self._spec!r}, problem={self._problem.name!r}, charts={self.charts}, queries={self._queries})"


# --------------------------------------------------------------------------------------------- constraint


class Constraint(_core.Constraint):
    """The navigation constraint F(x) = 0 of a problem, numpy in and out (the C++ ompl::base::Constraint).

    ``Constraint(problem, manifold=None)``: manifold "reduced" or "full" (None: the problem's ``manifold`` key,
    else reduced). x = (y, auxiliary variables), y the motion coordinates (positions divided by
    ``position_scale``). Methods: ``function(x)`` (co,), ``jacobian(x)`` (co, n), ``project(x)`` → (ok, x),
    ``lift(pose)`` → x, ``pose(x)``, ``bounds()`` → (lo, hi), ``is_valid(x)``; and the allocation-free
    ``function_into``, ``jacobian_into``, ``project_in_place``."""

    def __init__(
        self,
        problem: ProblemLike,
        manifold: Optional[str] = None,
        position_scale: Optional[float] = None,
        position_bound: Optional[float] = None,
    ):
        super().__init__(_as_problem(problem), manifold, position_scale, position_bound)

    # array-likes (lists, ints) are converted here; the *_into variants and project_in_place take float64
    # arrays as they are (no copies: they write into them)
    def function(self, x) -> np.ndarray:
        return super().function(_vector(x, "x"))

    def jacobian(self, x) -> np.ndarray:
        return super().jacobian(_vector(x, "x"))

    def project(self, x) -> Tuple[bool, np.ndarray]:
        return super().project(_vector(x, "x"))

    def distance(self, x) -> float:
        return super().distance(_vector(x, "x"))

    def is_satisfied(self, x) -> bool:
        return super().is_satisfied(_vector(x, "x"))

    def in_positive_branch(self, x) -> bool:
        return super().in_positive_branch(_vector(x, "x"))

    def is_valid(self, x) -> bool:
        return super().is_valid(_vector(x, "x"))

    def pose(self, x) -> np.ndarray:
        return super().pose(_vector(x, "x"))

    def lift(self, pose) -> np.ndarray:
        return super().lift(pose_array(pose, "pose")[0])

    def lift_failure(self, pose) -> str:
        return super().lift_failure(pose_array(pose, "pose")[0])


def _vector(x, what: str) -> np.ndarray:
    if isinstance(x, np.ndarray) and x.dtype == np.float64 and x.ndim == 1:
        return x
    try:
        v = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise InputError(f"{what}: expected a vector of numbers ({e})") from None
    if v.ndim != 1:
        raise InputError(f"{what}: expected a vector (1-D), got shape {v.shape}")
    return v
