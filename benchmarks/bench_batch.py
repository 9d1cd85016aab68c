"""Benchmark of ``skidpc batch`` (not a test): rows per second in-process, on a local Dask
cluster, and against a loop of ``skidpc.run(base.replace(row))``.

    python benchmarks/bench_batch.py                       # 10,000 rows over 2 bases
    python benchmarks/bench_batch.py --rows 100000 --segments 10
    python benchmarks/bench_batch.py --max-load-rows 400   # the C-3 search per row too
    python benchmarks/bench_batch.py --mc-rows 400         # 1,000 Monte Carlo draws per row
    python benchmarks/bench_batch.py --files 200           # 200 trail files of one kind

The table varies the turn weight, every segment's cone index and slope, and the machine
weight over two bases (the cable skidder and the forwarder of ``examples/``, their
segments repeated to ``--segments`` when given). The loop runs a sample of rows and its rate
is extrapolated. The Dask times exclude the cluster's start, printed apart.
"""

from __future__ import annotations

import argparse
import logging
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

import skidpc
from skidpc.batch import run_batch

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
BASES = ("cable_skidder.toml", "forwarder.toml")


def base_files(folder: Path, segments: int | None) -> None:
    """The two bases in ``folder``, their segments repeated to ``segments`` if given."""
    import tomli_w

    for name in BASES:
        raw = skidpc.scenario.read_raw(EXAMPLES / name)
        if segments is not None:
            raw["segment"] = [raw["segment"][j % len(raw["segment"])] for j in range(segments)]
        (folder / name).write_text(tomli_w.dumps(raw))


def make_table(rows: int, seed: int = 2000) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    scenario = rng.choice(BASES, rows)
    skidder = scenario == BASES[0]
    return pd.DataFrame(
        {
            "scenario": scenario,
            "operation.turn_weight": np.where(
                skidder, rng.uniform(2000, 14000, rows), rng.uniform(8000, 30000, rows)
            ).round(0),
            "vehicle.weight": np.where(
                skidder, rng.uniform(18000, 26000, rows), rng.uniform(30000, 42000, rows)
            ).round(0),
            "segment[*].cone_index": rng.uniform(40, 250, rows).round(1),
            "segment[*].slope": rng.uniform(-25, 15, rows).round(1),
        }
    )


def loop(table: pd.DataFrame, root: Path, with_max_load: bool = False) -> float:
    """Seconds for a loop of ``run(base.replace(row))`` (and ``max_load``) over ``table``."""
    bases = {name: skidpc.load(root / name) for name in BASES}
    start = time.perf_counter()
    for row in table.to_dict("records"):
        sc = bases[row.pop("scenario")]
        try:
            variant = sc.replace(row)
        except skidpc.ScenarioError:
            continue
        skidpc.run(variant)
        if with_max_load:
            skidpc.api.max_load(variant)
    return time.perf_counter() - start


def timed(table: pd.DataFrame, root: Path, **kwargs: Any) -> tuple[float, pd.DataFrame]:
    start = time.perf_counter()
    out = run_batch(table, root=root, **kwargs)
    return time.perf_counter() - start, out


def report(label: str, rows: int, seconds: float, reference: float | None = None) -> float:
    rate = rows / seconds
    ratio = "" if reference is None else f"   x{rate / reference:,.1f} the loop"
    print(f"  {label:<34} {rows:>8,} rows {seconds:9.2f} s {rate:12,.0f} rows/s{ratio}")
    return rate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=10_000)
    parser.add_argument("--segments", type=int, default=None)
    parser.add_argument("--sample", type=int, default=300, help="rows of the loop")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--max-load-rows", type=int, default=0)
    parser.add_argument("--mc-rows", type=int, default=0)
    parser.add_argument("--draws", type=int, default=1000)
    parser.add_argument("--files", type=int, default=0, help="trail files of one kind")
    args = parser.parse_args()

    import tempfile

    from distributed import Client, LocalCluster

    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        base_files(root, args.segments)
        table = make_table(args.rows)
        segs = args.segments or "the examples'"
        print(f"skidpc batch: {args.rows:,} rows over {len(BASES)} bases, {segs} segments")
        run_batch(table.head(50), root=root)  # warm up (imports, first evaluation)
        if args.files:
            files_bench(root, args)
        loop_rate = report(
            "loop of run(replace())", args.sample, loop(table.head(args.sample), root)
        )
        seconds, here = timed(table, root)
        report("run_batch in-process", args.rows, seconds, loop_rate)
        print(f"  ok rows: {int(here['ok'].sum()):,} of {args.rows:,}")
        start = time.perf_counter()
        with (
            LocalCluster(
                n_workers=args.workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=logging.ERROR,
            ) as cluster,
            Client(cluster) as client,
        ):
            print(
                f"  local cluster of {args.workers} processes started in "
                f"{time.perf_counter() - start:.1f} s"
            )
            run_batch(table.head(50), root=root, client=client)  # warm the workers
            seconds, there = timed(table, root, client=client)
            report(f"run_batch --workers {args.workers}", args.rows, seconds, loop_rate)
            pd.testing.assert_frame_equal(there, here)
            print("  results identical to in-process")
            if args.max_load_rows:
                small = table.head(args.max_load_rows)
                print(f"with max_load, {len(small):,} rows:")
                sample = small.head(min(args.sample, 100))
                ml_loop = report("loop of run + max_load", len(sample), loop(sample, root, True))
                seconds, ml_here = timed(small, root, max_load=True)
                report("run_batch --max-load in-process", len(small), seconds, ml_loop)
                seconds, ml_there = timed(small, root, max_load=True, client=client)
                report(
                    f"run_batch --max-load --workers {args.workers}", len(small), seconds, ml_loop
                )
                pd.testing.assert_frame_equal(ml_there, ml_here)
            if args.mc_rows:
                mc_bench(table.head(args.mc_rows), root, client, args)


def files_bench(root: Path, args: argparse.Namespace) -> None:
    """``--files`` cable-skidder trails (their segments' lengths, slopes and cone indexes
    drawn), the rows spread over them: merged into one evaluation per partition."""
    import tomli_w

    from skidpc.batch import plan

    rng = np.random.default_rng(7)
    raw = skidpc.scenario.read_raw(root / BASES[0])
    names = [f"trail{k}.toml" for k in range(args.files)]
    for name in names:
        for seg in raw["segment"]:
            seg.update(distance=float(rng.integers(100, 900)), slope=float(rng.integers(-30, 15)))
            seg.update(cone_index=float(rng.integers(60, 250)))
        (root / name).write_text(tomli_w.dumps(raw))
    table = make_table(args.rows).assign(scenario=rng.choice(names, args.rows))
    table = table.drop(columns=["segment[*].cone_index", "segment[*].slope"])
    table["operation.turn_weight"] = table["operation.turn_weight"].clip(2000, 14000)
    table["vehicle.weight"] = table["vehicle.weight"].clip(18000, 26000)
    parts = plan(table, None, root, None)[1]
    print(
        f"{args.rows:,} rows over {args.files} trail files of one kind "
        f"({len({p.group for p in parts})} evaluation set, {len(parts)} partitions):"
    )
    sample = table.head(args.sample)
    bases = {name: skidpc.load(root / name) for name in names}
    start = time.perf_counter()
    for row in sample.to_dict("records"):
        skidpc.run(bases[row.pop("scenario")].replace(row))
    loop_rate = report("loop of run(replace())", len(sample), time.perf_counter() - start)
    seconds, _ = timed(table, root)
    report("run_batch in-process", args.rows, seconds, loop_rate)


def mc_bench(table: pd.DataFrame, root: Path, client: Any, args: argparse.Namespace) -> None:
    """``--mc`` on the cable skidder with distributions: in-process and on the cluster."""
    raw = skidpc.scenario.read_raw(root / BASES[0])
    for seg in raw["segment"]:
        seg["cone_index"] = {"dist": "normal", "mean": seg["cone_index"], "sd": 30}
    import tomli_w

    (root / "uncertain.toml").write_text(tomli_w.dumps(raw))
    table = table.drop(columns=["segment[*].cone_index"]).assign(scenario="uncertain.toml")
    print(f"with --mc {args.draws} (cone index of every segment drawn), {len(table):,} rows:")
    run_batch(table.head(5), root=root, mc=args.draws)  # warm up (scipy)
    seconds, here = timed(table, root, mc=args.draws)
    report("run_batch --mc in-process", len(table), seconds)
    seconds, there = timed(table, root, mc=args.draws, client=client)
    report(f"run_batch --mc --workers {args.workers}", len(table), seconds)
    pd.testing.assert_frame_equal(there, here)


if __name__ == "__main__":
    main()
