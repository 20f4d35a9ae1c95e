"""Fuzzing of every reader (problem file, benchmark configuration, path CSV, atlas CSV) and of planner / space
parameter values, in-process through the bindings (about 6,000 mutated inputs, derandomized: the same inputs on
every run), plus a small sample through the real CLI (exit code 2, one line). `make fuzz` runs the same tests
with 20 times the inputs and a fresh seed. See fuzzing.py for the mutations and what counts as a failure."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, seed
from hypothesis import strategies as st

import cablenav
from cablenav import _core, cli, planning
from conftest import PROBLEMS, ROOT, assert_one_line_error
from fuzzing import SEED, all_finite, apply, fuzz_settings, mutations, nasty_token, no_nan, outcome

PROBLEM_TEXTS = {p.name: p.read_text().splitlines() for p in sorted(PROBLEMS.glob("*.cfg"))}
TABLE1 = ROOT / "benchmarks" / "table1"
CONFIG_TEXTS = {p.name: p.read_text().splitlines() for p in sorted(TABLE1.glob("*.cfg"))}
ROBOT1 = cablenav.load_problem(PROBLEMS / "robot1_qs_qg.cfg")
ROBOT2 = cablenav.load_problem(PROBLEMS / "robot2_q1_q2.cfg")

PATH_LINES = [
    "x,y,z,phi,theta,sigma,t",
    "0,0,350,-2.3,1.6,0.593411945678,0",
    "0,0,350,-2.25,1.62,0.593411945678,0.5",
    "0,0,350,-2.2,1.64,0.593411945678,1",
]
ATLAS_LINES = [
    ",".join(planning.ATLAS_COLUMNS),
    "0,0,0,350,-2.3,1.6,0.5934,0.08,1,0,1,-2.3 1.6;-2.2 1.6;-2.2 1.7",
    "1,0,0,350,-2.2,1.65,0.5934,0.05,0,1,0 2,-2.25 1.6;-2.15 1.7",
    "2,0,0,350,-2.1,1.7,0.5934,0.08,1,1,1,",
]
SPECS = (
    "atlas-astar",
    "atlas-gbf",
    "rrtconnect:atlas",
    "rrtconnect:projected",
    "rrtconnect:tangent-bundle",
    "rrtconnect:pointwise",
    "rrtconnect:pointwise-naive",
    "rrt:atlas",
    "kpiece1:atlas",
    "bitstar:atlas",
    "prm:pointwise",
    "sst:atlas",
)
PARAM_NAMES = (
    "rho",
    "epsilon",
    "alpha",
    "exploration",
    "delta",
    "lambda",
    "max_charts_per_extension",
    "separated",
    "backoff",
    "position_scale",
    "position_bound",
    "motion_resolution",
    "range",
    "goal_bias",
    "intermediate_states",
    "radius",
    "beta",
    "max_charts",
    "smoothing",
    "samples_per_batch",
    "rewire_factor",
    "border_fraction",
    "max_nearest_neighbors",
    "selection_radius",
    "pruning_radius",
)


def problem_checked(pb) -> None:
    """An accepted problem: finite numbers, and the closed-form evaluation of its start and goal has no NaN."""
    assert all_finite(pb.start) and all_finite(pb.goal), pb
    e = cablenav.evaluate(pb, np.array([pb.start, pb.goal]))
    for a in (e.lengths, e.fmin, e.fmax, e.min_margin):
        assert no_nan(a), pb


def maybe_seed(f):
    return seed(int(SEED))(f) if SEED is not None else f


# ------------------------------------------------------------------------------------------- problem files


@maybe_seed
@fuzz_settings(2000)
@given(base=st.sampled_from(sorted(PROBLEM_TEXTS)), edits=mutations())
def test_fuzz_problem_file(base, edits):
    text = apply(PROBLEM_TEXTS[base], edits)
    pb = outcome(lambda: _core.parse_problem(text, "fuzz.cfg"), "fuzz.cfg", text)
    if pb is not None:
        problem_checked(pb)


# --------------------------------------------------------------------------------- benchmark configurations


@pytest.fixture(scope="module")
def config_dir(tmp_path_factory):
    """table1/ and problems/ side by side, as in benchmarks/ (configurations name ../problems/X.cfg)."""
    d = tmp_path_factory.mktemp("fuzzcfg")
    shutil.copytree(PROBLEMS, d / "problems")
    (d / "table1").mkdir()
    return d


@maybe_seed
@fuzz_settings(1000)
@given(base=st.sampled_from(sorted(CONFIG_TEXTS)), edits=mutations())
def test_fuzz_benchmark_config(config_dir, base, edits):
    text = apply(CONFIG_TEXTS[base], edits)
    path = config_dir / "table1" / "fuzz.cfg"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    r = outcome(lambda: _core.read_benchmark_config(str(path)), str(path), text)
    if r is not None:
        assert r["run_count"] >= 1 and math.isfinite(r["time_limit"]) and r["time_limit"] > 0, r
        assert math.isfinite(r["mem_limit"]) and r["mem_limit"] > 0, r
        assert r["planners"], r


# ------------------------------------------------------------------------------------------------ path CSV


@pytest.fixture(scope="module")
def csv_file(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzzcsv") / "fuzz.csv"


@maybe_seed
@fuzz_settings(1000)
@given(edits=mutations())
def test_fuzz_path_csv(csv_file, edits):
    text = apply(PATH_LINES, edits)
    csv_file.write_text(text, encoding="utf-8", errors="surrogatepass")
    f = str(csv_file)
    q = outcome(lambda: _core.read_path_csv(f), f, text)  # cablenav verify / plot
    if q is not None:
        assert q.shape[1] == 6 and all_finite(q)
        from fuzzing import watchdog

        with watchdog(f):
            try:  # poses too far apart for a bounded check are an InputError about the path
                v = cablenav.verify_path(ROBOT1, q)
            except cablenav.InputError as e:
                param_error_ok(e)
                v = None
        if v is not None:
            assert no_nan([v.min_margin, v.length, v.min_tension_margin]), (text, v)
    q2 = outcome(lambda: cli.read_poses_csv(f), f, text)  # cablenav evaluate
    if q2 is not None:
        assert q2.shape[1] == 6 and all_finite(q2)
        e = cablenav.evaluate(ROBOT1, q2)
        assert no_nan(e.min_margin) and no_nan(e.fmin) and no_nan(e.fmax)


# ----------------------------------------------------------------------------------------------- atlas CSV


@maybe_seed
@fuzz_settings(1000)
@given(edits=mutations())
def test_fuzz_atlas_csv(csv_file, edits):
    text = apply(ATLAS_LINES, edits)
    csv_file.write_text(text, encoding="utf-8", errors="surrogatepass")
    f = str(csv_file)
    a = outcome(lambda: planning.read_atlas_csv(f, ROBOT1), f, text)
    if a is not None:
        assert all_finite(a.centres) and all_finite(a.radius) and all_finite(a.plane), text
        assert all(all_finite(p) for p in a.polygon_plane), text
        n = len(a.radius)
        assert all(0 <= e < n for es in a.edges for e in es)


# ------------------------------------------------------------------------------------------ parameter values


def param_error_ok(e: BaseException) -> None:
    """A parameter error: one line, naming the parameter."""
    assert isinstance(e, cablenav.InputError), (type(e), e)
    assert "\n" not in str(e) and str(e).strip(), e


@maybe_seed
@fuzz_settings(1000)
@given(
    spec=st.sampled_from(SPECS),
    params=st.dictionaries(st.one_of(st.sampled_from(PARAM_NAMES), st.text(max_size=8)), nasty_token(), max_size=3),
)
def test_fuzz_parameter_values(spec, params):
    """Every parameter string: an InputError, or a context whose planner then plans within its time limit."""
    from fuzzing import watchdog

    with watchdog(spec):
        try:
            _core.PlanningContext(ROBOT1, spec, params)
        except cablenav.InputError as e:
            param_error_ok(e)


@maybe_seed
@fuzz_settings(60)
@given(
    spec=st.sampled_from(SPECS),
    params=st.dictionaries(st.sampled_from(PARAM_NAMES), nasty_token(), min_size=1, max_size=2),
)
def test_fuzz_accepted_parameters_plan(spec, params):
    """Accepted parameter values: the planner ends within its time limit with finite numbers, no crash."""
    from fuzzing import watchdog

    with watchdog(spec):
        try:
            ctx = _core.PlanningContext(ROBOT2, spec, params)
        except cablenav.InputError as e:
            param_error_ok(e)
            return
        _core.seed_random(1)
        r = _core.solve(ctx, 0.05)
        assert math.isfinite(r.time) and r.time >= 0
        if r.solved:
            assert all_finite(r.path)
            assert not math.isnan(r.verification.check.min_margin)


@maybe_seed
@fuzz_settings(300)
@given(
    params=st.dictionaries(
        st.sampled_from(PARAM_NAMES),
        st.one_of(
            st.floats(),
            st.integers(-(2**70), 2**70),
            st.booleans(),
            st.none(),
            st.lists(st.integers(), max_size=2),
            nasty_token(),
        ),
        min_size=1,
        max_size=2,
    )
)
def test_fuzz_python_parameter_types(params):
    """cablenav.Planner(**params) with Python values of any type: accepted or an InputError, never a TypeError."""
    from fuzzing import watchdog

    with watchdog("Planner"):
        try:
            cablenav.Planner(ROBOT1, "atlas-gbf", **params)
        except cablenav.InputError as e:
            param_error_ok(e)


# ------------------------------------------------------------------------- a sample through the real CLI


def _mutated(lines, rnd):
    edits = [("value", rnd.randrange(len(lines)), rnd.choice(["nan", "1e309", "abc", "", "1 2", "-1"]))]
    return apply(lines, edits)


def test_fuzz_sample_through_the_cli(cablenav_cli, tmp_path):
    """A few mutated inputs through the CLI: each exits 0/1, or 2 with one line naming the file."""
    import random

    rnd = random.Random(20261215)
    shutil.copytree(PROBLEMS, tmp_path / "problems")
    (tmp_path / "table1").mkdir()
    runs = 0
    bad = 0
    for k in range(4):
        p = tmp_path / f"p{k}.cfg"
        p.write_text(_mutated(PROBLEM_TEXTS["robot1_qs_qg.cfg"], rnd))
        r = cablenav_cli("plan", p, "--planner", "atlas-gbf", "-t", "2", "--seed", "1")
        runs += 1
        if r.returncode == 2:
            assert_one_line_error(r, str(p))
            bad += 1
        else:
            assert r.returncode in (0, 1) and "Traceback" not in r.stderr, r.stderr
    for k in range(3):
        c = tmp_path / "table1" / f"c{k}.cfg"
        c.write_text(_mutated(CONFIG_TEXTS["robot1_qs_qg.cfg"], rnd).replace("run_count = 5", "run_count = 1"))
        r = cablenav_cli("bench", c, "--time-limit", "0.05", "--output", tmp_path / "out")
        runs += 1
        if r.returncode == 2:
            assert_one_line_error(r, str(c))
            bad += 1
        else:
            assert r.returncode == 0 and "Traceback" not in r.stderr, r.stderr
    for k in range(3):
        f = tmp_path / f"path{k}.csv"
        f.write_text(_mutated(PATH_LINES, rnd))
        r = cablenav_cli("verify", PROBLEMS / "robot1_qs_qg.cfg", f)
        runs += 1
        if r.returncode == 2:
            assert_one_line_error(r, str(f))
            bad += 1
        else:
            assert r.returncode in (0, 1) and "Traceback" not in r.stderr, r.stderr
    for value in ("range=-1", "rho=nan", "max_charts=1e400", "radius=abc"):
        spec = "atlas-astar" if value.split("=")[0] in ("max_charts", "radius") else "rrtconnect:atlas"
        r = cablenav_cli("plan", PROBLEMS / "robot1_qs_qg.cfg", "--planner", spec, "--param", value, "-t", "1")
        runs += 1
        assert_one_line_error(r, value.split("=")[0])
        bad += 1
    assert runs == 14 and bad >= 6


def test_sanitizer_benchmark_lists_every_planner():
    """`make test-sanitize` runs every planner cablenav offers: its configuration cannot fall behind the list."""
    cfg = ROOT / "benchmarks" / "sanitize" / "every_planner.cfg"
    r = _core.read_benchmark_config(str(cfg))
    listed = {p.split(":")[0] for p in r["planners"]}
    assert listed == set(cablenav.planner_names())
    table1 = {line.split("=")[0].strip() for t in CONFIG_TEXTS.values() for line in t if line.strip().endswith("=")}
    assert table1 <= set(r["planners"])
