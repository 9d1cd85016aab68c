"""Which input matters: ``skidpc.sensitivity`` (``skidpc sensitivity``).

The inputs are the scenario's distribution fields (with ``correlate_segments``, one
input per segment field). Every method works in probability space: an input is its
distribution's quantile u, mapped to a value with the truncated inverse CDF, so the
indices refer to the distributions as written. The range of u is [0, 1] for a bounded
distribution (uniform, triangular, or normal/lognormal with both ``low`` and ``high``)
and [0.01, 0.99] (p1–p99) otherwise.

- ``sobol``: SALib's Saltelli/Sobol' sequence (``N·(D + 2)`` rows) and Sobol' first-order
  (S1) and total (ST) indices with 95 % bootstrap confidence intervals;
- ``morris``: SALib's Morris trajectories (``N·(D + 1)`` rows), μ* and σ of the
  elementary effects (per unit of u: an effect over the whole range is Δy / 0.98);
- ``oat``: a tornado, each input at its p5 and p95 with the others at their central
  values (``2·D + 1`` rows). An input of several fields (a correlated
  ``segment[*].FIELD``) moves every field to its own p5 and p95: its ``low`` and ``high``
  span them all (the lowest p5, the highest p95) and ``ends`` gives each field's pair.

Each sample matrix goes through the array path in one evaluation. The quantity is any
summary field or ``failure`` (1 where the draw fails, else 0). A run that stops before its
summary produces nothing: production is taken as 0 there; for the other summary
fields Sobol and Morris refuse a sample with failing rows (analyse ``failure`` instead).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from ..api import SUMMARY_FIELDS
from ..json_text import provenance
from ..scenario import ScenarioError
from ..scenario.errors import SHORTER_TRAIL, count_problem, count_text, over_the_limit, shown
from ..units import UnitSystem
from .distributions import UncertainScenario, quantile
from .montecarlo import (
    MAX_SEGMENT_EVALUATIONS,
    BudgetError,
    Outcome,
    Source,
    as_uncertain,
    evaluate_columns,
)

Method = Literal["sobol", "morris", "oat"]
METHODS: tuple[str, ...] = ("sobol", "morris", "oat")
QUANTITIES: tuple[str, ...] = (*SUMMARY_FIELDS, "failure")
#: Quantities that are 0 where the machine cannot make the trip.
_ZERO_WHEN_FAILED = ("production_mbf_per_hour", "production_ccf_per_hour")
#: Default N per method: Sobol' base samples (a power of 2), Morris trajectories.
DEFAULT_SAMPLES = {"sobol": 512, "morris": 50, "oat": 0}


@dataclass(frozen=True)
class SensitivityRow:
    """One input's indices; ``importance`` ranks the rows (ST, μ* or the swing)."""

    input: str
    importance: float
    indices: dict[str, float | None]
    #: The tornado's input values of each field of a group of several fields (a
    #: correlated ``segment[*].FIELD``): path → (value at p5, value at p95).
    ends: dict[str, tuple[float, float]] | None = None

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"input": self.input, **self.indices}
        if self.ends is not None:
            out["ends"] = {p: list(v) for p, v in self.ends.items()}
        return out


@dataclass(frozen=True)
class SensitivityResult:
    """The outcome of :func:`sensitivity`, rows sorted by importance (largest first).

    base : the quantity at the central scenario; rows : the sample rows evaluated;
    failure_share : share of those rows whose run fails.
    """

    method: str
    output: str
    units: UnitSystem
    title: str
    base: float | None
    rows: int
    failure_share: float
    inputs: list[SensitivityRow]
    note: str | None = field(default=None)
    #: The scenario's file, when the samples were drawn from one (the command line's).
    source: str | None = None

    def quantity_units(self) -> dict[str, dict[str, str]]:
        """The unit of the quantity (``output``; the ``base``, the tornado's outputs and
        swings are in it) and of each input's values (the tornado's ``low``/``high``)."""
        from ..results import Summary, units_table
        from ..scenario import FIELD_QUANTITIES
        from ..scenario.paths import parse_path
        from ..units import label

        inputs = {}
        for row in self.inputs:
            try:
                fp = parse_path(row.input)
            except ScenarioError:  # not a field's path (none is, of a sensitivity)
                continue
            kind = FIELD_QUANTITIES.get((fp.section, fp.field))
            if kind is not None and label(kind, self.units):
                inputs[row.input] = label(kind, self.units)
        return {"output": units_table(Summary, [self.output], self.units), "inputs": inputs}

    def to_dict(self) -> dict[str, Any]:
        return {
            "units": self.units,
            "title": self.title,
            "sensitivity": {
                "method": self.method,
                "output": self.output,
                "base": self.base,
                "rows": self.rows,
                "failure_share": self.failure_share,
                "note": self.note,
                "inputs": [r.to_dict() for r in self.inputs],
            },
            **provenance(self.quantity_units(), self.source),
        }

    def to_json(self, indent: int | None = 2) -> str:
        import json

        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)


def check_rows(segments: int, method: str, n: int, inputs: int) -> None:
    """Raise :class:`BudgetError` before anything is sampled when the rows ``method``
    evaluates, times ``segments``, exceed :data:`MAX_SEGMENT_EVALUATIONS` (the budget of a
    Monte Carlo): Sobol' N (D + 2) rows, Morris r (D + 1), one at a time 2 D + 1, for D
    ``inputs`` (a distribution, or a correlated segment field) and ``n`` samples (N or r).
    The one line says which count to lower, and to what."""
    per_sample = {"sobol": inputs + 2, "morris": inputs + 1}.get(method)
    rows = 2 * inputs + 1 if per_sample is None else n * per_sample
    cells = segments * rows
    if cells <= MAX_SEGMENT_EVALUATIONS:
        return
    room = MAX_SEGMENT_EVALUATIONS // max(1, segments)  # rows this trail may take
    if per_sample is None:
        head = f"inputs: {segments:,} segments × {count_text(rows)} rows (one at a time: 2 × "
        head += f"{inputs:,} inputs + 1)"
        most = (room - 1) // 2
        where = f"at most {most:,} on this trail: " if most else ""
        advice = f"vary fewer inputs ({where}fewer distributions, or correlate_segments)"
    else:
        name = "Sobol': N" if method == "sobol" else "Morris: r"
        head = f"samples: {segments:,} segments × {count_text(rows)} rows ({name} = "
        head += f"{count_text(n)} × ({inputs:,} inputs + {per_sample - inputs}))"
        most = room // per_sample
        if method == "sobol" and most:
            most = 1 << (most.bit_length() - 1)  # a power of 2
        advice = f"use fewer samples (at most {most:,} on this trail)"
        if not most:
            advice = "vary fewer inputs (on this trail even one sample is over the limit)"
    line = f"{head} is {over_the_limit(cells, MAX_SEGMENT_EVALUATIONS)}; {advice} or a "
    raise BudgetError(line + f"shorter trail {SHORTER_TRAIL}", cells, "sensitivity")


def _quantity(o: Outcome, output: str) -> npt.NDArray[np.float64]:
    if output == "failure":
        return (~o.ok).astype(float)
    y = o.summary[output].copy()
    if output in _ZERO_WHEN_FAILED:
        y[~o.ok] = 0.0
    return y


def _bounds(unc: UncertainScenario) -> list[list[float]]:
    """The u-range of each input: [0, 1] when every distribution of it is bounded."""
    out = []
    for group in unc.groups():
        bounded = all(
            d.dist in ("uniform", "triangular") or (d.low is not None and d.high is not None)
            for d in (unc.distributions[p] for p in group)
        )
        out.append([0.0, 1.0] if bounded else [0.01, 0.99])
    return out


def _problem(unc: UncertainScenario) -> dict[str, Any]:
    """SALib's problem: one input per group, its range of quantiles."""
    names = unc.group_names()
    return {"num_vars": len(names), "names": names, "bounds": _bounds(unc)}


def _evaluate(unc: UncertainScenario, u: npt.NDArray[np.float64], units: UnitSystem) -> Outcome:
    return evaluate_columns(unc.scenario, unc.values(u), units)


def _finite(x: Any) -> float | None:
    v = float(x)
    return v if np.isfinite(v) else None


def _rows(names: list[str], key: str, indices: dict[str, Any]) -> list[SensitivityRow]:
    rows = []
    for i, name in enumerate(names):
        values = {k: _finite(v[i]) for k, v in indices.items()}
        importance = values[key]
        rows.append(SensitivityRow(name, -np.inf if importance is None else importance, values))
    return sorted(rows, key=lambda r: -r.importance)


def _salib_y(o: Outcome, output: str) -> npt.NDArray[np.float64]:
    y = _quantity(o, output)
    bad = ~np.isfinite(y)
    if o.ok.any() and bad[o.ok].all():
        raise ScenarioError(
            "sensitivity", [f"output {output}: this scenario does not give it (none of its runs)"]
        )
    if bad.any():
        raise ScenarioError(
            "sensitivity",
            [
                f"output {output}: undefined where the run fails ({bad.mean():.1%} of the "
                f"{y.size} sample rows); analyse 'failure' or a production quantity (0 "
                "where the machine cannot make the trip), or narrow the distributions"
            ],
        )
    return y


def _sobol(
    unc: UncertainScenario, output: str, n: int, seed: int | None, units: UnitSystem
) -> tuple[list[SensitivityRow], Outcome, str | None]:
    from SALib.analyze import sobol as analyze
    from SALib.sample import sobol as sample

    problem = _problem(unc)
    u = sample.sample(problem, n, calc_second_order=False, seed=seed)
    o = _evaluate(unc, u, units)
    y = _salib_y(o, output)
    if np.ptp(y) == 0:
        nan = np.full(problem["num_vars"], np.nan)
        keys = ("ST", "ST_conf", "S1", "S1_conf")
        return (
            _rows(problem["names"], "ST", dict.fromkeys(keys, nan)),
            o,
            "the output does not vary",
        )
    with np.errstate(all="ignore"):
        si = analyze.analyze(problem, y, calc_second_order=False, conf_level=0.95, seed=seed)
    keys = ("S1", "S1_conf", "ST", "ST_conf")
    return _rows(problem["names"], "ST", {k: si[k] for k in keys}), o, None


def _morris(
    unc: UncertainScenario, output: str, n: int, seed: int | None, units: UnitSystem
) -> tuple[list[SensitivityRow], Outcome, str | None]:
    from SALib.analyze import morris as analyze
    from SALib.sample import morris as sample

    problem = _problem(unc)
    u = sample.sample(problem, n, num_levels=4, seed=seed)
    o = _evaluate(unc, u, units)
    y = _salib_y(o, output)
    with np.errstate(all="ignore"):
        si = analyze.analyze(problem, u, y, num_levels=4, conf_level=0.95, seed=seed)
    keys = ("mu_star", "mu_star_conf", "sigma", "mu")
    return _rows(problem["names"], "mu_star", {k: np.asarray(si[k]) for k in keys}), o, None


def _oat(
    unc: UncertainScenario, output: str, units: UnitSystem
) -> tuple[list[SensitivityRow], Outcome, float | None]:
    groups, names = unc.groups(), unc.group_names()
    D = len(groups)
    central = unc.central()
    cols = {p: np.full(2 * D + 1, v) for p, v in central.items()}
    ends: dict[str, list[float]] = {"low": [], "high": []}
    per_path: list[dict[str, tuple[float, float]] | None] = []
    for k, group in enumerate(groups):
        values: dict[str, tuple[float, float]] = {}
        for path in group:
            lo, hi = quantile(unc.distributions[path], [0.05, 0.95])
            cols[path][2 * k], cols[path][2 * k + 1] = lo, hi
            values[path] = (float(lo), float(hi))
        # a group of several fields (the segments of a correlated segment[*].FIELD): low
        # and high span every field's value at p5 and p95, each field's own in `ends`
        ends["low"].append(min(v[0] for v in values.values()))
        ends["high"].append(max(v[1] for v in values.values()))
        per_path.append(values if len(group) > 1 else None)
    o = evaluate_columns(unc.scenario, cols, units)
    y = _quantity(o, output)
    low, high = y[0 : 2 * D : 2], y[1 : 2 * D : 2]
    with np.errstate(invalid="ignore"):
        swing = np.abs(high - low)
    indices = {
        "low": np.array(ends["low"]),
        "high": np.array(ends["high"]),
        "output_low": low,
        "output_high": high,
        "swing": swing,
    }
    rows = _rows(names, "swing", indices)
    by_name = dict(zip(names, per_path, strict=True))
    rows = [SensitivityRow(r.input, r.importance, r.indices, by_name[r.input]) for r in rows]
    return rows, o, _finite(y[-1])


def sensitivity(
    source: Source,
    method: Method = "sobol",
    output: str = "production_mbf_per_hour",
    *,
    samples: int | None = None,
    seed: int | None = 1,
    units: UnitSystem | None = None,
) -> SensitivityResult:
    """Sensitivity of ``output`` (a summary field or ``"failure"``) to the scenario's
    distribution fields by ``method`` (``"sobol"``, ``"morris"`` or ``"oat"``).

    samples : Sobol' base samples N (a power of 2; default 512) or Morris trajectories
    (default 50); not used by ``oat``. seed : of SALib's sampling (the same seed, the same
    indices). Raises :class:`ScenarioError` for an unknown method or output, a scenario
    without distributions, or Sobol/Morris of a quantity undefined on failing rows.
    """
    problems = []
    if method not in METHODS:
        problems.append(f"method {shown(method)}: unknown (allowed: {', '.join(METHODS)})")
    if output not in QUANTITIES:
        problems.append(
            f"output {shown(output)}: unknown quantity (allowed: {', '.join(QUANTITIES)})"
        )
    if samples is not None and (bad := count_problem(samples, "samples")):
        problems.append(bad)
    unc = as_uncertain(source)
    if not len(unc.distributions):
        problems.append("no field is a distribution; nothing to vary (see docs/uncertainty.md)")
    if problems:
        raise ScenarioError("sensitivity", problems)
    system: UnitSystem = units or unc.scenario.units
    n = samples or DEFAULT_SAMPLES[method]
    check_rows(len(unc.scenario.segment), method, n, len(unc.groups()))
    note = None
    if method == "oat":
        rows, o, base = _oat(unc, output, system)
    else:
        run = _sobol if method == "sobol" else _morris
        rows, o, note = run(unc, output, n, seed, system)
        central = evaluate_columns(unc.scenario, {p: [v] for p, v in unc.central().items()}, system)
        base = _finite(_quantity(central, output)[0])
    return SensitivityResult(
        method=method,
        output=output,
        units=system,
        title=unc.scenario.title,
        base=base,
        rows=o.size,
        failure_share=float(np.mean(~o.ok)),
        inputs=rows,
        note=note,
    )
