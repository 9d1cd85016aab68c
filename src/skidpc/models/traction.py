"""Axle loads, slip and speed of the wheeled SkidPC 2000 modules.

Sources: SkidPC 2000 (Olsen et al.), Appendix A "Rubber-tired skidder" and
"Forwarder / clambunk" equations and the VB6 skidder and forwarder modules, as
rebuilt in model-notes Part A §2–§3 (interpretations A-1 to A-16). Forces in lb,
lengths in in, power in hp, speeds in ft/min (1 mph = 88 ft/min) unless named.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache, cached_property
from typing import Any, NamedTuple, Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from . import tires, traction_models
from .statics import applied_moment

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]
#: ``F(S)``: net force [lb] of every problem at slips ``S`` (one slip per problem).
NetForce = Callable[[FloatArray], FloatArray]

FT_PER_MIN_PER_MPH = 88.0
#: Slip search of SkidPC 2000: start, coarse and fine steps, failure bound.
SLIP_SEARCH = {"start": 0.09000001, "coarse_step": 0.01, "fine_step": 0.001, "limit": 0.55}
#: Breakout force as a multiple of the skid resistance.
BREAKOUT_FACTOR = 1.1


class AxleLoads(NamedTuple):
    """Normal loads on the front axle and on the rear axle or bogie [lb]."""

    front: FloatArray
    rear: FloatArray


def loaded_axle_loads(
    weight: ArrayLike,
    wheelbase: ArrayLike,
    cg_x: ArrayLike,
    cg_height: ArrayLike,
    hitch_x: ArrayLike,
    hitch_height: ArrayLike,
    vertical: ArrayLike,
    tangential: ArrayLike,
    slope_rad: ArrayLike,
    ballast_per_front_wheel: ArrayLike = 0.0,
) -> AxleLoads:
    """Loaded normal axle loads N1, N2 [lb] (SkidPC 2000; model-notes §3.2).

    .. math::
        N_1 = [W(L - X_c)\\cos T - W Y_c \\sin T - P_1 X_p - P_2 Y_p]/L + 2B,\\quad
        N_2 = W\\cos T + P_1 - (N_1 - 2B)

    weight : W, empty machine [lb]; wheelbase : L [in]; cg_x : Xc behind the front axle [in];
    cg_height : Yc [in]; hitch_x : Xp behind the rear axle [in] (negated for a forwarder or
    clambunk, whose load centre is ahead of the bogie centre); hitch_height : Yp [in];
    vertical, tangential : P1, P2 log forces [lb]; slope_rad : T [rad];
    ballast_per_front_wheel : B [lb].

    >>> n = loaded_axle_loads(20000, 120, 48, 40, 20, 60, 5000, 3000, 0.0)
    >>> float(n.front), float(n.rear)
    (9666.666666666666, 15333.333333333334)
    """
    W = np.asarray(weight, dtype=float)
    L = np.asarray(wheelbase, dtype=float)
    T = np.asarray(slope_rad, dtype=float)
    P1 = np.asarray(vertical, dtype=float)
    # N1·L balances the moment of the weight and the log forces about the rear axle:
    # the tracked model's moment about a ground point, the CG Xc − L behind that axle.
    # It is the numerator above with every sign flipped, which is exact in floating point.
    cg_behind_rear = np.asarray(cg_x, dtype=float) - L
    N1 = -applied_moment(W, cg_behind_rear, cg_height, hitch_x, hitch_height, P1, tangential, T) / L
    N2 = W * np.cos(T) + P1 - N1
    return AxleLoads(N1 + 2.0 * np.asarray(ballast_per_front_wheel, dtype=float), N2)


def unloaded_axle_loads(
    weight: ArrayLike,
    wheelbase: ArrayLike,
    cg_x: ArrayLike,
    cg_height: ArrayLike,
    slope_rad: ArrayLike,
    ballast_per_front_wheel: ArrayLike = 0.0,
) -> AxleLoads:
    """Unloaded axle loads N5, N6 on the return trip (slope −T) [lb] (model-notes A-1, A-2).

    ``N5 = (W(L − Xc)cos T − W·Yc·sin(−T))/L + 2B``, ``N6 = W cos T − (N5 − 2B)``;
    arguments as :func:`loaded_axle_loads`, with ``slope_rad`` the loaded-direction angle T.

    >>> n = unloaded_axle_loads(20000, 120, 48, 40, 0.0)
    >>> float(n.front), float(n.rear)
    (12000.0, 8000.0)
    """
    W = np.asarray(weight, dtype=float)
    L = np.asarray(wheelbase, dtype=float)
    T = np.asarray(slope_rad, dtype=float)
    N5 = (
        W * (L - np.asarray(cg_x, dtype=float)) * np.cos(T)
        - W * np.asarray(cg_height, dtype=float) * np.sin(-T)
    ) / L
    N6 = W * np.cos(T) - N5
    return AxleLoads(N5 + 2.0 * np.asarray(ballast_per_front_wheel, dtype=float), N6)


@cache
def slip_grid(start: float = SLIP_SEARCH["start"]) -> tuple[FloatArray, FloatArray]:
    """The slip values SkidPC 2000's search visits, built by its repeated additions.

    start : the slip the search starts from, 0.09000001 in SkidPC 2000; the Brixius and
    Wismer–Luth models start at 0.00000001 (extensions.md C-1), so that their lowest slip
    is 0.00100001 instead of 0.09100001.

    Returns ``(coarse, fine)``: ``coarse[k]`` is the k-th coarse trial
    (0.10000001, 0.11000001, … the last one ≤ 0.55) and ``fine[k, m]`` the m-th fine trial
    after stepping back from ``coarse[k]``: ``coarse[k] − 0.01 + 0.001·(m+1)``, each by
    floating-point addition as the VB loop does (model-notes §3.3).
    """
    s = start
    coarse: list[float] = []
    while True:
        s = s + SLIP_SEARCH["coarse_step"]
        if s > SLIP_SEARCH["limit"]:
            break
        coarse.append(s)
    fine = np.empty((len(coarse), 12))
    for k, c in enumerate(coarse):
        f = c - SLIP_SEARCH["coarse_step"]
        for m in range(fine.shape[1]):
            f = f + SLIP_SEARCH["fine_step"]
            fine[k, m] = f
    return np.array(coarse), fine


def _first_positive(values: FloatArray, net_force: NetForce) -> npt.NDArray[np.intp]:
    """Index of the first column of ``values`` (n, m) where the increasing ``net_force`` > 0.

    Bisection over the columns with a fixed number of steps, every row at once; returns m
    where no column is positive.
    """
    n, m = values.shape
    return _first_positive_rows(lambda mid: values[np.arange(n), mid], n, m, net_force)


def _first_positive_rows(
    trial: Callable[[npt.NDArray[np.intp]], FloatArray], n: int, m: int, net_force: NetForce
) -> npt.NDArray[np.intp]:
    """:func:`_first_positive` of the n rows of m columns whose values at the columns
    ``mid`` (one per row) are ``trial(mid)``: the rows' values are looked up in their
    table, not gathered into an (n, m) array first."""
    lo = np.zeros(n, dtype=np.intp)
    hi = np.full(n, m, dtype=np.intp)
    for _ in range(int(m).bit_length()):
        mid = np.minimum((lo + hi) // 2, m - 1)
        positive = net_force(trial(mid)) > 0
        searching = lo < hi
        hi = np.where(searching & positive, mid, hi)
        lo = np.where(searching & ~positive, mid + 1, lo)
    return lo


class SlipSearch(NamedTuple):
    """Result of :func:`slip_search`: the slip [-] (NaN where it failed) and the failure mask."""

    slip: FloatArray
    failed: BoolArray


#: Grid columns the scan evaluates at a time, in order, stopping when every problem has
#: its first positive point (the slips of a maximum-load grid's problems: 96 % within the
#: first 6 of Brixius's 54 coarse slips, all within 10).
SCAN_BLOCK = 8


def _first_positive_scan(values: FloatArray, net_force: NetForce) -> npt.NDArray[np.intp]:
    """As :func:`_first_positive`, by evaluating the columns in order, :data:`SCAN_BLOCK`
    at a time, each block in one call of ``net_force`` (on the transpose, one row per
    trial), until every problem has its first positive point. For a net force that need
    not increase with the slip (Brixius's, whose 0.5·s/√Bn resistance term makes it fall
    past a peak) it is the literal step-by-step scan of SkidPC's loop; for an increasing one
    it finds what the bisection finds, in fewer evaluations for a few problems."""
    n, m = values.shape
    shared = n > 1 and values.strides[0] == 0  # one grid for every problem (coarse scan)
    found = np.full(n, m, dtype=np.intp)
    for first in range(0, m, SCAN_BLOCK):  # in order, until every problem has its point
        stop = min(m, first + SCAN_BLOCK)
        if shared:
            # The grid as one column, broadcast against the problems inside net_force:
            # its slip-only terms (Brixius's e^(−7.5·s)) are computed once per slip, not
            # once per problem; each element gets the same operations on the same numbers.
            trials = np.broadcast_to(net_force(values[0, first:stop][:, None]), (stop - first, n))
        else:
            trials = net_force(values[:, first:stop].T)
        positive = np.asarray(trials > 0).T
        hit = positive.any(axis=1) & (found == m)
        found[hit] = first + np.argmax(positive[hit], axis=1)
        if not (found == m).any():
            break
    return found


@runtime_checkable
class NarrowableForce(Protocol):
    """A net force whose slip-only terms are computed apart, once per grid slip, and that
    can be narrowed to some of its problems (:class:`~.traction_models.BrixiusAxlesForce`), for
    :func:`_first_positive_narrowing`."""

    size: int

    def slip_terms(self, slip: FloatArray) -> tuple[FloatArray, ...]:
        """The terms of F that depend on the slip alone, elementwise at ``slip``."""
        ...

    def at(self, terms: tuple[Any, ...]) -> FloatArray:
        """F [lb] of every problem, at the slip whose :meth:`slip_terms` are ``terms``
        (scalars: one slip for all; arrays of :attr:`size`: one per problem)."""
        ...

    def take(self, rows: npt.NDArray[np.intp]) -> NarrowableForce:
        """The same force of the problems ``rows`` only."""
        ...


@dataclass(frozen=True, eq=False, repr=False)  # arrays: no == or repr
class Axles:
    """Traction terms of the front axle and the rear axle or bogie in one direction of
    travel (model-notes §3.3, §3.4; extensions.md C-1, C-5); loads NaN where unstable."""

    method: str
    front: FloatArray  # N1 / N5 [lb]
    rear: FloatArray  # N2 / N6 [lb]
    front_numeric: FloatArray  # C2 / C5
    rear_numeric: FloatArray  # C3 / C6
    front_ratio: FloatArray  # load over rated load
    rear_ratio: FloatArray
    front_bd: tuple[FloatArray, FloatArray]  # (b, d) for Brixius's b/d [in]
    rear_bd: tuple[FloatArray, FloatArray]
    deflection_ratio: FloatArray

    def _model(
        self,
        coefficient: Callable[..., FloatArray],
        C: FloatArray,
        S: Any,
        ratio: FloatArray,
        bd: tuple[Any, Any],
    ) -> FloatArray:
        """``coefficient`` (a C-1 function of :mod:`traction_models`) of this method."""
        return coefficient(
            self.method,
            C,
            S,
            ratio,
            deflection_ratio=self.deflection_ratio,
            width=bd[0],
            diameter=bd[1],
        )

    def _gt(self, rear: bool, S: Any) -> FloatArray:
        """Gross traction coefficient of the front (``rear`` False) or rear axle at S."""
        if self.method == "ashmore":  # the terms without the slip computed once
            return tires.gross_thrust_at(self._ashmore_thrust[int(rear)], S)
        if self.method == "brixius":
            return traction_models.brixius_gross_traction(self.mobility[int(rear)], S)
        if rear:
            return self._model(
                traction_models.gross_traction, self.rear_numeric, S, self.rear_ratio, self.rear_bd
            )
        return self._model(
            traction_models.gross_traction, self.front_numeric, S, self.front_ratio, self.front_bd
        )

    @cached_property
    def _ashmore_thrust(self) -> tuple[tuple[Any, Any], tuple[Any, Any]]:
        return (
            tires.gross_thrust_terms(self.front_numeric, self.front_ratio),
            tires.gross_thrust_terms(self.rear_numeric, self.rear_ratio),
        )

    def _mr(self, C: FloatArray, S: Any, ratio: FloatArray, bd: tuple[Any, Any]) -> FloatArray:
        if self.method == "ashmore":
            return tires.motion_resistance_coefficient(C, ratio)
        return self._model(traction_models.motion_resistance, C, S, ratio, bd)

    @cached_property
    def mobility(self) -> tuple[FloatArray, FloatArray]:
        """Brixius's mobility numbers Bn (front, rear) [-], computed once."""
        return (
            traction_models.brixius_mobility_number(
                self.front_numeric, self.deflection_ratio, *self.front_bd
            ),
            traction_models.brixius_mobility_number(
                self.rear_numeric, self.deflection_ratio, *self.rear_bd
            ),
        )

    def net_force(self, demand: FloatArray) -> NetForce:
        """``F(S) = PP(S) − demand`` [lb] for the slip search (Brixius's: its terms without
        the slip computed once, :class:`~.traction_models.BrixiusAxlesForce`)."""
        if self.method == "brixius":
            Bf, Br = self.mobility
            return traction_models.BrixiusAxlesForce.of(self.front, Bf, self.rear, Br, demand)
        return lambda S: self.pull(S) - demand

    def take(self, rows: npt.NDArray[np.intp]) -> Axles:
        """The axles of the problems ``rows``."""
        return Axles(
            self.method,
            self.front[rows],
            self.rear[rows],
            self.front_numeric[rows],
            self.rear_numeric[rows],
            self.front_ratio[rows],
            self.rear_ratio[rows],
            (self.front_bd[0][rows], self.front_bd[1][rows]),
            (self.rear_bd[0][rows], self.rear_bd[1][rows]),
            self.deflection_ratio[rows],
        )

    def resistance(self, S: Any) -> tuple[FloatArray, FloatArray]:
        """Motion resistance coefficients (front, rear) at slip S (Ashmore's do not depend
        on the slip: computed once, for every step of the slip search)."""
        if self.method == "ashmore":
            return self._ashmore_resistance
        if self.method == "brixius":
            Bf, Br = self.mobility
            return (
                traction_models.brixius_motion_resistance(Bf, S),
                traction_models.brixius_motion_resistance(Br, S),
            )
        return (
            self._mr(self.front_numeric, S, self.front_ratio, self.front_bd),
            self._mr(self.rear_numeric, S, self.rear_ratio, self.rear_bd),
        )

    @cached_property
    def _ashmore_resistance(self) -> tuple[FloatArray, FloatArray]:
        return (
            tires.motion_resistance_coefficient(self.front_numeric, self.front_ratio),
            tires.motion_resistance_coefficient(self.rear_numeric, self.rear_ratio),
        )

    def pull(self, S: FloatArray) -> FloatArray:
        """Net traction ``PP`` of both axles at slip S [lb]."""
        Rf, Rr = self.resistance(S)
        front = self.front * (self._gt(False, S) - Rf)
        return front + self.rear * (self._gt(True, S) - Rr)

    def rolling_resistance(self, S: Any) -> FloatArray:
        """``N_front·R_front + N_rear·R_rear`` at slip S [lb]."""
        Rf, Rr = self.resistance(S)
        return self.front * Rf + self.rear * Rr


#: The narrowing scan compacts its working set when at most this share of it still
#: searches (each compaction copies the force's arrays of the problems left; on a
#: clambunk grid's loaded searches 0.5 took 13 % less time than 0.75, compacting after
#: every column twice as long).
COMPACT_SHARE = 0.5


def _first_positive_narrowing(
    table: tuple[FloatArray, ...], rows: npt.NDArray[np.intp] | None, force: NarrowableForce
) -> npt.NDArray[np.intp]:
    """As :func:`_first_positive_scan`, column by column, each column evaluated only for
    the problems that have not found their first positive point (the working set compacted
    as it shrinks): the literal scan's points, in far fewer evaluations.

    table : the grid's slip terms (``force.slip_terms`` of the grid), each (R, m);
    rows : each problem's row of the grid (None: row 0 for every problem, each column's
    terms a scalar).
    """
    m = table[0].shape[1]
    found = np.full(force.size, m, dtype=np.intp)
    where = np.arange(force.size)  # the working set's problems
    searching = np.ones(force.size, dtype=bool)  # of the working set
    for j in range(m):
        terms = tuple(t[0, j] if rows is None else t[rows, j] for t in table)
        positive = force.at(terms) > 0
        found[where[positive & searching]] = j
        searching &= ~positive
        left = np.count_nonzero(searching)
        if left == 0:
            break
        if left <= COMPACT_SHARE * where.size:
            keep = np.flatnonzero(searching)
            where, force, searching = where[keep], force.take(keep), np.ones(left, dtype=bool)
            rows = None if rows is None else rows[keep]
    return found


def _narrowing_search(
    force: NarrowableForce, coarse: FloatArray, fine: FloatArray
) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """The coarse and the fine point of :func:`slip_search`'s scan by
    :func:`_first_positive_narrowing`: k (G where it failed) and each problem's fine m."""
    k = _first_positive_narrowing(force.slip_terms(coarse[None, :]), None, force)
    row = np.minimum(k, coarse.size - 1)
    return k, _first_positive_narrowing(force.slip_terms(fine), row, force)


#: Trial points (problems x grid columns) up to which one evaluation of the whole grid is
#: cheaper than the bisection's few evaluations of one point per problem (NumPy's cost per
#: call dominates small arrays); both give the same first positive point of an increasing F.
SCAN_POINTS = 4096


def slip_search(
    net_force: NetForce, n: int, start: float = SLIP_SEARCH["start"], monotone: bool = True
) -> SlipSearch:
    """SkidPC 2000's slip search, bounded and vectorised (model-notes §3.3, A-5, A-6).

    SkidPC steps the slip from 0.09000001 by 0.01 until the net force F(S) turns
    positive, steps back and climbs again by 0.001, and fails past 0.55. F increases
    with S, so the answer is the first point of the same floating-point grid where
    F > 0; it is found by bisection on the grid (6 + 4 evaluations), or for a few problems
    (up to :data:`SCAN_POINTS` trial points) by one evaluation of the whole grid, which
    gives the same point.

    net_force : ``F(S)``, net force [lb] of the n problems at slips S, elementwise: S has
        shape (n,), or (k, n) for k trial slips of each problem; must increase with S.
    n : number of problems.
    start : first slip of the search (:func:`slip_grid`).
    monotone : F increases with S (SkidPC's Ashmore model, Wismer–Luth); False scans every
        grid point instead of bisecting (Brixius, extensions.md C-1), with the same answer
        as the literal loop: the first grid point where F > 0.

    >>> r = slip_search(lambda s: s - 0.1234, 1)
    >>> print(f"{r.slip[0]:.8f}", bool(r.failed[0]))
    0.12400001 False
    >>> print(f"{slip_search(lambda s: s, 1, start=0.00000001).slip[0]:.8f}")
    0.00100001

    A net force positive only between slips 0.2 and 0.3 (rising, then falling): the scan
    finds its first positive point, where a bisection would see only its falling side.

    >>> window = lambda s: np.where((s > 0.2) & (s < 0.3), 1.0, -1.0)
    >>> print(f"{slip_search(window, 1, monotone=False).slip[0]:.8f}")
    0.20000001
    >>> bool(slip_search(window, 100).failed.all())  # 100 problems: bisected, missed
    True
    """
    coarse, fine = slip_grid(start)
    G, F = coarse.size, fine.shape[1]
    if isinstance(net_force, NarrowableForce):  # the literal scan, problem by problem
        k, m = _narrowing_search(net_force, coarse, fine)
        failed = k >= G
        slip = fine[np.minimum(k, G - 1), np.minimum(m, F - 1)]
        return SlipSearch(np.where(failed, np.nan, slip), failed)
    if monotone and n * F > SCAN_POINTS:  # bisections, each row's trials looked up
        k = _first_positive_rows(lambda mid: coarse[mid], n, G, net_force)
        failed = k >= G
        row = np.minimum(k, G - 1) * F
        flat = fine.ravel()
        m = _first_positive_rows(lambda mid: flat[row + mid], n, F, net_force)
        return SlipSearch(np.where(failed, np.nan, flat[row + np.minimum(m, F - 1)]), failed)

    def first(values: FloatArray) -> npt.NDArray[np.intp]:
        scan = not monotone or values.size <= SCAN_POINTS
        return (_first_positive_scan if scan else _first_positive)(values, net_force)

    k = first(np.broadcast_to(coarse, (n, coarse.size)))
    failed = k >= coarse.size
    fine_rows = fine[np.minimum(k, coarse.size - 1)]
    m = first(fine_rows)
    slip = np.where(failed, np.nan, fine_rows[np.arange(n), np.minimum(m, fine.shape[1] - 1)])
    return SlipSearch(slip, failed)


def travel(
    axles: Axles,
    demand: FloatArray,
    other_resistance: tuple[FloatArray, ...],
    power: tuple[FloatArray, FloatArray],
    rows: npt.NDArray[np.intp] | None = None,
) -> tuple[SlipSearch, FloatArray, BoolArray]:
    """One direction's slip search for net traction ``demand`` [lb] (model-notes §3.3), its
    speed (:func:`travel_speed`) from ``power`` = (axle power h1 [hp], workpace [%]) and
    the resistances, rolling at the slip found then each term of ``other_resistance`` [lb]
    added in order as the seed's formula does [ft/min], and C-1's insufficient_traction
    (the search failed with a non-positive demand, new traction models only).

    rows : only these problems (None: all), the same numbers (elementwise); elsewhere the
    slip and the speed NaN, neither failed nor weak.
    """
    n = demand.size
    if rows is not None and rows.size < n:
        part = travel(
            axles.take(rows),
            demand[rows],
            tuple(t[rows] for t in other_resistance),
            (power[0][rows], power[1][rows]),
        )
        fills = (np.nan, False, np.nan, False)
        values = (part[0].slip, part[0].failed, part[1], part[2])
        full = [
            np.full(n, fill, dtype=np.asarray(v).dtype)
            for v, fill in zip(values, fills, strict=True)
        ]
        for out, v in zip(full, values, strict=True):
            out[rows] = v
        return SlipSearch(full[0], full[1]), full[2], full[3]
    method = axles.method
    start = traction_models.SLIP_SEARCH_START[method]
    monotone = method != "brixius"  # Brixius's net traction falls past a peak slip
    search = slip_search(axles.net_force(demand), n, start, monotone)
    resistance = axles.rolling_resistance(search.slip)
    for term in other_resistance:
        resistance = resistance + term
    speed = travel_speed(power[1], search.slip, power[0], resistance)
    weak = search.failed & (method != "ashmore") & (demand <= 0)
    return search, speed, weak


def last_coarse_slip(start: float = SLIP_SEARCH["start"]) -> float:
    """The last slip the search evaluates before failing (0.54000001), for the C4 message."""
    coarse, _ = slip_grid(start)
    return float(coarse[-1])


def travel_speed(
    workpace: ArrayLike, slip: ArrayLike, axle_power: ArrayLike, resistance: ArrayLike
) -> FloatArray:
    """Travel speed from the axle power ``V = wp/100·(1 − S)·h·33000/R`` [ft/min] (SkidPC 2000).

    workpace : percent of the modelled optimum [%]; slip : S [-]; axle_power : h1 =
    efficiency × flywheel power [hp]; resistance : R, rolling resistance plus logs plus grade
    [lb]. A resistance ≤ 0 gives +inf (the speed cap then applies, A-12).

    >>> float(travel_speed(100, 0.1, 96, 3300))
    864.0
    """
    R = np.asarray(resistance, dtype=float)
    power = (
        np.asarray(workpace, dtype=float)
        / 100.0
        * (1.0 - np.asarray(slip, dtype=float))
        * (np.asarray(axle_power, dtype=float) * 33.0 * 1000.0)
    )
    with np.errstate(divide="ignore"):
        return np.where(R <= 0, np.inf, power / np.where(R <= 0, 1.0, R))


def capped_speed(speed: ArrayLike, max_speed: ArrayLike) -> FloatArray:
    """SkidPC's cap ``If V < 0 Or V > S3 Then V = S3`` [same unit as the arguments]."""
    V = np.asarray(speed, dtype=float)
    S3 = np.asarray(max_speed, dtype=float)
    return np.where((V < 0) | (V > S3), S3, V)
