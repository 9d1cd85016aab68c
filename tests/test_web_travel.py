"""The travel check and the slopes' sign convention on the page (issue 22, item 10): the
``travel`` and ``sign_convention`` keys of ``POST /api/report`` are the lines ``skidpc run``
prints under its results grid (:func:`skidpc.travel.travel_line`, in the units the page
shows, and :data:`skidpc.travel.SIGN_CONVENTION`); a profile that looks listed from the
landing is a warning among the result's diagnostics, as in the CLI. The browser tests drive
Debian's chromium headless against the app under uvicorn (the server, browser and page
fixtures of ``tests/conftest.py``, shared with ``tests/test_web_browser.py``)."""

from __future__ import annotations

from typing import Any

import pytest
from fastapi.testclient import TestClient
from typer.testing import CliRunner

from skidpc.cli import app as cli
from skidpc.travel import SIGN_CONVENTION
from skidpc.web.app import create_app

from .conftest import EXAMPLES, load_toml, run

CABLE = EXAMPLES / "cable_skidder.toml"
# examples/cable_skidder.toml, from the loading point to the landing:
#   segment 1: 300 ft at -20 %, segment 2: 500 ft at -10 %, segment 3: 200 ft at +5 %
# downhill (slope < 0): 300 + 500 = 800 ft; uphill (slope > 0): 200 ft; level: none
CABLE_TRAVEL = "loaded: 800 ft downhill, 200 ft uphill, from the loading point to the landing"
# in SI: 800 ft * 0.3048 = 243.84 m -> 244 m; 200 ft * 0.3048 = 60.96 m -> 61 m
CABLE_TRAVEL_SI = "loaded: 244 m downhill, 61 m uphill, from the loading point to the landing"
# the example's segments listed from the landing (order and slopes' signs reversed):
#   200 ft at -5 %, 500 ft at +10 %, 300 ft at +20 %
# downhill: 200 ft; uphill: 500 + 300 = 800 ft
REVERSED_TRAVEL = "loaded: 200 ft downhill, 800 ft uphill, from the loading point to the landing"
REPORT_KEYS = {"result", "grid", "summary", "braking", "rut", "profile", "labels", "inputs"}


@pytest.fixture(scope="module")
def client() -> TestClient:
    return TestClient(create_app(), base_url="http://127.0.0.1")


def reversed_raw() -> dict[str, Any]:
    raw = load_toml(CABLE)
    raw["segment"] = [{**s, "slope": -s["slope"]} for s in raw["segment"][::-1]]
    return raw


# ---------------------------------------------------------------------------- the API
def test_the_report_carries_the_travel_line_and_the_sign_convention(client: TestClient) -> None:
    body = client.post("/api/report", json=load_toml(CABLE)).json()
    assert body["travel"] == CABLE_TRAVEL
    assert body["sign_convention"] == SIGN_CONVENTION
    assert body["sign_convention"].startswith("Slope: negative is downhill for the loaded")
    assert body.keys() >= REPORT_KEYS  # keys added, none renamed
    # the example's profile runs from the loading point: no reversed-profile warning
    codes = [d["code"] for d in body["result"]["diagnostics"]]
    assert "profile_looks_reversed" not in codes


def test_the_travel_line_is_the_clis(client: TestClient) -> None:
    r = CliRunner().invoke(cli, ["run", str(CABLE)])
    assert r.exit_code == 0
    body = client.post("/api/report", json=load_toml(CABLE)).json()
    assert body["travel"] in r.output and body["sign_convention"] in r.output


def test_the_travel_line_is_in_the_reports_units(client: TestClient) -> None:
    si = client.post("/api/report?units=si", json=load_toml(CABLE)).json()
    assert si["result"]["units"] == "si"
    assert si["travel"] == CABLE_TRAVEL_SI
    r = CliRunner().invoke(cli, ["run", str(CABLE), "--units", "si"])
    assert r.exit_code == 0 and CABLE_TRAVEL_SI in r.output


def test_a_reversed_profile_is_warned_beside_its_travel_line(client: TestClient) -> None:
    body = client.post("/api/report", json=reversed_raw()).json()
    assert body["travel"] == REVERSED_TRAVEL
    (d,) = [d for d in body["result"]["diagnostics"] if d["code"] == "profile_looks_reversed"]
    assert d["severity"] == "warning"
    assert "the title says downhill but the loaded travel climbs overall" in d["message"]
    assert REVERSED_TRAVEL in d["message"]


# ---------------------------------------------------------------------------- the page
def test_the_page_shows_the_travel_line_under_the_grid(page: Any) -> None:
    # the page's example is examples/cable_skidder.toml's scenario
    run(page)
    assert page.locator("#travel").inner_text() == CABLE_TRAVEL
    assert page.locator("#sign-convention").inner_text() == SIGN_CONVENTION
    # under the results grid, before the production summary
    order = page.evaluate(
        "['grid', 'travel', 'sign-convention', 'summary'].map((id) => "
        "document.getElementById(id).getBoundingClientRect().top)"
    )
    assert order == sorted(order)
    assert page.js_errors == []


def test_the_travel_line_follows_the_pages_units(page: Any) -> None:
    page.select_option('[id="f-units"]', "si")
    page.wait_for_function(
        "() => document.getElementById('f-segment[1].distance').value === '91.44'"
    )
    run(page)
    assert page.locator("#travel").inner_text() == CABLE_TRAVEL_SI
    assert page.js_errors == []


def test_a_profile_that_climbs_under_a_downhill_title_is_warned(page: Any) -> None:
    # every slope made uphill: 300 + 500 + 200 = 1,000 ft uphill, none downhill
    for i, slope in ((1, 20), (2, 10), (3, 5)):
        page.locator(f'[id="f-segment[{i}].slope"]').fill(str(slope))
    run(page)
    travel = "loaded: 1,000 ft uphill, from the loading point to the landing"
    assert page.locator("#travel").inner_text() == travel
    warning = page.locator("#diagnostics .diag.warning", has_text="profile looks reversed")
    assert warning.count() == 1
    assert travel in warning.inner_text()
    assert page.js_errors == []
