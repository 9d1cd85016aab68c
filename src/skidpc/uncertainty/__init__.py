"""Uncertainty and sensitivity (``docs/uncertainty.md``): distributions in a scenario, Monte
Carlo through the array path, and Sobol, Morris and one-at-a-time sensitivity.

- :func:`load_uncertain` — a file (or mapping) as an :class:`UncertainScenario`: the
  central scenario and its distributions (``skidpc.load`` gives the central scenario);
- :func:`uncertain` — a scenario with some fields made distributions, from code;
- :func:`monte_carlo` — seeded draws, statistics and failure probabilities
  (:class:`MonteCarloResult`, ``to_dict()`` the JSON of ``skidpc mc``);
- :func:`sensitivity` — which input matters (:class:`SensitivityResult`).
"""

from __future__ import annotations

from ..scenario.distributions import Distribution, Distributions
from .distributions import UncertainScenario, load_uncertain, uncertain
from .montecarlo import Failure, MonteCarloResult, SegmentStats, Stats, monte_carlo
from .sensitivity import SensitivityResult, SensitivityRow, sensitivity

__all__ = [
    "Distribution",
    "Distributions",
    "Failure",
    "MonteCarloResult",
    "SegmentStats",
    "SensitivityResult",
    "SensitivityRow",
    "Stats",
    "UncertainScenario",
    "load_uncertain",
    "monte_carlo",
    "sensitivity",
    "uncertain",
]
