"""Pictures of the wrench-feasible C-space: 2-D slices as in the paper's Fig. 9, paths over them with their
tension envelope and the continuation planner's atlas (Figs. 10 and 11).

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

from . import _core, _figures
from ._figures import outside_legend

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
    "compute_plane",
    "draw_classes",
    "draw_atlas",
    "draw_tension_envelope",
    "path_parameter",
    "plot_path",
    "save_figure",
    "sphere_poses",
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
    """Default grid range of a pose coordinate: [-π, π] for φ and σ, [0, π] for θ, and base ± the planners' position
    bound (:func:`cablenav._core.default_position_bound`: the largest cable length limit) for a position (base: the
    problem's start)."""
    j = _core.pose_coordinate_names().index(name)
    if name in ("phi", "sigma"):
        return (-math.pi, math.pi)
    if name == "theta":
        return (0.0, math.pi)
    centre = float((problem.start if base is None else base)[j])
    reach = float(_core.default_position_bound(problem))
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


def _extent(grid: SliceGrid) -> Tuple[float, float, float, float]:
    xs, ys = grid.xs, grid.ys
    dx, dy = xs[1] - xs[0], ys[1] - ys[0]
    return (xs[0] - dx / 2, xs[-1] + dx / 2, ys[0] - dy / 2, ys[-1] + dy / 2)


def draw_classes(ax, grid: SliceGrid, colours: Sequence[str] = CLASS_COLOURS, alpha: float = 1.0, polar: bool = False):
    """Draw a grid's classes (and the det J = 0 curves) into an axes; returns the legend handles. ``polar``: the
    axes are polar, the grid's first coordinate the angle and its second the radius."""
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    xs, ys = grid.xs, grid.ys
    cmap = ListedColormap(list(colours))
    if polar:
        ax.pcolormesh(
            xs, ys, grid.classes, shading="nearest", cmap=cmap, vmin=-0.5, vmax=2.5, alpha=alpha, rasterized=True
        )
    else:
        ax.imshow(
            grid.classes,
            origin="lower",
            extent=_extent(grid),
            aspect="auto",
            interpolation="nearest",
            cmap=cmap,
            vmin=-0.5,
            vmax=2.5,
            alpha=alpha,
        )
    fractions = grid.fractions()
    handles = [
        Patch(facecolor=c, edgecolor="#8c8c8c", lw=0.6, alpha=alpha, label=f"{n} ({100 * f:.1f} %)")
        for c, n, f in zip(colours, CLASS_NAMES, fractions)
    ]
    finite = np.isfinite(grid.det_j)
    if finite.any() and grid.det_j[finite].min() < 0 < grid.det_j[finite].max():
        ax.contour(xs, ys, np.where(finite, grid.det_j, 0.0), levels=[0.0], colors=SINGULAR_COLOUR, linewidths=1.4)
        handles.append(Line2D([], [], color=SINGULAR_COLOUR, lw=1.4, label="det J = 0 (singular)"))
    return handles


def plot_slice(grid: SliceGrid, problem, fig=None):
    """Draw a slice (the paper's Fig. 9 style) into a matplotlib Figure (a new 9 × 6 in one if None)."""
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    if fig is None:
        fig = Figure(figsize=(9.5, 6.2), layout="constrained")
    ax = fig.add_subplot()
    (a, b), (i, j) = grid.names, grid.indices
    xs, ys = grid.xs, grid.ys
    extent = _extent(grid)
    handles = draw_classes(ax, grid)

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
        _mark_end(ax, (u, v), label, marker, ms, 1.6, 4.5 if label == "start" else 4, offset, 6)
        where = f"{_fmt_coord(a, u, units)}, {_fmt_coord(b, v, units)}"
        off = "" if in_slice else ",\n  off the slice: other coordinates differ"
        handles.append(_end_handle(marker, ms - 2, f"{label} ({where})" + off))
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
    outside_legend(ax, handles, fontsize=9)
    return fig


def _mark_end(ax, uv, label: str, marker: str, ms: float, mew: float, zorder: float, offset, text_zorder: float) -> None:
    """The start or goal: a white marker at uv, its label in a white box ``offset`` points away."""
    ax.plot(uv[0], uv[1], marker=marker, ms=ms, mfc="white", mec="black", mew=mew, ls="none", zorder=zorder)
    ax.annotate(
        label,
        (uv[0], uv[1]),
        xytext=offset,
        textcoords="offset points",
        ha="left" if offset[0] > 0 else "right",
        va="bottom" if offset[1] > 0 else "top",
        fontsize=11,
        fontweight="bold",
        zorder=text_zorder,
        bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.85),
    )


def _end_handle(marker: str, ms: float, label: str):
    """The legend entry of a start / goal marker."""
    from matplotlib.lines import Line2D

    return Line2D([], [], marker=marker, ms=ms, mfc="white", mec="black", mew=1.5, ls="none", label=label)


def save_slice(grid: SliceGrid, problem, path, dpi: int = 120) -> None:
    """Draw a slice and write it as an image (format from the file name, PNG for .png)."""
    save_figure(plot_slice(grid, problem), path, dpi)


# ------------------------------------------------------------------------------------------ paths and atlases

#: the atlas of the paper's Fig. 10: closed charts green, open charts blue, the mesh dark green, frontier red
CHART_CLOSED_COLOUR = "#74c476"
CHART_OPEN_COLOUR = "#6baed6"
CHART_EDGE_COLOUR = "#1f5f2f"
FRONTIER_COLOUR = "#cb181d"
PATH_COLOUR = "#111111"
#: the slice under an atlas, in greys (so that the charts' greens and blues read)
GREY_CLASS_COLOURS = ("#ffffff", "#d9d9d9", "#a3a3a3")
_CABLE_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b")


def sphere_poses(problem, a1, a2) -> np.ndarray:
    """Poses (N, 6) of the sphere task (Eq. 17) at (alpha1, alpha2) pairs, sigma = 0 (the C++ motion map, phi
    wrapped as :meth:`SphereTask.pose`)."""
    from .planning import _wrap

    a1 = np.asarray(a1, dtype=float).ravel()
    a2 = np.asarray(a2, dtype=float).ravel()
    motion = _core.motion_map(problem)
    y = np.zeros((a1.size, motion.dimension))
    y[:, 0], y[:, 1] = a1, a2
    q = np.array(motion.poses(y)).reshape(-1, 6)
    q[:, 3] = _wrap(q[:, 3])
    return q


def compute_plane(problem, resolution: int = 300, ranges=None, progress=None) -> SliceGrid:
    """The classified grid of a 2-D motion's picture plane: the slice over its two free pose coordinates
    (:func:`compute_slice`), or the sphere task over (alpha1, alpha2) in [-pi, pi] x [-pi/2, pi/2] (``indices``
    (-1, -1) then). Raises InputError for motions that are not 2-D."""
    from .planning import plane_names

    plane = plane_names(problem)
    if plane is None:
        raise _core.InputError(
            f"{problem.name}: the motion ({problem.motion}, dimension {problem.motion_dimension}) has no 2-D picture"
        )
    if problem.motion != "sphere":
        return compute_slice(problem, plane, resolution, ranges, progress=progress)
    if int(resolution) != resolution or resolution < 2:
        raise _core.InputError(f"resolution: expected an integer >= 2, got {resolution!r}")
    resolution = int(resolution)
    if ranges is None:
        ranges = [(-math.pi, math.pi), (-math.pi / 2, math.pi / 2)]
    xs = np.linspace(*ranges[0], resolution)
    ys = np.linspace(*ranges[1], resolution)
    a1, a2 = np.meshgrid(xs, ys)
    e = _core.evaluate_poses(problem.model, np.ascontiguousarray(sphere_poses(problem, a1, a2)))
    shape = (resolution, resolution)
    return SliceGrid(
        plane,
        (-1, -1),
        xs,
        ys,
        np.array(problem.start, dtype=float),
        classify(e).reshape(shape),
        np.array(e.det_j).reshape(shape),
        np.array(e.min_margin).reshape(shape),
    )


def _periodic_columns(plane) -> Tuple[bool, bool]:
    return tuple(n in ("phi", "sigma", "alpha1") for n in plane)


def _break_wraps(xy: np.ndarray, periodic: Sequence[bool]) -> np.ndarray:
    """Insert NaN rows where a wrapped periodic coordinate jumps (the curve leaves one side and enters the other)."""
    if len(xy) < 2:
        return xy
    jump = np.zeros(len(xy) - 1, dtype=bool)
    for c, p in enumerate(periodic):
        if p:
            jump |= np.abs(np.diff(xy[:, c])) > math.pi
    if not jump.any():
        return xy
    out = []
    for k in range(len(xy)):
        out.append(xy[k])
        if k < len(jump) and jump[k]:
            out.append([np.nan, np.nan])
    return np.array(out)


def path_parameter(problem, poses) -> Tuple[np.ndarray, str]:
    """Cumulative path length of every pose in the problem's cost metric and its axis label (the pose index when
    the path has no length)."""
    q = np.ascontiguousarray(np.asarray(poses, dtype=float).reshape(-1, 6))
    steps = np.asarray(_core.step_costs(problem, q)) if len(q) > 1 else np.zeros(0)
    s = np.concatenate([[0.0], np.cumsum(steps)])
    if not (len(s) > 1 and s[-1] > 0):
        return np.arange(len(q), dtype=float), "pose index"
    label = {
        "so3": "path length (rad, SO(3) rotation angle)",
        "euclidean": "path length (pose metric, positions / position scale)",
        "great-circle": f"path length ({problem.units}, great circle on the sphere)",
    }.get(problem.cost, "path length")
    return s, label


def draw_tension_envelope(ax, problem, poses) -> list:
    """The envelope of cable tensions along a path (the inset of the paper's Fig. 10): per cable the band
    [fmin_i, fmax_i] of the tensions balancing every wrench of the load's ellipsoid, against the path length, with
    the limits f_lo, f_hi dashed. Returns the legend handles."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    q = np.ascontiguousarray(np.asarray(poses, dtype=float).reshape(-1, 6))
    e = _core.evaluate_poses(problem.model, q)
    s, label = path_parameter(problem, q)
    fmin, fmax = np.array(e.fmin), np.array(e.fmax)
    # a singular J has no tensions: leave gaps there
    bad = ~np.isfinite(fmin) | ~np.isfinite(fmax)
    fmin[bad], fmax[bad] = np.nan, np.nan
    handles = []
    for i in range(6):
        col = _CABLE_COLOURS[i]
        ax.fill_between(s, fmin[:, i], fmax[:, i], color=col, alpha=0.18, lw=0)
        ax.plot(s, fmin[:, i], color=col, lw=1.1)
        ax.plot(s, fmax[:, i], color=col, lw=1.1)
        handles.append(Patch(facecolor=col, edgecolor=col, alpha=0.5, label=f"cable {i + 1}: fmin…fmax"))
    lim = np.asarray(problem.tension_limits, dtype=float)
    if np.allclose(lim[:, 0], lim[0, 0]) and np.allclose(lim[:, 1], lim[0, 1]):
        for v, name in ((lim[0, 0], "f_lo"), (lim[0, 1], "f_hi")):
            ax.axhline(v, color="black", lw=1.2, ls=(0, (5, 3)), zorder=1)
            handles.append(Line2D([], [], color="black", lw=1.2, ls=(0, (5, 3)), label=f"{name} = {v:g} N"))
    else:
        for i in range(6):
            for v in lim[i]:
                ax.axhline(v, color=_CABLE_COLOURS[i], lw=0.9, ls=(0, (5, 3)), zorder=1)
        handles.append(Line2D([], [], color="black", lw=1.0, ls=(0, (5, 3)), label="f_lo, f_hi per cable"))
    top = max(float(lim[:, 1].max()), float(np.nanmax(fmax)) if np.isfinite(fmax).any() else 0.0)
    bottom = min(0.0, float(np.nanmin(fmin)) if np.isfinite(fmin).any() else 0.0)
    ax.set_ylim(bottom, top * 1.08)
    ax.set_xlim(s[0], s[-1] if s[-1] > s[0] else s[0] + 1)
    ax.set_xlabel(label)
    ax.set_ylabel("cable tension (N)")
    nbad = int(np.count_nonzero(~np.asarray(e.feasible)))
    status = "all poses wrench-feasible" if nbad == 0 else f"{nbad} of {len(q)} poses NOT wrench-feasible"
    ax.set_title(f"Cable tensions along the path ({len(q)} poses, {status})", fontsize=10)
    ax.grid(True, color="#dddddd", lw=0.6)
    return handles


def _densify_polygon(p: np.ndarray, per_edge: int = 6) -> np.ndarray:
    """Subdivide the edges of a closed polygon (for polar axes, which draw straight data-space segments)."""
    nxt = np.roll(p, -1, axis=0)
    t = np.linspace(0.0, 1.0, per_edge, endpoint=False)[None, :, None]
    return (p[:, None, :] + t * (nxt - p)[:, None, :]).reshape(-1, 2)


def draw_atlas(ax, atlas, periodic: Sequence[bool], polar: bool = False) -> list:
    """Chart polygons (closed green, open blue, the mesh dark green) and frontier charts (red x); returns the
    legend handles. Polygons reaching past +-pi in a periodic coordinate are drawn on both sides."""
    from matplotlib.collections import PolyCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    polys, faces = [], []
    for i, p in enumerate(atlas.polygon_plane or []):
        if len(p) < 3:
            continue
        colour = CHART_OPEN_COLOUR if atlas.open[i] else CHART_CLOSED_COLOUR
        copies = [p]
        if not polar:
            for c, per in enumerate(periodic):
                if not per:
                    continue
                more = []
                for q in copies:
                    shift = np.zeros(2)
                    shift[c] = 2 * math.pi
                    if q[:, c].max() > math.pi:
                        more.append(q - shift)
                    if q[:, c].min() < -math.pi:
                        more.append(q + shift)
                copies += more
        for q in copies:
            polys.append(_densify_polygon(q) if polar else q)
            faces.append(colour)
    if polys:
        ax.add_collection(
            PolyCollection(polys, facecolors=faces, edgecolors=CHART_EDGE_COLOUR, linewidths=0.45, alpha=0.85, zorder=2)
        )
    n_open = int(np.count_nonzero(atlas.open & ~atlas.frontier))
    n_front = int(np.count_nonzero(atlas.frontier))
    n_closed = len(atlas) - n_open - n_front
    handles = [
        Patch(facecolor=CHART_CLOSED_COLOUR, edgecolor=CHART_EDGE_COLOUR, label=f"closed charts ({n_closed})"),
        Patch(facecolor=CHART_OPEN_COLOUR, edgecolor=CHART_EDGE_COLOUR, label=f"open charts ({n_open})"),
    ]
    if n_front and atlas.plane is not None:
        f = atlas.plane[atlas.frontier]
        ax.plot(f[:, 0], f[:, 1], ls="none", marker="x", ms=4, mew=1.0, color=FRONTIER_COLOUR, zorder=3)
        handles.append(
            Line2D(
                [],
                [],
                ls="none",
                marker="x",
                ms=5,
                mew=1.2,
                color=FRONTIER_COLOUR,
                label=f"frontier charts ({n_front})",
            )
        )
    return handles


def _plane_label(name: str, units: str) -> str:
    if name == "alpha1":
        return "α1 (alpha1, rad)"
    if name == "alpha2":
        return "α2 (alpha2, rad)"
    return _axis_label(name, units)


def plot_path(
    problem, poses, atlas=None, polar: bool = False, resolution: int = 300, grid: Optional[SliceGrid] = None, fig=None
):
    """Draw a path into a matplotlib Figure.

    For 2-D motions (see :func:`cablenav.planning.plane_names`) the top panel shows the path over the slice picture
    (classes and det J = 0 curves, as :func:`plot_slice`; with ``atlas``, an :class:`cablenav.Atlas` with
    ``polygon_plane``, the chart polygons over the slice drawn in greys: the paper's Fig. 10; ``polar``: theta as
    the radius and phi as the angle, Fig. 11). The bottom panel (the only one for other motions) shows the tension
    envelope (:func:`draw_tension_envelope`)."""
    from matplotlib import patheffects
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    from .planning import plane_coordinates, plane_names

    q = np.asarray(poses, dtype=float).reshape(-1, 6)
    plane = plane_names(problem)
    if plane is None:
        if atlas is not None or polar:
            raise _core.InputError(f"{problem.name}: atlas and polar pictures need a 2-D motion")
        if fig is None:
            fig = Figure(figsize=(10.5, 4.2), layout="constrained")
        ax = fig.add_subplot()
        handles = draw_tension_envelope(ax, problem, q)
        outside_legend(ax, handles)
        fig.suptitle(f"{problem.name}: {problem.motion} motion of dimension {problem.motion_dimension}", fontsize=11)
        return fig
    if polar and plane != ("phi", "theta"):
        raise _core.InputError(f"{problem.name}: the polar view needs a (phi, theta) slice, got {plane}")

    if fig is None:
        fig = Figure(figsize=(10.5, 10.6 if polar else 9.6), layout="constrained")
    gs = fig.add_gridspec(2, 1, height_ratios=[2.9 if polar else 2.4, 1.0])
    ax = fig.add_subplot(gs[0], projection="polar" if polar else None)
    axt = fig.add_subplot(gs[1])

    if grid is None:
        grid = compute_plane(problem, resolution)
    periodic = _periodic_columns(plane)
    colours = GREY_CLASS_COLOURS if atlas is not None else CLASS_COLOURS
    handles = draw_classes(ax, grid, colours=colours, alpha=1.0 if atlas is None else 0.9, polar=polar)
    if atlas is not None:
        handles += draw_atlas(ax, atlas, periodic, polar=polar)

    xy = plane_coordinates(problem, q)
    line = _break_wraps(xy, periodic) if not polar else plane_coordinates(problem, q, unwrap=True)
    halo = [patheffects.Stroke(linewidth=4.2, foreground="white"), patheffects.Normal()]
    ax.plot(line[:, 0], line[:, 1], color=PATH_COLOUR, lw=2.2, zorder=5, path_effects=halo, solid_capstyle="round")
    s, _ = path_parameter(problem, q)
    handles.append(Line2D([], [], color=PATH_COLOUR, lw=2.2, label=f"path ({len(q)} poses, length {s[-1]:.4g})"))

    units = problem.units
    ends = {"start": (xy[0], "o"), "goal": (xy[-1], "*")}
    for label, (uv, marker) in ends.items():
        ms = 15 if marker == "*" else 10
        offset = (-10, -10) if label == "start" else (10, 10)
        _mark_end(ax, uv, label, marker, ms, 1.7, 7 if label == "start" else 6, offset, 8)
        where = ", ".join(f"{_fmt_plane(n, v, units)}" for n, v in zip(plane, uv))
        handles.append(_end_handle(marker, ms - 3, f"{label} ({where})"))

    a, b = plane
    if polar:
        ax.set_theta_zero_location("E")
        r_data = [xy[:, 1]]
        if atlas is not None and atlas.polygon_plane:
            r_data += [p[:, 1] for p in atlas.polygon_plane if len(p)]
        rmax = min(math.pi, max(float(np.nanmax(np.concatenate(r_data))) + 0.12, 0.3))
        ax.set_rlim(0.0, rmax)
        from matplotlib.ticker import FuncFormatter, MultipleLocator

        ax.yaxis.set_major_locator(MultipleLocator(math.pi / 10))
        ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _p: _pi_fraction(v, 10)))
        ax.xaxis.set_major_locator(MultipleLocator(math.pi / 4))
        ax.xaxis.set_major_formatter(
            FuncFormatter(lambda v, _p: _pi_fraction(_core.wrap_angle(v) if v > math.pi - 1e-9 else v, 4))
        )
        ax.set_rlabel_position(22.5)
        ax.set_xlabel("φ (angle), θ (radius)")
        ax.grid(True, color="#555555", lw=0.5, alpha=0.6)
    else:
        ext = _extent(grid)
        ax.set_xlim(ext[0], ext[1])
        ax.set_ylim(ext[2], ext[3])
        ax.set_xlabel(_plane_label(a, units))
        ax.set_ylabel(_plane_label(b, units))
        if a in _ANGLE_SYMBOLS or a.startswith("alpha"):
            _pi_ticks(ax.xaxis, *ext[:2])
        if b in _ANGLE_SYMBOLS or b.startswith("alpha"):
            _pi_ticks(ax.yaxis, *ext[2:])
    names = _core.pose_coordinate_names()
    if problem.motion == "sphere":
        centre = np.asarray(problem.sphere_center).tolist()
        held = f"sphere task: centre {centre} {units}, radius {problem.sphere_radius:g} {units}"
    else:
        held = ", ".join(
            _fmt_coord(n, _display_value(n, problem.start[k]), units) for k, n in enumerate(names) if n not in plane
        )
    what = "atlas and path" if atlas is not None else "path over the wrench-feasible C-space"
    view = "polar view, θ as radius" if polar else f"{len(grid.xs)} × {len(grid.ys)} poses"
    sa, sb = (_ANGLE_SYMBOLS.get(n, n.replace("alpha", "α")) for n in plane)
    ax.set_title(f"{problem.name}: {what} in ({sa}, {sb})\n{held}; {view}", fontsize=11, pad=14 if polar else 6)
    outside_legend(ax, handles, x=1.06 if polar else 1.01)
    outside_legend(axt, draw_tension_envelope(axt, problem, q))
    return fig


def _pi_fraction(v: float, den: int) -> str:
    k = round(v / (math.pi / den))
    if abs(v - k * math.pi / den) > 1e-9:
        return f"{v:.2g}"
    g = math.gcd(abs(k), den)
    num, d = k // g, den // g
    if num == 0:
        return "0"
    sign = "−" if num < 0 else ""
    num = abs(num)
    top = "π" if num == 1 else f"{num}π"
    return f"{sign}{top}" if d == 1 else f"{sign}{top}/{d}"


def _fmt_plane(name: str, value: float, units: str) -> str:
    if name.startswith("alpha"):
        return f"{name.replace('alpha', 'α')} = {value:.4g} rad"
    return _fmt_coord(name, value, units)


def save_figure(fig, path, dpi: int = 120) -> None:
    """Write a Figure (Agg canvas; format from the file name)."""
    _figures.save_figure(fig, path, dpi)
