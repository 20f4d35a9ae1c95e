"""Benchmark report figures: planning time, success and path length per planner of one problem (matplotlib's
object API on an Agg canvas: no display, no pyplot state)."""

from __future__ import annotations

from typing import List, Optional, Sequence

from .._figures import outside_legend, save_figure
from .data import ProblemData, Run, _fmt, _runs_caption, summarize_planner

# --------------------------------------------------------------------------------------------- styling

#: soft colours for the planners' boxes (Okabe-Ito, without its green and vermillion: those mean outcomes)
PLANNER_COLOURS = ("#0072B2", "#E69F00", "#56B4E9", "#CC79A7", "#F0E442", "#999999", "#8c564b", "#17becf")
#: run outcomes: marker colour and shape, legend label
OUTCOMES = {
    "verified": ("#1a9641", "o", "verified path"),
    "false": ("#d7191c", "X", "false path (rejected by the verifier)"),
    "unverified": ("#2b83ba", "s", "exact solution (not verified)"),
    "infeasible": ("#5e3c99", "D", "proved infeasible"),
    "failed": ("#404040", "v", "no exact solution (timeout, approximate, ...)"),
}
SOLVED_COLOUR, VERIFIED_COLOUR = "#4575b4", "#1a9641"
FALSE_COLOUR, INFEASIBLE_COLOUR = "#d7191c", "#5e3c99"
DPI = 120


# ----------------------------------------------------------------------------------------------- figures


def _figure(n_planners: int, height: float = 4.6):
    from matplotlib.figure import Figure

    return Figure(figsize=(max(7.6, 1.3 * n_planners + 4.2), height), layout="constrained")


def _planner_colour(planner: str, palette: Optional[Sequence[str]]) -> str:
    order = list(palette) if palette else []
    i = order.index(planner) if planner in order else sum(map(ord, planner))
    return PLANNER_COLOURS[i % len(PLANNER_COLOURS)]


def _spread(k: int, width: float = 0.36) -> List[float]:
    """Deterministic horizontal offsets for k markers within a box."""
    if k <= 1:
        return [0.0] * k
    return [-width / 2 + width * i / (k - 1) for i in range(k)]


def _planner_ticks(ax, labels: Sequence[str]) -> None:
    positions = list(range(1, len(labels) + 1))
    ax.set_xticks(positions, labels)
    ax.set_xlim(0.4, len(labels) + 0.6)
    if len(labels) > 3 or max((len(s) for s in labels), default=0) > 14:
        for t in ax.get_xticklabels():
            t.set_rotation(18)
            t.set_horizontalalignment("right")
            t.set_rotation_mode("anchor")
    ax.set_xlabel("planner")


def _boxes(ax, data: Sequence[Sequence[float]], planners: Sequence[str], palette) -> None:
    positions = list(range(1, len(data) + 1))
    bp = ax.boxplot(
        data,
        positions=positions,
        widths=0.55,
        patch_artist=True,
        showfliers=False,  # the runs are drawn as markers
        medianprops={"color": "black", "linewidth": 1.6},
        whiskerprops={"color": "0.35"},
        capprops={"color": "0.35"},
        boxprops={"edgecolor": "0.25"},
    )
    for patch, planner in zip(bp["boxes"], planners):
        patch.set_facecolor(_planner_colour(planner, palette))
        patch.set_alpha(0.45)


def _outcome_markers(ax, groups: Sequence[Sequence[Run]], values, used: set) -> None:
    for x, runs in enumerate(groups, start=1):
        pts = [(r, values(r)) for r in runs if values(r) is not None]
        for dx, (r, y) in zip(_spread(len(pts)), pts):
            colour, marker, _ = OUTCOMES[r.outcome]
            ax.scatter([x + dx], [y], s=30, c=colour, marker=marker, zorder=3, edgecolors="white", linewidths=0.5)
            used.add(r.outcome)


def _outcome_legend(ax, used: set, extra=()) -> None:
    from matplotlib.lines import Line2D

    handles = [
        Line2D(
            [], [], linestyle="none", marker=OUTCOMES[k][1], color=OUTCOMES[k][0], markersize=6.5, label=OUTCOMES[k][2]
        )
        for k in OUTCOMES
        if k in used
    ]
    handles.extend(extra)
    if handles:
        outside_legend(ax, handles, title="runs", title_fontsize=9)


def _use_log_scale(values: Sequence[float]) -> bool:
    """Log scale when the positive values span more than two decades."""
    xs = [v for v in values if v is not None and v > 0]
    return bool(xs) and max(xs) / min(xs) > 100.0


def time_figure(pd: ProblemData, palette: Optional[Sequence[str]] = None):
    """Planning time per planner: box plots (median, quartiles, whiskers at 1.5 IQR), every run a marker in the
    colour of its outcome, the time limit dashed; log scale when the times span more than two decades."""
    from matplotlib.lines import Line2D
    from matplotlib.ticker import LogLocator

    planners = pd.planners
    fig = _figure(len(planners))
    ax = fig.add_subplot()
    groups = [pd.runs[p] for p in planners]
    data = [[max(r.time, 1e-6) for r in runs if r.time is not None] for runs in groups]
    shown = [t for d in data for t in d] + list(pd.time_limits)
    log = _use_log_scale(shown)
    if log:
        ax.set_yscale("log")
    _boxes(ax, data, planners, palette)
    used: set = set()
    _outcome_markers(ax, groups, lambda r: None if r.time is None else max(r.time, 1e-6), used)
    extra = []
    for limit in pd.time_limits:
        ax.axhline(limit, color="0.3", linestyle="--", linewidth=1.2, zorder=1)
    if pd.time_limits:
        extra.append(
            Line2D(
                [],
                [],
                color="0.3",
                linestyle="--",
                linewidth=1.2,
                label="time limit (" + ", ".join(f"{_fmt(t)} s" for t in pd.time_limits) + ")",
            )
        )
    if log:
        lo, hi = min(shown), max(shown)
        ax.set_ylim(lo / 2.0, hi * 2.0)
        ax.yaxis.set_major_locator(LogLocator(base=10))
        ax.grid(True, which="major", axis="y", alpha=0.35)
        ax.grid(True, which="minor", axis="y", alpha=0.12)
    else:
        top = max(shown) if shown else 1.0
        ax.set_ylim(0, top * 1.08 if top > 0 else 1.0)
        ax.grid(True, axis="y", alpha=0.35)
    ax.set_axisbelow(True)
    _planner_ticks(ax, planners)
    ax.set_ylabel("planning time (s)" + (", log scale" if log else ""))
    ax.set_title(f"{pd.name}: planning time\n{_runs_caption(pd)}", fontsize=11)
    _outcome_legend(ax, used, extra)
    return fig


def success_figure(pd: ProblemData):
    """Grouped bars per planner: solved % (exact solutions; the false paths, solved but rejected by the verifier,
    are its red hatched top, counted above in red), verified %, and proved infeasible % where any."""
    from matplotlib.patches import Patch

    planners = pd.planners
    rows = [summarize_planner(pd.runs[p]) for p in planners]
    any_infeasible = any(r["infeasible"] for r in rows)
    bars = ["solved", "verified"] + (["infeasible"] if any_infeasible else [])
    width = 0.8 / len(bars)
    fig = _figure(len(planners), height=4.4)
    ax = fig.add_subplot()
    for x, row in enumerate(rows, start=1):
        n = row["runs"] or 1
        offsets = [x - 0.4 + width * (i + 0.5) for i in range(len(bars))]
        ok_pct = 100.0 * (row["solved"] - row["false_paths"]) / n
        false_pct = 100.0 * row["false_paths"] / n
        # solved: verified-or-unverified part solid, false paths hatched red on top
        xs = offsets[0]
        ax.bar(xs, ok_pct, width * 0.92, color=SOLVED_COLOUR, edgecolor="white", linewidth=0.5)
        if false_pct > 0:
            ax.bar(
                xs,
                false_pct,
                width * 0.92,
                bottom=ok_pct,
                facecolor="#fbe3e3",
                edgecolor=FALSE_COLOUR,
                hatch="////",
                linewidth=1.0,
            )
        values = {"solved": row["solved_pct"], "verified": row["verified_pct"], "infeasible": row["infeasible_pct"]}
        colours = {"verified": VERIFIED_COLOUR, "infeasible": INFEASIBLE_COLOUR}
        for name, xb in zip(bars, offsets):
            v = values[name]
            if name != "solved" and v is not None:
                ax.bar(xb, v, width * 0.92, color=colours[name], edgecolor="white", linewidth=0.5)
            label = "n/a" if v is None else f"{v:.0f}"
            colour = FALSE_COLOUR if name == "solved" and false_pct > 0 else colours.get(name, SOLVED_COLOUR)
            ax.text(xb, (v or 0) + 1.5, label, ha="center", va="bottom", fontsize=8, color=colour, fontweight="bold")
        if row["false_paths"]:
            k = row["false_paths"]
            ax.text(
                x,
                112,
                f"{k} false path{'s' if k != 1 else ''}",
                ha="center",
                va="center",
                fontsize=9,
                color=FALSE_COLOUR,
                fontweight="bold",
            )
    ax.set_ylim(0, 120)
    ax.set_yticks(range(0, 101, 20))
    ax.axhline(100, color="0.6", linewidth=0.8, zorder=0)
    ax.grid(True, axis="y", alpha=0.35)
    ax.set_axisbelow(True)
    _planner_ticks(ax, planners)
    ax.set_ylabel("share of runs (%)")
    ax.set_title(f"{pd.name}: success\n{_runs_caption(pd)}", fontsize=11)
    any_false = any(r["false_paths"] for r in rows)
    handles = [Patch(facecolor=SOLVED_COLOUR, label="solved (exact solution)")]
    if any_false:
        handles.append(
            Patch(
                facecolor="#fbe3e3",
                edgecolor=FALSE_COLOUR,
                hatch="////",
                label="  of which false paths\n  (rejected by the verifier)",
            )
        )
    handles.append(Patch(facecolor=VERIFIED_COLOUR, label="verified (solved and\naccepted by the verifier)"))
    if any_infeasible:
        handles.append(Patch(facecolor=INFEASIBLE_COLOUR, label="proved infeasible"))
    if not any_false:
        handles.append(Patch(facecolor="none", edgecolor="none", label="no false paths"))
    outside_legend(ax, handles)
    return fig


def length_figure(pd: ProblemData, palette: Optional[Sequence[str]] = None):
    """Pose path length (the problem's cost metric) of the verified paths per planner; planners without any
    verified path are left out; "no verified path" when no planner has one."""
    planners = [p for p in pd.planners if any(r.verified and r.length is not None for r in pd.runs[p])]
    fig = _figure(max(len(planners), 3))
    ax = fig.add_subplot()
    ax.set_title(f"{pd.name}: pose path length of the verified paths\n{_runs_caption(pd)}", fontsize=11)
    ax.set_ylabel("pose path length (problem's cost metric)")
    if not planners:
        ax.text(
            0.5, 0.5, "no verified path", transform=ax.transAxes, ha="center", va="center", fontsize=14, color="0.35"
        )
        missing = ", ".join(pd.planners)
        ax.text(
            0.5,
            0.38,
            f"(planners: {missing})",
            transform=ax.transAxes,
            ha="center",
            va="center",
            fontsize=8.5,
            color="0.45",
            wrap=True,
        )
        ax.set_xticks([])
        ax.set_yticks([])
        return fig
    groups = [[r for r in pd.runs[p] if r.verified and r.length is not None] for p in planners]
    data = [[r.length for r in g] for g in groups]
    _boxes(ax, data, planners, palette)
    used: set = set()
    _outcome_markers(ax, groups, lambda r: r.length, used)
    lo = min(min(d) for d in data)
    hi = max(max(d) for d in data)
    pad = 0.08 * (hi - lo) if hi > lo else 0.1 * max(abs(hi), 1e-9)
    ax.set_ylim(max(0.0, lo - pad), hi + pad)
    ax.grid(True, axis="y", alpha=0.35)
    ax.set_axisbelow(True)
    _planner_ticks(ax, planners)
    skipped = [p for p in pd.planners if p not in planners]
    if skipped:
        ax.annotate(
            "no verified path: " + ", ".join(skipped),
            xy=(1.0, 1.0),
            xycoords="axes fraction",
            xytext=(-4, -4),
            textcoords="offset points",
            ha="right",
            va="top",
            fontsize=8,
            color="0.4",
        )
    return fig


def _save(fig, path: str) -> str:
    return save_figure(fig, path, DPI)
