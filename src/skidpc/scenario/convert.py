"""Unit conversion of scenario data trees (plain dicts), field by field.

Each field's unit kind comes from :data:`FIELD_UNITS`, derived from the schema's
declarations; fields without a convertible unit (percentages, minutes, $/hr) are copied.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

from ..units import UnitSystem, input_from_us, input_to_us
from .schema import FIELD_UNITS

if TYPE_CHECKING:
    from .schema import Scenario

Converter = Callable[[float, str], float]


#: Tables inside ``[vehicle]`` converted with their own section of :data:`FIELD_UNITS`.
_VEHICLE_TABLES = ("tires", "brakes", "bogie_tracks")
#: Top-level tables converted as ``[operation]`` is.
_TOP_TABLES = ("operation", "model", "max_load")


def _convert_table(section: str, table: Mapping[str, Any], convert: Converter) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in table.items():
        kind = FIELD_UNITS.get((section, key))
        if kind is not None and isinstance(value, int | float) and not isinstance(value, bool):
            out[key] = convert(float(value), kind)
        elif section == "vehicle" and key in _VEHICLE_TABLES and isinstance(value, Mapping):
            out[key] = _convert_table(key, value, convert)
        elif section == "vehicle" and key == "gears" and isinstance(value, list):
            out[key] = [
                _convert_table("gears", g, convert) if isinstance(g, Mapping) else g for g in value
            ]
        else:
            out[key] = value
    return out


def _convert_vehicle(vehicle: Mapping[str, Any], convert: Converter) -> dict[str, Any]:
    return _convert_table("vehicle", vehicle, convert)


def convert_tree(data: dict[str, Any], system: UnitSystem) -> dict[str, Any]:
    """Scenario data written in ``system`` → the same data in US units."""

    def to_us(value: float, kind: str) -> float:
        return input_to_us(value, kind, system)

    return _convert_scenario(data, to_us, "us")


#: The former private name, kept for callers.
_convert_tree = convert_tree


def _convert_scenario(data: dict[str, Any], convert: Converter, units: str) -> dict[str, Any]:
    out = {**data, "units": units, "vehicle": _convert_vehicle(data["vehicle"], convert)}
    for key in _TOP_TABLES:
        if isinstance(data.get(key), Mapping):
            out[key] = _convert_table(key, data[key], convert)
    out["segment"] = _convert_segments(data["segment"], convert)
    return out


def _convert_segments(segments: list[Any], convert: Converter) -> list[Any]:
    """``_convert_table("segment", s, convert)`` of each segment, with each field's factor
    found once (both converters multiply by a factor: ``convert(v, kind)`` is
    ``v * convert(1.0, kind)``, bit for bit): a long trail has 50,000 numbers."""
    factors: dict[str, float | None] = {}
    out: list[Any] = []
    for seg in segments:
        if type(seg) is not dict:
            out.append(_convert_table("segment", seg, convert))
            continue
        new = seg.copy()  # then only the numbers with a unit replaced
        for key, value in seg.items():
            factor = factors.get(key, False)
            if factor is False:
                kind = FIELD_UNITS.get(("segment", key))
                factor = factors[key] = None if kind is None else convert(1.0, kind)
            if factor is None:
                continue
            t = type(value)
            if t is float or t is int:
                new[key] = value * factor
            elif t is not bool and isinstance(value, int | float):
                new[key] = float(value) * factor  # a NumPy number, as _convert_table makes it
        out.append(new)
    return out


def vehicle_from_us(vehicle: Mapping[str, Any], system: UnitSystem) -> dict[str, Any]:
    """A ``[vehicle]`` table written in US units, in ``system`` (catalogue machines)."""
    if system == "us":
        return dict(vehicle)
    return _convert_vehicle(vehicle, lambda v, kind: input_from_us(v, kind, system))


def scenario_in_units(sc: Scenario, system: UnitSystem) -> dict[str, Any]:
    """The scenario's data (defaults filled in) written in ``system``."""
    data = sc.model_dump(exclude_none=True)
    if sc.units == system:
        return data
    us = data if sc.units == "us" else convert_tree(data, sc.units)
    if system == "us":
        return us
    return _convert_scenario(us, lambda v, kind: input_from_us(v, kind, system), system)
