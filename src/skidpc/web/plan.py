"""The page's plan panel (issue 23, item 6): ``POST /api/plan/dem`` and ``POST /api/plan``.

``/api/plan/dem`` takes a GeoTIFF DEM (file ``dem``) and answers its shaded map, to click
the landings on (:func:`skidpc.plan.web.dem_preview`). ``/api/plan`` takes the DEM, an
optional unit boundary (file ``boundary``, GeoJSON in the DEM's CRS or with a ``crs``
member) and text fields ``scenario`` (the scenario JSON), ``landings`` (JSON ``[[x, y],
...]`` in the DEM's CRS) and ``volume`` (m³/ha, optional), and answers the plan of
:func:`skidpc.plan.plan` as the page draws it: the cost per unit and turn time of every
cell, the reason of every unreachable one, the trail network, the landings, the summary
and each cell's route step (:func:`skidpc.plan.web.plan_with_routes`), from which the page
opens a cell's route as the scenario's segments.

Both are multipart uploads of up to :data:`MAX_UPLOAD_BYTES` (the request guard of
:mod:`.middleware`), computed in the app's worker processes (:class:`.limits.Analyses`,
within its time limit); a grid of more than :data:`.limits.MAX_PLAN_CELLS` cells is refused
(413) before any edge is evaluated. A bad input is a 422 problem with the library's one
line, the uploaded files named by their own names; with ``?refusal=200`` it is answered
200 with ``{"refused": {"title", "errors"}}``, so that the page shows it without a failed
request in the browser's console.
"""

from __future__ import annotations

import json
import math
import re
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse, Response
from starlette.datastructures import UploadFile

from ..units import UnitSystem
from .limits import MAX_PLAN_CELLS, check_raw_size, too_large
from .middleware import UPLOAD_ENDPOINTS, ScenarioProblemError
from .terrain import clipped

PATH, DEM_PATH = "/api/plan", "/api/plan/dem"
MAX_UPLOAD_BYTES = UPLOAD_ENDPOINTS[PATH]
FILE_FIELDS = ("dem", "boundary")
TEXT_FIELDS = ("scenario", "landings", "volume")
#: Landings of one plan, at most.
MAX_LANDINGS = 20
TITLE = "Cannot plan"
#: The cost layer drawn, by unit system: the first volume unit the scenario's weights allow.
COST_ORDER = {"si": ("m3", "mbf", "ccf"), "us": ("mbf", "ccf", "m3")}
COST_LABELS = {"m3": "$/m³", "mbf": "$/MBF", "ccf": "$/CCF"}


def _refuse(line: str, title: str = TITLE) -> ScenarioProblemError:
    return ScenarioProblemError([line[:300]], 422, title)


def _named(message: str, tmp: Path, names: Mapping[str, str]) -> str:
    """A library message with the temporary files named as uploaded, and ``--landing``
    (the command's option) as the panel's landing."""
    for stored, shown in names.items():
        message = message.replace(str(tmp / stored), shown)
    message = re.sub(r"^--landing:? ?", "landing ", message)
    return message.replace(str(tmp) + "/", "")


def _rows(a: Any, digits: int = 6) -> list[list[float | None]]:
    """A 2-D array as rows of numbers rounded to ``digits`` significant digits, None for
    NaN (JSON has no NaN)."""
    return [[_num(v, digits) for v in row] for row in a.tolist()]


def _num(v: float, digits: int = 9) -> float | None:
    if v is None or not math.isfinite(v):
        return None
    return float(f"{v:.{digits}g}")


def _flat(a: Any, digits: int = 9) -> list[float | None]:
    return [_num(v, digits) for v in a.reshape(-1).tolist()]


def _dem_file(files: Mapping[str, tuple[str | None, bytes]], tmp: Path) -> tuple[Path, str]:
    if "dem" not in files:
        raise _refuse("choose an elevation model (a GeoTIFF DEM)", "No DEM")
    name, content = files["dem"]
    path = tmp / "dem.tif"
    path.write_bytes(content)
    return path, (name or "dem.tif")


def dem_answer(files: Mapping[str, tuple[str | None, bytes]]) -> bytes:
    """The answer of ``POST /api/plan/dem`` (runs in a worker process)."""
    from ..plan import PlanError
    from ..plan.web import dem_preview
    from .render import to_json

    with tempfile.TemporaryDirectory(prefix="skidpc-plan-") as folder:
        tmp = Path(folder)
        path, name = _dem_file(files, tmp)
        try:
            d = dem_preview(path)
        except PlanError as exc:
            raise _refuse(_named(str(exc), tmp, {"dem.tif": name}), "Cannot read the DEM") from None
    return to_json(
        {
            **{k: d[k] for k in ("crs", "bounds", "shape", "cell", "step")},
            "name": name,
            "x": _flat(d["x"]),
            "y": _flat(d["y"]),
            "elevation": _rows(d["elevation"]),
            "shade": _rows(d["shade"], 3),
        }
    )


def _landings(text: str | None) -> list[tuple[float, float]]:
    if not text:
        raise _refuse("click at least one landing on the map", "No landing")
    try:
        data = json.loads(text)
    except ValueError:
        raise _refuse("landings: not JSON (give [[x, y], ...])") from None
    if not isinstance(data, list) or not data:
        raise _refuse("click at least one landing on the map", "No landing")
    if len(data) > MAX_LANDINGS:
        raise _refuse(f"landings: {len(data)} given; a plan has at most {MAX_LANDINGS}")
    out = []
    for i, p in enumerate(data, start=1):
        ok = isinstance(p, list) and len(p) == 2
        ok = ok and all(isinstance(v, int | float) and not isinstance(v, bool) for v in p)
        if not ok or not all(math.isfinite(v) for v in p):
            raise _refuse(f"landing {i}: give x and y, two numbers in the DEM's CRS")
        out.append((float(p[0]), float(p[1])))
    return out


def _volume(text: str | None) -> float | None:
    if text is None or text.strip() == "":
        return None
    try:
        v = float(text)
    except ValueError:
        raise _refuse(f"volume: {text[:40]!r} is not a number (m³/ha)") from None
    if not (math.isfinite(v) and v > 0):
        raise _refuse(f"volume: {text[:40]} must be greater than 0 (m³/ha)")
    return v


def _boundary(files: Mapping[str, tuple[str | None, bytes]]) -> tuple[Any, str]:
    if "boundary" not in files:
        return None, ""
    name, content = files["boundary"]
    name = name or "boundary.geojson"
    try:
        data = json.loads(content.decode("utf-8"))
    except (UnicodeDecodeError, ValueError):
        raise _refuse(f"{name}: not GeoJSON (the file is not JSON)") from None
    if not isinstance(data, dict) or "type" not in data:
        raise _refuse(f"{name}: not GeoJSON (no 'type')")
    return data, name


def plan_answer(files: Mapping[str, tuple[str | None, bytes]], form: Mapping[str, str]) -> bytes:
    """The answer of ``POST /api/plan`` (runs in a worker process)."""
    from ..plan import PlanError
    from ..plan.errors import PlanTooLargeError
    from ..plan.web import plan_with_routes
    from .render import scenario_of, to_json

    try:
        raw = json.loads(form.get("scenario") or "")
    except ValueError:
        raise _refuse("scenario: not JSON") from None
    check_raw_size(raw)
    sc = scenario_of(raw)
    landings = _landings(form.get("landings"))
    volume = _volume(form.get("volume"))
    boundary, boundary_name = _boundary(files)
    with tempfile.TemporaryDirectory(prefix="skidpc-plan-") as folder:
        tmp = Path(folder)
        path, name = _dem_file(files, tmp)
        try:
            result, steps = plan_with_routes(
                sc, path, landings, boundary=boundary, volume=volume, max_cells=MAX_PLAN_CELLS
            )
        except PlanTooLargeError as exc:
            raise too_large([str(exc)]) from None
        except PlanError as exc:
            message = _named(str(exc), tmp, {"dem.tif": name})
            if boundary_name and "boundary" in message and name not in message:
                message = f"{boundary_name}: {message}"
            raise _refuse(message) from None
    return to_json(_plan_json(sc.units, raw, result, steps))


def _facts(summary: dict[str, Any], key: str | None, length: str) -> list[dict[str, Any]]:
    """The summary's figures as (quantity, value, unit) rows for the panel."""

    def fact(quantity: str, value: Any, unit: str, digits: int = 4) -> dict[str, Any]:
        return {
            "quantity": quantity,
            "value": _num(value, digits) if value is not None else None,
            "unit": unit,
        }

    facts = [
        fact("Unit area", summary.get("unit_area_ha"), "ha"),
        fact("Reachable area", summary.get("reachable_area_ha"), "ha"),
        fact("Unreachable area", summary.get("unreachable_area_ha"), "ha"),
        fact("Mean skidding distance", summary.get("mean_skid_distance"), length),
        fact("Turns", summary.get("turns"), ""),
        fact("Machine hours", summary.get("machine_hours"), "hr"),
        fact("Cost", summary.get("cost"), "$"),
    ]
    if key:
        facts.append(fact("Cost per unit", summary.get(f"cost_per_{key}"), COST_LABELS[key]))
    facts.append(fact("Trail length", summary.get("trail_length"), length))
    return facts


def _plan_json(u: UnitSystem, raw: dict[str, Any], result: Any, steps: Any) -> dict[str, Any]:
    """The plan's maps, trails, summary and routes as the panel draws them."""
    from ..units import label

    key = next((k for k in COST_ORDER[u] if k in result.cost), None)
    rows, cols = result.shape
    t = result.transform
    trails = result.trails
    sx, sy = divmod_xy(trails.start, cols, t)
    ex, ey = divmod_xy(trails.end, cols, t)
    summary = result.summary
    length = label("trail_length", u)
    first = {
        k: v
        for k, v in dict(raw["segment"][0]).items()
        if k not in ("distance", "slope", "cone_index")
    }
    return {
        "units": u,
        "shape": [rows, cols],
        "x": [float(t.c + (c + 0.5) * t.a) for c in range(cols)],
        "y": [float(t.f + (r + 0.5) * t.e) for r in range(rows)],
        "cost_unit": key,
        "labels": {
            "cost": COST_LABELS[key] if key else "",
            "time": "min",
            "length": length,
            "cone_index": label("pressure", u),
            "rut": label("machine_length", u),
        },
        "cost": _rows(result.cost[key]) if key else None,
        "turn_time": _rows(result.turn_time),
        "skid_distance": _rows(result.skid_distance),
        "reason": result.reason.astype(int).tolist(),
        "reasons": [*result.reasons],
        "trails": {
            "x0": _flat(sx),
            "y0": _flat(sy),
            "x1": _flat(ex),
            "y1": _flat(ey),
            "turns": _flat(trails.turns, 4),
        },
        "landings": [[float(x), float(y)] for x, y in result.landings],
        "summary": summary,
        "facts": _facts(summary, key, length),
        "unreachable_by_reason": summary.get("unreachable_by_reason", {}),
        "route": {
            "parent": steps.parent.tolist(),
            "distance": _flat(steps.distance),
            "slope": _flat(steps.slope),
            "cone_index": _flat(steps.cone_index),
            "segment": first,
        },
    }


def divmod_xy(flat: Any, cols: int, t: Any) -> tuple[Any, Any]:
    """Cell centres (x, y) of flat cell indices on a north-up grid."""
    import numpy as np

    r, c = np.divmod(np.asarray(flat, dtype=np.int64), cols)
    return t.c + (c + 0.5) * t.a, t.f + (r + 0.5) * t.e


async def read_upload(
    request: Request,
) -> tuple[dict[str, tuple[str | None, bytes]], dict[str, str]]:
    """The upload's files and text fields; an empty file input is left out, a field
    given twice, an unknown field or a file under a text field's name is refused."""
    form = await request.form(max_files=len(FILE_FIELDS), max_fields=len(TEXT_FIELDS) + 2)
    files: dict[str, tuple[str | None, bytes]] = {}
    fields: dict[str, str] = {}
    try:
        for key in set(form.keys()):
            values = form.getlist(key)
            if len(values) > 1:
                raise _refuse(
                    f"{clipped(key)}: given {len(values)} times; give it once", "Invalid upload"
                )
            value = values[0]
            if key not in FILE_FIELDS + TEXT_FIELDS:
                raise _refuse(
                    f"{clipped(key)}: not a field of the plan (fields: "
                    f"{', '.join(FILE_FIELDS + TEXT_FIELDS)})",
                    "Invalid upload",
                )
            if isinstance(value, UploadFile):
                if key not in FILE_FIELDS:
                    raise _refuse(f"{key}: give text, not a file", "Invalid upload")
                content = await value.read()
                if content or value.filename:
                    files[key] = (value.filename, content)
            elif key in FILE_FIELDS:
                if value != "":
                    raise _refuse(f"{key}: give a file", "Invalid upload")
            else:
                fields[key] = value
    finally:
        await form.close()
    return files, fields


def dem_body_answer(body: bytes, content_type: str) -> bytes:
    """:func:`dem_answer` of a multipart body, its form read here (in a worker process)."""
    from .terrain import form_of

    return dem_answer(form_of(body, content_type, read_upload, DEM_PATH)[0])


def plan_body_answer(body: bytes, content_type: str) -> bytes:
    """:func:`plan_answer` of a multipart body, its form read here (in a worker process)."""
    from .terrain import form_of

    return plan_answer(*form_of(body, content_type, read_upload, PATH))


def register(app: FastAPI) -> None:
    """``POST /api/plan/dem`` and ``POST /api/plan``, computed in ``app.state.analyses``."""
    body = {
        "requestBody": {
            "content": {"multipart/form-data": {"schema": {"type": "object"}}},
            "required": True,
        }
    }

    async def refusable(request: Request, job: Any) -> Response:
        try:
            data = await job()
        except ScenarioProblemError as exc:
            if request.query_params.get("refusal") != "200" or exc.status not in (413, 422):
                raise
            return JSONResponse({"refused": {"title": exc.title, "errors": exc.problems}})
        return Response(data, media_type="application/json")

    @app.post(DEM_PATH, summary="A DEM's shaded map, to choose the landings", openapi_extra=body)
    async def api_plan_dem(request: Request) -> Response:
        """A multipart form with a GeoTIFF ``dem``: ``{"crs", "bounds", "shape", "cell",
        "step", "name", "x", "y", "elevation", "shade"}`` (rows of every ``step``-th
        cell, at most 200 a side)."""

        async def job() -> bytes:
            body, kind = await request.body(), request.headers.get("content-type", "")
            return bytes(await request.app.state.analyses.call(dem_body_answer, body, kind))

        return await refusable(request, job)

    @app.post(PATH, summary="Plan a harvest unit on a DEM (skidpc plan)", openapi_extra=body)
    async def api_plan(request: Request) -> Response:
        """A multipart form: files ``dem`` and optionally ``boundary``; text fields
        ``scenario`` (JSON), ``landings`` (JSON ``[[x, y], ...]``) and ``volume`` (m³/ha).
        Answers the cost per unit, turn time, skidding distance and reason of every cell,
        the trails, the landings, the summary and each cell's route step."""

        async def job() -> bytes:
            body, kind = await request.body(), request.headers.get("content-type", "")
            return bytes(await request.app.state.analyses.call(plan_body_answer, body, kind))

        return await refusable(request, job)
