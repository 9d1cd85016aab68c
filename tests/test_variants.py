"""invalid_variants agrees row by row with Scenario.replace raising (random variants)."""

from __future__ import annotations

import zlib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from skidpc.scenario import (
    BOGIE_KINDS,
    Scenario,
    ScenarioError,
    invalid_variants,
    load_scenario,
)
from skidpc.scenario.paths import field_model, field_spec, parse_path

from .conftest import CASES

EXAMPLES = sorted((Path(__file__).parents[1] / "examples").glob("*.toml"))
#: The Part C worked cases (brakes, bogie tracks, [max_load], the rigid log, [model]).
EXT_CASES = sorted((CASES / "ext").glob("*.toml"))
ROWS = 300

WHEELED_PATHS = [
    "vehicle.weight",
    "vehicle.hitch_height",
    "vehicle.min_speed",
    "vehicle.max_speed",
    "vehicle.driveline_efficiency",
    "vehicle.tires.diameter",
    "vehicle.tires.rim_diameter",
    "operation.turn_weight",
    "operation.log_length",
    "operation.delay",
    "operation.workpace",
    "operation.arch",
    "operation.suspension",
    "segment[*].cone_index",
    "segment[1].slope",
    "segment[*].soil",
    "segment[2].max_rut_depth",
    "title",
    # Part C
    "vehicle.tires.front_rated_load",
    "vehicle.tires.deflection_ratio",
    "vehicle.brakes.braked",
    "vehicle.brakes.adhesion",
    "vehicle.brakes.brake_power",
    "operation.stopping_distance",
    "operation.reaction_time",
    "operation.hold_distance",
    "operation.log_cg_distance",
    "operation.butt_first",
    "model.traction",
    "model.log",
    "max_load.max_slip",
    "max_load.required_trips",
    "max_load.max_rear_front_ratio",
    "max_load.max_front_axle_load",
]
BOGIE_PATHS = ["vehicle.bogie_tracks.width", "vehicle.bogie_tracks.contact_length"]
TRACKED_PATHS = [
    "vehicle.track_rollers",
    "vehicle.road_wheels",
    "vehicle.track_type",
    "vehicle.gears[1].speed",
    "vehicle.gears[2].speed",
    "vehicle.gears[*].drawbar_pull",
    "vehicle.gears[2].drawbar_pull",
    "vehicle.road_wheel_diameter",
    "vehicle.hitch_height",
    "vehicle.min_speed",
    "vehicle.powershift",
    "operation.log_length",
    "operation.arch",
    "operation.suspension",
    "segment[*].cone_index",
    "segment[1].slash",
    # Part C: the rigid log and [max_load] apply; traction, braking and axle limits are
    # refused on a tracked machine
    "model.log",
    "model.traction",
    "operation.hold_distance",
    "operation.log_cg_distance",
    "operation.stopping_distance",
    "max_load.max_slip",
    "max_load.required_trips",
    "max_load.max_rear_axle_load",
]
#: Typical values of optional fields a base may lack (their columns are drawn around it).
TYPICAL = {
    "deflection_ratio": 0.2,
    "adhesion": 0.6,
    "reaction_time": 1.5,
    "hold_distance": 3.0,
    "log_cg_distance": 12.0,
    "max_slip": 0.2,
    "required_trips": 20,
    "max_rear_front_ratio": 2.5,
    "width": 30.0,
    "contact_length": 70.0,
    "max_rut_depth": 6.0,
}


def _base_value(sc: Scenario, path: str) -> Any:
    data: Any = sc.model_dump()
    fp = parse_path(path)
    i = 0 if fp.index in (None, "*") else fp.index
    where: list[Any] = {
        "": [],
        "vehicle": ["vehicle"],
        "tires": ["vehicle", "tires"],
        "brakes": ["vehicle", "brakes"],
        "bogie_tracks": ["vehicle", "bogie_tracks"],
        "gears": ["vehicle", "gears", i],
        "operation": ["operation"],
        "segment": ["segment", i],
        "model": ["model"],
        "max_load": ["max_load"],
    }[fp.section]
    for part in where:
        data = data[part]
        if data is None:  # an optional table the base lacks
            return None
    value = data[fp.field]
    return TYPICAL.get(fp.field) if value is None else value


def _column(rng: np.random.Generator, sc: Scenario, path: str) -> np.ndarray:
    """Values around the base value, with out-of-range and special values mixed in."""
    fp = parse_path(path)
    spec = field_spec(field_model(fp, sc), fp.field)
    base = _base_value(sc, path)
    if spec.type == "bool":
        return rng.random(ROWS) < 0.5
    if spec.type == "literal":
        return rng.choice(np.array([*map(str, spec.choices), "bogus"]), ROWS)
    if spec.type == "str":
        return rng.choice(np.array(["a", "b", ""]), ROWS)
    if spec.type == "int":
        if rng.random() < 0.5:
            return rng.integers(-2, 9, ROWS) * (1 if base is None else max(1, int(base) // 4))
        return rng.choice(np.array([0.0, 1.0, 2.5, 6.0, -1.0, np.nan, 2.0**60]), ROWS)
    b = float(base) if base else 5.0
    if rng.random() < 0.15:  # whole numbers as an int column
        low, high = sorted((int(-0.3 * b) - 1, int(3 * b) + 2))  # a negative base too
        return rng.integers(low, high + 1, ROWS)
    x = b * rng.uniform(-0.3, 3.0, ROWS)
    x = np.where(rng.random(ROWS) < 0.3, np.round(x), x)  # exact ties of the cross rules
    bounds = [v for v in (spec.gt, spec.ge, spec.lt, spec.le) if v is not None]
    specials = np.array([0.0, -0.0, b, np.nan, np.inf, -np.inf, 1e308, 5e-324, *bounds])
    return np.where(rng.random(ROWS) < 0.15, rng.choice(specials, ROWS), x)


def _reference(sc: Scenario, cols: dict[str, np.ndarray]) -> np.ndarray:
    out = np.zeros(ROWS, dtype=bool)
    for i in range(ROWS):
        try:
            sc.replace({p: c[i] for p, c in cols.items()})
        except ScenarioError:
            out[i] = True
    return out


@pytest.mark.parametrize("path", EXAMPLES + EXT_CASES, ids=lambda p: p.stem)
def test_agrees_with_replace_row_by_row(path: Path) -> None:
    sc = load_scenario(path)
    paths = TRACKED_PATHS if sc.is_tracked else WHEELED_PATHS
    if sc.kind in BOGIE_KINDS:
        paths = paths + BOGIE_PATHS
    rng = np.random.default_rng(zlib.crc32(path.stem.encode()))
    seen = np.zeros(0, dtype=bool)
    for _ in range(6):
        chosen = list(rng.choice(paths, size=int(rng.integers(1, 5)), replace=False))
        cols = {p: _column(rng, sc, p) for p in chosen}
        with np.errstate(all="raise"):
            got = invalid_variants(sc, cols)
        want = _reference(sc, cols)
        assert got.shape == (ROWS,) and got.dtype == bool
        bad = np.flatnonzero(got != want)
        assert bad.size == 0, (chosen, {p: c[bad[0]] for p, c in cols.items()}, want[bad[0]])
        seen = np.concatenate([seen, want])
    assert 0.05 < seen.mean() < 0.95  # valid and invalid rows are both drawn


def test_cross_rules_one_by_one() -> None:
    sc = load_scenario(EXAMPLES[0])
    assert sc.kind == "rubber_tired_skidder" and sc.uses_arch_model
    d = sc.vehicle.tires.diameter  # type: ignore[union-attr]
    rim = invalid_variants(sc, {"vehicle.tires.rim_diameter": np.array([d - 1, d, d + 1])})
    assert rim.tolist() == [False, True, True]
    speeds = invalid_variants(
        sc,
        {"vehicle.min_speed": np.array([0.0, 5.0, 5.0]), "vehicle.max_speed": np.array([0, 5, 6])},
    )
    assert speeds.tolist() == [False, True, False]
    arch = invalid_variants(sc, {"vehicle.hitch_height": np.array([60.0, 1000.0])})
    assert arch.tolist() == [False, True]


def test_part_c_rules_one_by_one() -> None:
    sc = load_scenario(EXAMPLES[0])  # hitch 60 in (H = 5 ft), log 40 ft, butt first, arch
    assert sc.kind == "rubber_tired_skidder" and sc.wants_rut

    def bad(cols: dict[str, Any]) -> list[bool]:
        return invalid_variants(sc, {p: np.array(c) for p, c in cols.items()}).tolist()

    # the rigid log lifts the arch rule (log 6 ft) and has its own three (C-4)
    assert bad({"model.log": ["whole_tree", "rigid"], "operation.log_length": [6.0, 6.0]}) == [
        True,
        False,
    ]
    assert bad({"model.log": ["rigid", "rigid"], "operation.log_length": [5.0, 5.01]}) == [
        True,
        False,
    ]
    rigid = {"model.log": ["rigid"] * 3}
    assert bad({**rigid, "operation.hold_distance": [15.9, 16.0, 0.0]}) == [False, True, False]
    assert bad({**rigid, "operation.log_cg_distance": [39.9, 40.0, 0.5]}) == [False, True, False]
    assert bad(
        {
            **rigid,
            "operation.butt_first": [False, False, True],
            "operation.hold_distance": [23.9, 24, 20],
        }
    ) == [False, True, True]
    # [max_load]: max_slip within the model's range, required_trips with rut limits
    assert bad(
        {
            "model.traction": ["ashmore", "ashmore", "brixius"],
            "max_load.max_slip": [0.0911, 0.09, 0.09],
        }
    ) == [False, True, False]
    assert bad({"max_load.required_trips": [0, 1, 500, 501]}) == [True, False, False, True]
    no_rut = load_scenario(next(p for p in EXT_CASES if "noncontiguous" in p.stem))
    assert invalid_variants(no_rut, {"max_load.required_trips": np.array([1, 20])}).all()
    # a table a column creates needs its required fields
    fwd = load_scenario(next(p for p in EXAMPLES if p.stem == "forwarder"))
    assert invalid_variants(fwd, {"vehicle.bogie_tracks.width": np.array([30.0])}).all()
    both = {"vehicle.bogie_tracks.width": np.array([30.0, 0.0])}
    both["vehicle.bogie_tracks.contact_length"] = np.array([70.0, 70.0])
    assert invalid_variants(fwd, both).tolist() == [False, True]


def test_part_c_on_a_tracked_machine() -> None:
    sc = load_scenario(next(p for p in EXAMPLES if "tracked" in p.stem))
    for path, col in [
        ("model.traction", np.array(["ashmore"])),
        ("operation.stopping_distance", np.array([15.0])),
        ("operation.reaction_time", np.array([1.0])),
        ("max_load.max_front_axle_load", np.array([1000.0])),
    ]:
        assert invalid_variants(sc, {path: col}).all(), path
    slip = invalid_variants(sc, {"max_load.max_slip": np.array([0.002, 0.0019, 0.05])})
    assert slip.tolist() == [False, True, False]
    rigid = invalid_variants(sc, {"model.log": np.array(["rigid", "whole_tree"])})
    assert rigid.tolist() == [False, False]


def test_tracked_rules_and_int_columns() -> None:
    sc = load_scenario(next(p for p in EXAMPLES if "tracked" in p.stem))
    got = invalid_variants(
        sc,
        {
            "vehicle.track_type": np.array(["rigid", "rigid", "flexible", "flexible", "rigid"]),
            "vehicle.track_rollers": np.array([0.0, 2.0, 0.0, 3.5, 1.0]),
            "vehicle.road_wheels": np.array([1, 0, 0, 4, 0]),
        },
    )
    assert got.tolist() == [True, False, True, True, False]
    speeds = [g.speed for g in sc.vehicle.gears]  # type: ignore[union-attr]
    g2 = invalid_variants(sc, {"vehicle.gears[2].speed": np.array([speeds[0], speeds[1]])})
    assert g2.tolist() == [True, False]


def test_wrong_dtypes_and_object_columns() -> None:
    sc = load_scenario(EXAMPLES[0])
    assert invalid_variants(sc, {"vehicle.weight": np.array([True, False])}).all()
    assert invalid_variants(sc, {"vehicle.weight": np.array(["1", "2"])}).all()
    assert not invalid_variants(sc, {"vehicle.weight": np.array([20000, 30000])}).any()
    obj = np.array([None, 2.0, -1.0], dtype=object)
    assert invalid_variants(sc, {"vehicle.min_speed": obj}).tolist() == [False, False, True]
    assert invalid_variants(sc, {"vehicle.weight": np.array([], dtype=float)}).shape == (0,)


def test_bad_paths_and_shapes_raise() -> None:
    sc = load_scenario(EXAMPLES[0])
    with pytest.raises(ScenarioError, match="did you mean 'weight'"):
        invalid_variants(sc, {"vehicle.wieght": np.ones(3)})
    with pytest.raises(ScenarioError, match=r"segment\[9\]"):
        invalid_variants(sc, {"segment[9].slope": np.ones(3)})
    with pytest.raises(ValueError, match="1-D"):
        invalid_variants(sc, {"vehicle.weight": np.ones(3), "operation.delay": np.ones(4)})


def test_fast_for_ten_thousand_rows() -> None:
    import time

    sc = load_scenario(EXAMPLES[0])
    rng = np.random.default_rng(1)
    n = 10_000
    cols = {
        "operation.turn_weight": rng.uniform(-1000, 20000, n),
        "segment[*].cone_index": rng.uniform(-10, 300, n),
        "vehicle.tires.rim_diameter": rng.uniform(20, 70, n),
        "vehicle.hitch_height": rng.uniform(0, 300, n),
    }
    start = time.perf_counter()
    invalid_variants(sc, cols)
    assert time.perf_counter() - start < 0.5  # a few ms in practice; generous for CI
