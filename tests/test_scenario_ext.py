"""The Part C scenario fields (extensions.md): accepted in US and SI, refused with their
path, the rigid log's rules, the spec's ext cases, templates and the JSON Schema."""

from __future__ import annotations

import copy
import math
import re
import tomllib
from pathlib import Path
from typing import Any

import pytest

from skidpc.scenario import (
    FIELD_UNITS,
    Scenario,
    ScenarioError,
    load_scenario,
    parse_path,
    rules,
    scenario_json_schema,
    validate_scenario,
)
from skidpc.templates import scenario_template

from .conftest import CASES

EXAMPLES = Path(__file__).parents[1] / "examples"
EXT = CASES / "ext"
EXT_CASES = sorted(EXT.glob("*.toml"))
NEW_KEYS = {"model", "max_load", "brakes", "bogie_tracks"}


def _raw(name: str) -> dict[str, Any]:
    return tomllib.loads((EXAMPLES / name).read_text())


@pytest.fixture(scope="module")
def skidder() -> Scenario:
    return load_scenario(EXAMPLES / "cable_skidder.toml")


@pytest.fixture(scope="module")
def skidder_si() -> Scenario:
    return load_scenario(EXAMPLES / "cable_skidder_si.toml")


def _at(sc: Scenario, path: str) -> Any:
    """The value at ``path`` of ``sc`` (as ``replace`` names it)."""
    fp = parse_path(path)
    table: Any = {
        "": sc,
        "vehicle": sc.vehicle,
        "operation": sc.operation,
        "model": sc.model,
        "max_load": sc.max_load,
    }.get(fp.section)
    if fp.section in ("tires", "brakes", "bogie_tracks"):
        table = getattr(sc.vehicle, fp.section)
    return getattr(table, fp.field)


# ------------------------------------------------------------------ accepted, US and SI
#: (base, path, US value, the same in SI): each new field (C-0 … C-5).
ACCEPTED: list[tuple[str, str, Any, Any]] = [
    ("skidder", "vehicle.tires.front_rated_load", 14000, 6350.29318),
    ("skidder", "vehicle.tires.rear_rated_load", 14000, 6350.29318),
    ("skidder", "vehicle.tires.deflection_ratio", 0.3, 0.3),
    ("skidder", "vehicle.brakes.braked", "rear", "rear"),
    ("skidder", "vehicle.brakes.adhesion", 0.7, 0.7),
    ("skidder", "vehicle.brakes.brake_power", 50, 37.285),
    ("skidder", "operation.stopping_distance", 15, 4.572),
    ("skidder", "operation.reaction_time", 1.2, 1.2),
    ("skidder", "operation.hold_distance", 1.5, 0.4572),
    ("skidder", "operation.log_cg_distance", 16, 4.8768),
    ("skidder", "model.traction", "wismer_luth", "wismer_luth"),
    ("skidder", "model.log", "rigid", "rigid"),
    ("skidder", "max_load.max_slip", 0.3, 0.3),
    ("skidder", "max_load.required_trips", 20, 20),
    ("skidder", "max_load.max_rear_front_ratio", 3.5, 3.5),
    ("skidder", "max_load.max_front_axle_load", 20000, 9071.8474),
    ("skidder", "max_load.max_rear_axle_load", 20000, 9071.8474),
]


@pytest.mark.parametrize(
    ("path", "us", "si"), [a[1:] for a in ACCEPTED], ids=[a[1] for a in ACCEPTED]
)
def test_each_field_accepted_in_us_and_si(
    skidder: Scenario, skidder_si: Scenario, path: str, us: Any, si: Any
) -> None:
    a = skidder.replace({path: us})
    assert _at(a, path) == us
    b = skidder_si.replace({path: si})
    assert _at(b, path) == si
    got = _at(b.to_us(), path)
    if isinstance(us, str):
        assert got == us
    else:
        assert got == pytest.approx(us, rel=1e-6)


def test_si_conversions_exact(skidder_si: Scenario) -> None:
    us = skidder_si.replace(
        {"vehicle.brakes.brake_power": 37.285, "operation.stopping_distance": 4.572}
    ).to_us()
    assert us.vehicle.brakes is not None  # type: ignore[union-attr]
    assert us.vehicle.brakes.brake_power == pytest.approx(50, rel=1e-6)  # type: ignore[union-attr]
    assert us.operation.stopping_distance == pytest.approx(15, rel=1e-12)


@pytest.mark.parametrize("kind", ["forwarder", "clambunk_skidder"])
def test_bogie_tracks_in_us_and_si(kind: str) -> None:
    sc = load_scenario(EXAMPLES / f"{kind}.toml")
    us = sc.replace({"vehicle.bogie_tracks.width": 30, "vehicle.bogie_tracks.contact_length": 70})
    assert us.bogie_tracks is not None and us.bogie_tracks.width == 30
    raw = _raw(f"{kind}.toml")
    raw["vehicle"]["bogie_tracks"] = {"width": 30, "contact_length": 70}
    si = validate_scenario(_to_si(raw))
    back = si.to_us()
    assert back.bogie_tracks is not None
    assert back.bogie_tracks.width == pytest.approx(30, rel=1e-12)
    assert back.bogie_tracks.contact_length == pytest.approx(70, rel=1e-12)
    assert FIELD_UNITS[("bogie_tracks", "width")] == "machine_length"


def _to_si(raw: dict[str, Any]) -> dict[str, Any]:
    """A US scenario's data written in SI (via the schema's own conversion)."""
    from skidpc.scenario import scenario_in_units

    return scenario_in_units(validate_scenario(raw), "si")


def test_file_with_every_field_in_si_round_trips() -> None:
    raw = _raw("cable_skidder.toml")
    raw["vehicle"]["tires"].update(front_rated_load=14000, rear_rated_load=13000)
    raw["vehicle"]["brakes"] = {"braked": "front", "adhesion": 0.5, "brake_power": 50}
    raw["operation"].update(stopping_distance=15, reaction_time=1.0, hold_distance=1.5)
    raw["operation"]["log_cg_distance"] = 16
    raw["model"] = {"traction": "brixius", "log": "rigid"}
    raw["max_load"] = {"max_slip": 0.4, "required_trips": 30, "max_front_axle_load": 20000}
    us = validate_scenario(raw)
    si = validate_scenario(_to_si(raw))
    assert si.units == "si" and _close(si.to_us().model_dump(), us.model_dump())
    assert si.max_load is not None and si.max_load.max_front_axle_load == pytest.approx(
        9071.8474, rel=1e-9
    )


# ------------------------------------------------------------------ refused, with the path
#: (example file, path, value, text the problem line holds): out of range or wrong type.
REFUSED: list[tuple[str, str, Any, str]] = [
    ("cable_skidder", "vehicle.tires.front_rated_load", 0, "greater than 0"),
    ("cable_skidder", "vehicle.tires.rear_rated_load", -5.0, "greater than 0"),
    ("cable_skidder", "vehicle.tires.rear_rated_load", "14000", "wrong type"),
    ("cable_skidder", "vehicle.tires.deflection_ratio", 0, "greater than 0"),
    ("cable_skidder", "vehicle.tires.deflection_ratio", 0.51, "less than or equal to 0.5"),
    ("cable_skidder", "vehicle.tires.deflection_ratio", True, "wrong type"),
    ("cable_skidder", "vehicle.brakes.braked", "middle", "'all', 'rear' or 'front'"),
    ("cable_skidder", "vehicle.brakes.braked", 1, "'all', 'rear' or 'front'"),
    ("cable_skidder", "vehicle.brakes.adhesion", 0.0, "greater than 0"),
    ("cable_skidder", "vehicle.brakes.adhesion", 1.21, "less than or equal to 1.2"),
    ("cable_skidder", "vehicle.brakes.brake_power", -1, "greater than 0"),
    ("cable_skidder", "vehicle.brakes.brake_power", "50", "wrong type"),
    ("cable_skidder", "vehicle.brakes.stopping", 5, "unknown field"),
    ("forwarder", "vehicle.bogie_tracks.width", 0, "greater than 0"),
    ("forwarder", "vehicle.bogie_tracks.contact_length", -70, "greater than 0"),
    ("forwarder", "vehicle.bogie_tracks.width", "wide", "wrong type"),
    ("cable_skidder", "operation.stopping_distance", 0, "greater than 0"),
    ("cable_skidder", "operation.stopping_distance", "15", "wrong type"),
    ("cable_skidder", "operation.reaction_time", -0.1, "greater than or equal to 0"),
    ("cable_skidder", "operation.hold_distance", -1, "greater than or equal to 0"),
    ("cable_skidder", "operation.log_cg_distance", 0, "greater than 0"),
    ("cable_skidder", "model.traction", "bekker", "'ashmore', 'brixius' or 'wismer_luth'"),
    ("cable_skidder", "model.log", "beam", "'whole_tree' or 'rigid'"),
    ("cable_skidder", "model.soil", "x", "unknown field"),
    ("cable_skidder", "max_load.max_slip", 0.56, "less than or equal to 0.55"),
    ("cable_skidder", "max_load.max_slip", 0.0019, "greater than or equal to 0.002"),
    ("cable_skidder", "max_load.max_slip", 0.09, "[0.0911, 0.55]"),
    ("cable_skidder", "max_load.max_slip", "0.3", "wrong type"),
    ("cable_skidder", "max_load.required_trips", 0, "greater than or equal to 1"),
    ("cable_skidder", "max_load.required_trips", 501, "less than or equal to 500"),
    ("cable_skidder", "max_load.required_trips", 2.5, "wrong type"),
    ("cable_skidder", "max_load.max_rear_front_ratio", 1.0, "greater than 1"),
    ("cable_skidder", "max_load.max_front_axle_load", 0, "greater than 0"),
    ("cable_skidder", "max_load.max_rear_axle_load", -1, "greater than 0"),
]


def _problems(raw: dict[str, Any]) -> list[str]:
    with pytest.raises(ScenarioError) as err:
        validate_scenario(raw, "f").to_us()
    return err.value.problems


def _set(raw: dict[str, Any], path: str, value: Any) -> dict[str, Any]:
    raw = copy.deepcopy(raw)
    *tables, field = path.split(".")
    table = raw
    for t in tables:
        table = table.setdefault(t, {})
    table[field] = value
    return raw


@pytest.mark.parametrize(("name", "path", "value", "text"), REFUSED, ids=lambda v: str(v))
def test_each_field_refused_with_its_path(name: str, path: str, value: Any, text: str) -> None:
    raw = _raw(f"{name}.toml")
    if path.startswith("vehicle.bogie_tracks"):
        raw["vehicle"]["bogie_tracks"] = {"width": 30, "contact_length": 70}
    problems = _problems(_set(raw, path, value))
    assert len(problems) == 1, problems
    assert problems[0].startswith(path), problems
    assert text in problems[0], problems


def test_refused_by_replace_too(skidder: Scenario) -> None:
    with pytest.raises(ScenarioError, match=r"vehicle\.brakes\.adhesion = 2\.0: Input should"):
        skidder.replace({"vehicle.brakes.adhesion": 2.0})
    with pytest.raises(ScenarioError, match=r"max_load\.max_slip = 0\.05: with the ashmore"):
        skidder.replace({"max_load.max_slip": 0.05})
    assert skidder.replace({"max_load.max_slip": 0.05, "model.traction": "brixius"})
    # with the traction model given, the rule is said at model.traction too (ashmore's
    # lowest reported slip is 0.0911)
    with pytest.raises(ScenarioError) as refused:
        skidder.replace({"max_load.max_slip": 0.05, "model.traction": "ashmore"})
    assert refused.value.problems == [
        "max_load.max_slip = 0.05: with the ashmore traction model it must be in "
        "[0.0911, 0.55] (the lowest slip the model reports)",
        "model.traction = 'ashmore': its lowest reported slip is 0.0911, above "
        "max_load.max_slip (0.05)",
    ]


#: (example file, data to set, path the line starts with, text it holds): another family.
FAMILY: list[tuple[str, dict[str, Any], str, str]] = [
    ("tracked_skidder", {"model.traction": "ashmore"}, "model.traction", "wheeled machines"),
    ("tracked_skidder", {"model.traction": "brixius"}, "model.traction", "tracked_skidder"),
    ("tracked_skidder", {"vehicle.brakes.braked": "all"}, "vehicle.brakes", "wheeled-machine"),
    (
        "tracked_skidder",
        {"operation.stopping_distance": 15},
        "operation.stopping_distance",
        "wheeled machines",
    ),
    ("tracked_skidder", {"operation.reaction_time": 1}, "operation.reaction_time", "wheeled"),
    (
        "tracked_skidder",
        {"max_load.max_rear_front_ratio": 3},
        "max_load.max_rear_front_ratio",
        "wheeled machines",
    ),
    (
        "tracked_skidder",
        {"max_load.max_front_axle_load": 3},
        "max_load.max_front_axle_load",
        "tracked_skidder",
    ),
    (
        "tracked_skidder",
        {"vehicle.bogie_tracks.width": 30, "vehicle.bogie_tracks.contact_length": 70},
        "vehicle.bogie_tracks",
        "a tracked_skidder has no bogie",
    ),
    (
        "cable_skidder",
        {"vehicle.bogie_tracks.width": 30, "vehicle.bogie_tracks.contact_length": 70},
        "vehicle.bogie_tracks",
        "a rubber_tired_skidder has no bogie",
    ),
    ("tracked_skidder", {"max_load.max_slip": 0.0019}, "max_load.max_slip", "0.002"),
]


@pytest.mark.parametrize(("name", "changes", "path", "text"), FAMILY, ids=lambda v: str(v))
def test_other_family_refused(name: str, changes: dict[str, Any], path: str, text: str) -> None:
    raw = _raw(f"{name}.toml")
    for p, v in changes.items():
        raw = _set(raw, p, v)
    problems = _problems(raw)
    assert len(problems) == 1 and problems[0].startswith(path) and text in problems[0], problems


def test_tracked_takes_the_rigid_log_and_max_load() -> None:
    raw = _raw("tracked_skidder.toml")
    raw["model"] = {"log": "rigid"}
    raw["operation"].update(hold_distance=1.0, log_cg_distance=10.0)
    raw["max_load"] = {"max_slip": 0.002, "required_trips": 10}
    sc = validate_scenario(raw)
    assert sc.traction_model == "ashmore" and sc.log_model_name == "rigid"
    assert sc.wants_max_load and not sc.braking_enabled and sc.brakes is None


def test_required_trips_needs_rut_limits() -> None:
    raw = tomllib.loads((EXT / "maxload_noncontiguous_skidder_us.toml").read_text())
    raw["max_load"]["required_trips"] = 10
    (problem,) = _problems(raw)
    assert problem.startswith("max_load.required_trips = 10") and "max_rut_depth" in problem
    for seg in raw["segment"]:
        seg["max_rut_depth"] = 6
    assert validate_scenario(raw).max_load.required_trips == 10  # type: ignore[union-attr]


def test_bogie_tracks_need_both_fields() -> None:
    raw = _set(_raw("forwarder.toml"), "vehicle.bogie_tracks.width", 30)
    (problem,) = _problems(raw)
    assert problem == "vehicle.bogie_tracks.contact_length: required field is missing"


# ------------------------------------------------------------------ C-4 the rigid log
def _rigid(**operation: Any) -> dict[str, Any]:
    raw = _raw("cable_skidder.toml")  # hitch_height 60 in (H = 5 ft), log_length 40 ft
    raw["model"] = {"log": "rigid"}
    raw["operation"].update(operation)
    return raw


def test_rigid_log_hanging_free_is_refused() -> None:
    problem, at_hitch = _problems(_rigid(log_length=5.0))  # the rule at each of its fields
    assert problem.startswith("operation.log_length = 5.0: with the rigid log model")
    assert 'the log would hang free: use suspension = "full"' in problem
    assert at_hitch == "vehicle.hitch_height = 60.0" + problem.removeprefix(
        "operation.log_length = 5.0"
    )
    lines = _problems(_rigid(hold_distance=35.0, log_cg_distance=36.0))
    assert [line.split(" = ")[0] for line in lines] == [
        "operation.log_length",
        "operation.hold_distance",
        "vehicle.hitch_height",
    ]
    assert all("hang free" in line for line in lines)
    assert validate_scenario(_rigid(hold_distance=34.9, log_cg_distance=36.0))


def test_rigid_log_tipping_is_refused() -> None:
    problem, other = _problems(_rigid(hold_distance=16.0))  # c = 0.4 * 40 = 16 = g
    assert problem.startswith("operation.hold_distance = 16.0")
    assert "the log would tip about the hold point" in problem
    assert "default 0.4·l3·T8" in problem
    # the default centre of gravity comes from the log length: the rule is said there too
    assert other.startswith("operation.log_length = 40.0: with the rigid log model the hold")
    assert "tip about the hold point" in other
    assert validate_scenario(_rigid(hold_distance=23.9, butt_first=False))  # c = 24
    problem, _ = _problems(_rigid(hold_distance=24.0, butt_first=False))
    assert "tip about the hold point" in problem
    problem, other = _problems(_rigid(hold_distance=5.0, log_cg_distance=5.0))
    assert "tip about the hold point" in problem
    assert other.startswith("operation.log_cg_distance = 5.0:") and "tip about" in other


def test_rigid_log_cg_beyond_the_log_is_refused() -> None:
    problem, other = _problems(_rigid(log_cg_distance=40.0))
    assert problem.startswith("operation.log_cg_distance = 40.0: must be less than log_length")
    assert other == (
        "operation.log_length = 40.0: must be more than log_cg_distance (40.0) with the rigid "
        "log model"
    )
    assert validate_scenario(_rigid(log_cg_distance=39.9))


def test_rigid_log_replaces_the_arch_rule() -> None:
    raw = _raw("cable_skidder.toml")
    raw["operation"]["log_length"] = 6.0  # arch: |H| = 4 ft > x = 3.8 ft
    problem, other = _problems(raw)
    assert "arch log model" in problem
    # H = 60 in / 12 - 1 = 4 ft > 0: the hitch is too high for the log, said at the hitch
    assert other.startswith("vehicle.hitch_height (60) is too high for the log length")
    raw["model"] = {"log": "rigid"}
    sc = validate_scenario(raw)
    assert sc.uses_rigid_log_model and not sc.uses_arch_model


def test_rigid_log_rules_do_not_apply_to_carried_logs() -> None:
    sc = validate_scenario(_rigid(suspension="full", log_length=2.0, hold_distance=3.0))
    assert not sc.uses_rigid_log_model and sc.log_model_name == "rigid"


def test_rigid_log_in_si_is_checked_in_feet() -> None:
    raw = _raw("cable_skidder_si.toml")  # hitch 152.4 cm = 5 ft, log 12.192 m = 40 ft
    raw["model"] = {"log": "rigid"}
    raw["operation"]["hold_distance"] = 4.8768  # 16 ft = the default c
    problem, _ = _problems(raw)
    assert problem.startswith("operation.hold_distance = 4.8768") and "4.877 m" in problem
    raw["operation"]["hold_distance"] = 4.87
    assert validate_scenario(raw).to_us().operation.hold_distance == pytest.approx(4.87 / 0.3048)


def test_rigid_rule_functions_are_array_friendly() -> None:
    import numpy as np

    H = np.array([5.0, 5.0, 5.0, 50.0])
    ok = rules.rigid_log_valid(H, 40.0, np.array([0.0, 16.0, 0.0, 0.0]), np.array([16, 16, 40, 16]))
    assert ok.tolist() == [True, False, False, False]
    assert rules.default_log_cg_distance(
        np.array([40.0, 40.0]), np.array([True, False])
    ).tolist() == [
        16.0,
        24.0,
    ]


# ------------------------------------------------------------------ the spec's ext cases
@pytest.mark.parametrize("case", EXT_CASES, ids=[p.stem for p in EXT_CASES])
def test_ext_case_files_validate(case: Path) -> None:
    sc = load_scenario(case)
    sc.to_us()
    assert validate_scenario(sc.model_dump(exclude_none=True)) == sc


def test_ext_cases_are_all_there() -> None:
    if not EXT.is_dir():
        pytest.skip("the spec's ext cases are not beside the checkout")
    assert len(EXT_CASES) == 8


def _close(a: Any, b: Any, path: str = "") -> bool:
    if isinstance(a, dict):
        assert set(a) == set(b), (path, set(a) ^ set(b))
        return all(_close(a[k], b[k], f"{path}.{k}") for k in a if k not in ("units", "title"))
    if isinstance(a, list):
        assert len(a) == len(b), path
        return all(_close(x, y, f"{path}[{i}]") for i, (x, y) in enumerate(zip(a, b, strict=True)))
    if isinstance(a, float | int) and not isinstance(a, bool):
        assert math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12), (path, a, b)
        return True
    assert a == b, (path, a, b)
    return True


def test_si_ext_case_is_the_us_one() -> None:
    si = EXT / "maxload_rear_brakes_skidder_si.toml"
    if not si.exists():
        pytest.skip("the spec's ext cases are not beside the checkout")
    us = load_scenario(EXT / "maxload_rear_brakes_skidder_us.toml")
    assert _close(load_scenario(si).to_us().model_dump(), us.model_dump())


def test_ext_case_properties() -> None:
    if not EXT.is_dir():
        pytest.skip("the spec's ext cases are not beside the checkout")
    bogie = load_scenario(EXT / "bogie_tracks_clambunk_us.toml")
    assert bogie.traction_model == "brixius" and bogie.braking_enabled
    assert bogie.bogie_tracks is not None and bogie.bogie_tracks.contact_length == 70
    assert bogie.brakes is not None and bogie.brakes.braked == "all"
    assert bogie.operation.effective_reaction_time == 1.2 and not bogie.wants_max_load
    rear = load_scenario(EXT / "maxload_rear_brakes_skidder_us.toml")
    assert rear.wants_max_load and rear.max_load is not None and rear.max_load.max_slip == 0.55
    assert rear.brakes is not None and rear.brakes.braked == "rear"
    assert rear.vehicle.tires.front_rated_load == 14000  # type: ignore[union-attr]
    rigid = load_scenario(EXT / "rigid_log_lifts_off_us.toml")
    assert rigid.log_model_name == "rigid" and rigid.uses_rigid_log_model
    assert rigid.operation.effective_hold_distance == 1.5
    assert rigid.operation.effective_log_cg_distance == pytest.approx(4.0)
    wl = load_scenario(EXT / "traction_wismer_luth_forwarder_warn_us.toml")
    assert wl.vehicle.tires.effective_deflection_ratio == 0.30  # type: ignore[union-attr]


# ------------------------------------------------------------------ unchanged without them
@pytest.mark.parametrize("name", sorted(p.name for p in EXAMPLES.glob("*.toml")))
def test_scenarios_without_part_c_dump_as_before(name: str) -> None:
    sc = load_scenario(EXAMPLES / name)
    data = sc.model_dump(exclude_none=True)
    assert not NEW_KEYS & (set(data) | set(data["vehicle"]))
    new_fields = {"stopping_distance", "reaction_time", "hold_distance", "log_cg_distance"}
    assert not new_fields & set(data["operation"])
    tires = data["vehicle"].get("tires", {})
    assert not {"front_rated_load", "rear_rated_load", "deflection_ratio"} & set(tires)
    assert sc.traction_model == "ashmore" and sc.log_model_name == "whole_tree"
    assert not sc.braking_enabled and not sc.wants_max_load
    assert sc.operation.effective_reaction_time == 1.5
    assert sc.operation.effective_hold_distance == 0.0


def test_defaults_of_the_new_tables(skidder: Scenario) -> None:
    sc = skidder.replace({"vehicle.brakes.brake_power": 50, "model.log": "whole_tree"})
    assert sc.brakes is not None and sc.brakes.braked == "all" and sc.brakes.adhesion is None
    assert sc.model is not None and sc.model.traction is None and sc.traction_model == "ashmore"
    assert skidder.brakes is not None and skidder.brakes.brake_power is None  # defaults
    assert skidder.vehicle.tires.effective_deflection_ratio == 0.2  # type: ignore[union-attr]
    ml = skidder.replace({"max_load.required_trips": 5}).max_load
    assert ml is not None and ml.max_slip == 0.55 and ml.required_trips == 5
    empty = validate_scenario({**skidder.model_dump(exclude_none=True), "max_load": {}})
    assert empty.wants_max_load
    assert not skidder.replace({"operation.stopping_distance": None}).braking_enabled


# ------------------------------------------------------------------ paths and replace
def test_new_paths(skidder: Scenario) -> None:
    for path, section, kind in [
        ("vehicle.brakes.brake_power", "brakes", "power"),
        ("vehicle.bogie_tracks.width", "bogie_tracks", "machine_length"),
        ("vehicle.tires.front_rated_load", "tires", "weight"),
        ("model.traction", "model", None),
        ("max_load.max_slip", "max_load", None),
        ("max_load.max_rear_axle_load", "max_load", "weight"),
        ("operation.stopping_distance", "operation", "trail_length"),
        ("operation.reaction_time", "operation", "seconds"),
    ]:
        fp = parse_path(path)
        assert (fp.section, fp.unit_kind) == (section, kind), path
    with pytest.raises(ScenarioError, match="a rubber_tired_skidder has no bogie"):
        parse_path("vehicle.bogie_tracks.width", skidder)
    with pytest.raises(ScenarioError, match="is a table"):
        parse_path("max_load")
    with pytest.raises(ScenarioError, match="did you mean 'traction'"):
        parse_path("model.tracton")
    crawler = load_scenario(EXAMPLES / "tracked_skidder.toml")
    with pytest.raises(ScenarioError, match="takes no brakes table"):
        crawler.replace({"vehicle.brakes.braked": "all"})


def test_replace_creates_and_empties_tables(skidder: Scenario) -> None:
    assert skidder.replace({"max_load.max_slip": None}) == skidder  # no table is created
    sc = skidder.replace({"max_load.max_slip": 0.3, "vehicle.brakes.braked": "rear"})
    assert sc.wants_max_load and sc.brakes is not None and sc.brakes.braked == "rear"
    emptied = sc.replace({"max_load.max_slip": None})
    assert emptied.max_load is not None and emptied.max_load.max_slip == 0.55


# ------------------------------------------------------------------ schema and templates
def test_json_schema_shows_the_units() -> None:
    defs = scenario_json_schema()["$defs"]
    assert defs["Brakes"]["properties"]["brake_power"]["x-unit"] == "power"
    assert defs["BogieTracks"]["properties"]["width"]["x-unit"] == "machine_length"
    assert defs["Tires"]["properties"]["front_rated_load"]["x-unit"] == "weight"
    assert defs["Operation"]["properties"]["stopping_distance"]["x-unit"] == "trail_length"
    assert defs["Operation"]["properties"]["reaction_time"]["description"].endswith("[s]")
    assert defs["MaxLoad"]["properties"]["max_front_axle_load"]["x-unit"] == "weight"
    assert "bogie_tracks" in defs["Forwarder"]["properties"]
    assert "bogie_tracks" not in defs["RubberTiredSkidder"]["properties"]
    assert "brakes" not in defs["TrackedSkidder"]["properties"]
    traction = str(defs["ModelOptions"]["properties"]["traction"])
    assert "brixius" in traction and "wismer_luth" in traction


_COMMENTED = re.compile(r"^# (?=[a-z_]+ = |\[)", re.MULTILINE)


@pytest.mark.parametrize("units", ["us", "si"])
@pytest.mark.parametrize(
    "kind", ["rubber_tired_skidder", "forwarder", "clambunk_skidder", "tracked_skidder"]
)
def test_templates_show_part_c_and_uncomment_to_a_valid_scenario(kind: str, units: str) -> None:
    text = scenario_template(kind, units)  # type: ignore[arg-type]
    # the allowed values in plain words (issue 12's templates)
    assert '"whole_tree" or "rigid"' in text and "# [max_load]" in text
    if kind != "tracked_skidder":
        assert '"ashmore", "brixius" or "wismer_luth"' in text
        assert '"all", "rear" or "front"' in text
        assert ("# in hp" if units == "us" else "# in kW") in text
        assert "# stopping_distance = " in text
    assert ("# [vehicle.bogie_tracks]" in text) == (kind in ("forwarder", "clambunk_skidder"))
    everything = validate_scenario(tomllib.loads(_COMMENTED.sub("", text)))
    assert everything.wants_max_load and everything.model is not None
    if kind != "tracked_skidder":
        assert everything.braking_enabled
        us = everything.to_us()
        # 50 hp; the SI template writes round values (37 kW = 49.6 hp)
        tolerance = 1e-3 if units == "us" else 0.02
        assert us.brakes is not None
        assert us.brakes.brake_power == pytest.approx(50, rel=tolerance)
    assert validate_scenario(tomllib.loads(text)).model is None


# ------------------------------------------------------- a rule said at each of its fields
def test_speeds_out_of_order_are_said_at_both_fields() -> None:
    raw = _set(_set(_raw("cable_skidder.toml"), "vehicle.min_speed", 3), "vehicle.max_speed", 1)
    defaults = "after the defaults (absent or 0 means the default)"
    assert _problems(raw) == [
        f"vehicle.min_speed: min_speed (3) must be below vehicle.max_speed (1) {defaults}",
        f"vehicle.max_speed: max_speed (1) must be above vehicle.min_speed (3) {defaults}",
    ]


def test_dragged_logs_without_a_length_are_said_at_the_suspension_given() -> None:
    raw = _raw("forwarder.toml")  # a forwarder carries its logs: suspension "full" by default
    del raw["operation"]["log_length"]
    assert validate_scenario(raw).suspension == "full"
    raw["operation"]["suspension"] = "dragged"
    assert _problems(raw) == [
        "operation.log_length: required when the logs are dragged",
        "operation.suspension = 'dragged': needs operation.log_length",
    ]
    skidder = _raw("cable_skidder.toml")  # a skidder drags by default: without its
    del skidder["operation"]["log_length"]  # suspension line, nothing is said there
    del skidder["operation"]["suspension"]
    assert _problems(skidder) == ["operation.log_length: required when the logs are dragged"]
