"""The array core of the wheeled machines (rubber-tired skidder, forwarder, clambunk):
model-notes Part A §2–§3.5, with the opt-in extensions of extensions.md (C-0 rated tire
loads, C-1 traction models, C-4 rigid log, C-5 bogie tracks; C-2 braking in
:mod:`.braking`). Any number of segments and machines at once, as NumPy arrays, in US units.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ..models import logforces, production, tires, traction
from .values import LoadAndProfile
from .wheeled_checks import CHECKS

FloatArray = npt.NDArray[np.float64]
ArrayLike = npt.ArrayLike
MPH = traction.FT_PER_MIN_PER_MPH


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
