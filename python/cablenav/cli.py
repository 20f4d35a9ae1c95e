"""The ``cablenav`` command line.

One subcommand per task, each registered by an ``add_<name>(subparsers)`` function listed in ``COMMANDS``:
it builds its sub-parser and sets ``run`` to the function that carries it out and returns the exit code.
Subcommands: evaluate, slice, plan, verify, plot.

Every bad input — a missing file, a bad key in a problem file, a malformed CSV, a wrong option — ends the
program with exactly one line ``cablenav: error: <message>`` on stderr and exit code 2; never a traceback.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from typing import Callable, List, NoReturn, Optional, Sequence, TextIO

import numpy as np

from . import _core, corridor
from ._version import __version__

PROG = "cablenav"
EXIT_BAD_INPUT = 2
POSE_COLUMNS = tuple(_core.pose_coordinate_names())  # x y z phi theta sigma


class CliError(Exception):
    """Bad command-line input that is not an InputError from the library."""


def _one_line(message: str) -> str:
    return " ".join(str(message).split())


def fail(message: str) -> NoReturn:
    """Print the one-line error and exit 2."""
    sys.stderr.write(f"{PROG}: error: {_one_line(message)}\n")
    sys.stderr.flush()
    raise SystemExit(EXIT_BAD_INPUT)


class ArgumentParser(argparse.ArgumentParser):
    """argparse, with usage errors on one line (``cablenav: error: evaluate: ...``), exit 2."""

    def error(self, message: str) -> NoReturn:
        sub = self.prog.split()[1:]
        where = f"{' '.join(sub)}: " if sub else ""
        fail(f"{where}{message} (see '{self.prog} --help')")


# ------------------------------------------------------------------------------------------------ helpers


def _open_output(path: Optional[str]) -> TextIO:
    if path is None:
        return sys.stdout
    parent = os.path.dirname(os.path.abspath(path))
    os.makedirs(parent, exist_ok=True)
    return open(path, "w", newline="", encoding="utf-8")


def read_poses_csv(path: str) -> np.ndarray:
    """Read a poses CSV (the C++ reader of path files, problem::readPathCsv): the header ``x,y,z,phi,theta,sigma``
    (any order, extra columns ignored) then one pose per line (blank lines and lines starting with # are
    skipped). Raises InputError naming the file, the line and what was expected."""
    return np.array(_core.read_path_csv(path), dtype=float).reshape(-1, 6)


EVALUATE_COLUMNS = (
    list(POSE_COLUMNS)
    + [f"l{i}" for i in range(1, 7)]
    + [f"fmin{i}" for i in range(1, 7)]
    + [f"fmax{i}" for i in range(1, 7)]
    + ["min_margin", "feasible"]
)


def write_evaluation_csv(out: TextIO, poses: np.ndarray, e) -> None:
    """One row per pose: the pose, l1..l6, fmin1..6, fmax1..6, min_margin (repr: shortest round-trip
    decimal, inf for a singular J) and feasible (1 or 0)."""
    out.write(",".join(EVALUATE_COLUMNS) + "\n")
    table = np.concatenate([poses, e.lengths, e.fmin, e.fmax, e.min_margin[:, None]], axis=1)
    for row, ok in zip(table.tolist(), e.feasible.tolist()):
        out.write(",".join(map(repr, row)) + ("," + ("1" if ok else "0")) + "\n")


# ----------------------------------------------------------------------------------------------- evaluate


# ---------------------------------------------------------------------------------- options shared by commands


def _add_problem(p, help: str = "problem file") -> None:
    p.add_argument("problem", metavar="PROBLEM.cfg", help=help)


def _add_path(p, help: str) -> None:
    p.add_argument("path", metavar="PATH.csv", help=help)


def _add_image_output(p, help: str) -> None:
    """--output OUT.png (required) and --dpi; checked by :func:`_check_image_output`."""
    p.add_argument("--output", "-o", metavar="OUT.png", required=True, help=help)
    p.add_argument("--dpi", type=int, default=120, help="resolution of the image (default 120)")


def _check_image_output(command: str, args) -> None:
    ext = os.path.splitext(args.output)[1].lower()
    if ext not in (".png", ".svg", ".pdf"):
        raise CliError(f"{command}: --output: expected a file name ending in .png, .svg or .pdf, got {args.output!r}")
    if not 10 <= args.dpi <= 1200:
        raise CliError(f"{command}: --dpi: expected an integer in [10, 1200], got {args.dpi}")


def _add_grid_resolution(p, help: str) -> None:
    p.add_argument("--resolution", "-n", type=_resolution, default=300, metavar="N", help=help)


def add_evaluate(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "evaluate",
        help="closed-form wrench-feasibility evaluation of poses from a CSV",
        description="Evaluate the poses of a CSV file with the closed-form wrench-feasibility test of the "
        "problem's robot and load (the loop runs in C++).",
        epilog="POSES.csv: the header x,y,z,phi,theta,sigma (any order, extra columns ignored), then one pose per "
        "line (length unit of the problem, "
        "angles in rad); blank lines and lines starting with # are skipped. Output CSV columns: the six pose "
        "columns, l1..l6, fmin1..fmin6, fmax1..fmax6, min_margin, feasible (one header line). Numbers are "
        "written with full precision (shortest round-trip decimal; inf / -inf where J is singular); "
        "feasible is 1 (wrench-feasible: every length and tension margin > 0) or 0.",
    )
    _add_problem(p, "problem file ([problem] section: robot, load, limits)")
    p.add_argument("--poses", metavar="POSES.csv", required=True, help="poses to evaluate (see below)")
    p.add_argument("--output", "-o", metavar="OUT.csv", help="output CSV (default: stdout)")
    p.set_defaults(run=run_evaluate)
    return p


def run_evaluate(args) -> int:
    problem = _core.load_problem(args.problem)
    poses = read_poses_csv(args.poses)
    e = _core.evaluate_poses(problem.model, np.ascontiguousarray(poses))
    out = _open_output(args.output)
    try:
        write_evaluation_csv(out, poses, e)
    finally:
        if out is not sys.stdout:
            out.close()
    if args.output is not None:
        n = len(e)
        print(f"evaluate: {problem.name}: {int(e.feasible.sum())}/{n} poses feasible -> {args.output}")
    return 0


# -------------------------------------------------------------------------------------------------- slice


def _finite_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        v = math.nan
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return v


def _int_in(text: str, lo: int, hi: int, interval: str) -> int:
    """An integer lo <= v < hi; argparse's error names ``interval`` otherwise."""
    try:
        v = int(text)
    except ValueError:
        v = None
    if v is None or not lo <= v < hi:
        raise argparse.ArgumentTypeError(f"expected an integer in {interval}, got {text!r}")
    return v


def _resolution(text: str) -> int:
    return _int_in(text, 2, 4001, "[2, 4000]")


def add_slice(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "slice",
        help="picture of a 2-D slice of the wrench-feasible C-space (the paper's Fig. 9)",
        description="Evaluate a grid over two pose coordinates (the other four from the start pose) and draw "
        "it: feasible cells green, some tension out of range blue (a singular J counts here), some cable "
        "length out of range orange (this wins when both are out), the det J = 0 curves in red, start and "
        "goal marked.",
        epilog="Default ranges: phi and sigma [-pi, pi], theta [0, pi] (rad); x, y, z: the start's value +/- "
        "the largest cable length limit (problem units). Progress goes to stderr for grids over "
        f"{200_000:,} poses; a one-line summary (fractions, output path) to stdout.",
    )
    _add_problem(p)
    p.add_argument(
        "--vary",
        nargs=2,
        metavar=("A", "B"),
        required=True,
        help="the two pose coordinates of the axes (horizontal, vertical), among: " + " ".join(POSE_COLUMNS),
    )
    _add_grid_resolution(p, "grid points per axis (default 300)")
    p.add_argument(
        "--range",
        nargs=4,
        type=_finite_float,
        metavar=("ALO", "AHI", "BLO", "BHI"),
        dest="ranges",
        help="grid ranges of A and B (default: see below)",
    )
    _add_image_output(p, "image to write (PNG; .svg/.pdf work too)")
    p.set_defaults(run=run_slice)
    return p


def run_slice(args) -> int:
    from . import plots

    a, b = args.vary
    for v in (a, b):
        if v not in POSE_COLUMNS:
            raise CliError(f"slice: --vary: expected pose coordinate names among {' '.join(POSE_COLUMNS)}, got {v!r}")
    if a == b:
        raise CliError(f"slice: --vary: expected two different pose coordinates, got {a!r} twice")
    ranges = None
    if args.ranges is not None:
        r = args.ranges
        ranges = [(r[0], r[1]), (r[2], r[3])]
        for name, (lo, hi) in zip((a, b), ranges):
            if not lo < hi:
                raise CliError(f"slice: --range: expected LO < HI for {name}, got {lo!r} {hi!r}")
    _check_image_output("slice", args)
    problem = _core.load_problem(args.problem)

    total = args.resolution**2

    def progress(done: int, total: int) -> None:
        sys.stderr.write(f"slice: {done}/{total} poses\n")
        sys.stderr.flush()

    grid = plots.compute_slice(
        problem, (a, b), args.resolution, ranges, progress=progress if total > plots.PROGRESS_THRESHOLD else None
    )
    parent = os.path.dirname(os.path.abspath(args.output))
    os.makedirs(parent, exist_ok=True)
    plots.save_slice(grid, problem, args.output, dpi=args.dpi)
    f = grid.fractions()
    print(
        f"slice: {problem.name} ({a}, {b}), {args.resolution}x{args.resolution} poses: "
        f"{100 * f[0]:.1f}% feasible, {100 * f[1]:.1f}% tension out of range, {100 * f[2]:.1f}% length out of range "
        f"-> {args.output}"
    )
    return 0


# --------------------------------------------------------------------------------------------------- plan

EXIT_NOT_SOLVED = 1


def _json_value(v):
    """JSON-safe: non-finite floats -> None, numpy scalars and arrays -> Python values."""
    if isinstance(v, dict):
        return {str(k): _json_value(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_json_value(x) for x in v]
    if isinstance(v, np.ndarray):
        return _json_value(v.tolist())
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        f = float(v)
        return f if math.isfinite(f) else None
    return v


def print_json(obj) -> None:
    """One JSON object on one line of stdout (valid JSON: NaN and infinities become null)."""
    sys.stdout.write(json.dumps(_json_value(obj), allow_nan=False) + "\n")
    sys.stdout.flush()


def _positive_float(text: str) -> float:
    v = _finite_float(text)
    if not v > 0:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return v


def _seed_value(text: str) -> int:
    return _int_in(text, 0, 2**32, "[0, 2^32)")


def _param(text: str):
    name, sep, value = text.partition("=")
    name, value = name.strip(), value.strip()
    if not sep or not name or not value:
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text!r}")
    return name, value


def _prepare_output(path: Optional[str], ext: Sequence[str], what: str) -> None:
    """Check an output file name and create its directory before the work starts."""
    if path is None:
        return
    if os.path.splitext(path)[1].lower() not in ext:
        raise CliError(f"{what}: expected a file name ending in {' or '.join(ext)}, got {path!r}")
    if os.path.isdir(path):
        raise CliError(f"{what}: {path} is a directory")
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)


ATLAS_FORMAT = (
    "ATLAS.csv (--atlas-output): one chart per line after the header "
    "id,x,y,z,phi,theta,sigma,radius,open,frontier,edges,polygon: the chart id (0-based, the ids edges refer to), "
    "its centre as a pose (angles wrapped to [-pi, pi)), its radius (ambient units: rad, or length / position "
    "scale), open and frontier (1 or 0; a frontier chart has an invalid centre or failed motion from its parent "
    "and is never expanded; an open one still has polytope vertices outside its ball), edges (space-separated "
    "ids of its atlas-graph neighbours) and, for 2-D motions, polygon: the vertices of its polytope as "
    "'a1 b1;a2 b2;...' in the two motion coordinates (the slice's free pose coordinates in problem units / rad, "
    "or alpha1 alpha2 of the sphere task, rad), counterclockwise, contiguous around the centre "
    "(they may reach past +-pi); empty for other motions. Numbers at full precision."
)


def add_plan(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "plan",
        help="plan the problem's query with one planner and verify the path",
        description="Plan from the problem's start to its goal with a planner (the continuation planner "
        "atlas-astar / atlas-gbf, or an OMPL planner on a space, e.g. rrtconnect:atlas), in C++, then verify the "
        "densified path with the closed-form margins along every straight pose segment. Prints one JSON object "
        "on stdout: planner, problem, status, solved, verified, message, time, states, charts, length, "
        "min_margin, min_margin_name, min_tension_margin, violations, samples, first_violation, path_file, "
        "path_poses, atlas_file, seed, time_limit, certified, certified_min_margin, certified_min_margin_name, "
        "undecided_segments, certify_time (null without --certify) (NaN / infinite numbers as null). Exit 0 when "
        "solved and verified, 1 when not solved or not verified, 2 on bad input; with --certify exit 0 also needs "
        "the path certified.",
        epilog="PATH.csv (--output): the header x,y,z,phi,theta,sigma, then one pose per line at full precision, "
        "angles wrapped to [-pi, pi); consecutive poses are at most 0.01 ambient units apart (the path the "
        "verifier checked). Written only when a path was found (verified or not). " + ATLAS_FORMAT + " "
        "Parameters (--param, repeatable): space parameters rho, epsilon, alpha, exploration, delta, lambda, "
        "max_charts_per_extension, separated, backoff, position_scale, position_bound, motion_resolution, precheck "
        "(default true: the det J sign certificate answers Infeasible before any search when start and goal have "
        "proven opposite signs of det J), and planner parameters by their OMPL names (range, ...; atlas-astar / atlas-gbf: radius, epsilon, alpha, "
        "beta, max_charts, smoothing, lazy_confirmation, partial_expansion, lazy_polytopes, goal_steps); they override the problem file's [space] and [planner] sections.",
    )
    _add_problem(p)
    p.add_argument(
        "--planner",
        "-p",
        default="rrtconnect:atlas",
        metavar="SPEC",
        help="planner:space or atlas-astar / atlas-gbf (default rrtconnect:atlas)",
    )
    p.add_argument("--time-limit", "-t", type=_positive_float, default=30.0, metavar="S", help="seconds (default 30)")
    p.add_argument("--seed", type=_seed_value, metavar="N", help="seed OMPL's random numbers (deterministic runs)")
    p.add_argument("--output", "-o", metavar="PATH.csv", help="write the path here")
    p.add_argument(
        "--param", type=_param, action="append", default=[], metavar="NAME=VALUE", help="a space or planner parameter"
    )
    p.add_argument("--atlas-output", metavar="ATLAS.csv", help="write the atlas (continuation planners only)")
    p.add_argument(
        "--certify",
        action="store_true",
        help="also certify the path (a proof at threshold 0; keys certified, certified_min_margin, "
        "certified_min_margin_name, undecided_segments, certify_time, null without --certify); exit 1 unless certified",
    )
    p.add_argument("--verbose", "-v", action="store_true", help="OMPL's INFO messages (on stderr, as all of OMPL's)")
    p.set_defaults(run=run_plan)
    return p


def run_plan(args) -> int:
    from . import planning

    if args.verbose:
        _core.set_log_level("info")
    params = {}
    for name, value in args.param:
        if name in params:
            raise CliError(f"plan: --param: {name} given twice")
        params[name] = value
    _prepare_output(args.output, (".csv",), "plan: --output")
    _prepare_output(args.atlas_output, (".csv",), "plan: --atlas-output")
    problem = _core.load_problem(args.problem)
    if args.seed is not None:
        _core.seed_random(args.seed)
    ctx = _core.PlanningContext(problem, args.planner, params)
    if args.atlas_output is not None and not ctx.has_continuation:
        raise CliError(
            f"plan: --atlas-output: only the continuation planner (atlas-astar, atlas-gbf) builds an atlas to "
            f"write, got {args.planner!r}"
        )
    sys.stderr.write(f"plan: {args.planner} on {problem.name}, time limit {args.time_limit:g} s\n")
    sys.stderr.flush()
    r = _core.solve(ctx, args.time_limit)
    res = planning._plan_result(r, ctx.chart_count if ctx.has_continuation else None)

    path_file = None
    if args.output is not None and res.solved and len(res.path):
        _core.write_path_csv(args.output, np.ascontiguousarray(res.path))
        path_file = args.output
    if args.atlas_output is not None:
        planning.write_atlas_csv(args.atlas_output, planning.Atlas.from_context(problem, ctx))
    out = {"problem": problem.name, **res.as_dict()}
    cert = dict.fromkeys(
        ("certified", "certified_min_margin", "certified_min_margin_name", "undecided_segments", "certify_time")
    )
    if args.certify and res.solved and len(res.path):
        cert.update(planning.certification(problem, np.ascontiguousarray(res.path), 0.0))
    elif args.certify:
        cert["certified"] = False
    out.update(cert)
    out.update(
        path_file=path_file,
        path_poses=int(len(res.path)),
        atlas_file=args.atlas_output,
        seed=args.seed,
        time_limit=args.time_limit,
    )
    print_json(out)
    return 0 if (res.solved and res.verified and (not args.certify or out["certified"])) else EXIT_NOT_SOLVED


# ------------------------------------------------------------------------------------------------- verify


def add_verify(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "verify",
        help="verify a path of poses with the closed-form margins",
        description="Check every straight pose segment between consecutive poses of a path (phi and sigma the "
        "short way round) with the closed-form wrench-feasibility margins, with adaptive steps of at most "
        "--resolution ambient units, counting every infeasible sample. Prints one JSON object on stdout: "
        "problem, path_file, verified (= feasible), poses, samples, violations, min_margin, min_margin_name, "
        "min_margin_at (path parameter: segment index + t), min_margin_segment, min_margin_t, min_margin_pose, "
        "min_tension_margin, first_violation (a description, or null), first_violation_at, first_violation_pose, "
        "length (the problem's cost metric), motion_residual (largest distance of a pose from the motion "
        "constraint), resolution; and the certification (unless --no-certify; null then): certified (every "
        "segment proven: every margin >= --threshold at every pose, by interval enclosures), certified_min_margin "
        "and certified_min_margin_name (a proven lower bound of the smallest margin), undecided_segments "
        "(neither proven nor refuted at the bisection limits: never certified), refuted (a pose proven below the "
        "threshold, or null), certify_time (s). Exit 0 if verified and certified (verified alone with "
        "--no-certify), 1 if not, 2 on bad input.",
        epilog="PATH.csv: the header x,y,z,phi,theta,sigma (extra columns ignored), then one pose per line. "
        "Margins are raw: the problem's length unit for the length margins, N for the tension margins.",
    )
    _add_problem(p)
    _add_path(p, "the path (e.g. from 'cablenav plan --output')")
    p.add_argument(
        "--resolution",
        "-r",
        type=_positive_float,
        metavar="R",
        help=f"largest step of the check, ambient units (default {_core.MOTION_RESOLUTION:g})",
    )
    p.add_argument("--no-certify", action="store_true", help="the sampled check alone (no proof)")
    p.add_argument(
        "--threshold", type=float, default=0.0, metavar="C", help="certify every margin >= C (its unit; default 0)"
    )
    p.set_defaults(run=run_verify)
    return p


def run_verify(args) -> int:
    from . import planning

    problem = _core.load_problem(args.problem)
    poses = _core.read_path_csv(args.path)
    if not math.isfinite(args.threshold):
        raise CliError(f"verify: --threshold: expected a finite number, got {args.threshold!r}")
    v = planning.verify_path(problem, poses, args.resolution, certify=not args.no_certify, threshold=args.threshold)
    out = {"problem": problem.name, "path_file": args.path, "verified": v.feasible, **v.as_dict()}
    print_json(out)
    return 0 if v.feasible and (args.no_certify or v.certified) else EXIT_NOT_SOLVED


# --------------------------------------------------------------------------------------------------- plot


def add_plot(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "plot",
        help="picture of a path: over the C-space slice (2-D motions) and its tension envelope",
        description="Draw a path. For 2-D motions (a slice with two free coordinates, or the sphere task in "
        "(alpha1, alpha2)) the top panel shows the path over the slice picture (feasible green, tension out of "
        "range blue, length out of range orange, det J = 0 red, as 'cablenav slice'); the panel below (the only "
        "one for other motions) shows the tension envelope along the path: fmin_i and fmax_i of every cable "
        "(the band of tensions over the load's wrench ellipsoid) against the path length, with the limits f_lo "
        "and f_hi dashed, as the inset of the paper's Fig. 10. Both panels are in the one image --output.",
        epilog="--atlas ATLAS.csv (from 'cablenav plan --atlas-output', 2-D motions only): the paper's Fig. 10: "
        "the chart polygons of the atlas over the slice (drawn in greys then), closed charts green, open charts "
        "blue, frontier charts marked with a red x, the path on top. --polar: Fig. 11's polar view of a (phi, "
        "theta) slice: theta as the radius, phi as the angle (the line theta = 0 becomes the centre point).",
    )
    _add_problem(p)
    _add_path(p, "the path (header x,y,z,phi,theta,sigma)")
    _add_image_output(p, "image to write (.png, .svg or .pdf)")
    p.add_argument("--atlas", metavar="ATLAS.csv", help="draw this atlas (see below)")
    p.add_argument("--polar", action="store_true", help="polar view (theta radius, phi angle) of a (phi, theta) slice")
    _add_grid_resolution(p, "slice grid points per axis (default 300)")
    p.set_defaults(run=run_plot)
    return p


def run_plot(args) -> int:
    from . import planning, plots

    _check_image_output("plot", args)
    problem = _core.load_problem(args.problem)
    poses = _core.read_path_csv(args.path)
    plane = planning.plane_names(problem)
    if args.atlas is not None and plane is None:
        raise CliError(
            f"plot: --atlas: the atlas is drawn for 2-D motions only; {problem.name} has a {problem.motion} motion "
            f"of dimension {problem.motion_dimension}"
        )
    if args.polar and plane != ("phi", "theta"):
        raise CliError(
            f"plot: --polar: expected a slice with phi and theta free, got {problem.name}'s {problem.motion} motion"
            + (f" in ({plane[0]}, {plane[1]})" if plane else f" of dimension {problem.motion_dimension}")
        )
    atlas = planning.read_atlas_csv(args.atlas, problem) if args.atlas is not None else None
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    fig = plots.plot_path(problem, poses, atlas=atlas, polar=args.polar, resolution=args.resolution)
    plots.save_figure(fig, args.output, dpi=args.dpi)
    panels = "path over the slice and tension envelope" if plane is not None else "tension envelope"
    print(
        f"plot: {problem.name}: {len(poses)} poses, {panels}"
        + (f", {len(atlas)} charts" if atlas else "")
        + f" -> {args.output}"
    )
    return 0


# ----------------------------------------------------------------------------------------------- corridor


def add_corridor(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "corridor",
        help="the widest corridor: the largest tension clearance with which a path exists (bisection)",
        description="Bisection on clearance.tension with a complete search (atlas-astar or atlas-gbf, whose "
        "exhaustion proves Infeasible at its resolution): the det J sign certificate first (if it applies, no "
        "clearance has a path), the upper bound min(tension margin of start, of goal), a first probe at the "
        "problem's clearance, then halving the bracket. Stops when the bracket is narrower than --tolerance, "
        "after --searches searches, or at a search that ends undecided (a TIMEOUT is neither bound: reported in "
        "stop_reason). Prints one JSON object: problem, planner, clearance_with_path (N: the largest clearance "
        "with a path found and verified), clearance_without_path (N: the smallest proven without), without_proof "
        "(det J certificate, endpoint margin, or exhaustion: a proof at the chart resolution only), "
        "without_reason, stop_reason, searches (count), search_log (clearance, outcome, status, message, time, "
        "charts per search), time (s), path_file (the path at the lower end), path_verified, path_check, "
        "path_min_tension_margin, det_j_start, det_j_goal, atlas_reused. Exit 0 when both ends of the bracket "
        "are known, 1 otherwise, 2 on bad input.",
    )
    p.add_argument("problem", metavar="PROBLEM.cfg", help="problem file")
    p.add_argument("--planner", "-p", default="atlas-astar", choices=("atlas-astar", "atlas-gbf"),
                   help="the complete search (default atlas-astar)")
    p.add_argument("--tolerance", type=_positive_float, default=corridor.CORRIDOR_TOLERANCE, metavar="N",
                   help=f"stop when the bracket is narrower than this, N (default {corridor.CORRIDOR_TOLERANCE:g})")
    p.add_argument("--searches", type=int, default=corridor.CORRIDOR_MAX_SEARCHES, metavar="K",
                   help=f"at most K searches (default {corridor.CORRIDOR_MAX_SEARCHES})")
    p.add_argument("--time-limit", "-t", type=_positive_float, default=corridor.CORRIDOR_TIME_LIMIT, metavar="S",
                   help=f"seconds per search (default {corridor.CORRIDOR_TIME_LIMIT:g})")
    p.add_argument("--output", "-o", metavar="PATH.csv", help="write the path at the lower end here")
    p.add_argument(
        "--param", type=_param, action="append", default=[], metavar="NAME=VALUE", help="a space or planner parameter"
    )
    p.set_defaults(run=run_corridor)
    return p


def run_corridor(args) -> int:
    if args.searches < 1:
        raise CliError(f"corridor: --searches: expected a positive integer, got {args.searches}")
    params = {}
    for name, value in args.param:
        if name in params:
            raise CliError(f"corridor: --param: {name} given twice")
        params[name] = value
    _prepare_output(args.output, (".csv",), "corridor: --output")
    problem = _core.load_problem(args.problem)
    _core.PlanningContext(problem, args.planner, params)  # bad parameters: one error line before any work
    sys.stderr.write(f"corridor: {args.planner} on {problem.name}, up to {args.searches} searches of "
                     f"{args.time_limit:g} s\n")
    sys.stderr.flush()
    c = corridor.widest_corridor(problem, args.planner, args.tolerance, args.searches, args.time_limit, **params)
    path_file = None
    if args.output is not None and len(c.path):
        _core.write_path_csv(args.output, np.ascontiguousarray(c.path))
        path_file = args.output
    out = {"problem": problem.name, "planner": args.planner, **c.as_dict(), "path_file": path_file}
    print_json(out)
    known = c.clearance_with_path is not None and c.clearance_without_path is not None
    return 0 if known else EXIT_NOT_SOLVED
# --------------------------------------------------------------------------------------------------- show


def _pose_option(text: str) -> List[float]:
    parts = text.split(",")
    try:
        values = [float(v) for v in parts]
    except ValueError:
        values = []
    if len(values) != 6 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected 6 comma-separated numbers x,y,z,phi,theta,sigma, got {text!r}")
    return values


def add_show(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "show",
        help="3-D view of the robot, its cables and the obstacles (a picture, and an animation of a path)",
        description="Draw the robot in 3-D: base anchors and winches, the platform (its body if the problem gives "
        "platform.shape), the cables coloured by their tension margin (red: at a limit, green: a quarter of the "
        "tension range or more), the obstacles, and the path of the platform's origin. With PATH.csv: a few poses "
        "along the path (earlier ones faint, --ghosts); with --pose: that pose; otherwise the start (and the goal "
        "faint). The title says whether the drawn pose is collision-free (FCL). --animate OUT.gif|OUT.mp4 plays the "
        "path with a strip of the tension envelope below that follows the current pose.",
    )
    p.add_argument("problem", metavar="PROBLEM.cfg", help="problem file")
    p.add_argument("path", metavar="PATH.csv", nargs="?", help="a path (header x,y,z,phi,theta,sigma)")
    p.add_argument("--pose", type=_pose_option, metavar="x,y,z,phi,theta,sigma", help="draw this pose")
    p.add_argument("--output", "-o", metavar="OUT.png", help="picture to write (.png, .svg or .pdf)")
    p.add_argument("--animate", metavar="OUT.gif", help="animation of the path to write (.gif or .mp4)")
    p.add_argument("--ghosts", type=int, default=5, help="earlier path poses drawn faint (default 5)")
    p.add_argument("--frames", type=int, default=60, help="frames of the animation (default 60)")
    p.add_argument("--dpi", type=int, default=120, help="resolution of the picture (default 120)")
    p.set_defaults(run=run_show)
    return p


def run_show(args) -> int:
    from .show import Scene, animate, figure

    if args.output is None and args.animate is None:
        raise CliError("show: expected --output OUT.png and/or --animate OUT.gif")
    if args.output is not None and os.path.splitext(args.output)[1].lower() not in (".png", ".svg", ".pdf"):
        raise CliError(f"show: --output: expected a file name ending in .png, .svg or .pdf, got {args.output!r}")
    if args.animate is not None and os.path.splitext(args.animate)[1].lower() not in (".gif", ".mp4"):
        raise CliError(f"show: --animate: expected a file name ending in .gif or .mp4, got {args.animate!r}")
    if args.animate is not None and args.path is None:
        raise CliError("show: --animate: expected a PATH.csv to play")
    if args.pose is not None and args.path is not None and args.animate is None:
        raise CliError("show: give either PATH.csv or --pose for the picture, not both")
    if not 0 <= args.ghosts <= 100:
        raise CliError(f"show: --ghosts: expected an integer in [0, 100], got {args.ghosts}")
    if not 2 <= args.frames <= 2000:
        raise CliError(f"show: --frames: expected an integer in [2, 2000], got {args.frames}")
    if not 10 <= args.dpi <= 1200:
        raise CliError(f"show: --dpi: expected an integer in [10, 1200], got {args.dpi}")
    problem = _core.load_problem(args.problem)
    poses = _core.read_path_csv(args.path) if args.path is not None else None
    scene = Scene(problem)
    if args.output is not None:
        still = np.asarray([args.pose]) if args.pose is not None else (
            poses if poses is not None else np.asarray([problem.goal, problem.start]))
        fig = figure(scene, still, ghosts=args.ghosts)
        os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
        fig.savefig(args.output, dpi=args.dpi, bbox_inches="tight")
        print(f"show: {problem.name}: {len(still)} poses -> {args.output}")
    if args.animate is not None:
        n = animate(scene, poses, args.animate, frames=args.frames)
        print(f"show: {problem.name}: {n} frames -> {args.animate}")
    return 0


# ------------------------------------------------------------------------------------------------- driver

#: the subcommands, in --help order; each adds its parser and sets run=
def add_bench(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "bench",
        help="run benchmark configurations (OMPL logs), build the Planner Arena database and the report",
        description=(
            "Run each CONFIG (a problem file, or a file whose [benchmark] section names one with problem = PATH, "
            "with [benchmark] time_limit / mem_limit / run_count / output and a [planner] section listing "
            "planners such as 'atlas-astar =' and 'rrtconnect:atlas =', and parameters such as "
            "'rrtconnect:atlas.range = 0.5') with ompl::tools::Benchmark: one benchmark and one OMPL log per "
            "space, a progress line per run. Every run records verified, min margin, violations, pose path "
            "length, charts and the planner's own status. Then the logs go through OMPL's "
            "ompl_benchmark_statistics into DB, and 'cablenav report' draws the figures and the Markdown table."
        ),
    )
    p.add_argument("configs", nargs="+", metavar="CONFIG", help="benchmark configuration file(s)")
    p.add_argument("--output", metavar="DIR", default=None, help="folder of the logs (default: each file's output)")
    p.add_argument("--time-limit", type=_finite_float, default=0.0, metavar="S", help="override time_limit (s)")
    p.add_argument("--run-count", type=int, default=0, metavar="N", help="override run_count")
    p.add_argument(
        "--overrun-limit",
        type=_finite_float,
        default=None,
        metavar="S",
        help="seconds a run may go on past its time limit before it is abandoned, recorded as a failed run "
        '(planner status "Overrun") and the process ends with exit status 3 (run again with --resume to go on); '
        "0: never (default: the file's overrun_limit, else 120)",
    )
    p.add_argument("--db", metavar="DB", default=None, help="Planner Arena database to write (default: none)")
    p.add_argument("--report", metavar="DIR", default=None, help="write the report of DB into DIR (needs --db)")
    p.add_argument("--paper", action="store_true", help="the report sets the paper's Table 1 beside ours")
    p.add_argument(
        "--precheck",
        choices=("on", "off"),
        default=None,
        help="try the det J sign certificate before each run's search (default: the file's [space] precheck, "
        "else off, so that the search itself is timed)",
    )
    p.add_argument(
        "--resume",
        action="store_true",
        help="keep the runs the existing logs hold (each log is rewritten after every run) and run only the missing "
        "ones; Ctrl-C saves the finished runs and exits 130",
    )
    p.set_defaults(run=run_bench)
    return p


def run_bench(args) -> int:
    if args.report and not args.db:
        raise CliError("--report needs --db")
    if args.run_count < 0 or args.time_limit < 0:
        raise CliError("--run-count and --time-limit: expected positive numbers")
    if args.overrun_limit is not None and not 0 <= args.overrun_limit <= 1e6:
        raise CliError("--overrun-limit: expected seconds in [0, 1e6] (0: no watchdog)")
    logs: List[str] = []
    for config in args.configs:
        if not os.path.isfile(config):
            raise CliError(f"{config}: cannot open the benchmark configuration")
        try:
            logs += _core.run_benchmark(
                config,
                output=args.output or "",
                time_limit=args.time_limit,
                run_count=args.run_count,
                progress=lambda line: print(line, flush=True),
                resume=args.resume,
                precheck=None if args.precheck is None else args.precheck == "on",
                overrun_limit=args.overrun_limit,
            )
        except KeyboardInterrupt as e:  # the C++ runner saved every finished run
            sys.stderr.write(f"{PROG}: bench: {config}: {_one_line(str(e) or 'interrupted')}\n")
            return 130
    for log in logs:
        print(f"log: {log}")
    if args.db:
        from . import report

        report.make_database(logs, args.db)
        print(f"database: {args.db}")
        if args.report:
            rep = report.report(args.db, args.report, report.PAPER_TABLE1 if args.paper else None)
            for f in rep.files:
                print(f"report: {f}")
    return 0


def add_report(sub) -> argparse.ArgumentParser:
    from . import report

    p = sub.add_parser(
        "report",
        help="figures (time, success, path length) and a Markdown table from a benchmark database",
        description="Per problem: time box plots, success and verified-success bars, path-length box plots, and "
        "report.md with one table per problem (and, with --paper, the paper's Table 1 beside ours).",
    )
    report.add_report_arguments(p)
    return p




def add_params(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "params",
        help="list the parameters of a planner and space",
        description="List the parameters that apply to PLANNER:SPACE (default: every declared cablenav parameter): "
        "qualified name, type, default, range and meaning. owner.name always addresses one parameter; a bare name "
        "is accepted when only one owner has it.",
    )
    p.add_argument("spec", nargs="?", help='"planner:space" or atlas-astar / atlas-gbf (see cablenav plan)')
    p.add_argument("--format", choices=("table", "json", "markdown"), default="table", help="output format")
    p.set_defaults(run=run_params)
    return p


def run_params(args) -> int:
    rows = _core.parameters_for(args.spec) if args.spec else _core.declared_parameters()
    if args.format == "json":
        print_json(rows)
        return 0
    if args.format == "markdown":
        print("| parameter | default | range | meaning |")
        print("|---|---|---|---|")
        for r in rows:
            print(f"| `{r['qualified_name']}` | {r['default']} | {r['range']} | {r['doc']} |")
        return 0
    width = max(len(r["qualified_name"]) for r in rows)
    for r in rows:
        print(f"{r['qualified_name']:<{width}}  {r['type']:<7}  default {r['default']}  in {r['range'] or '-'}  {r['doc']}")
    return 0


COMMANDS: Sequence[Callable] = (
    add_evaluate, add_slice, add_plan, add_verify, add_plot, add_bench, add_report, add_params, add_corridor,
    add_show,
)


def build_parser() -> ArgumentParser:
    parser = ArgumentParser(
        prog=PROG,
        description="Wrench-feasible motion planning for cable-driven hexapods.",
        epilog="Bad input exits with code 2 and one line 'cablenav: error: ...' on stderr.",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=ArgumentParser)
    sub.required = True
    for add in COMMANDS:
        add(sub)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Entry point of the ``cablenav`` console script; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except (_core.InputError, CliError) as e:
        fail(str(e))
    except BrokenPipeError:  # e.g. `cablenav evaluate ... | head`: stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    except OSError as e:  # an output that cannot be written, ...
        where = f"{e.filename}: cannot write the output" if e.filename else "cannot write the output"
        fail(f"{where} ({e.strerror or e})")
    except KeyboardInterrupt:
        sys.stderr.write(f"{PROG}: interrupted\n")
        return 130


if __name__ == "__main__":
    sys.exit(main())
