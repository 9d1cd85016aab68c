"""How ``skidpc serve`` runs the app under uvicorn: slow clients time out.

- a connection that does not finish a request's headers within :data:`HEADER_SECONDS`
  of its first byte (or of connecting) is answered 408 and closed, and headers of more
  than :data:`MAX_HEADER_BYTES` 431 (:class:`HeaderDeadline`: uvicorn bounds neither
  under httptools; a client trickling one byte a second would otherwise hold its
  connection for ever);
- an idle keep-alive connection is closed after :data:`KEEP_ALIVE_SECONDS`;
- a body that does not arrive within :data:`.middleware.BODY_SECONDS` of its headers is
  answered 408 (:class:`.middleware.RequestGuard`);
- on SIGTERM or Ctrl+C the analyses running or waiting are answered 503 and the
  workers stopped (:class:`Server`), the other requests in flight get
  :data:`SHUTDOWN_SECONDS` to finish, and the process ends.
"""

from __future__ import annotations

import asyncio
import socket
from collections.abc import Callable
from typing import Any

import uvicorn

#: Seconds from a connection's start (or the first byte of its next request) to the end
#: of the request's headers.
HEADER_SECONDS = 10.0
#: Bytes of one request's headers (then 431 and the connection closed).
MAX_HEADER_BYTES = 65_536
#: Seconds an idle keep-alive connection stays open.
KEEP_ALIVE_SECONDS = 5
#: Seconds a refused connection (408, 431) keeps reading what its client still sends.
LINGER_SECONDS = 2.0
#: Seconds the requests in flight get to finish when the server is stopped.
SHUTDOWN_SECONDS = 5

try:  # uvicorn's default when httptools is installed
    from uvicorn.protocols.http.httptools_impl import HttpToolsProtocol as _Base
except ImportError:  # pragma: no cover - without httptools
    from uvicorn.protocols.http.h11_impl import H11Protocol as _Base  # type: ignore[assignment]

_TOO_LARGE = (
    b"HTTP/1.1 431 Request Header Fields Too Large\r\ncontent-length: 0\r\n"
    b"connection: close\r\n\r\n"
)
_TIMEOUT = (
    b"HTTP/1.1 408 Request Timeout\r\ncontent-type: text/plain; charset=utf-8\r\n"
    b"content-length: 24\r\nconnection: close\r\n\r\nrequest headers too slow"
)


class HeaderDeadline(_Base):
    """uvicorn's HTTP protocol with a deadline on each request's headers."""

    header_seconds = HEADER_SECONDS

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._header_timer: asyncio.TimerHandle | None = None
        self._header_bytes = 0
        self._refused = False  # answered 408 or 431: what the client still sends is dropped
        self._linger: asyncio.TimerHandle | None = None

    def _between_requests(self) -> bool:
        cycle = getattr(self, "cycle", None)
        return cycle is None or bool(cycle.response_complete)

    def _arm(self) -> None:
        if self._header_timer is None:
            self._header_timer = self.loop.call_later(self.header_seconds, self._too_slow)

    def _disarm(self) -> None:
        if self._header_timer is not None:
            self._header_timer.cancel()
            self._header_timer = None

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        super().connection_made(transport)
        self._arm()

    def data_received(self, data: bytes) -> None:
        if self._refused:
            return
        if self._between_requests():
            self._arm()
            self._header_bytes += len(data)
        super().data_received(data)
        if not self._between_requests():  # the headers are in: a request runs
            self._disarm()
            self._header_bytes = 0
        elif self._header_bytes > MAX_HEADER_BYTES and not self.transport.is_closing():
            self._refuse(_TOO_LARGE)

    def connection_lost(self, exc: Exception | None) -> None:
        self._disarm()
        if self._linger is not None:
            self._linger.cancel()
            self._linger = None
        super().connection_lost(exc)

    def _too_slow(self) -> None:
        self._header_timer = None
        if self._between_requests() and not self._refused and not self.transport.is_closing():
            self._refuse(_TIMEOUT)

    def _refuse(self, answer: bytes) -> None:
        """Write ``answer`` and end the connection without losing it: the write side is
        shut at once, and what the client still sends is read and dropped for at most
        :data:`LINGER_SECONDS` before the socket is closed (closing a socket with unread
        data resets the connection, which can discard the answer at the client)."""
        self._disarm()
        self._refused = True
        self.transport.write(answer)
        if self.transport.can_write_eof():
            self.transport.write_eof()
            self._linger = self.loop.call_later(LINGER_SECONDS, self.transport.close)
        else:
            self.transport.close()


def config(app: Any, host: str, port: int, **kwargs: Any) -> uvicorn.Config:
    """The uvicorn configuration of ``skidpc serve`` (``kwargs`` override it)."""
    options: dict[str, Any] = {
        "host": host,
        "port": port,
        "log_level": "warning",
        "http": HeaderDeadline,
        "timeout_keep_alive": KEEP_ALIVE_SECONDS,
        "timeout_graceful_shutdown": SHUTDOWN_SECONDS,
        "h11_max_incomplete_event_size": 16_384,
    }
    return uvicorn.Config(app, **{**options, **kwargs})


class Server(uvicorn.Server):
    """uvicorn's server; when it stops, ``on_stop`` runs first (the app's worker pool
    answers the analyses running or waiting 503 and ends its workers), so the requests
    in flight finish at once instead of running out the graceful-shutdown time."""

    def __init__(self, config: uvicorn.Config, on_stop: Callable[[], None] | None = None):
        super().__init__(config)
        self.on_stop = on_stop

    async def shutdown(self, sockets: list[socket.socket] | None = None) -> None:
        if self.on_stop is not None:
            await asyncio.to_thread(self.on_stop)
        await super().shutdown(sockets)


def listening_socket(host: str, port: int) -> socket.socket:
    """A TCP socket bound to ``host`` (an IPv6 address when it holds ``:``) and ``port``,
    as uvicorn binds one; raises :class:`OSError` (the port in use, an address of
    another machine) before anything is started or announced."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family=family, type=socket.SOCK_STREAM, proto=socket.IPPROTO_TCP)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((host, port))
    except OSError:
        sock.close()
        raise
    sock.set_inheritable(True)
    return sock


def listen_problem(host: str, port: int, error: OSError) -> str:
    """The line that says why ``skidpc serve`` cannot listen on ``host``:``port``."""
    import errno

    if error.errno == errno.EADDRINUSE:
        return f"--port {port}: the port is in use on {host} (another skidpc serve?); give another"
    if error.errno in (errno.EADDRNOTAVAIL, errno.EAFNOSUPPORT):
        return f"--host {host}: not an address of this machine"
    if isinstance(error, socket.gaierror):
        return f"--host {host}: unknown host name ({error.strerror})"
    return f"cannot listen on {host}:{port}: {error.strerror or error}"


def serve(app: Any, host: str, port: int, sock: socket.socket | None = None) -> None:
    """Run ``app`` (its worker pool ``app.state.analyses``) until SIGTERM or Ctrl+C, on
    ``sock`` (:func:`listening_socket`; bound here when None)."""
    pool = getattr(app.state, "analyses", None)
    server = Server(config(app, host, port), pool.stop if pool is not None else None)
    server.run(sockets=[sock if sock is not None else listening_socket(host, port)])
