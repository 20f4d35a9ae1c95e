"""The cablenav command line in a subprocess: outputs, and one-line errors (exit 2) for every bad input."""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import cablenav
from cablenav import cli
from conftest import ROBOT1, assert_one_line_error
from test_problem import BAD_PROBLEMS

HEADER = "x,y,z,phi,theta,sigma"


def write_poses(path: Path, poses) -> Path:
    with open(path, "w") as f:
        f.write(HEADER + "\n")
        for q in poses:
            f.write(",".join(repr(float(v)) for v in q) + "\n")
    return path


def read_output(path_or_text, from_text=False):
    lines = path_or_text.splitlines() if from_text else Path(path_or_text).read_text().splitlines()
    rows = list(csv.reader(lines))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


def poses_for_test(robot1, rng):
    q = np.column_stack(
        [
            rng.uniform(-150, 150, (40, 2)),
            rng.uniform(200, 500, 40),
            rng.uniform(-np.pi, np.pi, 40),
            rng.uniform(0, np.pi, 40),
            rng.uniform(-np.pi, np.pi, 40),
        ]
    )
    # start, goal, and a singular pose (all cables in the base plane): inf in the output
    return np.vstack([robot1.start, robot1.goal, [0, 0, 0, 0, 0, 0], q])


# ----------------------------------------------------------------------------------------------- evaluate


def test_evaluate_output_equals_python_api(tmp_path, robot1, rng, cablenav_cli):
    poses = poses_for_test(robot1, rng)
    src = write_poses(tmp_path / "poses.csv", poses)
    out = tmp_path / "out" / "eval.csv"  # the directory is created
    r = cablenav_cli("evaluate", ROBOT1, "--poses", src, "--output", out)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""
    assert f"-> {out}" in r.stdout
    header, table = read_output(out)
    assert header == cli.EVALUATE_COLUMNS
    assert header == (
        HEADER.split(",")
        + [f"l{i}" for i in range(1, 7)]
        + [f"fmin{i}" for i in range(1, 7)]
        + [f"fmax{i}" for i in range(1, 7)]
        + ["min_margin", "feasible"]
    )
    e = cablenav.evaluate(robot1, poses)
    # full precision: the values read back are exactly the doubles of cablenav.evaluate
    np.testing.assert_array_equal(table[:, :6], poses)
    np.testing.assert_array_equal(table[:, 6:12], e.lengths)
    np.testing.assert_array_equal(table[:, 12:18], e.fmin)
    np.testing.assert_array_equal(table[:, 18:24], e.fmax)
    np.testing.assert_array_equal(table[:, 24], e.min_margin)
    np.testing.assert_array_equal(table[:, 25], e.feasible.astype(float))
    assert set(np.unique(table[:, 25])) <= {0.0, 1.0}
    assert table[0, 25] == 1 and table[1, 25] == 1 and table[2, 25] == 0
    assert np.isinf(table[2, 12:18]).all()  # singular J


def test_evaluate_to_stdout(tmp_path, robot1, cablenav_cli):
    src = write_poses(tmp_path / "poses.csv", [robot1.start, robot1.goal])
    r = cablenav_cli("evaluate", ROBOT1, "--poses", src)
    assert r.returncode == 0 and r.stderr == ""
    header, table = read_output(r.stdout, from_text=True)
    assert header == cli.EVALUATE_COLUMNS and table.shape == (2, 26)
    np.testing.assert_array_equal(table[:, 24], cablenav.evaluate(robot1, [robot1.start, robot1.goal]).min_margin)


def test_console_script(tmp_path, robot1):
    """The installed entry point `cablenav` (beside the interpreter) runs cablenav.cli:main."""
    script = Path(sys.executable).with_name("cablenav")
    if not script.exists():
        pytest.skip("no console script beside the interpreter")
    src = write_poses(tmp_path / "poses.csv", [robot1.start])
    r = subprocess.run([str(script), "evaluate", str(ROBOT1), "--poses", str(src)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(",".join(cli.EVALUATE_COLUMNS))
    v = subprocess.run([str(script), "--version"], capture_output=True, text=True)
    assert v.returncode == 0 and v.stdout.strip() == f"cablenav {cablenav.__version__}"


def test_help_documents_the_output(cablenav_cli):
    r = cablenav_cli("evaluate", "--help")
    assert r.returncode == 0
    text = " ".join(r.stdout.split())
    assert "feasible is 1" in text and "min_margin" in text
    r = cablenav_cli("slice", "--help")
    assert r.returncode == 0
    assert "[-pi, pi]" in r.stdout and "[0, pi]" in r.stdout


@pytest.mark.parametrize("case", sorted(BAD_PROBLEMS))
def test_evaluate_bad_problem_file(case, write_problem, tmp_path, robot1, cablenav_cli):
    edits, key, expected = BAD_PROBLEMS[case]
    path = write_problem(f"{case}.cfg", **edits)
    src = write_poses(tmp_path / "poses.csv", [robot1.start])
    r = cablenav_cli("evaluate", path, "--poses", src)
    line = assert_one_line_error(r, str(path), key, expected)
    assert line.startswith(f"cablenav: error: {path}: {key}: ")
    assert r.stdout == ""


def test_missing_problem_file(tmp_path, robot1, cablenav_cli):
    src = write_poses(tmp_path / "poses.csv", [robot1.start])
    missing = tmp_path / "missing.cfg"
    assert_one_line_error(cablenav_cli("evaluate", missing, "--poses", src), str(missing), "cannot open")
    out = tmp_path / "s.png"
    assert_one_line_error(cablenav_cli("slice", missing, "--vary", "phi", "theta", "--output", out), str(missing))
    assert not out.exists()


BAD_CSV = {
    "wrong_header": ("x,y,z,phi,theta\n1,2,3,4,5\n", "line 1: expected the header x,y,z,phi,theta,sigma"),
    "missing_column": ("x,y,z,phi,theta,psi\n1,2,3,4,5,6\n", "line 1: expected the header"),
    "too_few_columns": (HEADER + "\n0,0,350,1,1,0\n0,0,350,1,1\n", "line 3: expected 6 comma-separated values"),
    "too_many_columns": (HEADER + "\n0,0,350,1,1,0,7\n", "line 2: expected 6 comma-separated values"),
    "non_number": (HEADER + "\n0,0,350,abc,1,0\n", "line 2: column phi: expected a finite number, got \"abc\""),
    "empty_field": (HEADER + "\n0,0,,1,1,0\n", "line 2: column z: expected a finite number"),
    "nan": (HEADER + "\n0,0,350,1,nan,0\n", "line 2: column theta: expected a finite number"),
    "no_rows": (HEADER + "\n", "expected at least one pose"),
    "empty_file": ("", "expected the header"),
}


@pytest.mark.parametrize("case", sorted(BAD_CSV))
def test_evaluate_bad_poses_csv(case, tmp_path, cablenav_cli):
    text, expected = BAD_CSV[case]
    src = tmp_path / f"{case}.csv"
    src.write_text(text)
    out = tmp_path / "out.csv"
    assert_one_line_error(cablenav_cli("evaluate", ROBOT1, "--poses", src, "--output", out), str(src), expected)
    assert not out.exists()


@pytest.mark.parametrize("case", sorted(BAD_CSV))
def test_read_poses_csv_raises_input_error(case, tmp_path):
    text, expected = BAD_CSV[case]
    src = tmp_path / f"{case}.csv"
    src.write_text(text)
    with pytest.raises(cablenav.InputError) as info:
        cli.read_poses_csv(str(src))
    assert str(info.value).startswith(f"{src}: ") and expected in str(info.value)


def test_poses_csv_tolerates_blank_lines_comments_and_spaces(tmp_path, robot1):
    src = tmp_path / "ok.csv"
    src.write_text("# poses\n x , y, z,phi,theta,sigma\n\n 0, 0, 350, -2.3, 1.6, 0.5\n# end\n")
    np.testing.assert_array_equal(cli.read_poses_csv(str(src)), [[0, 0, 350, -2.3, 1.6, 0.5]])


def test_poses_csv_columns_by_name(tmp_path):
    # one reader for poses and paths (problem::readPathCsv): columns found by name, extra columns ignored
    src = tmp_path / "named.csv"
    src.write_text("\ufeffsigma,theta,phi,note,z,y,x\n0.5,1.6,-2.3,7,350,2,1\n")
    np.testing.assert_array_equal(cli.read_poses_csv(str(src)), [[1, 2, 350, -2.3, 1.6, 0.5]])
    np.testing.assert_array_equal(cli.read_poses_csv(str(src)), cablenav._core.read_path_csv(str(src)))


def test_missing_poses_csv(tmp_path, cablenav_cli):
    missing = tmp_path / "nope.csv"
    assert_one_line_error(cablenav_cli("evaluate", ROBOT1, "--poses", missing), str(missing), "cannot open")


def test_unwritable_output(tmp_path, robot1, cablenav_cli):
    src = write_poses(tmp_path / "poses.csv", [robot1.start])
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert_one_line_error(cablenav_cli("evaluate", ROBOT1, "--poses", src, "--output", blocker / "out.csv"))


# -------------------------------------------------------------------------------------------------- slice


def test_slice_writes_a_png(tmp_path, cablenav_cli):
    out = tmp_path / "pics" / "slice.png"
    r = cablenav_cli("slice", ROBOT1, "--vary", "phi", "theta", "--resolution", "40", "--output", out)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""  # small grid: no progress lines
    assert r.stdout.count("\n") == 1 and "% feasible" in r.stdout and str(out) in r.stdout
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert 600 <= width <= 3000 and 400 <= height <= 2000, (width, height)
    assert len(data) > 20_000


def test_slice_positions_with_range_and_svg(tmp_path, cablenav_cli):
    out = tmp_path / "xz.svg"
    r = cablenav_cli(
        "slice", ROBOT1, "--vary", "x", "z", "-n", "20", "--range", "-200", "200", "100", "600", "--output", out
    )
    assert r.returncode == 0, r.stderr
    assert out.read_text().lstrip().startswith("<?xml") and out.stat().st_size > 10_000


def test_slice_progress_on_large_grids(tmp_path, cablenav_cli):
    out = tmp_path / "big.png"
    r = cablenav_cli("slice", ROBOT1, "--vary", "phi", "theta", "-n", "460", "--output", out)
    assert r.returncode == 0, r.stderr
    lines = r.stderr_lines
    assert len(lines) >= 2 and all(ln.startswith("slice: ") and ln.endswith(" poses") for ln in lines)
    assert lines[-1] == f"slice: {460 * 460}/{460 * 460} poses"
    assert out.exists()


BAD_SLICE_ARGS = {
    "unknown_vary_name": (["--vary", "phi", "psi"], "among x y z phi theta sigma, got 'psi'"),
    "same_name_twice": (["--vary", "theta", "theta"], "two different pose coordinates"),
    "one_name": (["--vary", "phi"], "--vary"),
    "bad_resolution": (["--vary", "phi", "theta", "--resolution", "abc"], "--resolution"),
    "resolution_too_small": (["--vary", "phi", "theta", "--resolution", "1"], "--resolution"),
    "range_lo_ge_hi": (["--vary", "phi", "theta", "--range", "1", "0", "0", "1"], "expected LO < HI for phi"),
    "range_not_number": (["--vary", "phi", "theta", "--range", "a", "1", "0", "1"], "--range"),
    "range_count": (["--vary", "phi", "theta", "--range", "0", "1"], "--range"),
    "bad_extension": (["--vary", "phi", "theta", "--output-ext", ".txt"], ".txt"),
}


@pytest.mark.parametrize("case", sorted(BAD_SLICE_ARGS))
def test_slice_bad_arguments(case, tmp_path, cablenav_cli):
    args, expected = BAD_SLICE_ARGS[case]
    args = list(args)
    if "--output-ext" in args:
        k = args.index("--output-ext")
        out = tmp_path / f"slice{args[k + 1]}"
        del args[k : k + 2]
    else:
        out = tmp_path / "slice.png"
    r = cablenav_cli("slice", ROBOT1, *args, "--output", out)
    assert_one_line_error(r, expected)
    assert not out.exists()


def test_slice_bad_problem(write_problem, tmp_path, cablenav_cli):
    path = write_problem("bad.cfg", set_keys={"load.shape": "1 2 3"})
    assert_one_line_error(
        cablenav_cli("slice", path, "--vary", "phi", "theta", "--output", tmp_path / "s.png"),
        f"{path}: load.shape: expected 1, 6 or 36 numbers",
    )


# -------------------------------------------------------------------------------------------- usage errors

USAGE_ERRORS = {
    "no_command": ([], "COMMAND"),
    "unknown_command": (["fly"], "invalid choice"),
    "missing_poses": (["evaluate", str(ROBOT1)], "--poses"),
    "missing_problem": (["evaluate"], "PROBLEM.cfg"),
    "unknown_option": (["evaluate", str(ROBOT1), "--poses", "p.csv", "--bogus"], "--bogus"),
}


@pytest.mark.parametrize("case", sorted(USAGE_ERRORS))
def test_usage_errors_are_one_line(case, cablenav_cli):
    args, expected = USAGE_ERRORS[case]
    assert_one_line_error(cablenav_cli(*args), expected)


def test_main_returns_exit_codes_in_process(tmp_path, robot1, capsys):
    src = write_poses(tmp_path / "p.csv", [robot1.start])
    assert cli.main(["evaluate", str(ROBOT1), "--poses", str(src), "--output", str(tmp_path / "o.csv")]) == 0
    with pytest.raises(SystemExit) as info:
        cli.main(["evaluate", str(tmp_path / "none.cfg"), "--poses", str(src)])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("cablenav: error: ")
    assert os.path.exists(tmp_path / "o.csv")
