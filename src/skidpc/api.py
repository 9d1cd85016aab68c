"""The public API: ``skidpc.load``, ``skidpc.run`` and ``skidpc.sweep``.

Everything the command line and the web page do rests on these three calls::

    >>> import skidpc
    >>> sc = skidpc.load("examples/cable_skidder.toml")            # doctest: +SKIP
    >>> skidpc.run(sc).summary.production_mbf_per_hour              # doctest: +SKIP
    >>> skidpc.sweep(sc, {"operation.turn_weight": [6000, 8000]})   # doctest: +SKIP

(The guide, ``docs/api.md``, runs these examples as doctests.)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from .analysis import run as _run
from .analysis import rut_curves as _rut_curves_of
from .analysis.pipeline import Evaluation, evaluate
from .analysis.values import Location, ScenarioValues
from .results import MaxLoad, RunResult
from .scenario import Scenario, ScenarioError, apply_preset, load_scenario, validate_scenario
from .scenario.errors import SHORTER_TRAIL, BudgetError, cut, over_the_limit, shown
from .units import M3_PER_CCF, UnitSystem, input_to_us, output_factor

if TYPE_CHECKING:
    import pandas as pd

PresetResolver = Callable[[str], Mapping[str, Any] | None]

__all__ = ["load", "max_load", "run", "sweep", "grid", "SUMMARY_FIELDS"]

#: The summary fields of the result JSON, in its order (columns of :func:`sweep`).
SUMMARY_FIELDS = (
    "turn_weight",
    "turn_time",
    "production_mbf_per_hour",
    "production_ccf_per_hour",
    "cost_per_mbf",
    "cost_per_ccf",
    "travel_time",
    "production_m3_per_hour",
    "cost_per_m3",
)
#: Text fields a sweep may vary (the per-segment soil and traffic classes); every other
#: swept field must be a number or a boolean.
_SWEEPABLE_TEXT = {("segment", "soil"), ("segment", "traffic")}
#: Segments × variants one sweep may evaluate: some 1.0 KB of memory per segment
#: evaluation on wheeled machines and 1.6 KB on tracked ones, so under 2 GB in all.
MAX_SWEEP_EVALUATIONS = 1_000_000


class SweepBudgetError(BudgetError):
    """A sweep over :data:`MAX_SWEEP_EVALUATIONS`."""

    def __init__(self, line: str, evaluations: int):
        super().__init__("sweep", line, evaluations, MAX_SWEEP_EVALUATIONS)


def check_sweep_budget(segments: int, variants: int) -> None:
    """Raise :class:`SweepBudgetError` when ``variants`` of a trail of ``segments`` exceed
    :data:`MAX_SWEEP_EVALUATIONS` segment evaluations."""
    cells = segments * variants
    if cells <= MAX_SWEEP_EVALUATIONS:
        return
    most = MAX_SWEEP_EVALUATIONS // max(1, segments)
    line = (
        f"sweep: {segments:,} segment{'s' if segments != 1 else ''} × {variants:,} variants is "
        f"{over_the_limit(cells, MAX_SWEEP_EVALUATIONS)}; sweep fewer variants at a time (at most "
        f"{most:,} on this trail) or a shorter trail {SHORTER_TRAIL}"
    )
    raise SweepBudgetError(line, cells)


def _default_resolver() -> PresetResolver:
    """The built-in catalogue (and ``SKIDPC_CATALOG``'s), read on the first preset."""
    from .preset_lookup import lazy_resolver

    return lazy_resolver()


def load(
    source: str | Path | Mapping[str, Any],
    preset_resolver: PresetResolver | None = None,
) -> Scenario:
    """A validated scenario from a TOML/JSON file or from a mapping of its tables.

    ``vehicle.preset`` is resolved by ``preset_resolver(name) -> dict`` (default: the
    built-in catalogue, :mod:`skidpc.catalogue`); the file's own fields override the
    machine's. Fields given as distributions take their central values
    (``skidpc.load_uncertain`` keeps the distributions). Raises :class:`~skidpc.scenario.ScenarioError` (with the field's path, the
    value given and what is allowed) for anything invalid.
    """
    resolve = preset_resolver or _default_resolver()
    if isinstance(source, Mapping):
        from .scenario.distributions import split_distributions

        raw, _ = split_distributions(apply_preset(dict(source), resolve, "scenario"), "scenario")
        return validate_scenario(raw, "scenario")  # distributions at their central values
    return load_scenario(source, resolve)


def run(scenario: Scenario, units: UnitSystem | None = None) -> RunResult:
    """Analyse a scenario: the typed result in ``units`` (default: the scenario's own).

    ``result.to_dict()`` / ``result.to_json()`` give the result JSON of the contract.
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"run takes a Scenario (skidpc.load), not {type(scenario).__name__}")
    return _run(scenario, units).with_source(None, scenario, _rut_curves)


def _rut_curves(scenario: Scenario, units: UnitSystem, round_trips: int) -> Any:
    """The rut curves of ``scenario`` in ``units`` (what ``RunResult.rut_curves`` calls)."""
    return _rut_curves_of(scenario, units, round_trips)


def max_load(scenario: Scenario, units: UnitSystem | None = None) -> MaxLoad:
    """The maximum load for the conditions (C-3 of the model reference, ``docs/model.md``;
    one of the SkidPC 2000 thesis's future extensions) in ``units`` (default: the
    scenario's), with the scenario's ``[max_load]`` limits or their defaults: the trail's
    largest feasible turn weight, what binds it and where, and each segment's own."""
    from .analysis.maxload import max_load as search

    if not isinstance(scenario, Scenario):
        raise TypeError(f"max_load takes a Scenario (skidpc.load), not {type(scenario).__name__}")
    return search(scenario.to_us()).converted(units or scenario.units)


# --------------------------------------------------------------------------- sweep
def _columns(
    scenario: Scenario, variations: Mapping[str, Any]
) -> tuple[dict[str, npt.NDArray[Any]], int]:
    """The swept values as 1-D columns of one length (a scalar is repeated)."""
    if not variations:
        raise ScenarioError("sweep", ["give at least one field path to vary"])
    arrays = {p: _array(p, v) for p, v in variations.items()}
    lengths = {p: a.size for p, a in arrays.items() if a.ndim > 0}
    bad = [p for p, a in arrays.items() if a.ndim > 1]
    if bad:
        raise ScenarioError("sweep", [f"{p}: give a 1-D array of values" for p in bad])
    sizes = set(lengths.values())
    if len(sizes) > 1:
        detail = ", ".join(f"{p}: {n}" for p, n in lengths.items())
        raise ScenarioError("sweep", [f"the arrays must have one length; got {detail}"])
    n = sizes.pop() if sizes else 1
    if n == 0:
        raise ScenarioError("sweep", ["the arrays are empty"])
    return {p: np.broadcast_to(a, (n,)) if a.ndim == 0 else a for p, a in arrays.items()}, n


def _locations(scenario: Scenario, paths: list[str]) -> dict[str, tuple[Location, str | None]]:
    """Each path's location for :class:`ScenarioValues` and its unit kind; refuses a path
    no scenario of this kind has, or a field a sweep cannot vary."""
    from .scenario.paths import field_model, field_spec, parse_path, table_locations

    out: dict[str, tuple[Location, str | None]] = {}
    problems: list[str] = []
    for path in paths:
        try:
            fp = parse_path(path)
            table_locations(fp, scenario)  # refuses fixed fields and indexes out of range
            spec = field_spec(field_model(fp, scenario), fp.field)
        except ScenarioError as exc:
            problems += exc.problems
            continue
        numeric = spec.type in ("float", "int", "bool")
        if not numeric and (fp.section, fp.field) not in _SWEEPABLE_TEXT:
            problems.append(
                f"{path}: cannot be swept (a sweep varies numbers, booleans, soil "
                "and traffic); run one scenario per value with replace()"
            )
            continue
        out[path] = ((fp.section, fp.field, fp.index), fp.unit_kind)
    if problems:
        raise ScenarioError("sweep", problems)
    return out


def _to_us(column: npt.NDArray[Any], kind: str | None, units: UnitSystem) -> npt.NDArray[Any]:
    if kind is None or column.dtype.kind not in "iuf":
        return column
    return np.asarray(input_to_us(column.astype(float), kind, units))  # type: ignore[arg-type]


def _table(ev: Evaluation, rows: npt.NDArray[np.intp], n: int, units: UnitSystem) -> dict[str, Any]:
    """Result columns of the evaluated rows, placed at ``rows`` of ``n`` variants."""
    S = len(ev.values.scenario.segment)
    codes = np.array([c.code for c in ev.model.checks] + [""], dtype=object)
    first = ev.first_failure
    at = np.where(first >= 0, first, 0)
    failure = np.take_along_axis(ev.segments.failure, at[:, None], axis=1)[:, 0]
    blocked = (first < 0) & (ev.rut_blocked >= 0)
    code: npt.NDArray[Any] = np.where(
        blocked, "rut_exceeds_clearance", np.where(first >= 0, codes[failure - 1], None)
    )
    segment = np.where(blocked, ev.rut_blocked + 1, np.where(first >= 0, first + 1, -1))

    def place(values: npt.NDArray[Any], fill: Any, dtype: Any = None) -> npt.NDArray[Any]:
        out = np.full(n, fill, dtype=dtype if dtype is not None else values.dtype)
        out[rows] = values
        return out

    cols: dict[str, Any] = {
        "ok": place(ev.ok, False),
        "error_code": place(code.astype(object), None, object),
        "error_segment": place(segment, -1),
    }
    mass = output_factor("mass", units)
    for name in SUMMARY_FIELDS:
        values = ev.summary[name] * (mass if name == "turn_weight" else 1.0)
        # NaN where the mobility analysis failed, and (as run's null) where not finite
        cols[name] = place(np.where(np.isfinite(values), values, np.nan), np.nan, float)
    if units == "si":  # per m³ always, from the CCF figures without weight_per_m3 (as run)
        derive = np.isnan(cols["production_m3_per_hour"]) & ~np.isnan(
            cols["production_ccf_per_hour"]
        )
        ccf, cost = cols["production_ccf_per_hour"], cols["cost_per_ccf"]
        cols["production_m3_per_hour"] = np.where(
            derive, ccf * M3_PER_CCF, cols["production_m3_per_hour"]
        )
        cols["cost_per_m3"] = np.where(derive, cost / M3_PER_CCF, cols["cost_per_m3"])
    if ev.rut is not None:
        has_rut = ev.ok
        for j in range(S):
            passes = np.where(has_rut, ev.rut.passes[:, j], -1)
            cols[f"rut[{j + 1}].passes"] = place(passes, -1)
        for j in range(S):  # True: more than the passes given (500 means "500 or more")
            beyond = has_rut & ev.rut.exceeds_limit[:, j]
            cols[f"rut[{j + 1}].passes_exceed_limit"] = place(beyond, False)
    return cols


def sweep(
    scenario: Scenario,
    variations: Mapping[str, Any],
    *,
    messages: bool = False,
    product: bool = False,
    per_segment: bool = False,
) -> pd.DataFrame:
    """Every variant of ``scenario`` through the array path in one evaluation.

    variations : field path → one value per variant, in the scenario's units (the paths of
    :meth:`Scenario.replace`: ``operation.turn_weight``, ``vehicle.tires.diameter``,
    ``vehicle.gears[1].speed``, ``segment[2].cone_index``, ``segment[*].cone_index`` for
    every segment). Arrays of one length V; a scalar is repeated.
    messages : also word the first error of every failed variant (slower: one message per
    failed row); by default only refused inputs carry their message.

    Returns a pandas DataFrame, one row per variant: the varied inputs; ``ok`` (as
    ``RunResult.ok``); ``error_code``, ``error_segment`` (1-based, -1 for none or for a
    refused input) and ``error_message`` of the first error; the summary fields (NaN where
    the run stopped before the summary); and, when the scenario asks for rut depth,
    ``rut[j].passes``, the round trips to segment j's limit (-1 where the run has no rut
    table). A variant the scenario file would refuse has ``error_code = "invalid_input"``
    and the loader's message. Every number equals ``run(scenario.replace(variant))``.

    The lists are **paired**: the i-th values of every list make variant i (three lists of
    three values: three variants). product : vary them over their cross product instead
    (three lists of three values: 27 variants; :func:`grid`).
    per_segment : return the per-segment outputs of every variant instead, one row per
    variant, segment and direction: ``variant`` (the row of the table without
    ``per_segment``), the varied inputs, ``ok``, then the columns of
    :meth:`RunResult.segments_frame` (units in their names). A variant the file format
    would refuse has no rows; a variant stopped by a physical failure has the rows of the
    segments before it.

    Raises :class:`SweepBudgetError` (a :class:`ScenarioError`), before anything is
    evaluated, when segments × variants exceed :data:`MAX_SWEEP_EVALUATIONS`.
    """
    import pandas as pd

    from .scenario.variants import invalid_variants

    _check_sweep_arguments(scenario, variations)
    if product:  # the size of the cross product, before it is built
        sizes = [_size(p, v) for p, v in variations.items()]
        check_sweep_budget(len(scenario.segment), int(np.prod(sizes, dtype=object)))
        variations = _cross_product(variations)
    columns, n = _columns(scenario, variations)
    check_sweep_budget(len(scenario.segment), n)
    where = _locations(scenario, list(columns))
    invalid = np.asarray(invalid_variants(scenario, columns), dtype=bool)
    rows = np.flatnonzero(~invalid)
    table: dict[str, Any] = {p: np.asarray(c) for p, c in columns.items()}
    if rows.size:
        # The first valid variant fixes the structure (which optional fields are given).
        shape = scenario.replace({p: c[rows[0]] for p, c in columns.items()})
        us = shape.to_us()
        swept = {
            loc: _to_us(columns[p][rows], kind, scenario.units) for p, (loc, kind) in where.items()
        }
        ev = evaluate(ScenarioValues(us, swept))
        table.update(_table(ev, rows, n, scenario.units))
    else:
        table.update(_table_empty(n))
    table["error_message"] = np.full(n, None, dtype=object)
    for i in np.flatnonzero(invalid):
        table["ok"][i], table["error_code"][i] = False, "invalid_input"
        table["error_message"][i] = _refusal(scenario, columns, int(i))
    if messages and rows.size:
        for k in np.flatnonzero(~ev.ok):
            table["error_message"][rows[k]] = _message(ev, int(k), scenario.units)
    frame = pd.DataFrame(table)
    order = [*columns, "ok", "error_code", "error_segment", "error_message"]
    frame = frame[order + [c for c in frame.columns if c not in order]]
    if per_segment:
        return _per_segment(frame, list(columns), ev if rows.size else None, rows, scenario.units)
    return frame


def grid(
    scenario: Scenario,
    variations: Mapping[str, Any],
    *,
    messages: bool = False,
    per_segment: bool = False,
) -> pd.DataFrame:
    """:func:`sweep` over the cross product of the lists: every combination of the values
    (``{"a": [1, 2], "b": [3, 4, 5]}`` gives 6 variants, the last path varying fastest)."""
    return sweep(scenario, variations, messages=messages, product=True, per_segment=per_segment)


def _check_sweep_arguments(scenario: Any, variations: Any) -> None:
    """A :class:`Scenario` (else TypeError, as :func:`run` says) and a mapping of text
    paths (else :class:`ScenarioError`)."""
    if not isinstance(scenario, Scenario):
        raise TypeError(f"sweep takes a Scenario (skidpc.load), not {type(scenario).__name__}")
    if not isinstance(variations, Mapping):
        raise ScenarioError(
            "sweep",
            [f"give a mapping of field paths to values, not {type(variations).__name__}"],
        )
    bad = [k for k in variations if not isinstance(k, str)]
    if bad:
        raise ScenarioError("sweep", [f"{shown(bad[0])}: a field path is text"])


def _array(path: str, values: Any) -> npt.NDArray[Any]:
    """``values`` as an array; a list of lists of unequal lengths (or nested too deep
    for NumPy) refused naming the path."""
    try:
        return np.asarray(values)
    except (ValueError, TypeError, RecursionError):
        raise ScenarioError("sweep", [f"{cut(path)}: give a 1-D array of values"]) from None


def _size(path: str, values: Any) -> int:
    return int(_array(path, values).size)


def _cross_product(variations: Mapping[str, Any]) -> dict[str, npt.NDArray[Any]]:
    """The lists of ``variations`` as paired columns of their cross product."""
    arrays = [np.atleast_1d(_array(p, v)) for p, v in variations.items()]
    if any(a.ndim > 1 for a in arrays):
        raise ScenarioError("sweep", ["give 1-D lists of values for a product"])
    mesh = np.meshgrid(*arrays, indexing="ij")
    return {p: m.reshape(-1) for p, m in zip(variations, mesh, strict=True)}


def _per_segment(
    frame: pd.DataFrame,
    varied: list[str],
    ev: Evaluation | None,
    rows: npt.NDArray[np.intp],
    units: UnitSystem,
) -> pd.DataFrame:
    """One row per variant, segment and direction (:meth:`RunResult.segments_frame`'s
    columns) of the evaluated variants."""
    import pandas as pd

    from .analysis.pipeline import result_of
    from .frames import segment_rows

    out: list[dict[str, Any]] = []
    if ev is not None:
        for k, i in enumerate(rows):
            head = {"variant": int(i), **{p: frame[p].iloc[i] for p in varied}}
            head["ok"] = bool(frame["ok"].iloc[i])
            result = result_of(ev, k).in_units(units)
            out += [{**head, **row} for row in segment_rows(result)]
    return pd.DataFrame(out, columns=None if out else ["variant", *varied, "ok"])


def _table_empty(n: int) -> dict[str, Any]:
    return {
        "ok": np.zeros(n, dtype=bool),
        "error_code": np.full(n, None, dtype=object),
        "error_segment": np.full(n, -1),
        **{name: np.full(n, np.nan) for name in SUMMARY_FIELDS},
    }


def _refusal(scenario: Scenario, columns: Mapping[str, npt.NDArray[Any]], i: int) -> str:
    try:
        scenario.replace({p: c[i] for p, c in columns.items()})
    except ScenarioError as exc:
        return "; ".join(exc.problems)
    return "refused"  # pragma: no cover - invalid_variants agrees with replace (tested)


def _message(ev: Evaluation, k: int, units: UnitSystem) -> str | None:
    from .analysis.pipeline import result_of

    error = result_of(ev, k).error
    return None if error is None else error.in_units(units).message
