"""Throughput of the array path against a per-segment Python loop (not a test).

Evaluates N random valid wheeled segments and N/5 tracked segments (mobility and rut depth: pass loads, rut per
pass, round trips to the limit in closed form) through the array path in one call, and a
sample of the same segments one at a time through the same functions in a Python loop,
then prints both throughputs and their ratio, measured in this one run.

Then the public route: ``skidpc.sweep`` over 10,000 variants of each bundled example
(every variant a full analysis: validation, mobility, production, rut) against a loop of
``skidpc.run(scenario.replace(variant))`` over a sample of the same variants; and the
wheeled array core against the limit of its arithmetic on this core (each NumPy ufunc
call a pass over the arrays, at the rate of the simplest one, ``np.multiply``).

    python benchmarks/bench_segments.py [--n 100000] [--loop-sample 2000]
                                        [--variants 10000] [--run-sample 200]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np
import numpy.typing as npt

import skidpc
from skidpc.analysis.tracked import (
    TrackedInputs,
    TrackedSegments,
    track_rut_per_pass,
    tracked_segments,
)
from skidpc.analysis.wheeled import (
    WheeledInputs,
    wheel_pass_loads,
    wheeled_rut_per_pass,
    wheeled_segments,
)
from skidpc.models import rut
from skidpc.models.rut import cumulative_rut

ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]
#: Swept fields per bundled example: path → (low, high) of a uniform draw, file units.
SWEEPS: dict[str, dict[str, tuple[float, float]]] = {
    "cable_skidder.toml": {
        "operation.turn_weight": (2000, 12000),
        "segment[*].cone_index": (60, 240),
    },
    "cable_skidder_si.toml": {
        "operation.turn_weight": (900, 5500),
        "segment[*].cone_index": (400, 1650),
    },
    "forwarder.toml": {"operation.turn_weight": (8000, 30000), "segment[*].cone_index": (60, 240)},
    "clambunk_skidder.toml": {
        "operation.turn_weight": (8000, 30000),
        "segment[*].cone_index": (60, 240),
    },
    "tracked_skidder.toml": {
        "operation.turn_weight": (2000, 12000),
        "segment[*].cone_index": (60, 240),
    },
}

FloatArray = npt.NDArray[np.float64]
ArrayLike = npt.ArrayLike


def random_wheeled(n: int, seed: int = 1) -> tuple[WheeledInputs, dict[str, np.ndarray]]:
    """n random skidders over n segments, in the ranges of the trial scenarios."""
    rng = np.random.default_rng(seed)

    def u(lo: float, hi: float) -> np.ndarray:
        return rng.uniform(lo, hi, n)

    x = WheeledInputs(
        bogie=False,
        weight=u(18000, 30000),
        engine_power=u(100, 200),
        driveline_efficiency=u(70, 90),
        cg_x=u(40, 60),
        cg_height=u(35, 50),
        hitch_x=u(10, 25),
        hitch_height=u(50, 70),
        wheelbase=u(110, 140),
        ballast_per_front_wheel=0.0,
        diameter=u(60, 68),
        width=u(28, 31),
        rim_diameter=26.0,
        ply_rating=u(10, 16),
        front_inflation=u(18, 30),
        rear_inflation=u(18, 30),
        min_speed=1.5,
        max_speed=6.0,
        turn_weight=u(3000, 9000),
        log_length=u(30, 50),
        butt_first=True,
        log_model=0,
        skid_resistance=0.6,
        workpace=100.0,
        distance=u(100, 800),
        slope=u(-25, 15),
        cone_index=u(80, 240),
    )
    rut_inputs = {"slash": u(0, 18), "max_rut_depth": u(4, 8)}
    return x, rut_inputs


def evaluate(x: WheeledInputs, rut_inputs: dict[str, Any]) -> Any:
    r = wheeled_segments(x)
    loads = wheel_pass_loads(
        r.front_load, r.rear_load, r.unloaded_front_load, r.unloaded_rear_load, bogie=False
    )
    ruts = wheeled_rut_per_pass(loads, x.width, x.diameter, x.cone_index, rut_inputs["slash"])
    return r, cumulative_rut(ruts, rut_inputs["max_rut_depth"])


def take(x: WheeledInputs, i: int) -> WheeledInputs:
    return replace(
        x,
        **{
            f.name: (v[i] if isinstance(v := getattr(x, f.name), np.ndarray) else v)
            for f in fields(x)
        },
    )


def timed(fn: Callable[[], Any]) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=100_000, help="segments for the array path")
    parser.add_argument(
        "--loop-sample",
        type=int,
        default=2_000,
        help="segments evaluated one by one (the loop's rate is per segment)",
    )
    parser.add_argument("--variants", type=int, default=10_000, help="variants per sweep")
    parser.add_argument("--run-sample", type=int, default=200, help="variants run one by one")
    args = parser.parse_args()
    x, rut_inputs = random_wheeled(args.n)
    evaluate(take(x, 0), {k: v[0] for k, v in rut_inputs.items()})  # warm-up (grids, caches)
    r, outcome = evaluate(x, rut_inputs)
    ok = float(np.mean(r.failure == 0))
    t_array = min(timed(lambda: evaluate(x, rut_inputs)) for _ in range(3))
    m = min(args.loop_sample, args.n)

    def loop() -> None:
        for i in range(m):
            evaluate(take(x, i), {k: v[i] for k, v in rut_inputs.items()})

    t_loop = timed(loop)
    array_rate = args.n / t_array
    loop_rate = m / t_loop
    print(f"wheeled segments (mobility + rut depth), {ok:.1%} of them without a failure")
    print(f"  array path : {args.n:>9,d} segments in {t_array:8.3f} s = {array_rate:14,.0f} seg/s")
    print(f"  python loop: {m:>9,d} segments in {t_loop:8.3f} s = {loop_rate:14,.0f} seg/s")
    print(f"  ratio array/loop: {array_rate / loop_rate:,.0f}x")
    tracked_report(args.n, m)
    arithmetic_limit_report(x, rut_inputs, t_array / args.n)
    sweep_report(args.variants, args.run_sample)
    maxload_report(1_000, 50)


# ----------------------------------------------------------------------------- tracked
@dataclass(frozen=True)
class TrackedBenchmark:
    """Random machines over random segments (one machine per segment) and the rut inputs."""

    x: TrackedInputs
    wheels_per_side: FloatArray
    wheel_diameter: FloatArray
    slash: FloatArray
    max_rut_depth: FloatArray


def tracked_inputs(n: int, seed: int = 1) -> TrackedBenchmark:
    """n random valid crawlers (60–160 hp class, rigid and flexible, 1–4 gears) over n
    random segments, in the ranges of the trial scenarios (model-notes §9)."""
    rng = np.random.default_rng(seed)

    def u(lo: float, hi: float) -> FloatArray:
        return rng.uniform(lo, hi, n)

    L = u(80, 110)
    flex = rng.random(n) < 0.25
    rollers = rng.integers(4, 8, n).astype(float)
    road = rng.integers(4, 7, n).astype(float)
    base_v = np.array([1.4, 2.3, 3.4, 4.9])
    base_p = np.array([15000.0, 9100.0, 6200.0, 4300.0])
    size = u(0.9, 1.8)[:, None]
    x = TrackedInputs(
        weight=u(15000, 32000),
        engine_power=u(70, 160),
        cg_x=L * u(0.42, 0.5),
        cg_height=u(25, 35),
        hitch_x=L + u(10, 25),
        hitch_height=u(50, 60),
        track_length=L,
        track_width=u(16, 22),
        grouser_height=u(1.2, 2.5),
        shoe_area=u(100, 160),
        track_rollers=np.where(flex, 0.0, rollers),
        road_wheels=np.where(flex, road, 0.0),
        flexible=flex,
        min_clearance=u(12, 18),
        powershift=rng.random(n) < 0.5,
        compaction_resistance_factor=1.0,
        gear_speed=base_v * u(0.95, 1.3)[:, None],
        gear_pull=base_p * size,
        turn_weight=u(3000, 9000),
        log_length=u(30, 45),
        butt_first=True,
        log_model=0,
        skid_resistance=0.6,
        workpace=100.0,
        distance=u(100, 500),
        slope=u(-25, 25),
        cone_index=u(80, 250),
        coarse=rng.random(n) < 0.3,
        multiple=rng.random(n) < 0.3,
    )
    return TrackedBenchmark(
        x=x,
        wheels_per_side=np.where(flex, road, rollers),
        wheel_diameter=u(7, 12),
        slash=u(0, 10),
        max_rut_depth=u(4, 8),
    )


def tracked_take(b: TrackedBenchmark, i: int) -> TrackedBenchmark:
    """The i-th segment of :func:`tracked_inputs` alone (arrays of length 1)."""

    def take(v: Any) -> Any:
        arr = np.asarray(v)
        return arr[i : i + 1] if arr.ndim >= 1 else v

    x = TrackedInputs(**{f.name: take(getattr(b.x, f.name)) for f in fields(TrackedInputs)})
    return TrackedBenchmark(
        x, take(b.wheels_per_side), take(b.wheel_diameter), take(b.slash), take(b.max_rut_depth)
    )


def tracked_evaluate(b: TrackedBenchmark) -> tuple[TrackedSegments, rut.RutOutcome]:
    """Mobility of both directions and the rut depth (rut per pass, round trips to the
    limit in closed form) of every segment, through the array path."""
    r = tracked_segments(b.x)
    gcw = np.stack([r.unloaded.gross_weight, r.loaded.gross_weight], axis=-1)
    x = b.x

    def col(v: ArrayLike) -> FloatArray:
        return np.asarray(v, dtype=float)[..., None]

    per_pass = track_rut_per_pass(
        gcw,
        col(b.wheels_per_side),
        col(x.track_width),
        col(x.track_length),
        col(x.shoe_area),
        col(b.wheel_diameter),
        col(x.cone_index),
        col(b.slash),
    )
    return r, rut.cumulative_rut(per_pass, b.max_rut_depth)


def tracked_report(n: int, m: int) -> None:
    """Tracked segments through the array path and a per-segment loop."""
    x = tracked_inputs(n)
    tracked_evaluate(tracked_take(x, 0))
    t_array = min(timed(lambda: tracked_evaluate(x)) for _ in range(3))

    def loop() -> None:
        for i in range(m):
            tracked_evaluate(tracked_take(x, i))

    t_loop = timed(loop)
    array_rate, loop_rate = n / t_array, m / t_loop
    print("tracked segments (both directions, mobility + rut depth)")
    print(f"  array path : {n:>9,d} segments in {t_array:8.3f} s = {array_rate:14,.0f} seg/s")
    print(f"  python loop: {m:>9,d} segments in {t_loop:8.3f} s = {loop_rate:14,.0f} seg/s")
    print(f"  ratio array/loop: {array_rate / loop_rate:,.0f}x")


class _Counted(np.ndarray):
    """An array that counts the NumPy calls made on it and the elements they produce."""

    calls = 0
    elements = 0

    def __array_ufunc__(self, ufunc: Any, method: str, *inputs: Any, **kwargs: Any) -> Any:
        plain = [i.view(np.ndarray) if isinstance(i, _Counted) else i for i in inputs]
        if "out" in kwargs:
            kwargs["out"] = tuple(
                o.view(np.ndarray) if isinstance(o, _Counted) else o for o in kwargs["out"]
            )
        return _count(getattr(ufunc, method)(*plain, **kwargs))

    def __array_function__(self, func: Any, types: Any, args: Any, kwargs: Any) -> Any:
        return _count(func._implementation(*args, **kwargs))


def _count(out: Any) -> Any:
    first = out[0] if isinstance(out, tuple) and out else out
    _Counted.calls += 1
    _Counted.elements += int(np.size(first)) if isinstance(first, np.ndarray) else 0
    return _wrap(out)


def _wrap(out: Any) -> Any:
    if isinstance(out, tuple | list):
        return type(out)(_wrap(o) for o in out)
    if isinstance(out, np.ndarray) and not isinstance(out, _Counted):
        return out.view(_Counted)
    return out


def element_operations(x: WheeledInputs, rut_inputs: dict[str, Any]) -> tuple[int, float]:
    """NumPy calls of one wheeled evaluation and the elements they produce per segment.

    The inputs are viewed as :class:`_Counted` (and ``np.asarray`` keeps the view while
    counting), so every ufunc, operator and array function the core runs is counted with
    the size of its result; the counted run's speeds are checked equal to a plain run's.
    """
    n = np.asarray(x.weight).size
    counted = replace(
        x,
        **{
            f.name: np.asarray(getattr(x, f.name)).view(_Counted)
            for f in fields(x)
            if np.ndim(getattr(x, f.name))
        },
    )
    _Counted.calls = _Counted.elements = 0
    plain_asarray, np.asarray = np.asarray, np.asanyarray  # type: ignore[assignment]
    try:
        r, _ = evaluate(counted, {k: np.asarray(v).view(_Counted) for k, v in rut_inputs.items()})
    finally:
        np.asarray = plain_asarray  # type: ignore[assignment]
    same = np.array_equal(r.speed.view(np.ndarray), evaluate(x, rut_inputs)[0].speed)
    assert same, "the counted evaluation must compute the same numbers"
    return _Counted.calls, _Counted.elements / n


def arithmetic_limit_report(
    x: WheeledInputs, rut_inputs: dict[str, Any], per_segment: float
) -> None:
    """The wheeled core against the limit of its arithmetic on one core: every NumPy call
    is a pass over arrays, so a segment costs at least (elements it produces) × (time of
    one element of the simplest pass, ``np.multiply`` of two arrays of the same size)."""
    calls, elements = element_operations(x, rut_inputs)
    n = np.asarray(x.weight).size
    a, b = np.random.default_rng(2).random((2, n))
    t_element = min(timed(lambda: np.multiply(a, b)) for _ in range(20)) / n
    limit = 1.0 / (elements * t_element)
    print("wheeled array core against the limit of its arithmetic (one core)")
    print(
        f"  {calls:,d} NumPy calls per evaluation, {elements:,.0f} element operations per "
        f"segment; np.multiply: {1 / t_element:,.0f} elements/s"
    )
    print(
        f"  limit {limit:12,.0f} seg/s; measured {1 / per_segment:12,.0f} seg/s "
        f"({limit * per_segment:.2f}x the limit's time)"
    )


def random_trail(n: int, seed: int = 4) -> skidpc.Scenario:
    """The bundled cable skidder on a trail of n random segments, with a [max_load] table."""
    import tomllib

    raw = tomllib.loads((ROOT / "examples" / "cable_skidder.toml").read_text())
    rng = np.random.default_rng(seed)
    raw["segment"] = [
        {"distance": float(d), "slope": float(g), "cone_index": float(c), "max_rut_depth": 6.0}
        for d, g, c in zip(
            rng.uniform(50, 500, n), rng.uniform(-30, 25, n), rng.uniform(80, 240, n), strict=True
        )
    ]
    raw["max_load"] = {}
    return skidpc.load(raw).to_us()


def maxload_report(n: int, sample: int) -> None:
    """The maximum-load search (C-3) on n random segments through the array path (one
    evaluation of loads x segments per step) against one search per segment in a loop."""
    from skidpc.analysis.maxload import max_load

    trail = random_trail(n)
    max_load(random_trail(2))  # warm-up
    t_array = timed(lambda: max_load(trail))

    def loop() -> None:
        for j in range(sample):
            max_load(trail.replace({}).model_copy(update={"segment": [trail.segment[j]]}))

    t_loop = timed(loop)
    array_rate, loop_rate = n / t_array, sample / t_loop
    print(f"maximum-load search (C-3) on {n:,d} random segments")
    print(f"  array path : {array_rate:12,.0f} segments/s ({t_array:.3f} s)")
    print(f"  loop       : {loop_rate:12,.0f} segments/s ({sample} one-segment searches)")
    print(f"  ratio array/loop: {array_rate / loop_rate:,.0f}x")


def sweep_rates(
    sc: skidpc.Scenario, columns: dict[str, FloatArray], sample: int
) -> tuple[float, float]:
    """Variants per second of skidpc.sweep and of a loop of skidpc.run(replace())."""
    skidpc.sweep(sc, {p: c[:10] for p, c in columns.items()})  # warm-up (imports, grids)
    variants = len(next(iter(columns.values())))
    t_sweep = min(timed(lambda: skidpc.sweep(sc, columns)) for _ in range(3))

    def loop() -> None:
        for i in range(sample):
            skidpc.run(sc.replace({p: float(c[i]) for p, c in columns.items()}))

    return variants / t_sweep, sample / timed(loop)


def sweep_report(variants: int, sample: int) -> None:
    """skidpc.sweep over ``variants`` variants of each example against a loop of runs."""
    print(
        f"skidpc.sweep ({variants:,d} variants) against a loop of "
        f"skidpc.run(replace()) ({sample} variants)"
    )
    for name, swept in SWEEPS.items():
        sc = skidpc.load(ROOT / "examples" / name)
        rng = np.random.default_rng(3)
        columns = {p: rng.uniform(lo, hi, variants) for p, (lo, hi) in swept.items()}
        sweep_rate, run_rate = sweep_rates(sc, columns, sample)
        print(
            f"  {name:24s} sweep {sweep_rate:11,.0f}/s  run loop {run_rate:8,.0f}/s  "
            f"ratio {sweep_rate / run_rate:6,.0f}x"
        )


if __name__ == "__main__":
    main()
