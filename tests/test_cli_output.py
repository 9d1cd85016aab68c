"""``-o x.csv`` and ``-o x.json`` write that format; a name that contradicts --format is
refused (issue 22, item 8)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from skidpc.cli import app

from .conftest import EXAMPLES

runner = CliRunner()
CABLE = str(EXAMPLES / "cable_skidder.toml")
UNCERTAIN = str(EXAMPLES / "uncertain" / "cable_skidder_uncertain.toml")


def test_run_writes_the_format_its_file_names(tmp_path: Path) -> None:
    csv, js = tmp_path / "x.csv", tmp_path / "x.json"
    assert runner.invoke(app, ["run", CABLE, "-o", str(csv)]).exit_code == 0
    assert csv.read_text().startswith("scenario,")
    assert "┃" not in csv.read_text() and "│" not in csv.read_text()
    assert runner.invoke(app, ["run", CABLE, "-o", str(js)]).exit_code == 0
    assert json.loads(js.read_text())["summary"]["turn_weight"] == 8000.0


def test_mc_writes_json_for_a_json_name(tmp_path: Path) -> None:
    out = tmp_path / "mc.json"
    r = runner.invoke(app, ["mc", UNCERTAIN, "--draws", "50", "--seed", "1", "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert "mc" in json.loads(out.read_text())


@pytest.mark.parametrize(
    ("args", "name"),
    [
        (["run", CABLE, "--format", "json"], "x.csv"),
        (["mc", UNCERTAIN, "--format", "json"], "x.xlsx"),
    ],
)
def test_a_name_that_contradicts_the_format_is_refused(
    tmp_path: Path, args: list[str], name: str
) -> None:
    out = tmp_path / name
    r = runner.invoke(app, [*args, "-o", str(out)])
    assert r.exit_code == 2
    assert "but --format is json" in r.output
    assert not out.exists()


def test_a_format_the_command_cannot_write_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "x.xlsx"
    r = runner.invoke(app, ["sensitivity", UNCERTAIN, "--method", "oat", "-o", str(out)])
    assert r.exit_code == 2 and "not xlsx" in r.output
    assert not out.exists()


def test_mc_writes_csv_for_a_csv_name_with_the_json_numbers(tmp_path: Path) -> None:
    """One row per statistic with its unit, then the failure probabilities: the same
    numbers as the JSON of the same draws (seed 1)."""
    import csv

    args = ["mc", UNCERTAIN, "--draws", "60", "--seed", "1"]
    out, js = tmp_path / "mc.csv", tmp_path / "mc.json"
    r = runner.invoke(app, [*args, "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert r.output.count(f"wrote {out}") == 1
    rows = list(csv.DictReader(out.open()))
    assert list(rows[0]) == [
        "table", "segment", "quantity", "unit", "mean", "sd", "p5", "p50", "p95", "probability"
    ]  # fmt: skip
    assert runner.invoke(app, [*args, "-o", str(js)]).exit_code == 0
    mc = json.loads(js.read_text())["mc"]
    weight = next(r for r in rows if r["quantity"] == "turn_weight")
    assert (weight["table"], weight["unit"]) == ("summary", "lb")
    assert float(weight["mean"]) == mc["summary"]["turn_weight"]["mean"]
    assert float(weight["p95"]) == mc["summary"]["turn_weight"]["p95"]
    speed = next(r for r in rows if r["segment"] == "2" and r["quantity"] == "loaded.speed")
    assert speed["unit"] == "mph"
    assert float(speed["sd"]) == mc["segments"][1]["loaded"]["speed"]["sd"]
    (everything,) = [r for r in rows if r["table"] == "failure" and r["quantity"] == "all"]
    assert float(everything["probability"]) == mc["failure_probability"]
    failures = [r for r in rows if r["table"] == "failure" and r["quantity"] != "all"]
    assert len(failures) == len(mc["failures"])


def test_in_si_the_mc_table_and_csv_put_m3_before_mbf_and_ccf(tmp_path: Path) -> None:
    args = ["mc", UNCERTAIN, "--draws", "40", "--seed", "1", "--units", "si"]
    r = runner.invoke(app, args, env={"COLUMNS": "120"})
    assert r.exit_code == 0, r.output
    lines = r.output.splitlines()
    m3 = next(i for i, line in enumerate(lines) if "m³/hr" in line)
    mbf = next(i for i, line in enumerate(lines) if "MBF/hr" in line)
    assert m3 < mbf
    out = tmp_path / "mc.csv"
    assert runner.invoke(app, [*args, "-o", str(out)]).exit_code == 0
    order = [line.split(",")[2] for line in out.read_text().splitlines()[1:8]]
    assert order == [
        "turn_weight", "turn_time", "production_m3_per_hour", "cost_per_m3",
        "production_mbf_per_hour", "production_ccf_per_hour", "cost_per_mbf",
    ]  # fmt: skip


COMPARE = [
    "compare",
    CABLE,
    "--preset",
    "cable-skidder-jd-640-class",
    "--preset",
    "grapple-skidder-cat-535b-class",
]
UNIT = str(EXAMPLES / "sale_unit" / "north_unit.toml")


@pytest.mark.parametrize(
    ("args", "units"),
    [
        (["rut", CABLE], {"segments": {"max_rut_depth": "in", "passes": "round trips"}}),
        (["maxload", CABLE], {"max_load": {"turn_weight": "lb"}}),
        (["mc", UNCERTAIN, "--draws", "30"], {"summary": {"turn_weight": "lb"}}),
        (
            ["sensitivity", UNCERTAIN, "--method", "oat"],
            {
                "output": {"production_mbf_per_hour": "MBF/hr"},
                "inputs": {"operation.turn_weight": "lb", "segment[*].cone_index": "psi"},
            },
        ),
        (COMPARE, {"settings": {"operating_cost": "$/hr", "turn_weight": "lb"}}),
        (
            ["unit", UNIT],  # the north unit counts MBF (its volume_unit)
            {
                "unit": {"total_volume": "MBF", "total_hours": "hr", "cost_per_unit": "$/MBF"},
                "trails": {"volume": "MBF", "production_per_hour": "MBF/hr", "cost": "$"},
            },
        ),
    ],
    ids=lambda a: a[0] if isinstance(a, list) else "",
)
def test_every_json_output_carries_the_version_the_file_and_the_units(
    args: list[str], units: dict[str, dict[str, str]]
) -> None:
    from skidpc import __version__

    r = runner.invoke(app, [*args, "--format", "json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert list(data)[-3:] == ["skidpc_version", "source", "quantity_units"]
    assert data["skidpc_version"] == __version__
    assert data["source"] == args[1]
    for table, fields in units.items():
        for name, unit in fields.items():
            assert data["quantity_units"][table][name] == unit
    # each run inside a comparison or a sale unit carries its own (the trails in US units)
    runs = data.get("results") or [t["result"] for t in data.get("trails", [])]
    assert len(runs) == {"compare": 2, "unit": 3}.get(args[0], 0)
    assert all(run["quantity_units"]["summary"]["turn_weight"] == "lb" for run in runs)


def test_the_sensitivity_csv_carries_the_units_of_the_inputs_and_the_quantity() -> None:
    r = runner.invoke(app, ["sensitivity", UNCERTAIN, "--method", "oat", "--format", "csv"])
    assert r.exit_code == 0, r.output
    lines = r.stdout.splitlines()
    assert lines[0] == (
        "input,input_unit,low,high,output_low,output_high,swing,quantity,quantity_unit"
    )
    weight = next(line.split(",") for line in lines if line.startswith("operation.turn_weight"))
    assert weight[1] == "lb" and weight[-2:] == ["production_mbf_per_hour", "MBF/hr"]


@pytest.mark.parametrize(
    ("args", "first"),
    [
        (["maxload", CABLE], "segment,turn_weight_lb,binding"),
        (["rut", CABLE], "round_trip,segment_1_rut_in"),
        (COMPARE, "quantity,unit,cable-skidder-jd-640-class"),
        (["unit", UNIT], "name,ok,volume_mbf"),
        (["sensitivity", UNCERTAIN, "--method", "oat"], "input,input_unit,low,high"),
    ],
    ids=lambda a: a[0] if isinstance(a, list) else "",
)
def test_every_command_writes_the_csv_and_json_its_file_names(
    tmp_path: Path, args: list[str], first: str
) -> None:
    csv, js = tmp_path / "x.csv", tmp_path / "x.json"
    r = runner.invoke(app, [*args, "-o", str(csv)])
    assert r.exit_code == 0, r.output
    assert csv.read_text().startswith(first)
    assert "┃" not in csv.read_text()
    assert r.output.count(f"wrote {csv}") == 1
    r = runner.invoke(app, [*args, "-o", str(js)])
    assert r.exit_code == 0, r.output
    json.loads(js.read_text())
    assert r.output.count(f"wrote {js}") == 1


@pytest.mark.parametrize(
    "args", [["maxload", CABLE], ["rut", CABLE], COMPARE, ["unit", UNIT]], ids=lambda a: a[0]
)
def test_a_csv_name_with_format_json_is_refused_by_every_command(
    tmp_path: Path, args: list[str]
) -> None:
    out = tmp_path / "x.csv"
    r = runner.invoke(app, [*args, "--format", "json", "-o", str(out)])
    assert r.exit_code == 2 and "but --format is json" in r.output
    assert not out.exists()


@pytest.mark.parametrize(
    "args",
    [
        ["run", CABLE],
        ["run", CABLE, "--format", "json"],
        ["unit", UNIT, "--format", "xlsx"],
        ["mc", UNCERTAIN, "--draws", "20", "--format", "xlsx"],
        ["surfaces"],
        ["new", "--kind", "forwarder"],
        ["tires"],
    ],
    ids=lambda a: " ".join(a[:1] + a[2:]),
)
def test_o_prints_one_wrote_line(tmp_path: Path, args: list[str]) -> None:
    out = tmp_path / ("x.xlsx" if "xlsx" in args else "x.txt")
    r = runner.invoke(app, [*args, "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert out.is_file()
    assert r.output.count("wrote ") == 1 and f"wrote {out}" in r.output


def test_more_than_500_trips_is_told_from_500_in_the_csv(tmp_path: Path) -> None:
    r = runner.invoke(app, ["run", CABLE, "--format", "csv"])
    rows = [line.split(",") for line in r.output.splitlines()]
    header = next(i for i, row in enumerate(rows) if row[0] == "segment")
    assert rows[header][2] == "limit not reached in 500"
    assert rows[header + 1][1:3] == ["500", "True"]  # more than 500, not exactly 500
    out = tmp_path / "c.csv"
    assert runner.invoke(app, [*COMPARE, "-o", str(out)]).exit_code == 0
    trips = [row for row in out.read_text().splitlines() if row.startswith("Fewest round trips")]
    assert trips == ["Fewest round trips to rut limit,trips,>500,>500,"]


def test_sensitivity_quantity_and_the_old_spelling(tmp_path: Path) -> None:
    base = ["sensitivity", UNCERTAIN, "--method", "oat", "--format", "json"]
    new = runner.invoke(app, [*base, "--quantity", "cost_per_mbf"])
    assert new.exit_code == 0, new.output
    old = runner.invoke(app, [*base, "--output", "cost_per_mbf"])
    assert old.exit_code == 0, old.output
    assert "deprecated, write --quantity cost_per_mbf" in old.output
    assert not Path("cost_per_mbf").exists()
    out = tmp_path / "s.json"
    assert runner.invoke(app, [*base, "--output", str(out)]).exit_code == 0
    assert json.loads(out.read_text())["sensitivity"]["output"] == "production_mbf_per_hour"


#: A title rich would read as markup (an unknown closing tag made ``skidpc run`` fail with
#: a traceback) and as an emoji code.
ODD_TITLE = "Unit 7 [north] [/x] :smile: [bold]b[/bold]"


def _words(text: str) -> str:
    return " ".join(text.split())  # a title wider than its table wraps at spaces


@pytest.mark.parametrize("command", ["run", "rut"])
def test_a_title_and_a_file_name_print_as_written(
    tmp_path: Path, command: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The grid is headed by the title (the file name without one); the rut-curve table
    by the file name."""
    monkeypatch.chdir(tmp_path)
    text = Path(CABLE).read_text()
    Path("titled.toml").write_text(text.replace('title = "', f'title = "{ODD_TITLE} — ', 1))
    odd_name = "trail [b] :smile:.toml"
    Path(odd_name).write_text("\n".join(ln for ln in text.splitlines() if ln[:5] != "title"))
    cases = [(odd_name, odd_name)] + ([("titled.toml", ODD_TITLE)] if command == "run" else [])
    for name, shown in cases:
        r = runner.invoke(app, [command, name, "--format", "table", "-o", "out.txt"])
        assert r.exit_code == 0, r.output
        assert _words(shown) in _words(Path("out.txt").read_text())
        r = runner.invoke(app, [command, name, "--format", "table"])
        assert r.exit_code == 0 and _words(shown) in _words(r.output)


@pytest.mark.parametrize(
    ("args", "first"),
    [(["schema"], "{"), (["vehicles", "show", "cable-skidder-jd-640-class"], "# Cable skidder")],
    ids=["schema", "vehicles show"],
)
def test_schema_and_vehicles_show_write_their_output_with_o(
    tmp_path: Path, args: list[str], first: str
) -> None:
    out = tmp_path / "out.txt"
    r = runner.invoke(app, [*args, "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert r.output.count(f"wrote {out}") == 1
    assert out.read_text().startswith(first)
    assert out.read_text() == runner.invoke(app, args).stdout


def test_british_spellings_of_a_field_and_a_kind_are_answered() -> None:
    """``metres`` (BRITISH: distance) and ``rubber_tyred_skidder`` (tyre → tire)."""
    import tomllib

    import skidpc

    raw = tomllib.loads((EXAMPLES / "cable_skidder.toml").read_text())
    raw["segment"][0]["metres"] = raw["segment"][0].pop("distance")
    with pytest.raises(skidpc.ScenarioError) as refused:
        skidpc.load(raw)
    assert refused.value.problems[1].startswith(
        "segment[1].metres: unknown field 'metres'; did you mean 'distance'? (allowed: "
    )
    raw = tomllib.loads((EXAMPLES / "cable_skidder.toml").read_text())
    raw["vehicle"]["kind"] = "rubber_tyred_skidder"
    with pytest.raises(skidpc.ScenarioError) as refused:
        skidpc.load(raw)
    assert refused.value.problems == [
        "vehicle.kind = 'rubber_tyred_skidder': unknown vehicle kind; did you mean "
        "'rubber_tired_skidder'?; allowed: tracked_skidder, rubber_tired_skidder, forwarder, "
        "clambunk_skidder"
    ]


def test_a_table_format_with_a_csv_name_asks_for_a_name_that_exists() -> None:
    r = runner.invoke(app, ["run", CABLE, "--format", "table", "-o", "y.csv"])
    assert r.exit_code == 2
    assert "give -o a .txt name (or any other), or leave --format out" in r.output
