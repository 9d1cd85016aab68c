"""The page's terrain upload (issue 14 item 2): ``POST /api/profile``.

A multipart form with a GPX track (``gpx``), or a GeoJSON or GPX line (``line``) with a
GeoTIFF DEM (``dem``), optionally a cone index raster (``cone_index_raster``), and the
options of ``skidpc profile`` as text fields (``units``, ``segment_length`` or
``slope_break`` with ``min_length``, ``cone_index``, ``soil``, ``traffic``, ``slash``,
``max_rut_depth``, ``reverse``, ``elevation_unit``). The answer is
:func:`skidpc.terrain.profile_from_upload`'s: ``{"units", "segments", "total_distance",
"profile": {"horizontal", "elevation"}}`` in ft (US) or m (SI); a
:class:`~skidpc.terrain.TerrainError` is a 422 problem with its one-line message (the
uploaded files named by their own names).

The body may be up to :data:`MAX_UPLOAD_BYTES` (413 over it; the request guard of
:mod:`.middleware` allows this endpoint that size and the multipart content type), and
the form is read and the profile computed in the app's worker processes
(:class:`.limits.Analyses`), not on the event loop.
"""

from __future__ import annotations

from collections.abc import Callable, Coroutine, Mapping
from typing import Any

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse, Response
from starlette.datastructures import UploadFile
from starlette.exceptions import HTTPException
from starlette.formparsers import MultiPartException

from .limits import too_large
from .middleware import UPLOAD_ENDPOINTS, ScenarioProblemError

PATH = "/api/profile"
#: Bytes of one upload (every file and field together).
MAX_UPLOAD_BYTES = UPLOAD_ENDPOINTS[PATH]
#: The form's file fields (:data:`skidpc.terrain.upload.FILE_FIELDS`, not imported here:
#: the terrain package is loaded in the workers only).
FILE_FIELDS = ("gpx", "line", "dem", "cone_index_raster")
#: Fields of one form, at most.
MAX_FIELDS = 40
UPLOAD_TITLE = "Invalid upload"


def profile_answer(files: Mapping[str, tuple[str | None, bytes]], form: Mapping[str, str]) -> bytes:
    """The answer of ``POST /api/profile`` (runs in a worker process)."""
    from ..terrain import TerrainError, profile_from_upload
    from .render import to_json

    try:
        return to_json(profile_from_upload(files, form))
    except TerrainError as exc:
        raise ScenarioProblemError([str(exc)[:300]], 422, "Invalid trail") from None


def profile_body_answer(body: bytes, content_type: str) -> bytes:
    """:func:`profile_answer` of a multipart body, read here (in a worker process)."""
    return profile_answer(*form_of(body, content_type))


Form = tuple[dict[str, tuple[str | None, bytes]], dict[str, str]]


def form_of(
    body: bytes,
    content_type: str,
    reader: Callable[[Request], Coroutine[Any, Any, Form]] | None = None,
    path: str = PATH,
) -> Form:
    """:func:`read_form` (or ``reader``) of a multipart body given as bytes, outside the
    server: a worker reads an upload's form, not the event loop (20 MB: 0.14 s)."""
    import asyncio

    scope = {
        "type": "http",
        "method": "POST",
        "path": path,
        "query_string": b"",
        "headers": [(b"content-type", content_type.encode("latin-1"))],
    }
    sent = False

    async def receive() -> dict[str, Any]:
        nonlocal sent
        if sent:
            return {"type": "http.disconnect"}
        sent = True
        return {"type": "http.request", "body": body, "more_body": False}

    try:
        return asyncio.run((reader or read_form)(Request(scope, receive)))
    except MultiPartException as exc:
        raise form_refusal(exc.message, exc.__cause__) from None
    except HTTPException as exc:  # the parser's refusal when the scope has an app
        raise form_refusal(str(exc.detail)) from None
    except (ValueError, KeyError) as exc:  # a parser's own (FormParserError), unwrapped
        raise form_refusal("Invalid multipart data.", exc) from None


#: Words of the form parser's refusals of a form larger than the endpoint takes (413).
TOO_LARGE_WORDS = ("Too many", "exceeded maximum size")


def form_refusal(message: str, cause: BaseException | None = None) -> ScenarioProblemError:
    """The refusal of a multipart body the form parser could not read (Starlette's
    ``MultiPartException``: no boundary, a part without a Content-Disposition name, a
    header too long, ...): 422 naming the body and the parser's reason, or 413 for more
    fields, files or bytes in a part than the endpoint takes."""
    reason = clipped(message.strip().rstrip("."))
    reason = PARSER_REASONS.get(reason, reason)
    detail = clipped(str(cause)) if cause is not None and str(cause) else ""
    if detail and isinstance(cause, KeyError):
        detail = f"no {detail}"
    if detail == "Maximum header size exceeded":
        detail = "a part's header, with its field name and file name, is too long"
    if any(words in message for words in TOO_LARGE_WORDS):
        return too_large([f"body: {reason} (a multipart form)"])
    line = f"body: not a multipart/form-data body that can be read: {reason}"
    return ScenarioProblemError([f"{line} ({detail})" if detail else line], 422, UPLOAD_TITLE)


#: The form parser's reasons, as the refusal says them.
PARSER_REASONS = {
    "Missing boundary in multipart": (
        "the Content-Type names no boundary (send multipart/form-data; boundary=...)"
    ),
    'The Content-Disposition header field "name" must be provided': (
        'a part has no Content-Disposition: form-data; name="..." header'
    ),
    "Invalid multipart data": "its parts are malformed",
}


#: Characters of a field name or value echoed in a refusal, at most (then "…").
MAX_ECHO = 100


def clipped(text: str) -> str:
    """``text``'s first line, at most :data:`MAX_ECHO` characters (then "…")."""
    lines = text.strip().splitlines()
    line = lines[0] if lines else ""
    return line if len(line) <= MAX_ECHO else line[: MAX_ECHO - 1] + "…"


async def read_form(request: Request) -> tuple[dict[str, tuple[str | None, bytes]], dict[str, str]]:
    """The upload's files (field → name, bytes) and text fields; an empty file input is
    left out, a field given twice or a file under a text field's name is refused."""
    form = await request.form(max_files=len(FILE_FIELDS), max_fields=MAX_FIELDS)
    files: dict[str, tuple[str | None, bytes]] = {}
    fields: dict[str, str] = {}
    try:
        for key in set(form.keys()):
            values = form.getlist(key)
            if len(values) > 1:
                raise ScenarioProblemError(
                    [f"{clipped(key)}: given {len(values)} times; give it once"], 422, UPLOAD_TITLE
                )
            value = values[0]
            if isinstance(value, UploadFile):
                if key not in FILE_FIELDS:
                    raise ScenarioProblemError(
                        [f"{clipped(key)}: not a file field (files: {', '.join(FILE_FIELDS)})"],
                        422,
                        UPLOAD_TITLE,
                    )
                content = await value.read()
                if content or value.filename:
                    files[key] = (value.filename, content)
            elif key in FILE_FIELDS and value != "":  # an empty file input is no file
                raise ScenarioProblemError([f"{key}: give a file"], 422, UPLOAD_TITLE)
            elif value != "" and key not in FILE_FIELDS:
                fields[key] = value
    finally:
        await form.close()
    if not files:
        raise ScenarioProblemError(
            ["give a GPX track (gpx), or a line (line) and a GeoTIFF DEM (dem)"], 422, "No trail"
        )
    return files, fields


def register(app: FastAPI) -> None:
    """``POST /api/profile``; the profile is computed in ``app.state.analyses``."""

    @app.post(
        PATH,
        summary="Trail profile from an uploaded GPX track or a line on a DEM",
        openapi_extra={
            "requestBody": {
                "content": {"multipart/form-data": {"schema": {"type": "object"}}},
                "required": True,
            }
        },
    )
    async def api_profile(request: Request) -> Response:
        """A multipart form: files ``gpx``, or ``line`` and ``dem``, optionally
        ``cone_index_raster``; the options of ``skidpc profile`` as text fields.
        Answers ``{"units", "segments", "total_distance", "profile": {"horizontal",
        "elevation"}}``, the segments as the ``[[segment]]`` tables of a scenario.

        With ``?refusal=200`` a file the library cannot use is answered 200 with
        ``{"refused": {"title", "errors"}}`` (the page shows it without a failed request
        in the browser's console); otherwise it is a 422 problem."""
        try:
            kind = request.headers.get("content-type", "")
            body = await request.body()  # the form is read in the worker (20 MB: 0.14 s)
            data = await request.app.state.analyses.call(profile_body_answer, body, kind)
        except ScenarioProblemError as exc:
            if request.query_params.get("refusal") != "200" or exc.status != 422:
                raise
            return JSONResponse({"refused": {"title": exc.title, "errors": exc.problems}})
        return Response(data, media_type="application/json")
