"""Browser tests of the page's plan panel (issue 23, item 6): Playwright driving Debian's
chromium headless against the app under uvicorn on 127.0.0.1 (the fixtures of
``tests/conftest.py``; the page under the app's Content-Security-Policy, its plan panel
ready, ``page.noise`` its console errors and failed requests), with the example DEM
``examples/plan/dem.tif``. The figures drawn are :func:`skidpc.plan.plan`'s for the same
inputs; a bad input is a message in the panel, never a failed request or a console
error."""

from __future__ import annotations

import copy
import json
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import skidpc
from skidpc.plan import plan

from .conftest import EXAMPLES, PageSetup

EXAMPLE: dict[str, Any] = json.loads(
    (resources.files("skidpc.web") / "static" / "example.json").read_text(encoding="utf-8")
)
DEM = EXAMPLES / "plan" / "dem.tif"
UNIT = EXAMPLES / "plan" / "unit.geojson"
LANDING = (500500.0, 4500035.0)
PAGE_SETUP = PageSetup(csp=True, sections=("plan-section",))


def read_dem(page: Any, path: Path = DEM) -> None:
    page.set_input_files("#plan-dem", str(path))
    page.wait_for_selector("#plan-map .main-svg", timeout=30_000)


def click_map(page: Any, chart: str, x: float, y: float) -> None:
    """A click on the chart at (x, y) in the DEM's CRS, as Plotly reports it."""
    page.evaluate(
        "([id, x, y]) => document.getElementById(id).emit('plotly_click', {points: [{x, y}]})",
        [chart, x, y],
    )


def plan_unit(page: Any) -> None:
    page.click("#plan-run")
    page.wait_for_function(
        "() => document.getElementById('plan-note').textContent.startsWith('Plan complete')"
        " || !document.getElementById('plan-problem').hidden",
        timeout=60_000,
    )
    if page.locator("#plan-problem").is_hidden():
        page.wait_for_selector("#plan-result-map .main-svg", timeout=30_000)


def test_plan_a_unit_and_open_a_cells_route(page: Any) -> None:
    """Upload the DEM and the unit, click a landing, plan: the cost per unit of every cell
    is skidpc.plan.plan's; a cell's hover gives its turn time; its route opens in the
    editor as segments whose run takes the cell's turn time."""
    page.set_input_files("#plan-boundary", str(UNIT))
    read_dem(page)
    shade = page.evaluate("document.getElementById('plan-map').data[0]")
    assert len(shade["z"]) == 100 and len(shade["z"][0]) == 100
    assert page.locator("#plan-run").is_disabled()  # no landing yet
    click_map(page, "plan-map", *LANDING)
    assert page.locator("#plan-landings li").count() == 1
    assert "500,500" in page.locator("#plan-landings li").inner_text()
    page.fill("#plan-volume", "300")
    plan_unit(page)
    assert page.locator("#plan-problem").is_hidden()
    expected = plan(
        skidpc.load(copy.deepcopy(EXAMPLE)), DEM, [LANDING], boundary=str(UNIT), volume=300
    )
    data = page.evaluate(
        "(() => { const d = document.getElementById('plan-result-map').data;"
        " return {cost: d[1].z, text: d[1].text, trails: d.filter(t => t.mode === 'lines')"
        ".reduce((n, t) => n + t.x.length, 0)}; })()"
    )
    cost = np.array([[np.nan if v is None else v for v in row] for row in data["cost"]])
    want = expected.cost["mbf"]
    assert cost.shape == want.shape
    assert np.array_equal(np.isnan(cost), np.isnan(want))
    ok = ~np.isnan(want)
    assert np.allclose(cost[ok], want[ok], rtol=1e-5, atol=0)
    assert data["trails"] >= 3 * expected.trails.start.size  # every trail piece drawn
    facts = page.locator("#plan-facts").inner_text()
    assert f"{expected.summary['cost_per_mbf']:,.2f}" in facts
    # a cell's hover text: its turn time and that it is reachable
    r, c = 40, 50
    assert f"turn time {expected.turn_time[r, c]:,.2f} min" in data["text"][r][c]
    # choose the cell (by its coordinates) and open its route in the editor
    x = expected.transform.c + (c + 0.5) * expected.transform.a
    y = expected.transform.f + (r + 0.5) * expected.transform.e
    page.fill("#plan-cell-xy", f"{x}, {y}")
    page.click("#plan-choose-cell")
    assert "its route has" in page.locator("#plan-selected").inner_text()
    page.click("#plan-open-route")
    page.wait_for_function(
        "() => document.getElementById('plan-note').textContent.includes('is in the profile')"
    )
    segments = page.evaluate("window.skidpc.scenario().segment")
    assert len(segments) >= 2
    assert all(s["max_rut_depth"] == EXAMPLE["segment"][0]["max_rut_depth"] for s in segments)
    assert sum(s["distance"] for s in segments) == pytest.approx(
        expected.skid_distance[r, c], rel=1e-6
    )
    page.wait_for_function("() => !document.getElementById('run').disabled", timeout=15_000)
    page.click("#run")
    page.wait_for_function(
        "() => document.getElementById('status').textContent.startsWith('Run complete')",
        timeout=30_000,
    )
    shown = page.locator("#summary tr", has=page.locator("th:text-is('Turn time')"))
    turn = float(shown.locator("td.num").get_attribute("title"))
    assert turn == pytest.approx(expected.turn_time[r, c], rel=1e-6)
    assert page.noise == []


def test_unreachable_cells_are_drawn_with_their_reason(page: Any) -> None:
    """A turn the tires cannot carry on the steep side: its cells are unreachable, drawn
    and hovered with the reason; such a cell's route cannot be opened."""
    page.fill('[id="f-operation.turn_weight"]', "16000")
    page.wait_for_function("() => !document.getElementById('run').disabled", timeout=15_000)
    read_dem(page)
    click_map(page, "plan-map", *LANDING)
    plan_unit(page)
    sc = copy.deepcopy(EXAMPLE)
    sc["operation"]["turn_weight"] = 16000
    expected = plan(skidpc.load(sc), DEM, [LANDING])
    bad = np.argwhere((expected.reason != 0) & (expected.reason != 255))
    assert bad.size
    layer = page.evaluate("document.getElementById('plan-result-map').data[2]")
    assert layer["name"] == "Unreachable"
    marked = np.array([[v is not None for v in row] for row in layer["z"]])
    assert np.array_equal(marked, (expected.reason != 0) & (expected.reason != 255))
    r, c = (int(v) for v in bad[0])
    code = expected.reasons[expected.reason[r, c]]
    assert f"unreachable: {code.replace('_', ' ')}" in layer["text"][r][c]
    assert "tire load exceeded" in page.locator("#plan-reasons").inner_text()
    x = expected.transform.c + (c + 0.5) * expected.transform.a
    y = expected.transform.f + (r + 0.5) * expected.transform.e
    click_map(page, "plan-result-map", x, y)
    assert "unreachable" in page.locator("#plan-selected").inner_text()
    assert page.locator("#plan-open-route").is_disabled()
    assert page.noise == []


def test_bad_plan_inputs_are_messages_in_the_panel(page: Any, tmp_path: Path) -> None:
    """A file that is not a GeoTIFF, a landing off the DEM, a boundary that misses it and
    an invalid scenario: each a message in the panel; no failed request, no console
    error."""
    problem = page.locator("#plan-problem")
    junk = tmp_path / "notes.tif"
    junk.write_text("not a raster", encoding="utf-8")
    page.set_input_files("#plan-dem", str(junk))
    page.wait_for_selector("#plan-problem:not([hidden])")
    assert "notes.tif: not a DEM that can be read" in problem.inner_text()
    assert str(tmp_path) not in problem.inner_text()
    read_dem(page)
    page.fill("#plan-landing-xy", "400000, 4500000")
    page.click("#plan-add-landing")
    assert "outside the DEM" in problem.inner_text()
    page.fill("#plan-landing-xy", "500500 4500035 7")
    page.click("#plan-add-landing")
    assert "two numbers" in problem.inner_text()
    page.fill("#plan-landing-xy", "500500, 4500035")
    page.click("#plan-add-landing")
    assert problem.is_hidden()
    far = tmp_path / "far.geojson"
    far.write_text(
        json.dumps(
            {
                "type": "Polygon",
                "coordinates": [[[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]]],
            }
        ),
        encoding="utf-8",
    )
    page.set_input_files("#plan-boundary", str(far))
    plan_unit(page)
    assert "the boundary lies outside the DEM" in problem.inner_text()
    page.set_input_files("#plan-boundary", [])
    page.fill('[id="f-segment[1].cone_index"]', "-1")
    plan_unit(page)
    assert "segment[1].cone_index" in problem.inner_text()
    page.fill('[id="f-segment[1].cone_index"]', "150")
    page.fill("#plan-volume", "lots")
    page.click("#plan-run")
    assert "Volume" in problem.inner_text()
    assert "Traceback" not in page.content()
    assert page.noise == []
