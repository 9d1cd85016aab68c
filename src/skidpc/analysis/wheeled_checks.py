"""The wheeled machines' checks as records (model-notes Part A §3.2–§3.5; extensions.md
C-1, C-2, C-4): code, message template, the original's suggestion, the direction, and the
values each message quotes (US units, worded at the output)."""

from __future__ import annotations

from typing import Any

from ..results import Measure
from .diagnostics import Check

_INSTABLE = "try to reduce load or reduce slope"
_CAPACITY = "try reducing the load or the slope or else try upgrading skidder"


def _capacity_excess(r: Any, v: int, j: int) -> dict[str, Measure | str | int]:
    return {"c4": Measure(float(r.capacity_excess[v, j]), None, ".2f", ".2f")}


#: The checks in the order they run within a segment (model-notes §3.2–§3.5);
#: ``WheeledSegments.failure`` is 1 + the index of the first failing one.
CHECKS: tuple[Check, ...] = (
    Check(
        "instability_front_tires",
        "Instability - front tires on segment {j} ({direction})",
        _INSTABLE,
        "loaded",
    ),  # loaded N1 < 100
    Check(
        "instability_rear_tires",
        "Instability - rear tires on segment {j} ({direction}): the rear axle carries no load",
        _INSTABLE,
        "loaded",
    ),  # loaded N2 <= 0
    Check(
        "tire_load_exceeded",
        "Rated tire load exceeded on segment {j}: traction equations are not valid",
        "use larger tires or a higher inflation pressure, or reduce the load",
        "loaded",
    ),
    Check(
        "load_exceeds_capacity",
        "Load exceeds machine capacity by {c4} % on segment {j} (slip would exceed 55 %; "
        "try reducing the load or the slope or else a larger machine)",
        _CAPACITY,
        "loaded",
        _capacity_excess,
    ),
    Check(
        "instability_front_tires",
        "Instability - front tires on segment {j} ({direction})",
        _INSTABLE,
        "unloaded",
    ),  # unloaded N5 < 100
    Check(
        "instability_rear_tires",
        "Instability - rear tires on segment {j} ({direction}): the rear axle carries no load",
        _INSTABLE,
        "unloaded",
    ),  # unloaded N6 <= 0
    Check(
        "adverse_slope_too_steep",
        "Adverse slope too steep to climb (unloaded) on segment {j}",
        "try to reduce slope angle",
        "unloaded",
    ),
    Check(
        "insufficient_power_lowest_gear",
        "Lowest gear has insufficient power on segment {j}: the speed falls below min_speed",
        "reduce the load or the slope, or choose a more powerful machine",
    ),  # either direction
    Check(
        "excessive_sinkage",
        "Excessive sinkage on segment {j}",
        "try using wider tires, lighten the load, or wait for the soil conditions to change "
        "(frozen soils)",
        "loaded",
    ),
)
