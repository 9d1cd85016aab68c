"""A tracked skidder (crawler) over a trail profile.

Orchestration of model-notes Part B §1–§7 on top of :mod:`skidpc.models.tracks`. The
core, :func:`tracked_segments`, evaluates any number of segments (and machines) at once
as NumPy arrays (:func:`skidpc.analysis.pipeline.analyze_tracked` runs one scenario);
:func:`tracked_pass_ruts` gives the rut of each pass for rut curves. Everything here is
in the seed's US units (values are converted only to quote them in SI messages).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from operator import attrgetter
from typing import Any

import numpy as np
import numpy.typing as npt

from ..models import logforces, production, speed_limits, tracks
from ..models._arrays import flat_broadcast, select
from ..models.logforces import LOG_MODELS
from ..models.rut import track_rut_per_pass
from ..models.speed_limits import SPEED_LIMITS
from ..results import Diagnostic, LimitedTrackedDirection, TrackedDirection
from ..scenario import Scenario
from .diagnostics import Direction
from .machine import ArrayModel, DirectionRows, Factors, alike_rows, direction_table, first_row
from .tracked_checks import CHECKS, LIFTS_OFF, SUGGESTIONS
from .values import LoadAndProfile, ScenarioValues, require_us

_ROW_ARRAYS = attrgetter(*TrackedDirection.model_fields)  # a direction's arrays, rows' order
FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]
BoolArray = npt.NDArray[np.bool_]
ArrayLike = npt.ArrayLike
MPH = 88.0  # ft/min per mph

DIRECTIONS = ("unloaded", "loaded")
__all__ = ["CHECKS", "DIRECTIONS", "LOG_MODELS", "MODEL", "SUGGESTIONS", "TrackedInputs"]
__all__ += ["TrackedSegments", "inputs_from_scenario", "tracked_segments"]
__all__ += ["track_rut_per_pass", "tracked_pass_ruts"]


@dataclass(frozen=True)
class TrackedInputs(LoadAndProfile):
    """Machine, load and segment inputs in US units; any field may be an array (broadcast).

    ``gear_speed`` and ``gear_pull`` carry a trailing gear axis (lowest gear first; NaN
    for the unused gears of a machine with fewer gears). The driveline efficiency does
    not enter the crawler model (B-11).
    """

    weight: ArrayLike  # lb
    engine_power: ArrayLike  # hp
    cg_x: ArrayLike  # in from the front of the track
    cg_height: ArrayLike  # in
    hitch_x: ArrayLike  # in from the front of the track
    hitch_height: ArrayLike  # in
    track_length: ArrayLike  # in
    track_width: ArrayLike  # in
    grouser_height: ArrayLike  # in
    shoe_area: ArrayLike  # in²
    track_rollers: ArrayLike  # per side
    road_wheels: ArrayLike  # per side
    flexible: ArrayLike  # bool
    min_clearance: ArrayLike  # in
    powershift: ArrayLike  # bool
    compaction_resistance_factor: ArrayLike
    gear_speed: ArrayLike  # mph, (..., gears)
    gear_pull: ArrayLike  # lb, (..., gears)
    coarse: ArrayLike  # bool: soil "coarse"
    multiple: ArrayLike  # bool: traffic "multiple"
    hold_distance: ArrayLike = 0.0  # C-4 rigid log g [ft]
    log_cg_distance: ArrayLike = np.nan  # C-4 c [ft]; NaN: 0.4·l3·T8
    # speed ceilings of the surface and the operator [mph]; NaN: none
    ceiling_loaded: ArrayLike = np.nan
    ceiling_unloaded: ArrayLike = np.nan
    ceiling_loaded_source: ArrayLike = speed_limits.SURFACE  # or SEGMENT_LIMIT
    ceiling_unloaded_source: ArrayLike = speed_limits.SURFACE
    report_limits: bool = False  # True: the governing limit codes (not broadcast)
    #: True: only what the maximum-load search reads (C-3: the checks, slips, weights),
    #: the travel time, the winch tension and the limit codes left out (not broadcast)
    feasibility: bool = False
    #: True: the rows (a leading axis) differ only in the turn weight (not broadcast)
    rows_alike: bool = False
    #: with rows_alike, where evaluations of the same segments keep what does not depend
    #: on the turn weight (a maximum-load grid's chunks: the unloaded direction, once)
    memo: dict[str, Any] | None = None


@dataclass(frozen=True)
class TrackedDirectionArrays:
    """Per-segment arrays of one direction (US units; speeds in mph)."""

    gross_weight: FloatArray  # GCW, lb
    resultant_location: FloatArray  # XR, in
    contact_length: FloatArray  # LCL, in (linear distribution)
    front_reaction: FloatArray  # R1, lb
    rear_reaction: FloatArray  # RBCK, lb
    max_pressure: FloatArray  # PMAX, psi
    force_residual: FloatArray  # SUM at the solution, lb
    moment_residual: FloatArray  # PROD at the solution, lb·in
    average_pressure: FloatArray  # CPAVG, psi
    mobility_index: FloatArray  # XMI (NaN on coarse soil)
    vehicle_cone_index: FloatArray  # VCI (NaN on coarse soil)
    drawbar_pull_coefficient: FloatArray  # DOWPB
    motion_resistance_coefficient: FloatArray  # RTOWPB
    correction: FloatArray  # CF
    tractive_effort: FloatArray  # TFOR, lb
    grade_resistance: FloatArray  # FGRADE, lb
    breakout: FloatArray  # BO, lb
    compaction_resistance: FloatArray  # CR (second pass), lb
    internal_resistance: FloatArray  # RS (second pass), lb
    resistance: FloatArray  # RESIST (second pass, clipped at 0), lb
    first_compaction_resistance: FloatArray  # CR (first pass), lb
    first_resistance: FloatArray  # RESIST (first pass), lb
    theoretical_speed: FloatArray  # VT, mph
    corrected_pull: FloatArray  # YX
    spin_out_threshold: FloatArray
    raw_slip: FloatArray  # SLIPX before Abs
    slip: FloatArray  # |SLIPX|
    speed: FloatArray  # VA × workpace/100, mph
    lowest_gear_pull: FloatArray  # DP(1), lb
    failure: IntArray  # index into CHECKS + 1; 0 where the direction passes


@dataclass(frozen=True)
class TrackedSegments:
    """Per-segment arrays of :func:`tracked_segments` (US units; speeds in mph)."""

    log_normal_force: FloatArray  # q (loaded), NaN for full suspension
    log_tangential_force: FloatArray  # P2 (loaded)
    log_vertical_force: FloatArray  # P1 (loaded)
    winch_tension: FloatArray  # NaN for full suspension
    unloaded: TrackedDirectionArrays
    loaded: TrackedDirectionArrays
    travel_time: FloatArray  # min, out and back over the segment
    failure: IntArray  # index into CHECKS + 1 of the first failing check; 0: passes
    failure_direction: IntArray  # 0 unloaded, 1 loaded, -1 none (index into DIRECTIONS)
    #: code of the governing limit (speed_limits.SPEED_LIMITS: power or a ceiling); None
    #: when no speed ceiling is asked for
    loaded_limit: FloatArray | None = None
    unloaded_limit: FloatArray | None = None


def _gear_rows(
    gs: FloatArray, gp: FloatArray, shape: tuple[int, ...], n: int
) -> tuple[FloatArray, FloatArray]:
    """Gear speeds and pulls, one row of gears per problem (n, gears); when every problem
    has the same gears (NaN equal to NaN), one row broadcast (a read-only view)."""
    G = gs.shape[-1]
    rows_s, rows_p = gs.reshape(-1, G), gp.reshape(-1, G)
    alike = n > 0 and all(
        np.array_equal(r, np.broadcast_to(r[:1], r.shape), equal_nan=True) for r in (rows_s, rows_p)
    )
    if alike:
        return np.broadcast_to(rows_s[0], (n, G)), np.broadcast_to(rows_p[0], (n, G))
    speeds = np.broadcast_to(gs, (*shape, G)).reshape(n, -1)
    return speeds, np.broadcast_to(gp, (*shape, G)).reshape(n, -1)


def _check_inputs(a: dict[str, FloatArray], speeds: FloatArray, pulls: FloatArray) -> None:
    """ValueError for inputs the scenario loader refuses anyway (model-notes §7)."""
    G = speeds.shape[-1]
    if speeds.size and speeds.strides[0] == 0 and pulls.strides[0] == 0:  # one row for all
        speeds, pulls = speeds[:1], pulls[:1]
    if not 1 <= G <= 6:
        raise ValueError(f"a tracked machine needs 1 to 6 gears, got {G}")
    with np.errstate(invalid="ignore"):
        if np.any(np.isnan(speeds[..., 0])) or np.any(~(speeds > 0) & ~np.isnan(speeds)):
            raise ValueError("gear speeds must be > 0 and the lowest gear must be given")
        if np.any(np.diff(speeds, axis=-1) <= 0) or np.any(np.diff(pulls, axis=-1) >= 0):
            raise ValueError("gear speeds must rise and drawbar pulls fall from the lowest gear")
    flex = a["flexible"] != 0
    if np.any(flex & (a["road_wheels"] < 1)):
        raise ValueError("a flexible track needs road_wheels >= 1")
    if np.any(~flex & (a["track_rollers"] < 1)):
        raise ValueError("a rigid track needs track_rollers >= 1")
    arch = (a["log_model"] == 0) & (a["turn_weight"] != 0)
    if np.any(arch):
        valid = logforces.arch_geometry_valid(a["hitch_height"], a["log_length"], wheeled=False)
        if np.any(arch & ~valid):
            raise ValueError(
                "the arch log model needs |H| < x (H = hitch height/12 - 1.4 ft, "
                "x = 0.8·log length - 1 ft): log too short for the hitch height"
            )


def _reactions(
    a: dict[str, FloatArray], layout: tracks.TrackLayout, gcw: FloatArray, xr: FloatArray
) -> tuple[tracks.PressureDistribution, tracks.ReactionSolution, BoolArray, BoolArray]:
    """Linear pressure distribution and the Bekker reaction solve (§4); the immobilized
    and the search-failed masks."""
    coarse = a["coarse"] != 0
    dist = tracks.linear_pressure_distribution(gcw, xr, a["track_length"], a["track_width"])
    immobile = ~(dist.contact_length > 0)
    soil = {
        k: np.where(coarse, tracks.BEKKER_SOIL["coarse"][k], tracks.BEKKER_SOIL["fine"][k])
        for k in ("n", "kc", "k0")
    }
    kcbko = tracks.bekker_modulus(soil["kc"], soil["k0"], a["track_width"])
    sol = tracks.solve_reactions(
        gcw, np.where(immobile, np.nan, xr), layout.positions, layout.areas, kcbko, soil["n"]
    )
    return dist, sol, immobile, ~immobile & ~sol.converged


def _soil_traction(
    a: dict[str, FloatArray], layout: tracks.TrackLayout, gcw: FloatArray, cpavg: FloatArray
) -> dict[str, FloatArray]:
    """Traction coefficients of the track on fine-grained (NATO mobility index, VCI) or
    coarse-grained soil (track numeric), per segment (§5); a soil no segment has is not
    computed (every one of its values would be replaced)."""
    coarse = a["coarse"] != 0
    fine = rough = None
    if not coarse.all() or not coarse.any():
        names = ("track_width", "grouser_height", "engine_power", "shoe_area", "min_clearance")
        machine: dict[str, Any] = {k: a[k] for k in names}
        machine |= {"powershift": a["powershift"] != 0, "wheels": layout.wheels}
        fine = tracks.fine_soil_traction(gcw, cpavg, a["cone_index"], machine, a["multiple"] != 0)
    if coarse.any():
        flexible = a["flexible"] != 0
        L, b, ci = a["track_length"], a["track_width"], a["cone_index"]
        rough = tracks.coarse_soil_traction(gcw, ci, b, L, flexible)
    if fine is None or rough is None:
        one = fine if rough is None else rough
        assert one is not None
        return one._asdict()
    pairs = zip(fine._fields, fine, rough, strict=True)
    return {k: np.where(coarse, r, f) for k, f, r in pairs}


def _two_passes(
    a: dict[str, FloatArray],
    speeds: FloatArray,
    pulls: FloatArray,
    gcw: FloatArray,
    rtowpb: FloatArray,
    fgrade: FloatArray,
    P2: FloatArray,
    velocity: bool = True,
) -> dict[str, FloatArray]:
    """Resistances and theoretical velocity, TheoreticalVelocity called twice (B-12): the
    first pass with the internal resistance at a nominal speed, the second at the speed
    the first pass found (``velocity`` False: its resistances alone, the velocity NaN)."""
    crinc = a["compaction_resistance_factor"]
    rs1 = tracks.internal_resistance(gcw, tracks.INTERNAL_RESISTANCE["first_pass_mph"])
    cr1 = tracks.compaction_resistance(rtowpb, gcw, rs1, crinc)
    resist1 = tracks.total_resistance(cr1, fgrade, P2)
    vt1 = tracks.theoretical_velocity(resist1, speeds, pulls)
    rs = tracks.internal_resistance(gcw, vt1)
    cr = tracks.compaction_resistance(rtowpb, gcw, rs, crinc)
    resist = tracks.total_resistance(cr, fgrade, P2)
    vt = tracks.theoretical_velocity(resist, speeds, pulls) if velocity else np.nan * resist
    return {"cr1": cr1, "resist1": resist1, "rs": rs, "cr": cr, "resist": resist, "vt": vt}


def _direction(
    a: dict[str, FloatArray],
    layout: tracks.TrackLayout,
    speeds: FloatArray,
    pulls: FloatArray,
    T: FloatArray,
    P1: FloatArray,
    P2: FloatArray,
    breakout_weight: FloatArray,
    feasibility: bool = False,
) -> TrackedDirectionArrays:
    """One direction of travel over every segment (model-notes §4 and §5); ``feasibility``:
    without the speed (theoretical and actual: NaN), which no check reads."""
    W, coarse, flexible = a["weight"], a["coarse"] != 0, a["flexible"] != 0
    # §4 pressure distribution and reactions, §5 soil–track traction
    gcw = tracks.gross_combined_weight(W, T, P1)
    xr = tracks.resultant_location(
        W, a["cg_x"], a["cg_height"], a["hitch_x"], a["hitch_height"], P1, P2, T, gcw
    )
    dist, sol, immobile, search_failed = _reactions(a, layout, gcw, xr)
    cpavg = tracks.average_track_pressure(gcw, a["track_width"], a["track_length"])
    soil = _soil_traction(a, layout, gcw, cpavg)
    rtowpb, cf, tfor = soil["motion_resistance"], soil["correction"], soil["tractive_effort"]

    # resistances and theoretical velocity, two passes (B-12)
    fgrade = tracks.grade_resistance(W, T)
    bo = logforces.breakout_force(P2, breakout_weight, T)
    dp1 = pulls[:, 0]
    passes = _two_passes(a, speeds, pulls, gcw, rtowpb, fgrade, P2, not feasibility)
    cr1, resist1, cr, rs, resist = (passes[k] for k in ("cr1", "resist1", "cr", "rs", "resist"))
    vt = passes["vt"]

    # checks and slip
    R = cr + fgrade + P2 + rs
    traction = tfor <= R
    breakout_traction = tfor - cr - fgrade - rs <= bo
    yx = tracks.corrected_drawbar_pull_coefficient(R, gcw, cf)
    threshold = tracks.spin_out_threshold(coarse, cpavg, flexible)
    spin = yx >= threshold
    raw = tracks.track_slip(yx, coarse, cpavg, flexible)
    lo, hi = tracks.SLIP_RANGE
    slip_bad = ~((raw >= lo) & (raw < hi))
    slip = np.abs(raw)
    speed = vt if feasibility else tracks.actual_speed(vt, slip) * a["workpace"] / 100.0

    power = [resist1 > dp1, dp1 - cr1 - fgrade <= bo, resist > dp1, dp1 - cr - fgrade <= bo]
    failures = [immobile, search_failed, *power, traction, breakout_traction, spin, slip_bad]
    failure = select(failures, list(range(1, len(failures) + 1)), 0).astype(np.intp)
    return TrackedDirectionArrays(
        gross_weight=gcw,
        resultant_location=xr,
        contact_length=dist.contact_length,
        front_reaction=sol.front,
        rear_reaction=sol.rear,
        max_pressure=sol.max_pressure,
        force_residual=sol.forces,
        moment_residual=sol.moments,
        average_pressure=cpavg,
        mobility_index=soil["mobility_index"],
        vehicle_cone_index=soil["vehicle_cone_index"],
        drawbar_pull_coefficient=soil["drawbar_pull"],
        motion_resistance_coefficient=rtowpb,
        correction=cf,
        tractive_effort=tfor,
        grade_resistance=fgrade,
        breakout=bo,
        compaction_resistance=cr,
        internal_resistance=rs,
        resistance=resist,
        first_compaction_resistance=cr1,
        first_resistance=resist1,
        theoretical_speed=vt,
        corrected_pull=yx,
        spin_out_threshold=threshold,
        raw_slip=raw,
        slip=slip,
        speed=speed,
        lowest_gear_pull=dp1,
        failure=failure,
    )


def _unloaded(
    a: dict[str, FloatArray],
    layout: tracks.TrackLayout,
    gears: tuple[FloatArray, FloatArray],
    T: FloatArray,
    shape: tuple[int, ...],
    rows_alike: bool = False,
    memo: dict[str, Any] | None = None,
) -> TrackedDirectionArrays:
    """The unloaded direction (no logs: slope −T, P1 = P2 = 0, breakout weight 0). When
    only the turn weight differs along the leading axis (a maximum-load grid: loads ×
    segments; ``rows_alike``: known to), it is the same in every row: solved for the
    first row and repeated; ``memo`` keeps that row for the next evaluation."""
    speeds, pulls = gears
    zeros = np.zeros(T.size)
    arrays = [v for k, v in a.items() if k != "turn_weight"] + list(gears)
    rows = alike_rows(shape) if rows_alike else first_row(arrays, shape)
    if rows is None:
        return _direction(a, layout, speeds, pulls, -T, zeros, zeros, zeros)
    d = None if memo is None else memo.get("unloaded")
    if d is None:
        one = {k: v[:rows] for k, v in a.items()}
        z = zeros[:rows]
        d = _direction(one, _layout(one), speeds[:rows], pulls[:rows], -T[:rows], z, z, z)
    if memo is not None:
        memo["unloaded"] = d
    reps = T.size // rows
    return type(d)(**{f.name: np.tile(getattr(d, f.name), reps) for f in fields(d)})


_LAYOUT_FIELDS = ("track_length", "track_width", "track_rollers", "road_wheels", "flexible")


def _layout(a: dict[str, FloatArray]) -> tracks.TrackLayout:
    """The track layout of every problem (:func:`tracks.track_layout`); when all are of
    one machine, computed once and broadcast (read-only views, the same numbers)."""
    values = [a[k] for k in _LAYOUT_FIELDS]
    size = values[0].size
    if size < 2 or not all(np.all(v == v[0]) for v in values):
        return tracks.track_layout(*values)
    one = tracks.track_layout(*(v[:1] for v in values))
    points = one.positions.shape[-1]
    return tracks.TrackLayout(
        np.broadcast_to(one.positions, (size, points)),
        np.broadcast_to(one.areas, (size, points)),
        np.broadcast_to(one.wheels, (size,)),
        np.broadcast_to(one.points, (size,)),
    )


def _reshape(d: Any, shape: tuple[int, ...]) -> Any:
    return type(d)(**{f.name: getattr(d, f.name).reshape(shape) for f in fields(d)})


def _log_forces(a: dict[str, FloatArray], T: FloatArray, feasibility: bool) -> tuple[Any, ...]:
    """Loaded log forces q, P1, P2 (§3; TurnWt = 0: P1 = P2 = 0, B-32), the winch tension
    (NaN for full suspension, and with ``feasibility``) and where a rigid log lifts off (C-4)."""
    model, Wt = a["log_model"], a["turn_weight"]
    q, P1, P2 = logforces.log_forces(
        model,
        Wt,
        a["log_length"],
        a["hitch_height"],
        T,
        a["skid_resistance"],
        a["butt_first"] != 0,
        wheeled=False,
        hold_distance=a["hold_distance"],
        cg_distance=a["log_cg_distance"],
    )
    if feasibility:
        maxtens: Any = np.broadcast_to(np.nan, P2.shape)
    else:
        maxtens = np.where(model == 2, np.nan, logforces.winch_tension(P1, P2, Wt, T))
    lifts_off = (model == LOG_MODELS.index("rigid")) & (Wt != 0) & ~(q > 0)
    return q, P1, P2, maxtens, lifts_off


def tracked_segments(x: TrackedInputs) -> TrackedSegments:
    """Mobility of tracked machines over segments, all as arrays (model-notes Part B §1–§5).

    Every field of ``x`` is broadcast against the others (gear arrays along their
    leading axes). Each segment runs the unloaded direction (slope −T, no logs, breakout
    turn weight 0, B-17) and then the loaded direction; ``failure`` gives the first
    failing check (unloaded first) as an index into :data:`CHECKS` plus 1, and
    ``failure_direction`` the direction. Values of a failing direction are not
    meaningful. Raises ValueError for inputs the scenario loader refuses.
    """
    skip = ("gear_speed", "gear_pull", "report_limits", "feasibility", "rows_alike", "memo")
    names = [f.name for f in fields(TrackedInputs) if f.name not in skip]
    gs = np.asarray(x.gear_speed, dtype=float)
    gp = np.asarray(x.gear_pull, dtype=float)
    gs, gp = np.broadcast_arrays(gs, gp)
    flat, shape = flat_broadcast(*(getattr(x, n) for n in names), gs[..., 0])
    a = dict(zip(names, flat[:-1], strict=True))
    n = flat[0].size
    speeds, pulls = _gear_rows(gs, gp, shape, n)
    _check_inputs(a, speeds, pulls)

    layout = _layout(a)
    T = logforces.slope_angle(a["slope"])
    Wt = a["turn_weight"]

    q, P1, P2, maxtens, lifts_off = _log_forces(a, T, x.feasibility)
    memo = x.memo if x.rows_alike else None
    unloaded = _unloaded(a, layout, (speeds, pulls), T, shape, x.rows_alike, memo)
    loaded = _direction(a, layout, speeds, pulls, T, P1, P2, Wt, x.feasibility)
    limits: list[Any] = [None, None]
    if x.report_limits and not x.feasibility:  # the ceilings after the gear curve's speed
        for k, name in enumerate(("loaded", "unloaded")):
            d = loaded if k == 0 else unloaded
            ceiling, source = a[f"ceiling_{name}"], a[f"ceiling_{name}_source"]
            power = np.zeros_like(d.speed)  # "power": the drawbar-pull curve
            limits[k] = speed_limits.governing_limit(power, d.speed, ceiling, source).reshape(shape)
            d = replace(d, speed=speed_limits.ceiling_speed(d.speed, ceiling))
            loaded, unloaded = (d, unloaded) if k == 0 else (loaded, d)
    travel: Any = np.broadcast_to(np.nan, T.shape)  # the maximum-load search skips it
    if not x.feasibility:
        with np.errstate(divide="ignore", invalid="ignore"):
            travel = production.segment_travel_time(
                a["distance"], loaded.speed * MPH, unloaded.speed * MPH
            )
    failure = np.where(unloaded.failure > 0, unloaded.failure, loaded.failure)
    failure = np.where(lifts_off, LIFTS_OFF, failure)
    direction = select([lifts_off, unloaded.failure > 0, loaded.failure > 0], [1, 0, 1], -1).astype(
        np.intp
    )
    return TrackedSegments(
        log_normal_force=q.reshape(shape),
        log_tangential_force=P2.reshape(shape),
        log_vertical_force=P1.reshape(shape),
        winch_tension=maxtens.reshape(shape),
        unloaded=_reshape(unloaded, shape),
        loaded=_reshape(loaded, shape),
        travel_time=travel.reshape(shape),
        failure=failure.reshape(shape),
        failure_direction=direction.reshape(shape),
        loaded_limit=limits[0],
        unloaded_limit=limits[1],
    )


def inputs_from_scenario(sc: Scenario | ScenarioValues) -> TrackedInputs:
    """The array core's inputs of a US tracked scenario (or of its swept values)."""
    x = sc if isinstance(sc, ScenarioValues) else ScenarioValues(require_us(sc))
    machine = lambda name: x.scalar("vehicle", name)  # noqa: E731
    return TrackedInputs(
        weight=machine("weight"),
        engine_power=machine("engine_power"),
        cg_x=machine("cg_x"),
        cg_height=machine("cg_height"),
        hitch_x=machine("hitch_x"),
        hitch_height=machine("hitch_height"),
        track_length=machine("track_length"),
        track_width=machine("track_width"),
        grouser_height=machine("grouser_height"),
        shoe_area=machine("shoe_area"),
        track_rollers=machine("track_rollers"),
        road_wheels=machine("road_wheels"),
        flexible=x.scenario.vehicle.track_type == "flexible",  # type: ignore[union-attr]
        min_clearance=machine("min_clearance"),
        powershift=machine("powershift"),
        compaction_resistance_factor=machine("compaction_resistance_factor"),
        gear_speed=x.gears("speed"),
        gear_pull=x.gears("drawbar_pull"),
        coarse=x.segment("soil") == "coarse",
        multiple=x.segment("traffic") == "multiple",
        **x.load_and_profile(),
        **x.log_extensions(),
        **x.speed_ceilings(),
        report_limits=x.has_ceilings(),
    )


def tracked_pass_ruts(sc: Scenario | ScenarioValues, r: TrackedSegments) -> FloatArray:
    """Rut of each pass of a round trip for every segment [in], shape (..., S, 2): the
    unloaded pass, then the loaded pass (:func:`skidpc.models.rut.track_rut_per_pass`).

    ``sc`` a US scenario (or its values) with ``vehicle.road_wheel_diameter``; ``r`` from
    :func:`tracked_segments` of the same scenario.
    """
    x = sc if isinstance(sc, ScenarioValues) else ScenarioValues(require_us(sc))
    machine = lambda name: np.asarray(x.scalar("vehicle", name), dtype=float)  # noqa: E731
    if x.scenario.vehicle.road_wheel_diameter is None:  # type: ignore[union-attr]
        raise ValueError("vehicle.road_wheel_diameter is required for the tracked rut depth")
    flexible = x.scenario.vehicle.track_type == "flexible"  # type: ignore[union-attr]
    nw = machine("road_wheels" if flexible else "track_rollers")
    gcw = np.stack([r.unloaded.gross_weight, r.loaded.gross_weight], axis=-1)
    return track_rut_per_pass(
        gcw,
        nw[..., None],
        machine("track_width")[..., None],
        machine("track_length")[..., None],
        machine("shoe_area")[..., None],
        machine("road_wheel_diameter")[..., None],
        x.segment("cone_index")[..., None],
        x.segment("slash")[..., None],
    )


class TrackedModel(ArrayModel):
    """The tracked skidder (crawler, model-notes Part B), for the pipeline."""

    def __init__(self) -> None:
        super().__init__(CHECKS, True, inputs_from_scenario, tracked_segments, tracked_pass_ruts)

    def clearance(self, values: ScenarioValues) -> Any:
        """The machine's minimum ground clearance [in] (model-notes Part B §7)."""
        return np.asarray(values.scalar("vehicle", "min_clearance"), dtype=float)

    def directions(
        self, r: TrackedSegments, v: int, j: int
    ) -> tuple[TrackedDirection, TrackedDirection]:
        def direction(d: TrackedDirectionArrays, limits: FloatArray | None) -> TrackedDirection:
            fields: dict[str, Any] = {
                "speed": float(d.speed[v, j]),
                "slip": float(d.slip[v, j]),
                "resultant_location": float(d.resultant_location[v, j]),
                "contact_length": float(d.contact_length[v, j]),
                "max_pressure": float(d.max_pressure[v, j]),
            }
            if limits is None:
                return TrackedDirection.model_construct(**fields)
            limit = SPEED_LIMITS[int(limits[v, j])]
            return LimitedTrackedDirection.model_construct(
                **fields,
                speed_limit=limit,  # type: ignore[arg-type]
            )

        return direction(r.loaded, r.loaded_limit), direction(r.unloaded, r.unloaded_limit)

    def direction_rows(
        self, r: TrackedSegments, v: int, count: int, factors: Factors = None
    ) -> DirectionRows:
        """:meth:`directions` of the first ``count`` segments, column by column, in ``factors``."""

        def table(d: TrackedDirectionArrays, limits: FloatArray | None) -> tuple[list[Any], bool]:
            arrays = _ROW_ARRAYS(d)
            return direction_table(
                TrackedDirection, LimitedTrackedDirection, arrays, limits, v, count, factors
            )

        return DirectionRows.of(
            table(r.loaded, r.loaded_limit), table(r.unloaded, r.unloaded_limit)
        )

    def limits(self, r: TrackedSegments) -> dict[str, FloatArray]:
        """Slips of both directions, for the maximum-load search (C-3)."""
        return {"slip": r.loaded.slip, "unloaded_slip": r.unloaded.slip}

    def error(self, r: TrackedSegments, values: ScenarioValues, v: int, j: int) -> Diagnostic:
        """The diagnostic of the first failing check of segment ``j`` (0-based), §7."""
        check = CHECKS[int(r.failure[v, j]) - 1]
        name: Direction = "unloaded" if int(r.failure_direction[v, j]) == 0 else "loaded"
        d = r.unloaded if name == "unloaded" else r.loaded
        track_length = values.at("vehicle", "track_length", v)
        return check.diagnostic(j + 1, name, d, r, v, j, track_length)


MODEL = TrackedModel()
