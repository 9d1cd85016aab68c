"""A wheeled machine (rubber-tired skidder, forwarder, clambunk) over a trail profile.

Orchestration of model-notes Part A §2–§5 on top of :mod:`skidpc.models`. The core,
:func:`wheeled_segments`, evaluates any number of segments (and machines) at once as
NumPy arrays (:func:`skidpc.analysis.pipeline.analyze_wheeled` runs one scenario).
Everything here is in the seed's US units.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from ..models import rut
from ..models.braking import DEFAULT_REACTION_TIME
from ..models.logforces import LOG_MODELS
from ..models.rut import wheel_pass_loads, wheel_rut_per_pass
from ..models.speed_limits import SPEED_LIMITS
from ..models.traction_models import DEFAULT_DEFLECTION_RATIO
from ..results import (
    BrakedWheeledDirection,
    Diagnostic,
    LimitedWheeledDirection,
    WheeledDirection,
    built,
)
from ..scenario import Scenario
from . import wheeled_warnings as notes
from .braking import BRAKED_CODES, Braking
from .machine import (
    ArrayModel,
    DirectionRows,
    Factors,
    column,
    finite_columns,
    limit_names,
    unit_factor,
)
from .values import ScenarioValues, require_us
from .wheeled_checks import CHECKS
from .wheeled_core import WheeledInputs, WheeledSegments, wheeled_segments
from .wheeled_warnings import tire_row

FloatArray = npt.NDArray[np.float64]
ArrayLike = npt.ArrayLike
__all__ = ["CHECKS", "LOG_MODELS", "MODEL", "WheeledInputs", "WheeledSegments"]
__all__ += ["inputs_from_scenario", "wheeled_segments"]
__all__ += ["wheel_pass_loads", "wheeled_rut_per_pass", "wheeled_pass_ruts"]
wheeled_rut_per_pass = wheel_rut_per_pass  # its home is skidpc.models.rut
_FIELDS = {
    cls: tuple(cls.model_fields)
    for cls in (WheeledDirection, LimitedWheeledDirection, BrakedWheeledDirection)
}


def _extensions(x: ScenarioValues) -> dict[str, Any]:
    """The opt-in inputs of extensions.md (C-0, C-1, C-2, C-4, C-5); their defaults (NaN:
    not given) leave SkidPC 2000's model unchanged."""
    braked = x.optional("brakes", "braked", "all")
    return {
        "traction": x.scenario.traction_model,
        "front_rated_load": _rated_load(x, "front"),
        "rear_rated_load": _rated_load(x, "rear"),
        "deflection_ratio": x.optional("tires", "deflection_ratio", DEFAULT_DEFLECTION_RATIO),
        "track_width": x.optional("bogie_tracks", "width"),
        "track_contact_length": x.optional("bogie_tracks", "contact_length"),
        "stopping_distance": x.optional("operation", "stopping_distance"),
        "reaction_time": x.optional("operation", "reaction_time", DEFAULT_REACTION_TIME),
        "braked": BRAKED_CODES.index(braked) if isinstance(braked, str) else braked,
        "adhesion": x.optional("brakes", "adhesion"),
        "brake_power": x.optional("brakes", "brake_power"),
        "front_bogie": x.has_front_bogie,
        **x.log_extensions(),
        **x.speed_ceilings(),
        "report_limits": x.has_ceilings(),
    }


def _rated_load(x: ScenarioValues, axle: str) -> Any:
    """One tire's rated load on ``axle`` [lb]: the given ``*_rated_load`` (C-0), else the
    tire table's rating of ``tires.size`` at the axle's inflation, else NaN (the seed's
    formula, in the core)."""
    given = x.optional("tires", f"{axle}_rated_load")
    row = tire_row(x.scenario)
    if row is None:
        return given
    book = row.rated_load(x.scalar("tires", f"{axle}_inflation"))
    return np.where(np.isnan(given), book, given)


def inputs_from_scenario(sc: Scenario | ScenarioValues) -> WheeledInputs:
    """The array core's inputs of a US scenario (or of its swept values)."""
    x = sc if isinstance(sc, ScenarioValues) else ScenarioValues(require_us(sc))
    tire = lambda name: x.scalar("tires", name)  # noqa: E731
    machine = lambda name: x.scalar("vehicle", name)  # noqa: E731
    return WheeledInputs(
        bogie=x.is_bogie,
        weight=machine("weight"),
        engine_power=machine("engine_power"),
        driveline_efficiency=machine("driveline_efficiency"),
        cg_x=machine("cg_x"),
        cg_height=machine("cg_height"),
        hitch_x=machine("hitch_x"),
        hitch_height=machine("hitch_height"),
        wheelbase=machine("wheelbase"),
        ballast_per_front_wheel=machine("ballast_per_front_wheel"),
        diameter=tire("diameter"),
        width=tire("width"),
        rim_diameter=tire("rim_diameter"),
        ply_rating=tire("ply_rating"),
        front_inflation=tire("front_inflation"),
        rear_inflation=tire("rear_inflation"),
        min_speed=x.min_speed(),
        max_speed=x.max_speed(),
        **x.load_and_profile(),
        **_extensions(x),
    )


def wheeled_pass_ruts(sc: Scenario | ScenarioValues, r: WheeledSegments) -> FloatArray:
    """Rut of each wheel pass of a round trip for every segment [in], shape (..., S, passes)
    (:func:`skidpc.models.rut.wheel_pass_loads` and :func:`~skidpc.models.rut.wheel_rut_per_pass`;
    with bogie tracks, C-5, one rear pass per side and direction on the track's footprint)."""
    x = sc if isinstance(sc, ScenarioValues) else ScenarioValues(require_us(sc))
    width = np.asarray(x.scalar("tires", "width"), dtype=float)
    diameter = np.asarray(x.scalar("tires", "diameter"), dtype=float)
    cone, slash = x.segment("cone_index"), x.segment("slash")
    if x.scenario.bogie_tracks is None:
        loads = wheel_pass_loads(
            r.front_load,
            r.rear_load,
            r.unloaded_front_load,
            r.unloaded_rear_load,
            x.is_bogie,
            front_bogie=x.has_front_bogie,
        )
        if x.scenario.rut_model == "maclaurin":
            return _maclaurin_ruts(x, loads, cone)
        return wheel_rut_per_pass(loads, width, diameter, cone, slash)
    sf = rut.slash_factor(slash)

    def front(load: FloatArray) -> list[FloatArray]:  # one axle, or a bogie's two (D-5)
        if x.has_front_bogie:
            return [rut.wheel_ground_pressure(load / 4, width, diameter, sf)] * 2
        return [rut.wheel_ground_pressure(load / 2, width, diameter, sf)]

    ngp = np.stack(
        [
            *front(r.unloaded_front_load),
            rut.wheel_ground_pressure(r.unloaded_rear_load * 0.5, r.rear_bd, 1.0, sf),
            *front(r.front_load),
            rut.wheel_ground_pressure(r.rear_load * 0.5, r.rear_bd, 1.0, sf),
        ],
        axis=-1,
    )
    return rut.rut_per_pass(np.asarray(cone)[..., None], ngp, diameter[..., None])


def _maclaurin_ruts(x: ScenarioValues, loads: FloatArray, cone: FloatArray) -> FloatArray:
    """First-pass rut of each wheel pass by Maclaurin (1990) [in], each pass with its own
    axle's inflation and deflection (:mod:`skidpc.models.rut_maclaurin`)."""
    from ..models import rut_maclaurin as mac

    tire = lambda name: np.asarray(x.scalar("tires", name), dtype=float)  # noqa: E731
    front_p, rear_p = tire("front_inflation"), tire("rear_inflation")
    front = ("f", "f") if x.has_front_bogie else ("f",)
    one_way = (*front, "r", "r") if x.is_bogie else ("f", "r")
    order = one_way + one_way  # unloaded, then loaded (wheel_pass_loads)
    inflation = np.stack(np.broadcast_arrays(*(front_p if a == "f" else rear_p for a in order)), -1)
    d, b = tire("diameter")[..., None], tire("width")[..., None]
    h = (tire("diameter") - tire("rim_diameter"))[..., None] / 2  # section height
    deflection = mac.tire_deflection(loads, inflation)
    return mac.wheel_first_pass_rut(np.asarray(cone)[..., None], b, d, loads, deflection, h)


def _braked_direction(
    base: WheeledDirection, b: Braking, limit: str, v: int, j: int
) -> BrakedWheeledDirection:
    cap = float(b.capacity_speed[v, j])
    return BrakedWheeledDirection.model_construct(
        **base.model_dump(),
        speed_limit=limit,  # type: ignore[arg-type]
        braking_deceleration=float(b.deceleration[v, j]),
        stopping_speed=float(b.stopping_speed[v, j]),
        brake_capacity_speed=cap if np.isfinite(cap) else None,
        free_rolling_force=float(b.free_rolling_force[v, j]),
    )


class WheeledModel(ArrayModel):
    """Rubber-tired skidders, forwarders and clambunks (model-notes Part A), for the pipeline."""

    def __init__(self) -> None:
        super().__init__(CHECKS, False, inputs_from_scenario, wheeled_segments, wheeled_pass_ruts)

    def clearance(self, values: ScenarioValues) -> Any:
        """Half the tire diameter [in] (model-notes A-22)."""
        return np.asarray(values.scalar("tires", "diameter"), dtype=float) / 2.0

    def directions(
        self, r: WheeledSegments, v: int, j: int
    ) -> tuple[WheeledDirection, WheeledDirection]:
        def direction(
            speed: FloatArray,
            slip: FloatArray,
            front: FloatArray,
            rear: FloatArray,
            stress: FloatArray,
            braking: Braking | None,
            limits: FloatArray | None,
        ) -> WheeledDirection:
            out = WheeledDirection.model_construct(
                speed=float(speed[v, j]),
                slip=float(slip[v, j]),
                front_load=float(front[v, j]),
                rear_load=float(rear[v, j]),
                contact_stress_front=float(r.contact_stress_front[v, j]),
                contact_stress_rear=float(stress[v, j]),
            )
            if limits is None:
                return out
            limit = SPEED_LIMITS[int(limits[v, j])]
            if braking is None:
                return LimitedWheeledDirection.model_construct(
                    **out.model_dump(),
                    speed_limit=limit,  # type: ignore[arg-type]
                )
            return _braked_direction(out, braking, limit, v, j)

        loaded = direction(
            r.speed,
            r.slip,
            r.front_load,
            r.rear_load,
            r.contact_stress_rear,
            r.loaded_braking,
            r.loaded_limit,
        )
        unloaded = direction(
            r.unloaded_speed,
            r.unloaded_slip,
            r.unloaded_front_load,
            r.unloaded_rear_load,
            r.unloaded_contact_stress_rear,
            r.unloaded_braking,
            r.unloaded_limit,
        )
        return loaded, unloaded

    def direction_rows(
        self, r: WheeledSegments, v: int, count: int, factors: Factors = None
    ) -> DirectionRows:
        """:meth:`directions` of the first ``count`` segments, column by column (in the
        unit system of ``factors``, US when None)."""

        def col(values: FloatArray, name: str) -> list[float]:
            return column(values, v, count, unit_factor(BrakedWheeledDirection, name, factors))

        front_stress = col(r.contact_stress_front, "contact_stress_front")
        names = ("speed", "slip", "front_load", "rear_load", "contact_stress_rear")

        def side(
            arrays: tuple[FloatArray, ...], braking: Braking | None, limits: FloatArray | None
        ) -> tuple[list[WheeledDirection], bool]:
            speed, slip, front, rear, stress = map(col, arrays, names)
            columns: list[list[Any]] = [speed, slip, front, rear, front_stress, stress]
            cls: type[WheeledDirection] = WheeledDirection
            if limits is not None:
                columns.append(limit_names(limits, v, count))
                cls = LimitedWheeledDirection
            if limits is not None and braking is not None:
                capacity = col(braking.capacity_speed, "brake_capacity_speed")
                columns += [
                    col(braking.deceleration, "braking_deceleration"),
                    col(braking.stopping_speed, "stopping_speed"),
                    [x if math.isfinite(x) else None for x in capacity],
                    col(braking.free_rolling_force, "free_rolling_force"),
                ]
                cls = BrakedWheeledDirection
            fields = _FIELDS[cls]  # each row's dict made once, its keys in field order
            rows = zip(*columns, strict=True)
            made = [built(cls, dict(zip(fields, row, strict=True))) for row in rows]
            return made, finite_columns(columns)

        loaded = (r.speed, r.slip, r.front_load, r.rear_load, r.contact_stress_rear)
        unloaded = (
            r.unloaded_speed,
            r.unloaded_slip,
            r.unloaded_front_load,
            r.unloaded_rear_load,
            r.unloaded_contact_stress_rear,
        )
        return DirectionRows.of(
            side(loaded, r.loaded_braking, r.loaded_limit),
            side(unloaded, r.unloaded_braking, r.unloaded_limit),
        )

    def warnings(self, values: ScenarioValues, r: WheeledSegments, v: int) -> list[Diagnostic]:
        """The tire table's, the traction model's range (C-1) and the braking (C-2)."""
        return (
            notes.tire_table(values, v)
            + notes.traction_range(values, v)
            + notes.braking(values, r, v)
        )

    def rut_warnings(self, values: ScenarioValues, count: int) -> list[Diagnostic]:
        """The rut model applied to bogie tracks (C-5)."""
        return notes.bogie_track_ruts(values, count)

    def limits(self, r: WheeledSegments) -> dict[str, FloatArray]:
        """Slips and axle loads of both directions and, with braking, the stopping speeds
        below MinSpeed, for the maximum-load search (C-3)."""
        extra = {}
        if r.loaded_braking is not None and r.unloaded_braking is not None:
            short = (r.loaded_braking.stopping_short != 0) | (
                r.unloaded_braking.stopping_short != 0
            )
            extra["stopping_short"] = short
        return extra | {
            "slip": r.slip,
            "unloaded_slip": r.unloaded_slip,
            "front_load": r.front_load,
            "rear_load": r.rear_load,
            "unloaded_front_load": r.unloaded_front_load,
            "unloaded_rear_load": r.unloaded_rear_load,
        }

    def error(self, r: WheeledSegments, values: ScenarioValues, v: int, j: int) -> Diagnostic:
        check = CHECKS[int(r.failure[v, j]) - 1]
        direction = check.direction
        if direction is None:  # the speed fell below min_speed loaded or unloaded
            direction = "loaded" if r.speed[v, j] < r.min_speed[v, j] else "unloaded"
        return check.diagnostic(j + 1, direction, r, v, j)


MODEL = WheeledModel()
