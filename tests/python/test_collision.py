"""Obstacles and cable interference (issue 12): the shipped cases planned around and proved impossible, the
planned path re-checked densely by an independent numpy geometry check, bad geometry keys through the CLI, and
the 3-D view."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import cablenav
from cablenav import _core
from conftest import PROBLEMS, ROBOT1, assert_one_line_error

BLOCKED = PROBLEMS / "robot1_box_blocked.cfg"
IMPOSSIBLE = PROBLEMS / "robot1_box_impossible.cfg"
INTERFERENCE = PROBLEMS / "robot1_cable_interference.cfg"
ROBOT2_BLOCKED = PROBLEMS / "robot2_box_blocked.cfg"


# --------------------------------------------------------------------------- an independent geometric check


def _box_distance(points: np.ndarray, placement: np.ndarray, size: np.ndarray) -> np.ndarray:
    """Exact distance of points (..., 3) to a solid box (0 inside)."""
    local = (points - placement[:3, 3]) @ placement[:3, :3]
    excess = np.maximum(np.abs(local) - 0.5 * size, 0.0)
    return np.linalg.norm(excess, axis=-1)


def independent_cable_box_clearance(problem, poses: np.ndarray) -> float:
    """Smallest distance between any cable axis and any box obstacle over the poses, minus the cable radius, in
    numpy without FCL: the distance of the point a + s (e - a) to a convex box is convex in s, so a golden-section
    search over s in [0, 1] (80 steps: the bracket shrinks below 1e-16) finds each segment's minimum."""
    g = _core.collision_geometry(problem)
    a = np.asarray(problem.base_anchors, dtype=float)
    b = np.asarray(problem.platform_anchors, dtype=float)
    ends = []
    for q in poses:
        R = np.asarray(_core.rotation(float(q[3]), float(q[4]), float(q[5]), problem.orientation))
        ends.append(q[:3] + b @ R.T)
    E = np.asarray(ends)  # (K, 6, 3)
    best = np.inf
    gr = (np.sqrt(5) - 1) / 2
    for o in g["obstacles"]:
        assert o["kind"] == "box"
        T, size = np.asarray(o["placement"]), np.asarray(o["size"])
        f = lambda s: _box_distance(a + s[..., None] * (E - a), T, size)  # noqa: E731
        lo, hi = np.zeros(E.shape[:2]), np.ones(E.shape[:2])
        for _ in range(80):
            m1, m2 = hi - gr * (hi - lo), lo + gr * (hi - lo)
            left = f(m1) < f(m2)
            hi = np.where(left, m2, hi)
            lo = np.where(left, lo, m1)
        d = np.minimum(np.minimum(f(lo), f(hi)), np.minimum(f(np.zeros_like(lo)), f(np.ones_like(lo))))
        best = min(best, float(d.min()) - g["cable_radius"])
    return best


def dense(path: np.ndarray, step: float = 0.002) -> np.ndarray:
    """Poses along the straight pose segments of a path (angles the short way), at most `step` rad apart."""
    out = [path[0]]
    for q0, q1 in zip(path[:-1], path[1:]):
        d = q1 - q0
        d[3] = (d[3] + np.pi) % (2 * np.pi) - np.pi
        d[5] = (d[5] + np.pi) % (2 * np.pi) - np.pi
        n = max(1, int(np.ceil(np.abs(d[3:]).max() / step)))
        for k in range(1, n + 1):
            out.append(q0 + d * (k / n))
    return np.asarray(out)


# ------------------------------------------------------------------------------------------- the cases


@pytest.fixture(scope="module")
def free_robot1():
    return cablenav.plan(cablenav.load_problem(ROBOT1), "atlas-astar", time_limit=60, seed=1)


@pytest.fixture(scope="module")
def blocked_plan():
    pb = cablenav.load_problem(BLOCKED)
    return pb, cablenav.plan(pb, "atlas-astar", time_limit=60, seed=1)


def test_obstacle_blocks_the_obstacle_free_path(blocked_plan, free_robot1):
    """The shipped obstacle really is in the way: the obstacle-free problem's path collides with it."""
    pb, _ = blocked_plan
    free = free_robot1
    assert free.solved
    hits = [_core.collision_check_pose(pb, q)["collides"] for q in free.path]
    assert any(hits)
    v = cablenav.verify_path(pb, free.path)
    assert not v.feasible and not v.collision_free
    assert "obstacle post" in v.first_collision
    # its wrench margins are proven, but a colliding path is never "certified"
    assert cablenav.verify_path(cablenav.load_problem(ROBOT1), free.path, certify=True).certified
    assert cablenav.verify_path(pb, free.path, certify=True).certified is False


def test_blocked_query_is_solved_around_the_obstacle(blocked_plan):
    pb, r = blocked_plan
    assert r.solved, r.message
    assert r.verified
    # every pose and motion re-checked: FCL at dense poses, and an independent numpy distance check
    step = 0.0001
    q = dense(np.asarray(r.path), step=step)
    assert not any(_core.collision_check_pose(pb, p)["collides"] for p in q[::5])
    # between two dense poses a cable point moves at most 3 step |b| (|dangles| <= step each: |omega| <= 3 step)
    move = 3 * step * float(np.linalg.norm(np.asarray(pb.platform_anchors), axis=1).max())
    assert independent_cable_box_clearance(pb, q) > 0.5 * move
    # and each output segment by conservative advancement
    for q0, q1 in zip(r.path[:-1], r.path[1:]):
        assert _core.collision_check_motion(pb, q0, q1)["valid"]


def test_impossible_query_is_infeasible_with_obstacles_stated():
    # the same query without the obstacle has a path (robot1_qs_qg); with it the start's component is exhausted
    pb = cablenav.load_problem(IMPOSSIBLE)
    r = cablenav.plan(pb, "atlas-astar", time_limit=120, seed=1)
    assert not r.solved
    assert r.status == "Infeasible", (r.status, r.message)
    assert "obstacles included" in r.message


def test_robot2_blocked_query_is_solved_around_the_obstacle():
    pb = cablenav.load_problem(ROBOT2_BLOCKED)
    r = cablenav.plan(pb, "atlas-astar", time_limit=60, seed=1)
    assert r.solved and r.verified, r.message
    step = 0.0002  # the path passes about 0.1 mm from the box: dense enough that the samples decide it
    q = dense(np.asarray(r.path), step=step)
    # between two dense poses a cable point moves at most |dp| + 3 step |b|
    move = 3 * step * float(np.linalg.norm(np.asarray(pb.platform_anchors), axis=1).max()) + float(
        np.max(np.linalg.norm(np.diff(q[:, :3], axis=0), axis=1))
    )
    assert independent_cable_box_clearance(pb, q) > 0.5 * move


def test_cable_interference_case_avoids_the_crossing(write_problem):
    pb = cablenav.load_problem(INTERFERENCE)
    g = _core.collision_geometry(pb)
    assert g["cable_cable"] and not g["obstacles"]
    # the same query without cable checks: its path makes two cables pass through each other (an instant for
    # segments, between any two samples: conservative advancement finds it)
    unchecked = write_problem("unchecked.cfg", {"collision.cables": "false"}, base=INTERFERENCE)
    free = cablenav.plan(cablenav.load_problem(unchecked), "atlas-astar", time_limit=60, seed=1)
    assert free.solved
    v = cablenav.verify_path(pb, free.path)
    assert not v.feasible and not v.collision_free
    assert set(v.first_collision_bodies) == {"cable 1", "cable 4"}, v.first_collision
    # with the checks the planner goes around the crossing
    r = cablenav.plan(pb, "atlas-astar", time_limit=60, seed=1)
    assert r.solved and r.verified, r.message
    for q0, q1 in zip(r.path[:-1], r.path[1:]):
        assert _core.collision_check_motion(pb, q0, q1)["valid"]
    # independently (numpy): cables 1 and 4 pass through each other exactly when the orientation of the four end
    # points (the sign of det[e1 - a1, a4 - a1, e4 - a1]) flips while the lines' closest points lie inside both
    # segments; along the dense path every flip must happen with a closest point outside a segment
    a = np.asarray(pb.base_anchors)
    b = np.asarray(pb.platform_anchors)

    def config(p):
        R = np.asarray(_core.rotation(float(p[3]), float(p[4]), float(p[5]), pb.orientation))
        e = p[:3] + b @ R.T
        d1, d2, w = e[0] - a[0], e[3] - a[3], a[0] - a[3]
        det = float(np.linalg.det(np.array([d1, a[3] - a[0], e[3] - a[0]])))
        A, B, C, D, E = d1 @ d1, d1 @ d2, d2 @ d2, d1 @ w, d2 @ w
        den = A * C - B * B
        s1, s2 = (B * E - C * D) / den, (A * E - B * D) / den
        return det, (0 <= s1 <= 1) and (0 <= s2 <= 1)

    q = dense(np.asarray(r.path), step=0.0005)
    flips = 0
    prev = config(q[0])
    for p in q[1:]:
        cur = config(p)
        if np.sign(cur[0]) != np.sign(prev[0]):
            flips += 1
            assert not (cur[1] and prev[1]), p
        prev = cur
    # and the unchecked path does pass them through each other
    q = dense(np.asarray(free.path), step=0.0005)
    prev, crossed = config(q[0]), False
    for p in q[1:]:
        cur = config(p)
        crossed = crossed or (np.sign(cur[0]) != np.sign(prev[0]) and cur[1] and prev[1])
        prev = cur
    assert crossed


# ------------------------------------------------------------------------------------------ bad input


@pytest.mark.parametrize(
    "key, value, fragment",
    [
        ("obstacle.w", "cone 1 2 3", "obstacle.w: expected one of box"),
        ("obstacle.w", "box 1 2 3 4 5", "obstacle.w: expected \"box CX CY CZ SX SY SZ [RX RY RZ]\""),
        ("obstacle.w", "box 1 2 3 4 0 5", "obstacle.w: expected positive sizes"),
        ("obstacle.w", "cylinder 0 0 0 5", "obstacle.w: expected \"cylinder CX CY CZ R H [RX RY RZ]\""),
        ("obstacle.w", "sphere 0 0 0 x", "obstacle.w: expected \"sphere CX CY CZ R\""),
        ("obstacle.w", "mesh missing.stl", "obstacle.w: expected a readable mesh file"),
        ("obstacle.w", "mesh unreadable.obj", "obstacle.w: expected a readable mesh file"),
        ("platform.shape", "sphere 0", "platform.shape: expected positive sizes"),
        ("cable.radius", "-2", "cable.radius: expected 1 number >= 0"),
        ("collision.cables", "maybe", "collision.cables: expected true | false"),
    ],
)
def test_bad_geometry_input_through_the_cli(write_problem, cablenav_cli, tmp_path, key, value, fragment):
    (tmp_path / "unreadable.obj").write_text("this is not a mesh\n")
    path = write_problem("bad.cfg", {key: value})
    r = cablenav_cli("show", path, "--output", tmp_path / "x.png")
    assert_one_line_error(r, f"{path}: {fragment}")
    r = cablenav_cli("plan", path, "--planner", "atlas-astar")
    assert_one_line_error(r, f"{path}: {fragment}")


def test_start_in_collision_is_an_input_error(write_problem, cablenav_cli):
    # a box around cable 1's middle at the start
    pb = cablenav.load_problem(ROBOT1)
    a = np.asarray(pb.base_anchors)[0]
    R = np.asarray(_core.rotation(*pb.start[3:], pb.orientation))
    e = pb.start[:3] + R @ np.asarray(pb.platform_anchors)[0]
    c = 0.5 * (a + e)
    path = write_problem("hit.cfg", {"obstacle.hit": f"box {c[0]} {c[1]} {c[2]} 10 10 10"})
    r = cablenav_cli("plan", path, "--planner", "atlas-astar")
    assert_one_line_error(r, "start: expected a collision-free pose", "cable 1 and obstacle hit")


# --------------------------------------------------------------------------------------------- the view


def test_show_picture_and_animation(tmp_path, cablenav_cli):
    from PIL import Image

    pb = cablenav.load_problem(BLOCKED)
    path = tmp_path / "p.csv"
    q = np.linspace(pb.start, pb.goal, 5)
    _core.write_path_csv(str(path), q)
    png, gif = tmp_path / "robot.png", tmp_path / "robot.gif"
    r = cablenav_cli("show", BLOCKED, path, "--output", png, "--animate", gif, "--frames", "4", timeout=180)
    assert r.returncode == 0, r.stderr
    with Image.open(png) as im:
        assert im.size[0] > 300
    with Image.open(gif) as im:
        assert im.n_frames == 4
    r = cablenav_cli("show", BLOCKED, "--pose", ",".join(map(str, pb.goal)), "--output", tmp_path / "g.png")
    assert r.returncode == 0, r.stderr
    assert_one_line_error(cablenav_cli("show", BLOCKED, "--pose", "1,2,3", "--output", png), "--pose")
    assert_one_line_error(cablenav_cli("show", BLOCKED, "--output", tmp_path / "x.gif"), "--output")
    fig = cablenav.show(BLOCKED, pose=pb.start)
    assert fig is not None
