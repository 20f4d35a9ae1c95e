"""Pictures of paths (over the slice, tension envelope), of the atlas (the paper's Figs. 10 and 11), and
`cablenav plot`."""

from __future__ import annotations

import math

import numpy as np
import pytest

import cablenav
from cablenav import planning, plots
from conftest import PROBLEMS, ROBOT1, ROBOT2_Q1_Q2, ROBOT2_Q2_Q3, assert_one_line_error, write_path

FREE = PROBLEMS / "robot2_q2_q3_free.cfg"


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big"), len(data)


@pytest.fixture(scope="module")
def robot1_gbf():
    p = cablenav.load_problem(ROBOT1)
    pl = cablenav.Planner(p, "atlas-gbf", seed=1)
    return p, pl.plan(), pl.atlas()


def legend_texts(ax):
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_sphere_poses_match_the_sphere_task():
    p = cablenav.load_problem(ROBOT2_Q2_Q3)
    a1, a2 = np.array([0.55, 2.63, -3.0, 0.1]), np.array([0.75, 0.75, -1.2, 1.5])
    q = plots.sphere_poses(p, a1, a2)
    for k in range(len(a1)):
        np.testing.assert_allclose(q[k], p.sphere.pose(a1[k], a2[k]), atol=1e-12)
    # picture-plane coordinates invert Eq. 17 (also at the pole, where the position alone does not tell alpha1)
    np.testing.assert_allclose(planning.plane_coordinates(p, q), np.column_stack([a1, a2]), atol=1e-12)
    pole = plots.sphere_poses(p, [0.55], [math.pi / 2])
    np.testing.assert_allclose(planning.plane_coordinates(p, pole), [[0.55, math.pi / 2]], atol=1e-12)
    # the motion map of the C++ (Eq. 17 once): the same poses, and its inverse
    motion = cablenav._core.motion_map(p)
    np.testing.assert_allclose(motion.pose(np.array([0.55, 0.75])), p.sphere.pose(0.55, 0.75))


def test_plane_of_each_motion(robot1):
    assert planning.plane_names(robot1) == ("phi", "theta")
    assert planning.plane_names(cablenav.load_problem(ROBOT2_Q1_Q2)) == ("alpha1", "alpha2")
    assert planning.plane_names(cablenav.load_problem(FREE)) is None
    assert planning.plane_names(cablenav.load_problem(PROBLEMS / "robot2_q2_q3_sigma_free.cfg")) is None
    g = plots.compute_plane(cablenav.load_problem(ROBOT2_Q1_Q2), resolution=21)
    assert g.names == ("alpha1", "alpha2") and g.classes.shape == (21, 21)
    assert g.xs[0] == -math.pi and g.ys[-1] == math.pi / 2
    with pytest.raises(cablenav.InputError, match="no 2-D picture"):
        plots.compute_plane(cablenav.load_problem(FREE))


def test_plot_path_over_the_slice(robot1_gbf):
    p, r, _ = robot1_gbf
    fig = plots.plot_path(p, r.path, resolution=40)
    ax, axt = fig.axes[:2]
    assert ax.get_xlabel().startswith("φ") and ax.get_ylabel().startswith("θ")
    labels = legend_texts(ax)
    assert any(t.startswith("path (") for t in labels) and any(t.startswith("feasible") for t in labels)
    assert any(t.startswith("det J = 0") for t in labels)
    assert axt.get_ylabel() == "cable tension (N)" and axt.get_xlabel().startswith("path length (rad")
    t = legend_texts(axt)
    assert "f_lo = 0.05 N" in t and "f_hi = 0.5 N" in t and sum(s.startswith("cable ") for s in t) == 6
    assert "all poses wrench-feasible" in axt.get_title()
    # the envelope's x data is the cumulative path length, ending at the path's length
    s, _label = plots.path_parameter(p, r.path)
    assert s[0] == 0 and s[-1] == pytest.approx(r.length)


def test_plot_atlas_and_polar(robot1_gbf, tmp_path):
    from matplotlib.collections import PolyCollection

    p, r, a = robot1_gbf
    fig = plots.plot_path(p, r.path, atlas=a, resolution=40)
    ax = fig.axes[0]
    polys = [c for c in ax.collections if isinstance(c, PolyCollection)]
    assert polys and len(polys[0].get_paths()) >= sum(len(q) >= 3 for q in a.polygon_plane)
    labels = legend_texts(ax)
    n_open = int(np.count_nonzero(a.open))
    assert f"open charts ({n_open})" in labels
    assert f"closed charts ({len(a) - n_open - int(a.frontier.sum())})" in labels
    fig = plots.plot_path(p, r.path, atlas=a, polar=True, resolution=40)
    assert fig.axes[0].name == "polar"
    assert plots.plot_path(p, r.path, polar=True, resolution=20).axes[0].name == "polar"  # without the atlas
    plots.save_figure(fig, tmp_path / "polar.png", dpi=50)
    assert png_size(tmp_path / "polar.png")[0] > 300
    with pytest.raises(cablenav.InputError, match="polar view needs a \\(phi, theta\\) slice"):
        q = cablenav.load_problem(ROBOT2_Q1_Q2)
        plots.plot_path(q, [q.start, q.goal], polar=True, resolution=10)


def test_plot_path_breaks_at_the_wrap(robot1_gbf):
    """The path crosses phi = +-pi: drawn as two pieces, not a line across the picture."""
    p, r, _ = robot1_gbf
    xy = planning.plane_coordinates(p, r.path)
    assert (np.abs(np.diff(xy[:, 0])) > math.pi).any()
    broken = plots._break_wraps(xy, (True, False))
    assert np.isnan(broken).any()
    finite = broken[~np.isnan(broken).any(axis=1)]
    assert len(finite) == len(xy)


def test_tension_envelope_only_for_6d_motion():
    p = cablenav.load_problem(FREE)
    fig = plots.plot_path(p, [p.start, p.goal])
    assert len(fig.axes) == 1 and fig.axes[0].get_ylabel() == "cable tension (N)"
    with pytest.raises(cablenav.InputError, match="2-D motion"):
        plots.plot_path(p, [p.start, p.goal], polar=True)


# --------------------------------------------------------------------------------------------------- CLI


def test_cli_plot_writes_pngs(robot1_planned, cablenav_cli, tmp_path):
    for name, extra in (
        ("path", []),
        ("atlas", ["--atlas", robot1_planned.atlas]),
        ("polar", ["--atlas", robot1_planned.atlas, "--polar"]),
    ):
        out = tmp_path / "pics" / f"{name}.png"
        r = cablenav_cli("plot", ROBOT1, robot1_planned.path, "--output", out, "--resolution", "60", *extra)
        assert r.returncode == 0, r.stderr
        assert r.stderr == ""
        assert r.stdout.count("\n") == 1 and str(out) in r.stdout and "tension envelope" in r.stdout
        w, h, n = png_size(out)
        assert 800 <= w <= 2500 and 800 <= h <= 2500 and n > 40_000, (name, w, h, n)
    assert (
        "charts" not in cablenav_cli("plot", ROBOT1, robot1_planned.path, "-o", tmp_path / "x.png", "-n", "20").stdout
    )


def test_cli_plot_sphere_atlas_and_6d(cablenav_cli, tmp_path):
    path, atlas = tmp_path / "r2.csv", tmp_path / "r2_atlas.csv"
    r = cablenav_cli("plan", ROBOT2_Q1_Q2, "--planner", "atlas-gbf", "--seed", "1", "-o", path, "--atlas-output", atlas)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "r2.png"
    r = cablenav_cli("plot", ROBOT2_Q1_Q2, path, "--atlas", atlas, "-o", out, "-n", "60")
    assert r.returncode == 0, r.stderr
    assert png_size(out)[2] > 40_000
    # a 6-D motion: the tension envelope alone
    p = cablenav.load_problem(FREE)
    free = write_path(tmp_path / "free.csv", [p.start, p.goal])
    out = tmp_path / "free.svg"
    r = cablenav_cli("plot", FREE, free, "-o", out)
    assert r.returncode == 0, r.stderr
    assert out.read_text().lstrip().startswith("<?xml") and "tension envelope" in r.stdout


def test_cli_plot_bad_input(robot1_planned, cablenav_cli, tmp_path):
    p = cablenav.load_problem(FREE)
    free = write_path(tmp_path / "free.csv", [p.start, p.goal])
    out = tmp_path / "o.png"
    assert_one_line_error(
        cablenav_cli("plot", FREE, free, "--atlas", robot1_planned.atlas, "-o", out),
        "--atlas: the atlas is drawn for 2-D",
    )
    s = cablenav.load_problem(ROBOT2_Q1_Q2)
    sp = write_path(tmp_path / "s.csv", [s.start, s.goal])
    assert_one_line_error(cablenav_cli("plot", ROBOT2_Q1_Q2, sp, "--polar", "-o", out), "--polar: expected a slice")
    assert_one_line_error(cablenav_cli("plot", ROBOT1, robot1_planned.path, "-o", tmp_path / "o.txt"), ".txt")
    bad = tmp_path / "bad_atlas.csv"
    bad.write_text("id,x,y\n")
    assert_one_line_error(
        cablenav_cli("plot", ROBOT1, robot1_planned.path, "--atlas", bad, "-o", out), str(bad), "expected the header"
    )
    bad.write_text(robot1_planned.atlas.read_text().replace("\n1,", "\n7,", 1))
    assert_one_line_error(
        cablenav_cli("plot", ROBOT1, robot1_planned.path, "--atlas", bad, "-o", out), "column id: expected 1"
    )
    assert not out.exists()


@pytest.mark.parametrize(
    "line, expected",
    [
        ("0,0,0,350,0,1,0,0.1,2,0,,", "column open: expected 1 or 0"),
        ("0,0,0,350,x,1,0,0.1,1,0,,", "column phi: expected a finite number"),
        ("0,0,0,350,0,1,0,0.1,1,0,1 a,", "column edges"),
        ("0,0,0,350,0,1,0,0.1,1,0,,1 2;3", "column polygon"),
        ("0,0,0,350,0,1,0,0.1,1,0,5,", "edges: expected chart ids in [0, 1)"),
        ("0,0,0,350,0,1,0,0.1,1,0", "expected 12 comma-separated fields"),
    ],
)
def test_read_atlas_csv_errors(line, expected, tmp_path):
    path = tmp_path / "a.csv"
    path.write_text(",".join(planning.ATLAS_COLUMNS) + "\n" + line + "\n")
    with pytest.raises(cablenav.InputError, match=expected.replace("[", "\\[").replace("(", "\\(").replace(")", "\\)")):
        planning.read_atlas_csv(path)
