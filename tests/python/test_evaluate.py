"""cablenav.evaluate against the independent numpy formulation (reference.py, the tests' oracle), and its input checks."""

from __future__ import annotations

import numpy as np
import pytest

import cablenav
import reference
from conftest import PROBLEMS

FIELDS_N6 = ("lengths", "f0", "fmin", "fmax")


def random_poses(rng, n, centre=(0.0, 0.0, 350.0), half=(250.0, 250.0, 250.0)):
    """Positions in a box around the workspace, angles uniform (theta over [0, pi])."""
    p = rng.uniform(np.subtract(centre, half), np.add(centre, half), size=(n, 3))
    ang = np.column_stack([rng.uniform(-np.pi, np.pi, n), rng.uniform(0, np.pi, n), rng.uniform(-np.pi, np.pi, n)])
    return np.column_stack([p, ang])


def well_conditioned(ref, model, limit=1e6):
    """Poses whose J (moment rows scaled by the characteristic length) is far from singular."""
    Js = ref.J.copy()
    Js[:, 3:, :] /= model.characteristic_length
    return np.linalg.cond(Js) < limit


def compare(e, r, ok, rtol=1e-8):
    for name in FIELDS_N6 + ("margins", "min_margin", "det_j"):
        a, b = getattr(e, name)[ok], getattr(r, name)[ok]
        a, b = a.reshape(len(a), -1), b.reshape(len(b), -1)
        for k in range(b.shape[1]):  # absolute tolerance per column: lengths and tensions differ in scale
            scale = np.max(np.abs(b[:, k]))
            np.testing.assert_allclose(a[:, k], b[:, k], rtol=rtol, atol=rtol * scale, err_msg=f"{name}[:, {k}]")
    # feasibility agrees wherever the decision is not within rounding of the border
    clear = ok & (np.abs(r.min_margin) > 1e-9)
    np.testing.assert_array_equal(e.feasible[clear], r.feasible[clear])


@pytest.mark.parametrize("name", ["robot1_qs_qg", "robot2_q2_q3"])
def test_matches_numpy_reference_on_paper_robots(name, rng):
    p = cablenav.load_problem(PROBLEMS / f"{name}.cfg")
    q = random_poses(rng, 4000)
    # and poses near start and goal, where the feasible ones are
    near = np.concatenate(
        [
            p.start + rng.normal(0, [20, 20, 20, 0.2, 0.2, 0.2], (500, 6)),
            p.goal + rng.normal(0, [20, 20, 20, 0.2, 0.2, 0.2], (500, 6)),
        ]
    )
    near[:, 4] = np.clip(near[:, 4], 0, np.pi)
    q = np.concatenate([q, near])
    e, r = cablenav.evaluate(p, q), reference.evaluate(p, q)
    ok = well_conditioned(r, p.model)
    assert ok.mean() > 0.95
    assert 50 < r.feasible[ok].sum() < ok.sum()  # both feasible and infeasible poses are compared
    compare(e, r, ok)
    np.testing.assert_allclose((e.fmax - e.f0)[ok], r.v[ok], rtol=1e-7, atol=1e-9 * np.abs(r.v[ok]).max())


def test_matches_numpy_reference_general_hexapod_with_contact(rng):
    """A non-octahedral hexapod, ZYZ angles, a full SPD load shape at an offset point, and a contact
    ellipsoid (Minkowski bound, Eqs. 22-23): nothing of the paper's special structure."""
    ang_a = np.deg2rad([0, 20, 120, 140, 240, 260]) + rng.normal(0, 0.02, 6)
    ang_b = np.deg2rad([-40, 60, 80, 180, 200, 300]) + rng.normal(0, 0.02, 6)
    base = np.column_stack([300 * np.cos(ang_a), 300 * np.sin(ang_a), rng.normal(0, 10, 6)])
    plat = np.column_stack([90 * np.cos(ang_b), 90 * np.sin(ang_b), rng.normal(0, 5, 6)])
    A = rng.normal(size=(6, 6))
    scale = np.diag([10.0, 10.0, 10.0, 0.1, 0.1, 0.1])  # forces (N) against moments (N·mm)
    shape = scale @ (A @ A.T + 6 * np.eye(6)) @ scale
    C = rng.normal(size=(6, 6))
    contact_shape = C @ C.T + 6 * np.eye(6)
    model = cablenav.HexapodModel(
        base_anchors=base,
        platform_anchors=plat,
        length_limits=np.column_stack([rng.uniform(50, 100, 6), rng.uniform(600, 700, 6)]),
        tension_limits=np.column_stack([rng.uniform(0.5, 1, 6), rng.uniform(40, 60, 6)]),
        load_wrench=np.array([0.5, -0.3, 9.81, 10.0, -5.0, 2.0]),
        load_shape=shape,
        load_point=np.array([10.0, -5.0, 30.0]),
        orientation="zyz",
        contact_wrench=np.array([0.2, 0.1, 0.3, 1.0, 2.0, -1.0]),
        contact_shape=contact_shape,
    )
    q = random_poses(rng, 3000, centre=(0, 0, 300), half=(150, 150, 150))
    e, r = cablenav.evaluate(model, q), reference.evaluate(model, q)
    ok = well_conditioned(r, model)
    assert ok.mean() > 0.9
    compare(e, r, ok, rtol=1e-7)


def test_reference_rotation_matches_core(rng):
    for orientation in ("tilt-torsion", "zyz"):
        for phi, theta, sigma in rng.uniform(-3, 3, (20, 3)):
            np.testing.assert_allclose(
                reference.rotation(phi, theta, sigma, orientation),
                cablenav.rotation(phi, theta, sigma, orientation),
                atol=1e-14,
            )


def test_result_shapes_and_types(robot1, rng):
    q = random_poses(rng, 7)
    e = cablenav.evaluate(robot1, q)
    assert len(e) == 7
    for name in FIELDS_N6:
        assert getattr(e, name).shape == (7, 6) and getattr(e, name).dtype == np.float64
    assert e.margins.shape == (7, 24)
    assert e.min_margin.shape == (7,) and e.det_j.shape == (7,)
    assert e.feasible.shape == (7,) and e.feasible.dtype == np.bool_
    np.testing.assert_array_equal(e.min_margin, e.margins.min(axis=1))
    assert repr(e).startswith("Evaluation(n=7")


def test_margin_names():
    names = cablenav.margin_names()
    assert len(names) == 24 and len(set(names)) == 24
    assert names[0] == "l1 - l_lo" and names[6] == "l_hi - l1"
    assert names[12] == "fmin1 - f_lo" and names[23] == "f_hi - fmax6"


def test_margins_columns_follow_their_names(robot1, rng):
    q = random_poses(rng, 50)
    e = cablenav.evaluate(robot1, q)
    lo, hi = robot1.length_limits[0]
    flo, fhi = robot1.tension_limits[0]
    finite = np.isfinite(e.fmin).all(axis=1)
    np.testing.assert_allclose(e.margins[:, 0:6], e.lengths - lo)
    np.testing.assert_allclose(e.margins[:, 6:12], hi - e.lengths)
    np.testing.assert_allclose(e.margins[finite, 12:18], e.fmin[finite] - flo)
    np.testing.assert_allclose(e.margins[finite, 18:24], fhi - e.fmax[finite])


def test_single_pose_and_lists(robot1):
    e = cablenav.evaluate(robot1, robot1.start)
    assert len(e) == 1 and e.lengths.shape == (1, 6)
    e2 = cablenav.evaluate(robot1, [list(robot1.start)])
    np.testing.assert_array_equal(e.margins, e2.margins)
    ints = cablenav.evaluate(robot1, [[0, 0, 350, 0, 1, 0]])  # integers are converted
    assert ints.lengths.shape == (1, 6)
    f_order = np.asfortranarray(np.tile(robot1.start, (5, 1)))  # any memory layout
    np.testing.assert_array_equal(cablenav.evaluate(robot1, f_order).margins, np.tile(e.margins, (5, 1)))
    assert len(cablenav.evaluate(robot1, np.empty((0, 6)))) == 0


@pytest.mark.parametrize("shape", [(5,), (7,), (3, 5), (3, 7), (2, 3, 6), ()])
def test_bad_shapes_raise_value_error_naming_the_shape(robot1, shape):
    with pytest.raises(cablenav.InputError, match=r"expected an array of shape \(N, 6\) or \(6,\)"):
        cablenav.evaluate(robot1, np.zeros(shape))
    with pytest.raises(ValueError):
        cablenav.evaluate(robot1, np.zeros(shape))


def test_non_numbers_and_non_finite(robot1):
    with pytest.raises(cablenav.InputError, match="expected an array of numbers"):
        cablenav.evaluate(robot1, [["a"] * 6])
    with pytest.raises(cablenav.InputError, match="expected finite numbers"):
        cablenav.evaluate(robot1, [[0, 0, np.nan, 0, 1, 0]])
    with pytest.raises(TypeError, match="expected a cablenav.Problem"):
        cablenav.evaluate("robot1.cfg", np.zeros(6))


def test_arrays_are_read_only_views_that_outlive_the_name(robot1):
    e = cablenav.evaluate(robot1, np.tile(robot1.start, (3, 1)))
    lengths, feasible = e.lengths, e.feasible
    with pytest.raises(ValueError):
        lengths[0, 0] = 1.0
    expected = lengths.copy()
    del e
    np.testing.assert_array_equal(lengths, expected)  # the array keeps the C++ result alive
    assert feasible.all()


def test_singular_pose_gives_infinite_tension_margins_not_nan(robot1):
    # all six cables in one plane through the base anchors (platform in the base plane, theta = 0)
    e = cablenav.evaluate(robot1, [0, 0, 0, 0, 0, 0])
    assert not e.feasible[0]
    assert not np.isnan(e.margins).any()
    assert np.isneginf(e.margins[0, 12:]).all() or abs(e.det_j[0]) < 1e-6


def test_the_numpy_oracle_is_not_part_of_the_package():
    import importlib.util

    assert importlib.util.find_spec("cablenav.reference") is None
    assert reference.__file__.endswith("tests/python/reference.py")
