"""orientation = zyz end to end: a problem file with ZYZ Euler angles planned and verified through the CLI."""

from __future__ import annotations

import numpy as np

import cablenav
from conftest import ROOT, parse_json_line

ZYZ = ROOT / "tests" / "python" / "data" / "robot1_zyz.cfg"


def test_zyz_problem_plans_and_verifies_through_the_cli(cablenav_cli, tmp_path):
    path = tmp_path / "zyz.csv"
    r = cablenav_cli("plan", ZYZ, "--planner", "atlas-gbf", "--seed", "1", "-t", "20", "-o", path)
    assert r.returncode == 0, r.stderr
    j = parse_json_line(r.stdout)
    assert j["problem"] == "robot1_zyz" and j["solved"] is True and j["verified"] is True
    v = cablenav_cli("verify", ZYZ, path)
    assert v.returncode == 0, v.stderr
    jv = parse_json_line(v.stdout)
    assert jv["verified"] is True and jv["violations"] == 0 and jv["min_margin"] > 0
    assert jv["min_margin"] == j["min_margin"]

    q = np.loadtxt(path, delimiter=",", skiprows=1)
    pb = cablenav.load_problem(ZYZ)
    np.testing.assert_allclose(q[0], pb.start, atol=1e-9)
    # the start is Robot 1's qs: the zyz angles give the same platform rotation as its tilt-torsion angles
    np.testing.assert_allclose(
        cablenav.rotation(*q[0, 3:], orientation="zyz"),
        cablenav.rotation(-2.3, 1.6, 0.593411945678, orientation="tilt-torsion"),
        atol=1e-9,
    )
    # the angles are read as zyz everywhere: read as tilt-torsion, the same path starts at an infeasible pose
    tt = tmp_path / "tt.cfg"
    tt.write_text(ZYZ.read_text().replace("orientation = zyz", "orientation = tilt-torsion"))
    v2 = cablenav_cli("verify", tt, path)
    assert v2.returncode == 1, v2.stderr
    assert parse_json_line(v2.stdout)["verified"] is False
