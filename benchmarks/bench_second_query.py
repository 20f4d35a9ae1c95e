#!/usr/bin/env python3
"""Second queries on a reused atlas: the continuation planner's time for a query whose start and goal lie in
charts the first query made (issue 10, item 5: at most 5 ms).

    .venv/bin/python benchmarks/bench_second_query.py [--problem FILE.cfg] [--planner atlas-astar] [--queries 20]

The first query is the problem's start → goal. The second queries are the reverse (goal → start) and pairs of
poses of the first path (seeded), each solved by cablenav.Planner.plan on the same context. Reported per query:
the planner's own time (PlanResult.time, OMPL's solve: graph search, whole motion checks of the path's edges,
smoothing; not the verification of the densified path) and the new charts; the median over the queries.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from pathlib import Path

import cablenav

HERE = Path(__file__).resolve().parent


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--problem", default=str(HERE / "problems" / "robot1_qs_qg.cfg"))
    ap.add_argument("--planner", default="atlas-astar")
    ap.add_argument("--queries", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                    help="planner / space parameter, as for cablenav plan (repeatable)")
    a = ap.parse_args()

    params = dict(kv.split("=", 1) for kv in a.param)
    p = cablenav.Planner(a.problem, a.planner, seed=a.seed, **params)
    t0 = time.perf_counter()
    first = p.plan(time_limit=120)
    wall = time.perf_counter() - t0
    if not first.solved:
        print(f"bench_second_query: the first query was not solved ({first.status})", file=sys.stderr)
        return 1
    charts = p.charts
    print(f"first query: {first.status}, {first.time * 1e3:.1f} ms (wall {wall * 1e3:.1f} ms), {charts} charts")
    rng = random.Random(a.seed)
    path = first.path
    queries = [(path[-1], path[0])]
    while len(queries) < a.queries:
        i, j = rng.sample(range(len(path)), 2)
        queries.append((path[i], path[j]))
    times, walls, new = [], [], []
    for s, g in queries:
        before = p.charts
        t0 = time.perf_counter()
        r = p.plan(start=s, goal=g, time_limit=30)
        walls.append(time.perf_counter() - t0)
        if not r.verified:
            print(f"bench_second_query: a second query was not solved and verified ({r.status}: {r.message})",
                  file=sys.stderr)
            return 1
        times.append(r.time)
        new.append(p.charts - before)
    print(f"second queries: {len(queries)}, planner time median {statistics.median(times) * 1e3:.2f} ms "
          f"(min {min(times) * 1e3:.2f}, max {max(times) * 1e3:.2f}); wall per plan() median "
          f"{statistics.median(walls) * 1e3:.2f} ms (with densifying and verifying the path); new charts: "
          f"{sum(new)} in total")
    print(f"reverse query (goal -> start): {times[0] * 1e3:.2f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
