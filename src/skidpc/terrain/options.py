"""The numeric options of ``skidpc profile`` (and of the page's upload) and their ranges.

Every number is refused before any work when it is not finite or lies outside the range
its ``[[segment]]`` field has in the scenario (:class:`skidpc.scenario.schema.Segment`:
the bound as written and, in SI units, once more after conversion to US units, as the
scenario's validation applies it), so that a table is never written that the scenario
would refuse, nor a number that is not finite:

- ``segment_length``: at least :data:`MIN_SEGMENT_LENGTH` (1 ft, or 0.3 m), at most a
  segment's ``distance`` (100,000 ft; 30,480 m);
- ``min_length``: 0 (cut by length) or :data:`MIN_SEGMENT_LENGTH` (cut by slope breaks,
  where it is the shortest segment) up to a segment's ``distance``;
- ``slope_break``: more than 0 and at most :data:`MAX_SLOPE_BREAK` percentage points (two
  slopes in [−100, 100] differ by at most 200);
- ``cone_index``, ``slash``, ``max_rut_depth``: the ranges of the segment's fields.

A refusal names the option (``--slash inf``, or the form's field ``slash = 'inf'``), the
value given (clipped) and what is allowed.
"""

from __future__ import annotations

import math
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cache
from typing import Any

from .errors import TerrainError, shown

#: The shortest segment length (and, cut by slope breaks, ``min_length``) by unit system:
#: 1 ft, or 0.3 m. Shorter pieces describe no trail (a segment's numbers are written to
#: two decimals) and only multiply the segments.
MIN_SEGMENT_LENGTH = {"us": 1.0, "si": 0.3}
#: The largest ``slope_break`` (percentage points).
MAX_SLOPE_BREAK = 200.0
#: Each numeric option and the ``[[segment]]`` field whose range and unit it takes.
FIELDS = {
    "segment_length": "distance",
    "min_length": "distance",
    "cone_index": "cone_index",
    "slash": "slash",
    "max_rut_depth": "max_rut_depth",
}


@dataclass(frozen=True)
class Range:
    """``low`` (excluded when ``open_low``) to ``high`` (included), in ``unit``."""

    low: float
    open_low: bool
    high: float
    unit: str

    def __contains__(self, value: float) -> bool:
        if not math.isfinite(value) or value > self.high:
            return False
        return value > self.low if self.open_low else value >= self.low

    def allowed(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        low = f"{self.low:,.6g}"
        if self.open_low:
            return f"must be > {low} and at most {self.high:,.6g}{unit}"
        return f"must be from {low} to {self.high:,.6g}{unit}"


def _bounds(metadata: list[Any]) -> tuple[float | None, bool, float | None]:
    """The (lower bound, whether it is excluded, upper bound) of a pydantic field's
    constraints (``Gt``, ``Ge``, ``Le``)."""
    low: float | None = None
    open_low, high = False, None
    for meta in metadata:
        if getattr(meta, "gt", None) is not None:
            low, open_low = float(meta.gt), True
        if getattr(meta, "ge", None) is not None:
            low, open_low = float(meta.ge), False
        if getattr(meta, "le", None) is not None:
            high = float(meta.le)
    return low, open_low, high


def _metadata(annotation: Any) -> list[Any]:
    """The constraints in a type (``Annotated[float, Field(gt=0, le=...)]``, optional or
    not)."""
    found = list(getattr(annotation, "__metadata__", ()))
    for meta in list(found):
        found.extend(getattr(meta, "metadata", ()))
    for arg in typing.get_args(annotation):
        if arg is not type(None) and not isinstance(arg, str | int | float):
            found.extend(_metadata(arg))
    return found


@cache
def field_range(field: str, units: str) -> Range:
    """The range of a ``[[segment]]`` field in ``units`` (``us`` or ``si``): the
    schema's, its upper bound also applied after conversion to US units."""
    from ..scenario.schema import Segment
    from ..units import input_to_us, label

    info = Segment.model_fields[field]
    low, open_low, high = _bounds([*_metadata(info.annotation), *info.metadata])
    extra = info.json_schema_extra
    kind = str(extra.get("x-unit", "")) if isinstance(extra, Mapping) else ""
    assert low is not None and high is not None, field
    if units == "si" and kind:
        high = min(high, high / input_to_us(1.0, kind, "si"))
    return Range(low, open_low, high, label(kind, "si" if units == "si" else "us") if kind else "")


def option_range(name: str, units: str, by_slope: bool = False) -> Range:
    """The range of the numeric option ``name`` (underscored) in ``units``; ``by_slope``:
    the trail is cut by slope breaks (``min_length`` is then the shortest segment)."""
    if name == "slope_break":
        return Range(0.0, True, MAX_SLOPE_BREAK, "percentage points")
    base = field_range(FIELDS[name], units)
    if name == "segment_length" or (name == "min_length" and by_slope):
        return Range(MIN_SEGMENT_LENGTH[units], False, base.high, base.unit)
    if name == "min_length":  # cut by length: 0 never joins the last piece to the one before
        return Range(0.0, False, base.high, base.unit)
    return base


def cli_name(name: str, value: Any) -> str:
    """``--segment-length 5e-324``: the command's option and the value given."""
    return f"--{name.replace('_', '-')} {shown(value) if isinstance(value, str) else value}"


def check_numbers(
    values: Mapping[str, float | None],
    units: str,
    named: Callable[[str, Any], str] = cli_name,
    given: Mapping[str, Any] | None = None,
) -> None:
    """Refuse (:class:`TerrainError`) the first of ``values`` (option → number, None when
    not given) that is not finite or out of its range, as ``named(option, value given)``
    (``given``: the values as the user wrote them, e.g. a form's text) and what is
    allowed."""
    units = "si" if units == "si" else "us"
    by_slope = values.get("slope_break") is not None
    for name, value in values.items():
        if value is None:
            continue
        allowed = option_range(name, units, by_slope)
        echo = (given or {}).get(name, value)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise TerrainError(f"{named(name, echo)}: not a number; {allowed.allowed()}")
        try:
            value = float(value)
        except OverflowError:  # an int of more digits than a float holds
            value = math.inf
        if value not in allowed:
            finite = "" if math.isfinite(value) else "not a finite number; "
            raise TerrainError(f"{named(name, echo)}: {finite}{allowed.allowed()}")
