"""Matplotlib helpers shared by the plots (:mod:`cablenav.plots`) and the benchmark report
(:mod:`cablenav.report`): the legend beside the axes and writing a figure on an Agg canvas (no display, no
pyplot state). Pure matplotlib: importable without the compiled core."""

from __future__ import annotations

from typing import Sequence


def outside_legend(ax, handles: Sequence, fontsize: float = 8.5, x: float = 1.01, **kwargs):
    """The legend of ``handles`` to the right of ``ax``, its top at the axes' top, without a frame (``x``: its left
    edge in axes coordinates; ``kwargs`` go to ``ax.legend``, e.g. a title)."""
    return ax.legend(
        handles=list(handles),
        loc="upper left",
        bbox_to_anchor=(x, 1.0),
        borderaxespad=0.0,
        fontsize=fontsize,
        frameon=False,
        **kwargs,
    )


def save_figure(fig, path, dpi: int = 120):
    """Write a Figure on an Agg canvas (format from the file name); returns ``path``."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=dpi)
    return path
