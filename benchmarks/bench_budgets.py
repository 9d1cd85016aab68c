"""The largest job each budget accepts, and the line that refuses one larger (not a test).

For each heavy entry point with a budget (docs/limits.md, "Budgets of the heavy
commands"), the largest job it accepts is run in a fresh process (so that the peak
resident memory is that job's own) on trails whose segments are all distinct (each slope
nudged by under 0.5 %, so that no search or evaluation is shared):

* ``monte_carlo``: 10,000 segments, a normal cone index on each, × 500 draws (5 M);
* ``sensitivity`` (Sobol', 512 base samples, two distributions: 2,048 rows): as many
  segments as the 5 M budget takes (2,441); and ``oat`` with a distribution on every
  segment's cone index (2 D + 1 rows of D = segments distributions): 1,580 segments;
* ``sweep``: 1,000 segments × 1,000 turn weights of the tracked skidder (1 M);
* ``run_batch``: 300 rows of a 10,000-segment trail (3 M, evaluated 100 rows a sweep);
* ``max_load``: 10,000 segments of a tracked skidder of 66,666 lb (2,000 turn weights:
  the 20 M of the budget).

It prints each job's wall and CPU time and peak memory against the 2 GB aim (issue 24),
then the one-line refusal of the same job one step larger.

    python benchmarks/bench_budgets.py [--only mc,sensitivity,oat,sweep,batch,maxload]
"""

from __future__ import annotations

import argparse
import multiprocessing
import resource
import time
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def trail(name: str, segments: int) -> dict[str, Any]:
    """The example ``name`` with its segments repeated to ``segments``, no two alike."""
    data: dict[str, Any] = tomllib.loads((EXAMPLES / f"{name}.toml").read_text())
    first = data["segment"]
    data["segment"] = [dict(first[i % len(first)]) for i in range(segments)]
    for i, seg in enumerate(data["segment"]):
        seg["slope"] = seg["slope"] + i / segments / 2
    return data


def job_mc() -> str:
    import skidpc
    from skidpc.uncertainty.montecarlo import MAX_SEGMENT_EVALUATIONS

    data = trail("cable_skidder", 10_000)
    for seg in data["segment"]:
        seg["cone_index"] = {"dist": "normal", "mean": seg["cone_index"], "sd": 20}
    draws = MAX_SEGMENT_EVALUATIONS // 10_000
    skidpc.monte_carlo(skidpc.load_uncertain(data), draws, seed=1).to_json()
    return f"monte_carlo: 10,000 segments × {draws:,} draws, cable skidder"


def _two_distributions(segments: int) -> dict[str, Any]:
    data = trail("cable_skidder", segments)
    tw = data["operation"]["turn_weight"]
    data["operation"]["turn_weight"] = {
        "dist": "triangular",
        "low": 0.75 * tw,
        "mode": tw,
        "high": 1.25 * tw,
    }
    first = data["segment"][0]
    first["cone_index"] = {"dist": "normal", "mean": first["cone_index"], "sd": 20}
    return data


#: Sobol' rows of the sensitivity job: N (D + 2), N = 512 (the default), D = 2 inputs.
SOBOL_ROWS = 512 * (2 + 2)
#: The tracked skidder's weight in the maximum-load job: the most grid points under budget.
MAXLOAD_WEIGHT = 66_666


def sobol_segments() -> int:
    """The most segments whose :data:`SOBOL_ROWS` rows are within the budget."""
    from skidpc.uncertainty.montecarlo import MAX_SEGMENT_EVALUATIONS

    return MAX_SEGMENT_EVALUATIONS // SOBOL_ROWS


def job_sensitivity() -> str:
    import skidpc

    rows, segments = SOBOL_ROWS, sobol_segments()
    skidpc.sensitivity(skidpc.load_uncertain(_two_distributions(segments)), "sobol").to_json()
    return f"sensitivity (sobol): {segments:,} segments × {rows:,} rows, cable skidder"


def _oat_segments() -> int:
    """The most segments s with s (2 s + 1) within the budget (one distribution each)."""
    from skidpc.uncertainty.montecarlo import MAX_SEGMENT_EVALUATIONS

    s = 1
    while (s + 1) * (2 * (s + 1) + 1) <= MAX_SEGMENT_EVALUATIONS:
        s += 1
    return s


def job_oat() -> str:
    import skidpc

    segments = _oat_segments()
    data = trail("cable_skidder", segments)
    for seg in data["segment"]:
        seg["cone_index"] = {"dist": "normal", "mean": seg["cone_index"], "sd": 20}
    skidpc.sensitivity(skidpc.load_uncertain(data), "oat").to_json()
    rows = 2 * segments + 1
    return f"sensitivity (oat): {segments:,} segments × {rows:,} rows, a distribution on each"


def job_sweep() -> str:
    import numpy as np

    import skidpc

    sc = skidpc.load(trail("tracked_skidder", 1_000))
    skidpc.sweep(sc, {"operation.turn_weight": np.linspace(2000, 8000, 1_000)})
    return "sweep: 1,000 segments × 1,000 variants, tracked skidder"


def job_batch() -> str:
    import numpy as np
    import pandas as pd

    import skidpc
    from skidpc.batch import run_batch

    table = pd.DataFrame({"operation.turn_weight": np.linspace(4000, 9000, 300)})
    run_batch(table, skidpc.load(trail("cable_skidder", 10_000)))
    return "batch: 300 rows × 10,000 segments, cable skidder"


def job_maxload() -> str:
    import skidpc
    from skidpc.analysis.maxload import grid_points

    data = trail("tracked_skidder", 10_000)
    data["vehicle"]["weight"] = MAXLOAD_WEIGHT
    data["max_load"] = {}
    skidpc.max_load(skidpc.load(data))
    points = grid_points(MAXLOAD_WEIGHT)
    return f"max_load: 10,000 segments × {points:,} turn weights, tracked skidder"


JOBS: dict[str, Callable[[], str]] = {
    "mc": job_mc,
    "sensitivity": job_sensitivity,
    "oat": job_oat,
    "sweep": job_sweep,
    "batch": job_batch,
    "maxload": job_maxload,
}


def measured(name: str) -> tuple[str, float, float, float]:
    """(label, wall s, CPU s, peak MB) of the job ``name``, run in this (fresh) process."""
    cpu, wall = time.process_time(), time.perf_counter()
    label = JOBS[name]()
    cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # kB on Linux
    return label, wall, cpu, peak


def refusals() -> list[str]:
    """The one line refusing each job one step larger."""
    import skidpc
    from skidpc.analysis.maxload import MaxLoadBudgetError
    from skidpc.analysis.maxload import check_budget as check_search
    from skidpc.api import SweepBudgetError, check_sweep_budget
    from skidpc.uncertainty.montecarlo import BudgetError, check_budget
    from skidpc.uncertainty.sensitivity import check_rows

    lines, oat = [], _oat_segments()
    checks: list[Callable[[], None]] = [
        lambda: check_budget(10_000, 501),
        lambda: check_rows(sobol_segments() + 1, "sobol", 512, 2),
        lambda: check_rows(oat + 1, "oat", 0, oat + 1),
        lambda: check_sweep_budget(1_000, 1_001),
    ]
    data = trail("tracked_skidder", 10_000)
    data["vehicle"]["weight"] = MAXLOAD_WEIGHT + 1  # 2,001 turn weights
    heavy = skidpc.load(data)
    checks.append(lambda: check_search(heavy))
    for check in checks:
        try:
            check()
            lines.append("ACCEPTED (expected a refusal)")
        except (BudgetError, SweepBudgetError, MaxLoadBudgetError) as exc:
            lines.append(exc.problems[0])
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default=",".join(JOBS), help="comma-separated jobs")
    names = [n for n in parser.parse_args().only.split(",") if n]
    context = multiprocessing.get_context("spawn")
    print("the largest accepted job of each budget, each in a fresh process")
    for name in names:
        with context.Pool(1) as pool:
            label, wall, cpu, peak = pool.apply(measured, (name,))
        verdict = "under" if peak < 2048 else "OVER"
        print(f"{label}: {wall:.1f} s ({cpu:.1f} s CPU), peak {peak:,.0f} MB ({verdict} 2 GB)")
    print("one step larger, refused:")
    for line in refusals():
        print(f"  {line}")


if __name__ == "__main__":
    main()
