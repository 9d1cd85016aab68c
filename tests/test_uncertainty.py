"""Uncertainty (planning.md §1–3): distributions in a file, Monte Carlo, sensitivity.

Every expected number is derived in the comments: closed forms of a trail where the
production is linear in the turn weight, the failing share of a normal cone index from
the deterministic model's threshold, Sobol indices of an input that does not enter the
output.
"""

from __future__ import annotations

import json
import logging
import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import tomli_w
from scipy import stats
from typer.testing import CliRunner

import skidpc
from skidpc.cli import app
from skidpc.uncertainty import UncertainScenario, monte_carlo, sensitivity, uncertain

from .conftest import EXAMPLES

runner = CliRunner()


def example(name: str) -> dict[str, Any]:
    return tomllib.loads((EXAMPLES / name).read_text())


def write(tmp_path: Path, data: dict[str, Any], name: str = "mc.toml") -> Path:
    path = tmp_path / name
    path.write_bytes(tomli_w.dumps(data).encode())
    return path


def constant_speed_forwarder() -> dict[str, Any]:
    """The bundled forwarder on a flat, firm trail with a 2 mph speed cap: every segment
    is driven at the cap loaded and unloaded whatever the turn weight, so the turn time
    does not depend on the load. Travel: 2 × 1250 ft at 2 mph = 176 ft/min →
    2500 / 176 = 14.204545 min; turn time t2 = 14.204545 + 38 = 52.204545 min."""
    data = example("forwarder.toml")
    data["vehicle"]["max_speed"] = 2.0
    for seg in data["segment"]:
        seg["slope"], seg["cone_index"] = 0.0, 200.0
    return data


# --------------------------------------------------------------------------- §1 the file
def test_a_file_with_distributions_loads_as_its_central_scenario(tmp_path: Path) -> None:
    data = example("cable_skidder.toml")
    data["operation"]["turn_weight"] = {
        "dist": "triangular",
        "low": 6000,
        "mode": 7500,
        "high": 11000,
    }
    data["segment"][1]["cone_index"] = {"dist": "normal", "mean": 90, "sd": 20}
    data["segment"][2]["slash"] = {"dist": "uniform", "low": 0, "high": 10}
    data["operation"]["weight_per_mbf"] = {"dist": "lognormal", "mean": 12000, "sd": 1500}
    unc = skidpc.load_uncertain(write(tmp_path, data))
    sc = unc.scenario
    # central values: the mode 7500, the mean 90, the midpoint (0 + 10) / 2 = 5, the mean 12000
    assert sc.operation.turn_weight == 7500.0
    assert sc.segment[1].cone_index == 90.0
    assert sc.segment[2].slash == 5.0
    assert sc.operation.weight_per_mbf == 12000.0
    assert unc.paths == [
        "operation.turn_weight",
        "operation.weight_per_mbf",
        "segment[2].cone_index",
        "segment[3].slash",
    ]
    # skidpc.load gives the same central scenario
    assert skidpc.load(write(tmp_path, data)) == sc


def test_run_and_validate_use_the_central_values_and_say_so(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    data = example("cable_skidder.toml")
    data["segment"][1]["cone_index"] = {"dist": "normal", "mean": 100, "sd": 20}
    path = write(tmp_path, data)
    with caplog.at_level(logging.WARNING, logger="skidpc"):
        done = runner.invoke(app, ["run", str(path), "--format", "json"])
    assert done.exit_code == 0, done.output
    plain = skidpc.run(skidpc.load(EXAMPLES / "cable_skidder.toml"))  # cone index 100 there
    result = json.loads(done.stdout)
    assert result["summary"]["production_mbf_per_hour"] == pytest.approx(
        plain.summary.production_mbf_per_hour, rel=1e-12
    )
    assert "1 field given as distributions (segment[2].cone_index)" in caplog.text
    assert "central values" in caplog.text
    assert runner.invoke(app, ["validate", str(path)]).exit_code == 0


@pytest.mark.parametrize(
    ("where", "dist", "fragment"),
    [
        (("segment", 1, "cone_index"), {"dist": "normal", "mean": 150, "sd": -30},
         "segment[2].cone_index.sd = -30: the standard deviation must be greater than 0"),
        (("operation", None, "turn_weight"), {"dist": "uniform", "low": 9000, "high": 6000},
         "operation.turn_weight.low = 9000: must be below high (6000)"),
        # a rule between two parameters is said at each (issue 24): at high too
        (("operation", None, "turn_weight"), {"dist": "uniform", "low": 9000, "high": 6000},
         "operation.turn_weight.high = 6000: must be above low (9000)"),
        (("operation", None, "turn_weight"), {"dist": "weibull", "mean": 1},
         "operation.turn_weight.dist = 'weibull': unknown distribution (allowed: normal, "
         "lognormal, uniform, triangular)"),
        (("segment", 0, "slope"), {"dist": "normal", "mean": 5},
         "segment[1].slope.sd: required parameter of a normal distribution is missing"),
        (("operation", None, "turn_weight"),
         {"dist": "triangular", "low": 6000, "mode": 12000, "high": 11000},
         "operation.turn_weight.mode = 12000: must lie within [low, high] = [6000, 11000]"),
        (("operation", None, "turn_weight"),
         {"dist": "triangular", "low": 6000, "mode": 12000, "high": 11000},
         "operation.turn_weight.high = 11000: must be at least the mode (12000)"),
        (("vehicle", None, "weight"), {"dist": "normal", "mean": 22000, "sd": 1, "median": 3},
         "vehicle.weight.median: unknown parameter of a normal distribution"),
        (("operation", None, "butt_first"), {"dist": "uniform", "low": 0, "high": 1},
         "operation.butt_first: a distribution needs a numeric field; this one takes true or false"),
        # a normal cone index of mean 150, sd 1 truncated at high = 100 holds Φ(−50) of
        # its probability: refused
        (("segment", 2, "cone_index"), {"dist": "normal", "mean": 150, "sd": 1, "high": 100},
         "segment[3].cone_index: normal(high 100, mean 150, sd 1) has (almost) no probability"),
        # a uniform slash in [−10, −5] lies outside slash >= 0 altogether
        (("segment", 0, "slash"), {"dist": "uniform", "low": -10, "high": -5},
         "segment[1].slash: uniform(low -10, high -5) has (almost) no probability within the "
         "field's valid range [0, "),
    ],
)  # fmt: skip
def test_bad_distributions_are_refused_with_their_path(
    tmp_path: Path, where: tuple[str, int | None, str], dist: dict[str, Any], fragment: str
) -> None:
    data = example("cable_skidder.toml")
    section, index, name = where
    table = data[section] if index is None else data[section][index]
    table[name] = dist
    path = write(tmp_path, data)
    done = runner.invoke(app, ["validate", str(path)])
    assert done.exit_code == 2, done.output
    assert fragment in done.output
    with pytest.raises(skidpc.ScenarioError) as err:
        skidpc.load_uncertain(path)
    assert any(fragment in p for p in err.value.problems)
    for command in ("run", "mc"):
        assert runner.invoke(app, [command, str(path)]).exit_code == 2


def test_uncertainty_table_is_checked(tmp_path: Path) -> None:
    data = example("cable_skidder.toml")
    data["uncertainty"] = {"correlate_segment": True}
    done = runner.invoke(app, ["validate", str(write(tmp_path, data))])
    assert done.exit_code == 2
    assert "uncertainty.correlate_segment: unknown field; did you mean 'correlate_segments'?" in (
        done.output
    )


def test_distributions_from_code_are_refused_with_their_path() -> None:
    sc = skidpc.load(EXAMPLES / "cable_skidder.toml")
    with pytest.raises(skidpc.ScenarioError) as err:
        uncertain(sc, {"segment[*].cone_index": {"dist": "normal", "mean": 150, "sd": 0}})
    # segment[*] is every segment: one refusal per segment, each with its own path
    assert [p.split(":")[0] for p in err.value.problems] == [
        "segment[1].cone_index.sd = 0",
        "segment[2].cone_index.sd = 0",
        "segment[3].cone_index.sd = 0",
    ]


# --------------------------------------------------------------------------- §2 statistics
def test_statistics_of_a_production_linear_in_the_turn_weight() -> None:
    unc = skidpc.load_uncertain(
        {
            **constant_speed_forwarder(),
            "operation": {
                **constant_speed_forwarder()["operation"],
                "turn_weight": {"dist": "normal", "mean": 22000, "sd": 3000},
            },
        }
    )
    # The linear map from two deterministic runs: MBF/hr = 60·W/t2·(100 − delay)/100/LbsMbf
    # = W · 60·0.9/(52.204545·12000) = W · 8.61994e-5 per lb.
    low = skidpc.run(unc.scenario.replace({"operation.turn_weight": 10000}))
    high = skidpc.run(unc.scenario.replace({"operation.turn_weight": 34000}))
    b = (high.summary.production_mbf_per_hour - low.summary.production_mbf_per_hour) / 24000
    a = low.summary.production_mbf_per_hour - b * 10000
    assert b == pytest.approx(60 * 0.9 / (52.204545454545 * 12000), rel=1e-9)
    assert a == pytest.approx(0.0, abs=1e-12)
    assert low.summary.turn_time == pytest.approx(2500 / 176 + 38, rel=1e-12)
    n = 20000
    mc = monte_carlo(unc, draws=n, seed=7)
    assert mc.failure_probability == 0.0  # 22000 ± 3000 lb stays far within capacity
    prod = mc.summary["production_mbf_per_hour"]
    assert prod is not None and prod.count == n
    # closed form: mean a + b·μ = 8.61994e-5 × 22000 = 1.89639 MBF/hr; sd |b|·σ = 0.258598
    # (truncation at W >= 0 is 7.3 sd away: negligible). Sampling error of the mean
    # σ/√n = 0.2586/141.4 = 0.00183; of the sd ≈ σ/√(2n) = 0.00129: 4-sigma bands.
    assert prod.mean == pytest.approx(a + b * 22000, abs=4 * b * 3000 / math.sqrt(n))
    assert prod.sd == pytest.approx(b * 3000, abs=4 * b * 3000 / math.sqrt(2 * n))
    # p5, p50, p95 of a normal: μ ∓ 1.644854·σ, μ; sampling sd of a quantile
    # √(p(1−p)/n)/φ(z): p5 → 0.00154/0.10314·σ = 0.0150σ
    for q, z in (("p5", -1.6448536), ("p50", 0.0), ("p95", 1.6448536)):
        assert getattr(prod, q) == pytest.approx(a + b * (22000 + z * 3000), abs=0.07 * b * 3000)
    # and exactly: the statistics of the mapped draws themselves
    w = mc.samples["operation.turn_weight"]
    assert prod.mean == pytest.approx(float(np.mean(a + b * w)), rel=1e-10)
    assert prod.sd == pytest.approx(float(np.std(b * w, ddof=1)), rel=1e-9)
    # the turn time is a constant 52.2045 min in every draw
    t2 = mc.summary["turn_time"]
    assert t2 is not None and t2.sd < 1e-9 and t2.mean == pytest.approx(52.204545454545)


def _forwarder_cone(mean: float, sd: float) -> UncertainScenario:
    data = example("forwarder.toml")
    data["segment"][2]["cone_index"] = {"dist": "normal", "mean": mean, "sd": sd}
    return skidpc.load_uncertain(data)


def _threshold(sc: skidpc.Scenario) -> float:
    """The cone index of segment 3 below which the forwarder fails (bisection on runs)."""
    lo, hi = 20.0, 100.0  # fails at 20 psi, passes at 100 psi (checked below)
    assert not skidpc.run(sc.replace({"segment[3].cone_index": lo})).ok
    assert skidpc.run(sc.replace({"segment[3].cone_index": hi})).ok
    for _ in range(50):
        mid = (lo + hi) / 2
        lo, hi = (
            (mid, hi)
            if not skidpc.run(sc.replace({"segment[3].cone_index": mid})).ok
            else (lo, mid)
        )
    return hi


def test_failure_probability_against_the_analytic_threshold() -> None:
    unc = _forwarder_cone(60.0, 15.0)
    t = _threshold(unc.scenario)
    # the failure is one-sided over the range drawn (every cone index from 1 to 200 psi on
    # a grid: failing exactly below t)
    grid = np.linspace(1.0, 200.0, 400)
    table = skidpc.sweep(unc.scenario, {"segment[3].cone_index": grid})
    assert np.array_equal(~table["ok"].to_numpy(), grid < t)
    n = 20000
    mc = monte_carlo(unc, draws=n, seed=11)
    # a normal(60, 15) truncated to > 0 fails with probability
    # (Φ((t − 60)/15) − Φ(−4)) / (1 − Φ(−4)); t ≈ 45 psi gives about Φ(−1) ≈ 0.16
    phi = stats.norm.cdf
    p = (phi((t - 60) / 15) - phi(-4)) / (1 - phi(-4))
    assert 0.10 < p < 0.25
    assert abs(mc.failure_probability - p) < 4 * math.sqrt(p * (1 - p) / n)  # binomial 4σ
    # every failure is on segment 3 (mostly its capacity check; at the lowest cone indices
    # the power in the lowest gear), and the failures by code add up to the whole
    assert {f.segment for f in mc.failures} == {3}
    assert mc.failures[0].code == "load_exceeds_capacity"
    assert sum(f.probability for f in mc.failures) == pytest.approx(mc.failure_probability)
    drawn = mc.samples["segment[3].cone_index"]
    assert np.array_equal(~mc.outcome.ok, drawn < t)
    assert mc.segments[2].failure_probability == mc.failure_probability
    assert mc.segments[0].failure_probability == 0.0


def test_the_same_seed_gives_the_same_numbers() -> None:
    unc = _forwarder_cone(60.0, 15.0)
    one, two = monte_carlo(unc, 3000, seed=5), monte_carlo(unc, 3000, seed=5, chunk=700)
    assert one.to_dict() == two.to_dict()  # chunking does not change the draws
    assert np.array_equal(
        one.samples["segment[3].cone_index"], two.samples["segment[3].cone_index"]
    )
    other = monte_carlo(unc, 3000, seed=6)
    assert (
        other.to_dict()["mc"]["failure_probability"] != one.to_dict()["mc"]["failure_probability"]
    )
    # the draws are the truncated inverse CDF of numpy's default_rng(5) uniforms
    u = np.random.default_rng(5).random((3000, 1))[:, 0]
    lo = stats.norm.cdf(0, 60, 15)
    expected = stats.norm.ppf(lo + u * (1 - lo), 60, 15)
    assert np.allclose(one.samples["segment[3].cone_index"], expected, rtol=1e-12)


def test_draws_stay_within_truncation_and_field_range() -> None:
    data = example("cable_skidder.toml")
    data["segment"][0]["slope"] = {"dist": "normal", "mean": 90, "sd": 30}  # slope <= 100
    data["segment"][1]["cone_index"] = {"dist": "normal", "mean": 20, "sd": 40, "high": 60}
    data["operation"]["delay"] = {"dist": "lognormal", "mean": 10, "sd": 8, "low": 2}
    unc = skidpc.load_uncertain(data)
    x = unc.sample(5000, seed=3)
    assert x["segment[1].slope"].max() <= 100 and x["segment[1].slope"].max() > 99
    assert x["segment[2].cone_index"].min() > 0 and x["segment[2].cone_index"].max() <= 60
    assert x["operation.delay"].min() >= 2


def test_correlated_segments_share_one_quantile() -> None:
    data = example("cable_skidder.toml")
    for j, seg in enumerate(data["segment"]):
        seg["cone_index"] = {"dist": "normal", "mean": 100 + 50 * j, "sd": 20 + 5 * j}
    data["uncertainty"] = {"correlate_segments": True}
    unc = skidpc.load_uncertain(data)
    assert unc.group_names() == ["segment[*].cone_index"]
    x = unc.sample(1000, seed=2)

    # one uniform u (= Φ(z) of one standard normal) per draw for the whole trail: each
    # segment's value is at the same quantile u of its own distribution truncated to > 0,
    # u = (Φ((x_j − m_j)/s_j) − Φ(−m_j/s_j)) / (1 − Φ(−m_j/s_j))
    def u(j: int) -> np.ndarray:
        m, s = 100 + 50 * j, 20 + 5 * j
        lo = stats.norm.cdf(-m / s)
        return (stats.norm.cdf((x[f"segment[{j + 1}].cone_index"] - m) / s) - lo) / (1 - lo)

    assert np.allclose(u(0), u(1), atol=1e-12) and np.allclose(u(0), u(2), atol=1e-12)
    assert np.allclose(u(0), np.random.default_rng(2).random((1000, 1))[:, 0], atol=1e-12)
    data["uncertainty"] = {"correlate_segments": False}
    y = skidpc.load_uncertain(data).sample(1000, seed=2)
    r = np.corrcoef(y["segment[1].cone_index"], y["segment[2].cone_index"])[0, 1]
    assert abs(r) < 4 / math.sqrt(1000)  # independent: |r| within 4 standard errors


def test_invalid_draws_are_counted_as_invalid_input() -> None:
    # a rim diameter drawn uniformly in [58, 68] in under a 64 in tire (central 63 in, a
    # valid scenario): the rule rim < diameter fails for the draws >= 64, (68 − 64)/10 = 40 %
    sc = skidpc.load(EXAMPLES / "cable_skidder.toml")
    spec = {"dist": "uniform", "low": 58, "high": 68}
    unc = uncertain(sc, {"vehicle.tires.rim_diameter": spec})
    assert unc.scenario.vehicle.tires.rim_diameter == 63.0  # type: ignore[union-attr]
    n = 4000
    mc = monte_carlo(unc, n, seed=1)
    rim = mc.samples["vehicle.tires.rim_diameter"]
    assert np.array_equal(mc.outcome.error_code == "invalid_input", rim >= 64)
    invalid = [f for f in mc.failures if f.code == "invalid_input"]
    assert invalid[0].segment is None
    assert invalid[0].probability == pytest.approx(np.mean(rim >= 64))
    assert abs(invalid[0].probability - 0.4) < 4 * math.sqrt(0.4 * 0.6 / n)


def test_si_file_and_json_shape(tmp_path: Path) -> None:
    data = example("cable_skidder_si.toml")
    data["operation"]["turn_weight"] = {"dist": "uniform", "low": 3000, "high": 4000}  # kg
    mc = monte_carlo(skidpc.load_uncertain(data), 2000, seed=4)
    d = mc.to_dict()
    assert set(d["mc"]) == {
        "draws",
        "seed",
        "failure_probability",
        "failures",
        "summary",
        "segments",
    }
    tw = d["mc"]["summary"]["turn_weight"]
    # a uniform on [3000, 4000] kg: mean 3500, sd 1000/√12 = 288.7 (kg, the file's units)
    assert tw["mean"] == pytest.approx(3500, abs=4 * 288.7 / math.sqrt(2000))
    assert tw["sd"] == pytest.approx(1000 / math.sqrt(12), rel=0.05)
    seg = d["mc"]["segments"][0]
    assert set(seg) == {"index", "loaded", "unloaded", "rut_passes"}
    assert set(seg["loaded"]) == {"speed", "slip"}
    assert set(seg["loaded"]["speed"]) == {"mean", "sd", "p5", "p50", "p95"}
    # speeds in km/h: the SI example's cap is 9.656 km/h (6 mph)
    assert seg["loaded"]["speed"]["p95"] <= 9.6561 + 1e-9
    json.dumps(d, allow_nan=False)
    # the binned draws for a chart: every successful draw counted once
    h = mc.histogram("turn_weight", bins=10)
    assert sum(h["counts"]) == int(mc.outcome.ok.sum()) and h["shares"][-1] == 1.0
    assert h["edges"][0] >= 3000 and h["edges"][-1] <= 4000 and h["p50"] == tw["p50"]


def _with_distributions(name: str) -> dict[str, Any]:
    """An example with a triangular turn weight and normal cone indices (and, for the
    forwarder, Part C fields: bogie tracks, brakes, braking, Brixius, [max_load])."""
    data = example(name)
    w = data["operation"]["turn_weight"]
    data["operation"]["turn_weight"] = {
        "dist": "triangular",
        "low": 0.5 * w,
        "mode": w,
        "high": 1.6 * w,
    }
    for seg in data["segment"]:
        ci = seg["cone_index"]
        seg["cone_index"] = {"dist": "normal", "mean": ci, "sd": 0.4 * ci}
    if name == "forwarder.toml":
        data["vehicle"]["bogie_tracks"] = {
            "width": {"dist": "uniform", "low": 24, "high": 32},
            "contact_length": 60,
        }
        data["vehicle"]["brakes"] = {
            "adhesion": {"dist": "triangular", "low": 0.3, "mode": 0.5, "high": 0.7}
        }
        data["operation"]["stopping_distance"] = {"dist": "normal", "mean": 40, "sd": 8}
        data["vehicle"]["tires"]["deflection_ratio"] = {"dist": "uniform", "low": 0.1, "high": 0.6}
        data["model"] = {"traction": "brixius"}
        data["max_load"] = {"max_slip": {"dist": "uniform", "low": 0.1, "high": 0.4}}
    return data


@pytest.mark.parametrize("name", sorted(p.name for p in EXAMPLES.glob("*.toml")))
def test_every_draw_equals_a_single_run_of_it(name: str) -> None:
    unc = skidpc.load_uncertain(_with_distributions(name))
    mc = monte_carlo(unc, 400, seed=9, chunk=150)
    o = mc.outcome
    assert 0 < mc.failure_probability < 1 or name == "tracked_skidder.toml"
    for i in range(0, 400, 10):  # 40 draws, one at a time through skidpc.run
        result = skidpc.run(unc.scenario.replace({p: float(a[i]) for p, a in mc.samples.items()}))
        assert result.ok == o.ok[i]
        error = result.error
        assert o.error_code[i] == (None if result.ok else error.code if error else None)
        if result.summary is not None and result.ok:
            assert o.summary["production_mbf_per_hour"][i] == pytest.approx(
                result.summary.production_mbf_per_hour, rel=1e-12
            )
            seg = result.segments[-1]
            assert o.loaded["speed"][i, -1] == pytest.approx(seg.loaded.speed, rel=1e-12)
            assert o.unloaded["slip"][i, -1] == pytest.approx(seg.unloaded.slip, rel=1e-12)
            if result.rut is not None:
                assert o.rut_passes is not None and o.rut_passes[i, 0] == result.rut[0].passes


# --------------------------------------------------------------------------- §3 sensitivity
def _forwarder_two_inputs() -> UncertainScenario:
    data = constant_speed_forwarder()
    data["operation"]["turn_weight"] = {"dist": "uniform", "low": 16000, "high": 28000}
    data["operation"]["weight_per_ccf"] = {"dist": "normal", "mean": 6000, "sd": 600}
    return skidpc.load_uncertain(data)


def test_sobol_of_an_input_that_does_not_enter_the_output_is_zero() -> None:
    res = sensitivity(_forwarder_two_inputs(), "sobol", "production_mbf_per_hour", samples=256)
    rows = {r.input: r.indices for r in res.inputs}
    # MBF/hr = W·60·0.9/(t2·LbsMbf) does not contain weight_per_ccf: f(A_B^i) = f(A)
    # row by row, so the estimators' numerators are exactly 0
    assert rows["operation.weight_per_ccf"]["S1"] == pytest.approx(0.0, abs=1e-12)
    assert rows["operation.weight_per_ccf"]["ST"] == pytest.approx(0.0, abs=1e-12)
    # and the turn weight carries all the variance: S1 = ST = 1 (within the 95 % interval)
    tw = rows["operation.turn_weight"]
    assert abs(tw["ST"] - 1) < max(tw["ST_conf"], 0.05)
    assert abs(tw["S1"] - 1) < max(tw["S1_conf"], 0.05)
    assert [r.input for r in res.inputs][0] == "operation.turn_weight"  # ranked first
    assert res.rows == 256 * (2 + 2)  # Saltelli without second order: N·(D + 2)
    # for CCF/hr it is the other way round: weight_per_ccf matters too
    ccf = sensitivity(_forwarder_two_inputs(), "sobol", "production_ccf_per_hour", samples=256)
    assert {r.input: r.indices for r in ccf.inputs}["operation.weight_per_ccf"]["ST"] > 0.05


def test_morris_and_oat() -> None:
    unc = _forwarder_two_inputs()
    morris = sensitivity(unc, "morris", samples=20)
    rows = {r.input: r.indices for r in morris.inputs}
    assert rows["operation.weight_per_ccf"]["mu_star"] == 0.0  # no effect at all
    # production = b·W, W uniform on [16000, 28000] mapped from u in [0, 1]: every
    # elementary effect is b·12000 per unit of u = 8.61994e-5 × 12000 = 1.034393
    b = 60 * 0.9 / (52.204545454545 * 12000)
    assert rows["operation.turn_weight"]["mu_star"] == pytest.approx(b * 12000, rel=1e-9)
    assert rows["operation.turn_weight"]["sigma"] == pytest.approx(0.0, abs=1e-9)
    oat = sensitivity(unc, "oat")
    first = oat.inputs[0]
    # tornado: W at p5 = 16000 + 0.05·12000 = 16600 and p95 = 27400 lb, the rest central
    assert first.input == "operation.turn_weight"
    assert first.indices["low"] == pytest.approx(16600) and first.indices["high"] == pytest.approx(
        27400
    )
    assert first.indices["output_low"] == pytest.approx(b * 16600, rel=1e-9)
    assert first.indices["swing"] == pytest.approx(b * 10800, rel=1e-9)
    assert oat.inputs[1].indices["swing"] == 0.0
    assert oat.base == pytest.approx(b * 22000, rel=1e-9)  # the midpoint 22000 lb


def test_sensitivity_of_failure_and_refusals() -> None:
    unc = _forwarder_cone(60.0, 15.0)
    res = sensitivity(unc, "oat", "failure")
    # the cone index at p5 (60 − 1.645·15 = 35.3 psi) fails, at p95 (84.7 psi) passes
    assert (
        res.inputs[0].indices["output_low"] == 1.0 and res.inputs[0].indices["output_high"] == 0.0
    )
    with pytest.raises(skidpc.ScenarioError, match="undefined where the run fails"):
        sensitivity(unc, "sobol", "cost_per_mbf", samples=64)
    with pytest.raises(skidpc.ScenarioError, match="this scenario does not give it"):
        sensitivity(unc, "sobol", "production_m3_per_hour", samples=64)  # no weight_per_m3
    with pytest.raises(skidpc.ScenarioError, match="unknown quantity"):
        sensitivity(unc, "sobol", "speed")
    with pytest.raises(skidpc.ScenarioError, match="no field is a distribution"):
        monte_carlo(skidpc.load(EXAMPLES / "cable_skidder.toml"))


# --------------------------------------------------------------------------- commands
def test_mc_command_outputs(tmp_path: Path) -> None:
    data = example("forwarder.toml")
    data["segment"][2]["cone_index"] = {"dist": "normal", "mean": 60, "sd": 15}
    path = write(tmp_path, data)
    done = runner.invoke(
        app, ["mc", str(path), "--draws", "500", "--seed", "3", "--format", "json"]
    )
    assert done.exit_code == 0, done.output
    got = json.loads(done.stdout)
    api = monte_carlo(skidpc.load_uncertain(path), 500, seed=3).to_dict()
    assert "source" not in api  # the library's result knows no file; the command's names it
    assert got.pop("source") == str(path)
    assert got == json.loads(json.dumps(api))
    table = runner.invoke(app, ["mc", str(path), "--draws", "200"])
    assert table.exit_code == 0 and "Failure probability" in table.stdout
    assert "load_exceeds_capacity" in table.stdout
    book, png = tmp_path / "mc.xlsx", tmp_path / "mc.png"
    done = runner.invoke(
        app, ["mc", str(path), "--draws", "200", "-o", str(book), "--plot", str(png)]
    )
    assert done.exit_code == 0, done.output
    assert book.stat().st_size > 0 and png.read_bytes()[:4] == b"\x89PNG"
    from openpyxl import load_workbook

    wb = load_workbook(book)
    assert wb.sheetnames == ["Monte Carlo", "Segments", "Distributions", "Draws"]
    assert wb["Draws"].max_row == 201  # a header and one row per draw


def test_mc_command_refuses_a_file_without_distributions() -> None:
    done = runner.invoke(app, ["mc", str(EXAMPLES / "cable_skidder.toml")])
    assert done.exit_code == 2 and "no field is a distribution" in done.output


def test_sensitivity_command(tmp_path: Path) -> None:
    data = constant_speed_forwarder()
    data["operation"]["turn_weight"] = {"dist": "uniform", "low": 16000, "high": 28000}
    data["operation"]["weight_per_ccf"] = {"dist": "normal", "mean": 6000, "sd": 600}
    path = write(tmp_path, data)
    for method in ("sobol", "morris", "oat"):
        svg = tmp_path / f"{method}.svg"
        args = ["sensitivity", str(path), "--method", method, "--samples", "64", "--plot", str(svg)]
        done = runner.invoke(app, args)
        assert done.exit_code == 0, done.output
        assert "operation.turn_weight" in done.stdout and svg.read_text().startswith("<?xml")
    done = runner.invoke(app, ["sensitivity", str(path), "--method", "oat", "--format", "json"])
    got = json.loads(done.stdout)["sensitivity"]
    assert got["method"] == "oat" and got["inputs"][0]["input"] == "operation.turn_weight"
    bad = runner.invoke(app, ["sensitivity", str(path), "--output", "speed"])
    assert bad.exit_code == 2 and "unknown quantity" in bad.output


def test_progress_is_reported_per_chunk() -> None:
    calls: list[tuple[int, int]] = []
    monte_carlo(
        _forwarder_cone(60.0, 15.0),
        450,
        seed=1,
        chunk=200,
        progress=lambda d, n: calls.append((d, n)),
    )
    assert calls == [(200, 450), (400, 450), (450, 450)]  # 450 draws in chunks of 200


def test_mc_loads_neither_matplotlib_nor_openpyxl_without_plot_or_workbook(tmp_path: Path) -> None:
    from .test_startup import loaded_after

    data = example("forwarder.toml")
    data["segment"][2]["cone_index"] = {"dist": "normal", "mean": 60, "sd": 15}
    path = write(tmp_path, data)
    loaded = loaded_after(["mc", str(path), "--draws", "100"])
    assert loaded & {"matplotlib", "openpyxl", "fastapi", "SALib"} == set()
    assert "scipy" in loaded  # the inverse CDFs
    loaded = loaded_after(["sensitivity", str(path), "--method", "oat"])
    assert loaded & {"matplotlib", "openpyxl", "SALib"} == set()
