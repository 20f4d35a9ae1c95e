"""The ``cablenav`` command line.

One subcommand per task, each registered by an ``add_<name>(subparsers)`` function listed in ``COMMANDS``:
it builds its sub-parser and sets ``run`` to the function that carries it out and returns the exit code.
(Later: plan, verify, plot, bench, report.)

Every bad input — a missing file, a bad key in a problem file, a malformed CSV, a wrong option — ends the
program with exactly one line ``cablenav: error: <message>`` on stderr and exit code 2; never a traceback.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from typing import Callable, List, NoReturn, Optional, Sequence, TextIO

import numpy as np

from . import _core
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
    """Read a poses CSV: the header ``x,y,z,phi,theta,sigma`` then one pose per line (blank lines and lines
    starting with # are skipped). Raises InputError naming the file, the line and what was expected."""
    header = ",".join(POSE_COLUMNS)
    try:
        with open(path, encoding="utf-8-sig", newline="") as f:
            lines = f.read().splitlines()
    except FileNotFoundError:
        raise _core.InputError(f"{path}: cannot open the file (expected a poses CSV, header {header})") from None
    except IsADirectoryError:
        raise _core.InputError(f"{path}: is a directory (expected a poses CSV, header {header})") from None
    except UnicodeDecodeError as e:
        raise _core.InputError(f"{path}: not UTF-8 text ({e.reason}); expected a poses CSV, header {header}") from None
    except OSError as e:
        raise _core.InputError(f"{path}: cannot read the file ({e.strerror})") from None

    rows: List[List[float]] = []
    seen_header = False
    for no, raw in enumerate(lines, start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        fields = [t.strip() for t in line.split(",")]
        if not seen_header:
            if fields != list(POSE_COLUMNS):
                raise _core.InputError(f"{path}: line {no}: expected the header {header}, got {line!r}")
            seen_header = True
            continue
        if len(fields) != 6:
            raise _core.InputError(
                f"{path}: line {no}: expected 6 comma-separated numbers ({header}), got {len(fields)} fields: {line!r}"
            )
        values = []
        for name, tok in zip(POSE_COLUMNS, fields):
            try:
                v = float(tok)
            except ValueError:
                v = math.nan
            if not math.isfinite(v):
                raise _core.InputError(f"{path}: line {no}: column {name}: expected a finite number, got {tok!r}")
            values.append(v)
        rows.append(values)
    if not seen_header:
        raise _core.InputError(f"{path}: expected the header {header}, got an empty file")
    if not rows:
        raise _core.InputError(f"{path}: expected at least one pose after the header {header}, got none")
    return np.array(rows, dtype=float).reshape(-1, 6)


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


def add_evaluate(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "evaluate",
        help="closed-form wrench-feasibility evaluation of poses from a CSV",
        description="Evaluate the poses of a CSV file with the closed-form wrench-feasibility test of the "
        "problem's robot and load (the loop runs in C++).",
        epilog="POSES.csv: the header x,y,z,phi,theta,sigma, then one pose per line (length unit of the problem, "
        "angles in rad); blank lines and lines starting with # are skipped. Output CSV columns: the six pose "
        "columns, l1..l6, fmin1..fmin6, fmax1..fmax6, min_margin, feasible (one header line). Numbers are "
        "written with full precision (shortest round-trip decimal; inf / -inf where J is singular); "
        "feasible is 1 (wrench-feasible: every length and tension margin > 0) or 0.",
    )
    p.add_argument("problem", metavar="PROBLEM.cfg", help="problem file ([problem] section: robot, load, limits)")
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


def _resolution(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 2, got {text!r}") from None
    if not 2 <= v <= 4000:
        raise argparse.ArgumentTypeError(f"expected an integer in [2, 4000], got {text!r}")
    return v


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
    p.add_argument("problem", metavar="PROBLEM.cfg", help="problem file")
    p.add_argument(
        "--vary",
        nargs=2,
        metavar=("A", "B"),
        required=True,
        help="the two pose coordinates of the axes (horizontal, vertical), among: " + " ".join(POSE_COLUMNS),
    )
    p.add_argument(
        "--resolution", "-n", type=_resolution, default=300, metavar="N", help="grid points per axis (default 300)"
    )
    p.add_argument(
        "--range",
        nargs=4,
        type=_finite_float,
        metavar=("ALO", "AHI", "BLO", "BHI"),
        dest="ranges",
        help="grid ranges of A and B (default: see below)",
    )
    p.add_argument("--output", "-o", metavar="OUT.png", required=True, help="image to write (PNG; .svg/.pdf work too)")
    p.add_argument("--dpi", type=int, default=120, help="resolution of the image (default 120)")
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
    ext = os.path.splitext(args.output)[1].lower()
    if ext not in (".png", ".svg", ".pdf"):
        raise CliError(f"slice: --output: expected a file name ending in .png, .svg or .pdf, got {args.output!r}")
    if not 10 <= args.dpi <= 1200:
        raise CliError(f"slice: --dpi: expected an integer in [10, 1200], got {args.dpi}")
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


# ------------------------------------------------------------------------------------------------- driver

#: the subcommands, in --help order; each adds its parser and sets run=
COMMANDS: Sequence[Callable] = (add_evaluate, add_slice)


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
