"""The full Table 1 re-run (benchmarks/table1/full/): its two parts, sampling/ and continuation/, together hold
exactly the rows and planners of benchmarks/table1/*.cfg (same problem, same planner lines, each planner in one
part only), with 10 runs of 20 s, and write their logs into separate folders (so that neither part overwrites the
other's logs of the same space). Text checks only: no planner runs."""

import configparser
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TABLE1 = ROOT / "benchmarks" / "table1"
FULL = TABLE1 / "full"
PARTS = ("sampling", "continuation")


def read(path: Path) -> configparser.ConfigParser:
    # "=" only: planner keys such as rrtconnect:atlas hold a colon
    c = configparser.ConfigParser(
        delimiters=("=",), inline_comment_prefixes=(";",), comment_prefixes=(";",), allow_no_value=True
    )
    c.optionxform = str  # planner keys keep their case
    c.read(path, encoding="utf-8")
    return c


def problem(path: Path, c: configparser.ConfigParser) -> Path:
    return (path.parent / c["benchmark"]["problem"]).resolve()


def test_the_two_parts_are_table1_split_by_planner():
    rows = sorted(p.name for p in TABLE1.glob("*.cfg"))
    assert len(rows) == 13
    for part in PARTS:
        assert sorted(p.name for p in (FULL / part).glob("*.cfg")) == rows, part
    outputs = {}
    for row in rows:
        orig = read(TABLE1 / row)
        planners = {}
        for part in PARTS:
            path = FULL / part / row
            c = read(path)
            assert problem(path, c) == problem(TABLE1 / row, orig), path
            assert problem(path, c).is_file(), path
            assert float(c["benchmark"]["time_limit"]) == 20, path
            assert int(c["benchmark"]["run_count"]) == 10, path
            assert c["benchmark"]["mem_limit"] == orig["benchmark"]["mem_limit"], path
            outputs.setdefault(part, set()).add((path.parent / c["benchmark"]["output"]).resolve())
            for key, value in c["planner"].items():
                assert key not in planners, f"{path}: {key} is in both parts"
                planners[key] = value
        assert planners == dict(orig["planner"].items()), row
        assert {k for k in planners if k.startswith("atlas-")} == set(read(FULL / "continuation" / row)["planner"])
    # one output folder per part, and two different ones, under benchmarks/results/
    assert all(len(v) == 1 for v in outputs.values()), outputs
    folders = [next(iter(outputs[p])) for p in PARTS]
    assert folders[0] != folders[1]
    assert all(f.parent.parent == (ROOT / "benchmarks" / "results") for f in folders), folders
