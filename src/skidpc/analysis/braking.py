"""The braking analysis of a wheeled machine over every segment (extensions.md C-2).

Orchestration of :mod:`skidpc.models.braking` for both directions of travel: the holding
check, the deceleration with the braking load transfer, the stopping-distance speed, the
brake-capacity speed and the governing speed limit. US units (lb, ft/s², ft/min inside;
speeds returned in mph).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt

from ..models import braking, traction, traction_models

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
MPH = traction.FT_PER_MIN_PER_MPH
#: (front, rear) braked for the codes of ``braked`` (0 all, 1 rear, 2 front).
BRAKED_CODES = ("all", "rear", "front")


class Braking(NamedTuple):
    """One direction's braking results per segment (US units; speeds in mph)."""

    speed: FloatArray  # min(V, v_stop, v_cap), mph
    limit: FloatArray  # code of the governing limit (index into braking.SPEED_LIMITS)
    deceleration: FloatArray  # a, ft/s²
    stopping_speed: FloatArray  # v_stop, mph
    capacity_speed: FloatArray  # v_cap, mph (+inf: no limit)
    free_rolling_force: FloatArray  # F_free, lb
    hitch_force: FloatArray  # P2 − TurnWt·a/g while braking, lb (loaded; NaN unloaded)
    stopping_short: FloatArray  # 1 where v_stop < MinSpeed (stopping_speed_below_min)
    cannot_hold: FloatArray  # 1: brakes cannot hold (F_hold ≤ 0, or a ≤ 0)
    rear_lifts: FloatArray  # 1: braking would lift the rear axle


def _coefficients(axles: Any, a: dict[str, FloatArray], method: str) -> tuple[Any, ...]:
    """(μ_front, μ_rear, MR_front(0), MR_rear(0)): the braked axles' adhesion (given, or
    the soil's limit μ0 — an assumption, C-2) and the rolling axles' resistance."""

    def mu0(numeric: FloatArray, bd: tuple[Any, Any]) -> FloatArray:
        return traction_models.soil_traction_limit(
            method, numeric, deflection_ratio=a["deflection_ratio"], width=bd[0], diameter=bd[1]
        )

    given = ~np.isnan(a["adhesion"])
    mu_f = np.where(given, a["adhesion"], mu0(axles.front_numeric, axles.front_bd))
    mu_r = np.where(given, a["adhesion"], mu0(axles.rear_numeric, axles.rear_bd))
    mr_f, mr_r = axles.resistance(0.0)
    return mu_f, mu_r, mr_f, mr_r


def direction(
    a: dict[str, FloatArray],
    method: str,
    axles: Any,
    loaded: bool,
    tangential: FloatArray,
    theta: FloatArray,
    power_speed: FloatArray,
    capped_speed: FloatArray,
) -> Braking:
    """Braking of one direction: ``axles`` its traction terms, ``theta`` its slope angle,
    ``power_speed`` and ``capped_speed`` Part A's V before and after the max_speed cap
    [ft/min]."""
    Wm = a["weight"] + 2 * a["ballast_per_front_wheel"]
    Wt = a["turn_weight"] if loaded else np.zeros_like(Wm)
    front_braked = a["braked"] != BRAKED_CODES.index("rear")
    rear_braked = a["braked"] != BRAKED_CODES.index("front")
    mu_f, mu_r, mr_f, mr_r = _coefficients(axles, a, method)
    Nf, Nr = axles.front, axles.rear
    hold = braking.holding_force(
        Nf,
        Nr,
        mu_f,
        mu_r,
        tangential,
        Wm,
        theta,
        front_braked=front_braked,
        rear_braked=rear_braked,
    )
    K = braking.load_transfer_factor(Wm, a["cg_height"], a["wheelbase"], Wt, a["hitch_height"])
    e_f = braking.braking_coefficient(front_braked, mu_f, mr_f)
    e_r = braking.braking_coefficient(rear_braked, mu_r, mr_r)
    F0 = braking.braking_force(e_f, e_r, Nf, Nr, tangential, Wm, theta)
    with np.errstate(invalid="ignore", divide="ignore"):
        decel = braking.braking_deceleration(F0, Wm + Wt, e_f, e_r, K)
        lifts = ~(hold <= 0) & braking.rear_axle_lifts(K, decel, Nr)
        cannot_hold = (hold <= 0) | (~lifts & braking.brakes_cannot_hold(hold, decel))
        v_stop = braking.stopping_speed(decel, a["reaction_time"], a["stopping_distance"])
        free = braking.free_rolling_force(Nf, Nr, mr_f, mr_r, tangential, Wm, theta)
        power = np.where(np.isnan(a["brake_power"]), 0.0, a["brake_power"])
        v_cap = np.where(
            np.isnan(a["brake_power"]), np.inf, braking.brake_capacity_speed(power, free)
        )
        speed = braking.braked_speed(capped_speed, v_stop, v_cap)
        limit = braking.governing_speed_limit(power_speed, a["max_speed"] * MPH, v_stop, v_cap)
        hitch = braking.braking_hitch_force(tangential, Wt, decel) if loaded else np.nan * Wm
        short = v_stop < a["min_speed"] * MPH
    return Braking(
        speed / MPH,
        limit.astype(float),
        decel,
        v_stop / MPH,
        v_cap / MPH,
        free,
        hitch,
        short.astype(float),
        cannot_hold.astype(float),
        lifts.astype(float),
    )


def directions(
    a: dict[str, FloatArray],
    method: str,
    out: Any,
    back: Any,
    tangential: FloatArray,
    T: FloatArray,
    speeds: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
) -> tuple[Braking, Braking, list[BoolArray]]:
    """Both directions (loaded θ = T with P2, unloaded θ = −T without logs) and the four
    failure masks in check order: cannot hold loaded, rear lifts loaded, the same unloaded.

    speeds : (loaded V before the cap, loaded V after it, unloaded before, after) [ft/min].
    """
    loaded = direction(a, method, out, True, tangential, T, speeds[0], speeds[1])
    unloaded = direction(a, method, back, False, np.zeros_like(T), -T, speeds[2], speeds[3])
    on = ~np.isnan(a["stopping_distance"])
    holds = [
        on & (loaded.cannot_hold != 0),
        on & (loaded.rear_lifts != 0),
        on & (unloaded.cannot_hold != 0),
        on & (unloaded.rear_lifts != 0),
    ]
    return loaded, unloaded, holds
