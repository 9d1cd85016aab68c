"""Bogie tracks of a forwarder or clambunk skidder: each side's track as one wheel.

Source: extensions.md C-5 (the thesis's option (b) for bogie tracks): Part A's b·d is not
a footprint; a tire of diameter d touches the ground over ``l_c = 2·sqrt(d·δ − δ²)``, so a
real footprint A stands, in the model's b·d terms, for ``A·d/l_c``. The footprint basis is
an assumption of skidpc's (extensions.md C-5). Lengths in in, loads in lb, pressures in
psi; the load of one side is N2·0.5 (N6·0.5 unloaded).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]


def _f(x: ArrayLike) -> FloatArray:
    return np.asarray(x, dtype=float)


def section_height(diameter: ArrayLike, rim_diameter: ArrayLike) -> FloatArray:
    """Tire section height ``h = (D1 − RimDiameter)/2`` [in] (extensions.md C-1).

    diameter : D1 [in]; rim_diameter : [in].

    >>> float(section_height(64, 26))
    19.0
    """
    return (_f(diameter) - _f(rim_diameter)) / 2.0


def tire_contact_length(
    diameter: ArrayLike, deflection_ratio: ArrayLike, rim_diameter: ArrayLike
) -> FloatArray:
    """Length of a tire's contact with the ground ``l_c = 2·sqrt(d·δ − δ²)`` [in] (C-5).

    δ = deflection_ratio·h, h = (D1 − RimDiameter)/2 (:func:`section_height`): the chord
    of a circle of diameter d at depth δ, an assumption (extensions.md C-5). diameter : d =
    D1 [in]; deflection_ratio : δ/h [-]; rim_diameter : [in].

    d = 64, rim 26, δ/h = 0.2: h = 19, δ = 3.8, l_c = 2·sqrt(243.2 − 14.44) = 2·sqrt(228.76)
    = 2·15.124814 = 30.249628:

    >>> print(f"{float(tire_contact_length(64, 0.2, 26)):.6f}")
    30.249628
    """
    d = _f(diameter)
    delta = _f(deflection_ratio) * section_height(d, rim_diameter)
    return 2.0 * np.sqrt(d * delta - delta**2)


def track_bd(
    width: ArrayLike, contact_length: ArrayLike, diameter: ArrayLike, lc: ArrayLike
) -> FloatArray:
    """The track's footprint in Part A's b·d terms ``BD_track = width·contact_length·D1/l_c``.

    extensions.md C-5 [in²]. width : track width [in]; contact_length : track on the ground
    under one bogie [in]; diameter : D1, the bogie tires' diameter [in]; lc : l_c
    (:func:`tire_contact_length`) [in].

    30·70·64/32 = 134400/32 = 4200:

    >>> float(track_bd(30, 70, 64, 32))
    4200.0
    """
    return _f(width) * _f(contact_length) * _f(diameter) / _f(lc)


def track_equivalent_diameter(bd_track: ArrayLike, width: ArrayLike) -> FloatArray:
    """The d of a track in Brixius's b/d factor ``d = BD_track/width`` [in] (extensions.md C-5).

    bd_track : BD_track [in²] (:func:`track_bd`); width : track width b [in].

    >>> float(track_equivalent_diameter(4200, 30))
    140.0
    """
    return _f(bd_track) / _f(width)


def track_freitag_numeric(
    cone_index: ArrayLike, bd_track: ArrayLike, side_load: ArrayLike
) -> FloatArray:
    """Freitag numeric of one side's track ``C3 = C1·BD_track/(N2·0.5)`` [-] (extensions.md C-5).

    Used for the traction models and the sinkage check S8 of the bogie. cone_index : C1
    [psi]; bd_track : BD_track [in²]; side_load : the load of one side, N2·0.5 (N6·0.5
    unloaded) [lb].

    100·4200/20000 = 21:

    >>> float(track_freitag_numeric(100, 4200, 20000))
    21.0
    """
    return _f(cone_index) * _f(bd_track) / _f(side_load)


def track_contact_stress(
    load: ArrayLike, width: ArrayLike, contact_length: ArrayLike
) -> FloatArray:
    """The track's mean pressure ``contact_stress_rear = N2·0.5/(width·contact_length)`` [psi].

    extensions.md C-5. load : the load of one side, N2·0.5 [lb]; width : track width [in];
    contact_length : track on the ground under one bogie [in].

    21000/(30·70) = 21000/2100 = 10:

    >>> float(track_contact_stress(21000, 30, 70))
    10.0
    """
    return _f(load) / (_f(width) * _f(contact_length))


def track_ground_pressure(
    side_load: ArrayLike, bd_track: ArrayLike, slash_factor_: ArrayLike
) -> FloatArray:
    """Nominal ground pressure of a track pass for the rut model ``NGP = N·0.5/BD_track·SF``.

    extensions.md C-5 [psi], in place of Part A's two bogie passes (one pass per side per
    direction; the rut per pass keeps the tire's 4.61·D1). side_load : N·0.5 [lb];
    bd_track : BD_track [in²]; slash_factor_ : SF (:func:`skidpc.models.rut.slash_factor`).

    21000/4200·1.08 = 5·1.08 = 5.4:

    >>> print(f"{float(track_ground_pressure(21000, 4200, 1.08)):.6f}")
    5.400000
    """
    return _f(side_load) / _f(bd_track) * _f(slash_factor_)
