#!/usr/bin/env python3
"""Cost of the navigation constraint from Python, beside the same calls looped in C++, in one run.

    .venv/bin/python benchmarks/bench_constraint.py [--problem FILE.cfg] [--calls 20000] [--repeat 7]

For Robot 1 (the problem's (phi, theta) slice and the same robot with a free 6-D motion), for the reduced and
the full formulation, at the lifted start state (function + Jacobian) and from a perturbation of it
(projection), in microseconds per call:

- C++: ``cablenav._core._time_constraint`` loops the C++ calls (no Python in the loop);
- cablenav.Constraint: numpy in / out from Python, allocating (``function(x)``, ``jacobian(x)``) and writing into
  given arrays (``function_into``, ``jacobian_into``, as the adapter does), ``project(x)``;
- ompl adapter (``cablenav.ompl_interop``, the official ``ompl`` 2.x bindings): as OMPL's C++ calls it, through
  its nanobind trampoline into the Python methods and back into our C++: F from ``isSatisfied(x)`` (a C++ call of
  function() and a norm), J from ``ompl.base.Constraint.jacobian`` (virtual dispatch), the projection OMPL's own
  Newton (``ompl.base.Constraint.project`` on an AtlasStateSpace state: one Python round trip per F and per J
  evaluation, and an SVD per Newton step), and the adapter whose projection is cablenav's C++
  (NativeProjectionConstraint: one round trip per projection).

Projections start from a small perturbation of the lifted state (all coordinates, relative 1e-4). cablenav's
C++ projection keeps the motion coordinates and lifts the auxiliary variables in closed form; OMPL's generic one
is a Newton iteration (tolerance 1e-8) with an SVD of the Jacobian per step.

The best of --repeat runs is reported for each (a run: up to --calls calls, fewer for dear operations: about
0.1 s of work); ratios are to the C++ column. The machine should be otherwise idle.
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import sys
import time
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402

import cablenav  # noqa: E402
from cablenav import _core  # noqa: E402

HERE = Path(__file__).resolve().parent
DEFAULT_PROBLEM = HERE / "problems" / "robot1_qs_qg.cfg"


def free_motion(problem_path: Path):
    """The problem's robot with a free 6-D motion (no slice)."""
    text = problem_path.read_text()
    text = re.sub(r"(?m)^\s*motion\s*=.*$", "motion = free", text)
    text = re.sub(r"(?m)^\s*slice\.fixed\s*=.*$", "", text)
    return cablenav.parse_problem(text, str(problem_path) + " (free motion)")


#: seconds of work per timed run of one operation (the number of calls follows from a first call)
BUDGET = 0.1


def calls_for(seconds_per_call: float, cap: int) -> int:
    return int(max(3, min(cap, BUDGET / max(seconds_per_call, 1e-9))))


def best(fn, calls: int, repeat: int) -> float:
    """Best seconds per call of fn() (which itself makes one call); at most `calls` calls per run, fewer when a
    call is dear (about BUDGET seconds per run)."""
    fn()  # warm up
    t0 = time.perf_counter()
    fn()
    calls = calls_for(time.perf_counter() - t0, calls)
    out = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        out = min(out, (time.perf_counter() - t0) / calls)
    return out


def best_cpp(c, x, calls: int, what: str, repeat: int) -> float:
    _core._time_constraint(c, x, 10, what)  # warm up
    calls = calls_for(_core._time_constraint(c, x, 1, what), calls)
    return min(_core._time_constraint(c, x, calls, what) for _ in range(repeat))


def measure(problem, formulation: str, calls: int, repeat: int, rng: np.random.Generator, ompl_ok: bool):
    c = cablenav.Constraint(problem, formulation)
    x = c.lift(problem.start)
    n, co = c.ambient_dimension, c.co_dimension
    y0 = x + 1e-4 * rng.standard_normal(n) * np.maximum(np.abs(x), 1e-2)  # a projection that converges
    ok, yp = c.project(y0)
    assert ok and c.is_valid(yp), "projection of the benchmark's perturbed state failed"
    out = np.zeros(co)
    J = np.zeros((co, n), order="F")
    pc = max(calls // 10, 200)  # projections are ~10x dearer

    row = {"n": n, "co": co}
    row["cpp_fj"] = best_cpp(c, x, calls, "function+jacobian", repeat)
    row["cpp_proj"] = best_cpp(c, y0, pc, "project", repeat)
    f, jac, fi, ji = c.function, c.jacobian, c.function_into, c.jacobian_into
    row["py_fj_alloc"] = best(lambda: (f(x), jac(x)), calls // 4, repeat)
    row["py_fj_into"] = best(lambda: (fi(x, out), ji(x, J)), calls // 4, repeat)
    proj = c.project
    row["py_proj"] = best(lambda: proj(y0), pc // 2, repeat)

    if ompl_ok:
        import ompl.base as ob

        from cablenav import ompl_interop

        a = ompl_interop.NavigationConstraint(c)
        sat = a.isSatisfied
        row["ad_f"] = best(lambda: sat(x), calls // 4, repeat)
        jb = ob.Constraint.jacobian
        row["ad_j"] = best(lambda: jb(a, x, J), calls // 4, repeat)
        row["ad_fj"] = row["ad_f"] + row["ad_j"]

        # projection as OMPL does it: ConstrainedStateSpace states, Constraint::project(State*)
        ip = ompl_interop.make_atlas_problem(problem, planner=None, manifold=formulation)
        s = ip.space.allocState()
        y_list = y0.tolist()
        pb = ob.Constraint.project

        def reset():
            s.copy(y_list)

        t_reset = best(reset, calls, repeat)

        def proj_ompl():
            s.copy(y_list)
            return pb(ip.ompl_constraint, s)

        row["ad_proj"] = best(proj_ompl, pc // 2, repeat) - t_reset
        reset()
        assert pb(ip.ompl_constraint, s) and c.is_satisfied(ip.state_vector(s))
        ipn = ompl_interop.make_atlas_problem(problem, planner=None, manifold=formulation, native_projection=True)
        sn = ipn.space.allocState()

        def proj_native():
            sn.copy(y_list)
            return pb(ipn.ompl_constraint, sn)

        row["ad_proj_native"] = best(proj_native, pc // 2, repeat) - t_reset
        sn.copy(y_list)
        assert pb(ipn.ompl_constraint, sn) and c.is_satisfied(ipn.state_vector(sn))
        row["reset"] = t_reset
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--problem", type=Path, default=DEFAULT_PROBLEM)
    ap.add_argument("--calls", type=int, default=20000, help="C++ loop length of function+jacobian (default 20000)")
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args(argv)
    if args.calls < 100 or args.repeat < 1:
        ap.error("--calls >= 100 and --repeat >= 1")
    try:
        import ompl.base  # noqa: F401

        ompl_ok = True
    except ImportError:
        ompl_ok = False

    slice_problem = cablenav.load_problem(args.problem)
    cases = [
        ("slice " + "/".join(cablenav.Constraint(slice_problem).motion_names), slice_problem),
        ("free 6-D", free_motion(args.problem)),
    ]
    rng = np.random.default_rng(20240611)
    print(
        f"cablenav {cablenav.__version__}, Python {platform.python_version()}, numpy {np.__version__}, "
        f"{platform.machine()}, {os.cpu_count()} CPUs; problem {slice_problem.name}; best of {args.repeat}"
    )
    if not ompl_ok:
        print("(the ompl package is not installed: no adapter columns)")
    print()
    us = 1e6
    head = (
        f"{'motion':<18}{'manifold':<9}{'n x co':>9} | {'F+J C++':>8}{'py alloc':>9}{'py into':>8}"
        f"{'adapter':>8} | {'proj C++':>10}{'py':>10}{'adapter':>10}{'native':>10}"
    )
    print("microseconds per call")
    print(head)
    print("-" * len(head))
    rows = []
    for name, problem in cases:
        for formulation in ("reduced", "full"):
            r = measure(problem, formulation, args.calls, args.repeat, rng, ompl_ok)
            rows.append((name, formulation, r))

            def ad(k, r=r):
                return f"{r[k] * us:>8.2f}" if k in r else f"{'-':>8}"

            def pr(k, r=r):
                return f"{r[k] * us:>10.1f}" if k in r else f"{'-':>10}"

            print(
                f"{name:<18}{formulation:<9}{str(r['n']) + ' x ' + str(r['co']):>9} | {r['cpp_fj'] * us:>8.2f}"
                f"{r['py_fj_alloc'] * us:>9.2f}{r['py_fj_into'] * us:>8.2f}{ad('ad_fj')} | {r['cpp_proj'] * us:>10.1f}"
                f"{r['py_proj'] * us:>10.1f}{pr('ad_proj')}{pr('ad_proj_native')}"
            )
    print()
    print("ratios to C++")
    head2 = (
        f"{'motion':<18}{'manifold':<9} | {'F+J py alloc':>12}{'py into':>8}{'adapter':>8} | "
        f"{'proj py':>8}{'adapter':>8}{'native':>8}"
    )
    print(head2)
    print("-" * len(head2))
    for name, formulation, r in rows:

        def q(k, base, r=r):
            return f"{r[k] / r[base]:>8.1f}" if k in r else f"{'-':>8}"

        print(
            f"{name:<18}{formulation:<9} | {r['py_fj_alloc'] / r['cpp_fj']:>12.1f}{q('py_fj_into', 'cpp_fj')}"
            f"{q('ad_fj', 'cpp_fj')} | {q('py_proj', 'cpp_proj')}{q('ad_proj', 'cpp_proj')}"
            f"{q('ad_proj_native', 'cpp_proj')}"
        )
    if ompl_ok:
        print()
        print(
            "adapter F+J: isSatisfied(x) (F and a norm) + ompl.base.Constraint.jacobian (virtual), each a C++ -> "
            "Python -> C++ round trip; adapter projections: OMPL's Newton on a state (the state copy, "
            f"{rows[0][2]['reset'] * us:.2f} us, subtracted); native: cablenav's C++ projection, one round trip."
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
