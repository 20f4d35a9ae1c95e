"""cablenav.load_problem: the Problem's properties, and every bad input as a ProblemFileError."""

from __future__ import annotations

import math

import numpy as np
import pytest

import cablenav
from conftest import PROBLEMS, ROBOT1


def test_robot1_properties(robot1):
    p = robot1
    assert p.name == "robot1_qs_qg"
    assert p.file == str(ROBOT1)
    assert p.units == "mm"
    assert p.orientation == "tilt-torsion"
    assert p.motion == "slice"
    assert p.fixed == ["x", "y", "z", "sigma"]
    assert p.motion_dimension == 2
    assert p.cost == "so3"
    sigma = 17 * math.pi / 90
    np.testing.assert_allclose(p.start, [0, 0, 350, -2.3, 1.6, sigma], atol=1e-11)
    np.testing.assert_allclose(p.goal, [0, 0, 350, 1.7, 1.7, sigma], atol=1e-11)
    assert p.start.shape == (6,) and p.start.dtype == np.float64
    assert p.base_anchors.shape == (6, 3) and p.platform_anchors.shape == (6, 3)
    np.testing.assert_array_equal(p.base_anchors[3], [0, 230.94, 0])
    np.testing.assert_array_equal(p.platform_anchors[2], [100, 57.74, 0])
    np.testing.assert_array_equal(p.length_limits, np.tile([100.0, 550.0], (6, 1)))
    np.testing.assert_array_equal(p.tension_limits, np.tile([0.05, 0.5], (6, 1)))
    np.testing.assert_array_equal(p.load_wrench, [0, 0, 1, 0, 0, 0])
    np.testing.assert_array_equal(p.load_point, [30, 14, -21])
    np.testing.assert_array_equal(p.load_shape, 1e4 * np.eye(6))
    assert p.contact_wrench is None and p.contact_shape is None
    assert p.sphere is None and p.sphere_center is None and p.sphere_radius is None and p.sphere_torsion_free is None
    assert p.sections == {}
    assert p.keys["slice.fixed"] == "x y z sigma"
    assert p.model.characteristic_length == pytest.approx(230.94)


def test_robot2_sphere_properties():
    p = cablenav.load_problem(PROBLEMS / "robot2_q2_q3.cfg")
    assert p.motion == "sphere" and p.cost == "great-circle" and p.fixed == []
    assert p.motion_dimension == 2
    np.testing.assert_array_equal(p.sphere_center, [0, 0, 306])
    assert p.sphere_radius == 130 and p.sphere_torsion_free is False
    assert p.sphere.radius == 130
    np.testing.assert_allclose(p.start, p.sphere.pose(0.55, 0.75), atol=1e-12)
    np.testing.assert_allclose(p.sphere.lambda_of(p.goal), [2.63, 0.75], atol=1e-12)
    assert p.sphere.residual(p.goal) < 1e-9
    free = cablenav.load_problem(PROBLEMS / "robot2_q2_q3_sigma_free.cfg")
    assert free.sphere_torsion_free is True and free.motion_dimension == 3


def test_every_shipped_problem_loads(problems_dir):
    files = sorted(problems_dir.glob("*.cfg"))
    assert len(files) >= 6
    for f in files:
        p = cablenav.load_problem(str(f))
        assert p.file == str(f)
        assert p.motion in ("free", "slice", "sphere")
        assert 1 <= p.motion_dimension <= 6


def test_properties_are_copies(robot1):
    s = robot1.start
    s[0] = 1e9
    assert robot1.start[0] == 0


def test_sections_of_other_ini_sections(write_problem):
    path = write_problem("with_sections.cfg")
    path.write_text(path.read_text() + "[planner]\nname = atlas-gbf\n[benchmark]\nruns = 3\n")
    p = cablenav.load_problem(path)
    assert p.sections == {"planner.name": "atlas-gbf", "benchmark.runs": "3"}


def test_repr(robot1):
    r = repr(robot1)
    assert r.startswith("Problem(name='robot1_qs_qg'")
    for part in ("units='mm'", "motion='slice'", "fixed=['x', 'y', 'z', 'sigma']", "dimension=2", "start=[0, 0, 350"):
        assert part in r, r
    sphere = cablenav.load_problem(PROBLEMS / "robot2_q2_q3.cfg").sphere
    assert "SphereTask(center=[0, 0, 306], radius=130" in repr(sphere)
    assert repr(robot1.model).startswith("HexapodModel(orientation='tilt-torsion'")


def test_parse_problem_from_text():
    p = cablenav.parse_problem(ROBOT1.read_text(), "inline.cfg")
    assert p.file == "inline.cfg" and p.name == "robot1_qs_qg"
    assert "robot.a1" in cablenav.problem_keys()


def test_exception_hierarchy():
    assert issubclass(cablenav.InputError, ValueError)
    assert issubclass(cablenav.ProblemFileError, cablenav.InputError)
    assert cablenav.InputError.__module__ == "cablenav"


# every bad problem file: (edits, key named in the message, a fragment of what was expected)
BAD_PROBLEMS = {
    "missing_key": (dict(drop=["robot.a3"]), "robot.a3", "missing key"),
    "wrong_count": (dict(set_keys={"robot.a3": "200 -115.47"}), "robot.a3", "expected 3 numbers"),
    "non_number": (dict(set_keys={"limits.tension": "0.05 abc"}), "limits.tension", "not a finite number"),
    "not_positive_definite": (dict(set_keys={"load.shape": "1 1 1 1 1 -1"}), "load.shape", "positive-definite"),
    "lo_above_hi": (dict(set_keys={"limits.length": "550 100"}), "limits.length", "expected lo < hi"),
    "lo_equals_hi": (dict(set_keys={"limits.tension": "0.5 0.5"}), "limits.tension", "expected lo < hi"),
    "unknown_orientation": (dict(set_keys={"orientation": "xyz"}), "orientation", "expected one of tilt-torsion"),
    "wrong_pose_count": (dict(set_keys={"start": "0 0 350 -2.3 1.6"}), "start", "expected 6 numbers"),
    "theta_out_of_range": (dict(set_keys={"goal": "0 0 350 1.7 4 0"}), "goal", "theta"),
    "unknown_key": (dict(set_keys={"robot.a7": "1 2 3"}), "robot.a7", "unknown key"),
}


@pytest.mark.parametrize("case", sorted(BAD_PROBLEMS))
def test_bad_problem_raises_problem_file_error(case, write_problem):
    edits, key, expected = BAD_PROBLEMS[case]
    path = write_problem(f"{case}.cfg", **edits)
    with pytest.raises(cablenav.ProblemFileError) as info:
        cablenav.load_problem(path)
    msg = str(info.value)
    assert msg.startswith(f"{path}: {key}: "), msg
    assert expected in msg, msg
    assert info.value.file == str(path) and info.value.key == key
    assert isinstance(info.value, ValueError)


def test_missing_file_is_a_problem_file_error(tmp_path):
    path = tmp_path / "no_such.cfg"
    with pytest.raises(cablenav.ProblemFileError, match="no_such.cfg: cannot open the file") as info:
        cablenav.load_problem(path)
    assert info.value.file == str(path) and info.value.key == ""


def test_bad_line_syntax(write_problem):
    path = write_problem("syntax.cfg")
    path.write_text(path.read_text() + "this line has no equals sign\n")
    with pytest.raises(cablenav.ProblemFileError, match=r"line \d+: expected \"key = value\""):
        cablenav.load_problem(path)


def test_model_constructor_and_errors(robot1):
    m = robot1.model
    args = dict(
        base_anchors=m.base_anchors,
        platform_anchors=m.platform_anchors,
        length_limits=m.length_limits,
        tension_limits=m.tension_limits,
        load_wrench=m.load_wrench,
        load_shape=m.load_shape,
        load_point=m.load_point,
    )
    copy = cablenav.HexapodModel(**args)
    np.testing.assert_array_equal(copy.base_anchors, m.base_anchors)
    e1, e2 = cablenav.evaluate(copy, robot1.start), cablenav.evaluate(robot1, robot1.start)
    np.testing.assert_array_equal(e1.margins, e2.margins)
    with pytest.raises(cablenav.InputError, match="positive-definite"):
        cablenav.HexapodModel(**{**args, "load_shape": -np.eye(6)})
    with pytest.raises(cablenav.InputError, match="expected lo < hi"):
        cablenav.HexapodModel(**{**args, "length_limits": np.tile([5.0, 1.0], (6, 1))})
    with pytest.raises(cablenav.InputError, match="tilt-torsion"):
        cablenav.HexapodModel(**args, orientation="xyz")
    with pytest.raises(cablenav.InputError, match="both contact_wrench and contact_shape"):
        cablenav.HexapodModel(**args, contact_wrench=np.zeros(6))
