"""A wheeled machine (rubber-tired skidder, forwarder, clambunk) over a trail profile.

Orchestration of model-notes Part A §2–§5 on top of :mod:`skidpc.models`. The core,
:func:`wheeled_segments`, evaluates any number of segments (and machines) at once as
NumPy arrays; :func:`analyze_wheeled` runs one scenario and builds the result.
Everything here is in the seed's US units.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ..models import logforces, production, tires, traction
from ..models.logforces import LOG_MODELS
from ..models.rut import wheel_pass_loads, wheel_rut_per_pass
from ..results import Diagnostic, Measure, RunResult, WheeledDirection
from ..scenario import Scenario
from .diagnostics import Check
from .pipeline import ArrayModel
from .values import LoadAndProfile, ScenarioValues, require_us

FloatArray = npt.NDArray[np.float64]
ArrayLike = npt.ArrayLike
MPH = traction.FT_PER_MIN_PER_MPH
__all__ = ["CHECKS", "LOG_MODELS", "MODEL", "WheeledInputs", "WheeledSegments"]
__all__ += ["analyze_wheeled", "inputs_from_scenario", "wheeled_segments"]
__all__ += ["wheel_pass_loads", "wheeled_rut_per_pass", "wheeled_pass_ruts"]
wheeled_rut_per_pass = wheel_rut_per_pass  # its home is skidpc.models.rut

_INSTABLE = "try to reduce load or reduce slope"
_CAPACITY = "try reducing the load or the slope or else try upgrading skidder"


def _capacity_excess(r: WheeledSegments, v: int, j: int) -> dict[str, Measure | str | int]:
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


@dataclass(frozen=True)
class WheeledInputs(LoadAndProfile):
    """Machine, load and segment inputs in US units; any field may be an array (broadcast)."""

    bogie: ArrayLike  # True: forwarder/clambunk rear bogie of 4 tires
    weight: ArrayLike  # lb
    engine_power: ArrayLike  # hp
    driveline_efficiency: ArrayLike  # %
    cg_x: ArrayLike  # in
    cg_height: ArrayLike  # in
    hitch_x: ArrayLike  # in, as in the scenario (negated internally for a bogie)
    hitch_height: ArrayLike  # in
    wheelbase: ArrayLike  # in
    ballast_per_front_wheel: ArrayLike  # lb
    diameter: ArrayLike  # in
    width: ArrayLike  # in
    rim_diameter: ArrayLike  # in
    ply_rating: ArrayLike
    front_inflation: ArrayLike  # psi
    rear_inflation: ArrayLike  # psi
    min_speed: ArrayLike  # mph
    max_speed: ArrayLike  # mph


@dataclass(frozen=True)
class WheeledSegments:
    """Per-segment arrays of :func:`wheeled_segments` (US units; speeds in mph)."""

    log_normal_force: FloatArray  # q, NaN for full suspension
    log_tangential_force: FloatArray  # P2
    winch_tension: FloatArray  # NaN for full suspension
    front_load: FloatArray  # N1
    rear_load: FloatArray  # N2
    unloaded_front_load: FloatArray  # N5
    unloaded_rear_load: FloatArray  # N6
    slip: FloatArray  # S
    unloaded_slip: FloatArray  # S1
    speed: FloatArray  # mph
    unloaded_speed: FloatArray  # mph
    contact_stress_front: FloatArray  # psi
    contact_stress_rear: FloatArray  # psi
    travel_time: FloatArray  # min, out and back over the segment
    failure: npt.NDArray[np.intp]  # index into CHECKS + 1; 0 where the segment passes
    capacity_excess: FloatArray  # C4 [%] where the loaded slip search failed
    min_speed: FloatArray  # mph, the lowest usable speed (broadcast over the segments)


@dataclass(frozen=True)
class _Axles:
    """Traction terms of the front axle and the rear axle or bogie in one direction of
    travel (model-notes §3.3, §3.4); loads NaN where the machine is unstable."""

    front: FloatArray  # N1 / N5 [lb]
    rear: FloatArray  # N2 / N6 [lb]
    front_numeric: FloatArray  # C2 / C5
    rear_numeric: FloatArray  # C3 / C6
    front_ratio: FloatArray  # load over rated load
    rear_ratio: FloatArray
    front_resistance: FloatArray  # R5 / R7
    rear_resistance: FloatArray  # R6 / R8

    def pull(self, S: FloatArray) -> FloatArray:
        """Net traction ``PP`` of both axles at slip S [lb]."""
        front = self.front * (
            tires.gross_thrust_coefficient(self.front_numeric, S, self.front_ratio)
            - self.front_resistance
        )
        return front + self.rear * (
            tires.gross_thrust_coefficient(self.rear_numeric, S, self.rear_ratio)
            - self.rear_resistance
        )

    def rolling_resistance(self) -> FloatArray:
        """``N_front·R_front + N_rear·R_rear`` [lb]."""
        return self.front * self.front_resistance + self.rear * self.rear_resistance


def _axles(
    front: FloatArray, rear: FloatArray, a: dict[str, FloatArray], rated: tuple[Any, Any]
) -> tuple[_Axles, npt.NDArray[np.bool_], npt.NDArray[np.bool_]]:
    """The axles' traction terms and the two instability checks (N_front < 100,
    N_rear <= 0) of one direction; ``rated`` = (front tire, rear tire or bogie pair) [lb]."""
    bogie = a["bogie"] != 0
    C1, B1, D1 = a["cone_index"], a["width"], a["diameter"]
    fail_front = front < 100
    fail_rear = ~fail_front & (rear <= 0)
    Nf = np.where(fail_front | fail_rear, np.nan, front)  # guard the numerics below
    Nr = np.where(fail_front | fail_rear, np.nan, rear)
    Cf = tires.freitag_numeric(C1, B1, D1, Nf * 0.5)
    Cr = np.where(bogie, C1 * 2 * B1 * D1 / (Nr * 0.5), C1 * B1 * D1 / (Nr * 0.5))
    lf = Nf * 0.5 / rated[0]
    lr = Nr * 0.5 / rated[1]
    Rf = tires.motion_resistance_coefficient(Cf, lf)
    Rr = tires.motion_resistance_coefficient(Cr, lr)
    return _Axles(Nf, Nr, Cf, Cr, lf, lr, Rf, Rr), fail_front, fail_rear


def _flat(x: WheeledInputs) -> tuple[dict[str, FloatArray], tuple[int, ...]]:
    """Every input broadcast against the others and flattened, with the common shape."""
    arrays = np.broadcast_arrays(
        *(np.asarray(getattr(x, f), dtype=float) for f in WheeledInputs.__dataclass_fields__)
    )
    a = dict(zip(WheeledInputs.__dataclass_fields__, (np.ravel(v) for v in arrays), strict=True))
    return a, arrays[0].shape


def wheeled_segments(x: WheeledInputs) -> WheeledSegments:
    """Mobility of wheeled machines over segments, all as arrays (model-notes Part A §2–§3.5)."""
    a, shape = _flat(x)
    bogie = a["bogie"] != 0
    W, L, Xc, Yc, Yp = a["weight"], a["wheelbase"], a["cg_x"], a["cg_height"], a["hitch_height"]
    B, Wt = a["ballast_per_front_wheel"], a["turn_weight"]
    T = logforces.slope_angle(a["slope"])
    h1 = a["driveline_efficiency"] / 100.0 * a["engine_power"]
    WR1 = tires.rated_tire_load(a["front_inflation"], a["width"], a["rim_diameter"])
    WR2 = tires.rated_tire_load(a["rear_inflation"], a["width"], a["rim_diameter"])
    Xp = np.where(bogie, -a["hitch_x"], a["hitch_x"])
    rear_tires = np.where(bogie, 4.0, 2.0)  # tires sharing the rear load
    rated = (WR1, np.where(bogie, 2.0 * WR2, WR2))  # seed's "N2*0.5/(2*WR2)" per bogie tire

    # 3.1 log forces
    model = a["log_model"]
    _require_arch_geometry(model, Wt, Yp, a["log_length"])
    q, P1, P2 = logforces.log_forces(
        model, Wt, a["log_length"], Yp, T, a["skid_resistance"], a["butt_first"] != 0
    )
    maxtens = np.where(model == 2, np.nan, logforces.winch_tension(P1, P2, Wt, T))

    # 3.2 loaded axle loads and checks, 3.3 loaded traction
    N1, N2 = traction.loaded_axle_loads(W, L, Xc, Yc, Xp, Yp, P1, P2, T, B)
    out, fail_front, fail_rear = _axles(N1, N2, a, rated)
    fail_tire = (N1 / 2 > WR1) | (N2 / rear_tires > WR2)
    demand = traction.BREAKOUT_FACTOR * P2 + W * np.sin(T)
    n = N1.size
    loaded = traction.slip_search(lambda S: out.pull(S) - demand, n)
    PP_last = out.pull(np.full(n, traction.last_coarse_slip()))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        C4 = (demand - PP_last) / demand * 100.0
    resistance = out.rolling_resistance() + P2 + (W + 2 * B) * np.sin(T)
    V2 = traction.travel_speed(a["workpace"], loaded.slip, h1, resistance)

    # 3.4 unloaded return trip
    N5, N6 = traction.unloaded_axle_loads(W, L, Xc, Yc, T, B)
    back, fail_front_u, fail_rear_u = _axles(N5, N6, a, rated)
    climb = W * np.sin(-T)
    unloaded = traction.slip_search(lambda S1: back.pull(S1) - climb, n)
    V3 = traction.travel_speed(
        a["workpace"], unloaded.slip, h1, back.rolling_resistance() + (W + 2 * B) * np.sin(-T)
    )

    # 3.5 speed limits, sinkage, contact stress
    V4 = a["min_speed"] * MPH
    V2 = traction.capped_speed(V2, a["max_speed"] * MPH)
    V3 = traction.capped_speed(V3, a["max_speed"] * MPH)
    failures = [
        fail_front,
        fail_rear,
        fail_tire,
        loaded.failed,
        fail_front_u,
        fail_rear_u,
        unloaded.failed,
        (V2 < V4) | (V3 < V4),
        tires.excessive_sinkage(a["diameter"], out.rear_numeric),
    ]
    result = WheeledSegments(
        log_normal_force=q,
        log_tangential_force=P2,
        winch_tension=maxtens,
        front_load=N1,
        rear_load=N2,
        unloaded_front_load=N5,
        unloaded_rear_load=N6,
        slip=loaded.slip,
        unloaded_slip=unloaded.slip,
        speed=V2 / MPH,
        unloaded_speed=V3 / MPH,
        contact_stress_front=tires.mean_contact_stress(a["front_inflation"], a["ply_rating"]),
        contact_stress_rear=tires.mean_contact_stress(a["rear_inflation"], a["ply_rating"]),
        travel_time=production.segment_travel_time(a["distance"], V2, V3),
        failure=np.select(failures, list(range(1, len(CHECKS) + 1)), 0),
        capacity_excess=C4,
        min_speed=a["min_speed"],
    )
    return WheeledSegments(**{f: getattr(result, f).reshape(shape) for f in _SEGMENT_FIELDS})


_SEGMENT_FIELDS = tuple(WheeledSegments.__dataclass_fields__)


def _require_arch_geometry(
    model: FloatArray, turn_weight: FloatArray, hitch_height: FloatArray, log_length: FloatArray
) -> None:
    """ValueError where the arch model is asked for an impossible geometry (the scenario
    schema refuses it with the same rule, :func:`logforces.arch_geometry_valid`)."""
    arch = (model == 0) & (turn_weight != 0)
    if np.any(arch & ~logforces.arch_geometry_valid(hitch_height, log_length)):
        raise ValueError(
            "the arch log model needs |H| < x (H = hitch height/12 - 1 ft, "
            "x = 0.8·log length - 1 ft): log too short for the hitch height"
        )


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
    )


def wheeled_pass_ruts(sc: Scenario | ScenarioValues, r: WheeledSegments) -> FloatArray:
    """Rut of each wheel pass of a round trip for every segment [in], shape (..., S, passes)
    (:func:`skidpc.models.rut.wheel_pass_loads` and :func:`~skidpc.models.rut.wheel_rut_per_pass`)."""
    x = sc if isinstance(sc, ScenarioValues) else ScenarioValues(require_us(sc))
    loads = wheel_pass_loads(
        r.front_load, r.rear_load, r.unloaded_front_load, r.unloaded_rear_load, x.is_bogie
    )
    return wheel_rut_per_pass(
        loads,
        np.asarray(x.scalar("tires", "width"), dtype=float),
        np.asarray(x.scalar("tires", "diameter"), dtype=float),
        x.segment("cone_index"),
        x.segment("slash"),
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
            speed: FloatArray, slip: FloatArray, front: FloatArray, rear: FloatArray
        ) -> WheeledDirection:
            return WheeledDirection(
                speed=float(speed[v, j]),
                slip=float(slip[v, j]),
                front_load=float(front[v, j]),
                rear_load=float(rear[v, j]),
                contact_stress_front=float(r.contact_stress_front[v, j]),
                contact_stress_rear=float(r.contact_stress_rear[v, j]),
            )

        loaded = direction(r.speed, r.slip, r.front_load, r.rear_load)
        unloaded = direction(
            r.unloaded_speed, r.unloaded_slip, r.unloaded_front_load, r.unloaded_rear_load
        )
        return loaded, unloaded

    def limits(self, r: WheeledSegments) -> dict[str, FloatArray]:
        """Slips and axle loads of both directions, for the maximum-load search (C-3)."""
        return {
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


def analyze_wheeled(sc: Scenario) -> RunResult:
    """Run a wheeled scenario given in US units (the result in US units; TypeError for an
    SI scenario). :func:`skidpc.run` takes any units."""
    from .pipeline import evaluate, result_of

    return result_of(evaluate(ScenarioValues(require_us(sc, "analyze_wheeled"))))
