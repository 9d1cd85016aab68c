"""Typed results and diagnostics, serialised to the result JSON of the contract.

The analysis fills these objects in US units; :meth:`RunResult.in_units` converts a
whole result once for output. Numbers are kept at full precision; rounding belongs to
the table, the page and the workbook's display formats.
"""

import json
from collections.abc import Iterable
from typing import Any, ClassVar, Literal, NamedTuple, Self

from pydantic import (
    BaseModel,
    ConfigDict,
    PrivateAttr,
    SerializerFunctionWrapHandler,
    model_serializer,
)

from .frames import SEGMENT_FIELDS
from .json_text import finite_json, finite_json_text, provenance
from .units import (
    INPUT_UNITS,
    M3_PER_CCF,
    OUTPUT_UNITS,
    UnitSystem,
    input_from_us,
    label,
    output_factor,
    units_table,
)

Severity = Literal["error", "warning", "info"]

_new = object.__new__
_setattr = object.__setattr__


#: Each class's set of its fields, shared by the objects made with all of them (a set each
#: was half of :func:`built`'s time); assigning a field adds a name already in it.
_ALL_FIELDS: dict[type[Any], set[str]] = {}


def built(cls: type[Any], values: dict[str, Any], private: dict[str, Any] | None = None) -> Any:
    """``cls.model_construct(**values)`` for ``values`` that name every field of ``cls``
    (in field order), with ``private`` its private attributes (all, or None for a class
    without): the same object without model_construct's per-field bookkeeping."""
    m = _new(cls)
    _setattr(m, "__dict__", values)
    every = _ALL_FIELDS.get(cls) or _ALL_FIELDS.setdefault(cls, set(cls.model_fields))
    _setattr(m, "__pydantic_fields_set__", every if len(values) == len(every) else set(values))
    _setattr(m, "__pydantic_extra__", None)
    _setattr(m, "__pydantic_private__", private)
    return m


def _copied(obj: Any, values: dict[str, Any]) -> Any:
    """``obj.model_copy(update=...)`` that gives the fields ``values`` (all of them)."""
    m = _new(type(obj))
    _setattr(m, "__dict__", values)
    have = obj.__pydantic_fields_set__  # shared (:func:`built`) when it holds every field
    _setattr(m, "__pydantic_fields_set__", have if values.keys() <= have else have | values.keys())
    _setattr(m, "__pydantic_extra__", None)
    _setattr(m, "__pydantic_private__", None)
    return m


_FACTORS: dict[UnitSystem, dict[str, float]] = {}


def output_factors(system: UnitSystem) -> dict[str, float]:
    """:func:`skidpc.units.output_factor` of every result kind in ``system``."""
    if system not in _FACTORS:
        _FACTORS[system] = {kind: output_factor(kind, system) for kind in OUTPUT_UNITS}
    return _FACTORS[system]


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
        key = (self.kind, system)
        if key not in _QUOTED:
            _QUOTED[key] = _quoted_unit(self.kind, system)
        factor, unit = _QUOTED[key]
        shown = 0 if factor is None else self.value * factor
        return f"{format(shown, fmt)} {unit}"


#: (kind, system) → (factor from US, unit label) of the kinds a :class:`Measure` quotes.
_QUOTED: dict[tuple[str, UnitSystem], tuple[float | None, str]] = {}


def _quoted_unit(kind: str, system: UnitSystem) -> tuple[float | None, str]:
    """A result kind's output factor or an input kind's (None for a kind of neither,
    quoted as 0), and the kind's unit label."""
    if kind in OUTPUT_UNITS:
        return output_factor(kind, system), label(kind, system)
    factor = input_from_us(1.0, kind, system) if kind in INPUT_UNITS else None
    return factor, label(kind, system)


class Diagnostic(BaseModel):
    """A physical failure or a warning, as SkidPC 2000's message boxes.

    Built by the analysis in US units with :meth:`worded`: the message template and the
    values it quotes are kept, so :meth:`in_units` words the message in the user's units
    at the output (the analysis itself never formats for a unit system).
    """

    model_config = ConfigDict(frozen=True, defer_build=True)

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
    ) -> "Diagnostic":
        """A diagnostic whose message is ``template`` formatted with ``values`` (US units).

        Made without validation (the analysis gives the types the fields declare; a
        10,000-segment trail can have thousands of warnings)."""
        fields = {
            "severity": severity,
            "code": code,
            "segment": segment,
            "message": _word(template, values, "us"),
            "suggestion": suggestion,
        }
        return cls._made(fields, template, values)  # ``values``: this call's own dict

    @classmethod
    def per_segment(
        cls,
        severity: Severity,
        code: str,
        segments: Iterable[int],
        template: str,
        suggestion: str | None = None,
    ) -> list["Diagnostic"]:
        """``worded(severity, code, j, template, suggestion, j=j)`` for each segment ``j``
        of ``segments``, for a template that quotes only ``{j}``: made in one loop (a
        warning on every one of 10,000 segments)."""
        return [
            cls._made(
                {
                    "severity": severity,
                    "code": code,
                    "segment": j,
                    "message": template.format(j=j),
                    "suggestion": suggestion,
                },
                template,
                {"j": j},
            )
            for j in segments
        ]

    @classmethod
    def _made(
        cls, fields: dict[str, Any], template: str | None, values: dict[str, Measure | str | int]
    ) -> "Diagnostic":
        """A diagnostic of every field in ``fields`` (in field order), with its message's
        template and values (:func:`built`)."""
        out: Diagnostic = built(cls, fields, {"_template": template, "_values": values})
        return out

    def in_units(self, system: UnitSystem) -> "Diagnostic":
        """The same diagnostic with its message quoting values in ``system``."""
        # the private attributes read where pydantic keeps them: ``self._template`` goes
        # through BaseModel.__getattr__ (some 3 µs; a long trail has thousands of these)
        private = self.__pydantic_private__ or {}
        template, values = private.get("_template"), private.get("_values", {})
        if template is None or not any(isinstance(m, Measure) for m in values.values()):
            return self  # only a Measure is worded by unit system
        message = _word(template, values, system)
        return self._made({**self.__dict__, "message": message}, template, values)


def _word(template: str, values: dict[str, Measure | str | int], system: UnitSystem) -> str:
    shown = values  # copied when a value is a Measure (one loop: thousands of warnings)
    for key, m in values.items():
        if isinstance(m, Measure):
            if shown is values:
                shown = dict(values)
            shown[key] = m.quote(system)
    return template.format_map(shown)


class Quantities(BaseModel):
    """A result table whose fields' output unit kinds (:data:`skidpc.units.OUTPUT_UNITS`)
    are declared once, in ``UNITS``; :meth:`converted` scales exactly those fields."""

    UNITS: ClassVar[dict[str, str]] = {}
    # built on first use, not at import: `skidpc validate` never makes a result
    model_config = ConfigDict(defer_build=True)

    def converted(self, system: UnitSystem) -> Self:
        """The same values (US units) in ``system``; fields without a unit unchanged."""
        if self.__pydantic_private__ is not None or self.__pydantic_extra__ is not None:
            update: dict[str, Any] = {}
            for name, kind in self.UNITS.items():
                value = getattr(self, name)
                update[name] = None if value is None else value * output_factor(kind, system)
            return self.model_copy(update=update)
        factors = output_factors(system)
        values = dict(self.__dict__)
        for name, kind in self.UNITS.items():
            value = values[name]
            values[name] = None if value is None else value * factors[kind]
        out: Self = _copied(self, values)
        return out


class WheeledDirection(Quantities):
    UNITS: ClassVar[dict[str, str]] = {
        "speed": "speed",
        "front_load": "force",
        "rear_load": "force",
        "contact_stress_front": "pressure",
        "contact_stress_rear": "pressure",
    }
    speed: float
    slip: float
    front_load: float
    rear_load: float
    contact_stress_front: float
    contact_stress_rear: float


#: What sets a direction's speed (:data:`skidpc.models.speed_limits.SPEED_LIMITS`).
SpeedLimit = Literal[
    "power", "max_speed", "stopping_distance", "brake_capacity", "surface", "segment_limit"
]


class LimitedWheeledDirection(WheeledDirection):
    """A wheeled direction with the governing speed limit (present when the scenario sets
    a surface or a speed ceiling and no braking analysis runs)."""

    speed_limit: SpeedLimit


class BrakedWheeledDirection(WheeledDirection):
    """A wheeled direction with the braking analysis of C-2 in the model reference (present only
    when the scenario gives ``operation.stopping_distance``)."""

    UNITS: ClassVar[dict[str, str]] = {
        **WheeledDirection.UNITS,
        "braking_deceleration": "acceleration",
        "stopping_speed": "speed",
        "brake_capacity_speed": "speed",
        "free_rolling_force": "force",
    }
    speed_limit: SpeedLimit
    braking_deceleration: float
    stopping_speed: float
    brake_capacity_speed: float | None
    free_rolling_force: float


class TrackedDirection(Quantities):
    UNITS: ClassVar[dict[str, str]] = {
        "speed": "speed",
        "resultant_location": "machine_length",
        "contact_length": "machine_length",
        "max_pressure": "pressure",
    }
    speed: float
    slip: float
    resultant_location: float
    contact_length: float
    max_pressure: float


class LimitedTrackedDirection(TrackedDirection):
    """A tracked direction with the governing speed limit, ``"power"`` (the gear curve)
    or a ceiling (present when the scenario sets a surface or a speed ceiling)."""

    speed_limit: SpeedLimit


Direction = (
    BrakedWheeledDirection
    | LimitedWheeledDirection
    | WheeledDirection
    | LimitedTrackedDirection
    | TrackedDirection
)


class SegmentResult(Quantities):
    UNITS: ClassVar[dict[str, str]] = {
        "distance": "trail_length",
        "cone_index": "pressure",
        "log_normal_force": "force",
        "log_tangential_force": "force",
        "winch_tension": "force",
    }
    index: int
    distance: float
    slope: float
    cone_index: float
    log_normal_force: float | None
    log_tangential_force: float
    winch_tension: float | None
    loaded: Direction
    unloaded: Direction

    def converted(self, system: UnitSystem) -> Self:
        out = super().converted(system)
        out.__dict__["loaded"] = self.loaded.converted(system)  # out is a new copy
        out.__dict__["unloaded"] = self.unloaded.converted(system)
        out.__pydantic_fields_set__.update(("loaded", "unloaded"))
        return out


class Summary(Quantities):
    UNITS: ClassVar[dict[str, str]] = {"turn_weight": "mass"}
    turn_weight: float
    turn_time: float
    production_mbf_per_hour: float | None  # null without operation.weight_per_mbf
    production_ccf_per_hour: float | None
    cost_per_mbf: float | None
    cost_per_ccf: float | None
    travel_time: float | None = None  # skidpc addition: turn time without the terminal time
    #: With operation.weight_per_m3, or in SI from the CCF figures (the keys are left out
    #: of the JSON otherwise).
    production_m3_per_hour: float | None = None
    cost_per_m3: float | None = None

    def converted(self, system: UnitSystem) -> Self:
        """In SI production and cost are given per m³ always: from ``weight_per_ccf`` when
        the scenario gives no ``weight_per_m3`` (1 CCF = 100 ft³ = 2.8317 m³). A US
        summary, and one with its own m³ figures, only has its units converted."""
        out = super().converted(system)
        if system != "si" or out.production_m3_per_hour is not None:
            return out
        ccf, cost = out.production_ccf_per_hour, out.cost_per_ccf
        if ccf is None:
            return out
        return out.model_copy(
            update={
                "production_m3_per_hour": ccf * M3_PER_CCF,
                "cost_per_m3": None if cost is None else cost / M3_PER_CCF,
            }
        )

    @model_serializer(mode="wrap")
    def _without_absent_m3(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        """The m³ keys only when the scenario gives weight_per_m3, so that a scenario
        without it dumps exactly the contract's summary."""
        data: dict[str, Any] = handler(self)
        if self.production_m3_per_hour is None:
            data.pop("production_m3_per_hour", None)
            data.pop("cost_per_m3", None)
        return data


class RutResult(Quantities):
    UNITS: ClassVar[dict[str, str]] = {"end_rut_depth": "machine_length"}
    index: int
    passes: int
    passes_exceed_limit: bool
    end_rut_depth: float


class SegmentMaxLoad(Quantities):
    """The largest (and smallest) turn weight one segment alone lets through (C-3)."""

    UNITS: ClassVar[dict[str, str]] = {"turn_weight": "mass", "min_turn_weight": "mass"}
    index: int
    turn_weight: float | None
    binding: str | None
    min_turn_weight: float | None
    contiguous: bool


class MaxLoad(Quantities):
    """The maximum load for the conditions (C-3 of the model reference, ``docs/model.md``):
    the trail's largest feasible turn weight, the constraint and segment that bind it, and
    each segment's own."""

    UNITS: ClassVar[dict[str, str]] = {"turn_weight": "mass", "min_turn_weight": "mass"}
    turn_weight: float | None
    segment: int | None
    binding: str | None
    min_turn_weight: float | None
    contiguous: bool
    segments: list[SegmentMaxLoad]
    summary: Summary | None

    def quantity_units(self, system: UnitSystem) -> dict[str, dict[str, str]]:
        """The unit of every quantity of ``skidpc maxload``'s JSON in ``system``: the
        trail's maximum (``max_load``), each segment's (``segments``) and the summary at
        the maximum load (``summary``)."""
        return {
            "max_load": units_table(MaxLoad, MaxLoad.model_fields, system),
            "segments": units_table(SegmentMaxLoad, SegmentMaxLoad.model_fields, system),
            "summary": units_table(Summary, Summary.model_fields, system),
        }

    def converted(self, system: UnitSystem) -> Self:
        out = super().converted(system)
        return out.model_copy(
            update={
                "segments": [s.converted(system) for s in self.segments],
                "summary": None if self.summary is None else self.summary.converted(system),
            }
        )


class RunResult(BaseModel):
    model_config = ConfigDict(defer_build=True)
    units: UnitSystem
    vehicle_kind: str
    ok: bool
    segments: list[SegmentResult]
    summary: Summary | None
    rut: list[RutResult] | None
    diagnostics: list[Diagnostic]
    title: str = ""
    max_load: MaxLoad | None = None  # extensions.md C-3, only with a [max_load] table
    _scenario: Any = PrivateAttr(None)  # the scenario run (skidpc.run), for rut_frame
    _source: str | None = PrivateAttr(None)  # the scenario's file, when known
    _curves: Any = PrivateAttr(None)  # skidpc.analysis.rut_curves, given by skidpc.run

    @property
    def scenario(self) -> Any:
        """The :class:`~skidpc.Scenario` this result was computed from (None for a result
        not made by :func:`skidpc.run`)."""
        return self._scenario

    def with_source(
        self, source: str | None = None, scenario: Any = None, curves: Any = None
    ) -> "RunResult":
        """This result remembering the file its scenario was read from (the ``source`` key
        of the result JSON) and, when given, the scenario and the function that computes
        its rut curves, ``curves(scenario, units, round_trips)`` (as
        :func:`skidpc.analysis.rut_curves`; :meth:`rut_curves` calls it). :func:`skidpc.run`
        gives both."""
        out = self.model_copy()
        out._source = source
        if scenario is not None:
            out._scenario = scenario
        if curves is not None:
            out._curves = curves
        return out

    def rut_curves(self, round_trips: int | None = None) -> Any:
        """The rut depth after each of ``round_trips`` round trips (default 500) per
        segment, in this result's units (:class:`skidpc.analysis.RutCurves`); needs a
        result of :func:`skidpc.run`."""
        if self._scenario is None or self._curves is None:
            raise ValueError("the rut curves need the scenario: use the result of skidpc.run")
        from .models.rut import MAX_ROUND_TRIPS

        return self._curves(self._scenario, self.units, round_trips or MAX_ROUND_TRIPS)

    def quantity_units(self) -> dict[str, dict[str, str]]:
        """The unit of every quantity of this result, per table of the result JSON:
        ``segments`` (the segment's own fields and, prefixed ``loaded.``/``unloaded.``,
        its directions'), ``summary``, ``rut`` and ``max_load`` (the JSON's
        ``quantity_units``). Fields without a unit (counts of segments, flags, names) are
        left out."""
        system = self.units

        def table(model: Any, names: Any) -> dict[str, str]:
            return units_table(model, names, system)

        segments = table(SegmentResult, SEGMENT_FIELDS)
        if self.segments:
            for direction in ("loaded", "unloaded"):
                d = getattr(self.segments[0], direction)
                for name, unit in table(d, type(d).model_fields).items():
                    segments[f"{direction}.{name}"] = unit
        return {
            "segments": segments,
            "summary": table(Summary, Summary.model_fields),
            "rut": table(RutResult, RutResult.model_fields),
            "max_load": table(MaxLoad, MaxLoad.model_fields),
        }

    def segments_frame(self) -> Any:
        """One row per segment and direction as a pandas DataFrame, units in the column
        names (:func:`skidpc.frames.segments_frame`)."""
        from .frames import segments_frame

        return segments_frame(self)

    def rut_frame(self, round_trips: int | None = None) -> Any:
        """The rut depth after each round trip per segment as a pandas DataFrame
        (:func:`skidpc.frames.rut_frame`)."""
        from .frames import rut_frame

        return rut_frame(self, round_trips)

    @property
    def error(self) -> Diagnostic | None:
        return next((d for d in self.diagnostics if d.severity == "error"), None)

    def in_units(self, system: UnitSystem) -> "RunResult":
        """This result (computed in US units) with every quantity in ``system`` and every
        message worded in it."""
        return self._converted(system, rows=True)

    def _with_rows_in(self, system: UnitSystem) -> "RunResult":
        """:meth:`in_units` of a result whose segment and rut rows were made in ``system``
        already (``result_of`` with the system's output factors, :func:`skidpc.run`):
        the summary, messages and maximum load converted, the rows kept."""
        return self._converted(system, rows=False)

    def _converted(self, system: UnitSystem, rows: bool) -> "RunResult":
        if system == self.units:
            return self
        if self.units != "us":
            raise ValueError("results are converted from US units only")
        update: dict[str, Any] = {
            "units": system,
            "summary": None if self.summary is None else self.summary.converted(system),
            "diagnostics": [d.in_units(system) for d in self.diagnostics],
            "max_load": None if self.max_load is None else self.max_load.converted(system),
        }
        if rows:
            update["segments"] = [s.converted(system) for s in self.segments]
            update["rut"] = None if self.rut is None else [r.converted(system) for r in self.rut]
        return self.model_copy(update=update)

    def json_data(self) -> dict[str, Any]:
        """:meth:`to_dict` before its non-finite numbers are nulled (:func:`finite_json`;
        a result of :func:`skidpc.run` has none)."""
        data = self.model_dump(mode="python")
        if data["max_load"] is None:  # the key exists only when the search was asked for
            del data["max_load"]
        data.update(self._additions())
        return data

    def _additions(self) -> dict[str, Any]:
        """The keys after the model's own (additions, never renames): the version, the
        file and every quantity's unit."""
        return provenance(self.quantity_units(), self._source)

    @property
    def source(self) -> str | None:
        """The scenario's file, when the result was made from one (the command line's)."""
        return self._source

    def to_dict(self) -> dict[str, Any]:
        """The contract's result object (JSON-ready, non-finite numbers as null)."""
        data: dict[str, Any] = finite_json(self.json_data())
        return data

    def to_json(self, indent: int | None = 2) -> str:
        """The JSON text of :meth:`to_dict`. Indented, it is written from the model by
        pydantic-core's serializer, with no dictionary made on the way (numbers spelt as
        :func:`finite_json_text` spells them)."""
        if indent is None or indent <= 0:
            return json.dumps(self.to_dict(), indent=indent, allow_nan=False)
        body, more = self._json_parts(indent)
        return f"{body[:-2].decode()},\n{more[2:]}"  # the additions after the model's keys

    def json_chunks(self) -> list[bytes | memoryview]:
        """:meth:`to_json`'s text and a newline, as ASCII bytes in two pieces to be
        written one after the other (the result of a long trail, tens of megabytes, is
        not copied to join, decode and encode it)."""
        body, more = self._json_parts(2)
        return [memoryview(body)[:-2], f",\n{more[2:]}\n".encode("ascii")]

    def _json_parts(self, indent: int) -> tuple[bytes, str]:
        """The model's indented JSON (ASCII bytes) and the additions' (text)."""
        from pydantic_core import to_json

        exclude = {"max_load"} if self.max_load is None else None
        body = to_json(self, indent=indent, ensure_ascii=True, inf_nan_mode="null", exclude=exclude)
        return body, finite_json_text(self._additions(), indent)
