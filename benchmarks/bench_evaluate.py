#!/usr/bin/env python3
"""Poses per second of the closed-form wrench-feasibility evaluation: cablenav.evaluate (the C++ loop,
one thread) beside the same formula in plain vectorised numpy (tests/python/reference.py: batched np.linalg),
measured in one run on the same random poses.

    .venv/bin/python benchmarks/bench_evaluate.py [--n 1000000] [--problem FILE.cfg] [--repeat 3]

Poses: positions uniform in a box around the workspace (the start's position ± the box half-size), angles
uniform (phi, sigma over [-pi, pi], theta over [0, pi]). The best of --repeat runs is reported for each.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

# One thread for numpy's BLAS too, unless the caller chose otherwise (nothing is unset or overridden).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402

import cablenav  # noqa: E402

HERE = Path(__file__).resolve().parent
# the numpy oracle of the tests (tests/python/reference.py; not part of the package)
sys.path.insert(0, str(HERE.parent / "tests" / "python"))
import reference  # noqa: E402
DEFAULT_PROBLEM = HERE / "problems" / "robot1_qs_qg.cfg"


def random_poses(problem, n: int, half: float, rng: np.random.Generator) -> np.ndarray:
    centre = problem.start[:3]
    q = np.empty((n, 6))
    q[:, :3] = rng.uniform(centre - half, centre + half, size=(n, 3))
    q[:, 3] = rng.uniform(-np.pi, np.pi, n)
    q[:, 4] = rng.uniform(0.0, np.pi, n)
    q[:, 5] = rng.uniform(-np.pi, np.pi, n)
    return q


def best_time(fn, repeat: int):
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def reference_in_chunks(problem, poses: np.ndarray, chunk: int):
    """The numpy formula, vectorised over chunks of poses (a 10^6 batch at once needs gigabytes)."""
    feasible = np.empty(len(poses), dtype=bool)
    min_margin = np.empty(len(poses))
    model = reference.ModelArrays.of(problem)
    for s in range(0, len(poses), chunk):
        r = reference.evaluate(model, poses[s : s + chunk])
        feasible[s : s + chunk] = r.feasible
        min_margin[s : s + chunk] = r.min_margin
    return feasible, min_margin


def thread_report() -> str:
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        info = "threadpoolctl not installed (skipped)"
    else:
        pools = threadpool_info()
        info = "; ".join(
            f"{p.get('internal_api')} {p.get('version')} num_threads={p.get('num_threads')}" for p in pools
        )
        info = info or "no BLAS thread pools found"
    env = ", ".join(
        f"{v}={os.environ[v]}"
        for v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_CORETYPE")
        if v in os.environ
    )
    return f"{info}; env: {env}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=1_000_000, help="number of poses (default 1e6)")
    ap.add_argument("--problem", default=str(DEFAULT_PROBLEM), help="problem file (default Robot 1)")
    ap.add_argument("--half", type=float, default=250.0, help="half-size of the position box (problem units)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per implementation; the best is kept")
    ap.add_argument("--chunk", type=int, default=50_000, help="poses per numpy batch")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    if args.n < 1 or args.repeat < 1 or args.chunk < 1:
        ap.error("--n, --repeat and --chunk must be positive")

    problem = cablenav.load_problem(args.problem)
    poses = random_poses(problem, args.n, args.half, np.random.default_rng(args.seed))

    print(
        f"cablenav {cablenav.__version__}, numpy {np.__version__}, Python {platform.python_version()}, "
        f"{platform.machine()} ({os.cpu_count()} CPUs)"
    )
    print(f"threads: {thread_report()}")
    print(
        f"problem: {problem.name}; {args.n} random poses (positions start ± {args.half:g} {problem.units}, "
        f"angles uniform); best of {args.repeat}"
    )

    t_core, e = best_time(lambda: cablenav.evaluate(problem, poses), args.repeat)
    t_np, (feasible_np, min_margin_np) = best_time(lambda: reference_in_chunks(problem, poses, args.chunk), args.repeat)

    rate_core, rate_np = args.n / t_core, args.n / t_np
    print(f"cablenav.evaluate (C++ loop, 1 thread): {rate_core:12,.0f} poses/s  ({t_core:.3f} s)")
    print(f"numpy reference (batched np.linalg):    {rate_np:12,.0f} poses/s  ({t_np:.3f} s)")
    print(f"ratio C++ / numpy: {rate_core / rate_np:.1f}x")

    # the two must agree (apart from poses within rounding of the border)
    clear = np.abs(min_margin_np) > 1e-9
    disagree = int(np.count_nonzero(e.feasible[clear] != feasible_np[clear]))
    print(
        f"feasible: {int(e.feasible.sum())} of {args.n} ({100 * e.feasible.mean():.2f} %); "
        f"disagreements with numpy away from the border: {disagree}"
    )
    target = 3e5
    print(f"target >= {target:,.0f} poses/s for cablenav.evaluate: {'met' if rate_core >= target else 'NOT met'}")
    return 0 if disagree == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
