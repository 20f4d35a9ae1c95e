#!/usr/bin/env python3
"""Side-by-side speed of two revisions of cablenav on the same problems.

    benchmarks/compare_revisions.py [--base REV] [--head REV] [--runs N] [--time-limit S]
                                    [--case PROBLEM.cfg:PLANNER[:NAME=VALUE,...]] ...

A case's NAME=VALUE sets a planner parameter, space.NAME=VALUE a space parameter: chart counts are chaotic
(docs/decisions.md), so a chart-count comparison takes several cases that differ only in
space.projection_tolerance (1e-8, 5e-9, 2e-9, ...; both revisions must have that parameter, 60a2740 on).

Builds each revision (default base: the merge base of HEAD and main; default head: this work tree as it is, with
uncommitted changes) in Release with ccache -- a revision in a temporary `git worktree` under
/tmp/cablenav-compare/REV, the work tree in its own build/release -- and runs every case with both builds'
C++ runner `cablenav_benchmark` (one process per run, so that the peak RSS is the run's own). Per case it prints
the median time, charts, microseconds per chart, peak RSS over the bare process per chart (the bare process: the
same problem and planner stopped after its first chart, max_charts = 1) and the ratios base / head.

The problems are always the head's files (benchmarks/problems/*.cfg), so both builds answer the same queries.
Standard library only; runs in any Python 3.8+.
"""

import argparse
import os
import re
import shlex
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PROBLEMS = os.path.join(ROOT, "benchmarks", "problems")

DEFAULT_CASES = [
    "robot1_qs_qg.cfg:atlas-astar",
    "robot1_qs_qg.cfg:atlas-gbf",
    "robot1_nopath.cfg:atlas-astar",
    "robot2_q2_q3.cfg:atlas-gbf",
    "robot2_q2_q3_sigma_free.cfg:atlas-astar",
    "robot2_q2_q3_free.cfg:atlas-gbf",
]

LINE = re.compile(r"^\[\d+/\d+\] \S+ (?P<planner>\S+): (?P<status>[A-Za-z ]+?)"
                  r"(?P<verified>, verified|, REJECTED by the verifier)?, (?P<time>[-+0-9.eE]+) s, "
                  r"(?P<charts>\d+) charts")


def fail(msg):
    print("compare_revisions: error: " + msg, file=sys.stderr)
    sys.exit(2)


def git(*args, cwd=ROOT):
    return subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True, text=True).stdout.strip()


def build(src, build_dir, log):
    os.makedirs(os.path.dirname(log), exist_ok=True)
    env = dict(os.environ)
    env.setdefault("CMAKE_CXX_COMPILER_LAUNCHER", "ccache")
    env.setdefault("CCACHE_DIR", "/work/.ccache")
    env.setdefault("CCACHE_BASEDIR", os.path.dirname(src))
    jobs = os.environ.get("JOBS", "2")
    cmds = [["cmake", "-S", src, "-B", build_dir, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
             "-DCABLENAV_BUILD_TESTS=OFF", "-DCABLENAV_BUILD_PYTHON=OFF", "-DCABLENAV_BUILD_BENCHMARKS=ON",
             "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"],
            ["cmake", "--build", build_dir, "--target", "cablenav_benchmark", "-j", jobs]]
    for c in cmds:
        print("  $ " + " ".join(shlex.quote(a) for a in c), file=sys.stderr)
        with open(log, "a") as f:
            r = subprocess.run(c, stdout=f, stderr=subprocess.STDOUT, env=env)
        if r.returncode != 0:
            fail("build failed (see %s)" % log)
    exe = os.path.join(build_dir, "benchmarks", "cablenav_benchmark")
    if not os.path.exists(exe):
        fail("no %s after the build" % exe)
    return exe


def prepare(rev, workdir):
    """Returns (label, source dir) of a revision: the work tree itself for None, else a temporary worktree."""
    if rev is None:
        return "worktree", ROOT
    sha = git("rev-parse", "--verify", rev + "^{commit}")
    path = os.path.join(workdir, sha[:12])
    if not os.path.exists(os.path.join(path, "CMakeLists.txt")):
        os.makedirs(workdir, exist_ok=True)
        git("worktree", "add", "--detach", path, sha)
    return sha[:12], path


def parse_case(text):
    parts = text.split(":")
    if len(parts) < 2:
        fail("--case: expected PROBLEM.cfg:PLANNER[:NAME=VALUE,...], got %r" % text)
    # the planner may itself contain a colon (rrtconnect:pointwise)
    params = {}
    if "=" in parts[-1]:
        for kv in parts[-1].split(","):
            k, _, v = kv.partition("=")
            params[k.strip()] = v.strip()
        parts = parts[:-1]
    problem = parts[0]
    planner = ":".join(parts[1:])
    path = problem if os.path.isabs(problem) else os.path.join(PROBLEMS, problem)
    if not os.path.exists(path):
        fail("--case: no problem file %s" % path)
    return {"name": text, "problem": path, "planner": planner, "params": params}


def config_text(case, time_limit, extra):
    # NAME=VALUE: a parameter of the planner; space.NAME=VALUE: of the space (its [space] section), e.g.
    # space.projection_tolerance=5e-9 for one draw of the chart-count spread (docs/decisions.md)
    params = dict(case["params"])
    params.update(extra)
    space = {k[len("space."):]: v for k, v in params.items() if k.startswith("space.")}
    planner = {k: v for k, v in params.items() if not k.startswith("space.")}
    lines = ["[benchmark]", "problem = " + case["problem"], "time_limit = %g" % time_limit, "mem_limit = 16384",
             "run_count = 1", "output = " + tempfile.gettempdir(), ""]
    if space:
        lines += ["[space]"] + ["%s = %s" % kv for kv in space.items()] + [""]
    lines += ["[planner]", case["planner"] + " ="]
    lines += ["%s.%s = %s" % (case["planner"], k, v) for k, v in planner.items()]
    return "\n".join(lines) + "\n"


def run_measured(exe, case, time_limit, tmp, extra=None):
    cfg = os.path.join(tmp, "case.cfg")
    with open(cfg, "w") as f:
        f.write(config_text(case, time_limit, extra or {}))
    outdir = os.path.join(tmp, "out")
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        p = subprocess.Popen([exe, cfg, "--output", outdir], stdout=out, stderr=err)
        _, status, ru = os.wait4(p.pid, 0)
        p.returncode = (status >> 8) if os.WIFEXITED(status) else 128 + (status & 0x7F)
        out.seek(0)
        err.seek(0)
        text, etext = out.read(), err.read()
    if p.returncode != 0:
        fail("%s %s: exit %d: %s" % (exe, case["name"], p.returncode, etext.strip()[-500:]))
    m = None
    for line in text.splitlines():
        m = LINE.match(line) or m
    if m is None:
        fail("%s %s: no result line in %r" % (exe, case["name"], text[-500:]))
    return {"status": m.group("status") + (" verified" if m.group("verified") == ", verified" else
                                           (" REJECTED" if m.group("verified") else "")),
            "time": float(m.group("time")), "charts": int(m.group("charts")), "rss_kb": ru.ru_maxrss}


def measure(exe, case, runs, time_limit, tmp):
    continuation = case["planner"].startswith("atlas-")
    # the bare process: same problem and planner, stopped after its first chart
    bare = run_measured(exe, case, time_limit, tmp, {"max_charts": "1"}) if continuation else None
    rs = [run_measured(exe, case, time_limit, tmp) for _ in range(runs)]
    t = statistics.median(r["time"] for r in rs)
    charts = statistics.median(r["charts"] for r in rs)
    rss = statistics.median(r["rss_kb"] for r in rs)
    res = {"time": t, "charts": charts, "rss_kb": rss, "status": sorted(set(r["status"] for r in rs)),
           "times": [r["time"] for r in rs]}
    res["us_per_chart"] = 1e6 * t / charts if charts else float("nan")
    if bare is not None and charts > bare["charts"]:
        res["bare_kb"] = bare["rss_kb"]
        res["kb_per_chart"] = max(0.0, rss - bare["rss_kb"]) / (charts - bare["charts"])
    else:
        res["bare_kb"] = float("nan")
        res["kb_per_chart"] = float("nan")
    return res


def ratio(a, b):
    return a / b if b else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--base", help="revision to compare against (default: git merge-base HEAD main)")
    ap.add_argument("--head", help="revision to judge (default: this work tree as it is)")
    ap.add_argument("--runs", type=int, default=3, help="runs per case and revision (median; default 3)")
    ap.add_argument("--time-limit", type=float, default=30.0, help="seconds per run (default 30)")
    ap.add_argument("--case", action="append", help="PROBLEM.cfg:PLANNER[:NAME=VALUE,...] (repeatable; "
                    "default: " + " ".join(DEFAULT_CASES) + ")")
    ap.add_argument("--workdir", default=os.path.join(tempfile.gettempdir(), "cablenav-compare"),
                    help="where the temporary worktrees and their builds go")
    ap.add_argument("--no-build", action="store_true", help="reuse existing builds")
    ap.add_argument("--head-exe", help="use this cablenav_benchmark for the head instead of building it (e.g. "
                    "build/cpp/benchmarks/cablenav_benchmark, RelWithDebInfo: slower than Release, so the ratios "
                    "are conservative)")
    a = ap.parse_args()
    if a.runs < 1:
        fail("--runs: expected a positive integer")
    cases = [parse_case(c) for c in (a.case or DEFAULT_CASES)]
    base = a.base or git("merge-base", "HEAD", "main")

    builds = []
    for rev in (base, a.head):
        if rev is a.head and a.head_exe:
            builds.append(("head-exe", os.path.abspath(a.head_exe)))
            continue
        label, src = prepare(rev, a.workdir)
        bdir = os.path.join(src, "build", "release") if rev is None else os.path.join(src, "build-release")
        exe = os.path.join(bdir, "benchmarks", "cablenav_benchmark")
        if not (a.no_build and os.path.exists(exe)):
            print("building %s in %s" % (label, bdir), file=sys.stderr)
            exe = build(src, bdir, os.path.join(a.workdir if rev else bdir, "build-%s.log" % label))
        builds.append((label, exe))

    print("base %s  head %s  runs %d  time limit %g s" % (builds[0][0], builds[1][0], a.runs, a.time_limit))
    hdr = ("case", "rev", "status", "time s", "charts", "us/chart", "KB/chart", "peak MB")
    print("%-46s %-12s %-22s %9s %8s %9s %9s %8s" % hdr)
    with tempfile.TemporaryDirectory() as tmp:
        for case in cases:
            rows = []
            for label, exe in builds:
                r = measure(exe, case, a.runs, a.time_limit, tmp)
                rows.append(r)
                print("%-46s %-12s %-22s %9.4f %8d %9.1f %9.2f %8.1f" % (
                    case["name"][:46], label, "/".join(r["status"])[:22], r["time"], r["charts"], r["us_per_chart"],
                    r["kb_per_chart"], r["rss_kb"] / 1024.0), flush=True)
            b, h = rows
            print("%-46s %-12s time %.2fx  charts %.2fx  us/chart %.2fx  KB/chart %.2fx" % (
                "", "base/head", ratio(b["time"], h["time"]), ratio(b["charts"], h["charts"]),
                ratio(b["us_per_chart"], h["us_per_chart"]), ratio(b["kb_per_chart"], h["kb_per_chart"])),
                flush=True)


if __name__ == "__main__":
    main()
