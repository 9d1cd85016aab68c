"""One trail with several catalogue machines, side by side (``skidpc compare``).

A fair comparison prices and loads each machine as itself: every machine runs with its
own hourly cost and payload (``operation.operating_cost`` and ``operation.turn_weight``),
from the catalogue's ``[catalogue.operation]`` unless the user gives them per machine;
:attr:`Comparison.settings` says what each machine was run with and where it came from
(:class:`MachineSettings`). A rut limit not reached within the analysed round trips is "> 500": it is never
ranked as the number 500 (it beats every limit that is reached; two of them tie).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

from .analysis import rut_curves
from .json_text import provenance
from .models.rut import MAX_ROUND_TRIPS
from .scenario import Scenario, apply_preset, validate_scenario
from .trail import Trail

Better = Literal["max", "min"]


@dataclass(frozen=True)
class ComparisonRow:
    quantity: str
    unit: str
    values: list[float | None]
    better: Better | None
    #: Per machine: the value is a bound, not reached within the analysed range ("> 500").
    exceeds: list[bool] = field(default_factory=list)

    def is_exceeding(self, i: int) -> bool:
        return bool(self.exceeds) and self.exceeds[i]

    def text(self, i: int, decimals: int = 2) -> str:
        """The value as shown: ``—`` when unknown, ``> 500`` for a bound."""
        v = self.values[i]
        if v is None:
            return "—"
        if self.is_exceeding(i):
            return f"> {v:,.0f}"
        return f"{v:,.{decimals}f}"

    @property
    def best(self) -> list[int]:
        """Indices of the best value (all of them when tied; none when all are equal).

        A bound ("> 500" round trips) is better than any value reached and ties with
        another bound; it is never compared as the number it shows."""
        if self.better is None:
            return []
        known = [i for i, v in enumerate(self.values) if v is not None]
        if not known:
            return []
        bounds = [i for i in known if self.is_exceeding(i)]
        if bounds:
            return [] if len(bounds) == len(known) else bounds
        values = [self.values[i] for i in known]
        if len(set(values)) == 1:
            return []
        top = max(values) if self.better == "max" else min(values)  # type: ignore[type-var]
        return [i for i in known if self.values[i] == top]


@dataclass(frozen=True)
class MachineSettings:
    """What one machine is run with: its hourly cost and turn weight (scenario units),
    and whether each is the catalogue's estimate, the user's, or the scenario's."""

    operating_cost: float | None = None
    turn_weight: float | None = None
    origin: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Comparison:
    machines: list[str]
    trails: list[Trail]
    rows: list[ComparisonRow]
    settings: list[MachineSettings] = field(default_factory=list)
    #: The trail's scenario file, when known (the ``source`` key of the JSON).
    source: str | None = None

    @property
    def winner(self) -> str:
        """The comparison in one line: the lowest cost per unit of volume and the fastest
        turn, or why there is no winner."""
        return winner_line(self)

    def to_dict(self) -> dict[str, Any]:
        return {
            "machines": self.machines,
            "winner": self.winner,
            "settings": [
                {
                    "operating_cost": s.operating_cost,
                    "turn_weight": s.turn_weight,
                    "origin": s.origin,
                }
                for s in self.settings
            ],
            "rows": [
                {
                    "quantity": r.quantity,
                    "unit": r.unit,
                    "values": r.values,
                    "exceeds": [r.is_exceeding(i) for i in range(len(r.values))],
                    "best": [self.machines[i] for i in r.best],
                }
                for r in self.rows
            ],
            "results": [t.result.to_dict() for t in self.trails],
            **provenance(self.quantity_units(), self.source),
        }

    def quantity_units(self) -> dict[str, dict[str, str]]:
        """The units of the JSON's ``settings`` (each machine's cost and turn weight, in
        the scenario's units); each of ``rows`` carries its own ``unit`` and each of
        ``results`` its own ``quantity_units``."""
        from .units import label

        system: Literal["us", "si"] = (
            "si" if self.trails and self.trails[0].scenario.units == "si" else "us"
        )
        return {
            "settings": {
                "operating_cost": label("cost", system),
                "turn_weight": label("weight", system),
            }
        }


def with_machine(
    raw: dict[str, Any],
    preset: str,
    resolver: Any,
    source: str,
    operation: dict[str, float] | None = None,
) -> Scenario:
    """The scenario with its [vehicle] replaced by the catalogue machine ``preset`` and
    ``operation`` (e.g. the machine's cost and turn weight) merged into its [operation]."""
    data = {**raw, "vehicle": {"preset": preset}}
    if operation:
        data["operation"] = {**raw.get("operation", {}), **operation}
    return validate_scenario(apply_preset(data, resolver, source), f"{source} with {preset}")


def machine_operation(
    defaults: dict[str, float],
    units: str,
    cost: float | None = None,
    turn_weight: float | None = None,
) -> tuple[dict[str, float], dict[str, str]]:
    """The [operation] fields one machine is compared with, in the scenario's ``units``:
    the user's ``cost``/``turn_weight`` (already in those units), else the catalogue's
    defaults (US units: $/hr and lb), else nothing (the scenario's own); and where each
    came from (``"given"``, ``"catalogue estimate"``)."""
    from .units import input_from_us

    out: dict[str, float] = {}
    origin: dict[str, str] = {}
    if cost is not None:
        out["operating_cost"], origin["operating_cost"] = cost, "given"
    elif "operating_cost" in defaults:
        out["operating_cost"] = defaults["operating_cost"]
        origin["operating_cost"] = "catalogue estimate"
    if turn_weight is not None:
        out["turn_weight"], origin["turn_weight"] = turn_weight, "given"
    elif "turn_weight" in defaults:
        system: Literal["us", "si"] = "si" if units == "si" else "us"
        out["turn_weight"] = round(input_from_us(defaults["turn_weight"], "weight", system), 1)
        origin["turn_weight"] = "catalogue estimate"
    return out, origin


def machines_on_trail(
    raw: dict[str, Any],
    units: str,
    machines: Sequence[tuple[str, dict[str, float], float | None, float | None]],
    resolver: Any,
) -> tuple[list[tuple[str, Scenario]], list[dict[str, str]]]:
    """For each (name, catalogue ``[catalogue.operation]``, cost, turn weight): the trail
    ``raw`` with that machine at that cost and turn weight (:func:`machine_operation`),
    and where they came from. Raises :class:`ScenarioError` on the first invalid one."""
    picked, origins = [], []
    for name, defaults, cost, turn_weight in machines:
        op, origin = machine_operation(defaults, units, cost, turn_weight)
        picked.append((name, with_machine(raw, name, resolver, "scenario", op)))
        origins.append(origin)
    return picked, origins


def _settings(sc: Scenario, origin: dict[str, str]) -> MachineSettings:
    full = {k: origin.get(k, "scenario") for k in ("operating_cost", "turn_weight")}
    return MachineSettings(sc.operation.operating_cost, sc.operation.turn_weight, full)


def compare(
    scenarios: list[tuple[str, Scenario]],
    units: str | None = None,
    origins: list[dict[str, str]] | None = None,
) -> Comparison:
    """Run each (name, scenario) and put the results side by side; ``origins`` says
    where each machine's cost and turn weight came from (default: the scenario)."""
    from .units import label

    trails = []
    for name, sc in scenarios:
        result, curves, limits = rut_curves(sc, units)  # type: ignore[arg-type]
        trails.append(Trail(name, sc, result, curves, limits))
    u = trails[0].result.units
    settings = [
        _settings(sc, (origins or [{}] * len(scenarios))[i]) for i, (_, sc) in enumerate(scenarios)
    ]
    rows = _speed_rows(trails, label("speed", u)) + _summary_rows(trails)
    return Comparison([name for name, _ in scenarios], trails, rows, settings)


def _mean_speed(t: Trail, direction: str) -> float | None:
    segs = t.result.segments
    if not t.result.summary or not segs:
        return None
    time = sum(s.distance / getattr(s, direction).speed for s in segs)
    return float(sum(s.distance for s in segs) / time)


def _speed_rows(trails: list[Trail], sp: str) -> list[ComparisonRow]:
    rows = [
        ComparisonRow("Mean speed loaded", sp, [_mean_speed(t, "loaded") for t in trails], "max"),
        ComparisonRow(
            "Mean speed unloaded", sp, [_mean_speed(t, "unloaded") for t in trails], "max"
        ),
    ]
    n = max(len(t.scenario.segment) for t in trails)
    for j in range(n):
        rows.append(
            ComparisonRow(
                f"Speed loaded, segment {j + 1}",
                sp,
                [
                    t.result.segments[j].loaded.speed if j < len(t.result.segments) else None
                    for t in trails
                ],
                "max",
            )
        )
    return rows


#: The production rows: (quantity, unit, summary field, better); a row whose values are
#: all null (no weight_per_m3, say) is left out.
SUMMARY_FIELDS: list[tuple[str, str, str, Better]] = [
    ("Turn time", "min", "turn_time", "min"),
    ("Production", "m³/hr", "production_m3_per_hour", "max"),
    ("Production", "MBF/hr", "production_mbf_per_hour", "max"),
    ("Production", "CCF/hr", "production_ccf_per_hour", "max"),
    ("Cost", "$/m³", "cost_per_m3", "min"),
    ("Cost", "$/MBF", "cost_per_mbf", "min"),
    ("Cost", "$/CCF", "cost_per_ccf", "min"),
]


def _summary_rows(trails: list[Trail]) -> list[ComparisonRow]:
    def value(t: Trail, attr: str) -> float | None:
        s = t.result.summary
        return None if s is None else getattr(s, attr, None)

    si = trails[0].result.units == "si"
    fields = SUMMARY_FIELDS if si else [f for f in SUMMARY_FIELDS if "m3" not in f[2]]
    fields += [] if si else [f for f in SUMMARY_FIELDS if "m3" in f[2]]
    rows = []
    for quantity, unit, attr, better in fields:
        values = [value(t, attr) for t in trails]
        if attr == "turn_time" or any(v is not None for v in values):
            rows.append(ComparisonRow(quantity, unit, values, better))
    rows.append(
        ComparisonRow(
            "Fewest round trips to rut limit",
            "trips",
            [None if t.fewest_round_trips is None else float(t.fewest_round_trips) for t in trails],
            "max",
            [trips_exceed(t) for t in trails],
        )
    )
    return rows


def trips_exceed(t: Trail) -> bool:
    """True when no segment of the trail reaches its rut limit within the analysed
    round trips (its fewest round trips is "> 500")."""
    return t.rut_limit_not_reached


def trips_text(t: Trail) -> str:
    """The fewest round trips to the rut limit as shown: ``"> 500"``, ``"6"`` or ``"—"``."""
    return t.fewest_round_trips_text or "—"


def winner_line(c: Comparison) -> str:
    """One line: which machine yields the lowest cost per unit of volume, by how much,
    and which is fastest, or why no machine wins."""
    cost = next((r for r in c.rows if r.quantity == "Cost" and r.best), None)
    failed = [c.machines[i] for i, t in enumerate(c.trails) if not t.result.ok]
    tail = f" ({', '.join(failed)} cannot run the trail)" if failed else ""
    if cost is None:
        return "No machine wins: no cost per unit could be compared" + tail + "."
    best = cost.best[0]
    known = sorted(v for v in cost.values if v is not None)
    lead = ""
    if len(known) > 1 and cost.values[best]:
        runner = known[1] if len(cost.best) == 1 else known[0]
        lead = f", {100 * (runner - known[0]) / runner:.0f} % below the next"
    names = " and ".join(c.machines[i] for i in cost.best)
    turn = next((r for r in c.rows if r.quantity == "Turn time"), None)
    fast = ""
    if turn is not None and turn.best and turn.best != cost.best:
        fast = f"; fastest turn: {' and '.join(c.machines[i] for i in turn.best)}"
    return f"Lowest cost: {names} at {cost.text(best)} {cost.unit}{lead}{fast}{tail}."


__all__ = [
    "MAX_ROUND_TRIPS",
    "Comparison",
    "ComparisonRow",
    "MachineSettings",
    "compare",
    "machine_operation",
    "trips_exceed",
    "trips_text",
    "winner_line",
    "with_machine",
]
