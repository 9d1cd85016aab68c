"""What the page shows, rendered from the library: the unit table, the report of a run
(result JSON, grid and summary rows, rut curves, trail profile), the braking rows of the
results grid and the maximum-load search.

No physics and no arithmetic on results here: every number comes from :func:`skidpc.run`,
:func:`skidpc.analysis.rut_curves`, :mod:`skidpc.report` and :mod:`skidpc.trail`; this
module only picks the values out and labels them with :data:`skidpc.units.UNIT_LABELS`.
"""

from __future__ import annotations

from typing import Any, Literal

from ..analysis import rut_curves
from ..api import run
from ..export import rut_curve_data
from ..report import grid_rows, summary_rows
from ..results import BrakedWheeledDirection, RunResult
from ..scenario import FIELD_QUANTITIES, Scenario, scenario_in_units
from ..trail import profile
from ..units import UNIT_LABELS, label

#: The braking rows of the results grid (extensions.md C-2): (field of a braked wheeled
#: direction, quantity, unit kind or None for text, decimals).
BRAKING_ROWS: list[tuple[str, str, str | None, int | None]] = [
    ("speed_limit", "Speed limit", None, None),
    ("stopping_speed", "Stopping speed", "speed", 4),
    ("braking_deceleration", "Braking deceleration", "acceleration", 4),
    ("brake_capacity_speed", "Brake-capacity speed", "speed", 4),
    ("free_rolling_force", "Free-rolling force", "force", 4),
]
#: How the page names each governing speed limit (``speed_limit`` of a direction).
SPEED_LIMIT_NAMES = {
    "power": "power",
    "max_speed": "speed cap",
    "stopping_distance": "stopping distance",
    "brake_capacity": "brake capacity",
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


def report_json(sc: Scenario, units: Literal["us", "si"] | None) -> dict[str, Any]:
    """What the page shows of a run, rendered by the library from one evaluation: the
    result JSON, the results grid and the production summary as rows (the tables of
    ``skidpc run``), the rut curves (when the scenario asks for rut depth), the trail
    profile, the braking rows of the grid (:func:`braking_rows`) and the unit labels of the
    result's system."""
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
        "rut": rut_curve_json(result, curves, limits) if sc.wants_rut else None,
        "profile": {
            "horizontal": trail.horizontal.tolist(),
            "elevation": trail.elevation.tolist(),
        },
        "labels": {kind: label(kind, u) for kind in UNIT_LABELS},
    }


def braking_rows(result: RunResult) -> list[dict[str, Any]]:
    """The braking rows of the results grid, per direction: the governing speed limit
    (text) and the braking quantities of the result JSON, each segment's value as the
    library gave it; empty when the run has no braking analysis."""
    segs = result.segments
    if not segs or not isinstance(segs[0].loaded, BrakedWheeledDirection):
        return []
    rows: list[dict[str, Any]] = []
    for direction in ("loaded", "unloaded"):
        dirs = [getattr(s, direction) for s in segs]
        for attr, name, kind, decimals in BRAKING_ROWS:
            values = [getattr(d, attr) for d in dirs]
            if attr == "speed_limit":
                values = [SPEED_LIMIT_NAMES.get(v, v) for v in values]
            rows.append(
                {
                    "quantity": f"{name} ({direction})",
                    "unit": label(kind, result.units) if kind else "",
                    "values": values,
                    "decimals": decimals,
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
