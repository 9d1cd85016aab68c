"""The plausible range of each number of a scenario, and the look of a file's units.

:data:`PLAUSIBLE` declares once per field, for both unit systems, the values a machine of
the classes SkidPC 2000 models takes (round numbers in each system, not conversions of
each other); :func:`units_look` says when a file's numbers look like the other system's.
They work on a scenario's plain data, valid or not: :mod:`skidpc.plausibility` words
the warnings of a valid scenario, and a refused file's refusal carries the verdict on its
units too (:func:`refusal_note`), since the wrong units are often why a rule refused it.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterator
from functools import partial
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from ..units import UnitSystem

if TYPE_CHECKING:  # pragma: no cover
    import numpy.typing as npt


class Range(NamedTuple):  # a NamedTuple, not a dataclass: made at once, as every command starts
    """The plausible values of one field: ``us`` and ``si`` as (low, high), inclusive;
    ``si`` None when the field has the same unit in both systems."""

    us: tuple[float, float]
    si: tuple[float, float] | None = None

    def bounds(self, system: UnitSystem) -> tuple[float, float]:
        return self.si if system == "si" and self.si is not None else self.us

    @property
    def same_in_both(self) -> bool:
        return self.si is None


#: (section, field) → plausible range; sections as :data:`skidpc.scenario.FIELD_QUANTITIES`
#: (``vehicle``, ``tires``, ``gears``, ``brakes``, ``bogie_tracks``, ``operation``,
#: ``segment``). Machines of the classes SkidPC 2000 models, from small cable skidders to
#: large eight-wheel forwarders and D6-class crawlers, fall well inside every range.
PLAUSIBLE: dict[tuple[str, str], Range] = {
    ("vehicle", "weight"): Range((5_000, 150_000), (2_300, 68_000)),
    ("vehicle", "engine_power"): Range((40, 450), (30, 340)),
    ("vehicle", "driveline_efficiency"): Range((50, 95)),
    ("vehicle", "cg_height"): Range((15, 120), (40, 300)),
    ("vehicle", "hitch_height"): Range((10, 150), (25, 380)),
    ("vehicle", "min_speed"): Range((0.3, 5), (0.5, 8)),
    ("vehicle", "max_speed"): Range((2, 25), (3, 40)),
    ("vehicle", "wheelbase"): Range((60, 320), (150, 800)),
    ("vehicle", "ballast_per_front_wheel"): Range((0, 5_000), (0, 2_300)),
    ("vehicle", "track_length"): Range((40, 200), (100, 500)),
    ("vehicle", "track_width"): Range((10, 40), (25, 100)),
    ("vehicle", "grouser_height"): Range((0.5, 4), (1.3, 10)),
    ("vehicle", "shoe_area"): Range((40, 600), (250, 3_900)),
    ("vehicle", "road_wheel_diameter"): Range((4, 30), (10, 75)),
    ("vehicle", "min_clearance"): Range((6, 30), (15, 75)),
    ("tires", "diameter"): Range((30, 90), (75, 230)),
    ("tires", "width"): Range((10, 45), (25, 115)),
    ("tires", "rim_diameter"): Range((15, 42), (38, 107)),
    ("tires", "ply_rating"): Range((4, 40)),
    ("tires", "front_inflation"): Range((10, 80), (70, 550)),  # forwarders run up to 5.5 bar
    ("tires", "rear_inflation"): Range((10, 80), (70, 550)),
    ("tires", "front_rated_load"): Range((2_000, 40_000), (900, 18_000)),
    ("tires", "rear_rated_load"): Range((2_000, 40_000), (900, 18_000)),
    ("gears", "speed"): Range((0.5, 12), (0.8, 20)),
    ("gears", "drawbar_pull"): Range((1_000, 80_000), (450, 36_000)),
    ("brakes", "brake_power"): Range((5, 400), (4, 300)),
    ("bogie_tracks", "width"): Range((15, 45), (38, 115)),
    ("bogie_tracks", "contact_length"): Range((30, 150), (75, 380)),
    ("operation", "turn_weight"): Range((500, 60_000), (230, 27_000)),
    ("operation", "log_length"): Range((8, 120), (2.5, 37)),
    ("operation", "workpace"): Range((40, 100)),
    ("operation", "terminal_time"): Range((2, 90)),
    ("operation", "delay"): Range((0, 50)),
    ("operation", "operating_cost"): Range((20, 500)),
    ("operation", "weight_per_mbf"): Range((4_000, 20_000), (1_800, 9_000)),
    ("operation", "weight_per_ccf"): Range((2_500, 8_000), (1_100, 3_600)),
    ("operation", "weight_per_m3"): Range((600, 3_000), (300, 1_400)),
    ("operation", "stopping_distance"): Range((3, 200), (1, 60)),
    ("segment", "distance"): Range((10, 5_000), (3, 1_500)),
    ("segment", "slope"): Range((-60, 60)),
    ("segment", "cone_index"): Range((30, 1_000), (200, 7_000)),
    ("segment", "slash"): Range((0, 50), (0, 110)),
    ("segment", "max_rut_depth"): Range((1, 30), (2.5, 75)),
}

#: Fields whose 0 means "the default" (never implausible).
ZERO_IS_DEFAULT = {
    ("vehicle", "min_speed"),
    ("vehicle", "max_speed"),
    ("operation", "workpace"),
    ("operation", "turn_weight"),  # an empty run, as the maximum-load search does
}


def _fields(
    data: dict[str, Any],
) -> Iterator[tuple[str, str, Callable[[], str], int | None, Any]]:
    """(section, field, its path (a function: made only for a finding), segment, value)
    of every number of a scenario's data but the segments' (:func:`_segment_findings`)."""
    vehicle = data.get("vehicle", {})
    for name, value in vehicle.items():
        if isinstance(value, dict):
            for sub, v in value.items():
                yield name, sub, partial("vehicle.{}.{}".format, name, sub), None, v
        elif name == "gears" and isinstance(value, list):
            for i, gear in enumerate(value, 1):
                for sub, v in gear.items():
                    yield "gears", sub, partial("vehicle.gears[{}].{}".format, i, sub), None, v
        else:
            yield "vehicle", name, partial("vehicle.{}".format, name), None, value
    for name, value in data.get("operation", {}).items():
        yield "operation", name, partial("operation.{}".format, name), None, value


#: The fewest fields that must look like the other unit system for one verdict on the
#: file's units (instead of a warning per field).
UNITS_VERDICT_FIELDS = 2


class _Finding(NamedTuple):
    """One number outside its plausible range in the file's system."""

    section: str
    name: str
    path: str
    segment: int | None
    value: float
    other_ok: bool  # plausible in the other unit system


def _findings(data: dict[str, Any], system: UnitSystem) -> tuple[list[_Finding], int]:
    """The numbers outside their plausible range, and how many numbers plausible only in
    ``system`` (fields whose ranges differ between the systems, where the two do not
    overlap at the value) the data holds."""
    other: UnitSystem = "us" if system == "si" else "si"
    limits: dict[tuple[str, str], tuple[float, float, float, float, bool] | None] = {}
    found: list[_Finding] = []
    own_only = 0
    for section, name, where, segment, value in _fields(data):
        key = (section, name)
        if key not in limits:  # once per field, not once per segment
            rng = PLAUSIBLE.get(key)
            limits[key] = (
                None if rng is None else (*rng.bounds(system), *rng.bounds(other), rng.same_in_both)
            )
        lim = limits[key]
        if lim is None or isinstance(value, bool) or not isinstance(value, int | float):
            continue
        if value == 0 and key in ZERO_IS_DEFAULT:
            continue
        low, high, o_low, o_high, same = lim
        if low <= value <= high:
            own_only += not same and not o_low <= value <= o_high
            continue
        other_ok = not same and o_low <= value <= o_high
        found.append(_Finding(section, name, where(), segment, float(value), other_ok))
    more, own = _segment_findings(data.get("segment", []), system, other)
    return found + more, own_only + own


_NUMBERS = (int, float)  # not bool, whose type is bool


def _segment_findings(
    segments: list[dict[str, Any]], system: UnitSystem, other: UnitSystem
) -> tuple[list[_Finding], int]:
    """:func:`_findings` of the segments, a field at a time (a trail of 10,000 segments
    has 70,000 numbers), the findings in the order of the segments and their fields."""
    names = list(dict.fromkeys(name for seg in segments[:1] for name in seg))
    names += sorted(set().union(*segments) - set(names))
    found: list[tuple[int, int, _Finding]] = []
    own_only = 0
    for name in names:
        rng = PLAUSIBLE.get(("segment", name))
        if rng is None:
            continue
        (low, high), (o_low, o_high) = rng.bounds(system), rng.bounds(other)
        zero_ok = ("segment", name) in ZERO_IS_DEFAULT
        column: list[Any] = [seg.get(name) for seg in segments]
        given, x = _numbers_column(column)
        inside = (low <= x) & (x <= high)
        outside = given & ~inside
        if zero_ok:
            outside &= x != 0
        if not rng.same_in_both:
            own_only += int(np.count_nonzero(given & inside & ~((o_low <= x) & (x <= o_high))))
        for i in (np.flatnonzero(outside) + 1).tolist():
            v = column[i - 1]
            other_ok = not rng.same_in_both and o_low <= v <= o_high
            finding = _Finding("segment", name, f"segment[{i}].{name}", i, float(v), other_ok)
            found.append((i, list(segments[i - 1]).index(name), finding))
    found.sort(key=lambda f: (f[0], f[1]))
    return [f for _, _, f in found], own_only


def _numbers_column(column: list[Any]) -> tuple[npt.NDArray[np.bool_], npt.NDArray[np.float64]]:
    """Where ``column``'s values are numbers (a bool's type is bool, not int), and the
    values as floats (NaN where the field is missing or not a number). A column of
    numbers only (every segment gives the field), or of None only (none gives it), is
    made at once, without a Python step a value."""
    types = set(map(type, column))
    if types <= _NUMBER_TYPES:
        return np.ones(len(column), dtype=bool), np.array(column, dtype=float)
    if types == _NONE_TYPE:  # a field no segment gives
        return np.zeros(len(column), dtype=bool), np.full(len(column), np.nan)
    given = np.fromiter((type(v) in _NUMBERS for v in column), bool, len(column))
    x = np.fromiter((v if type(v) in _NUMBERS else np.nan for v in column), float, len(column))
    return given, x


_NUMBER_TYPES = frozenset(_NUMBERS)
_NONE_TYPE = {type(None)}


def _paths(found: list[_Finding], segments: int) -> list[str]:
    """The fields' paths, a field of every segment as ``segment[*].name``."""
    per_name = Counter(f.name for f in found if f.section == "segment")
    out: list[str] = []
    for f in found:
        if f.section == "segment" and per_name[f.name] == segments and segments > 1:
            path = f"segment[*].{f.name}"
            if path not in out:
                out.append(path)
            continue
        out.append(f.path)
    return out


def units_look(
    data: dict[str, Any],
    system: UnitSystem,
    declared: bool = True,
    findings: tuple[list[_Finding], int] | None = None,
) -> tuple[str, str, set[str]] | None:
    """(message, suggestion, the paths it covers) when the file's numbers look like the
    other unit system: at least :data:`UNITS_VERDICT_FIELDS` fields plausible only there,
    more than the fields plausible only in the file's own; None otherwise. ``declared``:
    the file gives ``units`` (without it a file is in US units)."""
    found, own_only = _findings(data, system) if findings is None else findings
    other: UnitSystem = "us" if system == "si" else "si"
    deciding = [f for f in found if f.other_ok]
    if len(deciding) < UNITS_VERDICT_FIELDS or len(deciding) <= own_only:
        return None
    fields = ", ".join(_paths(deciding, len(data.get("segment", []))))
    said = f'although units = "{system}"' if declared else "although the file gives no units"
    if not declared:
        said += " (so US units)"
    message = (
        f"this file's numbers look like {other.upper()} units {said}: {fields} are "
        f"plausible in {other.upper()} units, not in {system.upper()} units"
    )
    suggestion = (
        f'if the numbers are in {other.upper()} units, set units = "{other}"; '
        "else check these fields"
    )
    return message, suggestion, {f.path for f in deciding}


def _number(value: Any) -> bool:
    """A finite number a float holds (not a bool, not an integer past the largest float)."""
    if type(value) is float:
        return abs(value) < float("inf")
    return type(value) is int and abs(value) < 1e300


def _numbers_of(table: Any) -> dict[str, Any]:
    """The plain numbers of a table (``{}`` for what is not a table), sub-tables and the
    gears' list one level down kept as the scenario's data has them."""
    if not isinstance(table, dict):
        return {}
    out: dict[str, Any] = {}
    for key, value in table.items():
        if _number(value):
            out[key] = value
        elif isinstance(value, dict):
            out[key] = {k: v for k, v in value.items() if _number(v)}
        elif key == "gears" and isinstance(value, list):
            out[key] = [_numbers_of(gear) for gear in value]
    return out


def refusal_note(raw: Any) -> str | None:
    """The verdict of :func:`units_look` on a refused scenario's data, as a line of its
    refusal ("note: ..."), or None: a rule that refuses a file (a log shorter than the
    hitch is high) is often tripped by numbers in the other unit system. Only the data's
    plain numbers are looked at, whatever else the file holds."""
    if not isinstance(raw, dict):
        return None
    units = raw.get("units", "us")
    if units not in ("us", "si"):
        return None
    segments = raw.get("segment")
    data = {
        "vehicle": _numbers_of(raw.get("vehicle")),
        "operation": _numbers_of(raw.get("operation")),
        "segment": [_numbers_of(s) for s in segments] if isinstance(segments, list) else [],
    }
    look = units_look(data, units, "units" in raw)
    if look is None:
        return None
    message, suggestion, _ = look
    return f"note: {message} ({suggestion})"
