"""Rut depth after Wronski and Humphreys (1994), as used by SkidPC 2000.

Sources: Wronski, E.B. and Humphreys, N. (1994), "A method for evaluating the
cumulative impact of ground-based logging systems on soils", J. Forest
Engineering 5(2); SkidPC 2000 Appendix A "Rut depth equations" and the VB6 rut
module (model-notes A-17 to A-21, B-18 to B-20, B-28). Pressures in psi, lengths
in in, slash in short tons/acre. The model was fitted for cone index 80–240 psi
and slash 0–18 tons/acre (:data:`FITTED_RANGE`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]

#: Ranges of the data Wronski and Humphreys fitted the model on.
FITTED_RANGE = {"cone_index_psi": (80.0, 240.0), "slash_tons_per_acre": (0.0, 18.0)}
#: Largest number of round trips simulated (SkidPC 2000's 500, model-notes A-21).
MAX_ROUND_TRIPS = 500
#: Rut depth coefficient 4.61 and exponent 13/5 (Wronski and Humphreys 1994).
RUT_COEFFICIENT = 4.61
RUT_EXPONENT = 13.0 / 5.0
#: Reference dimension D of the tracked rut equation, 150 cm in inches (model-notes B-20).
TRACK_RUT_LENGTH_IN = 150.0 / 2.54


def slash_factor(slash: ArrayLike) -> FloatArray:
    """Slash factor ``1/(0.0075·Slash + 0.93)``, and 1.08 with no slash [-] (SkidPC; B-29).

    slash : slash on the trail [short tons/acre].

    >>> slash_factor([0, 10]).round(6).tolist()
    [1.08, 0.995025]
    """
    s = np.asarray(slash, dtype=float)
    return np.where(s == 0, 1.08, 1.0 / (0.0075 * s + 0.93))


def wheel_ground_pressure(
    tire_load: ArrayLike, width: ArrayLike, diameter: ArrayLike, slash_factor_: ArrayLike
) -> FloatArray:
    """Nominal ground pressure of one wheel pass ``NGP = W/(b·d)·SF`` [psi] (A-17).

    tire_load : load on one tire [lb]; width : b [in]; diameter : d [in]; slash_factor_ : SF.

    >>> print(f"{float(wheel_ground_pressure(7678.3, 28.1, 64, 1.08)):.4f}")
    4.6111
    """
    return (
        np.asarray(tire_load, dtype=float)
        / (np.asarray(width, dtype=float) * np.asarray(diameter, dtype=float))
        * np.asarray(slash_factor_, dtype=float)
    )


def rut_per_pass(
    cone_index: ArrayLike, ground_pressure: ArrayLike, length: ArrayLike
) -> FloatArray:
    """Rut depth of one pass ``z = 4.61·D/(BCI/NGP)^(13/5)`` [in] (Wronski and Humphreys 1994).

    cone_index : BCI [psi]; ground_pressure : NGP (wheels) or EGP·SF (tracks) [psi];
    length : D, the tire diameter [in] or 150 cm for tracks [in].

    >>> print(f"{float(rut_per_pass(100, 4.6111, 64)):.5f}")
    0.09903
    """
    ratio = np.asarray(cone_index, dtype=float) / np.asarray(ground_pressure, dtype=float)
    return RUT_COEFFICIENT * np.asarray(length, dtype=float) / ratio**RUT_EXPONENT


def track_mean_maximum_pressure(
    gross_weight: ArrayLike,
    wheels_per_side: ArrayLike,
    track_width: ArrayLike,
    track_pitch: ArrayLike,
    wheel_diameter: ArrayLike,
) -> FloatArray:
    """Rowland's mean maximum pressure ``MMP = 1.26·GCW/(2·NW·b·sqrt(p·d))`` [psi] (B-19).

    gross_weight : GCW of the pass [lb]; wheels_per_side : NW; track_width : b [in];
    track_pitch : p = shoe area / b [in]; wheel_diameter : d [in].
    """
    return (
        1.26
        * np.asarray(gross_weight, dtype=float)
        / (
            2.0
            * np.asarray(wheels_per_side, dtype=float)
            * np.asarray(track_width, dtype=float)
            * np.sqrt(
                np.asarray(track_pitch, dtype=float) * np.asarray(wheel_diameter, dtype=float)
            )
        )
    )


def track_nominal_ground_pressure(
    gross_weight: ArrayLike, track_width: ArrayLike, track_length: ArrayLike
) -> FloatArray:
    """Nominal ground pressure of a track pass ``NGP = (GCW/2)/(b·L)`` [psi] (B-18)."""
    return (np.asarray(gross_weight, dtype=float) / 2.0) / (
        np.asarray(track_width, dtype=float) * np.asarray(track_length, dtype=float)
    )


def track_effective_ground_pressure(nominal: ArrayLike, mean_maximum: ArrayLike) -> FloatArray:
    """Effective ground pressure ``EGP = 0.8·NGP·(MMP/(2·NGP))^1.23`` [psi] (Wronski and Humphreys)."""
    ngp = np.asarray(nominal, dtype=float)
    return 0.8 * ngp * (np.asarray(mean_maximum, dtype=float) / (2.0 * ngp)) ** 1.23


class RutOutcome(NamedTuple):
    """Round trips before the rut limit, whether 500 trips were not enough, and the end rut [in]."""

    passes: npt.NDArray[np.int64]
    exceeds_limit: npt.NDArray[np.bool_]
    end_depth: FloatArray


def cumulative_rut(
    rut_per_pass_in: ArrayLike, max_rut_depth: ArrayLike, max_round_trips: int = MAX_ROUND_TRIPS
) -> RutOutcome:
    """Round trips until the cumulative rut reaches the limit, in closed form (A-19 to A-21).

    Passes of a round trip, in order, add ``z = sqrt(z² + r_p²)``; after m complete trips
    and the first j+1 passes of the next, ``z² = m·Q + P_j`` with ``Q = Σ r_p²`` and
    ``P_j`` the prefix sum. The limit is reached at the first pass with z ≥ MaxRutDepth;
    ``passes`` counts the complete round trips before it (``Int(pass/n)``). Not reached in
    ``max_round_trips`` trips: ``passes = max_round_trips``, ``exceeds_limit`` true and the
    end rut is z after those trips.

    rut_per_pass_in : rut of each pass of a round trip [in], shape (..., n_passes);
    max_rut_depth : the limit [in], shape (...).

    >>> o = cumulative_rut([[1.0, 1.0]], [2.0])   # z² = 1, 2, 3, 4 → limit on pass 4 (trip 2)
    >>> int(o.passes[0]), bool(o.exceeds_limit[0]), float(o.end_depth[0])
    (1, False, 2.0)
    """
    r2 = np.asarray(rut_per_pass_in, dtype=float) ** 2
    prefix = np.cumsum(r2, axis=-1)  # P_j
    Q = prefix[..., -1:]  # z² added per round trip
    limit2 = np.asarray(max_rut_depth, dtype=float)[..., None] ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        m = np.ceil((limit2 - prefix) / Q)
    # No rut at all (Q = 0) never reaches the limit: one trip past the cap stands for never.
    never = float(max_round_trips + 1)
    m = np.where(np.isfinite(m), np.clip(m, 0.0, never), never)
    # Guard the ceiling against rounding: smallest m with m·Q + P_j >= limit².
    m = np.where((m < never) & (m * Q + prefix < limit2), m + 1, m)
    m = np.where((m > 0) & (m <= never) & ((m - 1) * Q + prefix >= limit2), m - 1, m)
    n = r2.shape[-1]
    pass_index = m * n + np.arange(n)  # 0-based global pass index of reaching the limit
    best = np.argmin(pass_index, axis=-1)
    trips = np.take_along_axis(m, best[..., None], axis=-1)[..., 0]
    reached = trips < max_round_trips
    depth_reached = np.sqrt(
        np.where(reached, trips, 0.0) * Q[..., 0]
        + np.take_along_axis(prefix, best[..., None], axis=-1)[..., 0]
    )
    depth_limit = np.sqrt(max_round_trips * Q[..., 0])
    passes = np.where(reached, trips, max_round_trips).astype(np.int64)
    return RutOutcome(passes, ~reached, np.where(reached, depth_reached, depth_limit))


def rut_curve(rut_per_pass_in: ArrayLike, round_trips: int) -> FloatArray:
    """Rut depth after each of ``round_trips`` round trips, ``sqrt(m·Q)`` for m = 1.. [in].

    >>> rut_curve([3.0, 4.0], 2).tolist()
    [5.0, 7.0710678118654755]
    """
    Q = np.sum(np.asarray(rut_per_pass_in, dtype=float) ** 2, axis=-1)
    m = np.arange(1, round_trips + 1)
    depth = np.multiply.outer(Q, m)
    return np.sqrt(depth, out=depth)  # in place: 10,000 segments × 500 trips is 40 MB


# --------------------------------------------------------------------------- per pass
def wheel_pass_loads(
    front: ArrayLike,
    rear: ArrayLike,
    unloaded_front: ArrayLike,
    unloaded_rear: ArrayLike,
    bogie: bool,
    front_bogie: bool = False,
) -> FloatArray:
    """Tire load of each wheel pass of one round trip [lb] (model-notes §5.3, A-17 to A-19).

    Skidder: front and rear unloaded, then front and rear loaded (axle/2). Forwarder and
    clambunk: front (axle/2) and the two bogie axles (bogie/4), unloaded then loaded; with
    ``front_bogie`` (D-5, eight-wheel machines) the front is two axles of bogie/4 too.
    front, rear, unloaded_front, unloaded_rear : axle loads N1, N2, N5, N6 [lb].
    Returns shape (..., 4), (..., 6) or (..., 8).

    >>> wheel_pass_loads(10000, 20000, 12000, 8000, False).tolist()
    [6000.0, 4000.0, 5000.0, 10000.0]
    >>> wheel_pass_loads(10000, 20000, 12000, 8000, True, front_bogie=True).tolist()
    [3000.0, 3000.0, 2000.0, 2000.0, 2500.0, 2500.0, 5000.0, 5000.0]
    """
    N1, N2 = np.asarray(front, dtype=float), np.asarray(rear, dtype=float)
    N5, N6 = np.asarray(unloaded_front, dtype=float), np.asarray(unloaded_rear, dtype=float)
    if bogie and front_bogie:
        passes = [N5 / 4, N5 / 4, N6 / 4, N6 / 4, N1 / 4, N1 / 4, N2 / 4, N2 / 4]
        return np.stack(passes, axis=-1)
    if bogie:
        return np.stack([N5 / 2, N6 / 4, N6 / 4, N1 / 2, N2 / 4, N2 / 4], axis=-1)
    return np.stack([N5 / 2, N6 / 2, N1 / 2, N2 / 2], axis=-1)


def wheel_rut_per_pass(
    pass_loads: ArrayLike,
    width: ArrayLike,
    diameter: ArrayLike,
    cone_index: ArrayLike,
    slash: ArrayLike,
) -> FloatArray:
    """Rut of each wheel pass [in]: NGP per tire with the slash factor, then Wronski and
    Humphreys (model-notes §5.2–5.4; :func:`wheel_ground_pressure`, :func:`rut_per_pass`).

    pass_loads : tire load of each pass [lb], shape (..., n); width, diameter : tire
    section width and diameter [in]; cone_index [psi]; slash [tons/acre]; shape (...).
    """
    sf = slash_factor(slash)[..., None]
    b = np.asarray(width, dtype=float)[..., None]
    d = np.asarray(diameter, dtype=float)[..., None]
    ngp = wheel_ground_pressure(pass_loads, b, d, sf)
    return rut_per_pass(np.asarray(cone_index, dtype=float)[..., None], ngp, d)


def track_rut_per_pass(
    gross_weight: ArrayLike,
    wheels_per_side: ArrayLike,
    track_width: ArrayLike,
    track_length: ArrayLike,
    shoe_area: ArrayLike,
    wheel_diameter: ArrayLike,
    cone_index: ArrayLike,
    slash: ArrayLike,
) -> FloatArray:
    """Rut of one track pass [in] (model-notes §6, B-18 to B-20; Wronski and Humphreys).

    ``MMP = 1.26·GCW/(2·NW·b·sqrt(pitch·RWDia))`` (pitch = AShoe/b),
    ``NGP = (GCW/2)/(b·L)``, ``EGP = 0.8·NGP·(MMP/(2·NGP))^1.23``,
    ``rut = 4.61·(150/2.54)/(BCI/(EGP·SF))^(13/5)``.

    gross_weight : GCW of the pass's direction [lb]; wheels_per_side : NW (rollers of a
    rigid track, road wheels of a flexible one); track_width : b [in]; track_length : L
    [in]; shoe_area : AShoe [in²]; wheel_diameter : RWDia [in]; cone_index : BCI [psi];
    slash : [tons/acre]. Arrays broadcast.
    """
    b = np.asarray(track_width, dtype=float)
    mmp = track_mean_maximum_pressure(
        gross_weight, wheels_per_side, b, np.asarray(shoe_area, dtype=float) / b, wheel_diameter
    )
    ngp = track_nominal_ground_pressure(gross_weight, b, track_length)
    egp = track_effective_ground_pressure(ngp, mmp)
    return rut_per_pass(cone_index, egp * slash_factor(slash), TRACK_RUT_LENGTH_IN)
