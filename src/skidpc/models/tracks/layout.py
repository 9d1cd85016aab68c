"""Track layout of a tracked skidder (crawler): reaction points and their areas.

Sources: SkidPC 2000 (Olsen et al., Oregon State University), Appendix A "Tracked
skidder equations" and the VB6 crawler module (``CrawlerAnalysis``,
``PressureDistribution``), as rebuilt in model-notes Part B (interpretations B-1 to
B-35). The points carry the Bekker (1969) reactions of :mod:`.reactions`.

Units and broadcasting as in :mod:`skidpc.models.tracks`: lengths [in], areas [in²].
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from .._arrays import select
from ._common import ArrayLike, FloatArray, _f

#: Track layout constants (``CrawlerAnalysis``): a rigid track has rollers plus the
#: sprocket and idler (NBOGIE = 2·rollers + 4) and a wheel diameter RDIA = 0.346·L.
TRACK_LAYOUT = {"rigid_extra_wheels": 4, "rigid_wheel_diameter_ratio": 0.346}


class TrackLayout(NamedTuple):
    """Reaction points of the tracks (both tracks together).

    positions : XX, distance of each reaction point from the front of the track [in],
        shape (..., points); column 0 is the front end and the last column the rear end.
        Machines with fewer points (in an array of machines) are padded just before the
        rear end with points at L of zero area.
    areas : AINC, area assigned to each point, both tracks [in²] (ΣAINC = 2·b·L).
    wheels : NBOGIE, number of track wheels of the machine (both sides) [-].
    points : BCK, number of reaction points on one track [-].
    """

    positions: FloatArray
    areas: FloatArray
    wheels: FloatArray
    points: npt.NDArray[np.intp]


def _points(
    L: FloatArray,
    b: FloatArray,
    sproc: FloatArray,
    roll: FloatArray,
    segs: FloatArray,
    bck: npt.NDArray[np.intp],
    bmax: int,
) -> tuple[FloatArray, FloatArray]:
    """Positions XX and areas AINC of :func:`track_layout`, one row a machine, ``bmax`` columns.

    L, b, sproc, roll, segs, bck : L, b, SPROC, ROLL, SEGS and BCK of each machine, shape
    (machines,); a machine with fewer points than ``bmax`` gets padding columns at L of
    zero area just before its rear end.
    """
    col = np.arange(bmax)[None, :]
    Bk = bck[:, None]
    # 1-based point number of each column; padding columns get 0
    i = np.where(col < Bk - 1, col + 1, 0)
    i = np.where(col == bmax - 1, Bk, i)
    Lc, bc, sp, ro, sg = L[:, None], b[:, None], sproc[:, None], roll[:, None], segs[:, None]
    pad = i == 0
    with np.errstate(invalid="ignore", divide="ignore"):
        # SEGS >= 3
        x3 = select(
            [i == 1, i == 2, i == Bk - 1, i == Bk],
            [0.0 * Lc, sp + 0.0 * Lc, Lc - sp, Lc],
            sp + ro * (i - 2),
        )
        a3 = select(
            [(i == 1) | (i == Bk), (i == 2) | (i == Bk - 1)],
            [(sp / 2.0) * bc * 2.0, (sp + ro) * bc],
            bc * ro * 2.0,
        )
        # SEGS == 2
        x2 = select([i == 1, i == 2], [0.0 * Lc, Lc / 2.0], Lc)
        a2 = np.where(i == 2, Lc * bc, Lc * bc / 2.0)
        # SEGS <= 1
        x1 = np.where(i == 1, 0.0 * Lc, Lc)
        a1 = Lc * bc
        positions = select([sg >= 3, sg >= 2], [x3, x2], x1)
        areas = select([sg >= 3, sg >= 2], [a3, a2], a1 + 0.0 * x1)
    positions = np.where(pad, Lc, positions)
    areas = np.where(pad, 0.0, areas)
    return positions, areas


def track_layout(
    track_length: ArrayLike,
    track_width: ArrayLike,
    track_rollers: ArrayLike = 0,
    road_wheels: ArrayLike = 0,
    flexible: ArrayLike = False,
) -> TrackLayout:
    """Reaction points and their areas, SkidPC 2000 ``CrawlerAnalysis``/``PressureDistribution``.

    Rigid track (B-1): ``NBOGIE = 2·rollers + 4``, ``RDIA = 0.346·L``; flexible:
    ``NBOGIE = 2·road_wheels``, ``RDIA = 2·L/NBOGIE``. ``SEGS = NBOGIE/2 − 1``,
    ``BCK = SEGS + 1`` (at least 2, B-24). For ``SEGS >= 3``:

    .. math::
        SPROC = RDIA/2 + (L - RDIA)/(SEGS - 1)/2,\\quad ROLL = (L - 2 SPROC)/(SEGS - 2)

    ``XX = 0, SPROC, SPROC + ROLL·(i − 2) …, L − SPROC, L`` and
    ``AINC = SPROC·b, (SPROC + ROLL)·b, 2·b·ROLL …, (SPROC + ROLL)·b, SPROC·b``;
    ``SEGS = 2``: ``XX = (0, L/2, L)``, ``AINC = (Lb/2, Lb, Lb/2)``; ``SEGS <= 1``:
    ``XX = (0, L)``, ``AINC = (Lb, Lb)``.

    Parameters
    ----------
    track_length : L, length of track on the ground [in]
    track_width : b, shoe width [in]
    track_rollers : NTrackWheels, rollers per side (rigid track) [-]
    road_wheels : NRoadWheels, road wheels per side (flexible track) [-]
    flexible : True for a flexible track

    Examples
    --------
    Model-notes §2, machine A (L 86 in, b 16 in, 6 rollers):

    >>> lay = track_layout(86, 16, 6)
    >>> int(lay.wheels), int(lay.points)
    (16, 8)
    >>> lay.positions.round(3).tolist()
    [0.0, 19.565, 28.939, 38.313, 47.687, 57.061, 66.435, 86.0]
    >>> lay.areas.round(3).tolist()
    [313.04, 463.024, 299.968, 299.968, 299.968, 299.968, 463.024, 313.04]
    """
    L, b, nr, nw, flex = np.broadcast_arrays(
        _f(track_length), _f(track_width), _f(track_rollers), _f(road_wheels), _f(flexible)
    )
    shape = L.shape
    L, b, nr, nw = (np.ravel(v) for v in (L, b, nr, nw))
    flex = np.ravel(flex) != 0
    extra = TRACK_LAYOUT["rigid_extra_wheels"]
    nbogie = np.where(flex, 2.0 * nw, 2.0 * nr + extra)
    with np.errstate(divide="ignore", invalid="ignore"):
        rdia = np.where(flex, 2.0 * L / nbogie, TRACK_LAYOUT["rigid_wheel_diameter_ratio"] * L)
        segs = nbogie / 2.0 - 1.0
        bck = np.maximum(segs + 1.0, 2.0).astype(np.intp)
        bmax = int(bck.max()) if bck.size else 2
        sproc = rdia / 2.0 + (L - rdia) / (segs - 1.0) / 2.0
        roll = (L - sproc * 2.0) / (segs - 2.0)
    positions, areas = _points(L, b, sproc, roll, segs, bck, bmax)
    return TrackLayout(
        positions.reshape((*shape, bmax)),
        areas.reshape((*shape, bmax)),
        nbogie.reshape(shape),
        bck.reshape(shape),
    )
