"""Typed results and diagnostics, serialised to the result JSON of the contract.

The analysis fills these objects in US units; :meth:`RunResult.in_units` converts a
whole result once for output. Numbers are kept at full precision; rounding belongs to
the table, the page and the workbook's display formats.
"""

from __future__ import annotations

import json
import math
from typing import Any, Literal, NamedTuple

from pydantic import BaseModel, ConfigDict, PrivateAttr

from .units import INPUT_UNITS, OUTPUT_UNITS, UnitSystem, input_from_us, label, output_factor

Severity = Literal["error", "warning", "info"]


class Measure(NamedTuple):
    """A value quoted in a message: US value, its quantity kind and its format per system.

    ``kind`` is a result kind of :data:`skidpc.units.OUTPUT_UNITS` (or an input kind such
    as ``slash``), None for a pure number; ``us``/``si`` are format specs (``".2f"``).
    """

    value: float
    kind: str | None = None
    us: str = "g"
    si: str = "g"

    def quote(self, system: UnitSystem) -> str:
        """``"12.30 in"`` in ``system``."""
        fmt = self.us if system == "us" else self.si
        if self.kind is None:
            return format(self.value, fmt)
        if self.kind in OUTPUT_UNITS:
            shown = self.value * output_factor(self.kind, system)
        else:
            shown = input_from_us(self.value, self.kind, system) if self.kind in INPUT_UNITS else 0
        return f"{format(shown, fmt)} {label(self.kind, system)}"


class Diagnostic(BaseModel):
    """A physical failure or a warning, as SkidPC 2000's message boxes.

    Built by the analysis in US units with :meth:`worded`: the message template and the
    values it quotes are kept, so :meth:`in_units` words the message in the user's units
    at the output (the analysis itself never formats for a unit system).
    """

    model_config = ConfigDict(frozen=True)

    severity: Severity
    code: str
    segment: int | None  # 1-based; None for the whole run
    message: str
    suggestion: str | None = None
    _template: str | None = PrivateAttr(None)
    _values: dict[str, Measure | str | int] = PrivateAttr(default_factory=dict)

    @classmethod
    def worded(
        cls,
        severity: Severity,
        code: str,
        segment: int | None,
        template: str,
        suggestion: str | None = None,
        **values: Measure | str | int,
    ) -> Diagnostic:
        """A diagnostic whose message is ``template`` formatted with ``values`` (US units)."""
        d = cls(
            severity=severity,
            code=code,
            segment=segment,
            message=_word(template, values, "us"),
            suggestion=suggestion,
        )
        d._template, d._values = template, dict(values)
        return d

    def in_units(self, system: UnitSystem) -> Diagnostic:
        """The same diagnostic with its message quoting values in ``system``."""
        if self._template is None:
            return self
        out = self.model_copy(update={"message": _word(self._template, self._values, system)})
        out._template, out._values = self._template, self._values
        return out


def _word(template: str, values: dict[str, Measure | str | int], system: UnitSystem) -> str:
    return template.format(
        **{k: m.quote(system) if isinstance(m, Measure) else m for k, m in values.items()}
    )


class WheeledDirection(BaseModel):
    speed: float
    slip: float
    front_load: float
    rear_load: float
    contact_stress_front: float
    contact_stress_rear: float


class TrackedDirection(BaseModel):
    speed: float
    slip: float
    resultant_location: float
    contact_length: float
    max_pressure: float


class SegmentResult(BaseModel):
    index: int
    distance: float
    slope: float
    cone_index: float
    log_normal_force: float | None
    log_tangential_force: float
    winch_tension: float | None
    loaded: WheeledDirection | TrackedDirection
    unloaded: WheeledDirection | TrackedDirection


class Summary(BaseModel):
    turn_weight: float
    turn_time: float
    production_mbf_per_hour: float
    production_ccf_per_hour: float
    cost_per_mbf: float | None
    cost_per_ccf: float | None
    travel_time: float | None = None  # skidpc addition: turn time without the terminal time


class RutResult(BaseModel):
    index: int
    passes: int
    passes_exceed_limit: bool
    end_rut_depth: float


class RunResult(BaseModel):
    units: UnitSystem
    vehicle_kind: str
    ok: bool
    segments: list[SegmentResult]
    summary: Summary | None
    rut: list[RutResult] | None
    diagnostics: list[Diagnostic]
    title: str = ""

    @property
    def error(self) -> Diagnostic | None:
        return next((d for d in self.diagnostics if d.severity == "error"), None)

    def in_units(self, system: UnitSystem) -> RunResult:
        """This result (computed in US units) with every quantity in ``system``."""
        if system == self.units:
            return self
        if self.units != "us":
            raise ValueError("results are converted from US units only")
        force = output_factor("force", system)
        length = output_factor("machine_length", system)
        trail = output_factor("trail_length", system)
        pressure = output_factor("pressure", system)
        speed = output_factor("speed", system)
        mass = output_factor("mass", system)

        def scale(v: float | None, f: float) -> float | None:
            return None if v is None else v * f

        def direction(
            d: WheeledDirection | TrackedDirection,
        ) -> WheeledDirection | TrackedDirection:
            if isinstance(d, WheeledDirection):
                return WheeledDirection(
                    speed=d.speed * speed,
                    slip=d.slip,
                    front_load=d.front_load * force,
                    rear_load=d.rear_load * force,
                    contact_stress_front=d.contact_stress_front * pressure,
                    contact_stress_rear=d.contact_stress_rear * pressure,
                )
            return TrackedDirection(
                speed=d.speed * speed,
                slip=d.slip,
                resultant_location=d.resultant_location * length,
                contact_length=d.contact_length * length,
                max_pressure=d.max_pressure * pressure,
            )

        segments = [
            SegmentResult(
                index=s.index,
                distance=s.distance * trail,
                slope=s.slope,
                cone_index=s.cone_index * pressure,
                log_normal_force=scale(s.log_normal_force, force),
                log_tangential_force=s.log_tangential_force * force,
                winch_tension=scale(s.winch_tension, force),
                loaded=direction(s.loaded),
                unloaded=direction(s.unloaded),
            )
            for s in self.segments
        ]
        summary = None
        if self.summary is not None:
            summary = self.summary.model_copy(
                update={"turn_weight": self.summary.turn_weight * mass}
            )
        rut = None
        if self.rut is not None:
            rut = [
                r.model_copy(update={"end_rut_depth": r.end_rut_depth * length}) for r in self.rut
            ]
        return self.model_copy(
            update={
                "units": system,
                "segments": segments,
                "summary": summary,
                "rut": rut,
                "diagnostics": [d.in_units(system) for d in self.diagnostics],
            }
        )

    def to_dict(self) -> dict[str, Any]:
        """The contract's result object (JSON-ready, non-finite numbers as null)."""
        data = self.model_dump(mode="python")
        return _finite(data)

    def to_json(self, indent: int | None = 2) -> str:
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)


def _finite(data: Any) -> Any:
    if isinstance(data, float):
        return data if math.isfinite(data) else None
    if isinstance(data, dict):
        return {k: _finite(v) for k, v in data.items()}
    if isinstance(data, list):
        return [_finite(v) for v in data]
    return data
