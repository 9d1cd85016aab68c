"""The maximum load for the conditions (extensions.md C-3), through the array path.

A turn weight L is feasible on segment j when segment j, run at ``turn_weight = L`` with
every extension the scenario enables, has no error diagnostic, both slips are at most
``max_slip``, the axle limits hold, with braking both stopping speeds reach MinSpeed, and
with ``required_trips`` the rut limit is reached no sooner. Segments are independent in
the model (each one's mobility and rut depend on its own inputs), so one evaluation of the
whole trail over a grid of loads — a sweep with the loads on the variant axis — gives the
feasibility of every segment at every load at once; each bisection step is one more
evaluation, for the trail and the segments whose bracket is still wider than 1 lb.

The search reads feasibility alone (:func:`feasibility`): the model core runs without
what no condition reads (production, travel time, contact stresses, the load-exceeds
message's C4, speed ceilings; the rut analysis only with ``required_trips``), the part of
it that does not depend on the load (the unloaded direction) once per search, and the
binding constraints are integer codes (:func:`limit_codes`, :func:`code_names`). It gives
the codes of :func:`binding_codes` of a full evaluation (tests/test_maxload_speed.py).

The grid costs segments × grid points segment evaluations: a search over more than
:data:`MAX_SEARCH_EVALUATIONS` is refused before anything is evaluated
(:func:`check_budget`, :class:`MaxLoadBudgetError`), and an accepted one evaluates its grid
in chunks of at most :data:`CHUNK_CELLS` (:data:`TRACKED_CHUNK_CELLS` on tracked machines;
about 0.9 KB of memory per segment evaluation on wheeled machines, 1.6 KB on tracked ones);
the chunks give the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import numpy.typing as npt

from ..models import rut
from ..results import MaxLoad, SegmentMaxLoad, built
from ..scenario import Scenario
from ..scenario.errors import BudgetError, over_the_limit
from .machine import MachineModel
from .pipeline import Evaluation, as_rows, evaluate, machine_model, summary_of
from .values import ScenarioValues, require_us

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
IntArray = npt.NDArray[np.intp]

GRID_STEP = 100.0  # lb
CAP_FACTOR = 3.0  # the grid ends at the largest point <= 3 x the empty machine's weight
TOLERANCE = 1.0  # lb, the bisection stops when the bracket is this narrow
DEFAULT_MAX_SLIP = 0.55
#: Binding constraints after the error diagnostic's own code, in the order C-3 ranks them.
BINDING_ORDER = (
    "max_slip_exceeded",
    "rear_front_ratio_exceeded",
    "axle_load_exceeded",
    "stopping_speed_below_min",
    "rut_trips_short",
)
_TURN_WEIGHT = ("operation", "turn_weight", None)
#: Segments × grid points a search may evaluate (time: some 4-10 µs each on one core).
MAX_SEARCH_EVALUATIONS = 20_000_000
#: Segments × grid points of one evaluation of the grid (memory: under 0.1 GB). Smaller
#: arrays stay in the processor's caches and in the allocator's heap: with 100,000 a
#: 10,000-segment forwarder search took 1.4 million page faults and 3.4 s of system time
#: (10.5 s in all), with 25,000 30,000 faults and 0.2 s (6.7 s in all).
CHUNK_CELLS = 25_000
#: The same for a tracked machine, whose evaluation is mostly the reaction solve's
#: iterations (fewer larger chunks: fewer passes of its loop; 16.6 -> 15.2 s for 10,000
#: segments with 100,000; its work arrays are reused, so the pages are not faulted again).
TRACKED_CHUNK_CELLS = 100_000


class MaxLoadBudgetError(BudgetError):
    """A maximum-load search over :data:`MAX_SEARCH_EVALUATIONS`."""

    def __init__(self, line: str, evaluations: int):
        super().__init__("max_load", line, evaluations, MAX_SEARCH_EVALUATIONS)


def grid_points(weight: float) -> int:
    """Turn weights of the grid of a machine of ``weight`` lb: 0 to the cap every 100 lb."""
    return int(np.floor(CAP_FACTOR * weight / GRID_STEP)) + 1


def check_budget(us: Scenario) -> None:
    """Raise :class:`MaxLoadBudgetError` when the search of the US scenario ``us`` would
    evaluate more than :data:`MAX_SEARCH_EVALUATIONS` (segments × grid points)."""
    segments, points = len(us.segment), grid_points(float(us.vehicle.weight))
    cells = segments * points
    if cells <= MAX_SEARCH_EVALUATIONS:
        return
    most = MAX_SEARCH_EVALUATIONS // points
    line = (
        f"max_load: {segments:,} segments × {points:,} turn weights (0 to 3 × the machine's "
        f"weight every 100 lb) is {over_the_limit(cells, MAX_SEARCH_EVALUATIONS)}; "
        f"use a shorter trail (at most {most:,} "
        "segments for this machine: join segments of the same slope and soil)"
    )
    raise MaxLoadBudgetError(line, cells)


@dataclass(frozen=True)
class Limits:
    """The [max_load] table's limits in US units (None: not given)."""

    max_slip: float = DEFAULT_MAX_SLIP
    required_trips: int | None = None
    max_rear_front_ratio: float | None = None
    max_front_axle_load: float | None = None
    max_rear_axle_load: float | None = None

    @classmethod
    def of(cls, sc: Scenario) -> Limits:
        table = getattr(sc, "max_load", None)
        values = {k: getattr(table, k, None) for k in cls.__dataclass_fields__}
        if values["required_trips"] is None:  # [operation] required_trips is the default
            values["required_trips"] = sc.operation.required_trips
        return cls(**{k: v for k, v in values.items() if v is not None})


def _evaluate(us: Scenario, loads: FloatArray) -> Evaluation:
    return evaluate(ScenarioValues(us, {_TURN_WEIGHT: np.asarray(loads, dtype=float)}))


def code_names(model: MachineModel) -> list[str | None]:
    """The binding constraint of each integer code of :func:`limit_codes`: 0 feasible
    (None), then the model's checks (``failure``'s own numbers), the rut limit not below
    the clearance and the limits of :data:`BINDING_ORDER`."""
    return [None, *(c.code for c in model.checks), "rut_exceeds_clearance", *BINDING_ORDER]


def limit_codes(
    model: MachineModel,
    segments: Any,
    blocked: BoolArray | None,
    passes: npt.NDArray[Any] | None,
    limits: Limits,
) -> IntArray:
    """The binding constraint of every (load, segment) as an integer code (names:
    :func:`code_names`): 0 where feasible, else the error's check or the first violated
    limit. ``blocked``: the rut limit is not below the clearance (None: no rut analysis);
    ``passes``: round trips before the rut limit (None: not asked)."""
    m = model.limits(segments)
    out: IntArray = np.asarray(segments.failure, dtype=np.intp)
    first_limit = len(model.checks) + 1
    if blocked is not None:  # a limit not below the clearance refuses the rut analysis
        out = np.where((out == 0) & blocked, first_limit, out)
    with np.errstate(invalid="ignore", divide="ignore"):
        slip = np.maximum(m["slip"], m["unloaded_slip"]) > limits.max_slip
        ratio = axle = stopping = trips = None
        if limits.max_rear_front_ratio is not None:
            ratio = m["rear_load"] / m["front_load"] > limits.max_rear_front_ratio
        if limits.max_front_axle_load is not None:
            axle = (
                np.maximum(m["front_load"], m["unloaded_front_load"]) > limits.max_front_axle_load
            )
        if limits.max_rear_axle_load is not None:
            rear = np.maximum(m["rear_load"], m["unloaded_rear_load"]) > limits.max_rear_axle_load
            axle = rear if axle is None else axle | rear
        stopping = m.get("stopping_short")
        if limits.required_trips is not None and passes is not None:
            trips = passes < limits.required_trips
    for k, violated in enumerate((slip, ratio, axle, stopping, trips)):
        if violated is not None:
            out = np.where((out == 0) & np.asarray(violated, dtype=bool), first_limit + 1 + k, out)
    return out


def binding_codes(ev: Evaluation, limits: Limits) -> npt.NDArray[Any]:
    """The binding constraint of every (load, segment) of an evaluation: None where
    feasible, else the error's code or the first violated limit of :data:`BINDING_ORDER`."""
    blocked = passes = None
    if ev.rut is not None:
        blocked, passes = ev.max_rut_depth >= ev.clearance[:, None], ev.rut.passes
    codes = limit_codes(ev.model, ev.segments, blocked, passes, limits)
    out: npt.NDArray[Any] = np.array(code_names(ev.model), dtype=object)[codes]
    return out


def feasibility(
    values: ScenarioValues,
    limits: Limits,
    rows_alike: bool = False,
    memo: dict[str, Any] | None = None,
) -> IntArray:
    """:func:`limit_codes` of every variant and segment of ``values``, from the model core
    run for what feasibility reads alone (no production, travel time or log outputs, the
    rut analysis only for ``required_trips``): the numbers of :func:`binding_codes` of a
    full evaluation. ``rows_alike``: the variants differ only in the turn weight (and
    ``memo`` keeps what does not depend on it for the next evaluation of these segments)."""
    sc = values.scenario
    model = machine_model(sc)
    S = len(sc.segment)
    inputs = replace(model.inputs(values), feasibility=True, rows_alike=rows_alike, memo=memo)
    segments = as_rows(model.segments(inputs), S)
    blocked = passes = None
    if _wants_rut(values):
        V = segments.failure.shape[0]
        max_rut = np.broadcast_to(np.reshape(values.segment("max_rut_depth"), (-1, S)), (V, S))
        clearance = np.asarray(model.clearance(values), dtype=float).reshape(-1)
        blocked = max_rut >= np.broadcast_to(clearance, (V,))[:, None]
        if limits.required_trips is not None:
            passes = rut.cumulative_rut(model.pass_ruts(values, segments), max_rut).passes
    return limit_codes(model, segments, blocked, passes, limits)


def _wants_rut(values: ScenarioValues) -> bool:
    """``scenario.wants_rut``, read once per scenario (it looks at every segment)."""
    wants = values.cache.get(" wants_rut")
    if wants is None:
        wants = values.cache[" wants_rut"] = values.scenario.wants_rut
    return bool(wants)


@dataclass
class _Trail:
    """A US scenario under search: its limits, model and what its evaluations share."""

    us: Scenario
    limits: Limits
    cache: dict[str, Any] = field(default_factory=dict)  # ScenarioValues.cache
    memo: dict[str, Any] = field(default_factory=dict)  # the model core's, across loads
    columns: dict[str, Any] = field(default_factory=dict)  # each segment field, an array

    def __post_init__(self) -> None:
        self.names = code_names(machine_model(self.us))

    def codes(self, loads: FloatArray) -> IntArray:
        """:func:`feasibility` of the whole trail at each of ``loads`` (loads × segments)."""
        columns: dict[Any, Any] = {_TURN_WEIGHT: np.asarray(loads, dtype=float)}
        values = ScenarioValues(self.us, columns, cache=self.cache)
        return feasibility(values, self.limits, rows_alike=True, memo=self.memo)

    def alone(self, segments: list[int], loads: FloatArray) -> IntArray:
        """Code of segment ``segments[k]`` run alone at ``loads[k]``, every k."""
        return feasibility(_one_segment(self.us, segments, loads, self.columns), self.limits)[:, 0]


def grid_bindings(us: Scenario, limits: Limits, grid: FloatArray) -> npt.NDArray[Any]:
    """:func:`binding_codes` over ``grid`` × segments (by :func:`grid_codes`)."""
    trail = _Trail(us, limits)
    out: npt.NDArray[Any] = np.array(trail.names, dtype=object)[grid_codes(trail, grid)]
    return out


def grid_codes(trail: _Trail, grid: FloatArray) -> IntArray:
    """:func:`limit_codes` over ``grid`` × segments, evaluated in chunks of grid points of
    at most :data:`CHUNK_CELLS` segment evaluations (:data:`TRACKED_CHUNK_CELLS` for a
    tracked machine; rows are independent)."""
    cells = TRACKED_CHUNK_CELLS if trail.us.is_tracked else CHUNK_CELLS
    rows = max(1, cells // max(1, len(trail.us.segment)))
    parts = [trail.codes(grid[i : i + rows]) for i in range(0, grid.size, rows)]
    return parts[0] if len(parts) == 1 else np.concatenate(parts, axis=0)


def _first_failing(codes: IntArray, names: list[str | None]) -> tuple[int | None, str | None]:
    """(1-based segment, code) of the first segment that fails in a row, or (None, None)."""
    failing = np.flatnonzero(codes)
    if failing.size == 0:
        return None, None
    return int(failing[0]) + 1, names[int(codes[failing[0]])]


@dataclass
class _Search:
    """Grid outcome of one feasibility row (a segment, or the whole trail)."""

    feasible: BoolArray  # over the grid

    def extremes(self) -> tuple[int | None, int | None, bool]:
        idx = np.flatnonzero(self.feasible)
        if idx.size == 0:
            return None, None, True
        lo, hi = int(idx[0]), int(idx[-1])
        return lo, hi, bool(self.feasible[lo : hi + 1].all())


def _bisect(
    trail: _Trail, a: FloatArray, b: FloatArray, rows: list[int | None]
) -> tuple[FloatArray, FloatArray]:
    """Bisect every bracket [a, b] (a feasible, b not, or the reverse) until b − a ≤ 1 lb,
    the rows still narrowing in one evaluation per step; row k tests segment ``rows[k]``
    (None: the trail). Returns the feasible and the infeasible end of each bracket."""
    good, bad = a.copy(), b.copy()
    while True:
        narrowing = np.abs(bad - good) > TOLERANCE
        if not narrowing.any():
            return good, bad
        mid = (good + bad) / 2.0
        which = np.flatnonzero(narrowing)
        found = _row_codes(trail, mid[which], [rows[k] for k in which.tolist()])
        ok = np.zeros(mid.size, dtype=bool)
        ok[which] = [_passes(row) for row in found]
        good = np.where(narrowing & ok, mid, good)
        bad = np.where(narrowing & ~ok, mid, bad)


def _passes(codes: Any) -> bool:
    """A row's codes (a trail's array, or a segment's int) say feasible."""
    return codes == 0 if isinstance(codes, int) else not codes.any()


_SEGMENT_FIELDS = ("distance", "slope", "cone_index", "soil", "traffic", "slash")


def _one_segment(
    us: Scenario, segments: list[int], loads: FloatArray, columns: dict[str, Any] | None = None
) -> ScenarioValues:
    """Segment ``segments[k]`` alone at ``loads[k]``, every k as one variant: the
    one-segment trail of C-3, with the segment's fields swept over a one-segment scenario.
    ``columns`` keeps each field of every segment as an array, for the next call."""
    columns = {} if columns is None else columns
    fields = _SEGMENT_FIELDS + (("max_rut_depth",) if us.wants_rut else ())
    first = us.segment[0].model_copy(update={} if us.wants_rut else {"max_rut_depth": None})
    base = us.model_copy(update={"segment": [first]})
    swept: dict[Any, Any] = {_TURN_WEIGHT: np.asarray(loads, dtype=float)}
    for name in fields:
        if name not in columns:
            values = [getattr(seg, name) for seg in us.segment]
            columns[name] = np.array(values, dtype=object if name in ("soil", "traffic") else float)
        swept[("segment", name, 0)] = columns[name][segments]
    return ScenarioValues(base, swept)


def _row_codes(trail: _Trail, loads: FloatArray, rows: list[int | None]) -> list[Any]:
    """The codes of each row at its load: a trail row's over every segment (an array), a
    segment row's own code (the segment run alone)."""
    out: list[Any] = [None] * len(rows)
    whole = [k for k, j in enumerate(rows) if j is None]
    alone = [k for k, j in enumerate(rows) if j is not None]
    if whole:
        for k, codes in zip(whole, trail.codes(loads[whole]), strict=True):
            out[k] = codes
    if alone:
        own = trail.alone([int(rows[k]) for k in alone], loads[alone])  # type: ignore[arg-type]
        for k, code in zip(alone, own.tolist(), strict=True):
            out[k] = code
    return out


def _refine(
    trail: _Trail, grid: FloatArray, searches: list[_Search], rows: list[int | None]
) -> list[dict[str, Any]]:
    """Maximum, minimum, binding constraint and contiguity of every search row."""
    ext = [s.extremes() for s in searches]
    n = len(rows)
    up_a = np.array([grid[e[1]] if e[1] is not None else 0.0 for e in ext])
    up_b = np.where(
        [e[1] is not None and e[1] < grid.size - 1 for e in ext], up_a + GRID_STEP, up_a
    )
    down_good = np.array([grid[e[0]] if e[0] is not None else 0.0 for e in ext])
    down_bad = np.where(
        [e[0] is not None and e[0] > 0 for e in ext], down_good - GRID_STEP, down_good
    )
    good, bad = _bisect(
        trail, np.concatenate([up_a, down_good]), np.concatenate([up_b, down_bad]), rows * 2
    )
    # the reasons: at the final infeasible end, or at L = 0 where nothing passes
    asked = [k for k, e in enumerate(ext) if e[1] is None or e[1] < grid.size - 1]
    loads = np.array([grid[0] if ext[k][1] is None else bad[k] for k in asked])
    final: list[Any] = [None] * n
    for k, codes in zip(asked, _row_codes(trail, loads, [rows[k] for k in asked]), strict=True):
        final[k] = codes
    out: list[dict[str, Any]] = []
    for k, (low, high, contiguous) in enumerate(ext):
        found: dict[str, Any] = {"turn_weight": None, "min_turn_weight": None}
        seg: int | None
        code: str | None
        if high is not None and high == grid.size - 1:
            seg, code = None, "search_limit"
            found["turn_weight"] = float(grid[high])
        else:
            seg, code = _reason(final[k], rows[k], trail.names)
            found["turn_weight"] = None if high is None else float(good[k])
        if high is not None:
            found["min_turn_weight"] = None if low == 0 else float(good[n + k])
        out.append(
            {
                "turn_weight": found["turn_weight"],
                "segment": seg,
                "binding": code,
                "min_turn_weight": found["min_turn_weight"],
                "contiguous": contiguous,
            }
        )
    return out


def _reason(codes: Any, j: int | None, names: list[str | None]) -> tuple[int | None, str | None]:
    if j is None:
        return _first_failing(codes, names)
    return j + 1, names[int(codes)]


def max_load(sc: Scenario) -> MaxLoad:
    """The C-3 maximum load of a US scenario (US units), with each segment's own."""
    from .._memory import keep_freed_memory

    keep_freed_memory()  # in the console script: its chunks' temporaries stay in the heap
    with np.errstate(all="ignore"):  # an overflow: null with not_finite (.finite)
        return _max_load(sc)


def _max_load(sc: Scenario) -> MaxLoad:
    us = require_us(sc, "max_load")
    check_budget(us)
    distinct, first, inverse = _distinct_segments(us)
    found = _search(_Trail(distinct, Limits.of(us)))
    trail = dict(found[-1])
    if trail["segment"] is not None:  # the first failing distinct segment comes first
        trail["segment"] = int(first[trail["segment"] - 1]) + 1
    summary = None
    if trail["turn_weight"] is not None:  # of the whole trail
        summary = summary_of(_evaluate(us, np.array([trail["turn_weight"]])))
    own = [
        SegmentMaxLoad(index=u + 1, **{k: v for k, v in f.items() if k != "segment"})
        for u, f in enumerate(found[:-1])
    ]
    segments = [  # a segment given again: its distinct one's outcome, under its own index
        own[u] if u == j else built(SegmentMaxLoad, {**own[u].__dict__, "index": j + 1})
        for j, u in enumerate(inverse.tolist())
    ]
    return MaxLoad(**trail, segments=segments, summary=summary)


def _search(trail: _Trail) -> list[dict[str, Any]]:
    """The grid and the bisections: each segment's outcome (``segment`` 1-based), then the
    trail's."""
    grid = np.arange(grid_points(float(trail.us.vehicle.weight)), dtype=float) * GRID_STEP
    feasible = grid_codes(trail, grid) == 0
    S = feasible.shape[1]
    rows: list[int | None] = [*range(S), None]
    searches = [_Search(feasible[:, j]) for j in range(S)] + [_Search(feasible.all(axis=1))]
    return _refine(trail, grid, searches, rows)


def _distinct_segments(us: Scenario) -> tuple[Scenario, npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """The trail with each distinct segment once (in the order they first appear), the
    index of each one's first appearance and, per segment, its distinct segment. Segments
    are independent in the model, so a segment given twice has one search, the same for
    both; the trail's first failing segment is the first appearance of the first failing
    distinct one."""
    keys: dict[str, int] = {}
    inverse = []
    for seg in us.segment:
        inverse.append(keys.setdefault(repr(tuple(seg.__dict__.values())), len(keys)))
    inv = np.array(inverse, dtype=np.intp)
    first = np.unique(inv, return_index=True)[1].astype(np.intp)
    if len(keys) == len(us.segment):
        return us, first, inv
    distinct = us.model_copy(update={"segment": [us.segment[j] for j in first.tolist()]})
    return distinct, first, inv
