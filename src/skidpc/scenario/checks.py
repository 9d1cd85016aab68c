"""The cross-field checks of a whole scenario, each worded as a line for the user.

:meth:`Scenario._cross_checks <skidpc.scenario.schema.Scenario>` calls
:func:`first_problem`; the rules themselves are the array functions of :mod:`.rules`,
which :func:`skidpc.scenario.variants.invalid_variants` calls too. Lines read
``path = value: what is allowed``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

import numpy as np

from ..units import input_from_us, input_to_us
from . import rules
from .extensions import WHEELED_MAX_LOAD_FIELDS, WHEELED_OPERATION_FIELDS

if TYPE_CHECKING:
    from .schema import Scenario


def first_problem(sc: Scenario) -> str | None:
    """The first cross-field rule ``sc`` breaks, as lines for the user (one at each field
    the rule ties that a user would change, separated by newlines); None if none."""
    checks = (_speeds, _log_length, _arch, _rigid_log, _tracked_rut, _family, _max_load)
    extras = (_surfaces, _tire_table, _rut_model)
    for check in (*checks, _volume_units, _required_trips, *extras):
        problem = check(sc)
        if problem is not None:
            return problem
    return None


def _speeds(sc: Scenario) -> str | None:
    v = sc.vehicle
    if rules.speeds_ordered(v.min_speed or 0.0, v.max_speed or 0.0, sc.units):
        return None
    low, high = rules.speed_limits(v.min_speed or 0.0, v.max_speed or 0.0, sc.units)
    defaults = "after the defaults (absent or 0 means the default)"
    return (
        f"vehicle.min_speed: min_speed ({float(low):g}) must be below vehicle.max_speed "
        f"({float(high):g}) {defaults}\n"
        f"vehicle.max_speed: max_speed ({float(high):g}) must be above vehicle.min_speed "
        f"({float(low):g}) {defaults}"
    )


def _surfaces(sc: Scenario) -> str | None:
    """A surface class needs published ceilings for the machine's family, unless the
    segment (or the operation) gives both ceilings itself."""
    op = sc.operation
    tables: list[tuple[str, Any, Any]] = [("operation", op, None)] if op.surface is not None else []
    tables += [  # the path is made only for a segment with a surface (10,000 on a trail)
        (f"segment[{i}]", s, op) for i, s in enumerate(sc.segment, start=1) if s.surface is not None
    ]
    if not tables:
        return None
    from ..surfaces import FAMILIES, ceilings

    for path, table, fallback in tables:
        both = all(
            getattr(table, name) is not None
            or (fallback is not None and getattr(fallback, name) is not None)
            for name in ("speed_limit_loaded", "speed_limit_unloaded")
        )
        if both or ceilings(table.surface, sc.kind) is not None:
            continue
        return (
            f"{path}.surface = {table.surface!r}: the surface table has no published speeds "
            f"for a {sc.kind.replace('_', ' ')} (families {', '.join(FAMILIES[sc.kind])}); "
            "give speed_limit_loaded and speed_limit_unloaded"
        )
    return None


def _rut_model(sc: Scenario) -> str | None:
    """Maclaurin's rut model is for tires: not for a crawler or bogie tracks."""
    if sc.rut_model != "maclaurin":
        return None
    if sc.is_tracked:
        return 'model.rut = "maclaurin": a tire model; a tracked machine takes the default'
    if sc.bogie_tracks is not None:
        return (
            'model.rut = "maclaurin": not published for bogie tracks; remove '
            "[vehicle.bogie_tracks] or the rut model"
        )
    return None


def _tire_table(sc: Scenario) -> str | None:
    """A tire size is looked up in a tire table that can be read."""
    tires = getattr(sc.vehicle, "tires", None)
    if tires is None or tires.size is None:
        return None
    from ..tire_table import TireTableError, tire_table

    try:
        tire_table()
    except TireTableError as exc:
        return f"vehicle.tires.size = {tires.size!r}: {exc}"
    return None


def _log_length(sc: Scenario) -> str | None:
    if sc.suspension == "dragged" and sc.operation.log_length is None:
        line = "operation.log_length: required when the logs are dragged"
        if sc.operation.suspension is not None:  # given, not the machine kind's default
            line += "\noperation.suspension = 'dragged': needs operation.log_length"
        return line
    return None


def _arch(sc: Scenario) -> str | None:
    op, v = sc.operation, sc.vehicle
    if not sc.uses_arch_model or op.log_length is None:
        return None
    if rules.arch_fits(v.hitch_height, op.log_length, sc.units, tracked=sc.is_tracked):
        return None
    offset, H, x = rules.arch_terms(v.hitch_height, op.log_length, sc.units, tracked=sc.is_tracked)
    if not math.isfinite(x):
        return (
            f"operation.log_length = {op.log_length:g}: too large, it overflows "
            "once converted to feet"
        )
    needs = (
        f"the arch log model needs |H| < x with H = hitch height - {offset} ft = {H:.3f} ft "
        f"and x = 0.8·log length - 1 ft = {x:.3f} ft"
    )
    return (
        f"operation.log_length ({op.log_length:g}) is too short for the hitch height "
        f"(vehicle.hitch_height = {v.hitch_height:g}): {needs}\n"
        f"vehicle.hitch_height ({v.hitch_height:g}) is too {'high' if H > 0 else 'low'} for "
        f"the log length (operation.log_length = {op.log_length:g}): {needs}"
    )


def _rigid_log(sc: Scenario) -> str | None:
    """C-4: the rigid log rests on the ground beyond its hold point and its CG."""
    op, v = sc.operation, sc.vehicle
    if not sc.uses_rigid_log_model or op.log_length is None:
        return None
    terms = rigid_terms(sc)
    H, l3, g, c = (float(t) for t in terms)
    for name, term in (("hold_distance", g), ("log_cg_distance", c), ("log_length", l3)):
        if not math.isfinite(term) and (name != "log_cg_distance" or op.log_cg_distance):
            return (
                f"operation.{name} = {getattr(op, name)!r}: too large, it overflows once "
                "converted to feet"
            )
    if not all(math.isfinite(t) for t in (H, l3, g, c)):  # the default c of a huge log
        return (
            f"operation.log_length = {op.log_length!r}: too large, it overflows once "
            "converted to feet"
        )
    with np.errstate(all="ignore"):
        if rules.rigid_log_valid(*terms):  # the analysis's rule decides; below, the words
            return None
    unit = "ft" if sc.units == "us" else "m"

    def shown(feet: float) -> str:
        return f"{float(input_from_us(feet, 'trail_length', sc.units)):.3f} {unit}"

    given_c = "log_cg_distance" if op.log_cg_distance is not None else "the default 0.4·l3·T8"
    if not rules.rigid_log_rests(H, l3, g):
        rest = (
            f"with the rigid log model, log_length - operation.hold_distance ({shown(l3 - g)}) "
            f"must exceed the hold point's height H (vehicle.hitch_height = "
            f"{v.hitch_height!r}, {shown(H)}); the log would hang free: use suspension = "
            '"full"'
        )
        lines = [f"operation.log_length = {op.log_length!r}: {rest}"]
        if op.hold_distance is not None:
            lines.append(f"operation.hold_distance = {op.hold_distance!r}: {rest}")
        return "\n".join([*lines, f"vehicle.hitch_height = {v.hitch_height!r}: {rest}"])
    if not rules.rigid_log_cg_beyond_hold(c, g):
        tip = (
            f"with the rigid log model the hold distance (operation.hold_distance = "
            f"{op.effective_hold_distance!r}) must be less than the log's centre of gravity "
            f"({given_c}, {shown(c)}); the log would tip about the hold point"
        )
        other = "log_cg_distance" if op.log_cg_distance is not None else "log_length"
        return (
            f"operation.hold_distance = {op.effective_hold_distance!r}: with the rigid log "
            f"model it must be less than the log's centre of gravity ({given_c}, "
            f"{shown(c)}); the log would tip about the hold point\n"
            f"operation.{other} = {getattr(op, other)!r}: {tip}"
        )
    if not rules.rigid_log_cg_on_log(c, l3):
        return (
            f"operation.log_cg_distance = {op.log_cg_distance!r}: must be less than "
            f"log_length ({op.log_length!r}) with the rigid log model\n"
            f"operation.log_length = {op.log_length!r}: must be more than log_cg_distance "
            f"({op.log_cg_distance!r}) with the rigid log model"
        )
    return f"operation.log_length = {op.log_length!r}: the rigid log model is not defined"


def rigid_terms(sc: Scenario) -> tuple[float, float, float, float]:
    """(H, l3, g, c) of ``sc``'s rigid log in ft (C-4); needs a log_length."""
    op = sc.operation
    assert op.log_length is not None
    return rules.rigid_log_terms(
        sc.vehicle.hitch_height,
        op.log_length,
        op.hold_distance,
        op.log_cg_distance,
        op.butt_first,
        sc.units,
    )


def _tracked_rut(sc: Scenario) -> str | None:
    v = sc.vehicle
    if sc.is_tracked and sc.wants_rut and getattr(v, "road_wheel_diameter", 0) is None:
        return "vehicle.road_wheel_diameter: required for the tracked rut depth"
    return None


def _family(sc: Scenario) -> str | None:
    """Part C fields a tracked machine does not take (C-1, C-2)."""
    if not sc.is_tracked:
        return None
    if sc.model is not None and sc.model.traction is not None:
        return (
            f"model.traction = {sc.model.traction!r}: the traction models are for wheeled "
            "machines; a tracked_skidder takes its traction from the crawler model "
            "(remove model.traction)"
        )
    return _not_tracked(
        sc.operation, "operation", WHEELED_OPERATION_FIELDS, "the braking analysis is"
    )


def _not_tracked(table: object, section: str, names: Iterable[str], what: str) -> str | None:
    """The first of the wheeled-only fields ``names`` given in ``table`` of a tracked
    machine, refused: "``what`` for wheeled machines"."""
    for name in names:
        value = getattr(table, name)
        if value is not None:
            return (
                f"{section}.{name} = {value!r}: {what} for wheeled machines; a "
                "tracked_skidder does not take it"
            )
    return None


def _max_load(sc: Scenario) -> str | None:
    """C-3: max_slip within the model's range, required_trips with rut limits."""
    ml = sc.max_load
    if ml is None:
        return None
    weight_lb = float(input_to_us(sc.vehicle.weight, "weight", sc.units))
    if not weight_lb <= rules.MAX_LOAD_SEARCH_WEIGHT:
        cap = float(input_from_us(rules.MAX_LOAD_SEARCH_WEIGHT, "weight", sc.units))
        unit = "lb" if sc.units == "us" else "kg"
        return (
            f"vehicle.weight = {sc.vehicle.weight!r}: too heavy for the maximum-load search "
            f"([max_load] scans turn weights up to 3 x the machine's weight every 100 lb); "
            f"at most {cap:g} {unit} with a [max_load] table"
        )
    if not rules.max_slip_ok(ml.max_slip, sc.traction_model, tracked=sc.is_tracked):
        low = float(rules.lowest_max_slip(sc.traction_model, tracked=sc.is_tracked))
        model = "a tracked machine" if sc.is_tracked else f"the {sc.traction_model} traction model"
        line = (
            f"max_load.max_slip = {ml.max_slip!r}: with {model} it must be in "
            f"[{low:g}, {rules.HIGHEST_MAX_SLIP:g}] (the lowest slip the model reports)"
        )
        traction = None if sc.model is None else sc.model.traction
        if traction is not None and not sc.is_tracked and ml.max_slip < low:
            line += (
                f"\nmodel.traction = {traction!r}: its lowest reported slip is {low:g}, "
                f"above max_load.max_slip ({ml.max_slip!r})"
            )
        return line
    if ml.required_trips is not None and not sc.wants_rut:
        return (
            f"max_load.required_trips = {ml.required_trips!r}: needs max_rut_depth on "
            "every segment (the rut analysis)"
        )
    if sc.is_tracked:
        return _not_tracked(ml, "max_load", WHEELED_MAX_LOAD_FIELDS, "axle loads are")
    return None


def _volume_units(sc: Scenario) -> str | None:
    """At least one of the log weights per volume unit (scenario-format, additions)."""
    op = sc.operation
    if op.weight_per_mbf is None and op.weight_per_ccf is None and op.weight_per_m3 is None:
        return (
            "operation: give at least one of weight_per_mbf, weight_per_ccf, weight_per_m3 "
            "(the log weight of a volume unit; production and cost are per that unit)"
        )
    return None


def _required_trips(sc: Scenario) -> str | None:
    trips = sc.operation.required_trips
    if trips is not None and not sc.wants_rut:
        return (
            f"operation.required_trips = {trips!r}: needs max_rut_depth on every segment "
            "(the rut limit the trips are counted against)"
        )
    return None
