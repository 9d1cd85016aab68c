"""A scenario with distributions, and draws from them (inverse-CDF sampling, SciPy).

:class:`UncertainScenario` is the central scenario (a validated
:class:`~skidpc.scenario.Scenario`, each distribution at its central value) and its
:class:`~skidpc.scenario.distributions.Distributions`. Draws are exact and reproducible:
``numpy.random.default_rng(seed)`` gives uniform numbers u, one column per independent
input, and each distribution's truncated inverse CDF maps them to values,
``x = F⁻¹(F(lower) + u·(F(upper) − F(lower)))`` (SciPy's ``ppf``), so every draw lies in
the field's valid range. With ``correlate_segments`` the segments' distributions of one
field share one column of u (one standard normal z per field name, u = Φ(z)): the whole
trail at the same quantile.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ..scenario import Scenario, ScenarioError, parse_path
from ..scenario.distributions import (
    Distribution,
    Distributions,
    lognormal_parameters,
    parse_distribution,
)

FloatArray = npt.NDArray[np.float64]
PresetResolver = Callable[[str], Mapping[str, Any] | None]


@dataclass(frozen=True)
class UncertainScenario:
    """A central scenario and the distributions of some of its fields (file units).

    ``scenario`` is what ``skidpc run`` analyses; ``distributions`` maps field paths
    (``segment[2].cone_index``) to :class:`Distribution`.
    """

    scenario: Scenario
    distributions: Distributions

    @property
    def paths(self) -> list[str]:
        return list(self.distributions)

    def groups(self) -> list[list[str]]:
        """The independent inputs: one group of paths per column of uniform numbers (a
        segment field's paths together when ``correlate_segments``), in file order."""
        groups: dict[str, list[str]] = {}
        for path in self.distributions:
            fp = parse_path(path)
            key = path
            if self.distributions.correlate_segments and fp.section == "segment":
                key = f"segment[*].{fp.field}"
            groups.setdefault(key, []).append(path)
        return list(groups.values())

    def group_names(self) -> list[str]:
        """A name per group: its path, or ``segment[*].FIELD`` for a correlated group."""
        correlated = self.distributions.correlate_segments
        out = []
        for group in self.groups():
            fp = parse_path(group[0])
            out.append(
                f"segment[*].{fp.field}" if correlated and fp.section == "segment" else group[0]
            )
        return out

    def sample(self, draws: int, seed: int | None = 1) -> dict[str, FloatArray]:
        """``draws`` values of every distribution field (path → array), reproducible by
        ``seed``."""
        rng = np.random.default_rng(seed)
        u = rng.random((draws, len(self.groups())))
        return self.values(u)

    def values(self, u: npt.ArrayLike) -> dict[str, FloatArray]:
        """The field values at probabilities ``u`` (rows × groups, each in [0, 1])."""
        q = np.asarray(u, dtype=float)
        out: dict[str, FloatArray] = {}
        for k, group in enumerate(self.groups()):
            for path in group:
                out[path] = quantile(self.distributions[path], q[:, k])
        return out

    def central(self) -> dict[str, float]:
        """Each distribution field's central value (what ``skidpc run`` uses)."""
        return {p: d.central for p, d in self.distributions.items()}


def frozen(d: Distribution) -> Any:
    """The untruncated SciPy distribution of ``d``."""
    from scipy import stats

    if d.dist == "normal":
        return stats.norm(loc=d.mean, scale=d.sd)
    if d.dist == "lognormal":
        assert d.mean is not None and d.sd is not None
        mu, sigma = lognormal_parameters(d.mean, d.sd)
        return stats.lognorm(s=sigma, scale=np.exp(mu))
    assert d.low is not None and d.high is not None
    if d.dist == "uniform":
        return stats.uniform(loc=d.low, scale=d.high - d.low)
    assert d.mode is not None
    width = d.high - d.low
    return stats.triang(c=(d.mode - d.low) / width, loc=d.low, scale=width)


def quantile(d: Distribution, u: npt.ArrayLike) -> FloatArray:
    """The truncated distribution's inverse CDF at ``u`` in [0, 1]: values in
    [lower, upper], rounded for a whole-number field."""
    rv = frozen(d)
    lo, hi = float(rv.cdf(d.lower)), float(rv.cdf(d.upper))
    p = lo + np.asarray(u, dtype=float) * (hi - lo)
    with np.errstate(all="ignore"):
        x = np.asarray(rv.ppf(p), dtype=float)
    x = np.clip(x, d.lower, d.upper)
    return np.clip(np.rint(x), d.lower, d.upper) if d.integer else x


def load_uncertain(
    source: str | Path | Mapping[str, Any] | UncertainScenario,
    preset_resolver: PresetResolver | None = None,
) -> UncertainScenario:
    """A scenario file (or a mapping of its tables) with its distributions.

    The same as :func:`skidpc.load`, which returns only the central scenario, but keeps
    the distributions. A file without any gives an empty ``distributions``.
    """
    if isinstance(source, UncertainScenario):
        return source
    from ..api import _default_resolver
    from ..scenario import apply_preset, validate_scenario
    from ..scenario.distributions import split_distributions
    from ..scenario.files import load_uncertain_file

    resolve = preset_resolver or _default_resolver()
    if isinstance(source, Mapping):
        raw = apply_preset(dict(source), resolve, "scenario")
        raw, found = split_distributions(raw, "scenario")
        return UncertainScenario(validate_scenario(raw, "scenario"), found)
    scenario, found = load_uncertain_file(source, resolve)
    return UncertainScenario(scenario, found)


def uncertain(
    scenario: Scenario,
    distributions: Mapping[str, Mapping[str, Any]],
    *,
    correlate_segments: bool = False,
) -> UncertainScenario:
    """``scenario`` with some fields made distributions, written as in a file:
    ``{"segment[2].cone_index": {"dist": "normal", "mean": 150, "sd": 30}}`` (file
    units; ``segment[*].FIELD`` for every segment). The scenario's fields are set to the
    central values (validated with :meth:`Scenario.replace`); a bad distribution raises
    :class:`ScenarioError` naming its path.
    """
    from ..scenario.paths import table_locations

    problems: list[str] = []
    found: dict[str, Distribution] = {}
    raw = scenario.model_dump(exclude_none=True)
    for path, spec in distributions.items():
        try:
            fp = parse_path(path, scenario)
            locations = table_locations(fp, scenario)
        except ScenarioError as exc:
            problems += exc.problems
            continue
        for loc in locations:
            one = _one_path(fp.section, fp.field, loc)
            if not isinstance(spec, Mapping):
                problems.append(f"{one}: give a distribution table, e.g. {{dist = 'normal', ...}}")
                continue
            d = parse_distribution(one, spec, raw, problems)
            if d is not None:
                found[one] = d
    if problems:
        raise ScenarioError("distributions", problems)
    central = scenario.replace({p: d.central for p, d in found.items()})
    return UncertainScenario(central, Distributions(found, correlate_segments))


def _one_path(section: str, name: str, loc: tuple[Any, ...]) -> str:
    """The path of one field location (``segment[2].cone_index``)."""
    if section == "segment":
        return f"segment[{loc[-1] + 1}].{name}"
    if section == "gears":
        return f"vehicle.gears[{loc[-1] + 1}].{name}"
    return ".".join(str(p) for p in (*loc, name))
