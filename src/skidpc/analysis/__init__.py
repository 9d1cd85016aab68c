"""Orchestration: a machine over a trail profile (model chain of SkidPC 2000).

:func:`run` takes a validated scenario in any units and returns its result in the
requested units: convert to US once, analyse through the one pipeline
(:mod:`.pipeline`), convert the result once. :func:`rut_curves` adds the rut depth after
each round trip. Everything below this module computes in US units.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from ..models.rut import MAX_ROUND_TRIPS, rut_curve
from ..plausibility import with_plausibility
from ..results import RunResult, output_factors
from ..scenario import Scenario
from ..units import UnitSystem, output_factor
from .finite import curve_note, finite_result
from .pipeline import Evaluation, evaluate, result_of
from .values import ScenarioValues

__all__ = ["RutCurves", "evaluate_scenario", "pass_ruts", "run", "rut_curves"]


def evaluate_scenario(scenario: Scenario) -> Evaluation:
    """The pipeline's evaluation of one scenario (converted to US units first)."""
    return evaluate(ScenarioValues(scenario.to_us()))


def run(scenario: Scenario, units: UnitSystem | None = None) -> RunResult:
    """Analyse a scenario; the result is in ``units`` (default: the scenario's units).

    With a ``[max_load]`` table the result carries the maximum load for the conditions
    (extensions.md C-3, :func:`.maxload.max_load`)."""
    system = units or scenario.units
    result = _result(scenario.to_us(), evaluate_scenario(scenario), system=system)
    return _in_units(with_plausibility(result, scenario), system)


def _in_units(result: RunResult, system: UnitSystem) -> RunResult:
    """A finite result of :func:`_result` for ``system`` in ``system``: its rows were made
    in ``system`` (and checked there: a conversion can overflow), the rest is converted
    and checked again; the result as it is when ``system`` is US."""
    converted = result._with_rows_in(system)
    return result if converted is result else finite_result(converted, rows_checked=True)


def _result(
    us: Scenario, ev: Evaluation, rut_only: bool = False, system: UnitSystem = "us"
) -> RunResult:
    """The typed result (US units) of a scenario's evaluation, with the maximum load when
    the scenario has a ``[max_load]`` table; ``rut_only``: without the segments' results
    and the maximum load (:func:`rut_curves`). The rows of the segments and of the rut
    table are made in ``system`` (:func:`_in_units` converts the rest)."""
    factors = None if system == "us" else output_factors(system)
    result = result_of(ev, segments=not rut_only, factors=factors)
    if us.wants_max_load and not rut_only:
        from .maxload import max_load

        # the rows were checked by result_of: only the maximum load is new
        found = result.model_copy(update={"max_load": max_load(us)})
        result = finite_result(found, rows_checked=True)
    return result


def pass_ruts(
    scenario: Scenario, rut_only: bool = False, system: UnitSystem = "us"
) -> tuple[RunResult, npt.NDArray[np.float64] | None]:
    """The result (US units; its rows in ``system``, see :func:`_result`) and, when the
    rut analysis ran, the rut of each pass of a round trip per segment [in], shape
    (segments, passes): wheeled, 4 or 6 wheel passes; tracked, unloaded and loaded.
    ``rut_only``: as :func:`rut_curves`."""
    ev = evaluate_scenario(scenario)
    result = _result(ev.values.scenario, ev, rut_only, system)
    if result.rut is None:
        return result, None
    with np.errstate(all="ignore"):  # an overflow: null with not_finite (.finite)
        return result, ev.model.pass_ruts(ev.values, ev.segments)[0]


class RutCurves(NamedTuple):
    """Rut depth after each round trip per segment, with the limits, in the output units."""

    result: RunResult
    curves: list[npt.NDArray[np.float64]] | None
    limits: list[float] | None


def rut_curves(
    scenario: Scenario,
    units: UnitSystem | None = None,
    round_trips: int = MAX_ROUND_TRIPS,
    rut_only: bool = False,
) -> RutCurves:
    """The run's result and, when the rut analysis ran, its curves (rut after 1..N trips).

    ``rut_only``: the result holds what the rut outputs show (its rut table, summary,
    diagnostics and ``ok``) but not the segments' results (an empty list) nor the maximum
    load of a ``[max_load]`` table: ``skidpc rut`` of 10,000 segments skips 40,000
    objects. Its ``not_finite`` warnings are then those of the rut and the summary."""
    system: UnitSystem = units or scenario.units
    result, ruts = pass_ruts(scenario, rut_only, system)
    result = _in_units(with_plausibility(result, scenario), system)
    if ruts is None:
        return RutCurves(result, None, None)
    f = output_factor("machine_length", system)
    with np.errstate(all="ignore"):
        every = rut_curve(ruts, round_trips)
        every *= f  # in place (see rut_curve)
    curves = list(every)
    limits = [float(s.max_rut_depth or 0.0) * f for s in scenario.to_us().segment]
    bad = (np.flatnonzero(~np.isfinite(every).all(axis=1)) + 1).tolist()
    if bad:
        notes = [curve_note(j) for j in bad]
        result = result.model_copy(update={"diagnostics": [*result.diagnostics, *notes]})
    return RutCurves(result, curves, limits)
