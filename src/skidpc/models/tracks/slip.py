"""Corrected drawbar-pull coefficient, spin out and slip of a track on fine and coarse soil.

Sources: SkidPC 2000 (Olsen et al., Oregon State University), Appendix A "Tracked
skidder equations" and the VB6 crawler module (``ComputeVelocity``), as rebuilt in
model-notes Part B (interpretations B-1 to B-35). The slip curves are the
NATO Reference Mobility Model's (Rula and Nuttall 1971, "An analysis of ground mobility
models (ANAMOB)"; Haley et al. 1979, NRMM).

Units and broadcasting as in :mod:`skidpc.models.tracks`: forces [lb], pressures [psi];
slips and coefficients are dimensionless.
"""

from __future__ import annotations

import numpy as np

from ._common import ArrayLike, FloatArray, _f
from .traction import _coarse_param, _fine_class, _fine_param

#: Coarse-soil slip curves: rigid ``s0 + s2/(s3 − YX)``; flexible
#: ``YY + sqrt(YY² + q1·YX + q0)`` with ``YY = y1·YX + y0``.
COARSE_SLIP = {
    "rigid": {"s0": -0.0083, "s2": 0.005312, "s3": 0.573},
    "flexible": {"y1": 1.704, "y0": -0.72, "q1": 0.09000001, "q0": 0.008999999},
}
#: Slip accepted by the code: ``SLIPX < lower`` or ``SLIPX >= upper`` fails (model-notes §5).
SLIP_RANGE = (-0.01, 1.0)


def corrected_drawbar_pull_coefficient(
    resistance: ArrayLike, gross_weight: ArrayLike, correction: ArrayLike
) -> FloatArray:
    """Corrected drawbar-pull coefficient ``YX = R/GCW − CF`` (R > 0), else ``−CF`` [-].

    resistance : R = CR + FGRADE + P2 + RS [lb] (not clipped); gross_weight : GCW [lb];
    correction : CF [-] (SkidPC 2000 ``ComputeVelocity``).

    >>> float(corrected_drawbar_pull_coefficient(5000, 20000, 0.05)), float(corrected_drawbar_pull_coefficient(-1, 20000, 0.05))
    (0.2, -0.05)
    """
    R = _f(resistance)
    return np.where(R > 0, R / _f(gross_weight) - _f(correction), -_f(correction) + 0.0 * R)


def spin_out_threshold(
    coarse: ArrayLike, average_pressure: ArrayLike, flexible: ArrayLike = False
) -> FloatArray:
    """YX at which the tracks spin out at 100 % slip [-].

    fine: 0.82 (CPAVG < 4 psi) or 0.71 (B-15); coarse rigid 0.5677; coarse flexible 0.695.

    >>> spin_out_threshold([False, False, True, True], [3.0, 8.0, 8.0, 8.0], [False, False, False, True]).tolist()
    [0.82, 0.71, 0.5677, 0.695]
    """
    fine = _fine_param(_fine_class(average_pressure), "limit")
    return np.where(np.asarray(coarse, dtype=bool), _coarse_param(flexible, "spin_out"), fine)


def slip_fine(corrected_pull: ArrayLike, average_pressure: ArrayLike) -> FloatArray:
    """Track slip on fine-grained soil (NRMM), SkidPC 2000 [-].

    CPAVG < 4: ``0.0257·YX − 0.0161 + 0.01519/(0.8353 − YX)``;
    CPAVG >= 4: ``0.0733·YX − 0.0063 + 0.00734/(0.7177 − YX)``.

    >>> round(float(slip_fine(0.2, 8.0)), 6)          # 0.01466 - 0.0063 + 0.00734/0.5177
    0.022538
    """
    yx = _f(corrected_pull)
    light = _fine_class(average_pressure)
    p = {k: _fine_param(light, k) for k in ("s0", "s1", "s2", "s3")}
    with np.errstate(divide="ignore", invalid="ignore"):
        return p["s1"] * yx + p["s0"] + p["s2"] / (p["s3"] - yx)


def slip_coarse_rigid(corrected_pull: ArrayLike) -> FloatArray:
    """Slip of a rigid track on coarse-grained soil ``−0.0083 + 0.005312/(0.573 − YX)`` [-].

    >>> round(float(slip_coarse_rigid(0.2)), 6)
    0.005941
    """
    c = COARSE_SLIP["rigid"]
    with np.errstate(divide="ignore", invalid="ignore"):
        return c["s0"] + c["s2"] / (c["s3"] - _f(corrected_pull))


def slip_coarse_flexible(corrected_pull: ArrayLike) -> FloatArray:
    """Slip of a flexible track on coarse-grained soil [-].

    ``YY = 1.704·YX − 0.72``, ``SLIPX = YY + sqrt(YY² + 0.09000001·YX + 0.008999999)``.

    >>> round(float(slip_coarse_flexible(0.2)), 6)      # YY = -0.3792; -0.3792 + sqrt(0.170793)
    0.034071
    """
    c = COARSE_SLIP["flexible"]
    yx = _f(corrected_pull)
    yy = c["y1"] * yx + c["y0"]
    with np.errstate(invalid="ignore"):
        return yy + np.sqrt(yy**2 + c["q1"] * yx + c["q0"])


def track_slip(
    corrected_pull: ArrayLike,
    coarse: ArrayLike,
    average_pressure: ArrayLike,
    flexible: ArrayLike = False,
) -> FloatArray:
    """Track slip SLIPX (before ``Abs``) by soil and track type: :func:`slip_fine`,
    :func:`slip_coarse_rigid`, :func:`slip_coarse_flexible` [-]."""
    return np.where(
        np.asarray(coarse, dtype=bool),
        np.where(
            np.asarray(flexible, dtype=bool),
            slip_coarse_flexible(corrected_pull),
            slip_coarse_rigid(corrected_pull),
        ),
        slip_fine(corrected_pull, average_pressure),
    )
