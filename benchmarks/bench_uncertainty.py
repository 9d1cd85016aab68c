"""Monte Carlo throughput: the array path against a loop of single runs (not a test).

For each bundled example, the turn weight becomes a triangular distribution (0.75, 1 and
1.35 times the file's value) and every segment's cone index a normal one (the file's
value, sd 20 %); ``skidpc.monte_carlo`` draws N of them (every draw a full analysis
through the array path, in chunks of 2,000) and a loop of ``skidpc.run(central.replace
(draw))`` analyses a sample of the same draws one at a time. Then N draws of a wheeled
10-segment trail (the cable skidder's three segments repeated; the aim: under 3 s).
Rates in draws per second, measured in this one run.

    python benchmarks/bench_uncertainty.py [--draws 10000] [--loop-sample 200]
"""

from __future__ import annotations

import argparse
import time
import tomllib
from pathlib import Path
from typing import Any

import skidpc
from skidpc.uncertainty import UncertainScenario

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))


def with_distributions(data: dict[str, Any]) -> dict[str, Any]:
    """The scenario with a triangular turn weight and normal cone indices."""
    w = data["operation"]["turn_weight"]
    data["operation"]["turn_weight"] = {
        "dist": "triangular",
        "low": 0.75 * w,
        "mode": w,
        "high": 1.35 * w,
    }
    for seg in data["segment"]:
        ci = seg["cone_index"]
        seg["cone_index"] = {"dist": "normal", "mean": ci, "sd": 0.2 * ci}
    return data


def ten_segments() -> dict[str, Any]:
    data = tomllib.loads((ROOT / "examples" / "cable_skidder.toml").read_text())
    data["segment"] = [dict(data["segment"][j % 3]) for j in range(10)]
    data["title"] = "Cable skidder, 10 segments"
    return with_distributions(data)


def loop_rate(unc: UncertainScenario, draws: dict[str, Any], sample: int) -> float:
    """Draws per second of a loop of single runs over the first ``sample`` draws."""
    start = time.perf_counter()
    for i in range(sample):
        variant = unc.scenario.replace({p: float(a[i]) for p, a in draws.items()})
        skidpc.run(variant)
    return sample / (time.perf_counter() - start)


def bench(name: str, unc: UncertainScenario, n: int, sample: int) -> tuple[float, float]:
    skidpc.monte_carlo(unc, 100, seed=1)  # warm up (imports, caches)
    start = time.perf_counter()
    mc = skidpc.monte_carlo(unc, n, seed=1)
    elapsed = time.perf_counter() - start
    rate = n / elapsed
    loop = loop_rate(unc, mc.samples, sample) if sample else float("nan")
    print(
        f"{name:28s} {len(unc.scenario.segment):3d} seg  {n:>7,} draws in {elapsed:6.3f} s = "
        f"{rate:>9,.0f}/s   loop {loop:>6,.1f}/s   ratio {rate / loop:>6,.0f}x   "
        f"failing {mc.failure_probability:6.2%}"
    )
    return elapsed, rate / loop


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--draws", type=int, default=10_000)
    parser.add_argument("--loop-sample", type=int, default=200)
    args = parser.parse_args()
    print(f"Monte Carlo, {args.draws:,} draws; loop of single runs over {args.loop_sample}")
    for path in EXAMPLES:
        data = with_distributions(tomllib.loads(path.read_text()))
        bench(path.name, skidpc.load_uncertain(data), args.draws, args.loop_sample)
    elapsed, _ = bench("10-segment wheeled trail", skidpc.load_uncertain(ten_segments()),
                       args.draws, args.loop_sample)  # fmt: skip
    verdict = "under" if elapsed < 3.0 else "OVER"
    print(f"10-segment wheeled trail: {elapsed:.3f} s for {args.draws:,} draws ({verdict} 3 s)")


if __name__ == "__main__":
    main()
