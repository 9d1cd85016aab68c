"""Calibration from a time study (``skidpc.calibrate``, ``skidpc calibrate``).

The observations are made by skidpc itself: one run of a trail with one segment per
observed leg (the segment axis of the array core, not the variant axis the calibration
evaluates on), with known speed ceilings and terminal time, times multiplied by
(1 + 0.1·N(0, 1)) with a fixed seed.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

import skidpc
from skidpc.calibration import ObservationError
from skidpc.cli import app

from .conftest import EXAMPLES, ROOT

runner = CliRunner()
SKIDDER = EXAMPLES / "cable_skidder.toml"
TRUTH = {"operation.speed_limit_loaded": 2.5, "operation.speed_limit_unloaded": 3.2}
HEADER = "distance,slope,direction,time\n"


def synthetic(
    path: Path = SKIDDER,
    truth: dict[str, float] = TRUTH,
    n: int = 200,
    turns: int = 0,
    noise: float = 0.1,
    slope: tuple[float, float] = (-40.0, 30.0),
    seed: int = 1,
    directions: tuple[str, ...] = ("loaded", "unloaded"),
) -> pd.DataFrame:
    """Observed legs (US units) of the scenario at ``path`` with ``truth`` set: legs of
    ``directions`` in turn, the first ``turns`` rows turns."""
    rng = np.random.default_rng(seed)
    sc = skidpc.load(path).replace(truth)
    data = sc.model_dump(exclude_none=True)
    first = {k: v for k, v in data["segment"][0].items() if k != "max_rut_depth"}
    distance, slopes = rng.uniform(100.0, 1500.0, n), rng.uniform(*slope, n)
    data["segment"] = [
        {**first, "distance": float(d), "slope": float(s)}
        for d, s in zip(distance, slopes, strict=True)
    ]
    result = skidpc.run(skidpc.load(data))
    assert result.ok, result.error
    loaded = np.array([s.loaded.speed for s in result.segments])
    unloaded = np.array([s.unloaded.speed for s in result.segments])
    direction = np.resize(np.array(directions, dtype=object), n)
    direction[:turns] = "turn"
    leg = {"loaded": distance / (loaded * 88.0), "unloaded": distance / (unloaded * 88.0)}
    turn = leg["loaded"] + leg["unloaded"] + sc.operation.terminal_time
    minutes = np.where(direction == "turn", turn, np.where(direction == "loaded", *leg.values()))
    time = minutes * 60.0 * (1.0 + noise * rng.standard_normal(n))
    return pd.DataFrame(
        {"distance": distance, "slope": slopes, "direction": direction, "time": time}
    )


@pytest.fixture(scope="module")
def skidder() -> skidpc.Scenario:
    return skidpc.load(SKIDDER)


@pytest.fixture(scope="module")
def legs() -> pd.DataFrame:
    return synthetic()


def estimates(result: Any) -> dict[str, Any]:
    return {e.field: e for e in result.estimates}


# --------------------------------------------------------------------------- recovery
def test_ceilings_come_back_within_5_percent(skidder: skidpc.Scenario, legs: pd.DataFrame) -> None:
    result = skidpc.calibrate(skidder, legs)
    found = estimates(result)
    for field, truth in TRUTH.items():
        e = found[field]
        assert e.identified and e.unit == "mph"
        assert e.value == pytest.approx(truth, rel=0.05), e
        assert e.low < truth < e.high, e  # the 95 % interval covers the truth
        assert e.rows > 70  # the ceiling binds on most of the 100 legs of its direction
    assert result.n == 200 and result.warnings == ()
    assert 0.9 < result.r2 < 1.0 and 0 < result.rmse < 40
    assert result.scenario.operation.speed_limit_loaded == pytest.approx(2.5, rel=0.05)


def test_every_evaluation_is_one_array_evaluation(
    skidder: skidpc.Scenario, legs: pd.DataFrame, monkeypatch: pytest.MonkeyPatch
) -> None:
    from skidpc.analysis import pipeline

    sizes: list[int] = []
    evaluate = pipeline.evaluate

    def counted(values: Any) -> Any:
        ev = evaluate(values)
        sizes.append(ev.variants)
        return ev

    monkeypatch.setattr(pipeline, "evaluate", counted)
    result = skidpc.calibrate(skidder, legs, fit=["speed_limits", "skid_resistance"])
    assert len(sizes) == result.evaluations > 2
    assert all(size % 200 == 0 for size in sizes)  # the rows (and stacked vectors) as variants
    assert max(sizes) == 200 * 4  # a Jacobian: the base and three perturbed vectors at once


def test_terminal_time_comes_back_from_turn_rows(skidder: skidpc.Scenario) -> None:
    truth = {**TRUTH, "operation.terminal_time": 9.0}
    data = synthetic(truth=truth, turns=60, seed=2)
    result = skidpc.calibrate(skidder, data, fit=("speed_limits", "terminal_time"))
    found = estimates(result)
    for field, value in truth.items():
        e = found[field]
        assert e.identified and e.low < value < e.high, e
        assert e.value == pytest.approx(value, rel=0.05), e
    assert (
        found["operation.terminal_time"].rows == 60
        and found["operation.terminal_time"].unit == "min"
    )
    assert result.scenario.operation.terminal_time == pytest.approx(9.0, rel=0.05)


def test_terminal_time_absent_from_the_scenario_is_fitted() -> None:
    # a scenario may leave terminal_time out (the machine kind's published default)
    sc = skidpc.load(SKIDDER).replace({"operation.terminal_time": None})
    data = synthetic(truth={**TRUTH, "operation.terminal_time": 9.0}, turns=60, seed=2)
    result = skidpc.calibrate(sc, data, fit=["speed_limits", "terminal_time"])
    assert result.scenario.operation.terminal_time == pytest.approx(9.0, rel=0.05)
    held = skidpc.calibrate(sc, data[data.direction != "turn"], fit="terminal_time")
    assert held.scenario.operation.terminal_time is None  # not identified: left out


def test_three_fields_at_once(skidder: skidpc.Scenario) -> None:
    truth = {**TRUTH, "operation.terminal_time": 9.0}
    data = synthetic(truth=truth, turns=60, seed=2)
    result = skidpc.calibrate(
        skidder, data, fit=["speed_limits", "terminal_time", "skid_resistance"]
    )
    found = estimates(result)
    for field, value in {**truth, "operation.skid_resistance": 0.6}.items():
        assert found[field].low < value < found[field].high, found[field]


# --------------------------------------------------------------------------- identifiability
def test_no_loaded_legs_no_turns_leaves_loaded_fields_unidentified(
    skidder: skidpc.Scenario, legs: pd.DataFrame
) -> None:
    unloaded = legs[legs.direction == "unloaded"]
    result = skidpc.calibrate(
        skidder, unloaded, fit=["speed_limits", "skid_resistance", "terminal_time"]
    )
    found = estimates(result)
    text = "\n".join(result.warnings)
    assert "operation.speed_limit_loaded: not identified: no loaded legs nor turns" in text
    assert "operation.skid_resistance: not identified: no loaded legs nor turns" in text
    assert "operation.terminal_time: not identified: no turn rows" in text
    assert not found["operation.speed_limit_loaded"].identified
    assert found["operation.speed_limit_unloaded"].identified
    assert found["operation.speed_limit_unloaded"].value == pytest.approx(3.2, rel=0.05)
    op = result.scenario.operation
    assert op.speed_limit_loaded is None and op.skid_resistance == 0.6 and op.terminal_time == 12


def test_a_ceiling_that_binds_on_no_leg_is_reported(skidder: skidpc.Scenario) -> None:
    # no ceiling in the truth; loaded uphill legs are all below the machine's max_speed
    data = synthetic(truth={}, n=60, noise=0.0, slope=(5.0, 25.0), directions=("loaded",))
    result = skidpc.calibrate(skidder, data)
    found = estimates(result)
    assert not found["operation.speed_limit_loaded"].identified
    assert found["operation.speed_limit_loaded"].rows == 0
    assert any(
        w.startswith("operation.speed_limit_loaded: not identified: the ceiling binds on no leg")
        for w in result.warnings
    ), result.warnings
    assert result.scenario.operation.speed_limit_loaded is None  # nothing written
    assert result.rmse < 1e-6


def test_turn_rows_alone_are_flagged(skidder: skidpc.Scenario) -> None:
    data = synthetic(truth={**TRUTH, "operation.terminal_time": 9.0}, n=80, turns=80)
    result = skidpc.calibrate(skidder, data, fit=["speed_limits"])
    assert any(
        "no loaded legs: identified only through the turn times" in w for w in result.warnings
    )


def test_rows_the_machine_cannot_travel_are_reported(
    skidder: skidpc.Scenario, legs: pd.DataFrame
) -> None:
    steep = pd.DataFrame(
        {
            "distance": [500.0] * 3,
            "slope": [60.0] * 3,
            "direction": ["loaded"] * 3,
            "time": [400.0] * 3,
        }
    )
    result = skidpc.calibrate(skidder, pd.concat([legs, steep], ignore_index=True))
    assert result.n == 200 and result.rows.size == 203
    assert not result.used[200:].any() and np.isnan(result.predicted[200:]).all()
    for row in (201, 202, 203):
        assert any(w.startswith(f"row {row}: cannot travel (") for w in result.warnings)
    table = result.residuals()
    assert list(table.columns) == ["row", "direction", "observed", "predicted", "residual", "used"]
    assert table["used"].sum() == 200


def test_unknown_fit_is_refused(skidder: skidpc.Scenario, legs: pd.DataFrame) -> None:
    with pytest.raises(ValueError, match="'speed' is not one of speed_limits"):
        skidpc.calibrate(skidder, legs, fit="speed")


# --------------------------------------------------------------------------- units
def test_si_units_round_trip(tmp_path: Path, legs: pd.DataFrame) -> None:
    us = skidpc.calibrate(skidpc.load(SKIDDER), legs)
    metres = legs.assign(distance=legs.distance * 0.3048)
    si_scenario = skidpc.load(EXAMPLES / "cable_skidder_si.toml")
    si = skidpc.calibrate(si_scenario, metres)
    for a, b in zip(us.estimates, si.estimates, strict=True):
        assert b.unit == "km/h"
        assert b.value == pytest.approx(a.value * 1.609344, rel=1e-4)
        assert b.low == pytest.approx(a.low * 1.609344, rel=1e-4)
    path = tmp_path / "si.toml"
    path.write_text(si.to_toml())
    back = skidpc.load(path)
    assert back.units == "si"
    assert back.operation.speed_limit_loaded == pytest.approx(si.estimates[0].value, rel=1e-3)
    # the header's units, or units=, beat the scenario's
    header = skidpc.calibrate(
        skidpc.load(SKIDDER), metres.rename(columns={"distance": "distance [m]"})
    )
    given = skidpc.calibrate(skidpc.load(SKIDDER), metres, units="si")
    for a, b, c in zip(us.estimates, header.estimates, given.estimates, strict=True):
        assert b.value == pytest.approx(a.value, rel=1e-6) and c.value == pytest.approx(
            a.value, rel=1e-6
        )
    minutes = legs.assign(time=legs.time / 60.0).rename(columns={"time": "time [min]"})
    assert skidpc.calibrate(skidpc.load(SKIDDER), minutes).estimates[0].value == pytest.approx(
        us.estimates[0].value, rel=1e-6
    )


def test_list_of_dicts_and_plot(
    skidder: skidpc.Scenario, legs: pd.DataFrame, tmp_path: Path
) -> None:
    result = skidpc.calibrate(skidder, legs.to_dict("records"))
    assert result.estimates[0].value == pytest.approx(
        skidpc.calibrate(skidder, legs).estimates[0].value
    )
    figure = result.plot_residuals()
    assert figure.axes and not list(tmp_path.iterdir())  # no file unless asked
    result.plot_residuals(tmp_path / "r.png")
    assert (tmp_path / "r.png").read_bytes()[:4] == b"\x89PNG"


# --------------------------------------------------------------------------- command line
def write_csv(tmp_path: Path, text: str, name: str = "obs.csv") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_cli_writes_a_calibrated_scenario(tmp_path: Path, legs: pd.DataFrame) -> None:
    csv = tmp_path / "study.csv"
    legs.to_csv(csv, index=False)
    out, plot = tmp_path / "calibrated.toml", tmp_path / "residuals.png"
    r = runner.invoke(
        app,
        [
            "calibrate",
            str(SKIDDER),
            str(csv),
            "--fit",
            "speed_limits",
            "--plot",
            str(plot),
            "-o",
            str(out),
        ],
    )
    assert r.exit_code == 0, r.output
    assert "operation.speed_limit_loaded" in r.output and "95 % CI" in r.output
    assert "R² 0.9" in r.output and "n = 200 of 200 rows" in r.output
    text = out.read_text()
    assert text.startswith("# Calibrated by skidpc calibrate from study.csv: n = 200 rows, RMSE = ")
    calibrated = skidpc.load(out)
    found = estimates(skidpc.calibrate(skidpc.load(SKIDDER), csv))
    for field in TRUTH:
        value = getattr(calibrated.operation, field.split(".")[1])
        assert value == pytest.approx(found[field].value, rel=1e-3)
    assert skidpc.run(calibrated).ok
    assert plot.read_bytes()[:4] == b"\x89PNG"


def test_cli_prints_the_warnings(tmp_path: Path, legs: pd.DataFrame) -> None:
    csv = tmp_path / "study.csv"
    legs[legs.direction == "unloaded"].to_csv(csv, index=False)
    r = runner.invoke(
        app,
        ["calibrate", str(SKIDDER), str(csv), "--fit", "speed_limits", "--fit", "terminal_time"],
    )
    assert r.exit_code == 0, r.output
    assert "warning: operation.speed_limit_loaded: not identified" in r.output
    assert "warning: operation.terminal_time: not identified" in r.output


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("distance,slope,direction\n100,5,loaded\n", "obs.csv, header: missing column time"),
        (
            HEADER + "100,5,loaded,30\n100,5,loaded,-3\n",
            "obs.csv, row 2, column time: -3 is negative",
        ),
        (HEADER + "100,5,loaded,30\n100,5,loded,30\n", "obs.csv, row 2, column direction: 'loded'"),
        (
            HEADER + "100,5,loaded,30\n1oo,5,loaded,30\n",
            "obs.csv, row 2, column distance: '1oo' is not a number",
        ),
        (HEADER + "100,5,loaded,30\n100,5,loaded,\n", "obs.csv, row 2, column time: is empty"),
        (HEADER + "100,5,loaded,30\n-100,5,loaded,30\n", "obs.csv, row 2, column distance: -100"),
        (HEADER + "100,500,loaded,30\n", "obs.csv, row 1, column slope: 500"),
        (HEADER + "100,5,loaded,30,9\n", "obs.csv, row 1: 5 fields"),
        ("", "obs.csv: is empty"),
        (HEADER, "obs.csv: has a header but no data rows"),
        ('units = "us"\n[vehicle]\nkind = "forwarder", x\n', "obs.csv: not a time study CSV"),
    ],
    ids=[
        "missing-column",
        "negative-time",
        "direction",
        "text",
        "empty-cell",
        "distance",
        "slope",
        "ragged",
        "empty-file",
        "no-rows",
        "not-csv",
    ],
)
def test_cli_refuses_bad_observations(tmp_path: Path, text: str, fragment: str) -> None:
    csv, out = write_csv(tmp_path, text), tmp_path / "out.toml"
    r = runner.invoke(app, ["calibrate", str(SKIDDER), str(csv), "-o", str(out)])
    assert r.exit_code == 2, r.output
    assert r.output.strip().count("\n") == 0, r.output  # one line
    assert fragment in r.output, r.output
    assert not out.exists()  # nothing written


def test_cli_refuses_binary_and_missing_files(tmp_path: Path) -> None:
    binary = tmp_path / "photo.png"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\xff\xfe")
    for path, fragment in (
        (binary, "photo.png: "),
        (tmp_path / "none.csv", "none.csv: no such file"),
    ):
        r = runner.invoke(app, ["calibrate", str(SKIDDER), str(path)])
        assert r.exit_code == 2 and fragment in r.output and r.output.strip().count("\n") == 0, (
            r.output
        )


def test_cli_refuses_to_overwrite_its_inputs(tmp_path: Path, legs: pd.DataFrame) -> None:
    scenario = tmp_path / "s.toml"
    scenario.write_bytes(SKIDDER.read_bytes())
    csv = tmp_path / "study.csv"
    legs.to_csv(csv, index=False)
    before = (scenario.read_bytes(), csv.read_bytes())
    for target, what in ((scenario, "is the scenario"), (csv, "is the observations CSV")):
        r = runner.invoke(app, ["calibrate", str(scenario), str(csv), "-o", str(target)])
        assert r.exit_code == 2 and what in r.output and "refusing to overwrite" in r.output, (
            r.output
        )
    r = runner.invoke(app, ["calibrate", str(scenario), str(csv), "--fit", "speed"])
    assert r.exit_code == 2 and "--fit speed: not one of" in r.output
    assert (scenario.read_bytes(), csv.read_bytes()) == before


def test_the_command_module_imports_no_heavy_library() -> None:
    code = (
        "import sys, skidpc.cli.calibrate\n"
        "heavy = ('numpy', 'scipy', 'pandas', 'matplotlib', 'pint', 'rich', 'pydantic')\n"
        "print(','.join(m for m in heavy if m in sys.modules))"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=False
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == ""


def test_observation_error_is_a_value_error(skidder: skidpc.Scenario) -> None:
    with pytest.raises(ObservationError, match=r"observations, row 1, column direction"):
        skidpc.calibrate(skidder, [{"distance": 100, "slope": 5, "direction": "up", "time": 30}])
    assert issubclass(ObservationError, ValueError)


def test_a_semicolon_csv_with_decimal_commas_reads_as_the_point_csv(
    tmp_path: Path, skidder: skidpc.Scenario, legs: pd.DataFrame
) -> None:
    """A spreadsheet's European export (``;`` between cells, ``237,7`` for 237.7): the
    same estimates as the comma-separated file with decimal points."""
    points, commas = tmp_path / "points.csv", tmp_path / "commas.csv"
    legs.to_csv(points, index=False)
    legs.to_csv(commas, index=False, sep=";", decimal=",")
    assert "," in commas.read_text().splitlines()[1]  # decimal commas written
    assert estimates(skidpc.calibrate(skidder, commas)) == estimates(
        skidpc.calibrate(skidder, points)
    )
