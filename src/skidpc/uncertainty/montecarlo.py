"""Monte Carlo over a scenario's distributions (planning.md §2): ``skidpc.monte_carlo``.

Every draw is a full analysis through the array path: the draws of a chunk (2,000 by
default) are one sweep (:func:`evaluate_columns`: draws × segments in one evaluation of
the pipeline), so 10,000 draws are five calls, not 10,000 runs. A draw that breaks a
cross-field rule of the scenario file (e.g. a drawn ``rim_diameter`` not below the tire
diameter) is not analysed: it counts as a failure with code ``invalid_input`` and no
segment. Statistics of the summary and of the segments are over the successful draws
(``ok``, as ``RunResult.ok``); the failure probability is the share of draws that are
not.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from ..scenario import Scenario, ScenarioError
from ..units import UnitSystem, label, output_factor
from .distributions import UncertainScenario, load_uncertain

if TYPE_CHECKING:
    import pandas as pd

FloatArray = npt.NDArray[np.float64]
Progress = Callable[[int, int], None]
Source = UncertainScenario | Scenario | str | Path | Mapping[str, Any]

#: Draws per evaluation of the array path (the progress bar moves once per chunk).
CHUNK = 2000
#: The per-segment quantities of each direction.
DIRECTION_FIELDS = ("speed", "slip")


#: Name and unit of each summary field (mass: the system's), and decimals to show.
SUMMARY_LABELS: dict[str, tuple[str, str, int]] = {
    "turn_weight": ("Turn weight", "mass", 0),
    "turn_time": ("Turn time", "min", 3),
    "production_mbf_per_hour": ("Production", "MBF/hr", 4),
    "production_ccf_per_hour": ("Production", "CCF/hr", 4),
    "cost_per_mbf": ("Cost", "$/MBF", 2),
    "cost_per_ccf": ("Cost", "$/CCF", 2),
    "travel_time": ("Travel time", "min", 3),
    "production_m3_per_hour": ("Production", "m³/hr", 4),
    "cost_per_m3": ("Cost", "$/m³", 2),
}


def summary_label(name: str, units: UnitSystem) -> tuple[str, str, int]:
    """(name, unit, decimals) of a summary field for tables and charts."""
    title, unit, decimals = SUMMARY_LABELS.get(name, (name, "", 4))
    return title, label("mass", units) if unit == "mass" else unit, decimals


@dataclass(frozen=True)
class Outcome:
    """Per-draw results of a batch of draws (output units), as arrays of length n.

    error_code : first error's code (None for a successful draw; ``invalid_input`` for a
    draw the file format refuses); error_segment : its 1-based segment, -1 for none;
    summary : the summary fields (NaN where the run stopped before the summary);
    rut_passes : (n, S) round trips to each segment's rut limit, -1 without a rut table;
    loaded, unloaded : ``speed`` and ``slip`` per (draw, segment), NaN for a refused draw.
    """

    ok: npt.NDArray[np.bool_]
    error_code: npt.NDArray[Any]
    error_segment: npt.NDArray[np.int64]
    summary: dict[str, FloatArray]
    rut_passes: npt.NDArray[np.int64] | None
    loaded: dict[str, FloatArray]
    unloaded: dict[str, FloatArray]

    @property
    def size(self) -> int:
        return int(self.ok.shape[0])

    @staticmethod
    def concat(parts: list[Outcome]) -> Outcome:
        first = parts[0]
        cat = np.concatenate
        return Outcome(
            ok=cat([p.ok for p in parts]),
            error_code=cat([p.error_code for p in parts]),
            error_segment=cat([p.error_segment for p in parts]),
            summary={k: cat([p.summary[k] for p in parts]) for k in first.summary},
            rut_passes=None
            if first.rut_passes is None
            else cat([p.rut_passes for p in parts if p.rut_passes is not None]),
            loaded={k: cat([p.loaded[k] for p in parts]) for k in first.loaded},
            unloaded={k: cat([p.unloaded[k] for p in parts]) for k in first.unloaded},
        )


def _directions(ev: Any, rows: npt.NDArray[np.intp], n: int, units: UnitSystem) -> Any:
    """Speeds and slips of both directions, ``(n, S)``, NaN outside ``rows``."""
    r = ev.segments
    if ev.model.tracked:
        arrays = {
            "loaded": {"speed": r.loaded.speed, "slip": r.loaded.slip},
            "unloaded": {"speed": r.unloaded.speed, "slip": r.unloaded.slip},
        }
    else:
        arrays = {
            "loaded": {"speed": r.speed, "slip": r.slip},
            "unloaded": {"speed": r.unloaded_speed, "slip": r.unloaded_slip},
        }
    speed = output_factor("speed", units)
    out: dict[str, dict[str, FloatArray]] = {}
    for direction, values in arrays.items():
        out[direction] = {}
        for name, a in values.items():
            placed = np.full((n, a.shape[1]), np.nan)
            placed[rows] = np.asarray(a, dtype=float) * (speed if name == "speed" else 1.0)
            out[direction][name] = placed
    return out


def evaluate_columns(
    scenario: Scenario, columns: Mapping[str, npt.ArrayLike], units: UnitSystem | None = None
) -> Outcome:
    """Every row of ``columns`` (path → values in the scenario's units, one length) as a
    variant of ``scenario``, through the array path in one evaluation (as
    :func:`skidpc.sweep`); refused rows get ``invalid_input``."""
    from ..analysis.pipeline import evaluate
    from ..analysis.values import ScenarioValues
    from ..api import SUMMARY_FIELDS, _locations, _table, _to_us
    from ..scenario.variants import invalid_variants

    system: UnitSystem = units or scenario.units
    cols = {p: np.asarray(c) for p, c in columns.items()}
    n = len(next(iter(cols.values())))
    S = len(scenario.segment)
    invalid = np.asarray(invalid_variants(scenario, cols), dtype=bool)
    rows = np.flatnonzero(~invalid)
    table: dict[str, Any]
    if rows.size:
        where = _locations(scenario, list(cols))
        swept = {
            loc: _to_us(cols[p][rows], kind, scenario.units) for p, (loc, kind) in where.items()
        }
        with np.errstate(all="ignore"):
            ev = evaluate(ScenarioValues(scenario.to_us(), swept))
            table = _table(ev, rows, n, system)
            directions = _directions(ev, rows, n, system)
    else:
        table = {
            "ok": np.zeros(n, dtype=bool),
            "error_code": np.full(n, None, dtype=object),
            "error_segment": np.full(n, -1),
            **{name: np.full(n, np.nan) for name in SUMMARY_FIELDS},
        }
        nan = np.full((n, S), np.nan)
        directions = {d: {k: nan for k in DIRECTION_FIELDS} for d in ("loaded", "unloaded")}
    table["error_code"][invalid] = "invalid_input"
    rut = None
    if scenario.wants_rut:
        rut = np.full((n, S), -1, dtype=np.int64)
        for j in range(S):
            if f"rut[{j + 1}].passes" in table:
                rut[:, j] = table[f"rut[{j + 1}].passes"]
    return Outcome(
        ok=np.asarray(table["ok"], dtype=bool),
        error_code=np.asarray(table["error_code"], dtype=object),
        error_segment=np.asarray(table["error_segment"], dtype=np.int64),
        summary={name: np.asarray(table[name], dtype=float) for name in SUMMARY_FIELDS},
        rut_passes=rut,
        loaded=directions["loaded"],
        unloaded=directions["unloaded"],
    )


# --------------------------------------------------------------------------- statistics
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
        """Statistics of the finite values; None when there are none."""
        x = np.asarray(values, dtype=float)
        x = x[np.isfinite(x)]
        if x.size == 0:
            return None
        p5, p50, p95 = np.percentile(x, [5, 50, 95])
        sd = float(np.std(x, ddof=1)) if x.size > 1 else 0.0
        return Stats(float(np.mean(x)), sd, float(p5), float(p50), float(p95), int(x.size))

    def to_dict(self) -> dict[str, float]:
        return {"mean": self.mean, "sd": self.sd, "p5": self.p5, "p50": self.p50, "p95": self.p95}


def _stats_dict(s: Stats | None) -> dict[str, float] | None:
    return None if s is None else s.to_dict()


@dataclass(frozen=True)
class Failure:
    """Draws that stopped with ``code`` at ``segment`` (1-based; None for
    ``invalid_input``): their share of all draws and their number."""

    code: str
    segment: int | None
    probability: float
    count: int

    def to_dict(self) -> dict[str, Any]:
        return {"code": self.code, "segment": self.segment, "probability": self.probability}


@dataclass(frozen=True)
class SegmentStats:
    """One segment's statistics over the successful draws, its central profile (output
    units) and the share of draws whose first failure is on it."""

    index: int
    distance: float
    slope: float
    loaded: dict[str, Stats | None]
    unloaded: dict[str, Stats | None]
    rut_passes: Stats | None
    failure_probability: float

    def to_dict(self) -> dict[str, Any]:
        return {
            "index": self.index,
            "loaded": {k: _stats_dict(v) for k, v in self.loaded.items()},
            "unloaded": {k: _stats_dict(v) for k, v in self.unloaded.items()},
            "rut_passes": _stats_dict(self.rut_passes),
        }


@dataclass(frozen=True)
class MonteCarloResult:
    """The outcome of :func:`monte_carlo` (output units); ``to_dict()`` is the JSON of
    planning.md §2 (``{"units", "title", "distributions", "mc": {...}}``)."""

    units: UnitSystem
    title: str
    draws: int
    seed: int | None
    distributions: Any
    failure_probability: float
    failures: list[Failure]
    summary: dict[str, Stats | None]
    segments: list[SegmentStats]
    samples: dict[str, FloatArray] = field(repr=False)
    outcome: Outcome = field(repr=False)

    def to_dict(self) -> dict[str, Any]:
        mc = {
            "draws": self.draws,
            "seed": self.seed,
            "failure_probability": self.failure_probability,
            "failures": [f.to_dict() for f in self.failures],
            "summary": {k: _stats_dict(v) for k, v in self.summary.items()},
            "segments": [s.to_dict() for s in self.segments],
        }
        return {
            "units": self.units,
            "title": self.title,
            "distributions": self.distributions.to_dict(),
            "mc": mc,
        }

    def to_json(self, indent: int | None = 2) -> str:
        import json

        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)

    def histogram(self, name: str, bins: int = 40) -> dict[str, Any]:
        """A summary field over the successful draws, binned (for a chart): ``edges``
        (bins + 1), ``counts``, the sorted values' cumulative ``shares`` at the right
        edges, and ``p5``, ``p50``, ``p95``; empty lists when no draw succeeded."""
        x = self.outcome.summary[name][self.outcome.ok]
        x = x[np.isfinite(x)]
        stats = self.summary.get(name)
        if x.size == 0 or stats is None:
            return {"edges": [], "counts": [], "shares": [], "p5": None, "p50": None, "p95": None}
        counts, edges = np.histogram(x, bins=bins)
        return {
            "edges": edges.tolist(),
            "counts": counts.tolist(),
            "shares": (np.cumsum(counts) / x.size).tolist(),
            "p5": stats.p5,
            "p50": stats.p50,
            "p95": stats.p95,
        }

    def frame(self) -> pd.DataFrame:
        """One row per draw: the drawn inputs, ``ok``, ``error_code``, ``error_segment``
        and the summary fields (pandas)."""
        import pandas as pd

        o = self.outcome
        data: dict[str, Any] = dict(self.samples)
        data.update(ok=o.ok, error_code=o.error_code, error_segment=o.error_segment)
        data.update(o.summary)
        return pd.DataFrame(data)


def _failures(o: Outcome) -> list[Failure]:
    failed = np.flatnonzero(~o.ok)
    counts = Counter(
        (str(o.error_code[i]), int(o.error_segment[i]) if o.error_segment[i] > 0 else None)
        for i in failed
    )
    out = [Failure(c, s, n / o.size, n) for (c, s), n in counts.items()]
    return sorted(out, key=lambda f: (-f.count, f.code, f.segment or 0))


def _summary(o: Outcome) -> dict[str, Stats | None]:
    """Statistics of the summary fields over the successful draws; a field that no
    successful draw has (``production_m3_per_hour`` of a US result) is left out."""
    out = {k: Stats.of(v[o.ok]) for k, v in o.summary.items()}
    if o.ok.any():
        out = {k: s for k, s in out.items() if s is not None}
    return out


def _segments(sc: Scenario, o: Outcome, units: UnitSystem) -> list[SegmentStats]:
    us = sc.to_us()
    length = output_factor("trail_length", units)
    ok = o.ok
    out = []
    for j, seg in enumerate(us.segment):
        out.append(
            SegmentStats(
                index=j + 1,
                distance=seg.distance * length,
                slope=seg.slope,
                loaded={k: Stats.of(o.loaded[k][ok, j]) for k in DIRECTION_FIELDS},
                unloaded={k: Stats.of(o.unloaded[k][ok, j]) for k in DIRECTION_FIELDS},
                rut_passes=None if o.rut_passes is None else Stats.of(o.rut_passes[ok, j]),
                failure_probability=float(np.mean(o.error_segment == j + 1)),
            )
        )
    return out


def as_uncertain(source: Source) -> UncertainScenario:
    """An :class:`UncertainScenario` of ``source`` (a file, a mapping, a scenario)."""
    if isinstance(source, Scenario):
        from ..scenario.distributions import Distributions

        return UncertainScenario(source, Distributions())
    return load_uncertain(source)


def monte_carlo(
    source: Source,
    draws: int = 1000,
    seed: int | None = 1,
    *,
    units: UnitSystem | None = None,
    chunk: int = CHUNK,
    progress: Progress | None = None,
) -> MonteCarloResult:
    """``draws`` seeded draws of the scenario's distributions, each a full analysis.

    source : an :class:`UncertainScenario` (``skidpc.load_uncertain``,
    ``skidpc.uncertain``) or a file / mapping with distributions; seed : for
    ``numpy.random.default_rng`` (the same seed gives the same numbers); units : of the
    statistics (default: the scenario's); chunk : draws per evaluation of the array path;
    progress : called as ``progress(done, draws)`` after each chunk.
    Raises :class:`ScenarioError` when no field is a distribution.
    """
    unc = as_uncertain(source)
    if not len(unc.distributions):
        raise ScenarioError(
            "monte_carlo", ["no field is a distribution; nothing to draw (see docs/uncertainty.md)"]
        )
    if draws < 1 or chunk < 1:
        raise ValueError("draws and chunk must be at least 1")
    system: UnitSystem = units or unc.scenario.units
    samples = unc.sample(draws, seed)
    parts = []
    for start in range(0, draws, chunk):
        part = {p: a[start : start + chunk] for p, a in samples.items()}
        parts.append(evaluate_columns(unc.scenario, part, system))
        if progress is not None:
            progress(min(start + chunk, draws), draws)
    o = Outcome.concat(parts)
    return MonteCarloResult(
        units=system,
        title=unc.scenario.title,
        draws=draws,
        seed=seed,
        distributions=unc.distributions,
        failure_probability=float(np.mean(~o.ok)),
        failures=_failures(o),
        summary=_summary(o),
        segments=_segments(unc.scenario, o, system),
        samples=samples,
        outcome=o,
    )
