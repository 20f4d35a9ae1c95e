"""The facts of the paper's experiments (shared/design/paper-cases.md) through the Python API."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import cablenav
from conftest import PROBLEMS, ROBOT1


def test_robot1_start_and_goal_feasible_but_not_the_straight_segment(robot1):
    assert cablenav.evaluate(robot1, [robot1.start, robot1.goal]).feasible.all()
    # 200 poses linearly interpolated in (phi, theta), the slice's other coordinates fixed
    t = np.linspace(0.0, 1.0, 200)[:, None]
    segment = robot1.start + t * (robot1.goal - robot1.start)
    np.testing.assert_array_equal(segment[:, [0, 1, 2, 5]], np.tile(robot1.start[[0, 1, 2, 5]], (200, 1)))
    e = cablenav.evaluate(robot1, segment)
    assert e.feasible[0] and e.feasible[-1]
    assert not e.feasible.all()


def test_robot1_other_queries_start_and_goal_feasible():
    for name in ("robot1_qs1_qg", "robot1_qs2_qg"):
        p = cablenav.load_problem(PROBLEMS / f"{name}.cfg")
        assert p.start[4] == 0.0  # on the theta = 0 line
        assert cablenav.evaluate(p, [p.start, p.goal]).feasible.all(), name


def sphere_pose(a1, a2, rc=(0.0, 0.0, 306.0), rs=130.0):
    """Eq. 17, written out here: p = rc + rs (cos a2 cos a1, cos a2 sin a1, -sin a2), phi = a1 - pi,
    theta = pi/2 - a2, sigma = 0."""
    a1, a2 = np.asarray(a1, dtype=float), np.asarray(a2, dtype=float)
    p = np.asarray(rc) + rs * np.stack([np.cos(a2) * np.cos(a1), np.cos(a2) * np.sin(a1), -np.sin(a2)], -1)
    return np.column_stack([p.reshape(-1, 3), (a1 - math.pi).ravel(), (math.pi / 2 - a2).ravel(), np.zeros(a1.size)])


def test_robot2_q1_q2_q3_feasible():
    p12 = cablenav.load_problem(PROBLEMS / "robot2_q1_q2.cfg")
    p23 = cablenav.load_problem(PROBLEMS / "robot2_q2_q3.cfg")
    q1, q2, q3 = p12.start, p12.goal, p23.goal
    np.testing.assert_allclose(p23.start, q2, atol=1e-12)
    # the files' poses are Eq. 17 of lambda = (0.55, pi/2), (0.55, 0.75), (2.63, 0.75) (phi wrapped)
    expected = sphere_pose([0.55, 0.55, 2.63], [math.pi / 2, 0.75, 0.75])
    for q, x in zip((q1, q2, q3), expected):
        np.testing.assert_allclose(q[:3], x[:3], atol=1e-9)
        R = cablenav.rotation(*q[3:]), cablenav.rotation(*x[3:])
        np.testing.assert_allclose(R[0], R[1], atol=1e-12)  # same orientation (theta = 0 at q1: phi free)
    assert cablenav.evaluate(p12, [q1, q2, q3]).feasible.all()


def test_robot2_lambda_interpolation_q2_q3_leaves_c_at_once():
    p = cablenav.load_problem(PROBLEMS / "robot2_q2_q3.cfg")
    t = np.linspace(0.0, 1.0, 101)
    lam = np.array([0.55, 0.75]) + t[:, None] * (np.array([2.63, 0.75]) - np.array([0.55, 0.75]))
    poses = sphere_pose(lam[:, 0], lam[:, 1])
    np.testing.assert_allclose(poses[0, :3], p.start[:3], atol=1e-9)
    e = cablenav.evaluate(p, poses)
    assert e.feasible[0] and e.feasible[-1]
    first_out = int(np.flatnonzero(~e.feasible)[0])
    assert 1 <= first_out <= 10, first_out  # within the first ~10 % of the interpolation
    assert (~e.feasible[first_out : first_out + 5]).all()  # and it stays out for a while


def scale_lengths_to_metres(text: str) -> str:
    """Robot 1 in metres: every length / 1000 (anchors, length limits, load.point, positions); angles,
    forces, the shape and the moments (zero) unchanged, as a user who only changed the unit would."""
    out = []
    for line in text.splitlines():
        m = re.match(r"\s*([A-Za-z0-9_.]+)\s*=\s*([^;#]*)", line)
        if not m:
            out.append(line)
            continue
        key, value = m.group(1), m.group(2).split()
        nums = None
        if key.startswith(("robot.a", "robot.b", "limits.length", "load.point")):
            nums = [float(v) / 1000 for v in value]
        elif key in ("start", "goal"):
            nums = [float(v) / 1000 for v in value[:3]] + [float(v) for v in value[3:]]
        elif key == "units":
            out.append("units = m")
            continue
        out.append(line if nums is None else f"{key} = " + " ".join(repr(v) for v in nums))
    return "\n".join(out) + "\n"


def test_robot1_in_metres_start_is_not_feasible(tmp_path, robot1):
    path = tmp_path / "robot1_m.cfg"
    path.write_text(scale_lengths_to_metres(ROBOT1.read_text()))
    pm = cablenav.load_problem(path)
    assert pm.units == "m"
    np.testing.assert_allclose(pm.base_anchors, robot1.base_anchors / 1000)
    np.testing.assert_allclose(pm.length_limits, robot1.length_limits / 1000)
    np.testing.assert_allclose(pm.start[:3], robot1.start[:3] / 1000)
    e_mm, e_m = cablenav.evaluate(robot1, robot1.start), cablenav.evaluate(pm, pm.start)
    np.testing.assert_allclose(e_m.lengths, e_mm.lengths / 1000)  # same geometry
    assert e_mm.feasible[0]
    assert not e_m.feasible[0]  # E = 1e4 I on (N, N·m): the paper's numbers need mm


@pytest.mark.parametrize("name", ["robot2_q2_q3_sigma_free", "robot2_q2_q3_free", "robot1_nopath"])
def test_other_shipped_problems_endpoints_feasible(name):
    p = cablenav.load_problem(PROBLEMS / f"{name}.cfg")
    e = cablenav.evaluate(p, [p.start, p.goal])
    assert e.feasible.all(), name
