"""Pictures of the wrench-feasible C-space: 2-D slices as in the paper's Fig. 9.

:func:`compute_slice` evaluates a grid over two pose coordinates (the other four held at a base pose, by
default the problem's start) and classifies every cell as feasible, tension out of range or length out of
range; :func:`plot_slice` draws it with the det J = 0 curves and the start and goal. Drawing uses
matplotlib's object API on an Agg canvas: no display, no pyplot state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Optional, Sequence, Tuple

import numpy as np

from . import _core

__all__ = [
    "FEASIBLE",
    "TENSION_OUT",
    "LENGTH_OUT",
    "CLASS_NAMES",
    "CLASS_COLOURS",
    "SliceGrid",
    "default_range",
    "compute_slice",
    "classify",
    "plot_slice",
    "save_slice",
]

#: cell classes of a slice; a pose with lengths and tensions out of range counts as LENGTH_OUT, and a
#: singular J (no tension balances the load) as TENSION_OUT
FEASIBLE, TENSION_OUT, LENGTH_OUT = 0, 1, 2
CLASS_NAMES = ("feasible", "tension out of range", "length out of range")
#: the paper's Fig. 9 colours: feasible green, tensions blue, lengths orange (singularity curves red)
CLASS_COLOURS = ("#4daf4a", "#377eb8", "#ff9f1c")
SINGULAR_COLOUR = "#d7191c"

_ANGLE_SYMBOLS = {"phi": "φ", "theta": "θ", "sigma": "σ"}
#: progress lines are printed for grids larger than this (evaluation runs at ~1e6 poses/s)
PROGRESS_THRESHOLD = 200_000
_CHUNK_POSES = 100_000


def classify(evaluation) -> np.ndarray:
    """Class (FEASIBLE, TENSION_OUT, LENGTH_OUT) of every pose of an Evaluation, (N,) int8."""
    length_out = (evaluation.margins[:, :12] <= 0).any(axis=1)
    cls = np.full(len(evaluation.feasible), TENSION_OUT, dtype=np.int8)
    cls[evaluation.feasible] = FEASIBLE
    cls[length_out] = LENGTH_OUT
    return cls


def default_range(problem, name: str, base: Optional[np.ndarray] = None) -> Tuple[float, float]:
    """Default grid range of a pose coordinate: [-π, π] for φ and σ, [0, π] for θ, and base ± the largest
    cable length limit for a position (base: the problem's start)."""
    j = _core.pose_coordinate_names().index(name)
    if name in ("phi", "sigma"):
        return (-math.pi, math.pi)
    if name == "theta":
        return (0.0, math.pi)
    centre = float((problem.start if base is None else base)[j])
    reach = float(np.max(problem.length_limits[:, 1]))
    return (centre - reach, centre + reach)


@dataclass(frozen=True)
class SliceGrid:
    """A classified grid over two pose coordinates; arrays are indexed [row = second coordinate, column = first]."""

    names: Tuple[str, str]
    indices: Tuple[int, int]
    xs: np.ndarray  # (nx,) values of the first coordinate
    ys: np.ndarray  # (ny,) values of the second
    base: np.ndarray  # (6,) the pose the other four coordinates come from
    classes: np.ndarray  # (ny, nx) int8, FEASIBLE / TENSION_OUT / LENGTH_OUT
    det_j: np.ndarray  # (ny, nx)
    min_margin: np.ndarray  # (ny, nx)

    def fractions(self) -> Tuple[float, float, float]:
        """Fractions of the cells in each class."""
        counts = np.bincount(self.classes.ravel(), minlength=3)
        return tuple(float(c) / self.classes.size for c in counts)


def compute_slice(
    problem,
    vary: Sequence[str],
    resolution: int = 300,
    ranges: Optional[Sequence[Tuple[float, float]]] = None,
    base: Optional[np.ndarray] = None,
    progress: Optional[Callable[[int, int], None]] = None,
) -> SliceGrid:
    """Evaluate a resolution × resolution grid over the pose coordinates ``vary`` (two names among x y z phi
    theta sigma), the others from ``base`` (default: the start pose). ``ranges`` gives (lo, hi) per varied
    coordinate (default :func:`default_range`). ``progress(done, total)`` is called after each chunk of
    poses. Raises InputError on bad arguments."""
    names = _core.pose_coordinate_names()
    vary = tuple(vary)
    if len(vary) != 2:
        raise _core.InputError(f"vary: expected two pose coordinate names, got {len(vary)}")
    for v in vary:
        if v not in names:
            raise _core.InputError(f"vary: expected pose coordinate names among {' '.join(names)}, got {v!r}")
    if vary[0] == vary[1]:
        raise _core.InputError(f"vary: expected two different pose coordinates, got {vary[0]!r} twice")
    if int(resolution) != resolution or resolution < 2:
        raise _core.InputError(f"resolution: expected an integer >= 2, got {resolution!r}")
    resolution = int(resolution)
    base = np.array(problem.start if base is None else base, dtype=float).reshape(6)
    if ranges is None:
        ranges = [default_range(problem, v, base) for v in vary]
    ranges = [tuple(float(x) for x in r) for r in ranges]
    for v, (lo, hi) in zip(vary, ranges):
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise _core.InputError(f"range of {v}: expected finite lo < hi, got {lo!r} {hi!r}")

    i, j = names.index(vary[0]), names.index(vary[1])
    xs = np.linspace(*ranges[0], resolution)
    ys = np.linspace(*ranges[1], resolution)
    total = resolution * resolution
    classes = np.empty(total, dtype=np.int8)
    det_j = np.empty(total)
    min_margin = np.empty(total)
    rows_per_chunk = max(1, _CHUNK_POSES // resolution)
    poses = np.empty((rows_per_chunk * resolution, 6))
    for r0 in range(0, resolution, rows_per_chunk):
        r1 = min(resolution, r0 + rows_per_chunk)
        q = poses[: (r1 - r0) * resolution]
        q[:] = base
        q[:, i] = np.tile(xs, r1 - r0)
        q[:, j] = np.repeat(ys[r0:r1], resolution)
        e = _core.evaluate_poses(problem.model, q)
        s = slice(r0 * resolution, r1 * resolution)
        classes[s] = classify(e)
        det_j[s] = e.det_j
        min_margin[s] = e.min_margin
        if progress is not None:
            progress(r1 * resolution, total)
    shape = (resolution, resolution)
    return SliceGrid(
        vary, (i, j), xs, ys, base, classes.reshape(shape), det_j.reshape(shape), min_margin.reshape(shape)
    )


def _axis_label(name: str, units: str) -> str:
    if name in _ANGLE_SYMBOLS:
        return f"{_ANGLE_SYMBOLS[name]} ({name}, rad)"
    return f"{name} ({units})"


def _display_value(name: str, value: float) -> float:
    """Angles φ and σ shown wrapped to [-π, π)."""
    return _core.wrap_angle(value) if name in ("phi", "sigma") else value


def _pi_ticks(axis, lo: float, hi: float) -> None:
    """Ticks at multiples of π/4 labelled as fractions of π, when the range is a few π wide."""
    from matplotlib.ticker import FuncFormatter, MultipleLocator

    if not (0.5 <= (hi - lo) / math.pi <= 4.5):
        return

    def fmt(v, _pos):
        k = round(v / (math.pi / 4))
        if abs(v - k * math.pi / 4) > 1e-9:
            return ""
        num, den = k, 4
        g = math.gcd(num, den)
        num, den = num // g, den // g
        if num == 0:
            return "0"
        sign = "−" if num < 0 else ""
        num = abs(num)
        top = "π" if num == 1 else f"{num}π"
        return f"{sign}{top}" if den == 1 else f"{sign}{top}/{den}"

    axis.set_major_locator(MultipleLocator(math.pi / 4))
    axis.set_major_formatter(FuncFormatter(fmt))


def _fmt_coord(name: str, value: float, units: str) -> str:
    sym = _ANGLE_SYMBOLS.get(name, name)
    unit = "rad" if name in _ANGLE_SYMBOLS else units
    return f"{sym} = {value:.4g} {unit}"


def plot_slice(grid: SliceGrid, problem, fig=None):
    """Draw a slice (the paper's Fig. 9 style) into a matplotlib Figure (a new 9 × 6 in one if None)."""
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    if fig is None:
        fig = Figure(figsize=(9.5, 6.2), layout="constrained")
    ax = fig.add_subplot()
    (a, b), (i, j) = grid.names, grid.indices
    xs, ys = grid.xs, grid.ys
    dx, dy = xs[1] - xs[0], ys[1] - ys[0]
    extent = (xs[0] - dx / 2, xs[-1] + dx / 2, ys[0] - dy / 2, ys[-1] + dy / 2)
    ax.imshow(
        grid.classes,
        origin="lower",
        extent=extent,
        aspect="auto",
        interpolation="nearest",
        cmap=ListedColormap(CLASS_COLOURS),
        vmin=-0.5,
        vmax=2.5,
    )

    fractions = grid.fractions()
    handles = [
        Patch(facecolor=c, label=f"{n} ({100 * f:.1f} %)") for c, n, f in zip(CLASS_COLOURS, CLASS_NAMES, fractions)
    ]
    finite = np.isfinite(grid.det_j)
    if finite.any() and grid.det_j[finite].min() < 0 < grid.det_j[finite].max():
        ax.contour(xs, ys, np.where(finite, grid.det_j, 0.0), levels=[0.0], colors=SINGULAR_COLOUR, linewidths=1.4)
        handles.append(Line2D([], [], color=SINGULAR_COLOUR, lw=1.4, label="det J = 0 (singular)"))

    units = problem.units
    inside = {}
    for label, q, marker, offset in (("start", problem.start, "o", (-9, -9)), ("goal", problem.goal, "*", (9, 9))):
        u, v = _display_value(a, q[i]), _display_value(b, q[j])
        others = [k for k in range(6) if k not in (i, j)]
        gaps = [_core.wrap_angle(q[k] - grid.base[k]) if k in (3, 5) else q[k] - grid.base[k] for k in others]
        in_slice = max(abs(g) for g in gaps) <= 1e-9
        if not (extent[0] <= u <= extent[1] and extent[2] <= v <= extent[3]):
            continue
        inside[label] = (u, v, in_slice)
        ms = 14 if marker == "*" else 9
        # the start's circle above the goal's larger star: both stay visible where they coincide
        ax.plot(
            u,
            v,
            marker=marker,
            ms=ms,
            mfc="white",
            mec="black",
            mew=1.6,
            ls="none",
            zorder=4.5 if label == "start" else 4,
        )
        ax.annotate(
            label,
            (u, v),
            xytext=offset,
            textcoords="offset points",
            ha="left" if offset[0] > 0 else "right",
            va="bottom" if offset[1] > 0 else "top",
            fontsize=11,
            fontweight="bold",
            zorder=6,
            bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.85),
        )
        where = f"{_fmt_coord(a, u, units)}, {_fmt_coord(b, v, units)}"
        handles.append(
            Line2D(
                [],
                [],
                marker=marker,
                ms=ms - 2,
                mfc="white",
                mec="black",
                mew=1.5,
                ls="none",
                label=f"{label} ({where})" + ("" if in_slice else ",\n  off the slice: other coordinates differ"),
            )
        )
    if len(inside) == 2 and all(s[2] for s in inside.values()):
        (u0, v0, _), (u1, v1, _) = inside["start"], inside["goal"]
        ax.plot([u0, u1], [v0, v1], color="black", lw=1.0, ls=(0, (4, 3)), zorder=3)
        handles.append(Line2D([], [], color="black", lw=1.0, ls=(0, (4, 3)), label="straight segment start–goal"))

    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_xlabel(_axis_label(a, units))
    ax.set_ylabel(_axis_label(b, units))
    if a in _ANGLE_SYMBOLS:
        _pi_ticks(ax.xaxis, *extent[:2])
    if b in _ANGLE_SYMBOLS:
        _pi_ticks(ax.yaxis, *extent[2:])
    names = _core.pose_coordinate_names()
    held = ", ".join(
        _fmt_coord(names[k], _display_value(names[k], grid.base[k]), units) for k in range(6) if k not in (i, j)
    )
    sa, sb = _ANGLE_SYMBOLS.get(a, a), _ANGLE_SYMBOLS.get(b, b)
    ax.set_title(
        f"{problem.name}: wrench-feasible C-space, slice over ({sa}, {sb})\n"
        f"{held} (from the start pose), {len(xs)} × {len(ys)} poses",
        fontsize=11,
    )
    ax.legend(
        handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=9, frameon=False
    )
    return fig


def save_slice(grid: SliceGrid, problem, path, dpi: int = 120) -> None:
    """Draw a slice and write it as an image (format from the file name, PNG for .png)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = plot_slice(grid, problem)
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=dpi)
