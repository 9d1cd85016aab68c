"""ASGI middleware and RFC 9457 problem documents of ``skidpc serve``.

- :class:`RequestGuard`: only requests with one ``Host`` header that is exactly an
  address the server answers for and an optional ``:port`` (localhost, 127.0.0.1, [::1]
  and the ``--host`` given; else 421: :func:`parse_host`), no cross-origin write
  (whatever the method and content type, an ``Origin`` or ``Sec-Fetch-Site`` other than
  the server's own: 403), JSON bodies declared as JSON on the JSON endpoints
  (``text/plain`` there: 415), bodies of at most :data:`MAX_BODY_BYTES` (413) that
  arrive within :data:`BODY_SECONDS` (408), and a JSON text in UTF-8, without a lone
  surrogate, nested at most 32 levels and without a number of more than 1,000 digits
  (:mod:`skidpc.scenario.shape`; else 422 naming the path: :func:`body_refusal`); the size of the
  body for the worker pool's lanes (:data:`REQUEST_BYTES`);
- :class:`SecurityHeaders`: ``Content-Security-Policy`` (assets from the server only, no
  inline script), ``X-Content-Type-Options: nosniff``, ``Referrer-Policy: no-referrer``
  and ``X-Frame-Options: DENY`` on every answer;
- :class:`ServerTiming`: ``Server-Timing: app;dur=<ms>`` on every answer;
- :class:`CatchAll`: an unexpected error becomes a 500 problem without trace, logged
  once (with its trace) on the ``skidpc.web`` logger; every other error answer is logged
  there once, one line at INFO.
"""

from __future__ import annotations

import asyncio
import contextvars
import json
import logging
import re
import time
from collections.abc import Iterable
from typing import Any
from urllib.parse import urlsplit

import anyio
from starlette.responses import Response
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from ..scenario.errors import has_lone_surrogate
from ..scenario.shape import locate_shape_problems, shape_is_fine

MAX_BODY_BYTES = 1_000_000
#: Seconds a client has to send a request's whole body once its headers are in (then
#: 408); uvicorn bounds the headers (see :mod:`.server`).
BODY_SECONDS = 20.0
PROBLEM = "application/problem+json"
LOG = logging.getLogger("skidpc.web")

#: The size of the request body being answered (the worker pool's lane: light or heavy).
REQUEST_BYTES: contextvars.ContextVar[int] = contextvars.ContextVar("request_bytes", default=0)
#: Host names the server always answers for (the loopback interface).
LOOPBACK_HOSTS = ("localhost", "127.0.0.1", "::1")
#: POST endpoints whose body is text (a TOML or JSON file), not a JSON document.
TEXT_ENDPOINTS = frozenset({"/api/import/toml", "/api/draft/open"})
SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS"})
#: POST endpoints taking a multipart upload (GPX, GeoJSON, GeoTIFF files), each with its
#: own body limit in bytes (a DEM is larger than any scenario).
UPLOAD_ENDPOINTS = {
    "/api/profile": 20_000_000,
    "/api/plan": 20_000_000,
    "/api/plan/dem": 20_000_000,
}

#: The page: its script, styles and data from the server only; Plotly sets inline style
#: attributes on its SVG, hence 'unsafe-inline' for styles (never for scripts).
PAGE_CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data:; connect-src 'self'; object-src 'none'; base-uri 'none'; "
    "form-action 'self'; frame-ancestors 'none'"
)
#: FastAPI's interactive documentation (/docs, /redoc) loads Swagger UI or ReDoc from
#: their CDN and starts them with an inline script.
DOCS_CSP = (
    "default-src 'self'; script-src 'self' 'unsafe-inline' https://cdn.jsdelivr.net; "
    "style-src 'self' 'unsafe-inline' https://cdn.jsdelivr.net https://fonts.googleapis.com; "
    "font-src 'self' https://fonts.gstatic.com; img-src 'self' data: https://fastapi.tiangolo.com "
    "https://cdn.redoc.ly; worker-src 'self' blob:; object-src 'none'; base-uri 'none'; "
    "frame-ancestors 'none'"
)
DOCS_PATHS = ("/docs", "/redoc")

_LONE_SURROGATE = re.compile(
    rb"\\u[dD][89abAB][0-9a-fA-F]{2}(?!\\u[dD][c-fC-F][0-9a-fA-F]{2})"
    rb"|(?<!\\u[dD][89abAB][0-9a-fA-F]{2})\\u[dD][c-fC-F][0-9a-fA-F]{2}"
)


class ScenarioProblemError(Exception):
    def __init__(self, problems: list[str], status: int = 422, title: str = "Invalid scenario"):
        super().__init__(problems, status, title)
        self.problems, self.status, self.title = problems, status, title


def problem(
    status: int,
    title: str,
    detail: str,
    errors: list[str] | None = None,
    headers: dict[str, str] | None = None,
) -> Response:
    """An RFC 9457 problem document; ASCII JSON, so a lone surrogate echoed from a
    request is escaped, never an encoding error."""
    body: dict[str, Any] = {
        "type": "about:blank",
        "title": title,
        "status": status,
        "detail": detail,
    }
    if errors is not None:
        body["errors"] = errors
    content = json.dumps(body, separators=(",", ":")).encode("ascii")
    return Response(content, status_code=status, media_type=PROBLEM, headers=headers)


def _header(scope: Scope, name: bytes) -> str | None:
    for key, value in scope.get("headers", []):
        if key == name:
            return str(value.decode("latin-1"))
    return None


#: A ``Host`` header exactly (RFC 9110 7.2): a name or IPv4 address, or an IPv6 address
#: in brackets, then an optional ``:port`` of digits; nothing else (no second value, no
#: user part, no text after the brackets).
_HOST = re.compile(
    r"(?:\[(?P<ip6>[0-9a-f:.]+)\]|(?P<name>[a-z0-9](?:[a-z0-9.-]*[a-z0-9])?))(?::[0-9]{1,5})?",
    re.IGNORECASE,
)


def parse_host(value: str) -> str | None:
    """The host name of a ``Host`` header (lower case, IPv6 without brackets), or None
    when the header is anything but a host and an optional port."""
    match = _HOST.fullmatch(value)
    if match is None:
        return None
    return (match["ip6"] or match["name"]).lower()


def host_name(netloc: str) -> str:
    """The host of a ``--host`` or ``--allow-host`` value, without port or brackets
    (lenient: a request's ``Host`` is read by :func:`parse_host`)."""
    netloc = netloc.strip().lower()
    if netloc.startswith("["):
        return netloc[1 : netloc.find("]")] if "]" in netloc else netloc
    return netloc.rsplit(":", 1)[0] if netloc.count(":") == 1 else netloc


def allowed_hosts(host: str | None = None, extra: Iterable[str] = ()) -> frozenset[str]:
    """The loopback names, the address the server binds (unless a wildcard) and
    ``extra``."""
    names = set(LOOPBACK_HOSTS) | {host_name(h) for h in extra}
    if host and host not in ("0.0.0.0", "::", ""):
        names.add(host_name(host if ":" not in host or host.startswith("[") else f"[{host}]"))
    return frozenset(names)


class HTTPMiddleware:
    """An ASGI middleware for HTTP requests: :meth:`handle` sees each HTTP request; every
    other scope (lifespan, websocket) passes through to the app untouched."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        await self.handle(scope, receive, send)

    async def handle(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Answer (or pass on) one HTTP request."""
        raise NotImplementedError


class RequestGuard(HTTPMiddleware):
    """Host allow-list, same-origin writes, JSON content type, body limit, valid Unicode
    (see the module's docstring)."""

    def __init__(
        self,
        app: ASGIApp,
        hosts: frozenset[str] | None = None,
        body_seconds: float = BODY_SECONDS,
    ) -> None:
        super().__init__(app)
        self.hosts = hosts if hosts is not None else allowed_hosts()
        self.body_seconds = body_seconds

    def refusal(self, scope: Scope) -> Response | None:
        """The problem answering the request's headers, or None when they pass."""
        hosts = [v for k, v in scope.get("headers", []) if k == b"host"]
        host = hosts[0].decode("latin-1").lower() if len(hosts) == 1 else ""
        if parse_host(host) not in self.hosts:
            names = ", ".join(sorted(self.hosts))
            return problem(421, "Unknown host", f"this server answers only for {names}")
        if scope["method"] in SAFE_METHODS:
            return None
        origin = _header(scope, b"origin")
        if origin is not None and (origin == "null" or urlsplit(origin).netloc.lower() != host):
            return problem(403, "Cross-origin request refused", "writes only from this page")
        if (_header(scope, b"sec-fetch-site") or "same-origin") not in ("same-origin", "none"):
            return problem(403, "Cross-origin request refused", "writes only from this page")
        media = (_header(scope, b"content-type") or "").split(";")[0].strip().lower()
        if scope["path"] in UPLOAD_ENDPOINTS:
            if media != "multipart/form-data":
                return problem(415, "Unsupported media type", "send multipart/form-data")
        elif scope["path"] not in TEXT_ENDPOINTS and not (
            media == "application/json" or media.endswith("+json")
        ):
            return problem(415, "Unsupported media type", "send application/json")
        limit = UPLOAD_ENDPOINTS.get(scope["path"], MAX_BODY_BYTES)
        declared = _header(scope, b"content-length")
        if declared is not None and (not declared.isdigit() or int(declared) > limit):
            return _too_big(limit)
        return None

    async def handle(self, scope: Scope, receive: Receive, send: Send) -> None:
        refused = self.refusal(scope)
        if refused is not None:
            await refused(scope, receive, send)
            return
        limit = UPLOAD_ENDPOINTS.get(scope["path"], MAX_BODY_BYTES)
        try:
            body, more = await asyncio.wait_for(_read_body(receive, limit), self.body_seconds)
        except TimeoutError:
            LOG.info(
                "%s %s: no whole body after %g s", scope["method"], scope["path"], self.body_seconds
            )
            await _too_slow(self.body_seconds)(scope, receive, send)
            return
        if body is None:  # over the limit, or a disconnect
            await (_too_big(limit) if more else self.app)(scope, receive, send)
            return
        refused = await body_refusal(scope, body)
        if refused is not None:
            await refused(scope, receive, send)
            return
        REQUEST_BYTES.set(len(body))
        replayed = False

        async def replay() -> Message:
            nonlocal replayed
            if not replayed:
                replayed = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()

        await self.app(scope, replay, send)


def _too_big(limit: int = MAX_BODY_BYTES) -> Response:
    return problem(413, "Request body too large", f"the limit is {limit:,} bytes")


def _too_slow(seconds: float) -> Response:
    return problem(
        408,
        "Request timeout",
        f"the request's body did not arrive within {seconds:g} s",
        headers={"Connection": "close"},
    )


def _refused_body(scope: Scope, title: str, problems: list[str]) -> Response:
    """A body's refusal: a 422 problem, or the 200 answer of the endpoints that answer
    their refusals so (``/api/check``; ``/api/draft/open?refusal=200``)."""
    if scope["path"] == "/api/check":
        data = {"ok": False, "problems": problems, "warnings": []}
    elif scope["path"] == "/api/draft/open" and b"refusal=200" in scope.get("query_string", b""):
        data = {"refused": {"title": title, "errors": problems}}
    else:
        return problem(422, title, "; ".join(problems), problems)
    return Response(json.dumps(data).encode("ascii"), media_type="application/json")


async def body_refusal(scope: Scope, body: bytes) -> Response | None:
    """The refusal of a JSON body with a lone surrogate (it cannot be encoded in an
    answer), nested too deep or with a number too long to read (:mod:`skidpc.scenario.shape`), naming
    the field; None when it passes. A text endpoint's body is JSON when it starts with
    ``{`` (as the endpoint reads it); a TOML file is checked where it is parsed."""
    path = scope["path"]
    if path in UPLOAD_ENDPOINTS or (path in TEXT_ENDPOINTS and body.lstrip()[:1] != b"{"):
        return None
    try:
        body.decode("utf-8")
    except UnicodeDecodeError as exc:  # JSON is UTF-8 (RFC 8259), else a lone surrogate
        return _refused_body(scope, "Invalid text", [f"body: not UTF-8 text (byte {exc.start})"])
    if _may_hold_surrogate(body):  # the regex tries every byte (24 ms a megabyte): a thread
        paths = await anyio.to_thread.run_sync(_lone_surrogate_paths, body)
        if paths:
            return _refused_body(scope, "Invalid text", paths[:50])
    if not shape_is_fine(body):
        # the exact scan is Python: 0.5 s a megabyte, in a thread
        text = body.decode("utf-8", "replace")
        problems = await anyio.to_thread.run_sync(locate_shape_problems, text)
        if problems:
            return _refused_body(scope, "Invalid JSON", problems)
    return None


async def _read_body(receive: Receive, limit: int = MAX_BODY_BYTES) -> tuple[bytes | None, bool]:
    """The whole body (at most the limit); (None, True) over it, (None, False) on a
    disconnect."""
    chunks: list[bytes] = []
    received = 0
    more = True
    while more:
        message = await receive()
        if message["type"] != "http.request":
            return None, False
        chunk = message.get("body", b"")
        received += len(chunk)
        if received > limit:
            return None, True
        chunks.append(chunk)
        more = message.get("more_body", False)
    return b"".join(chunks), False


def _may_hold_surrogate(body: bytes) -> bool:
    """Whether ``body`` has a surrogate's escape (``\\ud800``-``\\udfff``) at all: a
    search in C, a few microseconds for a megabyte; only then is it looked at closely."""
    return b"\\ud" in body or b"\\uD" in body


def _lone_surrogate_paths(body: bytes) -> list[str]:
    """:func:`surrogate_paths` of a body whose escapes include a lone surrogate."""
    return surrogate_paths(body) if _LONE_SURROGATE.search(body) else []


def surrogate_paths(body: bytes) -> list[str]:
    """``title: text with a lone surrogate (not valid Unicode)`` for each such string (or
    key) of a JSON document, by path (segments counted from 1)."""
    try:
        data = json.loads(body)
    except (ValueError, RecursionError):
        return []  # not JSON: the endpoint refuses it
    out: list[str] = []
    stack: list[tuple[str, Any]] = [("", data)]
    while stack:
        path, value = stack.pop()
        if isinstance(value, dict):
            for key, item in value.items():
                sub = f"{path}.{key}" if path else str(key)
                if has_lone_surrogate(str(key)):
                    out.append(f"{_safe(sub)}: a key with a lone surrogate (not valid Unicode)")
                stack.append((sub, item))
        elif isinstance(value, list):
            stack.extend((f"{path}[{i + 1}]", item) for i, item in enumerate(value))
        elif isinstance(value, str) and has_lone_surrogate(value):
            out.append(f"{_safe(path) or 'body'}: text with a lone surrogate (not valid Unicode)")
    return sorted(out)


def _safe(text: str) -> str:
    return text.encode("utf-8", "replace").decode("utf-8")[:200]


class SecurityHeaders(HTTPMiddleware):
    """The security headers of every answer (see the module's docstring)."""

    async def handle(self, scope: Scope, receive: Receive, send: Send) -> None:
        path = scope.get("path", "")
        csp = DOCS_CSP if path.startswith(DOCS_PATHS) else PAGE_CSP
        extra = [
            (b"content-security-policy", csp.encode()),
            (b"x-content-type-options", b"nosniff"),
            (b"referrer-policy", b"no-referrer"),
            (b"x-frame-options", b"DENY"),
        ]

        async def secured(message: Message) -> None:
            if message["type"] == "http.response.start":
                message = {**message, "headers": [*message.get("headers", []), *extra]}
            await send(message)

        await self.app(scope, receive, secured)


class ServerTiming(HTTPMiddleware):
    """ASGI middleware adding ``Server-Timing: app;dur=<ms>`` to every HTTP response: the
    time from the request reaching the app (body included) to the response's start."""

    async def handle(self, scope: Scope, receive: Receive, send: Send) -> None:
        start = time.perf_counter()

        async def timed(message: Message) -> None:
            if message["type"] == "http.response.start":
                ms = (time.perf_counter() - start) * 1000.0
                headers = [*message.get("headers", []), (b"server-timing", b"app;dur=%.3f" % ms)]
                message = {**message, "headers": headers}
            await send(message)

        await self.app(scope, receive, timed)


class CatchAll(HTTPMiddleware):
    """An unexpected error as a 500 problem without trace, logged once with its trace;
    every other error answer logged once, one line (see the module's docstring)."""

    async def handle(self, scope: Scope, receive: Receive, send: Send) -> None:
        started = False
        where = f"{scope.get('method')} {scope.get('path')}"

        async def watched(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
                if message["status"] >= 400:
                    LOG.info("%s answered %s", where, message["status"])
            await send(message)

        try:
            await self.app(scope, receive, watched)
        except Exception:
            LOG.exception("%s failed unexpectedly", where)
            if not started:
                await problem(
                    500,
                    "Internal error",
                    "the analysis failed unexpectedly; please report the scenario that caused it",
                )(scope, receive, send)
