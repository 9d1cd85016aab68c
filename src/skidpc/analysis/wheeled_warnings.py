"""Warnings of the wheeled extensions (extensions.md C-1, C-2, C-5): the traction model's
range, the stopping speed below MinSpeed, logs overrunning the machine, and the rut model
applied to bogie tracks. Built from the array core's results in US units; worded in the
user's units at the output."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..models import traction_models
from ..models.logforces import LOG_MODELS
from ..models.traction_models import DEFAULT_DEFLECTION_RATIO, TRACTION_RANGES
from ..results import Diagnostic, Measure
from .values import ScenarioValues

_QUANTITIES = {
    "width_diameter_ratio": "tire b/d (width/diameter)",
    "deflection_ratio": "deflection_ratio (tire deflection / section height)",
}


def tire_row(sc: Any) -> Any:
    """The tire table's row of ``vehicle.tires.size`` at its ply rating for the machine's
    kind (:func:`skidpc.tire_table.find`), None without a size or when the table has no
    such row."""
    tires = getattr(sc.vehicle, "tires", None)
    if tires is None or tires.size is None:
        return None
    from ..tire_table import find

    return find(tires.size, tires.ply_rating, getattr(sc.vehicle, "kind", None))


def tire_table(values: ScenarioValues, v: int) -> list[Diagnostic]:
    """``tire_size_not_in_table`` when ``tires.size`` (or its ply) is not in the tire
    table, ``tire_inflation_outside_table`` when an axle's inflation is outside the
    book's pressures; once per run, only where a rating comes from the table."""
    tires = values.scenario.vehicle.tires  # type: ignore[union-attr]
    if tires.size is None or (
        tires.front_rated_load is not None and tires.rear_rated_load is not None
    ):
        return []
    from ..tire_table import PRESSURE_EXPONENT, rows_of_size

    row = tire_row(values.scenario)
    if row is None:
        plies = sorted({r.ply_rating for r in rows_of_size(tires.size) if r.ply_rating})
        listed = f" (the table has it at ply {', '.join(f'{p:g}' for p in plies)})" if plies else ""
        return [
            Diagnostic.worded(
                "warning",
                "tire_size_not_in_table",
                None,
                "Tire size {size} at ply rating {ply} is not in the tire table{listed}: the "
                "rated load comes from SkidPC 2000's formula, which is below makers' ratings",
                "give front_rated_load and rear_rated_load from the maker's book, or a size "
                "and ply of `skidpc tires`",
                size=tires.size,
                ply=f"{tires.ply_rating:g}",
                listed=listed,
            )
        ]
    out = []
    for axle in ("front", "rear"):
        if getattr(tires, f"{axle}_rated_load") is not None:
            continue
        inflation = values.at("tires", f"{axle}_inflation", v)
        outside = row.outside(inflation)
        if outside is None:
            continue
        side, bound = outside
        what = (
            "its load there is used"
            if side == "above"
            else f"its load there is scaled by (p / p_min)^{PRESSURE_EXPONENT}"
        )
        out.append(
            Diagnostic.worded(
                "warning",
                "tire_inflation_outside_table",
                None,
                "The {axle} tires' inflation, {p}, is {side} the {extreme} pressure of the "
                "tire table's {size} ply {ply} ({bound}): {what}",
                "set the inflation within the maker's table",
                axle=axle,
                p=Measure(inflation, "pressure", ".3g", ".3g"),
                side=side,
                extreme="highest" if side == "above" else "lowest",
                size=row.size,
                ply=f"{tires.ply_rating:g}",
                bound=Measure(bound, "pressure", ".3g", ".3g"),
                what=what,
            )
        )
    return out


def traction_range(values: ScenarioValues, v: int) -> list[Diagnostic]:
    """``traction_model_out_of_range`` once per run (segment null): the machine's tire is
    outside skidpc's range for the chosen model (C-1; an assumption, the guide says so)."""
    method = values.scenario.traction_model
    if method not in TRACTION_RANGES:
        return []
    width, diameter = values.at("tires", "width", v), values.at("tires", "diameter", v)
    ratio = values.optional("tires", "deflection_ratio", DEFAULT_DEFLECTION_RATIO)
    ratio = float(np.ravel(ratio)[v] if np.ndim(ratio) else ratio)
    outside = traction_models.traction_range_violations(method, width, diameter, ratio)
    shown = {"width_diameter_ratio": width / diameter, "deflection_ratio": ratio}
    parts = [
        f"{_QUANTITIES[name]} = {shown[name]:.3g} (range {lo:g} to {hi:g})"
        for name, (lo, hi) in TRACTION_RANGES[method].items()
        if bool(outside[name])
    ]
    if not parts:
        return []
    return [
        Diagnostic.worded(
            "warning",
            "traction_model_out_of_range",
            None,
            "Traction model {method} is used outside its range on this machine: {parts} "
            "(skidpc's range around the tires the equations were fitted on); its traction "
            "and motion resistance are extrapolated",
            "check the results against another traction model",
            method=method,
            parts="; ".join(parts),
        )
    ]


def braking(values: ScenarioValues, r: Any, v: int) -> list[Diagnostic]:
    """``stopping_speed_below_min`` per segment and direction and ``logs_overrun`` (C-2)."""
    if r.loaded_braking is None or not values.scenario.braking_enabled:
        return []
    distance = values.at("operation", "stopping_distance", v)
    ground = values.log_model() == LOG_MODELS.index("ground")
    sides = (("loaded", r.loaded_braking), ("unloaded", r.unloaded_braking))
    count = r.failure.shape[1]
    short = [np.asarray(b.stopping_short[v, :count], dtype=bool) for _, b in sides]
    forces = np.asarray(r.loaded_braking.hitch_force[v, :count], dtype=float)
    overrun = forces < 0 if np.all(ground) else np.zeros(count, dtype=bool)
    out: list[Diagnostic] = []
    # only the segments with a warning are visited (a long trail has thousands)
    for j in np.flatnonzero(short[0] | short[1] | overrun).tolist():
        for (name, b), stops_short in zip(sides, short, strict=True):
            if stops_short[j]:
                out.append(_stopping(j + 1, name, distance, b, r.min_speed[v, j], v, j))
        force = float(forces[j])
        if overrun[j]:
            out.append(
                Diagnostic.worded(
                    "warning",
                    "logs_overrun",
                    j + 1,
                    "Logs overrun the machine on segment {j} (loaded): while braking the hitch "
                    "force P2 - TurnWt a/g = {force} is negative and, ground skidding, the "
                    "choker cannot push: the logs may run into the machine",
                    "brake earlier, slow down, or reduce the load",
                    j=j + 1,
                    force=Measure(force, "force", ".0f", ".2f"),
                )
            )
    return out


def _stopping(
    segment: int, direction: str, distance: float, b: Any, min_speed: float, v: int, j: int
) -> Diagnostic:
    speed = Measure(float(b.stopping_speed[v, j]), "speed", ".2f", ".2f")
    return Diagnostic.worded(
        "warning",
        "stopping_speed_below_min",
        segment,
        "Stopping speed below the minimum speed on segment {j} ({direction}): to stop within "
        "{distance} the machine must crawl at {speed}, below its lowest usable speed {low}; "
        "the run goes on at {speed}",
        "allow a longer stopping distance, reduce the load, or brake all axles",
        j=segment,
        direction=direction,
        distance=Measure(distance, "trail_length"),
        speed=speed,
        low=Measure(float(min_speed), "speed", ".2f", ".2f"),
    )


def bogie_track_ruts(values: ScenarioValues, count: int) -> list[Diagnostic]:
    """``rut_model_out_of_range`` per segment when the rut depth runs on bogie tracks (C-5)."""
    if values.scenario.bogie_tracks is None:
        return []
    return Diagnostic.per_segment(
        "warning",
        "rut_model_out_of_range",
        range(1, count + 1),
        "Rut depth on segment {j}: Wronski & Humphreys fitted their rut model to tires, "
        "not to bogie tracks; each side's track is treated as one wheel with the track's "
        "footprint",
        "take the rut depths and passes as indicative only",
    )
