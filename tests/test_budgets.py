"""Budgets of sweep, batch and the maximum-load search (docs/limits.md): a job over its
limit is refused in one line, before anything is evaluated; an accepted one evaluated in
chunks gives the same numbers as one evaluation."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
import tomli_w
from typer.testing import CliRunner

import skidpc
from skidpc.analysis import maxload
from skidpc.api import MAX_SWEEP_EVALUATIONS, SweepBudgetError
from skidpc.batch import run_batch
from skidpc.cli import app
from skidpc.scenario import ScenarioError

from .conftest import EXAMPLES

runner = CliRunner()


def raw(segments: int, **vehicle: Any) -> dict[str, Any]:
    data = tomllib.loads((EXAMPLES / "cable_skidder.toml").read_text())
    first = data["segment"]
    data["segment"] = [dict(first[i % len(first)]) for i in range(segments)]
    data["vehicle"].update(vehicle)
    return data


def heavy(segments: int = 10_000) -> dict[str, Any]:
    """A search of 10,000 segments × 3,001 turn weights: 30 M, over the 20 M limit."""
    data = raw(segments, weight=100_000)
    data["max_load"] = {}
    return data


def write(tmp_path: Path, data: dict[str, Any]) -> Path:
    p = tmp_path / "s.toml"
    p.write_bytes(tomli_w.dumps(data).encode())
    return p


def one_line(exc: ScenarioError) -> str:
    (line,) = exc.problems
    assert "\n" not in line
    return line


def test_a_sweep_over_its_budget_is_refused_in_one_line() -> None:
    sc = skidpc.load(raw(1_000))
    with pytest.raises(SweepBudgetError) as err:
        skidpc.sweep(sc, {"operation.turn_weight": np.linspace(1000, 8000, 1_001)})
    line = one_line(err.value)
    # 1,001,000 rounds to "1 M", the limit's own text: said in full
    assert line.startswith(
        "sweep: 1,000 segments × 1,001 variants is 1,001,000 segment evaluations"
    )
    assert "the limit is 1 M" in line and "at most 1,000 on this trail" in line
    assert isinstance(err.value, ScenarioError) and err.value.limit == MAX_SWEEP_EVALUATIONS
    assert err.value.source == "sweep"


def test_a_product_over_its_budget_is_refused_before_it_is_built() -> None:
    sc = skidpc.load(raw(10))
    lists = {"operation.turn_weight": np.arange(1e4), "segment[*].cone_index": np.arange(1e4)}
    with pytest.raises(SweepBudgetError) as err:
        skidpc.grid(sc, lists)
    assert one_line(err.value).startswith("sweep: 10 segments × 100,000,000 variants")


def test_a_sweep_at_its_budget_is_accepted() -> None:
    sc = skidpc.load(raw(2))
    from skidpc.api import check_sweep_budget

    check_sweep_budget(2, MAX_SWEEP_EVALUATIONS // 2)  # no error
    frame = skidpc.sweep(sc, {"operation.turn_weight": [4000.0, 8000.0]})
    assert len(frame) == 2


def test_a_max_load_search_over_its_budget_is_refused_in_one_line() -> None:
    sc = skidpc.load(heavy())
    with pytest.raises(maxload.MaxLoadBudgetError) as err:
        skidpc.max_load(sc)
    line = one_line(err.value)
    assert line.startswith("max_load: 10,000 segments × 3,001 turn weights")
    assert "30 M segment evaluations; the limit is 20 M" in line
    assert "at most 6,664 segments for this machine" in line
    with pytest.raises(maxload.MaxLoadBudgetError):
        skidpc.run(sc)  # [max_load] in run


@pytest.mark.parametrize("command", ["maxload", "run", "rut"])
def test_the_commands_refuse_an_oversized_search_with_exit_2(tmp_path: Path, command: str) -> None:
    data = heavy()
    for s in data["segment"]:
        s.setdefault("max_rut_depth", 6.0)
    p = write(tmp_path, data)
    result = runner.invoke(app, [command, str(p)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = [x for x in result.output.strip().splitlines() if x.strip()]
    assert len(lines) == 1 and "max_load: 10,000 segments × 3,001" in lines[0], result.output


def test_batch_max_load_refuses_an_oversized_search(tmp_path: Path) -> None:
    p = write(tmp_path, heavy())
    table = tmp_path / "t.csv"
    pd.DataFrame({"operation.turn_weight": [4000, 6000]}).to_csv(table, index=False)
    result = runner.invoke(app, ["batch", str(table), "--scenario", str(p), "--max-load"])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert "max_load: 10,000 segments × 3,001" in result.output


def test_batch_max_load_checks_the_heaviest_rows_search_not_only_the_base(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # the base, 22,000 lb on 10,000 segments: 10,000 × 661 turn weights = 6.6 M, accepted;
    # a row of 100,000 lb: 10,000 × 3,001 = 30 M, over the 20 M limit, refused up front
    import skidpc.api

    searched: list[object] = []
    search = skidpc.api.max_load
    monkeypatch.setattr(skidpc.api, "max_load", lambda sc: searched.append(sc) or search(sc))
    p = write(tmp_path, raw(10_000))
    table = tmp_path / "t.csv"
    pd.DataFrame({"vehicle.weight": [22_000, 100_000]}).to_csv(table, index=False)
    result = runner.invoke(app, ["batch", str(table), "--scenario", str(p), "--max-load"])
    assert result.exit_code == 2, result.output
    assert "max_load: 10,000 segments × 3,001" in result.output
    assert searched == []  # refused before the first row's search (it took ~10 s)


def test_the_grid_in_chunks_gives_the_same_maximum_load(monkeypatch: pytest.MonkeyPatch) -> None:
    data = raw(7)
    data["max_load"] = {"max_slip": 0.3}
    sc = skidpc.load(data)
    whole = skidpc.max_load(sc).model_dump()
    monkeypatch.setattr(maxload, "CHUNK_CELLS", 50)  # 7 grid points per evaluation
    assert skidpc.max_load(sc).model_dump() == whole


def test_a_batch_in_chunks_gives_the_same_rows(monkeypatch: pytest.MonkeyPatch) -> None:
    import skidpc.batch as batch

    table = pd.DataFrame(
        {
            "operation.turn_weight": np.linspace(1000, 30000, 23),
            "segment[2].cone_index": np.linspace(40, 250, 23),
        }
    )
    base = EXAMPLES / "cable_skidder.toml"
    whole = run_batch(table, base)
    monkeypatch.setattr(batch, "MAX_SWEEP_EVALUATIONS", 10)  # 3 rows of 3 segments a sweep
    chunked = run_batch(table, base)
    pd.testing.assert_frame_equal(chunked, whole)
    assert not whole["ok"].all() and whole["ok"].any()  # failures and successes both


def test_the_budget_benchmark_sizes_its_jobs_at_each_budgets_edge() -> None:
    """``benchmarks/bench_budgets.py`` measures jobs at each budget's edge: each accepted,
    and the same job one step larger refused in one line."""
    from skidpc.analysis.maxload import MAX_SEARCH_EVALUATIONS, grid_points
    from skidpc.uncertainty.montecarlo import MAX_SEGMENT_EVALUATIONS

    from .conftest import benchmark_module

    bench = benchmark_module("bench_budgets")
    # oat: s segments with a distribution each evaluate s (2 s + 1) rows × segments
    # 1,580 × 3,161 = 4,994,380 ≤ 5 M < 1,581 × 3,163 = 5,000,703
    s = bench._oat_segments()
    assert s == 1_580 and s * (2 * s + 1) <= MAX_SEGMENT_EVALUATIONS
    # Sobol': 512 × (2 + 2) = 2,048 rows; 5 M // 2,048 = 2,441 segments (4,999,168)
    assert (bench.SOBOL_ROWS, bench.sobol_segments()) == (2_048, 2_441)
    # max_load: 66,666 lb → floor(3 × 66,666 / 100) + 1 = floor(1,999.98) + 1 = 2,000 turn
    # weights × 10,000 segments = 20 M, the limit; 1 lb more: floor(2,000.01) + 1 = 2,001
    assert grid_points(bench.MAXLOAD_WEIGHT) == 2_000
    assert 10_000 * grid_points(bench.MAXLOAD_WEIGHT) == MAX_SEARCH_EVALUATIONS
    four = bench.trail("cable_skidder", 4)["segment"]  # segments 1 and 4: one example's
    assert four[3]["slope"] == four[0]["slope"] + 3 / 4 / 2  # nudged by i / segments / 2
    lines = bench.refusals()
    assert len(lines) == 5 and all("the limit is" in line for line in lines), lines
    assert lines[0].startswith("draws: 10,000 segments × 501 draws is 5.01 M")
    assert lines[1].startswith("samples: 2,442 segments × 2,048 rows")
    assert lines[2].startswith("inputs: 1,581 segments × 3,163 rows")
    assert lines[4].startswith("max_load: 10,000 segments × 2,001 turn weights")


def test_a_count_over_the_limit_never_reads_as_the_limit() -> None:
    from skidpc.scenario.errors import evaluation_count, over_the_limit

    assert over_the_limit(10_000_000, 5_000_000) == ("10 M segment evaluations; the limit is 5 M")
    # 5,001,216 rounds to 3 digits as "5 M": said in full
    assert over_the_limit(5_001_216, 5_000_000).startswith("5,001,216 segment evaluations")
    # no exponent: 999,999,999 is 1,000 M (not "1e+03 M"), 2.048e9 is 2,048 M
    assert [evaluation_count(n) for n in (999_999, 18_874_368, 999_999_999, 2_048_000_000)] == [
        "999,999",
        "18.9 M",
        "1,000 M",
        "2,048 M",
    ]


@pytest.mark.parametrize(
    ("args", "head", "advice"),
    [
        # Morris: r (D + 1) = 50 × 21 = 1,050 rows × 10,000 segments = 10.5 M;
        # at most 5 M // 10,000 // 21 = 23 trajectories
        ((10_000, "morris", 50, 20), "samples: 10,000 segments × 1,050 rows (Morris: r = 50", "at most 23 on"),
        # one at a time: 2 × 10,000 + 1 = 20,001 rows; at most (500 - 1) // 2 = 249 inputs
        ((10_000, "oat", 0, 10_000), "inputs: 10,000 segments × 20,001 rows (one at a time", "at most 249 on"),
        # Sobol' of 10,002 rows a sample: not one sample fits 500 rows
        ((10_000, "sobol", 8, 10_000), "samples: 10,000 segments × 80,016 rows", "even one sample"),
    ],
)  # fmt: skip
def test_a_sensitivity_over_its_budget_says_which_count_to_lower(
    args: tuple[int, str, int, int], head: str, advice: str
) -> None:
    from skidpc.uncertainty.montecarlo import BudgetError
    from skidpc.uncertainty.sensitivity import check_rows

    with pytest.raises(BudgetError) as err:
        check_rows(*args)
    line = one_line(err.value)
    assert line.startswith(head) and advice in line and err.value.source == "sensitivity"
    if args[1] != "sobol":  # the same job on a trail 100 times shorter is accepted
        check_rows(args[0] // 100, *args[1:])
