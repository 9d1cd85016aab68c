"""The array core of the wheeled machines (rubber-tired skidder, forwarder, clambunk):
model-notes Part A §2–§3.5, with the opt-in extensions of extensions.md (C-0 rated tire
loads, C-1 traction models, C-4 rigid log, C-5 bogie tracks; C-2 braking in
:mod:`.braking`). Any number of segments and machines at once, as NumPy arrays, in US units.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ..models import braking as braking_model
from ..models import logforces, production, speed_limits, tires, traction, traction_models
from ..models._arrays import flat_broadcast, once_if_constant, select
from ..models.traction_models import DEFAULT_DEFLECTION_RATIO
from . import braking
from .braking import Braking
from .machine import alike_rows, first_row, repeated
from .values import LoadAndProfile

FloatArray = npt.NDArray[np.float64]
ArrayLike = npt.ArrayLike
MPH = traction.FT_PER_MIN_PER_MPH


@dataclass(frozen=True, eq=False, repr=False)  # arrays: no == or repr
class WheeledInputs(LoadAndProfile):
    """Machine, load and segment inputs in US units; any field may be an array (broadcast).

    The fields with defaults are the opt-in extensions (extensions.md); their defaults
    (NaN: not given) give SkidPC 2000's model exactly.
    """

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
    traction: str = "ashmore"  # C-1, one model per evaluation (not broadcast)
    front_rated_load: ArrayLike = np.nan  # C-0, lb per tire; NaN: the seed's formula
    rear_rated_load: ArrayLike = np.nan
    deflection_ratio: ArrayLike = DEFAULT_DEFLECTION_RATIO  # C-1 δ/h
    track_width: ArrayLike = np.nan  # C-5 bogie tracks [in]; NaN: none
    track_contact_length: ArrayLike = np.nan  # in
    hold_distance: ArrayLike = 0.0  # C-4 rigid log g [ft]
    log_cg_distance: ArrayLike = np.nan  # C-4 c [ft]; NaN: 0.4·l3·T8
    stopping_distance: ArrayLike = np.nan  # C-2 [ft]; NaN: no braking analysis
    reaction_time: ArrayLike = 1.5  # s
    braked: ArrayLike = 0  # 0 all, 1 rear, 2 front axle braked
    adhesion: ArrayLike = np.nan  # braking adhesion; NaN: the soil's limit μ0
    brake_power: ArrayLike = np.nan  # hp; NaN: no brake-capacity limit
    front_bogie: ArrayLike = False  # D-5: the front axle is a bogie of 4 tires
    # speed ceilings of the surface and the operator [mph]; NaN: none
    ceiling_loaded: ArrayLike = np.nan
    ceiling_unloaded: ArrayLike = np.nan
    ceiling_loaded_source: ArrayLike = speed_limits.SURFACE  # or SEGMENT_LIMIT
    ceiling_unloaded_source: ArrayLike = speed_limits.SURFACE
    report_limits: bool = False  # True: the governing limit codes (not broadcast)
    #: True: only what the maximum-load search reads (C-3: the checks, slips, axle loads,
    #: braking), the other outputs left NaN (not broadcast)
    feasibility: bool = False
    #: True: the rows (a leading axis) differ only in the turn weight (not broadcast)
    rows_alike: bool = False
    #: with rows_alike, where evaluations of the same segments keep what does not depend
    #: on the turn weight (a maximum-load grid's chunks: the return trip, once)
    memo: dict[str, Any] | None = None


@dataclass(frozen=True, eq=False, repr=False)  # arrays: no == or repr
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
    speed: FloatArray  # mph (with braking: the governing limit)
    unloaded_speed: FloatArray  # mph
    contact_stress_front: FloatArray  # psi
    contact_stress_rear: FloatArray  # psi (bogie tracks: the loaded track's mean pressure)
    unloaded_contact_stress_rear: FloatArray  # psi
    travel_time: FloatArray  # min, out and back over the segment
    failure: npt.NDArray[np.intp]  # index into CHECKS + 1; 0 where the segment passes
    capacity_excess: FloatArray  # C4 [%] where the loaded slip search failed
    min_speed: FloatArray  # mph, the lowest usable speed (broadcast over the segments)
    rear_bd: FloatArray  # in², the rear axle's b·d (bogie tracks: BD_track), for rut depth
    loaded_braking: Braking | None  # C-2, None without a stopping distance
    unloaded_braking: Braking | None
    #: code of the governing limit (index into speed_limits.SPEED_LIMITS); None when
    #: neither the braking analysis nor a speed ceiling is asked for
    loaded_limit: FloatArray | None = None
    unloaded_limit: FloatArray | None = None


def _axle_geometry(a: dict[str, FloatArray]) -> tuple[FloatArray, ...]:
    """(b·d, b, d, front numerator, rear numerator): the rear axle's b·d of the Freitag numeric (per tire; the bogie pair's 2·b·d; with
    bogie tracks BD_track, C-5), its (b, d) for Brixius's b/d, and the numerators CI·b·d
    of the front and the rear numeric (C = CI·b·d/W, :func:`tires.freitag_numeric`; a
    bogie pair's CI·2·b·d, a front bogie's too, D-5; CI·BD_track)."""
    B1, D1, C1 = a["width"], a["diameter"], a["cone_index"]
    tracks_on = ~np.isnan(a["track_width"])
    bd_track = np.full_like(D1, np.nan)
    if np.any(tracks_on):
        from ..models import bogie_tracks

        with np.errstate(invalid="ignore"):
            lc = bogie_tracks.tire_contact_length(D1, a["deflection_ratio"], a["rim_diameter"])
            bd_track = bogie_tracks.track_bd(a["track_width"], a["track_contact_length"], D1, lc)
    bd = np.where(tracks_on, bd_track, np.where(a["bogie"] != 0, 2 * B1 * D1, B1 * D1))
    b = np.where(tracks_on, a["track_width"], B1)
    d = np.where(tracks_on, bd_track / np.where(tracks_on, a["track_width"], 1.0), D1)
    one, pair = C1 * B1 * D1, C1 * 2 * B1 * D1
    front = np.where(a["front_bogie"] != 0, pair, one)
    rear = np.where(tracks_on, C1 * bd, np.where(a["bogie"] != 0, pair, one))
    return bd, b, d, front, rear


def _axles(
    front: FloatArray,
    rear: FloatArray,
    a: dict[str, FloatArray],
    rated: tuple[Any, Any],
    method: str,
    geometry: tuple[FloatArray, ...],
) -> tuple[traction.Axles, npt.NDArray[np.bool_], npt.NDArray[np.bool_]]:
    """The axles' traction terms and the two instability checks (N_front < 100,
    N_rear <= 0) of one direction; ``rated`` = (front tire, rear tire or bogie pair) [lb],
    ``geometry`` the axles' (b·d, b, d) and the numerics' numerators of
    :func:`_axle_geometry`."""
    B1, D1 = a["width"], a["diameter"]
    fail_front = front < 100
    fail_rear = ~fail_front & (rear <= 0)
    Nf = np.where(fail_front | fail_rear, np.nan, front)  # guard the numerics below
    Nr = np.where(fail_front | fail_rear, np.nan, rear)
    # C = CI·b·d/W (tires.freitag_numeric), the numerator per segment: a front bogie (D-5)
    # is treated as the seed treats the rear bogie, a pair's 2·b·d
    _, b, d, front_numerator, rear_numerator = geometry
    Cf = front_numerator / (Nf * 0.5)
    Cr = rear_numerator / (Nr * 0.5)
    lf = Nf * 0.5 / rated[0]
    lr = Nr * 0.5 / rated[1]
    axles = traction.Axles(method, Nf, Nr, Cf, Cr, lf, lr, (B1, D1), (b, d), a["deflection_ratio"])
    return axles, fail_front, fail_rear


_NOT_BROADCAST = ("traction", "report_limits", "feasibility", "rows_alike", "memo")


def _flat(x: WheeledInputs) -> tuple[dict[str, FloatArray], tuple[int, ...]]:
    """Every array input broadcast against the others and flattened, with the common shape."""
    names = [f for f in WheeledInputs.__dataclass_fields__ if f not in _NOT_BROADCAST]
    flat, shape = flat_broadcast(*(getattr(x, f) for f in names))
    return dict(zip(names, flat, strict=True)), shape


def _unladen(x: WheeledInputs) -> tuple[dict[str, FloatArray], tuple[int, ...], tuple[Any, ...]]:
    """The flat inputs and their shape (:func:`_flat`) and what of them does not depend on
    the turn weight: the slope angle T, the rated loads WR1, WR2, Xp, the tires per axle,
    the axles' rated loads, the axle geometry and the grade terms W·sin T, (W + 2B)·sin T.
    For a grid's chunks (``rows_alike``), kept in the memo by the chunk's shape: the next
    chunk of that shape takes them with its own turn weights (the same numbers)."""
    memo = x.memo if x.rows_alike else None
    key = f"unladen {np.shape(x.turn_weight)}"
    if memo is not None and key in memo:
        kept, shape, terms = memo[key]
        turn = np.broadcast_to(np.asarray(x.turn_weight, dtype=float), shape).ravel()
        return {**kept, "turn_weight": turn}, shape, terms
    a, shape = _flat(x)
    bogie, front_bogie = a["bogie"] != 0, a["front_bogie"] != 0  # D-5, as the rear bogie
    T = logforces.slope_angle(a["slope"])
    WR1, WR2 = _rated_loads(a)
    Xp = np.where(bogie, -a["hitch_x"], a["hitch_x"])
    tires_per_axle = (np.where(bogie, 4.0, 2.0), np.where(front_bogie, 4.0, 2.0))
    rated = (np.where(front_bogie, 2.0 * WR1, WR1), np.where(bogie, 2.0 * WR2, WR2))
    W, B = a["weight"], a["ballast_per_front_wheel"]
    grade = (W * np.sin(T), (W + 2 * B) * np.sin(T))
    terms = (T, WR1, WR2, Xp, *tires_per_axle, rated, _axle_geometry(a), grade)
    if memo is not None:
        memo[key] = (a, shape, terms)
    return a, shape, terms


def _rated_loads(a: dict[str, FloatArray]) -> tuple[FloatArray, FloatArray]:
    """WR1, WR2 per tire: the published ratings where given (C-0), else the seed's formula."""
    rating = tires.rated_tire_load  # of the machine: once for a maximum-load grid
    WR1 = once_if_constant(rating, a["front_inflation"], a["width"], a["rim_diameter"])
    WR2 = once_if_constant(rating, a["rear_inflation"], a["width"], a["rim_diameter"])
    front, rear = a["front_rated_load"], a["rear_rated_load"]
    return np.where(np.isnan(front), WR1, front), np.where(np.isnan(rear), WR2, rear)


def _log_forces(
    a: dict[str, FloatArray], T: FloatArray, feasibility: bool = False
) -> tuple[FloatArray, ...]:
    """q, P1, P2, the winch tension (NaN for the maximum-load search, ``feasibility``,
    which does not read it) and the lift-off mask (C-4) of the loaded direction."""
    model, Wt, Yp = a["log_model"], a["turn_weight"], a["hitch_height"]
    _require_arch_geometry(model, Wt, Yp, a["log_length"])
    q, P1, P2 = logforces.log_forces(
        model,
        Wt,
        a["log_length"],
        Yp,
        T,
        a["skid_resistance"],
        a["butt_first"] != 0,
        hold_distance=a["hold_distance"],
        cg_distance=a["log_cg_distance"],
    )
    if feasibility:
        maxtens = np.broadcast_to(np.nan, P2.shape)
    else:
        maxtens = np.where(model == 2, np.nan, logforces.winch_tension(P1, P2, Wt, T))
    lifts_off = (model == logforces.LOG_MODELS.index("rigid")) & (Wt != 0) & ~(q > 0)
    return q, P1, P2, maxtens, lifts_off


def _travel(
    axles: traction.Axles,
    demand: FloatArray,
    other_resistance: tuple[FloatArray, ...],
    a: dict[str, FloatArray],
    rows: npt.NDArray[np.intp] | None = None,
) -> tuple[traction.SlipSearch, FloatArray, npt.NDArray[np.bool_]]:
    """:func:`traction.travel` of one direction, with the axle power h1 [hp] and workpace
    of ``a``; ``rows``: of those problems only."""
    h1 = a["driveline_efficiency"] / 100.0 * a["engine_power"]
    return traction.travel(axles, demand, other_resistance, (h1, a["workpace"]), rows)


class _Rows(dict[str, FloatArray]):
    """The arrays of ``a`` at ``rows`` (indices or a slice), each taken when first read."""

    def __init__(self, a: dict[str, FloatArray], rows: Any):
        super().__init__()
        self.a, self.rows = a, rows

    def __missing__(self, key: str) -> FloatArray:
        value = self[key] = self.a[key][self.rows]
        return value


def _scattered(n: int, rows: npt.NDArray[np.intp], values: Any, fill: Any) -> Any:
    """An array of n ``fill`` with ``values`` at ``rows``."""
    out = np.full(n, fill, dtype=np.asarray(values).dtype)
    out[rows] = values
    return out


#: What the maximum-load search reads of a direction's braking (C-3).
_BRAKING_READ = ("stopping_short", "cannot_hold", "rear_lifts")


def _feasible_braking(
    a: dict[str, FloatArray],
    method: str,
    axles: tuple[traction.Axles, traction.Axles],
    P2: FloatArray,
    T: FloatArray,
    speeds: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    failures: list[Any],
    memo: tuple[dict[str, Any], int] | None,
) -> tuple[tuple[Any, Any, Any], tuple[None, None]]:
    """C-2 for the maximum-load search, where a stopping distance is given: what it reads
    of :func:`braking.directions` (:data:`_BRAKING_READ`, the rest NaN), the loaded
    direction computed only where no earlier check (``failures``) fails (elsewhere 0: C-3
    reads the first failure), the unloaded one, which does not depend on the load, for one
    row of a grid (``memo``: the memo and the row's length) and kept. Arguments as
    :func:`_limited_speeds`; the same numbers (elementwise)."""
    if not np.any(~np.isnan(a["stopping_distance"])):
        return (None, None, None), (None, None)
    n = T.size
    failing = np.zeros(n, dtype=bool)
    for failure in failures:
        failing |= failure
    rows = np.flatnonzero(~failing)
    unset = np.broadcast_to(np.nan, (n,))

    def direction(k: int, at: Any, read: Callable[[FloatArray], FloatArray]) -> Braking:
        loaded, theta = k == 0, T[at]
        tangential = P2[at] if loaded else np.zeros(theta.size)
        b = braking.direction(
            _Rows(a, at),
            method,
            axles[k].take(at),
            loaded,
            tangential,
            theta if loaded else -theta,
            speeds[2 * k][at],
            speeds[2 * k + 1][at],
        )
        return Braking(
            *(
                read(v) if f in _BRAKING_READ else unset
                for f, v in zip(Braking._fields, b, strict=True)
            )
        )

    loaded = direction(0, rows, lambda v: _scattered(n, rows, v, 0.0))
    if memo is None:
        unloaded = direction(1, rows, lambda v: _scattered(n, rows, v, 0.0))
    else:
        kept, row = memo
        key = f"unloaded_braking {n}"  # repeated for a chunk of n problems
        if key not in kept:
            kept[key] = direction(1, slice(0, row), lambda v: np.tile(v, n // row))
        unloaded = kept[key]
    on = ~np.isnan(a["stopping_distance"])
    holds = [on & (loaded.cannot_hold != 0), on & (loaded.rear_lifts != 0)]
    holds += [on & (unloaded.cannot_hold != 0), on & (unloaded.rear_lifts != 0)]
    return (loaded, unloaded, holds), (None, None)


def _braked_speeds(
    a: dict[str, FloatArray], speeds: tuple[FloatArray, FloatArray], b: tuple[Braking, Braking]
) -> tuple[FloatArray, FloatArray]:
    """Loaded and unloaded speeds [ft/min]: the governing limit where braking is on."""
    on = ~np.isnan(a["stopping_distance"])
    return np.where(on, b[0].speed * MPH, speeds[0]), np.where(on, b[1].speed * MPH, speeds[1])


def _rear_contact_stress(a: dict[str, FloatArray], rear_load: FloatArray) -> FloatArray:
    """Mean contact stress of the rear tires [psi] (A-15), or of the bogie tracks, the
    side's load over the track's footprint (C-5)."""
    stress = tires.mean_contact_stress(a["rear_inflation"], a["ply_rating"])
    footprint = a["track_width"] * a["track_contact_length"]
    return np.where(np.isnan(a["track_width"]), stress, rear_load * 0.5 / footprint)


def _front_contact_stress(a: dict[str, FloatArray]) -> FloatArray:
    """Mean contact stress of the front tires [psi] (A-15)."""
    return tires.mean_contact_stress(a["front_inflation"], a["ply_rating"])


def _capacity_excess(
    axles: traction.Axles, demand: FloatArray, method: str, feasibility: bool = False
) -> FloatArray:
    """C4 [%]: how much the loaded demand exceeds the net traction at the last slip the
    search tries (the load_exceeds_capacity message, model-notes §3.3); NaN for the
    maximum-load search (``feasibility``), which does not read it."""
    if feasibility:
        return np.broadcast_to(np.nan, demand.shape)
    start = traction_models.SLIP_SEARCH_START[method]
    PP_last = axles.pull(np.full(demand.size, traction.last_coarse_slip(start)))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return (demand - PP_last) / demand * 100.0


def wheeled_segments(x: WheeledInputs) -> WheeledSegments:
    """Mobility of wheeled machines over segments, all as arrays (model-notes Part A §2–§3.5,
    with the extensions of extensions.md C-0, C-1, C-2, C-4 and C-5 where their inputs are
    given)."""
    a, shape, (T, WR1, WR2, Xp, rear_tires, front_tires, rated, geometry, grade) = _unladen(x)
    method = x.traction
    W, L, Xc, Yc, Yp = a["weight"], a["wheelbase"], a["cg_x"], a["cg_height"], a["hitch_height"]
    B = a["ballast_per_front_wheel"]

    # 3.1 log forces
    q, P1, P2, maxtens, lifts_off = _log_forces(a, T, x.feasibility)

    # 3.2 loaded axle loads and checks, 3.3 loaded traction
    N1, N2 = traction.loaded_axle_loads(W, L, Xc, Yc, Xp, Yp, P1, P2, T, B)
    out, fail_front, fail_rear = _axles(N1, N2, a, rated, method, geometry)
    fail_tire = (N1 / front_tires > WR1) | (N2 / rear_tires > WR2)
    demand = traction.BREAKOUT_FACTOR * P2 + grade[0]
    # C-3 reads nothing more of a segment that fails these first checks: searched no more
    decided = (lifts_off != 0) | fail_front | fail_rear | fail_tire
    rows = np.flatnonzero(~decided) if x.feasibility else None
    other = (P2, grade[1])
    loaded, V2, weak_loaded = _travel(out, demand, other, a, rows)
    C4 = _capacity_excess(out, demand, method, x.feasibility)

    # 3.4 unloaded return trip (the same at every load of a maximum-load grid)
    memo = x.memo if x.rows_alike else None
    trip = _return_trip(a, rated, method, geometry, T, shape, x.rows_alike, memo)
    N5, N6, back, fail_front_u, fail_rear_u, unloaded, V3, weak_unloaded = trip

    # 3.5 speed limits, sinkage, contact stress
    V4 = a["min_speed"] * MPH
    V2_power, V3_power = V2, V3
    V2 = traction.capped_speed(V2, a["max_speed"] * MPH)
    V3 = traction.capped_speed(V3, a["max_speed"] * MPH)
    failures: list[Any] = [lifts_off, fail_front, fail_rear, fail_tire]  # in CHECKS order
    failures += [loaded.failed & ~weak_loaded, weak_loaded, fail_front_u, fail_rear_u]
    failures += [unloaded.failed & ~weak_unloaded, weak_unloaded, (V2 < V4) | (V3 < V4)]
    failures += [tires.excessive_sinkage(a["diameter"], out.rear_numeric)]
    axles, speeds = (out, back), (V2_power, V2, V3_power, V3)
    if x.feasibility:  # what C-3 reads alone
        kept = None if memo is None else (memo, shape[1])
        brakes, limits = _feasible_braking(a, method, axles, P2, T, speeds, failures, kept)
    else:
        (V2, V3), brakes, limits = _limited_speeds(a, x.report_limits, method, axles, P2, T, speeds)
    if brakes[2] is not None:
        failures += brakes[2]
    loaded_braking, unloaded_braking = brakes[0], brakes[1]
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
        **_unread(x.feasibility, a, (N2, N6), (V2, V3)),
        failure=_first_failure(failures),
        capacity_excess=C4,
        min_speed=a["min_speed"],
        rear_bd=geometry[0],
        loaded_braking=loaded_braking,
        unloaded_braking=unloaded_braking,
        loaded_limit=limits[0],
        unloaded_limit=limits[1],
    )
    return _reshaped(result, shape)


def _first_failure(failures: list[Any]) -> Any:
    """1 + the index of each problem's first true mask of ``failures``, 0 where none is:
    ``select(failures, [1, 2, …], 0)``, the masks true nowhere left out."""
    some = [(k, f) for k, f in enumerate(failures, 1) if np.any(f)]
    if not some:
        return np.zeros(np.shape(failures[0]), dtype=np.asarray(0).dtype)
    return select([f for _, f in some], [k for k, _ in some], 0)


def _unread(
    feasibility: bool,
    a: dict[str, FloatArray],
    rear: tuple[FloatArray, FloatArray],
    speeds: tuple[FloatArray, FloatArray],
) -> dict[str, Any]:
    """The contact stresses (rear loads N2, N6) and the travel time (loaded and unloaded
    speeds [ft/min]); NaN for the maximum-load search (``feasibility``), which reads none."""
    if feasibility:
        unset = np.broadcast_to(np.nan, rear[0].shape)
        names = ("contact_stress_front", "contact_stress_rear", "unloaded_contact_stress_rear")
        return dict.fromkeys((*names, "travel_time"), unset)
    return {
        "contact_stress_front": _front_contact_stress(a),
        "contact_stress_rear": _rear_contact_stress(a, rear[0]),
        "unloaded_contact_stress_rear": _rear_contact_stress(a, rear[1]),
        "travel_time": production.segment_travel_time(a["distance"], *speeds),
    }


def _return_trip(
    a: dict[str, FloatArray],
    rated: tuple[FloatArray, FloatArray],
    method: str,
    geometry: tuple[FloatArray, ...],
    T: FloatArray,
    shape: tuple[int, ...],
    rows_alike: bool = False,
    memo: dict[str, Any] | None = None,
) -> tuple[Any, ...]:
    """The unloaded trip (§3.4): axle loads, axles, their two checks, the slip search, the
    speed [ft/min] and C-1's insufficient traction. When only the turn weight differs
    between the rows of ``shape`` (loads × segments; ``rows_alike``: known to), computed
    for one row and repeated; ``memo`` keeps that row for the next evaluation."""
    arrays = [v for k, v in a.items() if k != "turn_weight"] + [*rated, *geometry]
    rows = alike_rows(shape) if rows_alike else first_row(arrays, shape)
    if rows is not None:
        part = None if memo is None else memo.get("return_trip")
        if part is None:
            one = {k: v[:rows] for k, v in a.items()}
            part = _return_trip(
                one,
                (rated[0][:rows], rated[1][:rows]),
                method,
                tuple(g[:rows] for g in geometry),
                T[:rows],
                (1, rows),
            )
        if memo is None:
            return tuple(repeated(v, T.size // rows) for v in part)
        memo["return_trip"] = part
        key = f"return_trip {T.size}"  # repeated for a chunk of this size
        if key not in memo:
            memo[key] = tuple(repeated(v, T.size // rows) for v in part)
        return tuple(memo[key])
    W, B = a["weight"], a["ballast_per_front_wheel"]
    N5, N6 = traction.unloaded_axle_loads(W, a["wheelbase"], a["cg_x"], a["cg_height"], T, B)
    back, fail_front, fail_rear = _axles(N5, N6, a, rated, method, geometry)
    climb = W * np.sin(-T)
    trip, V3, weak = _travel(back, climb, ((W + 2 * B) * np.sin(-T),), a)
    return N5, N6, back, fail_front, fail_rear, trip, V3, weak


def _limited_speeds(
    a: dict[str, FloatArray],
    report_limits: bool,
    method: str,
    axles: tuple[traction.Axles, traction.Axles],
    P2: FloatArray,
    T: FloatArray,
    speeds: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
) -> tuple[tuple[FloatArray, FloatArray], tuple[Any, Any, Any], tuple[Any, Any]]:
    """The loaded and unloaded speeds [ft/min] after the braking analysis (C-2, where a
    stopping distance is given) and the speed ceilings (D-1); C-2's two directions and its
    failure masks (None without braking); each direction's governing limit code (None
    when neither is asked for).

    report_limits : report the limit codes; speeds : (loaded V before the cap, after it,
    unloaded before, after) [ft/min].
    """
    V2, V3 = speeds[1], speeds[3]
    loaded = unloaded = holds = None
    if np.any(~np.isnan(a["stopping_distance"])):  # C-2, after Part A's checks
        loaded, unloaded, holds = braking.directions(a, method, *axles, P2, T, speeds)
        V2, V3 = _braked_speeds(a, (V2, V3), (loaded, unloaded))
    limits: tuple[Any, Any] = (None, None)
    if report_limits or loaded is not None:
        limits, V2, V3 = _ceilings(a, (speeds[0], V2, speeds[2], V3), loaded, unloaded)
    return (V2, V3), (loaded, unloaded, holds), limits


def _ceilings(
    a: dict[str, FloatArray],
    speeds: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    loaded_braking: Braking | None,
    unloaded_braking: Braking | None,
) -> tuple[tuple[FloatArray, FloatArray], FloatArray, FloatArray]:
    """The speed ceilings applied after every other limit, and each direction's governing
    limit code: C-2's where braking runs, else power or the max_speed cap.

    speeds : (loaded V before the cap, loaded speed so far, unloaded before, so far) [ft/min].
    """
    out = []
    for k, (direction, b) in enumerate(
        (("loaded", loaded_braking), ("unloaded", unloaded_braking))
    ):
        power, speed = speeds[2 * k], speeds[2 * k + 1]
        cap = a["max_speed"] * MPH
        code = braking_model.governing_speed_limit(power, cap, np.nan, np.nan)
        code = np.where(np.isnan(a["stopping_distance"]), code, b.limit) if b is not None else code
        ceiling = a[f"ceiling_{direction}"] * MPH
        source = a[f"ceiling_{direction}_source"]
        out.append(
            (
                speed_limits.governing_limit(code, speed, ceiling, source),
                speed_limits.ceiling_speed(speed, ceiling),
            )
        )
    return (out[0][0], out[1][0]), out[0][1], out[1][1]


def _reshaped(r: WheeledSegments, shape: tuple[int, ...]) -> WheeledSegments:
    def reshape(value: Any) -> Any:
        if value is None:
            return None
        if isinstance(value, braking.Braking):
            return braking.Braking(*(np.reshape(v, shape) for v in value))
        return np.reshape(value, shape)

    return WheeledSegments(**{f: reshape(getattr(r, f)) for f in _SEGMENT_FIELDS})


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
