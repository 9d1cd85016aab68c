"""One analysis pipeline for every machine family: a machine model over a trail profile.

:func:`machine_model` chooses the family of a scenario (the only place that does);
:func:`evaluate` runs the model's array core once for one scenario or for every variant of
a sweep (a leading variant axis) and derives, as arrays, the first failure, the production
summary and the rut analysis; :func:`result_of` turns one variant of an evaluation into the
typed :class:`~skidpc.results.RunResult` (US units). Single runs and sweeps share every
line of it, so they give the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, is_dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ..models import production, rut
from ..results import (
    Diagnostic,
    RunResult,
    RutResult,
    SegmentResult,
    Summary,
    built,
)
from ..scenario import Scenario
from . import diagnostics as diag
from .finite import cost_notes, finite_result, finite_summary
from .machine import Factors, MachineModel, column, finite_columns, unit_factor
from .values import ScenarioValues, require_us

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]


def machine_model(sc: Scenario) -> MachineModel:
    """The machine model of a scenario's vehicle family (the one place that chooses)."""
    if sc.is_tracked:
        from .tracked import MODEL as TRACKED

        return TRACKED
    from .wheeled import MODEL as WHEELED

    return WHEELED


def analyze_wheeled(sc: Scenario) -> RunResult:
    """Run a wheeled scenario given in US units (the result in US units; TypeError for an
    SI scenario). :func:`skidpc.run` takes any units."""
    return result_of(evaluate(ScenarioValues(require_us(sc, "analyze_wheeled"))))


def analyze_tracked(sc: Scenario) -> RunResult:
    """Run a tracked scenario given in US units (the result in US units; TypeError for an
    SI scenario). :func:`skidpc.run` takes any units."""
    return result_of(evaluate(ScenarioValues(require_us(sc, "analyze_tracked"))))


def as_rows(obj: Any, count: int) -> Any:
    """Every array of a model's result reshaped to ``(variants, count)`` (views)."""
    if obj is None:
        return None
    if is_dataclass(obj) and not isinstance(obj, type):
        return type(obj)(**{f.name: as_rows(getattr(obj, f.name), count) for f in fields(obj)})
    if isinstance(obj, tuple):  # a NamedTuple of arrays
        return type(obj)(*(as_rows(v, count) for v in obj))
    return np.reshape(obj, (-1, count))


def _per_variant(value: Any, variants: int) -> FloatArray:
    return np.broadcast_to(np.asarray(value, dtype=float).reshape(-1), (variants,))


@dataclass(frozen=True, eq=False, repr=False)  # arrays: no == or repr
class Evaluation:
    """A machine model over a profile for ``V`` variants (US units; arrays ``(V, ...)``).

    first_failure : 0-based segment of the first mobility failure, -1 if none;
    summary : production fields (NaN where the mobility analysis failed);
    rut_blocked : 0-based segment whose ``max_rut_depth`` is not below the clearance, -1;
    rut : the closed-form rut outcome per segment, None when the rut analysis is not asked.
    """

    model: MachineModel
    values: ScenarioValues
    segments: Any
    first_failure: IntArray
    summary: dict[str, FloatArray]
    max_rut_depth: FloatArray
    clearance: FloatArray
    rut_blocked: IntArray
    rut: rut.RutOutcome | None

    @property
    def variants(self) -> int:
        return int(self.first_failure.shape[0])

    @property
    def ok(self) -> npt.NDArray[np.bool_]:
        """As ``RunResult.ok``: no mobility failure and the rut limits below the clearance."""
        return (self.first_failure < 0) & (self.rut_blocked < 0)


def _first(mask: npt.NDArray[np.bool_]) -> IntArray:
    """0-based index of the first True along the last axis, -1 where none."""
    return np.where(mask.any(axis=-1), np.argmax(mask, axis=-1), -1).astype(np.intp)


#: Volume units of the production summary: weight_per_<unit> gives production_<unit>_per_hour
#: and cost_per_<unit> (m3 is the contract's later addition, scenario-format.md).
VOLUME_UNITS = ("mbf", "ccf", "m3")


def summarize(values: ScenarioValues, travel_time: FloatArray) -> dict[str, FloatArray]:
    """The production summary of model-notes §4 from the travel time of a turn [min], (V,)."""
    op = values.operation
    t2 = production.turn_time(travel_time, values.terminal_time())
    lbs = production.pounds_per_hour(op("turn_weight"), t2, op("delay"))
    V = travel_time.shape[0]
    out = {"turn_weight": _per_variant(op("turn_weight"), V), "turn_time": t2}
    for unit in VOLUME_UNITS:  # a volume unit without its log weight gives NaN (null)
        weight = values.optional("operation", f"weight_per_{unit}")
        weight = weight[:, 0] if isinstance(weight, np.ndarray) else weight  # (V, 1) → (V,)
        with np.errstate(invalid="ignore"):
            out[f"production_{unit}_per_hour"] = production.volume_per_hour(lbs, weight)
            out[f"cost_per_{unit}"] = production.cost_per_unit(op("operating_cost"), lbs, weight)
    out["travel_time"] = travel_time
    return {k: _per_variant(v, V) for k, v in out.items()}


def evaluate(values: ScenarioValues) -> Evaluation:
    """Run the scenario's machine model over its profile for every variant of ``values``.

    NumPy's floating-point warnings are silenced: a number that overflows becomes null
    with a ``not_finite`` diagnostic in the result (:mod:`.finite`)."""
    with np.errstate(all="ignore"):
        return _evaluate(values)


def _evaluate(values: ScenarioValues) -> Evaluation:
    sc = values.scenario
    model = machine_model(sc)
    S = len(sc.segment)
    segs = as_rows(model.segments(model.inputs(values)), S)
    failure = segs.failure
    V = failure.shape[0]
    first = _first(failure != 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        summary = summarize(values, np.sum(segs.travel_time, axis=-1))
    failed = first >= 0
    summary = {k: np.where(failed, np.nan, v) for k, v in summary.items()}
    max_rut = np.broadcast_to(np.reshape(values.segment("max_rut_depth"), (-1, S)), (V, S))
    clearance = _per_variant(model.clearance(values), V)
    rut_blocked = _first(max_rut >= clearance[:, None]) if sc.wants_rut else np.full(V, -1)
    outcome = None
    if sc.wants_rut:
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            outcome = rut.cumulative_rut(model.pass_ruts(values, segs), max_rut)
    return Evaluation(
        model,
        values,
        segs,
        first,
        summary,
        max_rut,
        clearance,
        rut_blocked.astype(np.intp),
        outcome,
    )


# --------------------------------------------------------------------------- one result
def _opt(v: float) -> float | None:
    """None for NaN (an undefined quantity), else the float."""
    return None if np.isnan(v) else float(v)


def _profile(ev: Evaluation, name: str, v: int, factor: float = 1.0) -> list[Any]:
    """Segment field ``name`` of variant ``v``, as Python values (times ``factor``)."""
    values = ev.values.segment(name)
    values = values if values.ndim == 1 else values[v]
    return list((values * factor if factor != 1.0 else values).tolist())


def _segment_results(
    ev: Evaluation, v: int, count: int, factors: Factors = None
) -> tuple[list[SegmentResult], bool]:
    """The first ``count`` segments of variant ``v``, built column by column (in the unit
    system of ``factors``, US when None), and whether every number in them is finite."""
    r = ev.segments

    def scale(name: str) -> float:
        return unit_factor(SegmentResult, name, factors)

    distance, slope = _profile(ev, "distance", v, scale("distance")), _profile(ev, "slope", v)
    cone = _profile(ev, "cone_index", v, scale("cone_index"))
    normal = column(r.log_normal_force, v, count, scale("log_normal_force"))
    winch = column(r.winch_tension, v, count, scale("winch_tension"))
    directions = ev.model.direction_rows(r, v, count, factors)
    forces: list[list[Any]] = [
        [None if x != x else x for x in normal],
        column(r.log_tangential_force, v, count, scale("log_tangential_force")),
        [None if x != x else x for x in winch],
    ]
    finite = directions.finite and finite_columns([distance, slope, cone, *forces])
    rows = zip(
        distance,
        slope,
        cone,
        *forces,
        directions.loaded,
        directions.unloaded,
        strict=False,  # the profile has every segment, the results the first ``count``
    )
    made = [
        built(
            SegmentResult,
            {
                "index": j,
                "distance": float(d),
                "slope": float(sl),
                "cone_index": float(c),
                "log_normal_force": n,
                "log_tangential_force": t,
                "winch_tension": w,
                "loaded": lo,
                "unloaded": un,
            },
        )
        for j, (d, sl, c, n, t, w, lo, un) in enumerate(rows, start=1)
    ]
    return made, finite


def _summary(ev: Evaluation, v: int) -> Summary:
    s = {k: float(a[v]) for k, a in ev.summary.items()}
    volumes: dict[str, float | None] = {}
    for unit in VOLUME_UNITS:
        volumes[f"production_{unit}_per_hour"] = _opt(s[f"production_{unit}_per_hour"])
        volumes[f"cost_per_{unit}"] = _opt(s[f"cost_per_{unit}"])
    return Summary(
        turn_weight=s["turn_weight"],
        turn_time=s["turn_time"],
        travel_time=s["travel_time"],
        **volumes,
    )


def _required_trips_warnings(ev: Evaluation, v: int) -> list[Diagnostic]:
    """``rut_limit_before_required_trips`` for each segment whose rut limit comes before the
    round trips the trail must carry (``operation.required_trips``, scenario-format.md)."""
    required = ev.values.scenario.operation.required_trips
    if required is None or ev.rut is None:
        return []
    return [
        diag.required_trips_warning(j + 1, int(ev.rut.passes[v, j]), required)
        for j in range(ev.rut.passes.shape[1])
        if ev.rut.passes[v, j] < required
    ]


def summary_of(ev: Evaluation, v: int = 0) -> Summary | None:
    """``result_of(ev, v).summary`` without the segments' results: None after a mobility
    error, else the production summary, every number finite or null."""
    if int(ev.first_failure[v]) >= 0:
        return None
    with np.errstate(all="ignore"):
        return finite_summary(_summary(ev, v))


def result_of(
    ev: Evaluation, v: int = 0, segments: bool = True, factors: Factors = None
) -> RunResult:
    """Variant ``v`` of an evaluation as the typed result (US units): :func:`_result_of`
    with every number finite, or null with a ``not_finite`` warning (:mod:`.finite`);
    ``segments=False``: without the segments' results (an empty list). With ``factors``
    (the output factors of a unit system) the rows of the segments and of the rut table
    are made in that system, the rest left in US units, for
    :meth:`RunResult._with_rows_in` (:func:`skidpc.run`)."""
    with np.errstate(all="ignore"):
        result, rows_finite = _result_of(ev, v, segments, factors)
        return finite_result(result, rows_checked=rows_finite)


def _result_of(
    ev: Evaluation, v: int, segments: bool = True, factors: Factors = None
) -> tuple[RunResult, bool]:
    """Variant ``v`` of an evaluation as the typed result (US units), and whether every
    number of its segments' and rut table's rows is finite (found as they are built).

    A mobility error stops everything: no summary, no rut. Otherwise the production
    summary, then the rut analysis when every segment gives ``max_rut_depth``: refused as a
    whole (``rut_exceeds_clearance``) when a limit is not below the clearance, else the rut
    table and the warnings for inputs outside the rut model's fitted range.
    """
    sc = ev.values.scenario
    S = len(sc.segment)
    first = int(ev.first_failure[v])
    common: dict[str, Any] = {"units": "us", "vehicle_kind": sc.kind, "title": sc.title}
    if first >= 0:
        error = ev.model.error(ev.segments, ev.values, v, first)
        done, finite = _segment_results(ev, v, first, factors) if segments else ([], True)
        failed = RunResult(
            **common, segments=done, ok=False, summary=None, rut=None, diagnostics=[error]
        )
        return failed, finite
    common["segments"], finite = _segment_results(ev, v, S, factors) if segments else ([], True)
    summary = _summary(ev, v)
    notes = ev.model.warnings(ev.values, ev.segments, v)  # the extensions' warnings
    op = sc.operation
    weights = {u: getattr(op, f"weight_per_{u}") for u in VOLUME_UNITS}
    notes += cost_notes(summary, weights)
    if op.terminal_time is None:
        notes.append(diag.terminal_time_default(sc.kind))
    if ev.rut is None:
        return RunResult(**common, ok=True, summary=summary, rut=None, diagnostics=notes), finite
    blocked = int(ev.rut_blocked[v])
    if blocked >= 0:
        stop = diag.rut_clearance_error(
            blocked + 1,
            float(ev.max_rut_depth[v, blocked]),
            float(ev.clearance[v]),
            ev.model.tracked,
        )
        stopped = RunResult(
            **common, ok=False, summary=summary, rut=None, diagnostics=[stop, *notes]
        )
        return stopped, finite
    if sc.rut_model == "wronski_humphreys":
        ranges = diag.rut_range_warnings(_profile(ev, "cone_index", v), _profile(ev, "slash", v))
    else:
        ranges = [diag.rut_model_range_unknown(sc.rut_model)]
    warnings = notes + ranges
    warnings += ev.model.rut_warnings(ev.values, S)
    warnings += _required_trips_warnings(ev, v)
    depth_factor = unit_factor(RutResult, "end_rut_depth", factors)
    passes = [int(n) for n in np.asarray(ev.rut.passes[v, :S]).tolist()]
    exceeds = [bool(x) for x in np.asarray(ev.rut.exceeds_limit[v, :S]).tolist()]
    depths = column(ev.rut.end_depth, v, S, depth_factor)
    table = [
        built(
            RutResult,
            {"index": j, "passes": n, "passes_exceed_limit": x, "end_rut_depth": depth},
        )
        for j, (n, x, depth) in enumerate(zip(passes, exceeds, depths, strict=True), start=1)
    ]
    result = RunResult(**common, ok=True, summary=summary, rut=table, diagnostics=warnings)
    return result, finite and finite_columns([depths])
