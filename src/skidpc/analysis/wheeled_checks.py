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


_INSTABILITY_FRONT = "Instability - front tires on segment {j} ({direction})"
_INSTABILITY_REAR = (
    "Instability - rear tires on segment {j} ({direction}): the rear axle carries no load"
)
_WEAK = (
    "The tires cannot develop net traction on segment {j} ({direction}): the soil is too "
    "weak for this machine"
)
_WEAK_ADVICE = "wait for drier soil, or use wider tires or bogie tracks, or a lighter machine"
_HOLD = (
    "Brakes cannot hold the machine ({direction}) on segment {j}: the grade's pull exceeds "
    "what the braked wheels can hold (reduce the load or the slope, or brake all axles)"
)
_HOLD_ADVICE = "reduce the load or the slope, or brake all axles"
_LIFT = (
    "Braking on segment {j} ({direction}) would lift the rear axle: brake all axles or "
    "reduce the speed"
)
_LIFT_ADVICE = "brake all axles or reduce the speed"


def _record(code: str, template: str, advice: str, direction: Any = None) -> Check:
    return Check(code, template, advice, direction)


def _instability(direction: str) -> tuple[Check, Check]:
    """The front and the rear axle's instability checks of one direction."""
    return (
        _record("instability_front_tires", _INSTABILITY_FRONT, _INSTABLE, direction),
        _record("instability_rear_tires", _INSTABILITY_REAR, _INSTABLE, direction),
    )


#: The checks in the order they run within a segment (model-notes §3.2–§3.5, with the
#: extensions' checks where C-1, C-2 and C-4 place them); ``WheeledSegments.failure`` is
#: 1 + the index of the first failing one.
CHECKS: tuple[Check, ...] = (
    _record(
        "log_lifts_off",
        "The log's far end lifts off the ground on segment {j}: lower the hold point or use "
        "a longer log model",
        "lower the hold point (hitch_height) or model the load as whole trees",
        "loaded",
    ),  # C-4 q <= 0
    *_instability("loaded"),  # N1 < 100, N2 <= 0
    _record(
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
    _record("insufficient_traction", _WEAK, _WEAK_ADVICE, "loaded"),  # C-1
    *_instability("unloaded"),  # N5 < 100, N6 <= 0
    _record(
        "adverse_slope_too_steep",
        "Adverse slope too steep to climb (unloaded) on segment {j}",
        "try to reduce slope angle",
        "unloaded",
    ),
    _record("insufficient_traction", _WEAK, _WEAK_ADVICE, "unloaded"),  # C-1
    _record(
        "insufficient_power_lowest_gear",
        "Lowest gear has insufficient power on segment {j}: the speed falls below min_speed",
        "reduce the load or the slope, or choose a more powerful machine",
    ),  # either direction
    _record(
        "excessive_sinkage",
        "Excessive sinkage on segment {j}",
        "try using wider tires, lighten the load, or wait for the soil conditions to change "
        "(frozen soils)",
        "loaded",
    ),
    _record("cannot_hold_on_grade", _HOLD, _HOLD_ADVICE, "loaded"),  # C-2 rule 1
    _record("cannot_hold_on_grade", _LIFT, _LIFT_ADVICE, "loaded"),  # C-2 rear axle lifts
    _record("cannot_hold_on_grade", _HOLD, _HOLD_ADVICE, "unloaded"),
    _record("cannot_hold_on_grade", _LIFT, _LIFT_ADVICE, "unloaded"),
)
