"""Cutting a profile into segments, and each segment's distance, slope and mean values.

A profile is n points in order along the trail: ``along`` the cumulative slope distance
(m, 0 at the first point), ``h`` the cumulative horizontal distance (m) and ``z`` the
elevation (m). Between two points the ground is taken as a straight line, so any
position is found by linear interpolation. Breaks are positions in ``along`` (m),
starting at 0 and ending at the profile's length. Pure NumPy: arrays in, arrays out.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .geometry import FloatArray


def breaks_by_length(total: float, length: float, min_length: float = 0.0) -> FloatArray:
    """Breaks every ``length`` of slope distance from the start; the last segment is what
    is left, joined to the one before it when shorter than ``min_length``.

    >>> breaks_by_length(250.0, 100.0).tolist()
    [0.0, 100.0, 200.0, 250.0]
    >>> breaks_by_length(210.0, 100.0, min_length=20.0).tolist()
    [0.0, 100.0, 210.0]
    """
    if not length > 0:
        raise ValueError(f"segment length must be > 0, not {length}")
    inner = np.arange(1, int(np.ceil(total / length))) * length
    inner = inner[inner < total]
    if inner.size and total - inner[-1] < min_length:
        inner = inner[:-1]
    return np.concatenate(([0.0], inner, [total]))


def breaks_by_slope(
    along: ArrayLike, h: ArrayLike, z: ArrayLike, slope_break: float, min_length: float
) -> FloatArray:
    """Breaks at points of the profile where the grade changes by more than
    ``slope_break`` percentage points, no segment shorter than ``min_length`` (m).

    Top-down, in the manner of Douglas and Peucker's (1973) line simplification, in the
    (h, z) plane: a piece is split at the point where the grades of its two parts (their
    chords) differ most, among the points that leave both parts at least ``min_length``
    long, when they differ by more than ``slope_break``; then neighbours whose grades
    differ by no more than that are joined, closest grades first. On a V-shaped profile
    the break is the vertex (the two parts' grades differ most there, by the full change).
    """
    s, hh, zz = (np.asarray(a, dtype=float) for a in (along, h, z))
    cuts = {0, s.size - 1}
    stack = [(0, s.size - 1)]
    while stack:
        a, b = stack.pop()
        k = _split_point(s, hh, zz, a, b, min_length)
        if k is not None and abs(_grade(hh, zz, a, k) - _grade(hh, zz, k, b)) > slope_break:
            cuts.add(k)
            stack += [(a, k), (k, b)]
    idx = _join_similar(sorted(cuts), hh, zz, slope_break)
    return np.asarray(s[idx], dtype=float)


def _grade(h: FloatArray, z: FloatArray, a: int, b: int) -> float:
    return float((z[b] - z[a]) / (h[b] - h[a]) * 100.0)


def _split_point(
    s: FloatArray, h: FloatArray, z: FloatArray, a: int, b: int, min_length: float
) -> int | None:
    """The point between ``a`` and ``b`` whose two sides' grades differ most, among those
    leaving both sides at least ``min_length`` long; None when there is none."""
    k = np.arange(a + 1, b)
    k = k[(s[k] - s[a] >= min_length) & (s[b] - s[k] >= min_length)]
    if k.size == 0:
        return None
    left = (z[k] - z[a]) / (h[k] - h[a])
    right = (z[b] - z[k]) / (h[b] - h[k])
    return int(k[np.argmax(np.abs(left - right))])


def _join_similar(idx: list[int], h: FloatArray, z: FloatArray, slope_break: float) -> list[int]:
    while len(idx) > 2:
        grades = [_grade(h, z, idx[i], idx[i + 1]) for i in range(len(idx) - 1)]
        steps = np.abs(np.diff(grades))
        j = int(np.argmin(steps))
        if steps[j] > slope_break:
            break
        del idx[j + 1]  # the cut between segments j and j + 1
    return idx


def segment_values(
    along: ArrayLike,
    h: ArrayLike,
    z: ArrayLike,
    breaks: ArrayLike,
    values: ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray | None]:
    """Per segment between consecutive breaks: its slope distance (m, the length along
    the ground, so the distances sum to the profile's length), its grade (% = rise /
    horizontal × 100 between its ends) and, when ``values`` are given at the points, their
    mean over the segment weighted by length (trapezoids on the piecewise-linear values)."""
    s, hh, zz = (np.asarray(a, dtype=float) for a in (along, h, z))
    br = np.asarray(breaks, dtype=float)
    hb, zb = np.interp(br, s, hh), np.interp(br, s, zz)
    distance = np.diff(br)
    slope = np.diff(zb) / np.diff(hb) * 100.0
    if values is None:
        return distance, slope, None
    grid = np.union1d(s, br)
    v = np.interp(grid, s, np.asarray(values, dtype=float))
    integral = np.concatenate(([0.0], np.cumsum(np.diff(grid) * (v[1:] + v[:-1]) / 2.0)))
    at_breaks = np.interp(br, grid, integral)
    return distance, slope, np.diff(at_breaks) / distance
