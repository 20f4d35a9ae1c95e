"""Benchmark reports: OMPL benchmark logs -> a Planner Arena database -> figures and a Markdown summary.

The benchmark runner (``cablenav_benchmark``) writes one OMPL log per (problem, space). :func:`make_database`
turns logs into the standard Planner Arena SQLite schema with OMPL's own ``ompl_benchmark_statistics`` code
(from the PyPI ``ompl`` package); :func:`report` reads such a database and writes, per problem,

- ``<problem>_time.png``: planning time per planner (box plots, every run a marker coloured by its outcome,
  the time limit dashed);
- ``<problem>_success.png``: solved % (exact solutions), verified % (solved and accepted by cablenav's path
  verifier) and proved-infeasible % per planner; false paths (solved, rejected by the verifier) are the red
  hatched part of the solved bar and are counted in red;
- ``<problem>_length.png``: pose path length (the problem's cost metric) of the verified paths;

and ``report.md``: one table per problem, the machine and the OMPL version recorded in the database, the
figures, and optionally the paper's Table 1 beside our times (:data:`PAPER_TABLE1`, :data:`REFERENCE_IMPL`).

Drawing uses matplotlib's object API on an Agg canvas: no display, no pyplot state. Bad input (a missing log,
a file that is no SQLite database, a database without runs) raises :class:`cablenav.InputError` with a
one-line message naming the file and what was expected.
"""

from __future__ import annotations

import os

from .data import Benchmark, ProblemData, Run, load_database, make_database, summarize_planner
from .figures import length_figure, success_figure, time_figure
from .markdown import (
    PAPER_HARDWARE,
    PAPER_NOTES,
    PAPER_TABLE1,
    REFERENCE_HARDWARE,
    REFERENCE_IMPL,
    REFERENCE_NOTES,
    ReportSummary,
    report,
)

__all__ = [
    "PAPER_TABLE1",
    "PAPER_NOTES",
    "PAPER_HARDWARE",
    "REFERENCE_IMPL",
    "REFERENCE_NOTES",
    "REFERENCE_HARDWARE",
    "Run",
    "ProblemData",
    "Benchmark",
    "ReportSummary",
    "make_database",
    "load_database",
    "summarize_planner",
    "time_figure",
    "success_figure",
    "length_figure",
    "report",
    "add_report_arguments",
    "run_report",
]


# ---------------------------------------------------------------------------------------------------- CLI


def add_report_arguments(parser) -> None:
    """Add the ``report`` arguments to an argparse parser: DB, --output DIR, --paper (and run=run_report)."""
    parser.add_argument(
        "db", metavar="DB", help="Planner Arena SQLite database (ompl_benchmark_statistics LOG... -d DB)"
    )
    parser.add_argument(
        "--output",
        "-o",
        metavar="DIR",
        default=None,
        help="folder for report.md and the figures (default: the DB's folder/report)",
    )
    parser.add_argument(
        "--paper",
        action="store_true",
        help="add the paper's Table 1 (and the reference C implementation) beside our atlas-gbf/atlas-astar times",
    )
    parser.set_defaults(run=run_report)


def run_report(args) -> int:
    """Write the report of ``args.db`` into ``args.output`` (default: the DB's folder / "report"), print the
    paths written; 0. Bad input raises InputError."""
    db = os.fspath(args.db)
    output = getattr(args, "output", None) or os.path.join(os.path.dirname(os.path.abspath(db)), "report")
    paper = PAPER_TABLE1 if getattr(args, "paper", False) else None
    summary = report(db, output, paper)
    for path in summary.files:
        print(path)
    return 0
