"""Shared fixtures: the worked cases of the spec and scenario builders."""

from __future__ import annotations

import copy
import os
import socket
import tempfile
import threading
import time
import tomllib
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from hypothesis import settings
from hypothesis.configuration import set_hypothesis_home_dir

# Tests write only to temporary folders: no example database, and hypothesis's own
# caches in a temporary folder rather than ``.hypothesis/`` in the checkout.
settings.register_profile("skidpc", database=None)
settings.load_profile("skidpc")
set_hypothesis_home_dir(tempfile.mkdtemp(prefix="skidpc-hypothesis-"))

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def _find_cases() -> Path:
    """The spec's worked cases: ``shared/spec/cases`` beside the checkout, or the copy in
    ``tests/cases``."""
    for candidate in (ROOT.parent / "shared" / "spec" / "cases", ROOT / "tests" / "cases"):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError("worked cases not found")


CASES = _find_cases()


def benchmark_module(name: str) -> Any:
    """A script of ``benchmarks/`` imported as a module (the fuzzers' seeded subsets),
    registered as ``skidpc_<name>`` so that its dataclasses and workers can find it."""
    import importlib.util
    import sys

    spec = importlib.util.spec_from_file_location(
        f"skidpc_{name}", ROOT / "benchmarks" / f"{name}.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[f"skidpc_{name}"] = module
    spec.loader.exec_module(module)
    return module


def load_toml(path: Path) -> dict[str, Any]:
    with path.open("rb") as f:
        return tomllib.load(f)


@pytest.fixture
def cable_raw() -> dict[str, Any]:
    """The cable skidder worked case as plain data, to modify per test."""
    return copy.deepcopy(load_toml(CASES / "cable_skidder_us.toml"))


@pytest.fixture
def tracked_raw() -> dict[str, Any]:
    return copy.deepcopy(load_toml(CASES / "tracked_small_fine_single.toml"))


# ---------------------------------------------------------------------------- browser tests
CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def base_url() -> Iterator[str]:
    """The app under uvicorn in a background thread."""
    import uvicorn

    from skidpc.web.app import create_app

    port = _free_port()
    config = uvicorn.Config(create_app(), host="127.0.0.1", port=port, log_level="warning")
    server = uvicorn.Server(config)
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 20
    while not server.started:
        if time.monotonic() > deadline or not thread.is_alive():
            raise RuntimeError("the skidpc app did not start under uvicorn")
        time.sleep(0.05)
    yield f"http://127.0.0.1:{port}"
    server.should_exit = True
    thread.join(timeout=10)


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    if not CHROMIUM.exists():
        pytest.fail(
            f"{CHROMIUM} is missing: the browser tests need Debian's chromium "
            "(apt-get install -y chromium); Playwright must not download a browser"
        )
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        rate = _cpu_throttle()
        yield _ThrottledBrowser(b, rate) if rate else b
        b.close()


class _ReportPlugin:
    """Keeps each test's call report on the item, for the screenshot on failure."""

    @pytest.hookimpl(wrapper=True, tryfirst=True)
    def pytest_runtest_makereport(self, item: pytest.Item, call: Any) -> Any:
        report = yield
        setattr(item, f"rep_{report.when}", report)
        return report


@pytest.fixture(scope="module")
def _report_plugin(request: pytest.FixtureRequest) -> Iterator[None]:
    """:class:`_ReportPlugin` registered while a module's pages are open."""
    pm = request.config.pluginmanager
    plugin = _ReportPlugin()
    pm.register(plugin, "skidpc-browser-reports")
    yield
    pm.unregister(plugin)


@dataclass(frozen=True)
class PageSetup:
    """How the :func:`page` of a browser test module opens, given as the module's
    ``PAGE_SETUP`` (default: this class's defaults).

    ``csp``: under the page's Content-Security-Policy (else bypassed, for Playwright's
    ``wait_for_function`` string predicates, which it evaluates with eval, which the policy
    forbids; ``test_the_page_runs_under_its_csp`` runs the page with its policy);
    ``sections``: the ids of the panels whose ``data-ready`` the page waits for besides
    the page's own."""

    csp: bool = False
    sections: tuple[str, ...] = ()


@pytest.fixture
def page(
    browser: Any,
    base_url: str,
    request: pytest.FixtureRequest,
    tmp_path: Path,
    _report_plugin: None,
) -> Iterator[Any]:
    """A fresh page (empty localStorage) with the app loaded and ready, as the module's
    :class:`PageSetup` says. ``page.js_errors`` collects uncaught exceptions;
    ``page.noise`` collects them, console errors and HTTP error answers (policy
    violations and failed requests included). A failing test saves a screenshot as
    ``failure.png`` in its ``tmp_path``."""
    setup: PageSetup = getattr(request.module, "PAGE_SETUP", PageSetup())
    context = browser.new_context(
        accept_downloads=True, viewport={"width": 1280, "height": 900}, bypass_csp=not setup.csp
    )
    pg = context.new_page()
    errors: list[str] = []
    noise: list[str] = []

    def page_error(exc: Any) -> None:
        errors.append(str(exc))
        noise.append(str(exc))

    pg.on("pageerror", page_error)
    pg.on("console", lambda m: noise.append(m.text) if m.type == "error" else None)
    pg.on("response", lambda r: noise.append(f"{r.status} {r.url}") if r.status >= 400 else None)
    pg.goto(base_url + "/")
    pg.wait_for_selector("body[data-ready='true']", timeout=30_000)
    for section in setup.sections:
        pg.wait_for_selector(f"#{section}[data-ready='true']", timeout=30_000)
    pg.js_errors = errors
    pg.noise = noise
    yield pg
    rep = getattr(request.node, "rep_call", None)
    if rep is None or rep.failed:
        try:
            pg.screenshot(path=str(tmp_path / "failure.png"), full_page=True)
        except Exception as exc:  # the page may be gone; the failure itself matters more
            print(f"no screenshot: {exc}")
    context.close()


def wait_valid(page: Any) -> None:
    """Wait until the page's scenario is valid (its Run button enabled)."""
    page.wait_for_function("() => !document.getElementById('run').disabled", timeout=15_000)


def run(page: Any) -> None:
    """Run the page's scenario and wait for its results."""
    wait_valid(page)
    page.click("#run")
    page.wait_for_function(
        "() => !document.getElementById('results').hidden && "
        "document.getElementById('status').textContent.startsWith('Run complete')",
        timeout=30_000,
    )


# A slow machine on demand: SKIDPC_TEST_CPU_THROTTLE=N runs every page of the browser tests
# N times slower (Chromium's CPU throttling, as DevTools does), to bring out the timing races
# a slower CI machine meets. Unset (the default), the browser is Playwright's own.
def _cpu_throttle() -> float:
    text = os.environ.get("SKIDPC_TEST_CPU_THROTTLE", "").strip()
    if not text:
        return 0.0
    rate = float(text)
    if rate < 1:
        raise ValueError(f"SKIDPC_TEST_CPU_THROTTLE={text}: a slow-down factor of 1 or more")
    return rate if rate > 1 else 0.0


class _ThrottledContext:
    """A browser context whose new pages run under CPU throttling."""

    def __init__(self, context: Any, rate: float) -> None:
        self._context = context
        self._rate = rate

    def new_page(self) -> Any:
        pg = self._context.new_page()
        cdp = self._context.new_cdp_session(pg)
        cdp.send("Emulation.setCPUThrottlingRate", {"rate": self._rate})
        pg._skidpc_cdp = cdp  # kept with the page: the throttling lasts as long as it does
        return pg

    def __getattr__(self, name: str) -> Any:
        return getattr(self._context, name)


class _ThrottledBrowser:
    """The browser, with every context it opens throttled."""

    def __init__(self, browser: Any, rate: float) -> None:
        self._browser = browser
        self._rate = rate

    def new_context(self, **kwargs: Any) -> _ThrottledContext:
        return _ThrottledContext(self._browser.new_context(**kwargs), self._rate)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._browser, name)
