"""FastAPI application of ``skidpc serve``.

The app only parses input and renders output: every number and every JSON shape comes
from the library (``skidpc.load``/``run``, :func:`skidpc.analysis.rut_curves`,
:mod:`skidpc.compare`, :mod:`skidpc.report`, :mod:`skidpc.export`,
:func:`skidpc.catalogue.catalogue_json`), and the page takes each field's unit from
:data:`skidpc.scenario.FIELD_QUANTITIES` and :data:`skidpc.units.UNIT_LABELS`
(``/api/fields``). :mod:`.render` picks out what the page shows and computes each
analysis endpoint's answer; :mod:`.limits` runs it in a worker process after checking its
cost; :mod:`.middleware` holds the request guard (host allow-list, same-origin writes,
JSON content type, body limit, valid Unicode), the security and timing headers, the
problem documents and the catch-all for unexpected errors.

Every endpoint validates its body with the same scenario schema as the CLI; invalid input
gives 422 with the same field paths and messages, as RFC 9457 problem details. Request
bodies are limited in size, no file-system path is ever taken from a request (catalogue
machines are looked up by name), and unexpected errors never reach the client as a trace.
Every response carries a ``Server-Timing`` header (``app;dur=`` milliseconds in the app).
No analysis runs on the event loop, and no large body is parsed there: the endpoints
that take a scenario (run, validate, rut-curve, report, maxload, TOML export), the
checks and the drafts pass the body's bytes to a worker (:mod:`.checks`), behind a fair
queue (:class:`.limits.Analyses`); the catalogue, schema and page answer at once while
the workers compute.

:func:`create_app` builds the app from route groups, each a function that registers its
endpoints: errors, pages, runs, catalogue, conversion and files.
"""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

import anyio
from fastapi import FastAPI, Query, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse, Response
from starlette.exceptions import HTTPException as StarletteHTTPException

from .. import __version__
from ..catalogue import Machine, catalogue_json, load_catalogue
from ..compare import machine_operation
from ..scenario import scenario_json_schema, vehicle_from_us
from ..scenario.errors import shown
from . import plan, terrain, trust, uncertainty
from .checks import import_answer, scenario_answer
from .limits import Analyses, capped
from .middleware import (
    BODY_SECONDS,
    MAX_BODY_BYTES,
    PROBLEM,
    CatchAll,
    RequestGuard,
    ScenarioProblemError,
    SecurityHeaders,
    ServerTiming,
    problem,
)
from .payloads import (
    CompareRequest,
    ConvertRequest,
    ExportRequest,
    body_schema,
    compare_answer,
    convert_answer,
    uncertainty_check_answer,
    xlsx_answer,
)
from .render import field_units, init_worker, report_json, rut_curve_json
from .uncertainty import UncertaintyCheckRequest

__all__ = [
    "MAX_BODY_BYTES",
    "PROBLEM",
    "STATIC",
    "Analyses",
    "RequestGuard",
    "ScenarioProblemError",
    "ServerTiming",
    "create_app",
    "field_units",
    "problem",
    "report_json",
    "rut_curve_json",
]

STATIC = resources.files("skidpc.web") / "static"
#: The page's assets: a fixed list, never a path from the request.
ASSETS = {
    "app.js": "text/javascript",
    "core.js": "text/javascript",
    "specs.js": "text/javascript",
    "form.js": "text/javascript",
    "editing.js": "text/javascript",
    "switching.js": "text/javascript",
    "validation.js": "text/javascript",
    "results.js": "text/javascript",
    "maxload.js": "text/javascript",
    "charts.js": "text/javascript",
    "compare.js": "text/javascript",
    "files.js": "text/javascript",
    "app.css": "text/css",
    "example.json": "application/json",
    "uncertainty.js": "text/javascript",
    "terrain.js": "text/javascript",
    "plan.js": "text/javascript",
    "panels.css": "text/css",
}

Units = Literal["us", "si"]
#: The request body of an endpoint taking a scenario (parsed in a worker, not by FastAPI).
SCENARIO: dict[str, Any] = {
    "requestBody": {
        "required": True,
        "content": {
            "application/json": {
                "schema": {"type": "object", "description": "A scenario (see /api/schema)."}
            }
        },
    }
}


def create_app(
    catalog: list[Path] | None = None,
    hosts: frozenset[str] | None = None,
    analyses: Analyses | None = None,
    body_seconds: float = BODY_SECONDS,
) -> FastAPI:
    """The application; ``catalog`` adds user catalogue folders (chosen at start-up only),
    ``hosts`` are the host names it answers for (default: the loopback names, see
    :func:`.middleware.allowed_hosts`), ``analyses`` the worker pool (default: a new one
    of :data:`.limits.WORKERS` and :data:`.limits.LIGHT_WORKERS` processes, started with
    the app or on first use, stopped with it), ``body_seconds`` the time a client has to
    send a request's body (then 408)."""
    # The catalogue is read once, at start-up (here and in each worker).
    machines: dict[str, Machine] = load_catalogue(catalog)
    pool = analyses or Analyses(init_worker, (catalog,))

    @asynccontextmanager
    async def lifespan(_: FastAPI) -> AsyncIterator[None]:
        await anyio.to_thread.run_sync(pool.start)
        yield
        pool.close(wait=True)  # the workers end with the server, nothing left behind

    app = FastAPI(
        title="skidpc",
        version=__version__,
        description="Mobility, production and rut depth of ground-based logging machines. "
        "Scenario and result JSON as the user guide describes them (docs/scenario.md, "
        "docs/results.md).",
        lifespan=lifespan,
    )
    app.state.analyses = pool
    app.add_middleware(CatchAll)  # innermost: sees every error of the app
    app.add_middleware(RequestGuard, hosts=hosts, body_seconds=body_seconds)
    app.add_middleware(SecurityHeaders)
    app.add_middleware(ServerTiming)  # outermost: times the guard too

    register_errors(app)
    register_pages(app)
    register_runs(app, pool)
    register_catalogue(app, machines)
    register_conversion(app, pool)
    register_files(app, pool)
    trust.register(app, machines)  # /api/check, kind defaults, drafts, fair compare
    uncertainty.register(app)  # /api/uncertainty, /api/mc, /api/sensitivity (issue 13)
    register_offloaded(app, pool)  # /api/uncertainty/check in a worker (issue 24)
    terrain.register(app)  # /api/profile: a trail from a GPX track or a line on a DEM
    plan.register(app)  # /api/plan/dem, /api/plan: a harvest unit routed on a DEM (issue 23)
    return app


# ---------------------------------------------------------------------------- errors
def register_errors(app: FastAPI) -> None:
    """Every error as an RFC 9457 problem document, never a trace (an unexpected one is
    :class:`.middleware.CatchAll`'s)."""

    @app.exception_handler(ScenarioProblemError)
    async def _scenario_problem(_: Request, exc: ScenarioProblemError) -> Response:
        problems = capped(exc.problems)
        headers = {"Retry-After": "5"} if exc.status == 503 else None
        return problem(exc.status, exc.title, "; ".join(problems), problems, headers)

    @app.exception_handler(RequestValidationError)
    async def _request_problem(_: Request, exc: RequestValidationError) -> Response:
        errors = capped(
            [
                f"{'.'.join(str(p) for p in e['loc'] if p != 'body') or 'body'}: {e['msg']}"
                for e in exc.errors()
            ]
        )
        return problem(422, "Invalid request", "; ".join(errors), errors)

    @app.exception_handler(StarletteHTTPException)
    async def _http_problem(_: Request, exc: StarletteHTTPException) -> Response:
        return problem(exc.status_code, "Error", str(exc.detail)[:300])


# ---------------------------------------------------------------------------- pages
def register_pages(app: FastAPI) -> None:
    """The page and its assets (Plotly from the installed package)."""

    @app.get("/", response_class=HTMLResponse, include_in_schema=False)
    async def index() -> HTMLResponse:
        return HTMLResponse((STATIC / "index.html").read_text(encoding="utf-8"))

    @app.get("/static/{name}", include_in_schema=False)
    async def static(name: str) -> Response:
        if name == "plotly.min.js":
            import plotly

            path = Path(plotly.__file__).parent / "package_data" / "plotly.min.js"
            return FileResponse(path, media_type="text/javascript")
        if name not in ASSETS:
            return problem(404, "Not found", f"no asset {name!r}")
        return Response((STATIC / name).read_bytes(), media_type=ASSETS[name])


# ---------------------------------------------------------------------------- runs
def json_answer(data: bytes) -> Response:
    return Response(data, media_type="application/json")


def register_runs(app: FastAPI, pool: Analyses) -> None:
    """Running a scenario: result JSON, validation, rut curves, the page's report and the
    maximum-load search (each in a worker process, see :mod:`.limits`)."""

    async def scenario(request: Request, endpoint: str, *args: Any) -> Response:
        """The scenario in the body, parsed and answered in a worker."""
        body = await request.body()
        return json_answer(await pool.call(scenario_answer, endpoint, body, *args))

    @app.post(
        "/api/run", summary="Run a scenario; the contract's result JSON", openapi_extra=SCENARIO
    )
    async def api_run(request: Request, units: Units | None = None) -> Response:
        return await scenario(request, "run", units)

    @app.post(
        "/api/validate", summary="Validate a scenario without running it", openapi_extra=SCENARIO
    )
    async def api_validate(request: Request) -> Response:
        """``{"valid": true, "kind", "segments", "units"}``."""
        return await scenario(request, "validate")

    @app.post(
        "/api/rut-curve",
        summary="Rut depth after each round trip, per segment",
        openapi_extra=SCENARIO,
    )
    async def api_rut_curve(
        request: Request,
        units: Units | None = None,
        rut_first: Annotated[int, Query(ge=1)] | None = None,
        rut_count: Annotated[int, Query(ge=1, le=10_000)] | None = None,
    ) -> Response:
        """The JSON of ``skidpc rut --format json``, with the run's result JSON under
        ``result`` (``segments`` null when the run stopped before the rut analysis). With
        ``rut_count``, only the curves of segments ``rut_first`` (1) to ``rut_first +
        rut_count - 1`` and of the 10 segments that reach their limit first."""
        return await scenario(request, "rut-curve", units, rut_first, rut_count)

    @app.post(
        "/api/report",
        summary="A run as the page shows it (one evaluation)",
        openapi_extra=SCENARIO,
    )
    async def api_report(
        request: Request,
        units: Units | None = None,
        rut_first: Annotated[int, Query(ge=1)] | None = None,
        rut_count: Annotated[int, Query(ge=1, le=10_000)] | None = None,
    ) -> Response:
        """The result JSON with the results grid, production summary, braking rows, rut
        curves and trail profile rendered by the library (``skidpc.report``,
        ``skidpc.export``); ``rut_first`` and ``rut_count`` as /api/rut-curve. The
        maximum-load search is not run here: see /api/maxload."""
        return await scenario(request, "report", units, rut_first, rut_count)

    @app.post(
        "/api/maxload",
        summary="The largest turn weight that passes (C-3)",
        openapi_extra=SCENARIO,
    )
    async def api_maxload(request: Request, units: Units | None = None) -> Response:
        """The ``max_load`` JSON of ``skidpc run`` (C-3 of the model reference) for the scenario,
        in its units (or ``units``): the trail's maximum turn weight, the binding
        constraint and segment, the minimum turn weight, ``contiguous``, each segment's
        own maximum and the summary at the maximum. The scenario's ``[max_load]`` table
        gives the settings; without one, the defaults apply."""
        return await scenario(request, "maxload", units)


# ---------------------------------------------------------------------------- catalogue
def register_catalogue(app: FastAPI, machines: dict[str, Machine]) -> None:
    """The catalogue, the unit table and the schema (each built once, at start-up)."""
    listing = catalogue_json(machines)
    entries = {row["name"]: row for row in listing}
    listing_json = JSONResponse(listing).body
    fields_json = JSONResponse(field_units()).body
    schema_json = JSONResponse(scenario_json_schema()).body

    @app.get("/api/vehicles", summary="The vehicle catalogue")
    async def api_vehicles() -> Response:
        """The rows of ``skidpc vehicles --format json``."""
        return Response(listing_json, media_type="application/json")

    @app.get("/api/vehicles/{name}", summary="One catalogue machine and its [vehicle] table")
    async def api_vehicle(name: str, units: Units = "us") -> dict[str, Any]:
        """The machine's row of ``skidpc vehicles --format json`` with its ``[vehicle]``
        table in ``units`` (the catalogue is in US units)."""
        m = machines.get(name)
        if m is None:
            raise StarletteHTTPException(404, f"no catalogue machine named {shown(name)}")
        # its hourly cost and turn weight in `units`, as Compare runs it (one machine, one
        # cost wherever it is shown), and where each comes from
        operation, origin = machine_operation(m.operation, units)
        return {
            **entries[name],
            "units": units,
            "vehicle": vehicle_from_us(m.vehicle, units),
            "operation": operation,
            "operation_origin": origin,
        }

    @app.get("/api/fields", summary="Each scenario field's unit kind and each kind's labels")
    async def api_fields() -> Response:
        """``{"fields": {"vehicle.weight": "weight", ...}, "labels": {"weight": {"us":
        "lb", "si": "kg"}, ...}}``: what the page shows beside each field."""
        return Response(fields_json, media_type="application/json")

    @app.get("/api/schema", summary="JSON Schema of the scenario")
    async def api_schema() -> Response:
        """As ``skidpc schema``; each numeric field's unit kind is its ``x-unit``."""
        return Response(schema_json, media_type="application/json")


# ---------------------------------------------------------------------------- conversion
def register_conversion(app: FastAPI, pool: Analyses) -> None:
    """Unit conversion and the comparison of catalogue machines on one trail."""

    @app.post(
        "/api/convert",
        summary="The same scenario in other units",
        openapi_extra=body_schema(ConvertRequest),
    )
    async def api_convert(request: Request) -> Response:
        return json_answer(await pool.call(convert_answer, await request.body()))

    @app.post(
        "/api/compare",
        summary="One trail with several catalogue machines",
        openapi_extra=body_schema(CompareRequest),
    )
    async def api_compare(request: Request) -> Response:
        return json_answer(await pool.call(compare_answer, await request.body()))


def register_offloaded(app: FastAPI, pool: Analyses) -> None:
    """``POST /api/uncertainty/check`` answered in a worker: :mod:`.uncertainty`
    registers it on the event loop, where a trail of invalid segments stalls every other
    request for seconds; its route is replaced by one calling the same answer
    (:func:`.uncertainty.check_answer`) in a worker process."""
    path = "/api/uncertainty/check"
    app.router.routes[:] = [r for r in app.router.routes if getattr(r, "path", None) != path]

    @app.post(
        path,
        summary="Would Monte Carlo or sensitivity run? 200",
        openapi_extra=body_schema(UncertaintyCheckRequest),
    )
    async def api_uncertainty_check(request: Request) -> Response:
        """``{"ok", "problems"}`` of a Monte Carlo (with ``draws``) or sensitivity (with
        ``method`` and ``samples``) request: the refusals of ``/api/mc`` and
        ``/api/sensitivity``, as a 200 answer (the page asks before it runs)."""
        return json_answer(await pool.call(uncertainty_check_answer, await request.body()))


# ---------------------------------------------------------------------------- files
def register_files(app: FastAPI, pool: Analyses) -> None:
    """Excel export, TOML export and import."""

    @app.post(
        "/api/export/xlsx",
        summary="The analysis as an Excel workbook",
        openapi_extra=body_schema(ExportRequest),
    )
    async def api_export_xlsx(request: Request) -> Response:
        return Response(
            await pool.call(xlsx_answer, await request.body()),
            media_type="application/vnd.openxmlformats-officedocument.spreadsheetml.sheet",
            headers={"Content-Disposition": 'attachment; filename="skidpc.xlsx"'},
        )

    @app.post("/api/export/toml", summary="The scenario as a TOML file", openapi_extra=SCENARIO)
    async def api_export_toml(request: Request) -> Response:
        body = await request.body()
        return Response(
            await pool.call(scenario_answer, "toml", body),
            media_type="application/toml",
            headers={"Content-Disposition": 'attachment; filename="scenario.toml"'},
        )

    @app.post("/api/import/toml", summary="Parse an uploaded TOML (or JSON) scenario")
    async def api_import(request: Request) -> Response:
        """The scenario JSON of a TOML or JSON text (any content type)."""
        return json_answer(await pool.call(import_answer, await request.body()))
