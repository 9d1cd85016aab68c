"""Monte Carlo over a scenario's distributions: ``skidpc.monte_carlo`` (``skidpc mc``).

Every draw is a full analysis through the array path: the draws of a chunk (2,000 by
default, fewer on a trail of more than 50 segments: at most :data:`CHUNK_CELLS` draws ×
segments) are one sweep (:func:`evaluate_columns`: draws × segments in one evaluation of
the pipeline), so 10,000 draws are five calls, not 10,000 runs. A job is refused before
anything is drawn when draws × segments exceeds :data:`MAX_SEGMENT_EVALUATIONS`
(:func:`check_budget`): memory grows with that product. A draw that breaks a
cross-field rule of the scenario file (e.g. a drawn ``rim_diameter`` not below the tire
diameter) is not analysed: it counts as a failure with code ``invalid_input`` and no
segment. Statistics of the summary and of the segments are over the successful draws
(``ok``, as ``RunResult.ok``); the failure probability is the share of draws that are
not.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from ..json_text import provenance
from ..scenario import Scenario, ScenarioError, errors
from ..scenario.errors import SHORTER_TRAIL, count_problem, count_text, over_the_limit
from ..units import UnitSystem, label, output_factor
from .distributions import UncertainScenario, load_uncertain
from .stats import Stats, _stats_dict

if TYPE_CHECKING:
    import pandas as pd

FloatArray = npt.NDArray[np.float64]
Progress = Callable[[int, int], None]
Source = UncertainScenario | Scenario | str | Path | Mapping[str, Any]

#: Draws per evaluation of the array path (the progress bar moves once per chunk).
CHUNK = 2000
#: Draws × segments of one evaluation of the array path: about 100 MB (wheeled) to 200 MB
#: (tracked) of working arrays. A longer trail is evaluated fewer draws at a time; every
#: draw is evaluated on its own row, so the chunks give the numbers of one evaluation.
CHUNK_CELLS = 100_000
#: Draws × segments of one Monte Carlo (``skidpc.monte_carlo``, ``skidpc mc``): the
#: draws and per-segment results it keeps take about 100 bytes per segment evaluation,
#: so the largest accepted job stays under 1.5 GB (``benchmarks/bench_uncertainty.py``).
MAX_SEGMENT_EVALUATIONS = 5_000_000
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


_PER_M3 = ("production_m3_per_hour", "cost_per_m3")


def summary_order(names: list[str], units: UnitSystem) -> list[str]:
    """The summary fields in the order the tables show them: in SI, production and cost
    per m³ before those per MBF and CCF (as ``skidpc run`` shows them), in US after."""
    if units != "si":
        return list(names)
    rest = [n for n in names if n not in _PER_M3]
    first = next((i for i, n in enumerate(rest) if "mbf" in n or "ccf" in n), len(rest))
    return rest[:first] + [n for n in _PER_M3 if n in names] + rest[first:]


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
    def empty(like: Outcome, n: int) -> Outcome:
        """An outcome of ``n`` rows shaped as ``like``, to :meth:`write` parts into."""

        def blank(a: npt.NDArray[Any]) -> npt.NDArray[Any]:
            return np.empty((n, *a.shape[1:]), dtype=a.dtype)

        return Outcome(
            ok=blank(like.ok),
            error_code=blank(like.error_code),
            error_segment=blank(like.error_segment),
            summary={k: blank(v) for k, v in like.summary.items()},
            rut_passes=None if like.rut_passes is None else blank(like.rut_passes),
            loaded={k: blank(v) for k, v in like.loaded.items()},
            unloaded={k: blank(v) for k, v in like.unloaded.items()},
        )

    def write(self, start: int, part: Outcome) -> None:
        """Put ``part``'s rows at ``start``."""
        rows = slice(start, start + part.size)
        self.ok[rows] = part.ok
        self.error_code[rows] = part.error_code
        self.error_segment[rows] = part.error_segment
        for mine, theirs in (
            (self.summary, part.summary),
            (self.loaded, part.loaded),
            (self.unloaded, part.unloaded),
        ):
            for k, a in theirs.items():
                mine[k][rows] = a
        if self.rut_passes is not None and part.rut_passes is not None:
            self.rut_passes[rows] = part.rut_passes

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


class BudgetError(errors.BudgetError):
    """A Monte Carlo or sensitivity job over :data:`MAX_SEGMENT_EVALUATIONS`."""

    def __init__(self, line: str, evaluations: int, source: str = "monte_carlo"):
        super().__init__(source, line, evaluations, MAX_SEGMENT_EVALUATIONS)


def check_budget(segments: int, draws: int) -> None:
    """Raise :class:`BudgetError` when ``draws`` of ``segments`` exceed
    :data:`MAX_SEGMENT_EVALUATIONS` (a sensitivity analysis: its own
    :func:`~skidpc.uncertainty.sensitivity.check_rows`)."""
    cells = segments * draws
    if cells <= MAX_SEGMENT_EVALUATIONS:
        return
    most = MAX_SEGMENT_EVALUATIONS // max(1, segments)
    line = (
        f"draws: {segments:,} segment{'s' if segments != 1 else ''} × {count_text(draws)} draws "
        f"is {over_the_limit(cells, MAX_SEGMENT_EVALUATIONS)}; "
        f"use fewer draws (at most {most:,} on this trail) or a shorter trail "
        f"{SHORTER_TRAIL}"
    )
    raise BudgetError(line, cells)


def rows_per_evaluation(segments: int, chunk: int = CHUNK) -> int:
    """Draws of one evaluation of the array path: ``chunk``, fewer on a long trail (at
    most :data:`CHUNK_CELLS` draws × segments), at least 1."""
    return max(1, min(chunk, CHUNK_CELLS // max(1, segments)))


def evaluate_columns(
    scenario: Scenario, columns: Mapping[str, npt.ArrayLike], units: UnitSystem | None = None
) -> Outcome:
    """Every row of ``columns`` (path → values in the scenario's units, one length) as a
    variant of ``scenario``, through the array path (as :func:`skidpc.sweep`); refused
    rows get ``invalid_input``. More than :data:`CHUNK_CELLS` rows × segments are
    evaluated in chunks of rows, with the same numbers."""
    cols = {p: np.asarray(c) for p, c in columns.items()}
    n = len(next(iter(cols.values())))
    return _evaluate(
        scenario, cols, units or scenario.units, rows_per_evaluation(len(scenario.segment), n)
    )


def _evaluate(
    scenario: Scenario,
    cols: Mapping[str, npt.NDArray[Any]],
    system: UnitSystem,
    step: int,
    progress: Progress | None = None,
) -> Outcome:
    """The rows of ``cols`` evaluated ``step`` at a time, into one :class:`Outcome`; the
    rows the file format refuses and the columns' locations are found once."""
    from ..api import _locations
    from ..scenario.variants import invalid_variants

    n = len(next(iter(cols.values())))
    invalid = np.asarray(invalid_variants(scenario, cols), dtype=bool)
    where = _locations(scenario, list(cols)) if not invalid.all() else {}
    out: Outcome | None = None
    for start in range(0, n, step):
        rows = slice(start, start + step)
        part = _evaluate_once(
            scenario, {p: c[rows] for p, c in cols.items()}, invalid[rows], where, system
        )
        if n <= step:
            out = part
        else:
            out = Outcome.empty(part, n) if out is None else out
            out.write(start, part)
        if progress is not None:
            progress(min(start + step, n), n)
    assert out is not None
    return out


def _evaluate_once(
    scenario: Scenario,
    cols: Mapping[str, npt.NDArray[Any]],
    invalid: npt.NDArray[np.bool_],
    where: Mapping[str, Any],
    system: UnitSystem,
) -> Outcome:
    """Rows of ``cols`` in one evaluation of the pipeline (``invalid``: those refused,
    ``where``: each column's location and unit kind)."""
    from ..analysis.pipeline import evaluate
    from ..analysis.values import ScenarioValues
    from ..api import SUMMARY_FIELDS, _table, _to_us

    n = len(invalid)
    S = len(scenario.segment)
    rows = np.flatnonzero(~invalid)
    table: dict[str, Any]
    if rows.size:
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
    ``skidpc mc`` (``{"units", "title", "distributions", "mc": {...}}``)."""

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
    #: The scenario's file, when the draws were made from one (the command line's).
    source: str | None = None

    def quantity_units(self) -> dict[str, dict[str, str]]:
        """The unit of every quantity of the JSON's statistics (``mean``, ``sd`` and the
        percentiles are in their quantity's unit): ``summary`` and ``segments``."""
        from ..results import Summary, WheeledDirection, units_table
        from ..units import PLAIN_UNITS

        segments = {
            f"{direction}.{name}": unit
            for direction in ("loaded", "unloaded")
            for name, unit in units_table(WheeledDirection, DIRECTION_FIELDS, self.units).items()
        }
        segments["rut_passes"] = PLAIN_UNITS["passes"]
        return {"summary": units_table(Summary, self.summary, self.units), "segments": segments}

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
            **provenance(self.quantity_units(), self.source),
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
        exponent = 0
        with np.errstate(all="ignore"):
            if not math.isfinite(float(np.max(x)) - float(np.min(x))):  # the range overflows
                exponent = math.frexp(float(np.max(np.abs(x))))[1]
            counts, edges = np.histogram(np.ldexp(x, -exponent), bins=bins)
            edges = np.clip(np.ldexp(edges, exponent), np.min(x), np.max(x))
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
    loaded = {k: Stats.columns(o.loaded[k][ok]) for k in DIRECTION_FIELDS}
    unloaded = {k: Stats.columns(o.unloaded[k][ok]) for k in DIRECTION_FIELDS}
    rut = None if o.rut_passes is None else Stats.columns(o.rut_passes[ok])
    failing = np.bincount(np.clip(o.error_segment, 0, None), minlength=len(us.segment) + 1)
    out = []
    for j, seg in enumerate(us.segment):
        out.append(
            SegmentStats(
                index=j + 1,
                distance=seg.distance * length,
                slope=seg.slope,
                loaded={k: v[j] for k, v in loaded.items()},
                unloaded={k: v[j] for k, v in unloaded.items()},
                rut_passes=None if rut is None else rut[j],
                failure_probability=float(failing[j + 1] / o.size),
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
    statistics (default: the scenario's); chunk : draws per evaluation of the array path
    (fewer on a trail of more than :data:`CHUNK_CELLS` / ``chunk`` segments);
    progress : called as ``progress(done, draws)`` after each chunk.
    Raises :class:`ScenarioError` when no field is a distribution, and
    :class:`BudgetError` (one line) when draws × segments exceeds
    :data:`MAX_SEGMENT_EVALUATIONS`, before anything is drawn.
    """
    unc = as_uncertain(source)
    if not len(unc.distributions):
        raise ScenarioError(
            "monte_carlo", ["no field is a distribution; nothing to draw (see docs/uncertainty.md)"]
        )
    problems = [p for p in (count_problem(draws, "draws"), count_problem(chunk, "chunk")) if p]
    if problems:
        raise ScenarioError("monte_carlo", problems)
    draws, chunk = int(draws), int(chunk)
    check_budget(len(unc.scenario.segment), draws)
    system: UnitSystem = units or unc.scenario.units
    samples = unc.sample(draws, seed)
    step = rows_per_evaluation(len(unc.scenario.segment), chunk)
    o = _evaluate(unc.scenario, samples, system, step, progress)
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
