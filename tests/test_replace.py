"""Scenario.replace, field paths, model_copy and the SI → US validation."""

from __future__ import annotations

import copy
import json
import random
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from skidpc.scenario import (
    FIELD_QUANTITIES,
    FIELD_UNITS,
    FieldPath,
    Scenario,
    ScenarioError,
    load_scenario,
    parse_path,
    parse_text,
    scenario_json_schema,
    validate_scenario,
)
from skidpc.units import INPUT_UNITS, UNIT_LABELS

from .conftest import CASES

EXAMPLES = Path(__file__).parents[1] / "examples"
#: The examples and the Part C worked cases (every new table and field).
FILES = sorted(EXAMPLES.glob("*.toml")) + sorted((CASES / "ext").glob("*.toml"))


@pytest.fixture
def skidder() -> Scenario:
    return load_scenario(EXAMPLES / "cable_skidder.toml")


@pytest.fixture
def crawler() -> Scenario:
    return load_scenario(EXAMPLES / "tracked_skidder.toml")


def _file_problems(tmp_path: Path, sc: Scenario, section: str, key: str, value: Any) -> list[str]:
    """The problems a JSON file with ``value`` at ``section.key`` gives."""
    data = sc.model_dump(exclude_none=True)
    data[section][key] = value
    path = tmp_path / "s.json"
    path.write_text(json.dumps(data))
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    return err.value.problems


@pytest.mark.parametrize("file", FILES, ids=lambda p: p.stem)
def test_dump_revalidates_to_the_same_scenario(file: Path) -> None:
    sc = load_scenario(file)
    assert validate_scenario(sc.model_dump(exclude_none=True)) == sc
    assert sc.replace({}) == sc


def test_replace_sets_values_in_the_scenarios_units(skidder: Scenario) -> None:
    new = skidder.replace(
        {
            "title": "variant",
            "operation.turn_weight": np.float64(9000),
            "vehicle.weight": 25000,
            "vehicle.tires.diameter": 66.0,
            "segment[2].cone_index": np.int64(90),
            "operation.arch": np.bool_(True),
        }
    )
    assert new.title == "variant" and new.units == skidder.units
    assert new.operation.turn_weight == 9000.0 and type(new.operation.turn_weight) is float
    assert new.vehicle.weight == 25000
    assert new.vehicle.tires.diameter == 66.0  # type: ignore[union-attr]
    assert [s.cone_index for s in new.segment] == [
        skidder.segment[0].cone_index,
        90,
        *[s.cone_index for s in skidder.segment[2:]],
    ]
    every = skidder.replace({"segment[*].cone_index": 80.0})
    assert all(s.cone_index == 80.0 for s in every.segment)
    assert skidder.replace({"vehicle.min_speed": None}).vehicle.min_speed is None


def test_replace_gears_from_one(crawler: Scenario) -> None:
    speeds = [g.speed for g in crawler.vehicle.gears]  # type: ignore[union-attr]
    new = crawler.replace({"vehicle.gears[2].speed": (speeds[0] + speeds[1]) / 2})
    assert new.vehicle.gears[1].speed == (speeds[0] + speeds[1]) / 2  # type: ignore[union-attr]
    assert crawler.replace({"vehicle.track_rollers": np.float64(3.0)}).vehicle.track_rollers == 3  # type: ignore[union-attr]


def test_bad_value_gives_the_files_line(tmp_path: Path, skidder: Scenario) -> None:
    with pytest.raises(ScenarioError) as err:
        skidder.replace({"operation.turn_weight": -5})
    assert err.value.problems == [
        "operation.turn_weight = -5: Input should be greater than or equal to 0"
    ]
    assert err.value.problems == _file_problems(tmp_path, skidder, "operation", "turn_weight", -5)
    with pytest.raises(ScenarioError) as err:
        skidder.replace({"segment[3].cone_index": -1})
    assert err.value.problems == ["segment[3].cone_index = -1: Input should be greater than 0"]
    for value in (True, "heavy", 1e400):
        with pytest.raises(ScenarioError) as err:
            skidder.replace({"operation.turn_weight": value})
        if value != 1e400:
            assert err.value.problems == _file_problems(
                tmp_path, skidder, "operation", "turn_weight", value
            )


@pytest.mark.parametrize(
    ("path", "words"),
    [
        ("vehicle.wieght", "did you mean 'weight'"),
        ("operaton.turn_weight", "did you mean 'operation'"),
        ("operation.turn_wieght", "did you mean 'turn_weight'"),
        ("segment[4].cone_index", "out of range; the scenario has 3 segments"),
        ("segment[0].cone_index", "counted from 1"),
        ("segment.cone_index", "segment[1]"),
        ("vehicle.gears[1].speed", "has no gears"),
        ("vehicle.track_rollers", "does not take this field"),
        ("vehicle.tires", "is a table"),
        ("units", "cannot be replaced"),
        ("vehicle.kind", "cannot be replaced"),
        ("vehicle..weight", "not a field path"),
        ("vehicle.tires[1].diameter", "is not a list"),
        ("segment[1].slope[2]", "is not a list"),
    ],
)
def test_bad_paths_name_the_path(skidder: Scenario, path: str, words: str) -> None:
    with pytest.raises(ScenarioError) as err:
        skidder.replace({path: 1.0})
    (line,) = err.value.problems
    assert line.startswith(f"{path}: ") and words in line


def test_parse_path() -> None:
    assert parse_path("vehicle.gears[2].speed") == FieldPath(
        "vehicle.gears[2].speed", "gears", "speed", 1, "speed"
    )
    assert parse_path("segment[*].cone_index") == FieldPath(
        "segment[*].cone_index", "segment", "cone_index", "*", "pressure"
    )
    assert parse_path("vehicle.tires.diameter").section == "tires"
    assert parse_path("title") == FieldPath("title", "", "title", None, None)
    assert parse_path("operation.delay").unit_kind is None  # %: not converted
    assert parse_path("vehicle.weight").unit_kind == "weight"
    with pytest.raises(ScenarioError, match="did you mean 'cone_index'"):
        parse_path("segment[1].cone_indx")


def test_model_copy_validates(skidder: Scenario) -> None:
    with pytest.raises(ScenarioError, match=r"operation.turn_weight = -5"):
        skidder.model_copy(
            update={"operation": {**skidder.operation.model_dump(), "turn_weight": -5}}
        )
    with pytest.raises(ScenarioError, match=r"turn_weight = -5"):
        skidder.operation.model_copy(update={"turn_weight": -5})
    assert skidder.model_copy(update={"title": "t"}).title == "t"
    assert skidder.model_copy() == skidder


def test_si_value_invalid_in_us_units_is_a_scenario_error() -> None:
    si = load_scenario(EXAMPLES / "cable_skidder_si.toml")
    with pytest.raises(ScenarioError) as err:
        si.replace({"vehicle.weight": 300_000})  # within 500,000 kg, not 500,000 lb
    [line] = err.value.problems
    assert line.startswith("vehicle.weight = 661386.")
    assert line.endswith(
        ": Input should be less than or equal to 500000 (once converted to US units)"
    )
    bad = Scenario.model_validate(
        {
            **si.model_dump(exclude_none=True),
            "vehicle": {**si.vehicle.model_dump(), "weight": 300_000},
        }
    )
    with pytest.raises(ScenarioError, match=r"vehicle\.weight"):
        bad.to_us()


def test_each_unit_declared_once() -> None:
    assert set(FIELD_UNITS.values()) <= set(INPUT_UNITS)
    assert set(FIELD_QUANTITIES.values()) <= set(UNIT_LABELS)
    assert FIELD_QUANTITIES[("operation", "operating_cost")] == "cost"
    assert FIELD_QUANTITIES[("operation", "terminal_time")] == "time"
    schema = scenario_json_schema()["$defs"]
    weight = schema["RubberTiredSkidder"]["properties"]["weight"]
    assert weight["x-unit"] == "weight" and weight["description"].endswith("[lb | kg]")
    assert schema["Operation"]["properties"]["operating_cost"]["description"].endswith("[$/hr]")
    for (section, field), kind in FIELD_QUANTITIES.items():
        model = {
            "tires": "Tires",
            "brakes": "Brakes",
            "bogie_tracks": "BogieTracks",
            "gears": "Gear",
            "operation": "Operation",
            "segment": "Segment",
            "model": "ModelOptions",
            "max_load": "MaxLoad",
        }
        name = model.get(section, "TrackedSkidder")
        props = schema[name]["properties"]
        if field not in props:
            props = schema["RubberTiredSkidder"]["properties"]
        assert props[field]["x-unit"] == kind


# ------------------------------------------------------------------ only ScenarioError
_WEIRD: list[Any] = [
    None, [], {}, "x", True, 0, -1, -0.0, 1e308, -1e308, 5e-324, float("nan"),
    float("inf"), 10**400, [1, 2], {"a": 1}, "rigid", "full", "si", "forwarder", 100.0001,
    "brixius", "rear", "whole_tree", 0.0911, 0.55, 500,
]  # fmt: skip


def _mutated(rng: random.Random, data: Any) -> Any:
    data = copy.deepcopy(data)
    for _ in range(rng.randint(1, 4)):
        spots: list[tuple[Any, Any]] = []
        stack = [data]
        while stack:
            node = stack.pop()
            keys = list(node) if isinstance(node, dict) else range(len(node))
            for k in keys:
                spots.append((node, k))
                if isinstance(node[k], dict | list):
                    stack.append(node[k])
        node, key = rng.choice(spots)
        if isinstance(node[key], float) and rng.random() < 0.3:
            node[key] *= rng.choice([-1.0, 0.0, 1e300, 1e-300, 2.54, 0.3937])
        elif isinstance(node, dict) and rng.random() < 0.2:
            del node[key]
        else:
            node[key] = copy.deepcopy(rng.choice(_WEIRD))
    return data


@pytest.mark.parametrize("file", FILES, ids=lambda p: p.stem)
def test_mutated_files_raise_only_scenario_errors_with_paths(file: Path) -> None:
    raw = tomllib.loads(file.read_text())
    rng = random.Random(file.name)
    for _ in range(300):
        data = _mutated(rng, raw)
        try:
            validate_scenario(data, "f").to_us()
        except ScenarioError as err:
            assert err.problems and all(p and not p.startswith(":") for p in err.problems)


def test_deep_or_unreadable_input_is_a_scenario_error(tmp_path: Path) -> None:
    deep: Any = []
    for _ in range(100_000):
        deep = [deep]
    with pytest.raises(ScenarioError, match="nested too deeply"):
        validate_scenario({"vehicle": {}, "operation": {}, "segment": deep})
    # the parser gives up; the brackets say where the text goes deeper than 32 levels
    with pytest.raises(ScenarioError, match=r"^scenario: scenario\[1\]\[1\].*nested more than 32"):
        parse_text("[" * 100_000, "json")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        parse_text("a = [", "toml")
