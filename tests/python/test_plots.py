"""cablenav.plots: the slice grid and its classes, and drawing without warnings."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

import cablenav
from cablenav import plots


def test_slice_grid_classes_agree_with_evaluate(robot1):
    g = plots.compute_slice(robot1, ("phi", "theta"), resolution=31)
    assert g.classes.shape == (31, 31) and g.indices == (3, 4)
    assert g.xs[0] == -math.pi and g.xs[-1] == math.pi and g.ys[0] == 0 and g.ys[-1] == math.pi
    # cell [r, c] is the pose (phi = xs[c], theta = ys[r]) with the rest from the start
    r, c = 20, 7
    q = robot1.start.copy()
    q[3], q[4] = g.xs[c], g.ys[r]
    e = cablenav.evaluate(robot1, q)
    assert g.det_j[r, c] == e.det_j[0] and g.min_margin[r, c] == e.min_margin[0]
    poses = np.tile(robot1.start, (31 * 31, 1))
    poses[:, 3] = np.tile(g.xs, 31)
    poses[:, 4] = np.repeat(g.ys, 31)
    e = cablenav.evaluate(robot1, poses)
    cls = g.classes.ravel()
    np.testing.assert_array_equal(cls == plots.FEASIBLE, e.feasible)
    length_out = (e.margins[:, :12] <= 0).any(axis=1)
    np.testing.assert_array_equal(cls == plots.LENGTH_OUT, length_out)
    np.testing.assert_array_equal(cls == plots.TENSION_OUT, ~e.feasible & ~length_out)
    assert sum(g.fractions()) == pytest.approx(1.0)
    assert 0.2 < g.fractions()[0] < 0.7


def test_length_takes_priority_and_singular_is_tension(robot1):
    g = plots.compute_slice(robot1, ("x", "z"), resolution=41)
    fr = g.fractions()
    assert fr[plots.LENGTH_OUT] > 0.2  # the default range reaches far out of the length limits
    # both out: length wins; lengths fine and a singular J (tension margins -inf): tension
    m = np.ones((4, 24))
    m[0, 3], m[0, 15] = -1.0, -1.0
    m[1, 12:] = -np.inf
    m[2, 20] = -0.5
    fake = SimpleNamespace(margins=m, feasible=np.array([False, False, False, True]))
    np.testing.assert_array_equal(
        plots.classify(fake), [plots.LENGTH_OUT, plots.TENSION_OUT, plots.TENSION_OUT, plots.FEASIBLE]
    )


def test_default_ranges(robot1):
    assert plots.default_range(robot1, "phi") == (-math.pi, math.pi)
    assert plots.default_range(robot1, "sigma") == (-math.pi, math.pi)
    assert plots.default_range(robot1, "theta") == (0.0, math.pi)
    assert plots.default_range(robot1, "z") == (350 - 550, 350 + 550)


def test_progress_callback_chunks(robot1):
    calls = []
    plots.compute_slice(robot1, ("phi", "theta"), resolution=500, progress=lambda d, t: calls.append((d, t)))
    assert len(calls) >= 2 and calls[-1] == (250_000, 250_000)
    assert all(a[0] < b[0] for a, b in zip(calls, calls[1:]))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(vary=("phi",)), "two pose coordinate names"),
        (dict(vary=("phi", "chi")), "got 'chi'"),
        (dict(vary=("z", "z")), "twice"),
        (dict(vary=("phi", "theta"), resolution=1), "resolution"),
        (dict(vary=("phi", "theta"), ranges=[(1, 0), (0, 1)]), "lo < hi"),
        (dict(vary=("phi", "theta"), ranges=[(0, math.inf), (0, 1)]), "finite"),
    ],
)
def test_compute_slice_input_errors(robot1, kwargs, match):
    with pytest.raises(cablenav.InputError, match=match):
        plots.compute_slice(robot1, **kwargs)


def test_plot_without_singular_curve_or_markers_does_not_warn(robot1, tmp_path):
    # a tiny window away from start and goal: no det J = 0 inside, no markers; warnings are errors here
    g = plots.compute_slice(robot1, ("phi", "theta"), resolution=12, ranges=[(0.0, 0.1), (0.1, 0.2)])
    path = tmp_path / "tiny.png"
    plots.save_slice(g, robot1, path)
    assert path.read_bytes()[:4] == b"\x89PNG"


def test_plot_sphere_problem_marks_goal_off_slice(tmp_path, problems_dir):
    p = cablenav.load_problem(problems_dir / "robot2_q2_q3.cfg")
    g = plots.compute_slice(p, ("x", "y"), resolution=15)
    fig = plots.plot_slice(g, p)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any(lbl.startswith("goal") and "off the slice" in lbl for lbl in labels)
    assert any(lbl.startswith("start") and "off the slice" not in lbl for lbl in labels)
    assert fig.axes[0].get_xlabel() == "x (mm)"
