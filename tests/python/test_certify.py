"""Certified verification (issue 9): cablenav.verify_path(..., certify=True), `cablenav verify` (certifies by
default), `cablenav plan --certify`, and their one-line errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

import cablenav
from conftest import ROBOT1, ROBOT1_NOPATH, assert_one_line_error, parse_json_line, write_path

CERTIFY_KEYS = {"certified", "certified_min_margin", "certified_min_margin_name", "undecided_segments", "certify_time"}


def band_segment(problem):
    """The segment of issue 9 in robot1_nopath's slice: feasible ends, det J = 0 crossed in between."""
    a, b = problem.start.copy(), problem.start.copy()
    a[3], a[4] = -1.99996, 1.41003
    b[3], b[4] = -1.84728, 1.47127
    return a, b


def test_band_is_refuted_even_where_the_samples_pass():
    pb = cablenav.load_problem(ROBOT1_NOPATH)
    a, b = band_segment(pb)
    coarse = cablenav.verify_path(pb, [a, b], resolution=0.5)
    assert coarse.certified is None  # not asked for
    c = cablenav.verify_path(pb, [a, b], resolution=0.5, certify=True)
    assert c.certified is False and c.certified_min_margin is None
    assert c.refuted is not None and c.refuted.startswith("segment 0 (t = ") and "(proved)" in c.refuted
    assert c.undecided_segments == 0 and c.certify_time >= 0


def test_certified_bound_is_below_the_sampled_minimum(robot1):
    q = robot1.start.copy()
    q[3] += 0.05
    v = cablenav.verify_path(robot1, [robot1.start, q], certify=True)
    assert v.feasible and v.certified is True and v.undecided_segments == 0
    assert 0 < v.certified_min_margin <= v.min_margin
    assert v.certified_min_margin >= v.min_margin - 0.02 * abs(v.min_margin)
    assert v.certified_min_margin_name in cablenav.margin_names()
    # a threshold above what the segment has: not certified
    high = cablenav.verify_path(robot1, [robot1.start, q], certify=True, threshold=v.min_margin * 1.5)
    assert high.certified is False
    with pytest.raises(cablenav.InputError, match="threshold"):
        cablenav.verify_path(robot1, [robot1.start, q], certify=True, threshold=math.nan)


def test_cli_verify_certifies_by_default(tmp_path, cablenav_cli):
    pb = cablenav.load_problem(ROBOT1_NOPATH)
    a, b = band_segment(pb)
    path = write_path(tmp_path / "band.csv", [a, b])
    r = cablenav_cli("verify", ROBOT1_NOPATH, path, "-r", "0.5")
    assert r.returncode == 1, r.stderr
    j = parse_json_line(r.stdout)
    assert set(j) >= CERTIFY_KEYS
    assert j["certified"] is False and j["certified_min_margin"] is None and j["refuted"]
    s = cablenav_cli("verify", ROBOT1_NOPATH, path, "-r", "0.5", "--no-certify")
    js = parse_json_line(s.stdout)
    assert js["certified"] is None and js["certify_time"] is None
    assert s.returncode == (0 if js["verified"] else 1)


def test_cli_verify_certified_path(robot1, tmp_path, cablenav_cli):
    q = robot1.start.copy()
    q[3] += 0.05
    path = write_path(tmp_path / "short.csv", [robot1.start, q])
    r = cablenav_cli("verify", ROBOT1, path)
    assert r.returncode == 0, r.stderr
    j = parse_json_line(r.stdout)
    assert j["verified"] is True and j["certified"] is True and j["undecided_segments"] == 0
    assert 0 < j["certified_min_margin"] <= j["min_margin"]


def test_cli_plan_certify_keys(tmp_path, cablenav_cli):
    # no path exists: nothing to certify, certified false, exit 1; without --certify the keys are null
    r = cablenav_cli("plan", ROBOT1_NOPATH, "--planner", "rrtconnect:pointwise", "--seed", "1", "-t", "0.3", "--certify")
    assert r.returncode == 1, r.stderr
    j = parse_json_line(r.stdout)
    assert set(j) >= CERTIFY_KEYS and j["solved"] is False and j["certified"] is False


def test_cli_bad_threshold(tmp_path, cablenav_cli):
    path = write_path(tmp_path / "p.csv", [np.zeros(6)])
    assert_one_line_error(cablenav_cli("verify", ROBOT1, path, "--threshold", "nan"), "threshold")
