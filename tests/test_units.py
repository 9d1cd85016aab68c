"""Unit conversion at the boundary, both ways."""

from __future__ import annotations

import copy
import math
from typing import Any

import pytest

import skidpc
from skidpc import units
from skidpc.analysis import run
from skidpc.scenario import validate_scenario
from skidpc.units import input_from_us, input_to_us, output_factor

from .conftest import EXAMPLES, ROOT


@pytest.mark.parametrize(
    ("kind", "si", "us"),
    [
        ("weight", 1.0, 1 / 0.45359237),  # 1 kg = 2.20462 lb
        ("machine_length", 2.54, 1.0),  # 2.54 cm = 1 in
        ("area", 2.54**2, 1.0),
        ("trail_length", 0.3048, 1.0),  # 0.3048 m = 1 ft
        ("pressure", 6.89475729317, 1.0),  # 6.894757 kPa = 1 psi
        ("power", 0.745699872, 1.0),  # 0.7457 kW = 1 hp
        ("speed", 1.609344, 1.0),  # 1.609344 km/h = 1 mph
        ("slash", 1.0, 0.1 * 4046.8564224 / 907.18474),  # 1 t/ha = 0.446090 tons/acre
    ],
)
def test_input_conversion_both_ways(kind: str, si: float, us: float) -> None:
    assert input_to_us(si, kind, "si") == pytest.approx(us, rel=1e-9)
    assert input_from_us(us, kind, "si") == pytest.approx(si, rel=1e-9)
    assert input_to_us(si, kind, "us") == si  # US input is used as is


def test_output_factors() -> None:
    assert output_factor("force", "si") == pytest.approx(4.44822161526 / 1000, rel=1e-10)
    assert output_factor("pressure", "si") == pytest.approx(6.89475729317, rel=1e-10)
    assert output_factor("speed", "si") == pytest.approx(1.609344, rel=1e-12)
    assert output_factor("mass", "si") == pytest.approx(0.45359237, rel=1e-12)
    assert output_factor("force", "us") == 1.0


SI_FIELDS: dict[tuple[str, ...], str] = {
    ("vehicle", "weight"): "weight",
    ("vehicle", "engine_power"): "power",
    ("vehicle", "cg_x"): "machine_length",
    ("vehicle", "cg_height"): "machine_length",
    ("vehicle", "hitch_x"): "machine_length",
    ("vehicle", "hitch_height"): "machine_length",
    ("vehicle", "min_speed"): "speed",
    ("vehicle", "max_speed"): "speed",
    ("vehicle", "wheelbase"): "machine_length",
    ("vehicle", "tires", "diameter"): "machine_length",
    ("vehicle", "tires", "width"): "machine_length",
    ("vehicle", "tires", "rim_diameter"): "machine_length",
    ("vehicle", "tires", "front_inflation"): "pressure",
    ("vehicle", "tires", "rear_inflation"): "pressure",
    ("operation", "turn_weight"): "weight",
    ("operation", "log_length"): "trail_length",
    ("operation", "weight_per_mbf"): "weight",
    ("operation", "weight_per_ccf"): "weight",
}
SEGMENT_FIELDS = {
    "distance": "trail_length",
    "cone_index": "pressure",
    "slash": "slash",
    "max_rut_depth": "machine_length",
}


def to_si(raw: dict[str, Any]) -> dict[str, Any]:
    """The same scenario written in SI (converted here with the test's own factors)."""
    factors = {
        "weight": 0.45359237,
        "machine_length": 2.54,
        "trail_length": 0.3048,
        "pressure": 6.89475729317,
        "power": 0.745699872,
        "speed": 1.609344,
        "slash": 907.18474 / (0.1 * 4046.8564224),
    }
    si = copy.deepcopy(raw)
    si["units"] = "si"
    for path, kind in SI_FIELDS.items():
        table = si
        for key in path[:-1]:
            table = table[key]
        if path[-1] in table:
            table[path[-1]] = table[path[-1]] * factors[kind]
    for seg in si["segment"]:
        for key, kind in SEGMENT_FIELDS.items():
            if key in seg:
                seg[key] = seg[key] * factors[kind]
    return si


def test_si_equals_us(cable_raw: dict[str, Any]) -> None:
    us = run(validate_scenario(cable_raw))
    si = run(validate_scenario(to_si(cable_raw)))
    assert si.units == "si"
    back = si.model_dump()
    for a, b in zip(us.segments, si.segments, strict=True):
        assert b.loaded.speed == pytest.approx(a.loaded.speed * 1.609344, rel=1e-9)
        assert b.loaded.slip == pytest.approx(a.loaded.slip, rel=1e-12)
        assert b.winch_tension == pytest.approx((a.winch_tension or 0) * 4.44822161526e-3, rel=1e-9)
    assert us.summary and si.summary
    assert si.summary.turn_time == pytest.approx(us.summary.turn_time, rel=1e-9)
    assert si.summary.turn_weight == pytest.approx(8000 * 0.45359237, rel=1e-9)
    assert us.rut and si.rut
    for a, b in zip(us.rut, si.rut, strict=True):  # slash in t/ha gives the same ruts
        assert b.passes == a.passes
        assert b.end_rut_depth == pytest.approx(a.end_rut_depth * 2.54, rel=1e-9)
    assert back["units"] == "si"


def test_result_in_si_on_request_from_us_file(cable_raw: dict[str, Any]) -> None:
    us = run(validate_scenario(cable_raw))
    si = run(validate_scenario(cable_raw), "si")
    assert si.segments[0].cone_index == pytest.approx(150 * 6.89475729317, rel=1e-10)
    assert si.segments[0].loaded.front_load == pytest.approx(
        us.segments[0].loaded.front_load * 4.44822161526e-3, rel=1e-9
    )


def test_si_defaults_are_the_us_defaults(cable_raw: dict[str, Any]) -> None:
    # Absent min_speed/max_speed mean 1.5 and 18 mph whatever the file's units (not 1.5 and
    # 18 km/h in an SI file). 18 mph caps the downhill speeds, so they show the default.
    for key in ("min_speed", "max_speed"):
        del cable_raw["vehicle"][key]
    us = run(validate_scenario(cable_raw))
    si = run(validate_scenario(to_si(cable_raw)), "us")
    assert us.segments[0].unloaded.speed == pytest.approx(si.segments[0].unloaded.speed, rel=1e-9)
    assert us.summary and si.summary
    assert si.summary.turn_time == pytest.approx(us.summary.turn_time, rel=1e-9)
    assert max(s.loaded.speed for s in us.segments) <= 18.0


def test_zero_speed_in_si_means_the_mph_default(cable_raw: dict[str, Any]) -> None:
    si_raw = to_si(cable_raw)
    si_raw["vehicle"]["min_speed"] = 0
    si_raw["vehicle"]["max_speed"] = 0
    sc = validate_scenario(si_raw).to_us()
    assert sc.vehicle.effective_min_speed == 1.5 and sc.vehicle.effective_max_speed == 18.0


def test_the_factor_table_is_pints_exactly() -> None:
    # the table spares an SI run pint's import and registry; it must be pint's own numbers
    for (source, target), factor in units.PINT_FACTORS.items():
        assert units.pint_factor(source, target) == factor, (source, target)


def test_every_kind_of_scenario_and_result_unit_has_its_factor_in_the_table() -> None:
    for us, si in units.INPUT_UNITS.values():
        assert (si, us) in units.PINT_FACTORS and (us, si) in units.PINT_FACTORS
    for us, si in units.OUTPUT_UNITS.values():
        assert (us, si) in units.PINT_FACTORS


def test_an_si_run_and_its_json_do_not_import_pint() -> None:
    import subprocess
    import sys

    code = (
        "import sys, skidpc; "
        "skidpc.run(skidpc.load('examples/cable_skidder_si.toml'), 'si').to_json(); "
        "print('pint' in sys.modules)"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    )
    assert done.stdout.strip() == "False"


def test_an_si_scenario_is_converted_to_us_once() -> None:
    """The US form made when an SI file is validated is the one ``to_us`` gives, every
    time (it was made again on each call: twice a run, 0.1 s each for 10,000 segments);
    it is the fresh conversion, and it goes when its scenario goes."""
    import gc

    from skidpc.scenario import validate as validation
    from skidpc.scenario.convert import convert_tree

    sc = skidpc.load(EXAMPLES / "cable_skidder_si.toml")
    us = sc.to_us()
    assert sc.to_us() is us and us.units == "us"
    assert us == validate_scenario(convert_tree(sc.model_dump(), "si"))
    changed = sc.replace({"segment[1].slope": 7.0})  # a new scenario: its own US form
    assert changed.to_us().segment[0].slope == 7.0 and us.segment[0].slope != 7.0
    key = id(sc)
    del sc, us
    gc.collect()
    assert key not in validation._US_FORMS


FINITE = "must be a finite number (not NaN or infinity)"


@pytest.mark.parametrize(
    ("path", "value", "line"),
    [
        # what a conversion past 1.8e308 gives
        (("segment", 0, "slope"), float("inf"), f"segment[1].slope = inf: {FINITE}"),
        (("segment", 0, "cone_index"), float("nan"), f"segment[1].cone_index = nan: {FINITE}"),
        (("vehicle", "weight"), -float("inf"), f"vehicle.weight = -inf: {FINITE}"),
        # an ordinary refusal, worded from pydantic's error
        (
            ("segment", 1, "distance"),
            -5.0,
            "segment[2].distance = -5.0: Input should be greater than 0",
        ),
        # 2**60 = 1152921504606846976, beyond ±2**53: out of range, found by the pre-pass
        (
            ("operation", "turn_weight"),
            2**60,
            "operation.turn_weight = 1152921504606846976: out of range (no field takes a "
            "number this large; integers are taken up to ±2**53 = 9007199254740992)",
        ),
    ],
)
def test_converted_data_is_refused_with_the_same_lines(
    path: tuple[Any, ...], value: Any, line: str
) -> None:
    """The US form of a validated SI scenario skips the pre-pass over every number
    (``converted=True``) and looks for non-finite numbers only when the validator refuses
    the data: a refusal has the line the full check gives (without the pass after the
    validator's refusal, 2**60 would be "Input should be less than or equal to 500000")."""
    from skidpc.scenario import ScenarioError
    from skidpc.scenario import validate as validation

    data = copy.deepcopy(skidpc.load(EXAMPLES / "cable_skidder.toml").model_dump())
    table = data
    for key in path[:-1]:
        table = table[key]
    table[path[-1]] = value
    for converted in (False, True):
        with pytest.raises(ScenarioError) as refused:
            validation._validate(data, "x", converted=converted)
        assert refused.value.problems == [line]


def test_segments_convert_as_each_table_converts() -> None:
    """The segments of a long trail are converted with each field's factor found once:
    the same numbers, bit for bit and of the same types, as field by field; booleans,
    texts and unitless fields unchanged, a NumPy number made a float."""
    import numpy as np

    from skidpc.scenario import convert

    def to_us(value: float, kind: str) -> float:
        return input_to_us(value, kind, "si")

    sc = skidpc.load(EXAMPLES / "cable_skidder_si.toml")
    odd: list[Any] = [
        {"distance": np.float64(3.0), "slope": True, "cone_index": 5, "soil": "clay"},
        *sc.model_dump()["segment"],
    ]
    fast = convert._convert_segments(odd, to_us)
    slow = [convert._convert_table("segment", s, to_us) for s in odd]
    assert fast == slow
    assert [list(map(type, s.values())) for s in fast] == [
        list(map(type, s.values())) for s in slow
    ]
    assert fast[0]["distance"] == 3.0 / 0.3048 and fast[0]["slope"] is True


SI_ROW_SCENARIOS = [
    *(EXAMPLES / f"{k}.toml" for k in ("cable_skidder", "forwarder", "clambunk_skidder")),
    EXAMPLES / "tracked_skidder.toml",
    *sorted((ROOT / "tests" / "cases" / "ext").glob("*.toml")),  # braking, bogie tracks,
]  # rigid logs, the traction models, the maximum-load search, a mobility error


@pytest.mark.parametrize("path", SI_ROW_SCENARIOS, ids=lambda p: p.stem)
def test_rows_made_in_si_are_the_us_rows_converted(path: Any) -> None:
    """``skidpc.run(sc, "si")`` makes the segments' and rut rows in SI units from the
    arrays (each column times its factor); the same numbers, bit for bit, as the US
    result converted table by table (``in_units``), diagnostics and all."""
    sc = skidpc.load(path)
    us = run(sc, "us")
    assert run(sc, "si").to_dict() == us.in_units("si").to_dict()
    assert run(sc, "si").to_json() == us.in_units("si").to_json()


@pytest.mark.parametrize("example", ["cable_skidder", "tracked_skidder", "forwarder"])
def test_rows_that_overflow_in_the_output_units_are_nulled_there(example: str) -> None:
    """The rows are checked in the units they are made in: a factor that overflows every
    row (no real factor does) leaves nulls and a not_finite warning per segment; so does
    one that overflows the rut depths alone (the rut table's column, checked apart)."""
    from skidpc.analysis import evaluate_scenario
    from skidpc.analysis.pipeline import result_of
    from skidpc.units import OUTPUT_UNITS

    sc = skidpc.load(EXAMPLES / f"{example}.toml")
    huge = dict.fromkeys(OUTPUT_UNITS, 1e308)
    result = result_of(evaluate_scenario(sc), factors=huge)
    assert all(s.loaded.speed is None and s.distance is None for s in result.segments)
    assert all(s.loaded.slip is not None for s in result.segments)  # no unit: unscaled
    notes = [d.segment for d in result.diagnostics if d.code == "not_finite"]
    assert notes[: len(sc.segment)] == list(range(1, len(sc.segment) + 1))
    us = result_of(evaluate_scenario(sc))
    long_only = {**dict.fromkeys(OUTPUT_UNITS, 1.0), "machine_length": 1e308}
    ruts = result_of(evaluate_scenario(sc), factors=long_only)
    assert us.rut is not None and ruts.rut is not None
    # depth × 1e308 overflows past 1.797… in, the largest float being 1.797e308
    over = {r.index for r in us.rut if r.end_rut_depth * 1e308 == math.inf}
    assert over and {r.index for r in ruts.rut if r.end_rut_depth is None} == over
    assert over <= {d.segment for d in ruts.diagnostics if d.code == "not_finite"}
    assert all(s.loaded.speed is not None for s in ruts.segments)
