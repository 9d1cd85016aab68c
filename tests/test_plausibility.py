"""Plausibility warnings (skidpc.plausibility): valid values that are probably slips."""

from __future__ import annotations

import json
import math
import tomllib
from importlib import resources
from pathlib import Path

import pytest

import skidpc
from skidpc.catalogue import load_catalogue
from skidpc.plausibility import PLAUSIBLE, plausibility_warnings
from skidpc.scenario import FIELD_QUANTITIES
from skidpc.templates import KIND_MODELS, scenario_template
from skidpc.units import input_from_us

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EXAMPLE = json.loads(
    (resources.files("skidpc.web") / "static" / "example.json").read_text(encoding="utf-8")
)


def codes(sc: skidpc.Scenario) -> list[str]:
    return [d.code for d in plausibility_warnings(sc)]


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.name)
def test_the_examples_are_plausible(path: Path) -> None:
    if "unit" in path.stem:
        pytest.skip("a sale-unit file, not a scenario")
    assert plausibility_warnings(skidpc.load(path)) == []


@pytest.mark.parametrize("name", sorted(load_catalogue()))
def test_every_catalogue_machine_is_plausible(name: str) -> None:
    m = load_catalogue()[name]
    raw = tomllib.loads(scenario_template(m.kind, "us"))
    raw["vehicle"] = dict(m.vehicle)
    raw["operation"].update(m.operation)
    assert plausibility_warnings(skidpc.load(raw)) == []


def test_us_numbers_in_an_si_file_ask_did_you_mean() -> None:
    # the slip: units = "si" with 20 (psi) tires and a 150 (psi) cone index
    sc = skidpc.load(EXAMPLES / "cable_skidder_si.toml").replace(
        {"vehicle.tires.front_inflation": 20, "segment[1].cone_index": 150}
    )
    found = plausibility_warnings(sc)
    assert [d.code for d in found] == ["implausible_value", "implausible_value"]
    tire, cone = found
    assert tire.segment is None and cone.segment == 1
    assert tire.message.startswith("vehicle.tires.front_inflation = 20 kPa")
    assert "70 to 550 kPa" in tire.message
    assert 'did you mean units = "us"?' in tire.message and "20 psi is plausible" in tire.message
    assert (
        cone.message.startswith("segment[1].cone_index = 150 kPa")
        and "did you mean" in cone.message
    )
    assert all(d.severity == "warning" for d in found)


def test_si_numbers_in_a_us_file_ask_did_you_mean() -> None:
    sc = skidpc.load(EXAMPLE).replace({"vehicle.tires.rear_inflation": 150})
    (d,) = plausibility_warnings(sc)
    assert "rear_inflation = 150 psi" in d.message and 'units = "si"' in d.message


def test_a_value_implausible_in_both_systems_names_the_range_only() -> None:
    sc = skidpc.load(EXAMPLE).replace({"operation.terminal_time": 400})
    (d,) = plausibility_warnings(sc)
    assert (
        d.message == "operation.terminal_time = 400 min is outside the plausible range 2 to 90 min"
    )
    assert "did you mean" not in d.message


def test_zero_meaning_the_default_is_not_flagged() -> None:
    sc = skidpc.load(EXAMPLE).replace({"vehicle.min_speed": 0, "vehicle.max_speed": 0})
    assert plausibility_warnings(sc) == []


def test_a_forwarder_dragging_logs_with_an_arch() -> None:
    raw = tomllib.loads(scenario_template("forwarder", "us"))
    raw["operation"].update({"suspension": "dragged", "arch": True})
    found = plausibility_warnings(skidpc.load(raw))
    assert [d.code for d in found] == ["implausible_combination"] * 2
    assert "forwarder carries its load" in found[0].message
    assert "operation.arch" in found[1].message


def test_a_skidder_carrying_its_whole_load_and_swapped_log_weights() -> None:
    sc = skidpc.load(EXAMPLE).replace(
        {"operation.suspension": "full", "operation.weight_per_ccf": 13000}
    )
    messages = [d.message for d in plausibility_warnings(sc)]
    assert any("skids its logs" in m for m in messages)
    assert any("weight_per_ccf is not below" in m for m in messages)


def test_every_range_is_declared_once_for_a_known_field_and_is_ordered() -> None:
    for (section, name), rng in PLAUSIBLE.items():
        assert (section, name) in FIELD_QUANTITIES or name == "ply_rating", (section, name)
        for system in ("us", "si"):
            low, high = rng.bounds(system)
            assert low < high, (section, name)


def test_si_ranges_are_near_the_us_ranges_converted() -> None:
    # round numbers in each system, within a factor 1.6 of the other system's converted
    for (section, name), rng in PLAUSIBLE.items():
        kind = FIELD_QUANTITIES.get((section, name))
        if rng.si is None or kind is None:
            continue
        for us, si in zip(rng.us, rng.si, strict=True):
            if us == 0:
                assert si == 0
                continue
            ratio = si / input_from_us(us, kind, "si")
            assert 1 / 1.6 < ratio < 1.6, (section, name, us, si)


@pytest.mark.parametrize("kind", sorted(KIND_MODELS))
@pytest.mark.parametrize("units", ["us", "si"])
def test_every_template_is_plausible(kind: str, units: str) -> None:
    assert codes(skidpc.load(tomllib.loads(scenario_template(kind, units)))) == []


def test_with_plausibility_appends_the_warnings_to_a_result() -> None:
    from skidpc.plausibility import with_plausibility

    sc = skidpc.load(EXAMPLES / "cable_skidder_si.toml").replace(
        {"vehicle.tires.front_inflation": 20}
    )
    out = with_plausibility(skidpc.run(sc), sc)
    assert [d.code for d in out.diagnostics].count("implausible_value") == 1
    assert with_plausibility(out, sc) == out  # idempotent
    clean = skidpc.load(EXAMPLES / "cable_skidder.toml")
    assert with_plausibility(skidpc.run(clean), clean) == skidpc.run(clean)


def test_us_numbers_in_an_si_file_get_one_verdict_naming_the_fields() -> None:
    raw = tomllib.loads((EXAMPLES / "cable_skidder.toml").read_text())
    raw["units"] = "si"
    found = plausibility_warnings(skidpc.load(raw))
    assert [d.code for d in found] == ["units_mismatch"]  # not ten implausible_value
    (d,) = found
    assert d.message.startswith('this file\'s numbers look like US units although units = "si"')
    for name in ("vehicle.tires.front_inflation", "segment[1].cone_index", "vehicle.wheelbase"):
        assert name in d.message
    assert d.suggestion is not None and 'set units = "us"' in d.suggestion


def test_si_numbers_in_a_us_file_and_in_a_file_without_units() -> None:
    raw = tomllib.loads(scenario_template("forwarder", "si"))
    raw["units"] = "us"
    (d,) = plausibility_warnings(skidpc.load(raw))
    assert d.code == "units_mismatch"
    assert 'look like SI units although units = "us"' in d.message
    del raw["units"]
    (d,) = plausibility_warnings(skidpc.load(raw))
    assert "look like SI units although the file gives no units (so US units)" in d.message
    # the SI template's round values (a cone index of 1000 kPa, a plausible number of psi
    # too) are told by the fields that are plausible only in SI
    assert "vehicle.tires.front_inflation" in d.message and "operation.log_length" in d.message


def test_a_few_slips_in_a_plausible_file_keep_their_own_warnings() -> None:
    # two US numbers among many SI ones: no verdict, a warning each (the test above)
    sc = skidpc.load(EXAMPLES / "cable_skidder_si.toml").replace(
        {"vehicle.tires.front_inflation": 20, "segment[1].cone_index": 150}
    )
    assert codes(sc) == ["implausible_value", "implausible_value"]


def test_validate_strict_exits_1_on_a_warning(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from skidpc.cli import app

    raw = tomllib.loads((EXAMPLES / "cable_skidder.toml").read_text())
    raw["units"] = "si"
    import tomli_w

    bad = tmp_path / "bad.toml"
    bad.write_text(tomli_w.dumps(raw))
    runner = CliRunner()
    assert runner.invoke(app, ["validate", str(bad)]).exit_code == 0
    r = runner.invoke(app, ["validate", "--strict", str(bad)])
    assert r.exit_code == 1 and "look like US units" in r.output
    clean = str(EXAMPLES / "cable_skidder.toml")
    assert runner.invoke(app, ["validate", "--strict", clean]).exit_code == 0


def test_segment_findings_come_in_the_order_of_segments_and_their_fields() -> None:
    """The segments are checked a field at a time (70,000 numbers on 10,000 segments);
    the warnings still come segment by segment, each segment's in its fields' order
    (distance before cone_index), whatever order the fields were checked in."""
    data = tomllib.loads((EXAMPLES / "cable_skidder.toml").read_text())
    data["segment"][0]["slope"] = 70
    data["segment"][1]["cone_index"] = 5
    data["segment"][1]["distance"] = 9000
    data["segment"][2]["max_rut_depth"] = 40
    found = [w.message.split(" = ")[0] for w in plausibility_warnings(skidpc.load(data))]
    assert found == [
        "segment[1].slope",
        "segment[2].distance",
        "segment[2].cone_index",
        "segment[3].max_rut_depth",
    ]


def test_segment_columns_of_mixed_data_are_read_as_numbers_only() -> None:
    # The segments' check reads each field's column as an array: a NaN is outside every
    # range (as `low <= v <= high` is false), True and text are not numbers, 0 is a
    # plausible slope, and cone index 50 is plausible in US units (30-1,000 psi) only
    # (SI 200-7,000 kPa), so it counts once towards "numbers plausible only in US units".
    from skidpc.plausibility import _segment_findings

    segments = [
        {"slope": float("nan")},
        {"slope": 80},
        {"slope": True},
        {"slope": "x"},
        {"slope": 0},
        {"cone_index": 50},
    ]
    found, us_only = _segment_findings(segments, "us", "si")
    assert [(f.path, f.segment) for f in found] == [
        ("segment[1].slope", 1),
        ("segment[2].slope", 2),
    ]
    assert math.isnan(found[0].value) and found[1].value == 80.0
    assert us_only == 1


def test_a_refused_file_in_the_other_units_gets_the_verdict_too() -> None:
    """The SI example read as US units (its ``units`` line changed, or deleted) trips the
    arch rule: a 12.192 "ft" log is too short for a 152.4 "in" hitch. The refusal keeps
    its problem (said at both fields of the rule, the log length and the hitch height) and
    adds the units verdict as a note, naming the fields plausible only in SI units (152.4
    cm hitch, inside 25-380, but not inside 10-150 in)."""
    text = (EXAMPLES / "cable_skidder_si.toml").read_text()
    as_us = tomllib.loads(text.replace('units = "si"', 'units = "us"'))
    without = tomllib.loads(text.replace('units = "si"', ""))
    for raw, said in (
        (as_us, 'although units = "us"'),
        (without, "although the file gives no units (so US units)"),
    ):
        with pytest.raises(skidpc.ScenarioError) as refused:
            skidpc.load(raw)
        exc = refused.value
        assert exc.count == 2
        assert exc.problems[0].startswith("operation.log_length (12.192) is too short")
        assert exc.problems[1].startswith("vehicle.hitch_height (152.4) is too high")
        (note,) = exc.notes
        assert exc.problems == [*exc.problems[:2], note]
        assert note.startswith(f"note: this file's numbers look like SI units {said}: ")
        assert "vehicle.hitch_height" in note and 'set units = "si"' in note
        assert exc.report().splitlines()[0].endswith("(2 problems)")  # the note not counted


def test_a_refusal_in_its_own_units_has_no_note_and_odd_data_is_passed_over() -> None:
    from skidpc.scenario.plausible import refusal_note

    raw = tomllib.loads((EXAMPLES / "cable_skidder.toml").read_text())
    raw["operation"]["log_length"] = 1.0  # the US file's own rule refusal, no verdict
    with pytest.raises(skidpc.ScenarioError) as refused:
        skidpc.load(raw)
    assert refused.value.notes == []
    assert all(not p.startswith("note:") for p in refused.value.problems)
    for odd in (
        None,
        [],
        {"units": "metric"},
        {"vehicle": "x", "operation": [1], "segment": {"a": 1}},
        {"vehicle": {"hitch_height": 10**400, "gears": [1, {"speed": float("nan")}]}},
        {"segment": [None, {"distance": True}, {"cone_index": "soft"}]},
    ):
        assert refusal_note(odd) is None
