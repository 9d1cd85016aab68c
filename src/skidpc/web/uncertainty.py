"""The page's uncertainty panel (issue 13 item 4): Monte Carlo and sensitivity of the
current scenario with some of its fields made distributions.

- ``GET /api/uncertainty``: what the panel offers (distributions and their parameters,
  methods, output quantities, the caps), from the library's own tables;
- ``POST /api/mc``: ``{scenario, distributions: {path: {"dist": ...}}, correlate_segments,
  draws, seed, units}`` → ``result`` (``MonteCarloResult.to_dict()``, the JSON of
  ``skidpc mc --format json``), ``histograms`` of production and cost per unit
  (:meth:`MonteCarloResult.histogram`), each segment's failure probability with the
  central trail profile (:func:`skidpc.trail.profile`) and the unit labels;
- ``POST /api/sensitivity``: the same with ``method``, ``output``, ``samples``, ``seed``
  → ``result`` (``SensitivityResult.to_dict()``) and the output's label.

A bad distribution is a 422 problem naming its path (``skidpc.uncertain``'s messages);
the draws and samples are capped (422 with the limit) and draws (or sample rows) x
segments is a budget (413 with the limit). The analysis runs in the app's worker
processes (:class:`.limits.Analyses`: off the event loop, stopped past its time limit);
no arithmetic on results here, only values picked out of the library's.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

from fastapi import FastAPI, Request
from fastapi.responses import Response
from pydantic import BaseModel, ConfigDict, Field

from ..precision import wood_decimals
from ..scenario import ScenarioError
from ..scenario.distributions import PARAMETERS
from ..scenario.errors import shown
from ..units import UnitSystem, label
from .limits import capped
from .middleware import ScenarioProblemError

Units = Literal["us", "si"]
Method = Literal["sobol", "morris", "oat"]

#: Draws of one ``POST /api/mc`` (``skidpc mc`` on the command line for more).
MAX_DRAWS = 20_000
#: Sobol' base samples N (a power of 2) and Morris trajectories of one request.
MAX_SAMPLES = {"sobol": 4096, "morris": 500}
#: Draws (or sensitivity sample rows) x segments of one request: 20,000 draws of a
#: 25-segment trail; 10,000 draws x 10 segments take about 0.5 s.
MAX_DRAW_SEGMENTS = 500_000
#: Production and cost per unit, by unit system: the first basis the result has is shown.
BASES = {"us": ("mbf", "ccf", "m3"), "si": ("m3", "mbf", "ccf")}


class UncertaintyRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")
    scenario: dict[str, Any]
    distributions: dict[str, Any] = Field(default_factory=dict)
    correlate_segments: bool = False
    units: Units | None = None


class MonteCarloRequest(UncertaintyRequest):
    draws: int = Field(1000, ge=1)
    seed: int | None = Field(1, ge=0, le=2**63 - 1)


class SensitivityRequest(UncertaintyRequest):
    method: Method = "sobol"
    output: str = "production_mbf_per_hour"
    samples: int | None = Field(None, ge=2)
    seed: int | None = Field(1, ge=0, le=2**32 - 1)


# ---------------------------------------------------------------------------- workers
def _uncertain(raw: Any, distributions: Mapping[str, Any], correlate: bool) -> Any:
    """The request's scenario (validated as every endpoint's) with ``distributions``."""
    from ..uncertainty import uncertain
    from .render import scenario_of

    sc = scenario_of(raw)
    if not distributions:
        raise ScenarioProblemError(
            ["distributions: make at least one field a distribution (nothing to vary)"]
        )
    try:
        return uncertain(sc, distributions, correlate_segments=correlate)
    except ScenarioError as exc:
        raise ScenarioProblemError(capped(exc.problems)) from None


def _check_rows(rows: int, segments: int, what: str) -> None:
    if rows * segments > MAX_DRAW_SEGMENTS:
        raise ScenarioProblemError(
            [
                f"{what}: {rows:,} x {segments:,} segments = {rows * segments:,} segment "
                f"runs; a request may ask for at most {MAX_DRAW_SEGMENTS:,} (use skidpc mc "
                "or skidpc sensitivity on the command line for more)"
            ],
            413,
            "Request too large",
        )


def _histograms(mc: Any) -> list[dict[str, Any]]:
    """Production and cost per unit of the first basis the result has."""
    from ..uncertainty.montecarlo import summary_label

    basis = next(
        (b for b in BASES[mc.units] if mc.summary.get(f"production_{b}_per_hour") is not None),
        "mbf",
    )
    out = []
    for name in (f"production_{basis}_per_hour", f"cost_per_{basis}"):
        title, unit, decimals = summary_label(name, mc.units)
        out.append(
            {
                "field": name,
                "title": title,
                "unit": unit,
                "decimals": wood_decimals(unit, decimals),
                **mc.histogram(name),
            }
        )
    return out


def mc_answer(
    raw: Any,
    distributions: Mapping[str, Any],
    correlate: bool,
    draws: int,
    seed: int | None,
    units: UnitSystem | None,
) -> bytes:
    """The answer of ``POST /api/mc`` (runs in a worker process)."""
    from ..trail import profile
    from ..uncertainty import monte_carlo
    from .render import to_json

    unc = _uncertain(raw, distributions, correlate)
    _check_rows(draws, len(unc.scenario.segment), f"draws: {draws:,} draws")
    mc = monte_carlo(unc, draws=draws, seed=seed, units=units)
    segs = mc.segments
    trail = profile([s.distance for s in segs], [s.slope for s in segs])
    return to_json(
        {
            "result": mc.to_dict(),
            "histograms": _histograms(mc),
            "segments": [
                {
                    "index": s.index,
                    "distance": s.distance,
                    "slope": s.slope,
                    "failure_probability": s.failure_probability,
                }
                for s in segs
            ],
            "profile": {
                "horizontal": trail.horizontal.tolist(),
                "elevation": trail.elevation.tolist(),
            },
            "labels": {"trail_length": label("trail_length", mc.units)},
        }
    )


def _sample_rows(method: str, n: int, inputs: int) -> int:
    """Rows of the sample matrix (docs/uncertainty.md): Sobol N(D + 2), Morris N(D + 1),
    the tornado 2D + 1."""
    if method == "sobol":
        return n * (inputs + 2)
    if method == "morris":
        return n * (inputs + 1)
    return 2 * inputs + 1


def sensitivity_answer(
    raw: Any,
    distributions: Mapping[str, Any],
    correlate: bool,
    method: Method,
    output: str,
    samples: int | None,
    seed: int | None,
    units: UnitSystem | None,
) -> bytes:
    """The answer of ``POST /api/sensitivity`` (runs in a worker process)."""
    from ..uncertainty import sensitivity
    from ..uncertainty.montecarlo import summary_label
    from ..uncertainty.sensitivity import DEFAULT_SAMPLES, QUANTITIES
    from .render import to_json

    if output not in QUANTITIES:
        raise ScenarioProblemError(
            [f"output = {shown(output)}: unknown quantity (allowed: {', '.join(QUANTITIES)})"]
        )
    unc = _uncertain(raw, distributions, correlate)
    n = samples or DEFAULT_SAMPLES[method]
    rows = _sample_rows(method, n, len(unc.groups()))
    _check_rows(rows, len(unc.scenario.segment), f"samples: {rows:,} sample rows")
    try:
        result = sensitivity(unc, method, output, samples=samples, seed=seed, units=units)
    except ScenarioError as exc:
        raise ScenarioProblemError(capped(exc.problems)) from None
    title, unit, decimals = (
        ("Failure", "", 3) if output == "failure" else summary_label(output, result.units)
    )
    return to_json(
        {
            "result": result.to_dict(),
            "output": {
                "field": output,
                "title": title,
                "unit": unit,
                "decimals": wood_decimals(unit, decimals),
            },
        }
    )


# ---------------------------------------------------------------------------- checks
def check_draws(draws: int) -> None:
    if draws > MAX_DRAWS:
        raise ScenarioProblemError(
            [
                f"draws = {draws:,}: at most {MAX_DRAWS:,} draws per request "
                "(skidpc mc on the command line draws more)"
            ],
            422,
            "Invalid request",
        )


def check_samples(method: str, samples: int | None) -> None:
    if samples is None or method == "oat":
        return
    cap = MAX_SAMPLES[method]
    if samples > cap:
        raise ScenarioProblemError(
            [f"samples = {samples:,}: {method} takes at most {cap:,} per request"],
            422,
            "Invalid request",
        )
    if method == "sobol" and samples & (samples - 1):
        raise ScenarioProblemError(
            [f"samples = {samples:,}: Sobol' base samples must be a power of 2 (256, 512, …)"],
            422,
            "Invalid request",
        )


def options() -> dict[str, Any]:
    """What the panel offers, from the library's tables."""
    from ..uncertainty.sensitivity import DEFAULT_SAMPLES, METHODS, QUANTITIES

    return {
        "distributions": {
            name: {"required": list(req), "optional": list(opt)}
            for name, (req, opt) in PARAMETERS.items()
        },
        "methods": list(METHODS),
        "quantities": list(QUANTITIES),
        "default_samples": {m: DEFAULT_SAMPLES[m] for m in METHODS if DEFAULT_SAMPLES[m]},
        "max_draws": MAX_DRAWS,
        "max_samples": MAX_SAMPLES,
        "max_draw_segments": MAX_DRAW_SEGMENTS,
    }


class UncertaintyCheckRequest(UncertaintyRequest):
    draws: int | None = None
    method: Method | None = None
    samples: int | None = None


def check_answer(body: UncertaintyCheckRequest) -> dict[str, Any]:
    """``{"ok", "problems"}``: what ``POST /api/mc`` or ``/api/sensitivity`` would refuse
    (the scenario, the distributions, the caps and the budget), answered 200 so that the
    page shows a refusal as a message, not a failed request."""
    from .render import scenario_of

    try:
        if body.draws is not None:
            if body.draws < 1:
                raise ScenarioProblemError([f"draws = {body.draws}: give at least 1 draw"])
            check_draws(body.draws)
        if body.method is not None:
            if body.samples is not None and body.samples < 2:
                raise ScenarioProblemError([f"samples = {body.samples}: give at least 2"])
            check_samples(body.method, body.samples)
        scenario_of(body.scenario)
        unc = _uncertain(body.scenario, body.distributions, body.correlate_segments)
        segments = len(unc.scenario.segment)
        if body.draws is not None:
            _check_rows(body.draws, segments, f"draws: {body.draws:,} draws")
        if body.method is not None:
            from ..uncertainty.sensitivity import DEFAULT_SAMPLES

            n = body.samples or DEFAULT_SAMPLES[body.method]
            rows = _sample_rows(body.method, n, len(unc.groups()))
            _check_rows(rows, segments, f"samples: {rows:,} sample rows")
    except ScenarioProblemError as exc:
        return {"ok": False, "problems": list(exc.problems)}
    return {"ok": True, "problems": []}


# ---------------------------------------------------------------------------- routes
def register(app: FastAPI) -> None:
    """``GET /api/uncertainty``, ``POST /api/mc`` and ``POST /api/sensitivity``; the
    analyses run in ``app.state.analyses`` (the app's worker pool)."""
    offered = options()

    @app.get("/api/uncertainty", summary="What the uncertainty panel offers")
    async def api_uncertainty() -> dict[str, Any]:
        """Distributions with their required and optional parameters, sensitivity
        methods and output quantities, default samples and the caps of a request."""
        return offered

    @app.post("/api/uncertainty/check", summary="Would Monte Carlo or sensitivity run? 200")
    async def api_uncertainty_check(body: UncertaintyCheckRequest) -> dict[str, Any]:
        """``{"ok", "problems"}`` of a Monte Carlo (with ``draws``) or sensitivity (with
        ``method`` and ``samples``) request: the refusals of ``/api/mc`` and
        ``/api/sensitivity``, as a 200 answer (the page asks before it runs)."""
        return check_answer(body)

    @app.post("/api/mc", summary="Monte Carlo of a scenario with distributions")
    async def api_mc(body: MonteCarloRequest, request: Request) -> Response:
        """``result``: the JSON of ``skidpc mc --format json``; ``histograms``: production
        and cost per unit over the successful draws (edges, counts, cumulative shares,
        p5/p50/p95); ``segments``: each segment's failure probability and central
        distance and slope; ``profile``: the central trail's horizontal distance and
        elevation at each segment end."""
        check_draws(body.draws)
        args = (body.distributions, body.correlate_segments, body.draws, body.seed, body.units)
        data = await request.app.state.analyses.call(mc_answer, body.scenario, *args)
        return Response(data, media_type="application/json")

    @app.post("/api/sensitivity", summary="Sensitivity: Sobol, Morris or a tornado")
    async def api_sensitivity(body: SensitivityRequest, request: Request) -> Response:
        """``result``: the JSON of ``skidpc sensitivity --format json`` (inputs ranked,
        most important first); ``output``: the quantity's name and unit."""
        check_samples(body.method, body.samples)
        args = (
            body.distributions,
            body.correlate_segments,
            body.method,
            body.output,
            body.samples,
            body.seed,
            body.units,
        )
        data = await request.app.state.analyses.call(sensitivity_answer, body.scenario, *args)
        return Response(data, media_type="application/json")
