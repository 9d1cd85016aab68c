"""FastAPI application of ``skidpc serve``.

The app only parses input and renders output: every number and every JSON shape comes
from the library (``skidpc.load``/``run``, :func:`skidpc.analysis.rut_curves`,
:mod:`skidpc.compare`, :mod:`skidpc.report`, :mod:`skidpc.export`,
:func:`skidpc.catalogue.catalogue_json`), and the page takes each field's unit from
:data:`skidpc.scenario.FIELD_QUANTITIES` and :data:`skidpc.units.UNIT_LABELS`
(``/api/fields``).

Every endpoint validates its body with the same scenario schema as the CLI; invalid input
gives 422 with the same field paths and messages, as RFC 9457 problem details. Request
bodies are limited in size, no file-system path is ever taken from a request (catalogue
machines are looked up by name), and unexpected errors never reach the client as a trace.
Every response carries a ``Server-Timing`` header (``app;dur=`` milliseconds in the app).
"""

from __future__ import annotations

import json
import tempfile
import time
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import tomli_w
from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse, Response
from pydantic import BaseModel, ConfigDict, Field
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from .. import __version__
from ..analysis import rut_curves
from ..api import load, run
from ..catalogue import Machine, catalogue_json, load_catalogue
from ..compare import compare, with_machine
from ..export import Trail, rut_curve_data, write_workbook
from ..report import grid_rows, summary_rows
from ..results import RunResult
from ..scenario import (
    FIELD_QUANTITIES,
    Scenario,
    ScenarioError,
    scenario_in_units,
    scenario_json_schema,
    vehicle_from_us,
)
from ..trail import profile
from ..units import UNIT_LABELS, label

MAX_BODY_BYTES = 1_000_000
PROBLEM = "application/problem+json"
STATIC = resources.files("skidpc.web") / "static"


class ScenarioProblemError(Exception):
    def __init__(self, problems: list[str], status: int = 422, title: str = "Invalid scenario"):
        self.problems, self.status, self.title = problems, status, title


def problem(status: int, title: str, detail: str, errors: list[str] | None = None) -> JSONResponse:
    body: dict[str, Any] = {
        "type": "about:blank",
        "title": title,
        "status": status,
        "detail": detail,
    }
    if errors is not None:
        body["errors"] = errors
    return JSONResponse(body, status_code=status, media_type=PROBLEM)


class BodyLimit:
    """ASGI middleware refusing request bodies over :data:`MAX_BODY_BYTES` (413), whether
    declared by Content-Length or streamed."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        too_big = problem(413, "Request body too large", f"the limit is {MAX_BODY_BYTES:,} bytes")
        headers = dict(scope.get("headers", []))
        declared = headers.get(b"content-length")
        if declared is not None and (not declared.isdigit() or int(declared) > MAX_BODY_BYTES):
            await too_big(scope, receive, send)
            return
        # Read the whole body first (at most the limit), then replay it to the app.
        chunks: list[bytes] = []
        received = 0
        more = True
        while more:
            message = await receive()
            if message["type"] != "http.request":
                await self.app(scope, receive, send)  # a disconnect: let the app see it
                return
            chunk = message.get("body", b"")
            received += len(chunk)
            if received > MAX_BODY_BYTES:
                await too_big(scope, receive, send)
                return
            chunks.append(chunk)
            more = message.get("more_body", False)
        body = b"".join(chunks)
        replayed = False

        async def replay() -> Message:
            nonlocal replayed
            if not replayed:
                replayed = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()

        await self.app(scope, replay, send)


class ServerTiming:
    """ASGI middleware adding ``Server-Timing: app;dur=<ms>`` to every HTTP response: the
    time from the request reaching the app (body included) to the response's start."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        start = time.perf_counter()

        async def timed(message: Message) -> None:
            if message["type"] == "http.response.start":
                ms = (time.perf_counter() - start) * 1000.0
                headers = [*message.get("headers", []), (b"server-timing", b"app;dur=%.3f" % ms)]
                message = {**message, "headers": headers}
            await send(message)

        await self.app(scope, receive, timed)


def field_units() -> dict[str, Any]:
    """Each scenario field's unit kind (``"vehicle.weight": "weight"``; sections
    ``vehicle``, ``tires``, ``gears``, ``operation``, ``segment``) and each kind's label
    in US and SI units: what the page shows beside a field, declared once in the schema."""
    return {
        "fields": {f"{section}.{name}": kind for (section, name), kind in FIELD_QUANTITIES.items()},
        "labels": {kind: {"us": us, "si": si} for kind, (us, si) in UNIT_LABELS.items()},
    }


def rut_curve_json(
    result: RunResult, curves: list[Any] | None, limits: list[float] | None
) -> dict[str, Any]:
    """The rut curves as ``skidpc rut --format json``; ``segments`` is null when the rut
    analysis did not run (the run stopped before it: see the result's diagnostics)."""
    if curves is None or limits is None or result.rut is None:
        return {
            "units": result.units,
            "rut_unit": label("machine_length", result.units),
            "segments": None,
        }
    return rut_curve_data(result, curves, limits)


def report_json(sc: Scenario, units: Literal["us", "si"] | None) -> dict[str, Any]:
    """What the page shows of a run, rendered by the library from one evaluation: the
    result JSON, the results grid and the production summary as rows (the tables of
    ``skidpc run``), the rut curves (when the scenario asks for rut depth), the trail
    profile and the unit labels of the result's system."""
    result, curves, limits = rut_curves(sc, units)
    u = result.units

    def rows(items: list[Any], values: str) -> list[dict[str, Any]]:
        return [{"quantity": q, "unit": unit, values: v, "decimals": d} for q, unit, v, d in items]

    segments = scenario_in_units(sc, u)["segment"]  # every segment, reached or not
    trail = profile([s["distance"] for s in segments], [s["slope"] for s in segments])
    return {
        "result": result.to_dict(),
        "grid": rows(grid_rows(result), "values"),
        "summary": rows(summary_rows(result), "value"),
        "rut": rut_curve_json(result, curves, limits) if sc.wants_rut else None,
        "profile": {
            "horizontal": trail.horizontal.tolist(),
            "elevation": trail.elevation.tolist(),
        },
        "labels": {kind: label(kind, u) for kind in UNIT_LABELS},
    }


class CompareRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")
    scenario: dict[str, Any]
    presets: list[str] = Field(min_length=2, max_length=8)
    units: Literal["us", "si"] | None = None


class ConvertRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")
    scenario: dict[str, Any]
    units: Literal["us", "si"]


class ExportRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")
    scenario: dict[str, Any]
    units: Literal["us", "si"] | None = None


def create_app(catalog: list[Path] | None = None) -> FastAPI:
    """The application; ``catalog`` adds user catalogue folders (chosen at start-up only)."""
    app = FastAPI(
        title="skidpc",
        version=__version__,
        description="Mobility, production and rut depth of ground-based logging machines. "
        "Scenario and result JSON as in the scenario-format contract.",
    )
    app.add_middleware(BodyLimit)
    app.add_middleware(ServerTiming)  # outermost: times the body limit too
    # The catalogue and the page's unit table are read once, at start-up.
    machines: dict[str, Machine] = load_catalogue(catalog)
    listing = catalogue_json(machines)
    entries = {row["name"]: row for row in listing}
    listing_json = JSONResponse(listing).body
    fields_json = JSONResponse(field_units()).body
    schema_json = JSONResponse(scenario_json_schema()).body

    def preset(name: str) -> dict[str, Any] | None:
        m = machines.get(name)
        return dict(m.vehicle) if m else None

    def scenario_of(raw: Any) -> Scenario:
        try:
            return load(raw, preset)
        except ScenarioError as exc:
            raise ScenarioProblemError(exc.problems) from None

    @app.exception_handler(ScenarioProblemError)
    async def _scenario_problem(_: Request, exc: ScenarioProblemError) -> JSONResponse:
        return problem(exc.status, exc.title, "; ".join(exc.problems), exc.problems)

    @app.exception_handler(RequestValidationError)
    async def _request_problem(_: Request, exc: RequestValidationError) -> JSONResponse:
        errors = [
            f"{'.'.join(str(p) for p in e['loc'] if p != 'body') or 'body'}: {e['msg']}"
            for e in exc.errors()
        ]
        return problem(422, "Invalid request", "; ".join(errors), errors)

    @app.exception_handler(StarletteHTTPException)
    async def _http_problem(_: Request, exc: StarletteHTTPException) -> JSONResponse:
        return problem(exc.status_code, "Error", str(exc.detail))

    @app.exception_handler(Exception)
    async def _internal(_: Request, exc: Exception) -> JSONResponse:  # pragma: no cover
        return problem(
            500,
            "Internal error",
            "the analysis failed unexpectedly; please report the scenario that caused it",
        )

    # ------------------------------------------------------------------ pages and assets
    @app.get("/", response_class=HTMLResponse, include_in_schema=False)
    async def index() -> HTMLResponse:
        return HTMLResponse((STATIC / "index.html").read_text(encoding="utf-8"))

    @app.get("/static/{name}", include_in_schema=False)
    async def static(name: str) -> Response:
        allowed = {
            "app.js": "text/javascript",
            "app.css": "text/css",
            "example.json": "application/json",
        }
        if name == "plotly.min.js":
            import plotly

            path = Path(plotly.__file__).parent / "package_data" / "plotly.min.js"
            return FileResponse(path, media_type="text/javascript")
        if name not in allowed:  # a fixed list: never a path from the request
            return problem(404, "Not found", f"no asset {name!r}")
        return Response((STATIC / name).read_bytes(), media_type=allowed[name])

    # ------------------------------------------------------------------ API
    @app.post("/api/run", summary="Run a scenario; the contract's result JSON")
    async def api_run(
        scenario: dict[str, Any], units: Literal["us", "si"] | None = None
    ) -> JSONResponse:
        return JSONResponse(run(scenario_of(scenario), units).to_dict())

    @app.post("/api/validate", summary="Validate a scenario without running it")
    async def api_validate(scenario: dict[str, Any]) -> dict[str, Any]:
        sc = scenario_of(scenario)
        return {"valid": True, "kind": sc.kind, "segments": len(sc.segment), "units": sc.units}

    @app.post("/api/rut-curve", summary="Rut depth after each round trip, per segment")
    async def api_rut_curve(
        scenario: dict[str, Any], units: Literal["us", "si"] | None = None
    ) -> dict[str, Any]:
        """The JSON of ``skidpc rut --format json``, with the run's result JSON under
        ``result`` (``segments`` null when the run stopped before the rut analysis)."""
        sc = scenario_of(scenario)
        if not sc.wants_rut:
            raise ScenarioProblemError(["segment: rut depth needs max_rut_depth on every segment"])
        result, curves, limits = rut_curves(sc, units)
        return {**rut_curve_json(result, curves, limits), "result": result.to_dict()}

    @app.post("/api/report", summary="A run as the page shows it (one evaluation)")
    async def api_report(
        scenario: dict[str, Any], units: Literal["us", "si"] | None = None
    ) -> JSONResponse:
        """The result JSON with the results grid, production summary, rut curves and
        trail profile rendered by the library (``skidpc.report``, ``skidpc.export``)."""
        return JSONResponse(report_json(scenario_of(scenario), units))

    @app.get("/api/vehicles", summary="The vehicle catalogue")
    async def api_vehicles() -> Response:
        """The rows of ``skidpc vehicles --format json``."""
        return Response(listing_json, media_type="application/json")

    @app.get("/api/vehicles/{name}", summary="One catalogue machine and its [vehicle] table")
    async def api_vehicle(name: str, units: Literal["us", "si"] = "us") -> dict[str, Any]:
        """The machine's row of ``skidpc vehicles --format json`` with its ``[vehicle]``
        table in ``units`` (the catalogue is in US units)."""
        m = machines.get(name)
        if m is None:
            raise StarletteHTTPException(404, f"no catalogue machine named {name!r}")
        return {**entries[name], "units": units, "vehicle": vehicle_from_us(m.vehicle, units)}

    @app.get("/api/fields", summary="Each scenario field's unit kind and each kind's labels")
    async def api_fields() -> Response:
        """``{"fields": {"vehicle.weight": "weight", ...}, "labels": {"weight": {"us":
        "lb", "si": "kg"}, ...}}``: what the page shows beside each field."""
        return Response(fields_json, media_type="application/json")

    @app.get("/api/schema", summary="JSON Schema of the scenario")
    async def api_schema() -> Response:
        """As ``skidpc schema``; each numeric field's unit kind is its ``x-unit``."""
        return Response(schema_json, media_type="application/json")

    @app.post("/api/convert", summary="The same scenario in other units")
    async def api_convert(body: ConvertRequest) -> dict[str, Any]:
        return scenario_in_units(scenario_of(body.scenario), body.units)

    @app.post("/api/compare", summary="One trail with several catalogue machines")
    async def api_compare(body: CompareRequest) -> dict[str, Any]:
        unknown = [p for p in body.presets if p not in machines]
        if unknown:
            raise ScenarioProblemError(
                [f"presets: no catalogue machine named {p!r}" for p in unknown]
            )
        scenario_of(body.scenario)  # the trail itself must be valid
        try:
            scenarios = [
                (p, with_machine(body.scenario, p, preset, "scenario")) for p in body.presets
            ]
        except ScenarioError as exc:
            raise ScenarioProblemError(exc.problems) from None
        return compare(scenarios, body.units).to_dict()

    @app.post("/api/export/xlsx", summary="The analysis as an Excel workbook")
    async def api_export_xlsx(body: ExportRequest) -> Response:
        sc = scenario_of(body.scenario)
        result, curves, limits = rut_curves(sc, body.units)
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "skidpc.xlsx"
            write_workbook([Trail(sc.title or "scenario", sc, result, curves, limits)], out)
            data = out.read_bytes()
        return Response(
            data,
            media_type="application/vnd.openxmlformats-officedocument.spreadsheetml.sheet",
            headers={"Content-Disposition": 'attachment; filename="skidpc.xlsx"'},
        )

    @app.post("/api/export/toml", summary="The scenario as a TOML file")
    async def api_export_toml(scenario: dict[str, Any]) -> Response:
        sc = scenario_of(scenario)
        data = sc.model_dump(exclude_none=True)
        text = tomli_w.dumps(data)
        return Response(
            text,
            media_type="application/toml",
            headers={"Content-Disposition": 'attachment; filename="scenario.toml"'},
        )

    @app.post("/api/import/toml", summary="Parse an uploaded TOML (or JSON) scenario")
    async def api_import(request: Request) -> dict[str, Any]:
        raw = await request.body()
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise ScenarioProblemError(["the file is not UTF-8 text"]) from None
        try:
            data = json.loads(text) if text.lstrip().startswith("{") else tomllib.loads(text)
        except (json.JSONDecodeError, tomllib.TOMLDecodeError) as exc:
            raise ScenarioProblemError([f"neither TOML nor JSON: {exc}"]) from None
        scenario_of(data)
        return data

    return app
