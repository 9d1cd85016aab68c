"""Monte Carlo statistics per batch row (``run_batch(..., mc=N)``, ``skidpc batch --mc N``).

Each row's scenario is its base with the row's cells set; the base file's distributions
(planning.md §1) that the row does not set are drawn around it, ``N`` seeded draws through
:func:`skidpc.monte_carlo` (one evaluation of the array path per row). A cell the row gives
fixes that field: its distribution is not drawn. Every row uses the same seed, so rows are
compared on the same random numbers. A row whose scenario has no distribution left is
deterministic: its failure probability is 0 or 1 and its statistics are its own values
(sd 0). A refused row has none.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from ..api import SUMMARY_FIELDS
from ..scenario import Scenario
from ..scenario.distributions import Distributions
from .cells import covers

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

#: The statistics of each summary field, over the successful draws.
STATS = ("mean", "sd", "p5", "p50", "p95")
FAILURE = "mc.failure_probability"


def column_key(name: str) -> tuple[int, int]:
    """Sort key of the ``mc.`` columns: the failure probability, then by summary field."""
    if name == FAILURE:
        return (-1, 0)
    _, summary, stat = name.split(".")
    order = SUMMARY_FIELDS.index(summary) if summary in SUMMARY_FIELDS else len(SUMMARY_FIELDS)
    return (order, STATS.index(stat))


def kept(distributions: Distributions, given: Iterable[str]) -> Distributions:
    """The distributions a row draws: those of fields its cells do not set."""
    columns = list(given)
    fields = {p: d for p, d in distributions.items() if not any(covers(c, p) for c in columns)}
    return Distributions(fields, distributions.correlate_segments)


def _deterministic(frame: pd.DataFrame, k: int) -> dict[str, float]:
    ok = bool(frame["ok"].iloc[k])
    out = {FAILURE: 0.0 if ok else 1.0}
    if ok:
        for name in SUMMARY_FIELDS:
            value = float(frame[name].iloc[k]) if name in frame.columns else math.nan
            if math.isfinite(value):
                out.update({f"mc.{name}.{s}": value for s in STATS})
                out[f"mc.{name}.sd"] = 0.0
    return out


def _drawn(sc: Scenario, distributions: Distributions, draws: int, seed: int | None) -> Any:
    from ..uncertainty import UncertainScenario, monte_carlo

    found = monte_carlo(UncertainScenario(sc, distributions), draws, seed)
    out = {FAILURE: found.failure_probability}
    for name, stats in found.summary.items():
        if stats is not None:
            out.update({f"mc.{name}.{s}": float(getattr(stats, s)) for s in STATS})
    return out


def add_mc(
    frame: pd.DataFrame,
    base: Scenario,
    distributions: Distributions,
    variations: Mapping[str, npt.NDArray[Any]],
    draws: int,
    seed: int | None,
) -> None:
    """Add the ``mc.`` columns of every row of one part (``frame``, the sweep's rows)."""
    drawn = kept(distributions, variations)
    rows: list[dict[str, float]] = []
    for k, code in enumerate(frame["error_code"].tolist()):
        if code == "invalid_input":
            rows.append({})
            continue
        sc = base.replace({p: v[k] for p, v in variations.items()}) if variations else base
        rows.append(_drawn(sc, drawn, draws, seed) if len(drawn) else _deterministic(frame, k))
    names = sorted({c for r in rows for c in r}, key=column_key)
    for name in names:
        frame[name] = np.asarray([r.get(name, math.nan) for r in rows], dtype=float)
