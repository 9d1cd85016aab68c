"""The numbers of a US scenario as the array core takes them, with swept columns.

:class:`ScenarioValues` reads a scenario's fields for a machine model's inputs. Without
``columns`` a machine or operation field is a Python scalar and a segment field a 1-D
array over the segments. With ``columns`` (a sweep: field location → one value per
variant, already in US units) every field gains a leading variant axis: a machine or
operation field is ``(V, 1)``, a segment field ``(V, S)`` and a gear field ``(V, 1, G)``,
so one evaluation of the array core serves every variant. SkidPC's "0 means the default"
rules are applied here, once, for scalars and arrays alike.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from ..models.logforces import LOG_MODELS
from ..models.speed_limits import SEGMENT_LIMIT, SURFACE
from ..scenario import (
    BOGIE_KINDS,
    DEFAULT_MAX_SPEED,
    DEFAULT_MIN_SPEED,
    DEFAULT_SKID_RESISTANCE,
    DEFAULT_WORKPACE,
    Scenario,
)

#: A field location: (section, field, index) with section one of "vehicle", "tires",
#: "gears", "operation", "segment"; index a 0-based segment or gear, "*" for every
#: segment, None for a machine or operation field.
Location = tuple[str, str, int | str | None]
#: The fields that set a speed ceiling (segment and operation alike).
CEILING_FIELDS = ("surface", "speed_limit_loaded", "speed_limit_unloaded")


def _surface_ceilings(names: npt.NDArray[Any], kind: str, direction: str) -> npt.NDArray[Any]:
    """The published ceiling [mph] of each surface name for ``kind`` (NaN: no surface, or
    no figure for the kind's families)."""
    from ..surfaces import ceilings

    unique, inverse = np.unique(names.astype(str), return_inverse=True)
    table = []
    for name in unique:
        found = ceilings(str(name), kind) if name else None
        table.append(np.nan if found is None else getattr(found, direction))
    return np.asarray(table, dtype=float)[inverse].reshape(names.shape)


@dataclass(frozen=True, eq=False, repr=False)  # arrays: no == or repr
class LoadAndProfile:
    """The load and trail inputs of every machine model's array core (US units; any
    field may be an array, broadcast against the others)."""

    turn_weight: npt.ArrayLike  # lb
    log_length: npt.ArrayLike  # ft
    butt_first: npt.ArrayLike  # bool
    log_model: npt.ArrayLike  # 0 arch, 1 ground skidding, 2 full suspension (LOG_MODELS)
    skid_resistance: npt.ArrayLike
    workpace: npt.ArrayLike  # %
    distance: npt.ArrayLike  # ft
    slope: npt.ArrayLike  # %
    cone_index: npt.ArrayLike  # psi


def require_us(sc: Scenario, what: str = "the analysis") -> Scenario:
    """``sc`` if it is in US units; TypeError otherwise (internals take US inputs only)."""
    if sc.units != "us":
        raise TypeError(
            f"{what} takes a scenario in US units, got units = {sc.units!r}; "
            "pass scenario.to_us(), or call skidpc.run(scenario), which converts"
        )
    return sc


def _or_default(value: Any, default: float) -> Any:
    """SkidPC's rule "absent or 0 means the default", for a scalar or an array."""
    if isinstance(value, np.ndarray):
        return np.where(value == 0, default, value)
    return value or default


@dataclass
class ScenarioValues:
    """Fields of a US scenario, with optional swept columns (see the module docstring)."""

    scenario: Scenario
    columns: Mapping[Location, npt.NDArray[Any]] = field(default_factory=dict)
    #: What is read from the scenario alone (a segment field's values, whether it sets a
    #: speed ceiling), by name; several evaluations of one scenario may share it (the
    #: chunks of a maximum-load grid), so that 10,000 segments are read once, not per chunk.
    cache: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        require_us(self.scenario)
        sizes = {len(v) for v in self.columns.values()}
        if len(sizes) > 1:
            raise ValueError(f"swept columns must have one length, got {sorted(sizes)}")
        self.variants: int | None = sizes.pop() if sizes else None

    # ---- raw fields
    def _table(self, section: str) -> Any:
        if section in ("tires", "brakes", "bogie_tracks"):  # vehicle tables (may be absent)
            return getattr(self.scenario.vehicle, section, None)
        return getattr(self.scenario, section, None)

    def optional(self, section: str, name: str, default: Any = np.nan) -> Any:
        """An optional field (extensions): its value, ``(V, 1)`` when swept, or ``default``
        where the field or its whole table is absent."""
        col = self.columns.get((section, name, None))
        if col is not None:
            return col[:, None]
        value = getattr(self._table(section), name, None)
        return default if value is None else value

    def scalar(self, section: str, name: str) -> Any:
        """A machine or operation field: a scalar, or ``(V, 1)`` when swept."""
        col = self.columns.get((section, name, None))
        if col is not None:
            return col[:, None]
        return getattr(self._table(section), name)

    def at(self, section: str, name: str, v: int) -> float:
        """A machine or operation field of variant ``v`` as a float."""
        value = self.scalar(section, name)
        return float(value[v, 0] if isinstance(value, np.ndarray) else value)

    def segment(self, name: str) -> npt.NDArray[Any]:
        """A segment field over the segments: ``(S,)``, or ``(V, S)`` in a sweep (an absent
        optional value, such as ``max_rut_depth``, is NaN)."""
        base = self.cache.get(name)
        if base is None:
            values = [getattr(s, name) for s in self.scenario.segment]
            base = self.cache[name] = np.array([np.nan if v is None else v for v in values])
        return self._listed("segment", name, base.copy() if self.variants is None else base)

    def gears(self, name: str) -> npt.NDArray[np.float64]:
        """A gear field over the gears: ``(G,)``, or ``(V, 1, G)`` in a sweep."""
        gears = getattr(self.scenario.vehicle, "gears", [])
        base = np.array([getattr(g, name) for g in gears], dtype=float)
        out = self._listed("gears", name, base)
        return out if self.variants is None else out[:, None, :]

    def _listed(self, section: str, name: str, base: npt.NDArray[Any]) -> npt.NDArray[Any]:
        """``base`` (one value per segment or gear) with the swept columns of ``name``
        written in: ``(V, len(base))``, or ``base`` itself when nothing is swept."""
        if self.variants is None:
            return base
        kind = object if base.dtype.kind in "US" else base.dtype  # no truncated strings
        out = np.broadcast_to(base.astype(kind), (self.variants, base.size)).copy()
        for (where, key, index), col in self.columns.items():
            if where == section and key == name:
                out[:, slice(None) if index == "*" else int(index)] = (  # type: ignore[arg-type]
                    col[:, None] if index == "*" else col
                )
        return out

    # ---- derived, shared by every machine model
    @property
    def is_bogie(self) -> bool:
        return self.scenario.kind in BOGIE_KINDS

    @property
    def has_front_bogie(self) -> bool:
        """The front axle is a bogie of four tires (``vehicle.front_bogie``, D-5)."""
        return bool(getattr(self.scenario.vehicle, "front_bogie", None))

    def min_speed(self) -> Any:
        """Lowest usable speed with SkidPC's default [mph]."""
        return _or_default(self.scalar("vehicle", "min_speed"), DEFAULT_MIN_SPEED)

    def max_speed(self) -> Any:
        """Speed cap with SkidPC's default [mph]."""
        return _or_default(self.scalar("vehicle", "max_speed"), DEFAULT_MAX_SPEED)

    def log_model(self) -> Any:
        """Code of the log model (index into ``LOG_MODELS``): fully suspended, the rigid
        log (``model.log = "rigid"``, C-4), the arch model (forwarder and clambunk always,
        A-8; otherwise ``arch``) or ground skidding."""
        full = self.scenario.suspension == "full"
        if not full and self.scenario.log_model_name == "rigid":  # C-4, any machine
            return LOG_MODELS.index("rigid")
        arch = np.logical_or(self.is_bogie, self.scalar("operation", "arch"))
        code = np.where(full, LOG_MODELS.index("full"), np.where(arch, 0, 1))
        return code if self.variants is not None else int(code)

    def load_and_profile(self) -> dict[str, Any]:
        """The operation and profile inputs every machine model takes."""
        log_length = self.scalar("operation", "log_length")
        return {
            "turn_weight": self.scalar("operation", "turn_weight"),
            "log_length": 0.0 if log_length is None else log_length,
            "butt_first": self.scalar("operation", "butt_first"),
            "log_model": self.log_model(),
            "skid_resistance": _or_default(
                self.scalar("operation", "skid_resistance"), DEFAULT_SKID_RESISTANCE
            ),
            "workpace": _or_default(self.scalar("operation", "workpace"), DEFAULT_WORKPACE),
            "distance": self.segment("distance"),
            "slope": self.segment("slope"),
            "cone_index": self.segment("cone_index"),
        }

    def log_extensions(self) -> dict[str, Any]:
        """The rigid log's hold point and centre of gravity [ft] (C-4; NaN: the default)."""
        return {
            "hold_distance": self.optional("operation", "hold_distance", 0.0),
            "log_cg_distance": self.optional("operation", "log_cg_distance"),
        }

    # ---- speed ceilings (field realism: surface classes and explicit limits)
    def has_ceilings(self) -> bool:
        """Whether any segment or the operation sets a surface or a speed limit (or a
        sweep varies one): only then is a governing ``speed_limit`` reported."""
        swept = any(key in CEILING_FIELDS for (_, key, _) in self.columns)
        given = self.cache.get(" ceilings")  # a key no field has
        if given is None:
            tables = [self.scenario.operation, *self.scenario.segment]
            given = any(getattr(t, name) is not None for t in tables for name in CEILING_FIELDS)
            self.cache[" ceilings"] = given
        return swept or bool(given)

    def speed_ceilings(self) -> dict[str, Any]:
        """Each direction's ceiling per segment [mph] (NaN: none) and the code of its
        source (:data:`~skidpc.models.speed_limits.SURFACE` or ``SEGMENT_LIMIT``), as
        the array core's inputs; empty when the scenario sets none.

        A segment's own ``speed_limit_*`` wins, then the operation's, then the published
        ceiling of the segment's ``surface`` (or the operation's) for this machine kind
        (:func:`skidpc.surfaces.ceilings`)."""
        if not self.has_ceilings():
            return {}
        names = self._listed(
            "segment",
            "surface",
            np.array([s.surface or "" for s in self.scenario.segment], dtype=object),
        )
        default = self.optional("operation", "surface", "")
        names = np.where(names == "", default, names)
        out: dict[str, Any] = {}
        for direction in ("loaded", "unloaded"):
            published = _surface_ceilings(names, self.scenario.kind, direction)
            field = f"speed_limit_{direction}"
            explicit = self.segment(field).astype(float)
            explicit = np.where(np.isnan(explicit), self.optional("operation", field), explicit)
            given = ~np.isnan(explicit)
            out[f"ceiling_{direction}"] = np.where(given, explicit, published)
            out[f"ceiling_{direction}_source"] = np.where(given, SEGMENT_LIMIT, SURFACE)
        return out

    def terminal_time(self) -> Any:
        """``operation.terminal_time`` [min], scalar or ``(V,)``; absent, the published
        default of the machine kind (:func:`skidpc.surfaces.default_terminal_time`)."""
        value = self.operation("terminal_time")
        if value is not None:
            return value
        from ..surfaces import default_terminal_time

        return default_terminal_time(self.scenario.kind).minutes

    def operation(self, name: str) -> Any:
        """An operation field for the production summary: scalar or ``(V,)``."""
        value = self.scalar("operation", name)
        return value[:, 0] if isinstance(value, np.ndarray) else value
