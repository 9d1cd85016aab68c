"""The tracked skidder's checks as records (model-notes Part B §4, §5, §7): code, message
template, the original's suggestion, and the values each message quotes (US units; worded
in the user's units only at the output, :meth:`skidpc.results.Diagnostic.in_units`)."""

from __future__ import annotations

from typing import Any

from ..results import Measure
from .diagnostics import Check

_MODIFY = "try modifying machine specs or conditions"
_Quoted = dict[str, Measure | str | int]


def _length(value: Any) -> Measure:
    return Measure(float(value), "machine_length", ".2f", ".2f")


def _force(value: Any) -> Measure:
    return Measure(float(value), "force", ".0f", ".2f")


def _immobilized(d: Any, r: Any, v: int, j: int, track_length: float) -> _Quoted:
    return {
        "contact_length": _length(d.contact_length[v, j]),
        "resultant": _length(d.resultant_location[v, j]),
        "track_length": Measure(track_length, "machine_length"),
    }


def _residuals(d: Any, r: Any, v: int, j: int, track_length: float) -> _Quoted:
    return {
        "forces": Measure(float(d.force_residual[v, j]), None, ".3g", ".3g"),
        "moments": Measure(float(d.moment_residual[v, j]), None, ".3g", ".3g"),
    }


def _power(first_pass: bool) -> Any:
    def quote(d: Any, r: Any, v: int, j: int, track_length: float) -> _Quoted:
        resist = d.first_resistance if first_pass else d.resistance
        return {"resistance": _force(resist[v, j]), "pull": _force(d.lowest_gear_pull[v, j])}

    return quote


def _power_breakout(first_pass: bool) -> Any:
    def quote(d: Any, r: Any, v: int, j: int, track_length: float) -> _Quoted:
        cr = d.first_compaction_resistance if first_pass else d.compaction_resistance
        left = d.lowest_gear_pull[v, j] - cr[v, j] - d.grade_resistance[v, j]
        return {"left": _force(left), "breakout": _force(d.breakout[v, j])}

    return quote


def _traction(d: Any, r: Any, v: int, j: int, track_length: float) -> _Quoted:
    total = d.compaction_resistance[v, j] + d.grade_resistance[v, j] + d.internal_resistance[v, j]
    if d is r.loaded:
        total = total + r.log_tangential_force[v, j]
    return {"total": _force(total), "effort": _force(d.tractive_effort[v, j])}


def _breakout_traction(d: Any, r: Any, v: int, j: int, track_length: float) -> _Quoted:
    left = d.tractive_effort[v, j] - d.compaction_resistance[v, j] - d.grade_resistance[v, j]
    left = left - d.internal_resistance[v, j]
    return {"left": _force(left), "breakout": _force(d.breakout[v, j])}


def _spin(d: Any, r: Any, v: int, j: int, track_length: float) -> _Quoted:
    return {
        "yx": Measure(float(d.corrected_pull[v, j]), None, ".4f", ".4f"),
        "threshold": Measure(float(d.spin_out_threshold[v, j])),
    }


def _slip(d: Any, r: Any, v: int, j: int, track_length: float) -> _Quoted:
    return {"slip": Measure(float(d.raw_slip[v, j]), None, ".4f", ".4f")}


_AT = "Segment {j} ({direction} direction): "
_POWER = (
    _AT + "the vehicle does not have enough power to overcome the resisting forces "
    "(resistance {resistance} above the lowest gear's drawbar pull {pull})"
)
_POWER_BREAKOUT = (
    _AT + "not enough vehicle power available to overcome the breakout force "
    "(lowest-gear pull left {left}, breakout force {breakout})"
)

#: The checks in the order they run within one direction (model-notes §4, §5);
#: TheoreticalVelocity runs twice (B-12), each call with its two checks. The direction of
#: a failure is the model's (``TrackedSegments.failure_direction``), not the record's.
CHECKS: tuple[Check, ...] = (
    Check(
        "immobilized_contact_length",
        _AT + "contact length {contact_length} (resultant at {resultant} from the front of "
        "the {track_length} track)",
        _MODIFY,
        quote=_immobilized,
    ),  # §4 LCL <= 0
    Check(
        "reaction_search_failed",
        _AT + "the search for the track reaction points did not reach equilibrium "
        "(force residual {forces} lb, moment residual {moments} lb·in)",
        "check the track layout and the machine geometry; please report this scenario",
        quote=_residuals,
    ),  # §4.2 equilibrium not reached (skidpc guard, B-9)
    Check("insufficient_power", _POWER, _MODIFY, quote=_power(True)),  # first call
    Check("insufficient_power_breakout", _POWER_BREAKOUT, _MODIFY, quote=_power_breakout(True)),
    Check("insufficient_power", _POWER, _MODIFY, quote=_power(False)),  # second call
    Check("insufficient_power_breakout", _POWER_BREAKOUT, _MODIFY, quote=_power_breakout(False)),
    Check(
        "tractive_effort_exceeded",
        _AT + "the resistances exceed the maximum tractive effort that the tracks can "
        "develop (resistances {total}, tractive effort {effort})",
        "try changing soil conditions",
        quote=_traction,
    ),
    Check(
        "breakout_exceeds_traction",
        _AT + "the breakout resistances exceed the maximum tractive effort that the tracks "
        "can develop (tractive effort left {left}, breakout force {breakout})",
        _MODIFY,
        quote=_breakout_traction,
    ),
    Check(
        "tracks_spin_out",
        _AT + "tracks spin out at 100 % slip (corrected drawbar pull coefficient {yx} at or "
        "above {threshold})",
        _MODIFY,
        quote=_spin,
    ),
    Check(
        "slip_out_of_range",
        _AT + "slip is negative or 100 % or more (slip {slip}, allowed from -0.01 to below 1)",
        _MODIFY,
        quote=_slip,
    ),
)

#: ``failure`` of a segment whose rigid log lifts off the ground (C-4), loaded direction.
LIFTS_OFF = len(CHECKS) + 1
CHECKS += (
    Check(
        "log_lifts_off",
        "The log's far end lifts off the ground on segment {j}: lower the hold point or use "
        "a longer log model",
        "lower the hold point (hitch_height) or model the load as whole trees",
    ),
)

#: The original's suggestion for each code (SkidPC 2000 message boxes).
SUGGESTIONS = {c.code: c.suggestion for c in CHECKS}
