"""``skidpc serve``: the local web app (FastAPI under uvicorn, both loaded only here)."""

from __future__ import annotations

from typing import Annotated

import typer

from .common import CatalogOption, console, fail_invalid, say


def open_page(url: str) -> bool:
    """Open ``url`` in the default browser; when none opens (a server without a desktop,
    no browser found), say so on stderr with the address to open by hand."""
    import webbrowser

    try:
        opened = webbrowser.open(url)
    except webbrowser.Error:
        opened = False
    if not opened:
        say(f"--open: no browser opened (none found); open {url} yourself", stderr=True)
    return opened


def serve_command(
    host: Annotated[
        str, typer.Option("--host", help="Interface to bind (default: this machine only).")
    ] = "127.0.0.1",
    port: Annotated[int, typer.Option("--port", min=1, max=65535, help="TCP port.")] = 8765,
    open_browser: Annotated[
        bool, typer.Option("--open", help="Open the page in a browser.")
    ] = False,
    allow_host: Annotated[
        list[str] | None,
        typer.Option(
            "--allow-host",
            help="Another host name the server answers for (repeatable; the loopback "
            "names and --host always).",
        ),
    ] = None,
    catalog: CatalogOption = None,
) -> None:
    """Start the local web app (FastAPI under uvicorn) with the bundled example loaded.

    The server answers only requests addressed to localhost, 127.0.0.1, [::1], the
    --host given and each --allow-host; analyses run in worker processes. Slow
    clients time out; SIGTERM or Ctrl+C gives the requests in flight 5 s, then stops.
    """
    import logging
    import threading

    from .. import __version__
    from ..extras import require

    require("uvicorn")  # the [web] extra named by its server before the app's imports
    require("fastapi")
    from ..scenario import ScenarioError
    from ..web.app import create_app
    from ..web.middleware import allowed_hosts
    from ..web.server import listen_problem, listening_socket, serve

    try:  # before the app and its workers start, and before "serving on" is said
        sock = listening_socket(host, port)
    except OSError as exc:
        raise fail_invalid(listen_problem(host, port, exc)) from None
    log = logging.getLogger("skidpc.web")
    if not log.handlers:
        handler = logging.StreamHandler()
        handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
        log.addHandler(handler)
        log.setLevel(logging.WARNING)
    try:
        application = create_app(catalog, allowed_hosts(host, allow_host or ()))
    except ScenarioError as exc:
        sock.close()
        raise fail_invalid(exc.report()) from None
    url = f"http://{'127.0.0.1' if host in ('0.0.0.0', '::') else host}:{port}/"
    console(stderr=True).print(
        f"skidpc {__version__} serving on {url} (Ctrl+C to stop)", markup=False
    )
    if open_browser:
        threading.Timer(1.0, open_page, (url,)).start()
    serve(application, host, port, sock)  # slow clients time out; SIGTERM stops the workers
