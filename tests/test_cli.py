"""The command line: exit statuses, field paths in messages, outputs."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path
from typing import Any

import pytest
import tomli_w
from typer.testing import CliRunner

from skidpc.cli import app

from .conftest import CASES, EXAMPLES

runner = CliRunner()


def write(tmp_path: Path, data: dict[str, Any], name: str = "s.toml") -> Path:
    p = tmp_path / name
    if name.endswith(".json"):
        p.write_text(json.dumps(data))
    else:
        p.write_bytes(tomli_w.dumps(data).encode())
    return p


def invoke(*args: str) -> Any:
    return runner.invoke(app, list(args))


def assert_refused(result: Any, *fragments: str) -> None:
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    for fragment in fragments:
        assert fragment in result.output, result.output


def test_version() -> None:
    r = invoke("--version")
    assert r.exit_code == 0 and r.output.startswith("skidpc ")


def test_run_table_ok() -> None:
    r = invoke("run", str(EXAMPLES / "cable_skidder.toml"))
    assert r.exit_code == 0, r.output
    # the grid mirrors SkidPC: one row per quantity, one column per segment
    assert "Seg 3" in r.output and "Winch tension" in r.output
    assert "│  16.1 │" in r.output  # turn time of the worked case, 16.1351535 min, to 0.1


def test_run_json_matches_case() -> None:
    r = invoke("run", str(CASES / "cable_skidder_us.toml"), "--format", "json")
    assert r.exit_code == 0
    data = json.loads(r.output)
    expected = json.loads((CASES / "cable_skidder_us.json").read_text())
    assert data["summary"]["turn_time"] == pytest.approx(expected["summary"]["turn_time"], 1e-9)


def test_run_error_exit_1(tmp_path: Path) -> None:
    out = tmp_path / "r.json"
    r = invoke(
        "run", str(CASES / "err_cable_load_exceeds_us.toml"), "--format", "json", "-o", str(out)
    )
    assert r.exit_code == 1
    data = json.loads(out.read_text())
    assert data["diagnostics"][0]["code"] == "load_exceeds_capacity"
    assert data["diagnostics"][0]["segment"] == 2


def test_run_many_files_gives_list(tmp_path: Path) -> None:
    r = invoke(
        "run",
        str(EXAMPLES / "cable_skidder.toml"),
        str(EXAMPLES / "forwarder.toml"),
        "--format",
        "json",
    )
    assert r.exit_code == 0
    kinds = [d["vehicle_kind"] for d in json.loads(r.output)]
    assert kinds == ["rubber_tired_skidder", "forwarder"]


def test_run_units_si() -> None:
    r = invoke("run", str(CASES / "cable_skidder_us.toml"), "--format", "json", "--units", "si")
    data = json.loads(r.output)
    assert data["units"] == "si"
    # 300 ft × 0.3048 = 91.44 m; 6 mph × 1.609344 = 9.656064 km/h
    assert data["segments"][0]["distance"] == pytest.approx(91.44, rel=1e-12)
    assert data["segments"][0]["loaded"]["speed"] == pytest.approx(9.656064, rel=1e-12)


def test_validate_ok() -> None:
    r = invoke("validate", str(EXAMPLES / "forwarder.toml"))
    assert r.exit_code == 0 and "valid forwarder scenario" in r.output


def test_schema_is_json_schema() -> None:
    r = invoke("schema")
    schema = json.loads(r.output)
    assert r.exit_code == 0
    assert {"vehicle", "operation", "segment"} <= set(schema["properties"])


def test_rut_curve_table_and_json() -> None:
    r = invoke("rut", str(EXAMPLES / "forwarder.toml"), "--format", "json")
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    seg1 = data["segments"][0]
    assert seg1["passes"] == 52  # forwarder worked case, segment 1
    curve = seg1["rut_depth_after_round_trip"]
    # The limit 5 in is first reached during trip 53: after 52 trips still below it.
    assert curve[51] < 5.0 <= curve[52]
    t = invoke("rut", str(EXAMPLES / "forwarder.toml"))
    assert t.exit_code == 0 and "trips to limit" in t.output


# ---------------------------------------------------------------- bad input, one per kind
def test_missing_file(tmp_path: Path) -> None:
    assert_refused(invoke("run", str(tmp_path / "nope.toml")), "nope.toml", "no such file")


def test_not_toml(tmp_path: Path) -> None:
    p = tmp_path / "bad.toml"
    p.write_text("units = \n[vehicle")
    assert_refused(invoke("run", str(p)), "bad.toml", "not valid TOML")


def test_not_json(tmp_path: Path) -> None:
    p = tmp_path / "bad.json"
    p.write_text('{"units": ')
    assert_refused(invoke("run", str(p)), "not valid JSON")


def test_missing_required(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    del cable_raw["segment"][1]["cone_index"]
    assert_refused(
        invoke("run", str(write(tmp_path, cable_raw))), "segment[2].cone_index", "required"
    )


def test_wrong_type(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    cable_raw["vehicle"]["weight"] = "heavy"
    assert_refused(
        invoke("run", str(write(tmp_path, cable_raw))), "vehicle.weight = 'heavy'", "wrong type"
    )


def test_unknown_field_did_you_mean(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    cable_raw["operation"]["turn_wieght"] = 1
    assert_refused(
        invoke("run", str(write(tmp_path, cable_raw))),
        "operation.turn_wieght",
        "did you mean 'turn_weight'",
    )


def test_unknown_vehicle_kind(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    cable_raw["vehicle"]["kind"] = "helicopter"
    assert_refused(
        invoke("run", str(write(tmp_path, cable_raw))),
        "vehicle.kind = 'helicopter'",
        "tracked_skidder",
    )


@pytest.mark.parametrize(
    ("section", "field", "value"),
    [
        ("vehicle", "weight", -22000),
        ("vehicle", "wheelbase", 0),
        ("tires", "diameter", 0),
        ("operation", "turn_weight", -1),
        ("operation", "weight_per_mbf", 0),
    ],
)
def test_negative_or_zero(
    tmp_path: Path, cable_raw: dict[str, Any], section: str, field: str, value: float
) -> None:
    table = cable_raw["vehicle"]["tires"] if section == "tires" else cable_raw[section]
    table[field] = value
    path = f"vehicle.tires.{field}" if section == "tires" else f"{section}.{field}"
    assert_refused(
        invoke("run", str(write(tmp_path, cable_raw))), f"{path} = {value}", "greater than"
    )


def test_segment_distance_zero(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    cable_raw["segment"][2]["distance"] = 0
    assert_refused(invoke("run", str(write(tmp_path, cable_raw))), "segment[3].distance = 0")


@pytest.mark.parametrize("value", [float("nan"), float("inf")])
def test_nan_inf(tmp_path: Path, cable_raw: dict[str, Any], value: float) -> None:
    cable_raw["segment"][0]["slope"] = value
    assert_refused(
        invoke("run", str(write(tmp_path, cable_raw))), "segment[1].slope", "finite number"
    )


def test_nan_in_json(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    p = tmp_path / "s.json"
    p.write_text(json.dumps(cable_raw).replace('"cone_index": 150', '"cone_index": NaN'))
    assert_refused(invoke("run", str(p)), "segment[1].cone_index", "finite number")


@pytest.mark.parametrize("slope", [-100.5, 101])
def test_slope_beyond_100(tmp_path: Path, cable_raw: dict[str, Any], slope: float) -> None:
    cable_raw["segment"][1]["slope"] = slope
    assert_refused(
        invoke("run", str(write(tmp_path, cable_raw))), f"segment[2].slope = {slope}", "100"
    )


@pytest.mark.parametrize("value", [0, 101, -5])
def test_efficiency_outside_0_100(tmp_path: Path, cable_raw: dict[str, Any], value: float) -> None:
    cable_raw["vehicle"]["driveline_efficiency"] = value
    assert_refused(
        invoke("run", str(write(tmp_path, cable_raw))), f"vehicle.driveline_efficiency = {value}"
    )


def test_empty_profile(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    cable_raw["segment"] = []
    assert_refused(
        invoke("run", str(write(tmp_path, cable_raw, "s.json"))), "segment", "at least 1"
    )


def test_no_profile(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    del cable_raw["segment"]
    assert_refused(invoke("run", str(write(tmp_path, cable_raw))), "segment: required")


def test_tracked_field_on_wheeled(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    cable_raw["vehicle"]["track_width"] = 16
    assert_refused(
        invoke("run", str(write(tmp_path, cable_raw))),
        "vehicle.track_width",
        "tracked-machine field",
    )


def test_wheeled_field_on_tracked(tmp_path: Path, tracked_raw: dict[str, Any]) -> None:
    tracked_raw["vehicle"]["wheelbase"] = 100
    assert_refused(
        invoke("run", str(write(tmp_path, tracked_raw))),
        "vehicle.wheelbase",
        "wheeled-machine field",
    )


# ---------------------------------------------------------------- the rulings' extra refusals
@pytest.mark.parametrize(
    ("field", "value", "fragment"),
    [
        ("workpace", 101, "operation.workpace = 101"),
        ("workpace", -1, "operation.workpace = -1"),
        ("delay", 100, "operation.delay = 100"),
        ("weight_per_ccf", -6000, "operation.weight_per_ccf = -6000"),
    ],
)
def test_operation_refusals(
    tmp_path: Path, cable_raw: dict[str, Any], field: str, value: float, fragment: str
) -> None:
    cable_raw["operation"][field] = value
    assert_refused(invoke("run", str(write(tmp_path, cable_raw))), fragment)


def test_negative_min_speed(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    cable_raw["vehicle"]["min_speed"] = -1
    assert_refused(invoke("run", str(write(tmp_path, cable_raw))), "vehicle.min_speed = -1")


def test_min_speed_not_below_max(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    cable_raw["vehicle"]["min_speed"] = 7  # max_speed is 6 in the case
    assert_refused(invoke("run", str(write(tmp_path, cable_raw))), "vehicle", "min_speed (7)")


def test_rim_not_inside_tire(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    cable_raw["vehicle"]["tires"]["rim_diameter"] = 64
    assert_refused(
        invoke("run", str(write(tmp_path, cable_raw))),
        "vehicle.tires.rim_diameter = 64: must be smaller than the tire diameter (64)",
        "vehicle.tires.diameter = 64: must be larger than the rim diameter (64)",  # at each
    )


def test_log_too_short_for_arch(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    # H = 60/12 − 1 = 4 ft; x = 0.8·5 − 1 = 3 ft < H: the arch log model is undefined
    cable_raw["operation"]["log_length"] = 5
    assert_refused(invoke("run", str(write(tmp_path, cable_raw))), "operation.log_length (5)")


def test_dragged_needs_log_length(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    del cable_raw["operation"]["log_length"]
    assert_refused(invoke("run", str(write(tmp_path, cable_raw))), "operation.log_length")


@pytest.mark.parametrize(
    ("field", "value"), [("track_length", 0), ("shoe_area", -1), ("grouser_height", 0)]
)
def test_tracked_dimensions(
    tmp_path: Path, tracked_raw: dict[str, Any], field: str, value: float
) -> None:
    tracked_raw["vehicle"][field] = value
    assert_refused(invoke("run", str(write(tmp_path, tracked_raw))), f"vehicle.{field} = {value}")


def test_gear_values(tmp_path: Path, tracked_raw: dict[str, Any]) -> None:
    tracked_raw["vehicle"]["gears"][1]["drawbar_pull"] = 0
    assert_refused(
        invoke("run", str(write(tmp_path, tracked_raw))), "vehicle.gears[2].drawbar_pull = 0"
    )


def test_gears_not_monotone(tmp_path: Path, tracked_raw: dict[str, Any]) -> None:
    tracked_raw["vehicle"]["gears"][1]["speed"] = 1.0
    assert_refused(invoke("run", str(write(tmp_path, tracked_raw))), "gear speeds must rise")


def test_rigid_track_without_rollers(tmp_path: Path, tracked_raw: dict[str, Any]) -> None:
    tracked_raw["vehicle"]["track_rollers"] = 0
    assert_refused(invoke("run", str(write(tmp_path, tracked_raw))), "track_rollers >= 1")


def test_flexible_track_without_road_wheels(tmp_path: Path, tracked_raw: dict[str, Any]) -> None:
    tracked_raw["vehicle"]["track_type"] = "flexible"
    assert_refused(invoke("run", str(write(tmp_path, tracked_raw))), "road_wheels >= 1")


def test_tracked_needs_min_clearance(tmp_path: Path, tracked_raw: dict[str, Any]) -> None:
    del tracked_raw["vehicle"]["min_clearance"]
    assert_refused(invoke("run", str(write(tmp_path, tracked_raw))), "vehicle.min_clearance")


def test_all_problems_listed_together(tmp_path: Path, cable_raw: dict[str, Any]) -> None:
    cable_raw["segment"][0]["cone_index"] = -1
    cable_raw["segment"][2]["slash"] = -3
    r = invoke("validate", str(write(tmp_path, cable_raw)))
    assert_refused(r, "segment[1].cone_index = -1", "segment[3].slash = -3")


def test_nothing_computed_when_one_of_many_is_bad(
    tmp_path: Path, cable_raw: dict[str, Any]
) -> None:
    cable_raw["segment"][0]["cone_index"] = 0
    out = tmp_path / "out.json"
    r = invoke(
        "run",
        str(EXAMPLES / "forwarder.toml"),
        str(write(tmp_path, cable_raw)),
        "--format",
        "json",
        "-o",
        str(out),
    )
    assert_refused(r, "segment[1].cone_index = 0")
    assert not out.exists()


def test_tomllib_roundtrip_of_examples() -> None:
    for p in EXAMPLES.glob("*.toml"):
        tomllib.loads(p.read_text())


# ---------------------------------------------------------------- the rut curve outputs
def test_rut_table_rows_follow_step() -> None:
    from skidpc.models.rut import MAX_ROUND_TRIPS
    from skidpc.report import rut_table_trips

    assert rut_table_trips(0) == sorted({1, *range(25, MAX_ROUND_TRIPS + 1, 25)})
    assert rut_table_trips(200, 500) == [1, 200, 400, 500]
    r = invoke("rut", str(EXAMPLES / "forwarder.toml"), "--step", "200")
    assert r.exit_code == 0, r.output
    rows = [line.split("│")[1].strip() for line in r.output.splitlines() if line.count("│") > 2]
    assert rows == ["1", "200", "400", "500", "trips to limit"]


def test_rut_csv_has_every_round_trip_at_full_precision() -> None:
    j = invoke("rut", str(EXAMPLES / "forwarder.toml"), "--format", "json")
    c = invoke("rut", str(EXAMPLES / "forwarder.toml"), "--format", "csv")
    assert j.exit_code == c.exit_code == 0
    lines = c.output.splitlines()
    segments = json.loads(j.output)["segments"]
    assert lines[0] == "round_trip," + ",".join(f"segment_{s['index']}_rut_in" for s in segments)
    assert len(lines) == 501
    last = [float(v) for v in lines[-1].split(",")[1:]]
    assert last == [s["rut_depth_after_round_trip"][-1] for s in segments]


def test_rut_refuses_a_trail_without_limits() -> None:
    assert_refused(
        invoke("rut", str(CASES / "err_cable_load_exceeds_us.toml")),
        "rut depth needs max_rut_depth on every segment",
    )


# ---------------------------------------------------------------- sale unit arithmetic
def test_sale_unit_table_uses_the_library_totals(tmp_path: Path) -> None:
    unit = tmp_path / "unit.toml"
    unit.write_text(
        'title = "U"\nvolume_unit = "mbf"\n'
        f'[[trail]]\nname = "a"\nscenario = "{(CASES / "cable_skidder_us.toml").as_posix()}"\n'
        "volume = 120\n"
        f'[[trail]]\nname = "b"\nscenario = "{(CASES / "forwarder_us.toml").as_posix()}"\n'
        "volume = 80\n"
    )
    from skidpc.sale_unit import analyse_unit, load_unit

    result = analyse_unit(*load_unit(unit))
    for t in result.trails:
        assert t.cost is not None
        assert t.cost_per_unit == t.cost / t.volume
    assert result.cost_per_unit is not None
    assert result.total_cost == result.cost_per_unit * result.total_volume
    r = invoke("unit", str(unit))
    assert r.exit_code == 0, r.output
    total = next(line for line in r.output.splitlines() if "Unit (volume-weighted)" in line)
    assert f"{result.total_cost:,.0f}" in total and f"{result.cost_per_unit:,.2f}" in total


# ---------------------------------------------------------------- the package's shape
def test_cli_modules_keep_the_size_rules() -> None:
    import ast

    import skidpc.cli

    folder = Path(skidpc.cli.__file__).parent
    for path in folder.glob("*.py"):
        text = path.read_text()
        assert len(text.splitlines()) <= 600, path.name
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                assert node.end_lineno is not None
                assert node.end_lineno - node.lineno + 1 <= 80, f"{path.name}: {node.name}"


def test_maxload_command_table_and_json() -> None:
    # The C-3 worked case: 22,259.375 lb on the trail (segment 2 binds on the tire rating),
    # 9,909.375 lb the smallest load rear-only brakes can stop (extensions.md C-3).
    from .conftest import CASES

    case = CASES / "ext" / "maxload_rear_brakes_skidder_us.toml"
    table = runner.invoke(app, ["maxload", str(case)])
    assert table.exit_code == 0, table.output
    assert "22,259" in table.output and "tire_load_exceeded (segment 2)" in table.output
    out = runner.invoke(app, ["maxload", str(case), "--format", "json", "--units", "si"])
    data = json.loads(out.output)
    assert data["units"] == "si"
    assert data["turn_weight"] == pytest.approx(22259.375 * 0.45359237, rel=1e-9)
    assert data["min_turn_weight"] == pytest.approx(9909.375 * 0.45359237, rel=1e-9)


# ---------------------------------------------------------------------------- issue 12
README = EXAMPLES.parent / "README.md"


def tour_commands() -> list[str]:
    """The command lines of the README's "A short tour" block, in order."""
    text = README.read_text(encoding="utf-8")
    block = text.split("## A short tour", 1)[1].split("```sh", 1)[1].split("```", 1)[0]
    return [line.split("  #", 1)[0].strip() for line in block.splitlines() if line.strip()]


def test_the_readme_tour_runs_as_written(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import shlex
    import shutil

    shutil.copytree(EXAMPLES, tmp_path / "examples")
    monkeypatch.chdir(tmp_path)
    ran = 0
    for line in tour_commands():
        args = shlex.split(line)
        assert args[0] == "skidpc", line
        if args[1] == "serve":
            continue
        out = None
        if ">" in args:
            out, args = Path(args[args.index(">") + 1]), args[: args.index(">")]
        r = runner.invoke(app, args[1:])
        assert r.exit_code == 0, f"{line}\n{r.output}"
        if out is not None:
            out.write_text(r.output, encoding="utf-8")
        ran += 1
    assert ran >= 15
    outputs = ("my_trail.toml", "out.json", "scenario.schema.json", "unit.xlsx", "sale.xlsx")
    for made in (*outputs, "gps_trail.toml", "results.csv", "calibrated.toml"):
        assert (tmp_path / made).exists(), made
    assert (tmp_path / "plan_out" / "summary.json").exists()


def test_every_file_the_tour_names_is_an_example() -> None:
    made = {
        "my_trail.toml",
        "out.json",
        "scenario.schema.json",
        "unit.xlsx",
        "trail.png",
        "sale.xlsx",
        "gps_trail.toml",
        "results.csv",
        "calibrated.toml",
    }
    for line in tour_commands():
        for word in line.split():
            if word.endswith((".toml", ".json")) and word not in made:
                assert (EXAMPLES.parent / word).is_file(), word


def test_compare_prices_each_machine_at_its_own_cost() -> None:
    a, b = "cable-skidder-jd-640-class", "grapple-skidder-cat-535b-class"
    r = invoke(
        "compare",
        str(EXAMPLES / "cable_skidder.toml"),
        "--preset",
        a,
        "--preset",
        b,
        "--format",
        "json",
    )
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    costs = [s["operating_cost"] for s in data["settings"]]
    weights = [s["turn_weight"] for s in data["settings"]]
    assert costs[0] != costs[1] and weights[0] != weights[1]  # the catalogue's, not the trail's
    assert {s["origin"]["operating_cost"] for s in data["settings"]} == {"catalogue estimate"}
    assert data["winner"].startswith("Lowest cost: ")
    given = invoke(
        "compare",
        str(EXAMPLES / "cable_skidder.toml"),
        "--preset",
        a,
        "--preset",
        b,
        "--cost",
        f"{a}=200",
        "--turn-weight",
        "7000",
        "--turn-weight",
        "9000",
        "--format",
        "json",
    )
    assert given.exit_code == 0, given.output
    settings = json.loads(given.output)["settings"]
    assert (
        settings[0]["operating_cost"] == 200 and settings[0]["origin"]["operating_cost"] == "given"
    )
    assert [s["turn_weight"] for s in settings] == [7000, 9000]
    table = invoke("compare", str(EXAMPLES / "cable_skidder.toml"), "--preset", a, "--preset", b)
    assert "est." in table.output and "Lowest cost:" in table.output


def test_a_rut_limit_not_reached_is_never_500(tmp_path: Path) -> None:
    a, b = "cable-skidder-jd-440-class", "grapple-skidder-cat-528-class"
    r = invoke("compare", str(EXAMPLES / "cable_skidder.toml"), "--preset", a, "--preset", b)
    row = next(line for line in r.output.splitlines() if "Fewest round trips" in line)
    assert "> 500" in row and "│ 500" not in row
    # the workbook's Summary sheet says "> 500" too
    import openpyxl

    out = tmp_path / "unit.xlsx"
    two = [str(EXAMPLES / "cable_skidder.toml"), str(EXAMPLES / "forwarder.toml")]
    assert invoke("run", *two, "-o", str(out)).exit_code == 0
    rows = list(openpyxl.load_workbook(out)["Summary"].iter_rows(values_only=True))
    trips = [row[9] for row in rows[1:]]
    assert all(t == "> 500" or (isinstance(t, int) and t < 500) for t in trips), trips


def test_a_bad_preset_is_named_as_the_option() -> None:
    r = invoke(
        "compare",
        str(EXAMPLES / "cable_skidder.toml"),
        "--preset",
        "cable-skidder-jd-44",
        "--preset",
        "grapple-skidder-cat-528-class",
    )
    assert r.exit_code == 2
    assert "--preset cable-skidder-jd-44: no catalogue machine" in r.output
    assert "did you mean cable-skidder-jd-440-class" in r.output
    assert "cable_skidder.toml" not in r.output  # the scenario file is not blamed


def test_compare_options_must_name_the_presets() -> None:
    a, b = "cable-skidder-jd-640-class", "grapple-skidder-cat-535b-class"
    base = ["compare", str(EXAMPLES / "cable_skidder.toml"), "--preset", a, "--preset", b]
    r = invoke(*base, "--cost", "other=100")
    assert (
        r.exit_code == 2 and "--cost other=…: other is not one of the --preset machines" in r.output
    )
    r = invoke(*base, "--cost", "100")
    assert r.exit_code == 2 and "one value per --preset (2)" in r.output
    r = invoke(*base, "--turn-weight", f"{a}=heavy")
    assert r.exit_code == 2 and "not a number" in r.output


def test_a_missing_unit_file_says_did_you_mean() -> None:
    r = invoke("unit", str(EXAMPLES / "sale_unit" / "north.toml"))
    assert r.exit_code == 2
    assert "no such file; did you mean" in r.output and "north_unit.toml" in r.output
    assert "invalid scenario" not in r.output


def test_the_sale_unit_example_runs() -> None:
    r = invoke("unit", str(EXAMPLES / "sale_unit" / "north_unit.toml"), "--format", "json")
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    assert len(data["trails"]) == 3 and data["total_volume"] == 240


def test_run_notes_slip_at_the_model_floor() -> None:
    r = invoke("run", str(EXAMPLES / "cable_skidder.toml"))
    assert "is the model's floor" in r.output
    winch = next(line for line in r.output.splitlines() if line.startswith("│ Winch tension"))
    assert "4,650" in winch and "4,654" not in winch  # to 10 lb (4,654.8)


def test_the_kind_option_offers_exactly_the_schemas_vehicle_kinds() -> None:
    # cli.common spells the kinds out (the schema is too heavy to import at start-up);
    # a kind added to the schema must be offered by `skidpc new --kind` and `vehicles`
    from typing import get_args

    from skidpc.cli.common import Kind
    from skidpc.scenario import VEHICLE_KINDS

    assert sorted(get_args(Kind)) == sorted(VEHICLE_KINDS)
