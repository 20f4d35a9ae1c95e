"""cablenav.verify_path and `cablenav verify`: the closed-form check along every straight pose segment."""

from __future__ import annotations

import numpy as np
import pytest

import cablenav
from cablenav import _core
from conftest import ROBOT1, assert_one_line_error, parse_json_line, write_path

HEADER = "x,y,z,phi,theta,sigma"

VERIFY_FIELDS = {
    "problem",
    "path_file",
    "verified",
    "feasible",
    "poses",
    "samples",
    "violations",
    "min_margin",
    "min_margin_name",
    "min_margin_at",
    "min_margin_segment",
    "min_margin_t",
    "min_margin_pose",
    "min_tension_margin",
    "first_violation",
    "first_violation_at",
    "first_violation_pose",
    "length",
    "motion_residual",
    "resolution",
}


def test_straight_segment_qs_qg_is_infeasible(robot1):
    """The naive interpolation of the paper's Robot 1 query crosses infeasible regions (Fig. 10's text)."""
    v = cablenav.verify_path(robot1, [robot1.start, robot1.goal])
    assert not v.feasible and not v.verified
    assert v.violations > 0 and v.samples > v.violations and v.poses == 2
    assert v.first_violation_segment == 0 and 0 < v.first_violation_t < 1
    assert v.first_violation_at == pytest.approx(v.first_violation_t)
    assert v.first_violation_name in cablenav.margin_names()
    # the description (the C++ verifier's, as the CLI prints it) names segment, t, pose and margin
    pose = ", ".join(f"{x:.6g}" for x in v.first_violation_pose)
    assert v.first_violation == (
        f"segment 0 (t = {v.first_violation_t:.6g}) at pose ({pose}): {v.first_violation_name} <= 0"
    )
    # the first violation pose is on the straight segment (phi the short way round) and infeasible there
    d = robot1.goal - robot1.start
    d[3] = cablenav.wrap_angle(d[3])
    np.testing.assert_allclose(v.first_violation_pose, robot1.start + v.first_violation_t * d, atol=1e-9)
    assert not cablenav.evaluate(robot1, v.first_violation_pose).feasible[0]
    assert v.min_margin < 0
    assert v.length == pytest.approx(_core.path_length(robot1, np.array([robot1.start, robot1.goal])))


def test_min_margin_location(robot1):
    """min_margin_at locates the smallest margin as segment + t; the reported pose is there."""
    r = cablenav.plan(robot1, "atlas-gbf", seed=1)
    v = r.verification
    k, t = v.min_margin_segment, v.min_margin_t
    assert v.min_margin_at == pytest.approx(k + t) and 0 <= t <= 1 and 0 <= k < len(r.path) - 1
    q0, q1 = r.path[k], r.path[k + 1]
    d = q1 - q0
    d[[3, 5]] = (d[[3, 5]] + np.pi) % (2 * np.pi) - np.pi
    np.testing.assert_allclose(v.min_margin_pose, q0 + t * d, atol=1e-9)
    e = cablenav.evaluate(robot1, v.min_margin_pose)
    assert e.margins[0, v.min_margin_index] == pytest.approx(v.min_margin, rel=1e-9)
    assert v.min_margin_name == cablenav.margin_names()[v.min_margin_index]


def test_resolution_and_single_pose(robot1):
    coarse = cablenav.verify_path(robot1, [robot1.start, robot1.goal], resolution=0.05)
    fine = cablenav.verify_path(robot1, [robot1.start, robot1.goal])
    assert fine.samples > coarse.samples and coarse.resolution == 0.05
    one = cablenav.verify_path(robot1, robot1.start)
    assert one.feasible and one.poses == 1 and one.length == 0
    with pytest.raises(cablenav.InputError, match="resolution"):
        cablenav.verify_path(robot1, [robot1.start], resolution=0)
    with pytest.raises(cablenav.InputError, match="shape"):
        cablenav.verify_path(robot1, [[1, 2, 3]])
    with pytest.raises(cablenav.InputError, match="finite"):
        cablenav.verify_path(robot1, [robot1.start, [0, 0, np.nan, 0, 0, 0]])


def test_as_dict_is_plain(robot1):
    d = cablenav.verify_path(robot1, [robot1.start, robot1.goal]).as_dict()
    assert isinstance(d["first_violation_pose"], list) and isinstance(d["min_margin_pose"], list)


# --------------------------------------------------------------------------------------------------- CLI


def test_cli_verify_the_planned_path(robot1_planned, cablenav_cli):
    r = cablenav_cli("verify", ROBOT1, robot1_planned.path)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    j = parse_json_line(r.stdout)
    assert set(j) >= VERIFY_FIELDS
    assert j["verified"] is True and j["feasible"] is True and j["violations"] == 0
    assert j["first_violation"] is None and j["first_violation_pose"] is None
    assert j["min_margin"] == pytest.approx(robot1_planned.json["min_margin"], rel=1e-12)
    assert j["poses"] == robot1_planned.json["path_poses"] and j["motion_residual"] < 1e-9
    assert j["resolution"] == cablenav.MOTION_RESOLUTION


def test_cli_verify_a_straight_path(robot1, tmp_path, cablenav_cli):
    path = write_path(tmp_path / "straight.csv", [robot1.start, robot1.goal])
    r = cablenav_cli("verify", ROBOT1, path, "--resolution", "0.01")
    assert r.returncode == 1, r.stderr
    j = parse_json_line(r.stdout)
    assert j["verified"] is False and j["violations"] > 0 and j["resolution"] == 0.01
    assert j["first_violation"].startswith("segment 0 (t = ") and len(j["first_violation_pose"]) == 6
    assert j["min_margin"] < 0


def test_cli_verify_accepts_extra_columns(robot1, tmp_path, cablenav_cli):
    path = tmp_path / "extra.csv"
    path.write_text(
        "t,x,y,z,phi,theta,sigma\n"
        + "\n".join(
            f"{k}," + ",".join(map(repr, q)) for k, q in enumerate([robot1.start.tolist(), robot1.start.tolist()])
        )
        + "\n"
    )
    r = cablenav_cli("verify", ROBOT1, path)
    assert r.returncode == 0, r.stderr
    assert parse_json_line(r.stdout)["poses"] == 2


@pytest.mark.parametrize(
    "text, expected",
    [
        ("a,b\n1,2\n", "line 1: expected the header x,y,z,phi,theta,sigma"),
        (HEADER + "\n1,2,3\n", "line 2: expected 6 comma-separated values"),
        (HEADER + "\n1,2,3,x,5,6\n", "line 2: column phi: expected a finite number"),
        (HEADER + "\n", "expected at least one pose after the header"),
        ("", "empty file"),
    ],
)
def test_cli_verify_bad_path_files(text, expected, tmp_path, cablenav_cli):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    assert_one_line_error(cablenav_cli("verify", ROBOT1, path), str(path), expected)


def test_cli_verify_usage_errors(tmp_path, cablenav_cli):
    assert_one_line_error(cablenav_cli("verify", ROBOT1), "PATH.csv")
    assert_one_line_error(cablenav_cli("verify", ROBOT1, tmp_path / "none.csv"), "cannot open")
    assert_one_line_error(cablenav_cli("verify", ROBOT1, tmp_path / "none.csv", "--resolution", "0"), "--resolution")
