"""Grade, internal, compaction and total resistance of a tracked skidder.

Sources: SkidPC 2000 (Olsen et al., Oregon State University), Appendix A "Tracked
skidder equations" and the VB6 crawler module (``ComputeVelocity``), as rebuilt in
model-notes Part B (interpretations B-1 to B-35); internal and compaction
resistance after the NATO Reference Mobility Model (Rula and Nuttall 1971, "An analysis
of ground mobility models (ANAMOB)"; Haley et al. 1979, NRMM).

Units and broadcasting as in :mod:`skidpc.models.tracks`: forces [lb], speeds [mph],
angles [rad].
"""

from __future__ import annotations

import numpy as np

from ._common import ArrayLike, FloatArray, _f

#: Internal resistance ``RS = GCW/2000·(base + per_mph·V)`` [lb], first pass at 4 mph (B-12).
INTERNAL_RESISTANCE = {"base": 30.0, "per_mph": 0.9, "first_pass_mph": 4.0}


def grade_resistance(weight: ArrayLike, slope_rad: ArrayLike) -> FloatArray:
    """Grade resistance of the machine ``FGRADE = CrawlerW·sin T`` [lb] (SkidPC 2000).

    >>> round(float(grade_resistance(17500, np.arctan(0.1))), 4)
    1741.3151
    """
    return _f(weight) * np.sin(_f(slope_rad))


def internal_resistance(gross_weight: ArrayLike, speed_mph: ArrayLike) -> FloatArray:
    """Internal (track friction) resistance ``RS = GCW/2000·(30 + 0.9·V)`` [lb] (NRMM).

    gross_weight : GCW [lb]; speed_mph : V [mph] (4 mph on the first pass, then VT; B-12).

    >>> float(internal_resistance(20000, 4.0))
    336.0
    """
    r = INTERNAL_RESISTANCE
    return (_f(gross_weight) / 2000.0) * (r["base"] + r["per_mph"] * _f(speed_mph))


def compaction_resistance(
    motion_resistance_coefficient: ArrayLike,
    gross_weight: ArrayLike,
    internal_resistance_: ArrayLike,
    factor: ArrayLike = 1.0,
    surface_factor: ArrayLike = 1.0,
) -> FloatArray:
    """Compaction (soil) resistance ``CR = SURFF·(RTOWPB·GCW − RS)·CRINC`` [lb] (NRMM; SkidPC).

    motion_resistance_coefficient : RTOWPB [-]; gross_weight : GCW [lb];
    internal_resistance_ : RS [lb]; factor : CRINC, the compaction resistance factor [-];
    surface_factor : SURFF, surface roughness (1) [-].

    >>> float(compaction_resistance(0.1, 20000, 336.0))
    1664.0
    """
    return (
        _f(surface_factor)
        * (_f(motion_resistance_coefficient) * _f(gross_weight) - _f(internal_resistance_))
        * _f(factor)
    )


def total_resistance(compaction: ArrayLike, grade: ArrayLike, tangential: ArrayLike) -> FloatArray:
    """Resistance the drawbar pull must overcome ``RESIST = max(CR + FGRADE + P2, 0)`` [lb].

    >>> float(total_resistance(1000, -3000, 500))
    0.0
    """
    return np.maximum(_f(compaction) + _f(grade) + _f(tangential), 0.0)
