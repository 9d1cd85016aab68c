"""The statistics of a Monte Carlo's draws: mean, standard deviation and percentiles of
the finite values, computed even for values near the largest float
(:class:`Stats`, as :func:`skidpc.uncertainty.monte_carlo` reports them)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Stats:
    """Mean, standard deviation (n − 1) and the 5th, 50th and 95th percentiles."""

    mean: float
    sd: float
    p5: float
    p50: float
    p95: float
    count: int

    @staticmethod
    def of(values: npt.ArrayLike) -> Stats | None:
        """Statistics of the finite values; None when there are none (or when a statistic
        is beyond the largest float even computed on scaled values)."""
        x = np.asarray(values, dtype=float)
        x = x[np.isfinite(x)]
        if x.size == 0:
            return None
        return _stats_of(x) or _scaled(x)

    @staticmethod
    def columns(values: npt.ArrayLike) -> list[Stats | None]:
        """:meth:`of` of every column of ``values`` (rows × columns), the same numbers,
        computed together for the columns whose values are all finite."""
        a = np.asarray(values, dtype=float)
        out: list[Stats | None] = [None] * a.shape[1]
        finite = np.isfinite(a).all(axis=0) if a.shape[0] else np.zeros(a.shape[1], bool)
        together = np.flatnonzero(finite)
        if together.size:
            t = np.ascontiguousarray(a[:, together].T)  # each column's values contiguous
            with np.errstate(all="ignore"):
                mean = np.mean(t, axis=1)
                sd = np.std(t, axis=1, ddof=1) if t.shape[1] > 1 else np.zeros(together.size)
                p5, p50, p95 = np.percentile(t, [5, 50, 95], axis=1)
            for k, j in enumerate(together.tolist()):
                out[j] = _finite(
                    (float(mean[k]), float(sd[k]), float(p5[k]), float(p50[k]), float(p95[k])),
                    int(t.shape[1]),
                )
        for j in range(a.shape[1]):
            if out[j] is None:
                out[j] = Stats.of(a[:, j])
        return out

    def to_dict(self) -> dict[str, float]:
        return {"mean": self.mean, "sd": self.sd, "p5": self.p5, "p50": self.p50, "p95": self.p95}


def _stats_of(x: FloatArray) -> Stats | None:
    """Statistics of finite values; None when one overflows."""
    with np.errstate(all="ignore"):
        p5, p50, p95 = np.percentile(x, [5, 50, 95])
        sd = float(np.std(x, ddof=1)) if x.size > 1 else 0.0
        mean = float(np.mean(x))
    return _finite((mean, sd, float(p5), float(p50), float(p95)), int(x.size))


def _finite(row: tuple[float, float, float, float, float], count: int) -> Stats | None:
    """Stats of (mean, sd, p5, p50, p95), None unless all are finite."""
    if not all(math.isfinite(v) for v in row):
        return None
    mean, sd, p5, p50, p95 = row
    return Stats(mean=mean, sd=sd, p5=p5, p50=p50, p95=p95, count=count)


def _scaled(x: FloatArray) -> Stats | None:
    """Statistics of values whose mean, sd or percentiles overflow (values near the
    largest float): computed on the values scaled by a power of 2, then scaled back;
    None when a statistic is still beyond the largest float."""
    exponent = math.frexp(float(np.max(np.abs(x))))[1]
    s = _stats_of(np.ldexp(x, -exponent))
    if s is None:
        return None
    with np.errstate(all="ignore"):
        mean, sd, p5, p50, p95 = (
            float(np.ldexp(v, exponent)) for v in (s.mean, s.sd, s.p5, s.p50, s.p95)
        )
    return _finite((mean, sd, p5, p50, p95), s.count)


def _stats_dict(s: Stats | None) -> dict[str, float] | None:
    return None if s is None else s.to_dict()
