"""Sale units: several trails, each serving part of the unit's volume.

SkidPC 2000's report advises against applying one trail's production rate to a whole
sale; a unit file lists the trails (scenario files or inline scenarios) with the volume
each serves, and the unit's production and cost are weighted by volume:

    hours_i = volume_i / production_i        cost_i = hours_i · operating_cost_i
    unit production = Σ volume_i / Σ hours_i  unit cost = Σ cost_i / Σ volume_i

(the harmonic, time-weighted mean; an arithmetic mean of the rates would overstate it).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import Field, ValidationError, model_validator

from .analysis import rut_curves
from .json_text import provenance
from .scenario import (
    ScenarioError,
    StrictModel,
    apply_preset,
    describe_error,
    read_raw,
    validate_scenario,
)
from .trail import Trail
from .units import M3_PER_CCF, VOLUME_LABELS


class UnitTrail(StrictModel):
    scenario: str | None = Field(None, description="scenario file, relative to the unit file")
    inline: dict[str, Any] | None = Field(None, description="an inline scenario")
    volume: float = Field(gt=0, description="volume this trail serves [MBF, CCF or m³]")
    name: str = ""

    @model_validator(mode="after")
    def _one_source(self) -> UnitTrail:
        if (self.scenario is None) == (self.inline is None):
            raise ValueError('give either scenario = "file.toml" or an [trail.inline] table')
        return self


class SaleUnitFile(StrictModel):
    title: str = ""
    units: Literal["us", "si"] | None = None
    volume_unit: Literal["mbf", "ccf", "m3"] = "mbf"  # m3 when units = "si" gives none
    trail: list[UnitTrail] = Field(min_length=1)

    @model_validator(mode="before")
    @classmethod
    def _volume_unit_of_si(cls, data: Any) -> Any:
        """An SI sale unit counts its volume in m³ unless it says otherwise."""
        if isinstance(data, dict) and data.get("units") == "si" and "volume_unit" not in data:
            return {**data, "volume_unit": "m3"}
        return data


@dataclass(frozen=True)
class UnitTrailResult:
    name: str
    volume: float
    trail: Trail
    production: float | None  # volume unit per hour
    hours: float | None
    cost: float | None  # $

    @property
    def cost_per_unit(self) -> float | None:
        """$ per unit of volume (MBF or CCF) on this trail."""
        return None if self.cost is None else self.cost / self.volume


@dataclass(frozen=True)
class SaleUnitResult:
    title: str
    volume_unit: str
    trails: list[UnitTrailResult]
    #: The sale unit's file, when known (the ``source`` key of the JSON).
    source: str | None = None

    @property
    def ok(self) -> bool:
        return all(t.trail.result.ok for t in self.trails)

    @property
    def total_volume(self) -> float:
        return sum(t.volume for t in self.trails)

    @property
    def total_hours(self) -> float | None:
        hours = [t.hours for t in self.trails]
        return None if any(h is None for h in hours) else sum(h for h in hours if h is not None)

    @property
    def production(self) -> float | None:
        h = self.total_hours
        return None if not h else self.total_volume / h

    @property
    def cost_per_unit(self) -> float | None:
        costs = [t.cost for t in self.trails]
        if any(c is None for c in costs):
            return None
        return sum(c for c in costs if c is not None) / self.total_volume

    @property
    def total_cost(self) -> float | None:
        """$ for the whole unit (volume-weighted cost per unit × total volume)."""
        c = self.cost_per_unit
        return None if c is None else c * self.total_volume

    def to_dict(self) -> dict[str, Any]:
        return {
            "title": self.title,
            "volume_unit": self.volume_unit,
            "ok": self.ok,
            "total_volume": self.total_volume,
            "total_hours": self.total_hours,
            "production_per_hour": self.production,
            "cost_per_unit": self.cost_per_unit,
            "trails": [
                {
                    "name": t.name,
                    "volume": t.volume,
                    "production_per_hour": t.production,
                    "hours": t.hours,
                    "cost": t.cost,
                    "result": t.trail.result.to_dict(),
                }
                for t in self.trails
            ],
            **provenance(self.quantity_units(), self.source),
        }

    def quantity_units(self) -> dict[str, dict[str, str]]:
        """The units of the JSON's unit-wide figures (``unit``) and of each trail's
        (``trails``; its ``result`` carries its own ``quantity_units``)."""
        v = VOLUME_LABELS.get(self.volume_unit, self.volume_unit)
        per_hour = f"{v}/hr"
        return {
            "unit": {
                "total_volume": v,
                "total_hours": "hr",
                "production_per_hour": per_hour,
                "cost_per_unit": f"$/{v}",
            },
            "trails": {"volume": v, "production_per_hour": per_hour, "hours": "hr", "cost": "$"},
        }


#: The refusal of a scenario file given where a sale unit file is expected.
SCENARIO_GIVEN = (
    "trail: required field is missing; this file is a scenario, not a sale unit: a sale "
    'unit lists [[trail]] tables, each with scenario = "file.toml" or a [trail.inline] '
    "scenario, and its volume (docs/commands.md); 'skidpc run' runs one scenario"
)


def load_unit(path: Path, presets: Any = None) -> tuple[SaleUnitFile, list[tuple[str, Any]]]:
    """Read a unit file and its trails' scenarios (validated); raise :class:`ScenarioError`."""
    raw = read_raw(path)
    if isinstance(raw, dict) and "trail" not in raw and {"vehicle", "segment"} & raw.keys():
        raise ScenarioError(str(path), [SCENARIO_GIVEN], what="sale unit")
    try:
        unit = SaleUnitFile.model_validate(raw)
    except ValidationError as exc:
        problems = [
            line for e in exc.errors() for line in describe_error(e, raw, SaleUnitFile).split("\n")
        ]
        raise ScenarioError(str(path), problems, what="sale unit") from None
    scenarios = []
    problems = []
    for i, t in enumerate(unit.trail, start=1):
        source = f"{path}: trail[{i}]"
        try:
            if t.scenario is not None:
                file = path.parent / t.scenario
                data = read_raw(file)
                source = str(file)
            else:
                data = t.inline
            if presets is not None:
                data = apply_preset(data, presets, source)
            scenarios.append(
                (t.name or (t.scenario or f"trail {i}"), validate_scenario(data, source))
            )
        except ScenarioError as exc:
            problems += [f"{exc.source}: {p}" for p in exc.problems]
    if problems:
        raise ScenarioError(str(path), problems, what="sale unit")
    return unit, scenarios


def analyse_unit(unit: SaleUnitFile, scenarios: list[tuple[str, Any]]) -> SaleUnitResult:
    rows = []
    for (name, sc), t in zip(scenarios, unit.trail, strict=True):
        result, curves, limits = rut_curves(sc, unit.units)
        trail = Trail(name, sc, result, curves, limits)
        s = result.summary
        rate = None
        if s is not None:
            rate = _rate(s, unit.volume_unit)
        hours = t.volume / rate if rate else None
        cost = hours * sc.operation.operating_cost if hours is not None else None
        rows.append(UnitTrailResult(name, t.volume, trail, rate, hours, cost))
    return SaleUnitResult(unit.title, unit.volume_unit, rows)


def _rate(summary: Any, volume_unit: str) -> float | None:
    """Production per hour in ``volume_unit``; per m³ from the CCF figure (1 CCF =
    2.8317 m³) when the scenario gives no ``weight_per_m3``, as an SI summary does."""
    if volume_unit == "mbf":
        return summary.production_mbf_per_hour
    if volume_unit == "ccf":
        return summary.production_ccf_per_hour
    if summary.production_m3_per_hour is not None:
        return summary.production_m3_per_hour
    ccf = summary.production_ccf_per_hour
    return None if ccf is None else ccf * M3_PER_CCF
