"""``skidpc.batch.run_batch`` and ``skidpc batch``: real values, files in and out, the
atomic write and Dask's results against in-process."""

from __future__ import annotations

import math
import signal
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

import skidpc
from skidpc import batch
from skidpc.api import SUMMARY_FIELDS, max_load
from skidpc.batch import TableError, run_batch
from skidpc.cli import app
from skidpc.scenario import read_raw
from skidpc.scenario.distributions import Distributions
from skidpc.uncertainty import UncertainScenario, load_uncertain, monte_carlo

from .conftest import EXAMPLES

runner = CliRunner()
PRESET_MACHINE = "cable-skidder-cat-518-class"


def table() -> pd.DataFrame:
    """Two bases, a preset change, an empty cell, a star column, a bad row, a failure."""
    nan = math.nan
    return pd.DataFrame(
        {
            "scenario": ["cable_skidder.toml"] * 5
            + ["forwarder.toml"] * 2
            + ["cable_skidder.toml"],
            "vehicle.preset": [None, PRESET_MACHINE, None, None, None, None, None, None],
            "operation.turn_weight": [6000, 7000, nan, 9000, 50000, 20000, nan, 10000],
            "segment[2].cone_index": [120, 90, 80, -1, nan, nan, 60, nan],
            "segment[*].slope": [nan, nan, nan, nan, nan, -5, nan, 10],
        }
    )


def expected_scenario(row: pd.Series) -> skidpc.Scenario:
    """The row as a single scenario: its file (with the preset as its machine), replaced."""
    raw = read_raw(EXAMPLES / row["scenario"])
    if isinstance(row["vehicle.preset"], str):
        raw = {**raw, "vehicle": {"preset": row["vehicle.preset"]}}
    changes = {
        p: (int(v) if float(v).is_integer() else v)
        for p, v in row.items()
        if p not in ("scenario", "vehicle.preset") and not pd.isna(v)
    }
    return skidpc.load(raw).replace(changes)


def text(value: Any) -> Any:
    """A text cell, None where missing (pandas may hold it as NaN)."""
    return None if pd.isna(value) else value


def assert_row_is_the_run(got: pd.Series, result: skidpc.RunResult) -> None:
    assert bool(got["ok"]) == result.ok
    error = result.error
    assert text(got["error_code"]) == (None if error is None else error.code)
    assert got["error_segment"] == (-1 if error is None or error.segment is None else error.segment)
    if error is not None:
        assert got["error_message"] == f"row {got['row']}: {error.message}"
    for name in SUMMARY_FIELDS:
        want = None if result.summary is None else getattr(result.summary, name)
        if want is None:
            assert math.isnan(got[name]), name
        else:
            assert got[name] == pytest.approx(want, rel=1e-12, abs=1e-12), name
    for rut in result.rut or []:
        assert got[f"rut[{rut.index}].passes"] == rut.passes


def test_each_row_equals_run_of_its_replaced_scenario() -> None:
    t = table()
    out = run_batch(t, root=EXAMPLES, max_load=True)
    assert len(out) == len(t) and list(out["row"]) == list(range(1, len(t) + 1))
    pd.testing.assert_frame_equal(out[list(t.columns)], t)  # the inputs, as given
    for i, row in t.iterrows():
        got = out.iloc[int(i)]  # type: ignore[call-overload]
        if got["row"] == 4:  # the bad row: refused with its row number and path
            assert not got["ok"] and got["error_code"] == "invalid_input"
            assert got["error_message"] == (
                "row 4: segment[2].cone_index = -1: Input should be greater than 0"
            )
            assert math.isnan(got["max_load"]) and text(got["max_load_binding"]) is None
            continue
        sc = expected_scenario(row)
        assert_row_is_the_run(got, skidpc.run(sc))
        found = max_load(sc)
        assert got["max_load"] == found.turn_weight
        assert text(got["max_load_binding"]) == found.binding
        assert got["max_load_segment"] == found.segment
    assert not out["ok"][4] and out["error_segment"][4] == 1  # 50,000 lb: a physical failure
    assert out["production_mbf_per_hour"][1] != out["production_mbf_per_hour"][0]  # the preset


def test_base_scenario_and_refusals_by_group() -> None:
    t = pd.DataFrame(
        {
            "vehicle.preset": [None, "no-such-machine", None],
            "vehicle.weight": [25000, 25000, 1e9],
            "operation.suspension": [None, None, "floating"],
        }
    )
    base = skidpc.load(EXAMPLES / "cable_skidder.toml")
    out = run_batch(t, base)
    assert_row_is_the_run(out.iloc[0], skidpc.run(base.replace({"vehicle.weight": 25000})))
    assert (
        out["error_message"][1].startswith("row 2: ")
        and "vehicle.preset" in out["error_message"][1]
    )
    assert out["error_message"][2].startswith("row 3: operation.suspension = 'floating'")
    assert list(out["error_code"][1:]) == ["invalid_input"] * 2


def test_bases_of_one_kind_and_segment_count_share_one_evaluation(tmp_path: Path) -> None:
    import tomli_w

    raw = read_raw(EXAMPLES / "cable_skidder.toml")
    other = {**raw, "title": "another trail", "vehicle": {**raw["vehicle"], "weight": 24000}}
    other["vehicle"]["tires"] = {**raw["vehicle"]["tires"], "diameter": 60}
    other["segment"] = [dict(s) for s in raw["segment"]]
    other["segment"][0].update(cone_index=90, distance=420)
    other["segment"][1].update(slope=-15)
    other["segment"][2].update(soil="coarse")
    short = {**raw, "segment": raw["segment"][:2]}  # two segments: a base of its own
    for name, data in (("a.toml", raw), ("b.toml", other), ("c.toml", short)):
        (tmp_path / name).write_text(tomli_w.dumps(data))
    nan = math.nan
    t = pd.DataFrame(
        {
            "scenario": ["a.toml", "b.toml", "c.toml", "b.toml", "a.toml", "b.toml"],
            "operation.turn_weight": [6000, 7000, 8000, nan, 9000, 5000],
            "segment[*].cone_index": [nan, nan, nan, 70, 110, nan],
            "segment[1].cone_index": [nan, nan, nan, nan, nan, 200],
        }
    )
    groups, parts = batch.plan(t, None, tmp_path, None)
    assert len(groups) == 3 and len({p.group for p in parts}) == 2  # a and b merged
    assert {"vehicle.weight", "segment[1].distance", "segment[3].soil"} <= {
        p for part in parts for p in part.extra
    }
    out = run_batch(t, root=tmp_path, max_load=True)
    for i, row in t.iterrows():
        changes = {p: int(v) for p, v in row.items() if p != "scenario" and not pd.isna(v)}
        sc = skidpc.load(tmp_path / row["scenario"]).replace(changes)
        got = out.iloc[int(i)]  # type: ignore[call-overload]
        assert_row_is_the_run(got, skidpc.run(sc))
        assert got["max_load"] == max_load(sc).turn_weight


def test_a_table_that_cannot_run_is_refused_whole() -> None:
    with pytest.raises(TableError, match="turn_wieght"):
        run_batch(pd.DataFrame({"operation.turn_wieght": [1]}), EXAMPLES / "cable_skidder.toml")
    twice = pd.DataFrame([[1, 2]], columns=["operation.turn_weight"] * 2)
    with pytest.raises(TableError, match="given twice"):
        run_batch(twice, EXAMPLES / "cable_skidder.toml")
    with pytest.raises(TableError, match="no scenario"):
        run_batch(pd.DataFrame({"operation.turn_weight": [1]}))


def write_input(tmp_path: Path, fmt: str) -> Path:
    for name in ("cable_skidder.toml", "forwarder.toml"):
        (tmp_path / name).write_text((EXAMPLES / name).read_text())
    path = tmp_path / f"table.{fmt}"
    t = table()
    if fmt == "csv":
        t.to_csv(path, index=False)
    else:
        t.to_parquet(path, index=False)
    return path


@pytest.mark.parametrize(("fmt_in", "fmt_out"), [("csv", "parquet"), ("parquet", "csv")])
def test_cli_files_in_and_out(tmp_path: Path, fmt_in: str, fmt_out: str) -> None:
    path = write_input(tmp_path, fmt_in)
    output = tmp_path / f"results.{fmt_out}"
    done = runner.invoke(app, ["batch", str(path), "-o", str(output)])
    assert done.exit_code == 1, done.output  # a refused row and a failed one
    assert "8 rows: 6 ok, 1 failed physically (rows 5), 1 refused as invalid input (rows 4)" in (
        done.output
    )
    assert "row 4: segment[2].cone_index = -1" in done.output
    got = pd.read_csv(output) if fmt_out == "csv" else pd.read_parquet(output)
    want = batch.with_units(run_batch(batch.read_table(path), root=tmp_path))
    assert list(got.columns) == list(want.columns)  # turn_weight_lb, turn_time_min …
    for name in ["ok", "error_segment", "turn_weight_lb", "turn_time_min", "travel_time_min"]:
        np.testing.assert_allclose(got[name].astype(float), want[name].astype(float), rtol=1e-12)
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".")) == []


def test_written_tables_name_units_and_split_mixed_systems(tmp_path: Path) -> None:
    """Issue 22 item 7: a written table's result columns carry their units. A table of a
    US and an SI trail gets the mass columns twice (each row's value under its own
    system's name, empty under the other's); minutes are minutes in both systems."""
    for name in ("cable_skidder.toml", "cable_skidder_si.toml"):
        (tmp_path / name).write_text((EXAMPLES / name).read_text())
    path = tmp_path / "mixed.csv"
    rows = {"scenario": ["cable_skidder.toml", "cable_skidder_si.toml"]}
    pd.DataFrame({**rows, "operation.turn_weight": [6000, 3000]}).to_csv(path, index=False)
    output = tmp_path / "out.csv"
    done = runner.invoke(app, ["batch", str(path), "-o", str(output), "--max-load"])
    assert done.exit_code == 0, done.output
    got = pd.read_csv(output)
    columns = list(got.columns)
    assert "turn_weight" not in columns and "max_load" not in columns
    i = columns.index("turn_weight_lb")
    assert columns[i : i + 3] == ["turn_weight_lb", "turn_weight_kg", "turn_time_min"]
    assert "max_load_lb" in columns and "max_load_kg" in columns
    # the inputs as given (each row in its own units); US row: lb, SI row: kg
    assert got["operation.turn_weight"].tolist() == [6000, 3000]
    assert got["turn_weight_lb"][0] == 6000 and math.isnan(got["turn_weight_lb"][1])
    assert math.isnan(got["turn_weight_kg"][0]) and got["turn_weight_kg"][1] == pytest.approx(3000)
    want = run_batch(batch.read_table(path), root=tmp_path, max_load=True)
    assert got["max_load_lb"][0] == want["max_load"][0]
    assert got["max_load_kg"][1] == pytest.approx(want["max_load"][1], rel=1e-12)
    assert got["turn_time_min"].tolist() == pytest.approx(want["turn_time"].tolist(), rel=1e-12)
    # names that say their unit already, counts and flags are left as they are
    for name in ("production_mbf_per_hour", "cost_per_ccf", "rut[1].passes", "ok"):
        assert name in columns


def test_mc_columns_name_the_unit_of_their_field() -> None:
    frame = pd.DataFrame(
        {
            "units": ["si"],
            "mc.failure_probability": [0.5],
            "mc.turn_weight.p95": [1.0],
            "mc.turn_time.mean": [2.0],
            "mc.cost_per_m3.sd": [3.0],
        }
    )
    got = batch.with_units(frame)
    assert list(got.columns) == [
        "units",
        "mc.failure_probability",
        "mc.turn_weight_kg.p95",
        "mc.turn_time_min.mean",
        "mc.cost_per_m3.sd",
    ]


def test_cli_xlsx_and_exit_0(tmp_path: Path) -> None:
    path = tmp_path / "t.csv"
    pd.DataFrame({"operation.turn_weight": [6000, 8000]}).to_csv(path, index=False)
    output = tmp_path / "r.xlsx"
    base = str(EXAMPLES / "cable_skidder.toml")
    done = runner.invoke(app, ["batch", str(path), "--scenario", base, "-o", str(output)])
    assert done.exit_code == 0, done.output
    got = pd.read_excel(output, sheet_name="batch")
    assert list(got["turn_weight_lb"]) == [6000, 8000]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--workers", "0"], "--workers 0"),
        (["--workers", "2", "--dask", "tcp://127.0.0.1:1"], "give one of them"),
        (["-o", "out.txt"], ".csv, .parquet or .xlsx"),
        (["--scenario", "missing.toml"], "missing.toml"),
    ],
)
def test_cli_bad_option_exits_2(tmp_path: Path, args: list[str], message: str) -> None:
    path = write_input(tmp_path, "csv")
    done = runner.invoke(app, ["batch", str(path), *args])
    assert done.exit_code == 2 and message in done.output


def test_cli_bad_table_exits_2(tmp_path: Path) -> None:
    path = tmp_path / "t.csv"
    path.write_text("operation.turn_wieght\n5\n")
    done = runner.invoke(app, ["batch", str(path), "--scenario", str(EXAMPLES / "forwarder.toml")])
    assert done.exit_code == 2 and "did you mean 'turn_weight'" in done.output
    done = runner.invoke(app, ["batch", str(tmp_path / "none.parquet")])
    assert done.exit_code == 2 and "file not found" in done.output


def test_interrupted_run_leaves_no_output(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = write_input(tmp_path, "csv")
    output = tmp_path / "results.parquet"
    calls = []

    def interrupted(*args: Any, **kwargs: Any) -> Any:
        if calls:
            raise KeyboardInterrupt  # the second part: the user presses Ctrl-C
        calls.append(1)
        return evaluate(*args, **kwargs)

    evaluate = batch.evaluate_part
    monkeypatch.setattr(batch, "evaluate_part", interrupted)
    done = runner.invoke(app, ["batch", str(path), "-o", str(output)])
    assert done.exit_code != 0 and calls
    assert not output.exists()

    def half_written(frame: pd.DataFrame, target: Path) -> None:
        target.write_bytes(b"PAR1 half a file")
        raise KeyboardInterrupt

    monkeypatch.setattr(batch, "evaluate_part", evaluate)
    monkeypatch.setattr(batch, "write_table", half_written)
    done = runner.invoke(app, ["batch", str(path), "-o", str(output)])
    assert done.exit_code != 0
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["cable_skidder.toml", "forwarder.toml", "table.csv"]
    )


def uncertain_file(folder: Path) -> Path:
    """The cable skidder with its cone indexes and turn weight as distributions."""
    import tomli_w

    raw = read_raw(EXAMPLES / "cable_skidder.toml")
    for seg in raw["segment"]:
        seg["cone_index"] = {"dist": "normal", "mean": seg["cone_index"], "sd": 30}
    raw["operation"]["turn_weight"] = {"dist": "triangular", "low": 6e3, "mode": 8e3, "high": 11e3}
    path = folder / "uncertain.toml"
    path.write_text(tomli_w.dumps(raw))
    return path


def assert_mc_row(got: pd.Series, unc: UncertainScenario, draws: int, seed: int) -> None:
    want = monte_carlo(unc, draws, seed)
    assert got["mc.failure_probability"] == want.failure_probability
    for name, stats in want.summary.items():
        assert stats is not None
        for s in ("mean", "sd", "p5", "p50", "p95"):
            assert got[f"mc.{name}.{s}"] == pytest.approx(getattr(stats, s), rel=1e-12), name


def test_mc_rows_equal_monte_carlo_of_the_row(tmp_path: Path) -> None:
    path = uncertain_file(tmp_path)
    (tmp_path / "plain.toml").write_text((EXAMPLES / "cable_skidder.toml").read_text())
    t = pd.DataFrame(
        {
            "scenario": ["uncertain.toml"] * 3 + ["plain.toml"],
            "operation.turn_weight": [math.nan, 12000, 7000, 7000],
            "segment[2].cone_index": [math.nan, math.nan, -1, math.nan],
        }
    )
    out = run_batch(t, root=tmp_path, mc=300, seed=7)
    unc = load_uncertain(path)
    assert_mc_row(out.iloc[0], unc, 300, 7)  # no cell: the file's own Monte Carlo
    fixed = {p: d for p, d in unc.distributions.items() if p != "operation.turn_weight"}
    row2 = UncertainScenario(
        unc.scenario.replace({"operation.turn_weight": 12000}), Distributions(fixed)
    )
    assert_mc_row(out.iloc[1], row2, 300, 7)  # the row's cell fixes that field
    assert math.isnan(out["mc.failure_probability"][2])  # refused
    plain = out.iloc[3]  # no distribution: deterministic
    assert plain["mc.failure_probability"] == 0.0 and plain["mc.turn_time.sd"] == 0.0
    assert plain["mc.turn_time.p95"] == plain["turn_time"]


def test_cli_mc(tmp_path: Path) -> None:
    path = uncertain_file(tmp_path)
    t = tmp_path / "t.csv"
    pd.DataFrame({"operation.turn_weight": [7000, 9000]}).to_csv(t, index=False)
    out = tmp_path / "r.csv"
    args = ["batch", str(t), "--scenario", str(path), "--mc", "200", "--seed", "3", "-o", str(out)]
    done = runner.invoke(app, args)
    assert done.exit_code == 0, done.output
    assert "central values" not in done.output  # --mc draws the distributions
    got = pd.read_csv(out)
    assert list(got["mc.failure_probability"]) == list(
        run_batch(pd.read_csv(t), path, mc=200, seed=3)["mc.failure_probability"]
    )
    assert runner.invoke(app, [*args[:-2], "--mc", "0"]).exit_code == 2


@pytest.fixture
def deadline() -> Iterator[None]:
    """Fail instead of hanging if the local cluster does not answer in time."""

    def expired(*_: Any) -> None:
        raise TimeoutError("the local Dask cluster did not finish in 180 s")

    previous = signal.signal(signal.SIGALRM, expired)
    signal.alarm(180)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def test_dask_local_cluster_equals_in_process(deadline: None, tmp_path: Path) -> None:
    import dask
    from distributed import Client, LocalCluster

    rng = np.random.default_rng(14)
    n = 60
    t = pd.DataFrame(
        {
            "scenario": rng.choice(["uncertain.toml", "heavier.toml", "forwarder.toml"], n),
            "operation.turn_weight": rng.uniform(2000, 30000, n).round(1),
            "segment[*].cone_index": np.where(
                rng.random(n) < 0.2, np.nan, rng.uniform(-20, 250, n)
            ),
        }
    )
    text = uncertain_file(tmp_path).read_text()
    (tmp_path / "heavier.toml").write_text(text.replace("weight = 22000", "weight = 25000"))
    (tmp_path / "forwarder.toml").write_text((EXAMPLES / "forwarder.toml").read_text())
    assert len({p.group for p in batch.plan(t, None, tmp_path, None)[1]}) == 2  # merged
    options: dict[str, Any] = {"root": tmp_path, "max_load": True, "mc": 50}
    here = run_batch(t, **options)
    timeouts = {"distributed.comm.timeouts.connect": "20s", "distributed.comm.timeouts.tcp": "30s"}
    with (
        dask.config.set(timeouts),
        LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
        ) as cluster,
        Client(cluster, timeout="30s") as client,
    ):
        done: list[int] = []
        there = run_batch(t, **options, client=client, progress=done.append, partition_rows=17)
    pd.testing.assert_frame_equal(there, here)
    assert sum(done) == n and len(done) > 2
    assert (~here["ok"]).any() and here["ok"].any()
    assert 0 < here["mc.failure_probability"].mean() < 1


def test_a_semicolon_table_with_decimal_commas_reads_as_the_point_table(tmp_path: Path) -> None:
    """A spreadsheet's European export (``;`` between cells, ``-12,5`` for -12.5): the
    same table, and the same results, as the comma-separated file with points."""
    from skidpc.batch.files import read_table

    table = pd.DataFrame(
        {"operation.turn_weight": [6000.5, 8000.25], "segment[*].slope": [-12.5, 3.75]}
    )
    points, commas = tmp_path / "points.csv", tmp_path / "commas.csv"
    table.to_csv(points, index=False)
    table.to_csv(commas, index=False, sep=";", decimal=",")
    assert "-12,5" in commas.read_text()
    pd.testing.assert_frame_equal(read_table(commas), read_table(points))
    pd.testing.assert_frame_equal(read_table(commas), table)
