"""Shared fixtures: the paper's problem files, temporary problem files, and a CLI runner.

The tests run against the installed package (``pip install --no-build-isolation .``): the source tree's
python/cablenav has no compiled _core.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, List, Optional

import numpy as np
import pytest

import cablenav

ROOT = Path(__file__).resolve().parents[2]
PROBLEMS = ROOT / "benchmarks" / "problems"
ROBOT1 = PROBLEMS / "robot1_qs_qg.cfg"


def write_path(path, poses):
    """Write poses as a path CSV (header x,y,z,phi,theta,sigma, full precision); returns the path."""
    with open(path, "w") as f:
        f.write("x,y,z,phi,theta,sigma\n")
        for q in poses:
            f.write(",".join(repr(float(v)) for v in q) + "\n")
    return path


def pose_steps(q) -> np.ndarray:
    """q[k+1] - q[k] with phi and sigma the short way round (as the verifier moves), (K - 1, 6)."""
    d = np.diff(np.asarray(q, dtype=float).reshape(-1, 6), axis=0)
    d[:, [3, 5]] = cablenav._core.wrap_angles(d[:, [3, 5]].ravel()).reshape(-1, 2)
    return d


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator: every random test is deterministic."""
    return np.random.default_rng(20240611)


@pytest.fixture(scope="session")
def problems_dir() -> Path:
    return PROBLEMS


@pytest.fixture(scope="session")
def robot1() -> cablenav.Problem:
    return cablenav.load_problem(ROBOT1)


def edit_problem_text(text: str, set_keys: Optional[Dict[str, str]] = None, drop: List[str] = ()) -> str:
    """Replace the values of [problem] keys (or add them), drop keys; comments kept elsewhere."""
    set_keys = dict(set_keys or {})
    out = []
    for line in text.splitlines():
        m = re.match(r"\s*([A-Za-z0-9_.]+)\s*=", line)
        key = m.group(1) if m else None
        if key in drop:
            continue
        if key in set_keys:
            out.append(f"{key} = {set_keys.pop(key)}")
            continue
        out.append(line)
    out.extend(f"{k} = {v}" for k, v in set_keys.items())
    return "\n".join(out) + "\n"


@pytest.fixture
def write_problem(tmp_path) -> Callable[..., Path]:
    """write_problem(name, set_keys={...}, drop=[...], base=ROBOT1) -> path of an edited copy of a problem."""

    def write(name: str = "edited.cfg", set_keys=None, drop=(), base: Path = ROBOT1) -> Path:
        path = tmp_path / name
        path.write_text(edit_problem_text(base.read_text(), set_keys, list(drop)))
        return path

    return write


@dataclass
class CliResult:
    returncode: int
    stdout: str
    stderr: str

    @property
    def stderr_lines(self) -> List[str]:
        return self.stderr.splitlines()


@pytest.fixture(scope="session", autouse=True)
def matplotlib_config(tmp_path_factory):
    """A private matplotlib config/cache dir for the session (also for the CLI subprocesses), its font cache
    built once up front: otherwise a fresh machine's first plot logs "building the font cache" on stderr,
    and one without a writable home warns on every start."""
    path = tmp_path_factory.mktemp("mplconfig")
    old = os.environ.get("MPLCONFIGDIR")
    os.environ["MPLCONFIGDIR"] = str(path)
    subprocess.run([sys.executable, "-c", "import matplotlib.font_manager"], check=True, capture_output=True)
    yield path
    if old is None:
        del os.environ["MPLCONFIGDIR"]
    else:
        os.environ["MPLCONFIGDIR"] = old


@pytest.fixture(scope="session")
def cablenav_cli() -> Callable[..., CliResult]:
    """Run ``python -m cablenav ARGS`` in a subprocess (the installed package)."""

    def run(*args, cwd: Optional[Path] = None, timeout: float = 60) -> CliResult:
        p = subprocess.run(
            [sys.executable, "-m", "cablenav", *map(str, args)],
            capture_output=True,
            text=True,
            cwd=cwd,
            timeout=timeout,
        )
        return CliResult(p.returncode, p.stdout, p.stderr)

    return run


def assert_one_line_error(r: CliResult, *fragments: str) -> str:
    """Exit 2, exactly one non-empty stderr line 'cablenav: error: ...' containing every fragment."""
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "Traceback" not in r.stderr
    lines = r.stderr_lines
    assert len(lines) == 1 and lines[0].strip(), r.stderr
    line = lines[0]
    assert line.startswith("cablenav: error: "), line
    for f in fragments:
        assert f in line, (f, line)
    return line


# ------------------------------------------------------------------------------------------------- planning

ROBOT1_NOPATH = PROBLEMS / "robot1_nopath.cfg"
ROBOT2_Q1_Q2 = PROBLEMS / "robot2_q1_q2.cfg"
ROBOT2_Q2_Q3 = PROBLEMS / "robot2_q2_q3.cfg"


def parse_json_line(text: str) -> dict:
    """The one JSON object a subcommand prints: exactly one line, strict JSON (no NaN / Infinity)."""
    import json

    lines = text.splitlines()
    assert len(lines) == 1, text

    def no_constant(name):
        raise AssertionError(f"non-standard JSON constant {name}")

    obj = json.loads(lines[0], parse_constant=no_constant)
    assert isinstance(obj, dict)
    return obj


@dataclass
class PlannedOutputs:
    """`cablenav plan` run once for the session: Robot 1 with atlas-gbf, its path and atlas files."""

    result: CliResult
    json: dict
    path: Path
    atlas: Path


@pytest.fixture(scope="session")
def robot1_planned(tmp_path_factory, cablenav_cli) -> PlannedOutputs:
    out = tmp_path_factory.mktemp("planned")
    path, atlas = out / "r1_path.csv", out / "r1_atlas.csv"
    r = cablenav_cli("plan", ROBOT1, "--planner", "atlas-gbf", "--seed", "1", "--output", path, "--atlas-output", atlas)
    assert r.returncode == 0, r.stderr
    return PlannedOutputs(r, parse_json_line(r.stdout), path, atlas)
