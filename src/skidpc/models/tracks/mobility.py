"""NATO mobility index and vehicle cone index of a tracked skidder.

Sources: SkidPC 2000 (Olsen et al., Oregon State University), Appendix A "Tracked
skidder equations" and the VB6 crawler module (``ComputeVelocity``), as rebuilt in
model-notes Part B (interpretations B-1 to B-35). Mobility index, its factors
and the vehicle cone index are those of the NATO Reference Mobility Model (Rula and
Nuttall 1971, "An analysis of ground mobility models (ANAMOB)"; Haley et al. 1979, NRMM).

Units and broadcasting as in :mod:`skidpc.models.tracks`: weights [lb], lengths [in],
areas [in²], pressures and cone index [psi], power [hp].
"""

from __future__ import annotations

import numpy as np

from ._common import ArrayLike, FloatArray, _f

#: NATO mobility-index factors (``ComputeVelocity``; Rula and Nuttall 1971).
#: weight factor by GCW [kips] (strictly above the bound), highest bound first.
WEIGHT_FACTORS: tuple[tuple[float, float], ...] = ((100.0, 1.8), (70.0, 1.4), (50.0, 1.2))
MOBILITY_FACTORS = {
    "track_factor_divisor_in": 100.0,  # TF = b / 100
    "grouser_high": 1.1,  # GF, grouser height >= 1.5 in
    "grouser_low": 1.0,  # GF, grouser height < 1.5 in
    "grouser_threshold_in": 1.5,
    "engine_low_power": 1.05,  # EF, HPT < 10 hp/ton
    "engine_threshold_hp_per_ton": 10.0,
    "transmission_powershift": 1.0,  # TFX
    "transmission_other": 1.05,
    "bogie_load_divisor": 10.0,  # WLORF = GCW / 10 / NBOGIE / AShoe
    "clearance_divisor_in": 10.0,  # CLF = ClrMin / 10
}

#: Vehicle cone index ``VCI = a + b·MI − c/(MI + d)`` for one pass and 50 passes.
VCI_COEFFICIENTS: dict[str, tuple[float, float, float, float]] = {
    "single": (7.0, 0.2, 39.2, 5.6),
    "multiple": (19.27, 0.43, 125.79, 7.08),
}


def horsepower_per_ton(engine_power: ArrayLike, gross_weight: ArrayLike) -> FloatArray:
    """Flywheel horsepower per short ton of GCW ``HPT = HP/(GCW/2000)`` [hp/ton] (B-11; NRMM).

    >>> float(horsepower_per_ton(80, 20000))
    8.0
    """
    return _f(engine_power) / (_f(gross_weight) / 2000.0)


def weight_factor(gross_weight: ArrayLike) -> FloatArray:
    """NRMM weight factor WF: 1, or 1.2 / 1.4 / 1.8 above 50 / 70 / 100 kips of GCW [-].

    gross_weight : GCW [lb] (bounds strict: ``GCW/1000 > 50``).

    >>> weight_factor([20000, 50000, 50001, 80000, 120000]).tolist()
    [1.0, 1.0, 1.2, 1.4, 1.8]
    """
    kips = _f(gross_weight) / 1000.0
    wf = np.ones_like(kips)
    for bound, factor in reversed(WEIGHT_FACTORS):
        wf = np.where(kips > bound, factor, wf)
    return wf


def track_factor(track_width: ArrayLike) -> FloatArray:
    """NRMM track factor ``TF = b/100`` (b [in]) [-].

    >>> float(track_factor(16))
    0.16
    """
    return _f(track_width) / MOBILITY_FACTORS["track_factor_divisor_in"]


def grouser_factor(grouser_height: ArrayLike) -> FloatArray:
    """NRMM grouser factor GF: 1.1, or 1.0 for grousers lower than 1.5 in [-].

    >>> grouser_factor([1.0, 1.5, 2.0]).tolist()
    [1.0, 1.1, 1.1]
    """
    gh = _f(grouser_height)
    return np.where(
        gh < MOBILITY_FACTORS["grouser_threshold_in"],
        MOBILITY_FACTORS["grouser_low"],
        MOBILITY_FACTORS["grouser_high"],
    )


def engine_factor(hp_per_ton: ArrayLike) -> FloatArray:
    """NRMM engine factor EF: 1.05 below 10 hp/ton of GCW, else 1 [-] (B-11).

    >>> engine_factor([8.0, 10.0]).tolist()
    [1.05, 1.0]
    """
    return np.where(
        _f(hp_per_ton) < MOBILITY_FACTORS["engine_threshold_hp_per_ton"],
        MOBILITY_FACTORS["engine_low_power"],
        1.0,
    )


def transmission_factor(powershift: ArrayLike) -> FloatArray:
    """NRMM transmission factor TFX: 1 with a powershift transmission, else 1.05 [-] (B-33).

    >>> transmission_factor([True, False]).tolist()
    [1.0, 1.05]
    """
    return np.where(
        np.asarray(powershift, dtype=bool),
        MOBILITY_FACTORS["transmission_powershift"],
        MOBILITY_FACTORS["transmission_other"],
    )


def bogie_load_factor(
    gross_weight: ArrayLike, wheels: ArrayLike, shoe_area: ArrayLike
) -> FloatArray:
    """NRMM bogie load factor ``WLORF = GCW/10/NBOGIE/AShoe`` [-].

    gross_weight : GCW [lb]; wheels : NBOGIE, track wheels of both sides; shoe_area : AShoe [in²].

    >>> float(bogie_load_factor(21600, 16, 108))
    1.25
    """
    return _f(gross_weight) / MOBILITY_FACTORS["bogie_load_divisor"] / _f(wheels) / _f(shoe_area)


def clearance_factor(min_clearance: ArrayLike) -> FloatArray:
    """NRMM clearance factor ``CLF = ClrMin/10`` (ClrMin [in]) [-].

    >>> float(clearance_factor(13))
    1.3
    """
    return _f(min_clearance) / MOBILITY_FACTORS["clearance_divisor_in"]


def mobility_index(
    average_pressure: ArrayLike,
    weight_factor_: ArrayLike,
    track_factor_: ArrayLike,
    grouser_factor_: ArrayLike,
    bogie_load_factor_: ArrayLike,
    clearance_factor_: ArrayLike,
    engine_factor_: ArrayLike,
    transmission_factor_: ArrayLike,
) -> FloatArray:
    """NRMM mobility index of a tracked vehicle (Rula and Nuttall 1971), SkidPC 2000.

    .. math:: MI = (CPAVG\\cdot WF/TF/GF + WLORF - CLF)\\cdot EF \\cdot TFX

    average_pressure : CPAVG [psi]; the factors as :func:`weight_factor`,
    :func:`track_factor`, :func:`grouser_factor`, :func:`bogie_load_factor`,
    :func:`clearance_factor`, :func:`engine_factor`, :func:`transmission_factor` [-].

    >>> round(float(mobility_index(8.0, 1.0, 0.16, 1.1, 1.25, 1.3, 1.0, 1.0)), 6)
    45.404545
    """
    return (
        _f(average_pressure) * _f(weight_factor_) / _f(track_factor_) / _f(grouser_factor_)
        + _f(bogie_load_factor_)
        - _f(clearance_factor_)
    ) * (_f(engine_factor_) * _f(transmission_factor_))


def vehicle_cone_index(mobility_index_: ArrayLike, multiple: ArrayLike = False) -> FloatArray:
    """NRMM vehicle cone index of fine-grained soil [psi] for 1 pass or 50 passes.

    ``VCI1 = 7 + 0.2·MI − 39.2/(MI + 5.6)``; ``VCI50 = 19.27 + 0.43·MI − 125.79/(MI + 7.08)``.

    mobility_index_ : MI [-]; multiple : True for 50 passes (traffic "multiple").

    >>> round(float(vehicle_cone_index(44.4)), 6), round(float(vehicle_cone_index(44.4, True)), 6)
    (15.096, 35.918527)
    """
    mi = _f(mobility_index_)
    a1, b1, c1, d1 = VCI_COEFFICIENTS["single"]
    a5, b5, c5, d5 = VCI_COEFFICIENTS["multiple"]
    return np.where(
        np.asarray(multiple, dtype=bool),
        a5 + b5 * mi - c5 / (mi + d5),
        a1 + b1 * mi - c1 / (mi + d1),
    )
