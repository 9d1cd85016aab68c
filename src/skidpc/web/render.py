"""What the page shows, rendered from the library: the unit table, the report of a run
(result JSON, grid and summary rows, rut curves, trail profile), the braking rows of the
results grid and the maximum-load search; and :func:`answer`, each analysis endpoint's
answer as bytes, computed in a worker process of :class:`skidpc.web.limits.Analyses`
(validation, the cost budget, the analysis and the JSON encoding all happen there).

No physics and no arithmetic on results here: every number comes from :func:`skidpc.run`,
:func:`skidpc.analysis.rut_curves`, :mod:`skidpc.report` and :mod:`skidpc.trail`; this
module only picks the values out and labels them with :data:`skidpc.units.UNIT_LABELS`.
"""

from __future__ import annotations

import json
import math
import re
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any, Literal

import tomli_w

from ..analysis import rut_curves
from ..api import load, run
from ..catalogue import load_catalogue
from ..compare import compare, machines_on_trail
from ..export import Trail, rut_curve_data, write_workbook
from ..precision import decimals
from ..report import grid_rows, summary_rows
from ..results import BrakedWheeledDirection, RunResult
from ..scenario import FIELD_QUANTITIES, Scenario, ScenarioError, scenario_in_units
from ..scenario.errors import shown
from ..trail import profile
from ..travel import SIGN_CONVENTION, travel_line
from ..units import UNIT_LABELS, label
from .limits import capped, check_budget, check_raw_size
from .middleware import ScenarioProblemError

Units = Literal["us", "si"] | None

#: The braking rows of the results grid (extensions.md C-2): (field of a braked wheeled
#: direction, quantity, unit kind or None for text); shown to the decimals of
#: :mod:`skidpc.precision` (9.1 mph, not 9.1100 mph).
BRAKING_ROWS: list[tuple[str, str, str | None]] = [
    ("speed_limit", "Speed limit", None),
    ("stopping_speed", "Stopping speed", "speed"),
    ("braking_deceleration", "Braking deceleration", "acceleration"),
    ("brake_capacity_speed", "Brake-capacity speed", "speed"),
    ("free_rolling_force", "Free-rolling force", "force"),
]
#: How the page names each governing speed limit (``speed_limit`` of a direction).
SPEED_LIMIT_NAMES = {
    "power": "power",
    "max_speed": "speed cap",
    "stopping_distance": "stopping distance",
    "brake_capacity": "brake capacity",
    "surface": "trail surface",
    "segment_limit": "speed ceiling",
}


def field_units() -> dict[str, Any]:
    """Each scenario field's unit kind (``"vehicle.weight": "weight"``; sections
    ``vehicle``, ``tires``, ``brakes``, ``bogie_tracks``, ``gears``, ``operation``,
    ``segment``, ``max_load``) and each kind's label
    in US and SI units: what the page shows beside a field, declared once in the schema."""
    return {
        "fields": {f"{section}.{name}": kind for (section, name), kind in FIELD_QUANTITIES.items()},
        "labels": {kind: {"us": us, "si": si} for kind, (us, si) in UNIT_LABELS.items()},
    }


def rut_curve_json(
    result: RunResult, curves: list[Any] | None, limits: list[float] | None
) -> dict[str, Any]:
    """The rut curves as ``skidpc rut --format json``; ``segments`` is null when the rut
    analysis did not run (the run stopped before it: see the result's diagnostics)."""
    if curves is None or limits is None or result.rut is None:
        return {
            "units": result.units,
            "rut_unit": label("machine_length", result.units),
            "segments": None,
        }
    return rut_curve_data(result, curves, limits)


#: Curves sent beside a page of segments: the segments that reach their limit first (the
#: rut chart names them; MAX_NAMED - 2 in app.js)
FIRST_TO_LIMIT = 10


def rut_page(data: dict[str, Any], first: int | None, count: int | None) -> dict[str, Any]:
    """``data`` (as :func:`rut_curve_json`) with the curves of segments ``first`` to
    ``first + count - 1`` only, and of the :data:`FIRST_TO_LIMIT` segments that reach their
    limit first (``page`` says which were sent); all of them without ``count``."""
    segs = data.get("segments")
    if count is None or segs is None:
        return data
    start = first or 1
    order = sorted(
        segs,
        key=lambda c: (float("inf") if c["passes_exceed_limit"] else c["passes"], c["index"]),
    )
    keep = {c["index"] for c in order[:FIRST_TO_LIMIT]}
    keep.update(range(start, start + count))
    return {
        **data,
        "segments": [c for c in segs if c["index"] in keep],
        "page": {"first": start, "count": count, "total": len(segs)},
    }


def report_json(
    sc: Scenario,
    units: Literal["us", "si"] | None,
    rut_first: int | None = None,
    rut_count: int | None = None,
) -> dict[str, Any]:
    """What the page shows of a run, rendered by the library from one evaluation: the
    result JSON, the results grid and the production summary as rows (the tables of
    ``skidpc run``), the rut curves (when the scenario asks for rut depth), the trail
    profile, the braking rows of the grid (:func:`braking_rows`), the unit labels of the
    result's system, and the lines ``skidpc run`` prints under the grid: the travel check
    (``travel``, :func:`skidpc.travel.travel_line` in the result's units) and the slopes'
    sign convention (``sign_convention``). A profile that looks listed from the landing is
    a warning among the result's diagnostics (``profile_looks_reversed``), as in the CLI."""
    result, curves, limits = rut_curves(sc, units)
    u = result.units

    def rows(items: list[Any], values: str) -> list[dict[str, Any]]:
        return [{"quantity": q, "unit": unit, values: v, "decimals": d} for q, unit, v, d in items]

    segments = scenario_in_units(sc, u)["segment"]  # every segment, reached or not
    trail = profile([s["distance"] for s in segments], [s["slope"] for s in segments])
    return {
        "result": result.to_dict(),
        "grid": rows(grid_rows(result), "values"),
        "summary": rows(summary_rows(result), "value"),
        "braking": braking_rows(result),
        "rut": rut_page(rut_curve_json(result, curves, limits), rut_first, rut_count)
        if sc.wants_rut
        else None,
        "profile": {
            "horizontal": trail.horizontal.tolist(),
            "elevation": trail.elevation.tolist(),
        },
        "labels": {kind: label(kind, u) for kind in UNIT_LABELS},
        # every segment's inputs in the result's units, reached or not: the grid shows
        # them for the segments a failed run did not reach
        "inputs": [{k: s.get(k) for k in ("distance", "slope", "cone_index")} for s in segments],
        # under the grid, as ``skidpc run`` prints them
        "travel": travel_line(sc, u),
        "sign_convention": SIGN_CONVENTION,
    }


def braking_rows(result: RunResult) -> list[dict[str, Any]]:
    """The speed-limit and braking rows of the results grid, per direction: the governing
    speed limit (text; with a braking analysis or a speed ceiling) and the braking
    quantities of the result JSON (with a braking analysis), each segment's value as the
    library gave it; empty when the run has neither."""
    segs = result.segments
    if not segs or not hasattr(segs[0].loaded, "speed_limit"):
        return []
    braked = isinstance(segs[0].loaded, BrakedWheeledDirection)
    rows: list[dict[str, Any]] = []
    for direction in ("loaded", "unloaded"):
        dirs = [getattr(s, direction) for s in segs]
        for attr, name, kind in BRAKING_ROWS if braked else BRAKING_ROWS[:1]:
            values = [getattr(d, attr) for d in dirs]
            if attr == "speed_limit":
                values = [SPEED_LIMIT_NAMES.get(v, v) for v in values]
            rows.append(
                {
                    "quantity": f"{name} ({direction})",
                    "unit": label(kind, result.units) if kind else "",
                    "values": values,
                    "decimals": decimals(kind, result.units) if kind else None,
                    "field": f"{direction}.{attr}",
                }
            )
    return rows


def max_load_json(sc: Scenario, units: Literal["us", "si"] | None) -> dict[str, Any]:
    """The ``max_load`` JSON of ``skidpc.run`` for a scenario that has a ``[max_load]``
    table (see :func:`with_max_load`), in ``units`` (default: the scenario's)."""
    result = run(sc, units)
    data: dict[str, Any] = result.to_dict()["max_load"]
    return data


def with_max_load(raw: dict[str, Any]) -> dict[str, Any]:
    """The scenario's data with a ``[max_load]`` table: its own, or an empty one (every
    setting at its default), which turns the maximum-load search on."""
    if raw.get("max_load") is not None:
        return raw
    return {**raw, "max_load": {}}


# ---------------------------------------------------------------------------- answers
#: The worker's catalogue: machine name -> its ``[vehicle]`` table, and its hourly cost
#: and payload (``[catalogue.operation]``, US units) (:func:`init_worker`).
_PRESETS: dict[str, dict[str, Any]] = {}
_OPERATIONS: dict[str, dict[str, float]] = {}


def init_worker(catalog: list[Path] | None) -> None:
    """A worker process's start: read the catalogue (built-in and ``catalog`` folders)."""
    machines = load_catalogue(catalog)
    _PRESETS.clear()
    _PRESETS.update({name: dict(m.vehicle) for name, m in machines.items()})
    _OPERATIONS.clear()
    _OPERATIONS.update({name: dict(m.operation) for name, m in machines.items()})


def _preset(name: str) -> dict[str, Any] | None:
    return _PRESETS.get(name)


def scenario_of(raw: Any) -> Scenario:
    """The validated scenario of a request's data; a refusal as a 413 or 422 problem
    (at most :data:`skidpc.web.limits.MAX_PROBLEMS` lines)."""
    check_raw_size(raw)
    try:
        return load(raw, _preset)
    except ScenarioError as exc:
        raise ScenarioProblemError(capped(exc.problems)) from None


def to_json(data: Any) -> bytes:
    """JSON bytes as FastAPI's ``JSONResponse`` encodes them."""
    return json.dumps(data, ensure_ascii=False, allow_nan=False, separators=(",", ":")).encode()


def _run(raw: Any, units: Units) -> bytes:
    sc = scenario_of(raw)
    check_budget([sc])
    return to_json(run(sc, units).to_dict())


def _validate(raw: Any) -> bytes:
    sc = scenario_of(raw)
    return to_json({"valid": True, "kind": sc.kind, "segments": len(sc.segment), "units": sc.units})


def _rut_curve(raw: Any, units: Units, first: int | None = None, count: int | None = None) -> bytes:
    sc = scenario_of(raw)
    if not sc.wants_rut:
        raise ScenarioProblemError(["segment: rut depth needs max_rut_depth on every segment"])
    check_budget([sc], rut_output=True)
    result, curves, limits = rut_curves(sc, units)
    data = rut_page(rut_curve_json(result, curves, limits), first, count)
    return to_json({**data, "result": result.to_dict()})


def _report(raw: Any, units: Units, first: int | None = None, count: int | None = None) -> bytes:
    sc = scenario_of(raw)
    check_budget([sc], rut_output=True)
    return to_json(report_json(sc, units, first, count))


def _maxload(raw: Any, units: Units) -> bytes:
    sc = scenario_of(with_max_load(raw))
    check_budget([sc], search=True)
    return to_json(max_load_json(sc, units))


def _convert(raw: Any, units: Literal["us", "si"]) -> bytes:
    return to_json(clean_numbers(scenario_in_units(scenario_of(raw), units)))


def clean_numbers(value: Any) -> Any:
    """Converted values without the conversion's floating-point noise: 12 significant
    digits (22,000 lb is 9979.03214 kg, not 9979.032140000001), far finer than any
    field's precision, so the page shows, runs and saves the same number."""
    if isinstance(value, dict):
        return {k: clean_numbers(v) for k, v in value.items()}
    if isinstance(value, list):
        return [clean_numbers(v) for v in value]
    if isinstance(value, float) and math.isfinite(value):
        return float(f"{value:.12g}")
    return value


def _compare(raw: Any, presets: list[str], units: Units) -> bytes:
    unknown = [p for p in presets if p not in _PRESETS]
    if unknown:
        raise ScenarioProblemError(
            [f"presets: no catalogue machine named {shown(p)}" for p in unknown]
        )
    sc = scenario_of(raw)  # the trail itself must be valid
    # each machine at its own hourly cost and payload, as `skidpc compare` and
    # /api/compare/machines without overrides (not all at the scenario's)
    machines = [(p, _OPERATIONS.get(p, {}), None, None) for p in presets]
    try:
        scenarios, origins = machines_on_trail(raw, sc.units, machines, _preset)
    except ScenarioError as exc:
        raise ScenarioProblemError(capped(exc.problems)) from None
    check_budget([sc for _, sc in scenarios])
    return to_json(compare(scenarios, units, origins).to_dict())


def _xlsx(raw: Any, units: Units) -> bytes:
    sc = scenario_of(raw)
    check_budget([sc], workbook=True)
    result, curves, limits = rut_curves(sc, units)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "skidpc.xlsx"
        write_workbook([Trail(sc.title or "scenario", sc, result, curves, limits)], out)
        return out.read_bytes()


def _toml(raw: Any) -> bytes:
    """The scenario as TOML; fields given as distributions (``{"dist": ...}`` tables at
    their paths, the ``[uncertainty]`` table) are written back as distributions, so a file
    saved from the page keeps them."""
    data = scenario_of(raw).model_dump(exclude_none=True)
    found = distributions_of(raw)
    if found is not None:
        for path, params in found.fields.items():
            tables = {k: v for k, v in params.parameters().items() if v is not None}
            set_path(data, path, tables)
        if found.correlate_segments:
            data["uncertainty"] = {"correlate_segments": True}
    return tomli_w.dumps(data).encode()


def distributions_of(raw: Any) -> Any:
    """The :class:`~skidpc.scenario.distributions.Distributions` written in ``raw`` (as in
    a file), or None without any; a refused one is the 422 of :func:`scenario_of`."""
    from ..scenario.distributions import split_distributions

    try:
        _, found = split_distributions(raw, "scenario")
    except ScenarioError as exc:
        raise ScenarioProblemError(capped(exc.problems)) from None
    return found if len(found) or found.correlate_segments else None


_TOKEN = re.compile(r"^([A-Za-z_]\w*)(?:\[(\d+)\])?$")


def set_path(data: dict[str, Any], path: str, value: Any) -> None:
    """Set the field at ``path`` (``segment[2].cone_index``, ``vehicle.gears[1].speed``,
    indices from 1) in plain scenario data."""
    parts = path.split(".")
    table: Any = data
    for i, token in enumerate(parts):
        m = _TOKEN.match(token)
        if m is None:
            return
        name, index = m.group(1), m.group(2)
        last = i == len(parts) - 1
        if index is None:
            if last:
                table[name] = value
                return
            table = table.setdefault(name, {})
        else:
            items = table.get(name)
            if not isinstance(items, list) or int(index) > len(items):
                return
            if last:
                items[int(index) - 1] = value
                return
            table = items[int(index) - 1]


ANSWERS: dict[str, Callable[..., bytes]] = {
    "run": _run,
    "validate": _validate,
    "rut-curve": _rut_curve,
    "report": _report,
    "maxload": _maxload,
    "convert": _convert,
    "compare": _compare,
    "xlsx": _xlsx,
    "toml": _toml,
}


def answer(endpoint: str, *args: Any) -> bytes:
    """The answer of an analysis endpoint (a key of :data:`ANSWERS`) as bytes; raises
    :class:`ScenarioProblemError` for a refusal. Runs in a worker process."""
    return ANSWERS[endpoint](*args)
