"""Commands refuse in one line, exit 2: -o onto an input, a job over its budget (issue 24)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from skidpc.cli import app

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
runner = CliRunner()


@pytest.mark.parametrize("target", ["gpx", "into"])
def test_profile_refuses_to_write_onto_its_input(tmp_path: Path, target: str) -> None:
    gpx = tmp_path / "t.gpx"
    into = tmp_path / "s.toml"
    shutil.copy(EXAMPLES / "terrain" / "skid_trail.gpx", gpx)
    shutil.copy(EXAMPLES / "cable_skidder.toml", into)
    before = {p: p.read_bytes() for p in (gpx, into)}
    out = gpx if target == "gpx" else into
    args = ["profile", "--gpx", str(gpx), "--segment-length", "300", "--cone-index", "150"]
    args += ["--into", str(into), "-o", str(out)]
    done = runner.invoke(app, args)
    assert done.exit_code == 2
    assert "refusing to overwrite it" in done.output and len(done.output.strip().splitlines()) == 1
    assert {p: p.read_bytes() for p in (gpx, into)} == before


def test_mc_over_its_budget_is_one_line_exit_2() -> None:
    uncertain = EXAMPLES / "uncertain" / "cable_skidder_uncertain.toml"
    done = runner.invoke(app, ["mc", str(uncertain), "--draws", "2000000"])
    assert done.exit_code == 2
    lines = done.output.strip().splitlines()
    assert len(lines) == 1 and "the limit is 5 M" in lines[0] and "Traceback" not in done.output


def test_sensitivity_over_its_budget_is_one_line_exit_2() -> None:
    # Sobol' without second order evaluates N·(D + 2) rows, D the inputs (the example's
    # cone indices are correlated: one input, with the turn weight two): 2^20 · (2 + 2) =
    # 4,194,304 rows of a 3-segment trail is 12,582,912 = 12.6 M, over the 5 M budget
    uncertain = EXAMPLES / "uncertain" / "cable_skidder_uncertain.toml"
    args = ["sensitivity", str(uncertain), "--method", "sobol", "--samples", str(2**20)]
    done = runner.invoke(app, args)
    assert done.exit_code == 2
    lines = done.output.strip().splitlines()
    assert len(lines) == 1, lines
    head = "samples: 3 segments × 4,194,304 rows (Sobol': N = 1,048,576 × (2 inputs + 2)) is 12.6 M"
    # the most samples: 5 M // 3 // 4 = 416,666, the power of 2 below it 2^18
    assert lines[0].startswith(f"{uncertain}: {head}") and "at most 262,144 on" in lines[0]


def test_profile_refuses_more_segments_than_a_scenario_holds(tmp_path: Path) -> None:
    # a 2,000-point track 22 km long, cut every foot: far over the 10,000 segments
    points = "".join(
        f'<trkpt lat="{40 + i * 1e-4:.6f}" lon="-122.0"><ele>{100 + i * 0.1:.2f}</ele></trkpt>'
        for i in range(2000)
    )
    gpx = tmp_path / "long.gpx"
    gpx.write_text(
        '<?xml version="1.0"?><gpx version="1.1" creator="t" '
        f'xmlns="http://www.topografix.com/GPX/1/1"><trk><trkseg>{points}</trkseg></trk></gpx>',
        encoding="utf-8",
    )
    out = tmp_path / "long.toml"
    args = ["profile", "--gpx", str(gpx), "--segment-length", "1", "--cone-index", "150"]
    done = runner.invoke(app, [*args, "-o", str(out)])
    assert done.exit_code == 2 and not out.exists()
    assert "more than a scenario may hold (10,000)" in done.output


def test_many_bad_segments_give_each_line_once_in_order_and_the_count() -> None:
    """10,000 segments with five bad fields each: 50,000 problems, shown as the first
    lines in order and "… and N more" (each line made once; they were compared as a list,
    17 s of CPU for this refusal, now about 1 s)."""
    import tomllib

    import skidpc

    from .conftest import EXAMPLES

    raw = tomllib.loads((EXAMPLES / "cable_skidder.toml").read_text())
    bad = {"distance": -1, "slope": 500, "cone_index": -5, "slash": -1, "max_rut_depth": -1}
    raw["segment"] = [dict(bad) for _ in range(10_000)]
    with pytest.raises(skidpc.ScenarioError) as refused:
        skidpc.load(raw)
    exc = refused.value
    assert exc.count == 50_000
    assert exc.problems[0] == "segment[1].distance = -1: Input should be greater than 0"
    assert exc.problems[1].startswith("segment[1].slope = 500: ")
    assert exc.problems[5].startswith("segment[2].distance = -1: ")
    assert len(set(exc.problems)) == len(exc.problems)
    assert exc.problems[-1].startswith("… and ")


@pytest.mark.parametrize("suffix", [".json", ".toml"])
def test_a_parameter_nested_too_deep_for_the_parser_is_named_by_its_path(
    tmp_path: Path, suffix: str
) -> None:
    """A distribution's mean nested 5,000 lists deep: the parser gives up (RecursionError),
    and the refusal says where the file goes deeper than a scenario may (32 levels)."""
    import json
    import tomllib

    import skidpc

    from .conftest import EXAMPLES

    deep = "[" * 5000 + "1" + "]" * 5000
    text = (EXAMPLES / "cable_skidder.toml").read_text()
    if suffix == ".toml":
        text = text.replace(
            "cone_index = 150", f'cone_index = {{ dist = "normal", mean = {deep}, sd = 1 }}', 1
        )
        assert text.count(deep) == 1
    else:
        data = tomllib.loads(text)
        data["segment"][0]["cone_index"] = "DEEP"
        text = json.dumps(data).replace('"DEEP"', f'{{"dist": "normal", "mean": {deep}, "sd": 1}}')
    path = tmp_path / f"deep{suffix}"
    path.write_text(text)
    with pytest.raises(skidpc.ScenarioError) as refused:
        skidpc.load(path)
    (line,) = refused.value.problems
    assert line.startswith("segment[1].cone_index.mean[1][1][1]"), line
    assert line.endswith("…: nested more than 32 levels deep")
