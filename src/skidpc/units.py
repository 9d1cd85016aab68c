"""Units at the edges: one pint registry (built lazily), conversion of inputs and results.

The models compute in SkidPC 2000's US customary units (lb, in, ft, psi, hp, mph,
tons/acre, minutes). A scenario written in SI is converted once, when it is read,
and a result is converted once, when it is written. Nothing inside
:mod:`skidpc.models` or :mod:`skidpc.analysis` knows about units.
"""

from __future__ import annotations

from collections.abc import Iterable
from functools import cache
from typing import TYPE_CHECKING, Any, Literal

if TYPE_CHECKING:  # pragma: no cover
    import pint

UnitSystem = Literal["us", "si"]


@cache
def registry() -> pint.UnitRegistry:
    """The pint unit registry, built on first use (importing pint takes a while, and a
    US scenario never converts anything)."""
    import pint

    ureg: pint.UnitRegistry = pint.UnitRegistry()
    # pint's ``acre`` is the US survey acre (4046.8726 m²); the notes' slash factor
    # 1 t/ha = 0.1 × 4046.8564224 / 907.18474 tons/acre) uses the international acre.
    ureg.define("international_acre = 4046.8564224 * meter ** 2")
    return ureg


def __getattr__(name: str) -> Any:
    """``ureg`` and ``Q_`` as before, but built only when someone asks for them."""
    if name == "ureg":
        return registry()
    if name == "Q_":
        return registry().Quantity
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


#: Kinds of quantity, with the unit each takes in a US and in an SI scenario
#: (inputs) — see ``scenario-format.md``.
INPUT_UNITS: dict[str, tuple[str, str]] = {
    "weight": ("lb", "kg"),  # masses in inputs (machine, ballast, turn, per MBF/CCF, pull)
    "machine_length": ("inch", "cm"),
    "area": ("inch**2", "cm**2"),
    "trail_length": ("ft", "m"),
    "pressure": ("psi", "kPa"),
    "power": ("hp", "kW"),
    "speed": ("mph", "km/h"),
    "slash": ("short_ton/international_acre", "metric_ton/hectare"),
    "seconds": ("s", "s"),  # reaction time (Part C, C-2): seconds in both systems
}

#: Result quantities: unit in a US and in an SI result.
OUTPUT_UNITS: dict[str, tuple[str, str]] = {
    "force": ("lbf", "kN"),
    "mass": ("lb", "kg"),
    "machine_length": ("inch", "cm"),
    "trail_length": ("ft", "m"),
    "pressure": ("psi", "kPa"),
    "speed": ("mph", "km/h"),
    "acceleration": ("ft/s**2", "m/s**2"),  # braking deceleration (C-2)
}

#: The unit symbol shown beside a value, per kind and system (tables, templates, page).
UNIT_LABELS: dict[str, tuple[str, str]] = {
    "weight": ("lb", "kg"),
    "machine_length": ("in", "cm"),
    "area": ("in²", "cm²"),
    "trail_length": ("ft", "m"),
    "pressure": ("psi", "kPa"),
    "power": ("hp", "kW"),
    "speed": ("mph", "km/h"),
    "slash": ("tons/acre", "t/ha"),
    "force": ("lb", "kN"),
    "mass": ("lb", "kg"),
    "percent": ("%", "%"),
    "time": ("min", "min"),
    "cost": ("$/hr", "$/hr"),
    "fraction": ("", ""),
    "seconds": ("s", "s"),
    "acceleration": ("ft/s²", "m/s²"),
}


#: The label of a sale unit's volume unit (``volume_unit``) in tables and workbooks.
VOLUME_LABELS = {"mbf": "MBF", "ccf": "CCF", "m3": "m³"}


#: pint's factors of the conversions the scenario and result units need, as pint computes
#: them (``float(Q_(1.0, source).to(target).magnitude)``), so that a run in SI does not
#: import pint and build its registry (0.5 s on every SI command). tests/test_units.py
#: checks every entry against pint, exactly, and that every kind's pair is here; a pair
#: not here is asked of pint.
PINT_FACTORS: dict[tuple[str, str], float] = {
    ("cm", "inch"): 0.3937007874015748,
    ("cm**2", "inch**2"): 0.15500031000062,
    ("ft", "m"): 0.30479999999999996,
    ("ft/s**2", "m/s**2"): 0.30479999999999996,
    ("hp", "kW"): 0.7456998715822701,
    ("inch", "cm"): 2.54,
    ("inch**2", "cm**2"): 6.4516,
    ("kPa", "psi"): 0.1450377377302092,
    ("kW", "hp"): 1.3410220895950282,
    ("kg", "lb"): 2.2046226218487757,
    ("km/h", "mph"): 0.621371192237334,
    ("lb", "kg"): 0.4535923700000001,
    ("lbf", "kN"): 0.0044482216152605,
    ("m", "ft"): 3.2808398950131235,
    ("metric_ton/hectare", "short_ton/international_acre"): 0.4460895608098523,
    ("mph", "km/h"): 1.609344,
    ("psi", "kPa"): 6.894757293168363,
    ("s", "s"): 1.0,
    ("short_ton/international_acre", "metric_ton/hectare"): 2.241702312388912,
}


@cache
def unit_factor(source: str, target: str) -> float:
    """Multiplicative factor from ``source`` to ``target`` unit: pint's (from
    :data:`PINT_FACTORS` when there, else from the registry; cached)."""
    known = PINT_FACTORS.get((source, target))
    if known is not None:
        return known
    return pint_factor(source, target)


def pint_factor(source: str, target: str) -> float:
    """The factor from ``source`` to ``target`` unit as pint computes it."""
    quantity = registry().Quantity
    return float(quantity(1.0, source).to(target).magnitude)


def input_to_us(value: float, kind: str, system: UnitSystem) -> float:
    """Convert one scenario input of quantity ``kind`` from ``system`` to US units."""
    if system == "us":
        return value
    us_unit, si_unit = INPUT_UNITS[kind]
    return value * unit_factor(si_unit, us_unit)


def input_from_us(value: float, kind: str, system: UnitSystem) -> float:
    """Convert one scenario input of quantity ``kind`` from US units to ``system``."""
    if system == "us":
        return value
    us_unit, si_unit = INPUT_UNITS[kind]
    return value * unit_factor(us_unit, si_unit)


def output_factor(kind: str, system: UnitSystem) -> float:
    """Factor that turns a US result of quantity ``kind`` into ``system`` units."""
    if system == "us":
        return 1.0
    us_unit, si_unit = OUTPUT_UNITS[kind]
    return unit_factor(us_unit, si_unit)


def label(kind: str, system: UnitSystem) -> str:
    """Unit symbol of quantity ``kind`` in ``system`` (for display only)."""
    us, si = UNIT_LABELS[kind]
    return us if system == "us" else si


#: The seed's slash constant (``Slash / 0.2097484 'convert tonne/ha to tons/acre``).
#: Wrong in both directions (model-notes A-24); kept for reference only, never used.
SEED_SLASH_CONSTANT = 0.2097484


#: One CCF (100 cubic feet) in m³: an SI summary derives production and cost per m³ from
#: them when a scenario gives ``weight_per_ccf`` but no ``weight_per_m3``.
M3_PER_CCF = 2.8316846592  # 100 × 0.3048³, exactly

#: Units of the result fields that are not converted between systems (the same in both).
PLAIN_UNITS: dict[str, str] = {
    "slope": "%",
    "slip": "fraction",
    "turn_time": "min",
    "travel_time": "min",
    "production_mbf_per_hour": "MBF/hr",
    "production_ccf_per_hour": "CCF/hr",
    "production_m3_per_hour": "m³/hr",
    "cost_per_mbf": "$/MBF",
    "cost_per_ccf": "$/CCF",
    "cost_per_m3": "$/m³",
    "passes": "round trips",
}


def unit_of(model: Any, field: str, system: UnitSystem) -> str | None:
    """The unit label of ``field`` of a result table (a class of :mod:`skidpc.results` or
    an instance, whose ``UNITS`` maps its fields to kinds) in ``system``; None for a field
    without a unit (an index, a flag, a name)."""
    kind = getattr(model, "UNITS", {}).get(field)
    if kind is not None:
        return label(kind, system)
    return PLAIN_UNITS.get(field)


def units_table(model: Any, names: Iterable[str], system: UnitSystem) -> dict[str, str]:
    """``{field: unit}`` of the fields ``names`` of a result table that have a unit."""
    return {n: u for n in names if (u := unit_of(model, n, system)) is not None}
