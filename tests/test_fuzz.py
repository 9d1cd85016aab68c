"""Hostile and extreme input (issues 15 and 24): a seeded subset of the fuzz harness
(``benchmarks/fuzz.py`` with ``benchmarks/fuzz_uncertain.py``), what it covers, and the
rules it found, one test each (the distributions' own: ``test_distributions_hostile.py``)."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from typing import Any

import pytest

import skidpc
from skidpc.scenario import ScenarioError, read_raw
from skidpc.scenario.errors import MAX_ECHO, MAX_PROBLEMS

from .conftest import EXAMPLES, benchmark_module

fuzz = benchmark_module("fuzz")


def raw(name: str = "cable_skidder.toml") -> dict[str, Any]:
    return copy.deepcopy(read_raw(EXAMPLES / name))


def problems(data: dict[str, Any]) -> list[str]:
    with pytest.raises(ScenarioError) as err:
        skidpc.load(data)
    return err.value.problems


def test_seeded_fuzz_subset() -> None:
    """2,000 cases of every kind of mutation and generated scenario: no failure."""
    report = fuzz.fuzz(2000, seed=15, budget=10.0)
    assert report["failures"] == {}, json.dumps(report["failures"], indent=2, ensure_ascii=True)
    outcomes = report["outcomes"]
    assert outcomes.get("exception", 0) == 0 and outcomes.get("timeout", 0) == 0
    assert outcomes["refused"] > 0 and outcomes["ran"] > 0 and outcomes["ran_error"] > 0
    assert outcomes["mc_ok"] > 0 and outcomes["refused_budget"] > 0  # Monte Carlo cases


def _fields(data: Any, at: str = "", depth: int = 0) -> set[str]:
    """Every field path of ``data`` with list indexes dropped (``segment.surface``), to
    the depth of a distribution's parameters."""
    out: set[str] = set()
    if depth > 4:
        return out
    if isinstance(data, dict):
        for k, v in data.items():
            path = f"{at}.{k}" if at else str(k)
            out |= {path} | _fields(v, path, depth + 1)
    elif isinstance(data, list) and len(data) < 100:
        for v in data:
            out |= _fields(v, at, depth + 1)
    return out


def test_harness_covers_part_d_distributions_and_files() -> None:
    """The cases reach every Part D field, every distribution's every parameter with
    hostile values, the three ways in (mapping, TOML, JSON) and the budget."""
    seen: set[str] = set()
    kinds: set[tuple[str, str]] = set()
    forms: set[str] = set()
    rut: set[Any] = set()
    no_terminal_time = 0
    for _, case, kind, loc, _, _ in fuzz.cases(3000, 24):
        data = case.data if isinstance(case, fuzz.fu.UncertainCase) else case
        if not isinstance(data, dict) or not isinstance(data.get("operation"), dict):
            continue
        seen |= _fields(data)
        model = data.get("model")
        if isinstance(model, dict) and isinstance(model.get("rut"), str):
            rut.add(model["rut"])
        no_terminal_time += "terminal_time" not in data["operation"]
        if isinstance(case, fuzz.fu.UncertainCase):
            forms.add(case.form)
            if kind == "dist_param" and loc is not None:
                dist = fuzz.get(data, loc[:-1])
                kinds.add(
                    (dist.get("dist") if isinstance(dist.get("dist"), str) else "?", str(loc[-1]))
                )
            kinds.add(("kind", str(kind)))
    part_d = {
        "segment.surface", "segment.speed_limit_loaded", "segment.speed_limit_unloaded",
        "operation.surface", "operation.speed_limit_loaded", "operation.speed_limit_unloaded",
        "vehicle.tires.size", "model.rut",
    }  # fmt: skip
    assert part_d <= seen and {"wronski_humphreys", "maclaurin"} <= rut and no_terminal_time
    for name, params in fuzz.fu.PARAMS.items():
        assert {(name, p) for p in params} <= kinds, name
    for kind in (
        "dist_name",
        "missing",
        "extra",
        "uncertainty",
        "dist_on_text",
        "extreme",
        "budget",
    ):
        assert ("kind", kind) in kinds
    assert forms == {"mapping", "toml", "json"} and "uncertainty.correlate_segments" in seen


def test_harness_sees_a_bad_refusal() -> None:
    """The harness's own checks: a line without a path, a line naming another field."""
    assert fuzz.check_refusal(["no path here!"], "zero", ("vehicle", "weight"))
    line = "operation.turn_weight = 0: too small"
    assert fuzz.check_refusal([line], "zero", ("vehicle", "weight")) == (
        "refusal_names_another_field"
    )
    assert fuzz.check_refusal([line], "zero", ("operation", "turn_weight")) is None
    # a rule between two fields names the changed one but is said at the other: a failure;
    # said at each field, it passes
    low = "vehicle.min_speed: min_speed (3) must be below vehicle.max_speed (1)"
    high = "vehicle.max_speed: max_speed (1) must be above vehicle.min_speed (3)"
    at = ("vehicle", "max_speed")
    assert fuzz.check_refusal([low], "scaled", at) == "refusal_not_at_the_field"
    assert fuzz.check_refusal([low, high], "scaled", at) is None


def test_harness_prints_the_table_and_sees_a_title_lost() -> None:
    """Each result that ran is printed as ``skidpc run`` prints it: a title rich would read
    as markup is printed as written; a table without its title is a failure. Marked-up
    text is among the mutations, titles included."""
    data = raw()
    data["title"] = "Unit 7 [north] [/x] :smile:"
    sc = skidpc.load(data)
    result = skidpc.run(sc)
    assert fuzz.check_text(sc, result) is None
    other = sc.replace({"title": "Another title"})
    assert fuzz.check_text(other, result) == "table:title_not_printed_as_written"
    kinds = {(kind, loc) for _, _, kind, loc, _, _ in fuzz.cases(3000, 24)}
    assert ("markup", ("title",)) in kinds


def test_harness_sees_an_echo_a_bad_draw_and_a_slow_stage() -> None:
    value = "y" * 5000
    assert fuzz.fu.echoes_too_much([f"a.b = '{value[:200]}': no"], {"k": [value]})
    assert not fuzz.fu.echoes_too_much([f"a.b = '{value[:99]}…': no"], value)
    assert fuzz.fu._finite({"mc": {"summary": {"p5": [1.0, math.inf]}}}) == ".mc.summary.p5[*]"
    slow: list[str] = []
    fuzz.fu._timed("busy", lambda: sum(range(10)), slow)
    assert slow == []
    fuzz.fu.STAGE_CPU, old = 0.0, fuzz.fu.STAGE_CPU
    try:
        fuzz.fu._timed("busy", lambda: sum(range(200_000)), slow)
    finally:
        fuzz.fu.STAGE_CPU = old
    assert slow == ["slow_stage:busy"]


def test_uncertain_cases_from_every_form_end_well(tmp_path: Path) -> None:
    data = read_raw(EXAMPLES / "uncertain" / "cable_skidder_uncertain.toml")
    for form in ("mapping", "toml", "json"):
        case = fuzz.fu.UncertainCase(copy.deepcopy(data), form, 20, 1)
        assert fuzz.run_case(case, None, None, 10.0) == ("mc_ok", None)
    bad = copy.deepcopy(data)
    bad["segment"][0]["cone_index"]["sd"] = [[["deep"]]]
    case = fuzz.fu.UncertainCase(bad, "json", 20, 1, bad["segment"][0]["cone_index"]["sd"])
    loc = ("segment", 0, "cone_index", "sd")
    assert fuzz.run_case(case, "dist_param", loc, 10.0) == ("refused", None)
    case = fuzz.fu.UncertainCase(copy.deepcopy(data), "mapping", 10**7, 1)
    assert fuzz.run_case(case, "budget", None, 10.0) == ("refused_budget", None)


def test_long_value_echoed_at_most_100_characters() -> None:
    data = raw()
    data["vehicle"]["weight"] = "x" * 200_000
    (line,) = problems(data)
    assert line.startswith("vehicle.weight = 'xxx") and "…" in line
    assert len(line) < MAX_ECHO + 120


def test_huge_integer_refused_as_out_of_range() -> None:
    for value in (10**400, 10**5000, 2**64):
        data = raw()
        data["vehicle"]["weight"] = value
        (line,) = problems(data)
        assert line.startswith("vehicle.weight = ") and "out of range" in line
        assert len(line) < 300


def test_report_capped_with_the_count() -> None:
    data = raw()
    data["segment"] = [{"distance": -1, "slope": 500, "cone_index": -1}] * 100
    err = pytest.raises(ScenarioError, skidpc.load, data).value
    assert len(err.problems) == MAX_PROBLEMS + 1
    assert err.problems[-1] == f"… and {err.count - MAX_PROBLEMS} more problems"
    assert err.count >= 300
    assert f"({err.count} problems)" in err.report()


def test_lone_surrogate_refused_with_the_path() -> None:
    data = raw()
    data["title"] = "trail \ud800"
    (line,) = problems(data)
    assert line.startswith("title = ") and "Unicode" in line
    line.encode("utf-8")
    data = raw()
    data["vehicle"]["\udfff"] = 1
    (line,) = problems(data)
    assert line.startswith("vehicle: ") and "Unicode" in line


def test_valid_unicode_title_encodes() -> None:
    data = raw()
    data["title"] = "Sägewerk 伐木 🌲"
    result = skidpc.run(skidpc.load(data))
    assert json.loads(result.to_json().encode("utf-8"))["title"] == data["title"]


def test_deep_nesting_refused_with_the_path() -> None:
    data = raw()
    value: Any = 1
    for _ in range(100_000):
        value = [value]
    data["operation"]["turn_weight"] = value
    (line,) = problems(data)
    assert line.startswith("operation.turn_weight[1]") and "nested too deeply" in line


def test_turn_weight_zero_cost_null_with_reason() -> None:
    data = raw()
    data["operation"]["turn_weight"] = 0
    result = skidpc.run(skidpc.load(data))
    summary = result.to_dict()["summary"]
    assert summary["production_mbf_per_hour"] == 0 and summary["cost_per_mbf"] is None
    notes = [d for d in result.diagnostics if d.code == "cost_undefined"]
    assert {d.severity for d in notes} == {"info"} and len(notes) == 2
    assert "turn weight is 0" in notes[0].message


def test_overflow_is_null_with_not_finite() -> None:
    data = raw()
    data["operation"]["weight_per_mbf"] = 5e-324  # valid (> 0), production overflows
    result = skidpc.run(skidpc.load(data))
    assert result.summary is not None and result.summary.production_mbf_per_hour is None
    (note,) = [d for d in result.diagnostics if d.code == "not_finite"]
    assert "production_mbf_per_hour" in note.message and note.severity == "warning"
    json.loads(result.to_json())


def _finite_numbers(data: Any) -> bool:
    if isinstance(data, float):
        return math.isfinite(data)
    if isinstance(data, dict):
        return all(_finite_numbers(v) for v in data.values())
    if isinstance(data, list):
        return all(_finite_numbers(v) for v in data)
    return True


@pytest.mark.parametrize("name", ["cable_skidder_si.toml", "forwarder.toml"])
def test_si_valid_runs_after_conversion(name: str) -> None:
    """Nothing valid in SI fails once converted: tiny and large values that load also run
    (an SI value that is invalid in US units is refused at load, naming the field)."""
    base = raw(name)
    for scale in (1e-6, 1e-3, 0.5, 2.0, 50.0):
        data = copy.deepcopy(base)
        data["segment"][0]["distance"] = base["segment"][0]["distance"] * scale
        data["vehicle"]["tires"]["rim_diameter"] = data["vehicle"]["tires"]["diameter"] * (
            1 - 1e-16 * scale
        )
        try:
            sc = skidpc.load(data)
        except ScenarioError as exc:
            assert all(p.split(" ")[0].startswith(("segment", "vehicle")) for p in exc.problems)
            continue
        result = skidpc.run(sc)
        assert _finite_numbers(result.model_dump())
        skidpc.run(sc, "us")
