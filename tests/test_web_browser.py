"""Browser tests of the ``skidpc serve`` page: Playwright driving Debian's chromium headless.

The app runs under uvicorn in a background thread on 127.0.0.1 and a free port. Playwright
never downloads a browser: it launches ``/usr/bin/chromium`` (CI installs it with apt-get);
without it these tests fail with a clear message. A failing test saves a screenshot as
``failure.png`` in its ``tmp_path``. The tests write only to ``tmp_path``.
"""

from __future__ import annotations

import copy
import json
import time
import tomllib
from collections.abc import Iterator
from importlib import resources
from pathlib import Path
from typing import Any

import httpx
import openpyxl
import pytest

from .conftest import CASES, run, wait_valid

EXAMPLE: dict[str, Any] = json.loads(
    (resources.files("skidpc.web") / "static" / "example.json").read_text(encoding="utf-8")
)
TRACKED_TOML = """\
units = "us"
title = "Uploaded crawler trail"

[vehicle]
kind = "tracked_skidder"
weight = 17500
engine_power = 80
driveline_efficiency = 75
cg_x = 38
cg_height = 28
hitch_x = 104
hitch_height = 54
track_length = 86
track_width = 16
grouser_height = 1.75
shoe_area = 108
track_rollers = 6
road_wheel_diameter = 7.5
min_clearance = 13
powershift = true
[[vehicle.gears]]
speed = 1.4
drawbar_pull = 15000
[[vehicle.gears]]
speed = 2.3
drawbar_pull = 9100

[operation]
turn_weight = 6000
log_length = 32
arch = true
terminal_time = 14
operating_cost = 75
weight_per_mbf = 12000
weight_per_ccf = 6000

[[segment]]
distance = 300
slope = 10
cone_index = 150
max_rut_depth = 6

[[segment]]
distance = 250
slope = -15
cone_index = 120
max_rut_depth = 6
"""


# ---------------------------------------------------------------------------- fixtures
@pytest.fixture(scope="module")
def api(base_url: str) -> Iterator[httpx.Client]:
    with httpx.Client(base_url=base_url, timeout=30) as client:
        yield client


# ---------------------------------------------------------------------------- helpers
def field(page: Any, path: str) -> Any:
    return page.locator(f'[id="f-{path}"]')


def set_value(page: Any, path: str, value: Any) -> None:
    field(page, path).fill(str(value))


# The page's next answer from ``path``, held back: the server has answered, the page gets the
# answer only at ``window.heldAnswer.release()``; ``window.heldAnswer.answered`` resolves
# when it is held, ``window.heldAnswer.handled`` once the page has dealt with it (a task
# after the page read the answer, when the code awaiting it has run). Later requests pass.
HOLD_NEXT_ANSWER = """path => {
  const realFetch = window.fetch;
  const held = {};
  held.answered = new Promise((r) => (held.onAnswered = r));
  held.handled = new Promise((r) => (held.onHandled = r));
  const gate = new Promise((r) => (held.release = r));
  window.heldAnswer = held;
  window.fetch = async (url, init) => {
    const u = String(url);
    if (u !== path && !u.startsWith(path + "?")) return realFetch(url, init);  // query: page of rut curves
    window.fetch = realFetch;
    const res = await realFetch(url, init);
    const read = res.json.bind(res);
    res.json = async () => {
      const data = await read();
      const ch = new MessageChannel();
      ch.port1.onmessage = () => held.onHandled();
      ch.port2.postMessage(0);
      return data;
    };
    held.onAnswered();
    await gate;
    return res;
  };
}"""


def hold_next_answer(page: Any, path: str) -> None:
    page.evaluate(HOLD_NEXT_ANSWER, path)


def full_value(page: Any, path: str) -> float:
    """A field's value as the scenario keeps it: its title when the field shows it
    rounded (4 significant digits), else what it shows."""
    el = field(page, path)
    return float(el.get_attribute("title") or el.input_value())


def grid_cell(page: Any, quantity: str, segment: int) -> str:
    row = page.locator("#grid tbody tr", has=page.locator(f"th:text-is('{quantity}')"))
    return row.locator(f"td[data-col='{segment}']").inner_text().strip()


# ---------------------------------------------------------------------------- tests
def test_the_page_runs_under_its_csp(browser: Any, base_url: str) -> None:
    """With its Content-Security-Policy in force (no inline script, assets from the
    server): the page loads, runs the example and draws its charts, and the browser
    reports no violation of the policy."""
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    pg = context.new_page()
    messages: list[str] = []
    pg.on("console", lambda m: messages.append(m.text))
    pg.on("pageerror", lambda exc: messages.append(str(exc)))
    pg.add_init_script(
        "window.__csp = []; document.addEventListener('securitypolicyviolation',"
        " e => window.__csp.push(e.violatedDirective + ' ' + e.blockedURI));"
    )
    pg.goto(base_url + "/")
    pg.wait_for_selector("body[data-ready='true']", timeout=30_000)
    pg.wait_for_selector("#run:not([disabled])", timeout=15_000)
    pg.click("#run")
    pg.wait_for_selector("#results:not([hidden]) #grid tbody tr", timeout=30_000)
    pg.wait_for_selector("#chart-rut .main-svg", timeout=30_000)
    violations = pg.evaluate("() => window.__csp")
    context.close()
    assert violations == []
    assert not [m for m in messages if "Content Security Policy" in m]


def test_page_loads_the_example(page: Any) -> None:
    assert field(page, "title").input_value() == EXAMPLE["title"]
    assert field(page, "vehicle.kind").input_value() == "rubber_tired_skidder"
    assert field(page, "vehicle.weight").input_value() == "22000"
    assert page.locator("#profile-body tr.seg-row").count() == len(EXAMPLE["segment"])
    assert page.locator("#validity").inner_text() == "The scenario is valid."
    # the chart library is served from the package, loaded after the page is ready
    page.wait_for_function("typeof window.Plotly === 'object'", timeout=30_000)
    assert page.js_errors == []


def test_every_control_has_a_label(page: Any) -> None:
    unlabelled = page.evaluate(
        """() => [...document.querySelectorAll('input, select, textarea')]
            .filter(el => !el.labels || el.labels.length === 0)
            .map(el => el.id || el.outerHTML.slice(0, 80))"""
    )
    assert unlabelled == []
    divs = page.evaluate("document.querySelectorAll('[onclick], div[role=button]').length")
    assert divs == 0


def test_pick_a_catalogue_machine(page: Any, api: httpx.Client) -> None:
    page.select_option('[id="f-vehicle.kind"]', "tracked_skidder")
    machines = [m for m in api.get("/api/vehicles").json() if m["kind"] == "tracked_skidder"]
    name = machines[-1]["name"]
    page.select_option("#machine", name)
    vehicle = api.get(f"/api/vehicles/{name}", params={"units": "us"}).json()["vehicle"]
    page.wait_for_function(
        "v => document.getElementById('f-vehicle.track_length')?.value === String(v)",
        arg=vehicle["track_length"],
    )
    assert page.locator("#gears tbody tr").count() == len(vehicle["gears"])
    assert float(field(page, "vehicle.gears[1].speed").input_value()) == pytest.approx(
        vehicle["gears"][0]["speed"], rel=1e-5
    )
    assert field(page, "vehicle.wheelbase").count() == 0  # wheeled fields are gone
    # Where the figures come from: one entry per published and per estimated field.
    entry = api.get(f"/api/vehicles/{name}").json()
    n_pub, n_est = len(entry["sources"]), len(entry["estimates"])
    summary = page.locator("#machine-figures summary")
    assert summary.inner_text() == (
        f"Where the figures come from: {n_pub} published, {n_est} estimated"
    )
    assert page.locator("#machine-figures dt").count() == n_pub + n_est
    run(page)
    assert page.locator("#grid thead th").nth(2).inner_text() == "Seg 1"


def test_edit_run_and_read_a_speed(page: Any, api: httpx.Client) -> None:
    set_value(page, "vehicle.weight", 26000)
    set_value(page, "operation.turn_weight", 9000)
    run(page)
    scenario = copy.deepcopy(EXAMPLE)
    scenario["vehicle"]["weight"] = 26000
    scenario["operation"]["turn_weight"] = 9000
    result = api.post("/api/run", json=scenario).json()
    for seg in result["segments"]:
        # speeds to 0.1, the full value on hover
        shown = grid_cell(page, "Speed (loaded)", seg["index"])
        assert shown == f"{seg['loaded']['speed']:,.1f}"
        shown = grid_cell(page, "Speed (unloaded)", seg["index"])
        assert shown == f"{seg['unloaded']['speed']:,.1f}"
    row = page.locator("#grid tbody tr", has=page.locator("th:text-is('Speed (unloaded)')"))
    hover = row.locator("td[data-col='1']").get_attribute("title")
    assert float(hover) == result["segments"][0]["unloaded"]["speed"]
    turn_time = page.locator("#summary tr", has=page.locator("th:text-is('Turn time')"))
    assert turn_time.locator("td.num").inner_text() == f"{result['summary']['turn_time']:,.1f}"
    assert page.locator("#rut tbody tr").count() == len(EXAMPLE["segment"])
    # the three charts are drawn, the rut chart with one curve a segment and the limit line
    for chart in ("chart-profile", "chart-slip", "chart-rut"):
        assert page.locator(f"#{chart} .main-svg").count() > 0
    traces = page.evaluate("document.getElementById('chart-rut').data.map(t => t.name)")
    assert traces == ["Seg 1", "Seg 2", "Seg 3", "Rut limit"]
    elevation = page.evaluate("document.getElementById('chart-profile').data[0].y")
    assert elevation[1] == pytest.approx(300 * -0.2 / (1 + 0.04) ** 0.5)


def test_validation_marks_the_field(page: Any) -> None:
    set_value(page, "segment[2].cone_index", -1)
    bad = field(page, "segment[2].cone_index")
    page.wait_for_function(
        "document.getElementById('f-segment[2].cone_index').getAttribute('aria-invalid') === 'true'"
    )
    assert "greater than 0" in page.locator('[id="m-segment[2].cone_index"]').inner_text()
    for button in ("#run", "#export-xlsx"):
        assert page.locator(button).is_disabled()
    # a scenario with problems still saves, as a draft
    assert page.locator("#save-toml").is_enabled()
    assert page.locator("#save-toml").inner_text() == "Save draft (TOML)"
    # the problem in words, its field path on hover
    assert "Segment 2 cone index must be greater than 0" in page.locator("#error-list").inner_text()
    assert "segment[2].cone_index" in page.locator("#error-list button").first.get_attribute(
        "title"
    )
    # a nested vehicle field
    set_value(page, "vehicle.tires.width", 0)
    page.wait_for_function(
        "document.getElementById('f-vehicle.tires.width').getAttribute('aria-invalid') === 'true'"
    )
    set_value(page, "segment[2].cone_index", 100)
    set_value(page, "vehicle.tires.width", 28.1)
    wait_valid(page)
    assert bad.get_attribute("aria-invalid") is None
    assert page.locator("#error-summary").is_hidden()
    assert "Traceback" not in page.content()


def test_impossible_slope_shows_the_diagnostic_at_its_segment(page: Any, api: httpx.Client) -> None:
    set_value(page, "segment[2].slope", 100)
    run(page)
    scenario = copy.deepcopy(EXAMPLE)
    scenario["segment"][1]["slope"] = 100
    result = api.post("/api/run", json=scenario).json()
    error = next(d for d in result["diagnostics"] if d["severity"] == "error")
    assert error["segment"] == 2
    diag_cell = page.locator("#grid tr.diag-row td[data-col='2']")
    assert error["code"] in diag_cell.inner_text()
    assert "diag-error" in (diag_cell.get_attribute("class") or "")
    assert "diag-error" in (
        page.locator("#grid thead th[data-col='2']").get_attribute("class") or ""
    )
    row = page.locator('[id="row-segment[2]"]')
    assert "diag-error" in (row.get_attribute("class") or "")
    note = page.locator('[id="note-segment[2]"]')
    assert note.is_visible()
    assert error["message"] in note.inner_text()
    assert error["suggestion"] and error["suggestion"] in note.inner_text()
    assert error["suggestion"] in page.locator("#diagnostics").inner_text()
    # segment 1 still has its results, segment 2 onwards none; no summary
    assert grid_cell(page, "Speed (loaded)", 1) != "—"
    assert grid_cell(page, "Speed (loaded)", 2) == "—"
    assert "No production summary" in page.locator("#summary").inner_text()


def _field_key(path: str) -> str:
    """``vehicle.tires.width`` → ``tires.width``; ``segment[2].slope`` → ``segment.slope``
    (the keys of ``/api/fields``)."""
    parts = [p.split("[")[0] for p in path.split(".")]
    return ".".join(parts[-2:]) if parts[0] != "vehicle" or len(parts) == 2 else ".".join(parts[1:])


@pytest.mark.parametrize("units", ["us", "si"])
def test_every_unit_shown_is_the_servers(page: Any, api: httpx.Client, units: str) -> None:
    table = api.get("/api/fields").json()
    if units == "si":
        page.select_option('[id="f-units"]', "si")
        page.wait_for_function(
            "() => Math.abs(Number(document.getElementById('f-vehicle.weight').title) - 9979.03) < 0.01"
        )
    shown = page.evaluate(
        """() => [...document.querySelectorAll('.field .with-unit')].map(w => [
             w.querySelector('[data-path]').dataset.path, w.querySelector('.u').textContent])"""
    )
    assert len(shown) > 20
    for path, unit in shown:
        kind = table["fields"].get(_field_key(path))
        assert unit == (table["labels"][kind][units] if kind else ""), path
    assert shown and dict(shown)["operation.terminal_time"] == "min"
    headers = page.evaluate(
        """() => [...document.querySelectorAll('#profile thead [data-field]')].map(e =>
             [e.dataset.field, e.textContent])"""
    )
    for key, text in headers:
        assert text == f"({table['labels'][table['fields'][key]][units]})"
    gear_unit = "mph" if units == "us" else "km/h"
    page.select_option('[id="f-vehicle.kind"]', "tracked_skidder")
    page.wait_for_selector("#gears")
    assert f"Speed {gear_unit}" in page.locator("#gears thead").inner_text()


def test_the_page_declares_no_unit() -> None:
    """Units reach the page only from the server (/api/fields, /api/report)."""
    from skidpc.units import UNIT_LABELS

    static = resources.files("skidpc.web") / "static"
    # the page's own code: app.js and the modules it is made of (those that export)
    texts = [f.read_text(encoding="utf-8") for f in static.iterdir() if f.name.endswith(".js")]
    modules = [t for t in texts if "\nexport " in t]
    assert len(modules) > 5  # the modules are found
    js = (static / "app.js").read_text(encoding="utf-8") + "".join(modules)
    html = (static / "index.html").read_text(encoding="utf-8")
    # a select's choices (the terrain panel's DEM elevation unit: m or ft) are values to
    # pick, not a field's unit label
    import re

    html = re.sub(r"<option\b[^>]*>[^<]*</option>", "", html)
    assert "UNIT_LABELS = " not in js and "data-unit" not in html
    for us, si in UNIT_LABELS.values():
        # one-letter labels ("m", "s") are too common in code ("(m) =>", plurals) to look for
        for text in {t for t in (us, si) if len(t) > 1}:
            assert f'"{text}"' not in js and f"({text})" not in js, text
            assert f">{text}<" not in html and f"({text})" not in html, text
    assert "slip * 100" not in js and "Math.atan" not in js  # no arithmetic on results


def test_switch_units_converts_the_values(page: Any) -> None:
    page.select_option('[id="f-units"]', "si")
    page.wait_for_function(
        "() => Math.abs(Number(document.getElementById('f-vehicle.weight').title) - 9979.03) < 0.01"
    )
    weight_unit = page.locator('[id="f-vehicle.weight"] + .u').inner_text()
    assert weight_unit == "kg"
    assert field(page, "segment[1].distance").input_value() == "91.44"
    assert "(m)" in page.locator("#profile thead").inner_text()
    wait_valid(page)
    run(page)
    assert (
        page.locator("#grid tbody tr", has=page.locator("th:text-is('Speed (loaded)')"))
        .locator("td.unit")
        .inner_text()
        == "km/h"
    )
    page.select_option('[id="f-units"]', "us")
    page.wait_for_function("document.getElementById('f-vehicle.weight').value === '22000'")


def test_profile_add_move_delete_and_paste(page: Any) -> None:
    rows = page.locator("#profile-body tr.seg-row")
    page.click("#add-segment")
    assert rows.count() == 4
    set_value(page, "segment[4].distance", 123)
    page.click("button:has-text('Move segment 4 up')")
    assert field(page, "segment[3].distance").input_value() == "123"
    page.click("button:has-text('Move segment 1 down')")
    assert field(page, "segment[1].distance").input_value() == "500"
    assert field(page, "segment[2].distance").input_value() == "300"
    page.click("button:has-text('Delete segment 3')")
    assert rows.count() == 3
    # spreadsheet rows, tab-separated, through the paste box
    page.click("details.paste summary")
    page.fill(
        "#paste-area", "Distance\tSlope\tCI\n400\t-5\t120\tcoarse\tmultiple\t2\t4\n50\t12\t90\n"
    )
    page.click("#paste-append")
    assert rows.count() == 5
    assert field(page, "segment[4].distance").input_value() == "400"
    assert field(page, "segment[4].soil").input_value() == "coarse"
    assert field(page, "segment[4].traffic").input_value() == "multiple"
    assert field(page, "segment[4].max_rut_depth").input_value() == "4"
    assert field(page, "segment[5].cone_index").input_value() == "90"
    assert "header line skipped" in page.locator("#paste-status").inner_text()
    # a paste straight into a cell fills the table from that cell on
    field(page, "segment[2].slope").focus()
    page.evaluate(
        """() => {
            const dt = new DataTransfer();
            dt.setData('text/plain', '-7\\t111\\n8\\t222\\n');
            document.getElementById('f-segment[2].slope').dispatchEvent(
                new ClipboardEvent('paste', {clipboardData: dt, bubbles: true, cancelable: true}));
        }"""
    )
    assert field(page, "segment[2].slope").input_value() == "-7"
    assert field(page, "segment[2].cone_index").input_value() == "111"
    assert field(page, "segment[3].slope").input_value() == "8"
    wait_valid(page)


def test_state_survives_a_reload(page: Any) -> None:
    set_value(page, "title", "Reloaded trail")
    set_value(page, "operation.operating_cost", 111)
    wait_valid(page)
    page.reload()
    page.wait_for_selector("body[data-ready='true']")
    assert field(page, "title").input_value() == "Reloaded trail"
    assert field(page, "operation.operating_cost").input_value() == "111"


def test_upload_a_scenario(page: Any, tmp_path: Path) -> None:
    path = tmp_path / "crawler.toml"
    path.write_text(TRACKED_TOML, encoding="utf-8")
    page.set_input_files("#open-file", str(path))
    page.wait_for_function("document.getElementById('f-title').value === 'Uploaded crawler trail'")
    assert field(page, "vehicle.kind").input_value() == "tracked_skidder"
    assert field(page, "vehicle.track_length").input_value() == "86"
    assert page.locator("#gears tbody tr").count() == 2
    assert page.locator("#profile-body tr.seg-row").count() == 2
    run(page)
    assert page.locator("#grid tbody th:text-is('Track contact length (loaded)')").count() == 1


def test_upload_an_invalid_file_shows_only_the_problem(page: Any, tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text('units = "us"\n[vehicle\nweight = 1\n', encoding="utf-8")
    page.set_input_files("#open-file", str(path))
    page.wait_for_selector("#problem:not([hidden])")
    text = page.locator("#problem").inner_text()
    assert "neither TOML nor JSON" in text
    assert "Traceback" not in page.content()
    assert field(page, "title").input_value() == EXAMPLE["title"]  # nothing replaced


def test_download_xlsx(page: Any, api: httpx.Client, tmp_path: Path) -> None:
    wait_valid(page)
    with page.expect_download() as info:
        page.click("#export-xlsx")
    out = tmp_path / "page.xlsx"
    info.value.save_as(out)
    wb = openpyxl.load_workbook(out)
    assert "Segments" in wb.sheetnames
    rows = {r[0]: r for r in wb["Segments"].iter_rows(values_only=True)}
    assert rows["Quantity"][2:] == ("Segment 1", "Segment 2", "Segment 3")
    assert rows["Distance"][1] == "ft"
    assert list(rows["Distance"][2:]) == [s["distance"] for s in EXAMPLE["segment"]]
    result = api.post("/api/run", json=EXAMPLE).json()
    speeds = [s["loaded"]["speed"] for s in result["segments"]]
    assert list(rows["Speed (loaded)"][2:]) == pytest.approx(speeds)


def test_download_toml(page: Any, tmp_path: Path) -> None:
    set_value(page, "operation.operating_cost", 123.5)
    wait_valid(page)
    with page.expect_download() as info:
        page.click("#save-toml")
    out = tmp_path / "page.toml"
    info.value.save_as(out)
    data = tomllib.loads(out.read_text(encoding="utf-8"))
    assert data["operation"]["operating_cost"] == 123.5
    assert data["vehicle"]["weight"] == 22000
    assert len(data["segment"]) == 3


def test_compare_machines(page: Any, api: httpx.Client) -> None:
    names = [m["name"] for m in api.get("/api/vehicles").json()][:2]
    for name in names:
        page.check(f"#compare-list input[value='{name}']")
    wait_valid(page)
    page.click("#compare")
    page.wait_for_selector("#compare-table tbody tr")
    expected = api.post("/api/compare", json={"scenario": EXAMPLE, "presets": names}).json()
    header = page.locator("#compare-table thead th")
    assert header.count() == 2 + len(names)
    best_rows = [r for r in expected["rows"] if r["best"]]
    assert best_rows
    marked = page.locator("#compare-table td.best")
    assert marked.count() == sum(len(r["best"]) for r in expected["rows"])
    assert "(best)" in marked.first.inner_text()


@pytest.fixture
def phone(browser: Any, base_url: str) -> Iterator[Any]:
    """The page, loaded on a phone-sized screen (390 x 844, mobile)."""
    context = browser.new_context(
        viewport={"width": 390, "height": 844}, is_mobile=True, bypass_csp=True
    )
    pg = context.new_page()
    try:
        pg.goto(base_url + "/")
        pg.wait_for_selector("body[data-ready='true']")
        yield pg
    finally:
        context.close()


def test_phone_width_scrolls_the_grid_not_the_page(phone: Any) -> None:
    pg = phone
    run(pg)
    assert pg.evaluate("document.documentElement.scrollWidth") <= 390
    # the grid scrolls inside its own box when it is wider than the phone
    scroller = pg.locator(".scroll", has=pg.locator("#grid"))
    assert scroller.evaluate("el => el.clientWidth <= 390")


def test_keyboard_only(page: Any) -> None:
    page.click("#f-title")
    page.keyboard.press("Tab")
    assert page.evaluate("document.activeElement.id") == "f-units"
    # the outline of the focused control is visible
    outline = page.evaluate("getComputedStyle(document.activeElement).outlineStyle")
    assert outline != "none"
    run_button = page.locator("#run")
    run_button.focus()
    wait_valid(page)
    page.keyboard.press("Enter")
    page.wait_for_selector("#results:not([hidden])")
    move = page.locator("button:has-text('Move segment 2 up')")
    move.focus()
    page.keyboard.press("Enter")
    assert field(page, "segment[1].distance").input_value() == "500"


# ---------------------------------------------------------------------------- Part C (extensions.md)
MAXLOAD_CASE = CASES / "ext" / "maxload_rear_brakes_skidder_us.toml"


def test_brixius_and_a_stopping_distance_show_the_speed_limit(page: Any, api: httpx.Client) -> None:
    # the allowed values come from the schema, after a "default" that leaves the field out
    schema = api.get("/api/schema").json()
    allowed = schema["$defs"]["ModelOptions"]["properties"]["traction"]["anyOf"][0]["enum"]
    options = page.eval_on_selector_all(
        '[id="f-model.traction"] option', "os => os.map(o => o.value)"
    )
    assert options == ["", *allowed]
    assert field(page, "operation.stopping_distance").input_value() == ""  # optional: empty
    assert page.locator("#grid tbody th:text-is('Speed limit (loaded)')").count() == 0
    page.select_option('[id="f-model.traction"]', "brixius")
    set_value(page, "operation.stopping_distance", 15)
    run(page)
    scenario = copy.deepcopy(EXAMPLE)
    scenario["model"] = {"traction": "brixius"}
    scenario["operation"]["stopping_distance"] = 15
    result = api.post("/api/run", json=scenario).json()
    names = {"power": "power", "max_speed": "speed cap", "stopping_distance": "stopping distance"}
    for seg in result["segments"]:
        for direction in ("loaded", "unloaded"):
            d = seg[direction]
            shown = grid_cell(page, f"Speed limit ({direction})", seg["index"])
            assert shown == names.get(d["speed_limit"], d["speed_limit"])
            shown = grid_cell(page, f"Stopping speed ({direction})", seg["index"])
            assert shown == f"{d['stopping_speed']:,.1f}"  # 0.1 mph (skidpc.precision)
    assert grid_cell(page, "Speed limit (loaded)", 1) == "stopping distance"
    unit = page.locator("#grid tr", has=page.locator("th:text-is('Stopping speed (loaded)')"))
    assert unit.locator("td.unit").inner_text() == "mph"
    assert page.js_errors == []


def test_the_largest_load_panel(page: Any, api: httpx.Client) -> None:
    page.set_input_files("#open-file", str(MAXLOAD_CASE))
    page.wait_for_function("document.getElementById('f-vehicle.brakes.braked').value === 'rear'")
    assert field(page, "vehicle.tires.front_rated_load").input_value() == "14000"
    # the file has a [max_load] table: the run carries the search and the panel shows it
    run(page)
    assert page.locator("#maxload-value").inner_text() == "22,259 lb"
    page.evaluate("document.getElementById('maxload-out').innerHTML = ''")
    page.click("#maxload-run")
    page.wait_for_selector("#maxload-value")
    assert page.locator("#maxload-value").inner_text() == "22,259 lb"
    out = page.locator("#maxload-out").inner_text()
    assert "tire_load_exceeded" in out and "at segment 2" in out
    assert "9,909 lb" in out  # the minimum turn weight (rear-only brakes need a load)
    rows = page.locator("#maxload-table tbody tr")
    assert rows.count() == 2
    assert rows.nth(0).locator("td").nth(0).inner_text() == "32,177"
    assert rows.nth(1).locator("td").nth(0).inner_text() == "22,259"
    # an edit makes it stale; "use" sets the turn weight to the maximum
    page.click("#maxload-use")
    assert field(page, "operation.turn_weight").input_value() == "22259"  # shown
    shown = float(field(page, "operation.turn_weight").get_attribute("title"))
    assert shown == pytest.approx(22259.375, rel=1e-5)  # kept
    assert page.locator("#maxload-stale").is_visible()
    assert page.js_errors == []


def test_a_load_failure_offers_the_largest_passing_load(page: Any, api: httpx.Client) -> None:
    set_value(page, "operation.turn_weight", 20000)
    run(page)
    scenario = copy.deepcopy(EXAMPLE)
    scenario["operation"]["turn_weight"] = 20000
    error = next(d for d in api.post("/api/run", json=scenario).json()["diagnostics"])
    assert error["code"] == "tire_load_exceeded"
    seg = error["segment"]
    best = api.post("/api/maxload", json=scenario).json()["segments"][seg - 1]["turn_weight"]
    offer = page.locator(f'[id="offer-segment[{seg}]"]')
    page.wait_for_function(
        "id => document.getElementById(id).textContent.startsWith('Largest passing load')",
        arg=f"offer-segment[{seg}]",
    )
    assert f"Largest passing load for segment {seg}: {best:,.0f} lb" in offer.inner_text()


def test_fields_follow_the_vehicle_kind(page: Any) -> None:
    # a skidder: brakes, traction model and braking; no bogie tracks
    assert field(page, "vehicle.brakes.braked").count() == 1
    assert field(page, "vehicle.bogie_tracks.width").count() == 0
    assert field(page, "model.traction").count() == 1
    assert field(page, "vehicle.brakes.braked").input_value() == ""  # optional: default
    page.select_option('[id="f-vehicle.kind"]', "forwarder")
    page.wait_for_selector('[id="f-vehicle.bogie_tracks.width"]')
    assert field(page, "vehicle.bogie_tracks.contact_length").input_value() == ""
    # one of the two: the problem is shown at the other's path
    set_value(page, "vehicle.bogie_tracks.width", 30)
    page.wait_for_function(
        "document.getElementById('f-vehicle.bogie_tracks.contact_length')"
        ".getAttribute('aria-invalid') === 'true'"
    )
    set_value(page, "vehicle.bogie_tracks.contact_length", 75)
    wait_valid(page)
    page.select_option('[id="f-vehicle.kind"]', "clambunk_skidder")
    # the forwarder's bogie tracks are on the page already: wait for the clambunk's answer
    page.wait_for_function(
        "document.getElementById('status').textContent.startsWith('Vehicle kind: Clambunk')"
    )
    assert field(page, "vehicle.bogie_tracks.width").count() == 1
    page.select_option('[id="f-vehicle.kind"]', "rubber_tired_skidder")
    page.wait_for_function("!document.getElementById('f-vehicle.bogie_tracks.width')")
    wait_valid(page)  # the tracks are kept aside, not sent
    page.select_option('[id="f-vehicle.kind"]', "forwarder")
    page.wait_for_selector('[id="f-vehicle.bogie_tracks.width"]')
    assert field(page, "vehicle.bogie_tracks.width").input_value() == "30"
    # a crawler: no brakes, no traction model, no braking, no bogie tracks
    set_value(page, "operation.stopping_distance", 20)
    page.select_option('[id="f-vehicle.kind"]', "tracked_skidder")
    page.wait_for_selector("#gears")
    for path in (
        "vehicle.brakes.braked",
        "vehicle.bogie_tracks.width",
        "model.traction",
        "operation.stopping_distance",
        "max_load.max_front_axle_load",
    ):
        assert field(page, path).count() == 0, path
    assert field(page, "model.log").count() == 1
    assert field(page, "max_load.max_slip").count() == 1
    wait_valid(page)
    assert page.js_errors == []


def test_quick_kind_switches_end_in_the_last_choice(page: Any) -> None:
    # A first switch to a kind fetches its defaults; a second choice made before that
    # answer arrives must not be overwritten by it (the page once ended showing a rubber-
    # tired skidder with a clambunk's bogie tracks). Both changes are fired in one script,
    # so the second always comes before the first one's answer.
    page.select_option('[id="f-vehicle.kind"]', "forwarder")
    page.wait_for_selector('[id="f-vehicle.bogie_tracks.width"]')
    wait_valid(page)
    page.evaluate(
        """() => {
        const kind = document.getElementById('f-vehicle.kind');
        for (const k of ['clambunk_skidder', 'rubber_tired_skidder']) {
          kind.value = k;
          kind.dispatchEvent(new Event('change', { bubbles: true }));
        }
      }"""
    )
    assert page.locator("#run").is_disabled()  # Run waits for the switches
    wait_valid(page)
    assert field(page, "vehicle.kind").input_value() == "rubber_tired_skidder"
    assert field(page, "vehicle.bogie_tracks.width").count() == 0
    assert field(page, "vehicle.brakes.braked").count() == 1
    assert "Clambunk" not in field(page, "title").input_value()
    assert page.js_errors == []


def test_a_late_check_of_an_earlier_edit_does_not_enable_run(page: Any) -> None:
    # The check of an edit can be answered after a newer edit: that answer is for a scenario
    # no longer on the page (the page once took it, enabling Run with a negative weight
    # until the newer check came back). The newer edit is made and the old answer handed
    # over in one script, so the old answer always comes before the newer check.
    hold_next_answer(page, "/api/check")
    set_value(page, "vehicle.weight", 26000)  # valid
    page.evaluate("() => window.heldAnswer.answered")
    seen = page.evaluate(
        """async () => {
        const run = document.getElementById('run');
        const weight = document.getElementById('f-vehicle.weight');
        weight.value = '-5';
        weight.dispatchEvent(new Event('input', { bubbles: true }));
        const enabled = !run.disabled;
        window.heldAnswer.release();
        await window.heldAnswer.handled;
        return { enabled, enabledAfter: !run.disabled,
                 validity: document.getElementById('validity').textContent };
      }"""
    )
    assert seen == {"enabled": False, "enabledAfter": False, "validity": "Checking…"}
    page.wait_for_function(
        "document.getElementById('f-vehicle.weight').getAttribute('aria-invalid') === 'true'"
    )
    assert page.locator("#validity").inner_text() == "1 problem — fix it to run."
    assert page.locator("#run").is_disabled()
    assert page.js_errors == []


def test_a_file_with_problems_is_not_cleared_by_a_late_check(page: Any, tmp_path: Path) -> None:
    # A file opened with its problems marked while the check of an earlier edit is out: that
    # check's answer is for the scenario before the file and must not clear the file's marks.
    path = tmp_path / "crawler.toml"
    path.write_text(TRACKED_TOML.replace("cone_index = 120", "cone_index = -120"), "utf-8")
    hold_next_answer(page, "/api/check")
    set_value(page, "operation.operating_cost", 140)  # valid
    page.evaluate("() => window.heldAnswer.answered")
    page.set_input_files("#open-file", str(path))
    page.wait_for_function("document.getElementById('status').textContent.includes('marked')")
    page.evaluate("async () => { window.heldAnswer.release(); await window.heldAnswer.handled; }")
    assert field(page, "segment[2].cone_index").get_attribute("aria-invalid") == "true"
    assert page.locator("#validity").inner_text() == "1 problem — fix it to run."
    assert page.locator("#run").is_disabled()
    set_value(page, "segment[2].cone_index", 120)
    run(page)
    assert page.js_errors == []


def test_an_edit_during_a_run_marks_its_results_out_of_date(page: Any) -> None:
    # The run's answer comes after an edit made while it ran: its results are of the
    # scenario before the edit, and say so.
    hold_next_answer(page, "/api/report")
    wait_valid(page)
    page.click("#run")
    page.evaluate("() => window.heldAnswer.answered")
    set_value(page, "operation.operating_cost", 140)
    page.evaluate("async () => { window.heldAnswer.release(); await window.heldAnswer.handled; }")
    assert page.locator("#status").inner_text() == "Run complete."
    assert page.locator("#results").is_visible()
    assert page.locator("#stale").is_visible()
    assert "out of date" in page.locator("#bar-results").inner_text()
    run(page)  # a new run is current
    assert page.locator("#stale").is_hidden()
    assert page.js_errors == []


def test_max_load_settings_are_validated_at_their_path(page: Any) -> None:
    set_value(page, "max_load.max_slip", 0.9)
    page.wait_for_function(
        "document.getElementById('f-max_load.max_slip').getAttribute('aria-invalid') === 'true'"
    )
    assert "0.55" in page.locator('[id="m-max_load.max_slip"]').inner_text()
    assert page.locator("#maxload-run").is_disabled()
    set_value(page, "max_load.max_slip", "")
    wait_valid(page)


def test_part_c_fields_convert_with_the_units(page: Any, api: httpx.Client) -> None:
    set_value(page, "operation.stopping_distance", 15)
    set_value(page, "vehicle.brakes.brake_power", 50)
    set_value(page, "max_load.max_front_axle_load", 20000)
    wait_valid(page)
    page.select_option('[id="f-units"]', "si")
    page.wait_for_function(
        "() => Math.abs(Number(document.getElementById('f-vehicle.weight').title) - 9979.03) < 0.01"
    )
    assert field(page, "operation.stopping_distance").input_value() == "4.572"
    assert full_value(page, "vehicle.brakes.brake_power") == pytest.approx(
        50 * 0.745699872, rel=1e-5
    )
    assert full_value(page, "max_load.max_front_axle_load") == pytest.approx(
        20000 * 0.45359237, rel=1e-5
    )
    assert page.locator('[id="f-vehicle.brakes.brake_power"] + .u').inner_text() == "kW"
    wait_valid(page)


# ---------------------------------------------------------------------------- issue 12: trust
def _collect_noise(pg: Any) -> list[str]:
    """Console errors and HTTP error answers of a page, from now on."""
    noise: list[str] = []
    pg.on("console", lambda m: noise.append(m.text) if m.type == "error" else None)
    pg.on("response", lambda r: noise.append(f"{r.status} {r.url}") if r.status >= 400 else None)
    return noise


def test_switching_the_kind_loads_that_kinds_machine_and_operation(
    page: Any, api: httpx.Client
) -> None:
    page.select_option('[id="f-vehicle.kind"]', "forwarder")
    first = next(m for m in api.get("/api/vehicles").json() if m["kind"] == "forwarder")
    page.wait_for_function("n => document.getElementById('machine').value === n", arg=first["name"])
    machine = api.get(f"/api/vehicles/{first['name']}").json()["vehicle"]
    assert field(page, "vehicle.weight").input_value() == f"{machine['weight']:g}"
    assert field(page, "vehicle.hitch_x").input_value() == f"{machine['hitch_x']:g}"
    # a forwarder carries its load: no arch, full suspension, its own cost and payload
    assert field(page, "operation.arch").count() == 0  # carried: no arch to set
    assert field(page, "operation.suspension").input_value() == "full"
    assert field(page, "operation.operating_cost").input_value() == f"{first['operating_cost']:g}"
    turn = api.get("/api/kind-defaults/forwarder").json()["operation"]["turn_weight"]
    assert field(page, "operation.turn_weight").input_value() == f"{turn:g}"
    assert field(page, "title").input_value() == f"{first['label']} on this trail"
    run(page)
    assert "implausible_combination" not in page.locator("#diagnostics").inner_text()
    # back to the skidder: its machine, operation and title come back
    page.select_option('[id="f-vehicle.kind"]', "rubber_tired_skidder")
    page.wait_for_function("document.getElementById('f-vehicle.weight').value === '22000'")
    assert field(page, "operation.arch").is_checked()
    assert field(page, "title").input_value() == EXAMPLE["title"]
    # a title the user wrote is kept
    set_value(page, "title", "My trail")
    page.select_option('[id="f-vehicle.kind"]', "tracked_skidder")
    page.wait_for_selector("#gears")
    assert field(page, "title").input_value() == "My trail"
    assert page.js_errors == []


def test_a_forwarder_dragging_logs_on_an_arch_is_warned(page: Any) -> None:
    page.select_option('[id="f-vehicle.kind"]', "forwarder")
    page.wait_for_function("document.getElementById('machine').value !== ''")
    page.select_option('[id="f-operation.suspension"]', "dragged")
    page.check('[id="f-operation.arch"]')
    # the check of both edits (the one of "dragged" alone already warns of the dragging)
    page.wait_for_function(
        "document.getElementById('warning-list').textContent.includes('operation.arch = true')"
    )
    assert page.locator("#warning-summary").is_visible()
    text = page.locator("#warning-summary").inner_text()
    assert "implausible_combination" in text and "forwarder" in text
    wait_valid(page)  # a warning, not a refusal


def test_us_numbers_in_an_si_scenario_ask_did_you_mean(page: Any) -> None:
    page.select_option('[id="f-units"]', "si")
    page.wait_for_function(
        "() => Math.abs(Number(document.getElementById('f-vehicle.weight').title) - 9979.03) < 0.01"
    )
    set_value(page, "vehicle.tires.front_inflation", 20)
    set_value(page, "segment[1].cone_index", 150)
    page.wait_for_function(
        "document.getElementById('f-segment[1].cone_index').dataset.warn === 'true'"
    )
    text = page.locator("#warning-list").inner_text()
    assert "vehicle.tires.front_inflation = 20 kPa" in text and 'did you mean units = "us"' in text
    assert "segment[1].cone_index = 150 kPa" in text
    assert field(page, "vehicle.tires.front_inflation").get_attribute("data-warn") == "true"
    wait_valid(page)


def test_typing_invalid_values_makes_no_console_noise(page: Any) -> None:
    noise = _collect_noise(page)
    cone = field(page, "segment[2].cone_index")
    for text in ("-", "-1", "0", "1e", "-5e9"):
        cone.fill("")
        cone.press_sequentially(text, delay=30)
        page.wait_for_timeout(400)
    page.wait_for_function("document.getElementById('validity').textContent.includes('problem')")
    set_value(page, "segment[2].cone_index", 100)
    wait_valid(page)
    assert noise == []
    assert page.js_errors == []


def test_load_example_can_be_undone(page: Any) -> None:
    set_value(page, "title", "Trail 7, my edits")
    set_value(page, "operation.operating_cost", 140)
    wait_valid(page)
    page.click("#load-example")
    page.wait_for_selector("#undo-bar:not([hidden])")
    assert field(page, "title").input_value() == EXAMPLE["title"]
    page.click("#undo-example")
    page.wait_for_function("document.getElementById('f-title').value === 'Trail 7, my edits'")
    assert field(page, "operation.operating_cost").input_value() == "140"
    assert page.locator("#undo-bar").is_hidden()


def test_save_a_draft_with_its_problems(page: Any, tmp_path: Path) -> None:
    set_value(page, "segment[2].cone_index", -3)
    page.wait_for_function("document.getElementById('save-toml').textContent.includes('draft')")
    with page.expect_download() as info:
        page.click("#save-toml")
    out = tmp_path / "draft.toml"
    info.value.save_as(out)
    text = out.read_text(encoding="utf-8")
    assert text.startswith("# DRAFT") and "segment[2].cone_index = -3" in text
    assert tomllib.loads(text)["segment"][1]["cone_index"] == -3


def test_open_a_file_with_a_bad_value_marks_it(page: Any, tmp_path: Path) -> None:
    path = tmp_path / "crawler.toml"
    path.write_text(TRACKED_TOML.replace("cone_index = 120", "cone_index = -120"), "utf-8")
    page.set_input_files("#open-file", str(path))
    page.wait_for_function(
        "document.getElementById('f-segment[2].cone_index')?.getAttribute('aria-invalid') === 'true'"
    )
    assert field(page, "title").input_value() == "Uploaded crawler trail"
    assert "1 problem marked" in page.locator("#status").inner_text()
    assert page.locator("#run").is_disabled()
    set_value(page, "segment[2].cone_index", 120)
    run(page)


def test_print_report_has_date_version_and_the_limits_note(page: Any) -> None:
    version = page.evaluate("fetch('/api/about').then(r => r.json()).then(d => d.version)")
    page.emulate_media(media="print")
    page.evaluate("window.dispatchEvent(new Event('beforeprint'))")
    text = page.locator("#print-inputs").inner_text()
    assert f"skidpc {version}" in text and "not been field validated" in text
    assert "Not run yet" in text
    assert page.locator("#results").is_hidden()  # no empty result headings
    assert page.locator("#action-bar").is_hidden()
    page.emulate_media(media="screen")
    run(page)
    page.emulate_media(media="print")
    page.evaluate("window.dispatchEvent(new Event('beforeprint'))")
    text = page.locator("#print-inputs").inner_text()
    assert "Not run yet" not in text and "Printed 20" in text
    assert page.locator("#grid").is_visible()


def test_run_is_reachable_from_anywhere_with_the_latest_results(page: Any) -> None:
    run(page)
    page.locator("#compare-section").scroll_into_view_if_needed()
    assert page.locator("#run").is_visible()
    box = page.locator("#run").bounding_box()
    assert box is not None and box["y"] + box["height"] <= 900
    bar = page.locator("#bar-results").inner_text()
    assert "Turn" in bar and "Production" in bar and "Cost" in bar and "Rut limit" in bar


def test_the_page_shows_it_is_loading_until_ready(browser: Any, base_url: str) -> None:
    context = browser.new_context(bypass_csp=True)
    pg = context.new_page()
    try:

        def slow(route: Any) -> None:
            time.sleep(1.5)
            route.continue_()

        pg.route("**/api/vehicles", slow)
        pg.goto(base_url + "/", wait_until="commit")
        pg.wait_for_selector("#run")
        assert pg.locator("#run").is_disabled()
        assert pg.locator("#loading").is_visible()
        pg.wait_for_selector("body[data-ready='true']", timeout=30_000)
        assert pg.locator("#loading").is_hidden()
        assert "ready" in pg.locator("#status").inner_text()
        wait_valid(pg)
    finally:
        context.close()


def test_compare_five_machines_fits_a_laptop_screen(browser: Any, base_url: str) -> None:
    context = browser.new_context(viewport={"width": 1366, "height": 768}, bypass_csp=True)
    pg = context.new_page()
    try:
        pg.goto(base_url + "/")
        pg.wait_for_selector("body[data-ready='true']")
        names = pg.evaluate(
            "fetch('/api/vehicles').then(r => r.json()).then(v => v"
            ".filter(m => m.kind === 'rubber_tired_skidder').map(m => m.name).slice(0, 5))"
        )
        assert len(names) == 5
        for name in names:
            pg.check(f"#compare-list input[value='{name}']")
        wait_valid(pg)
        pg.click("#compare")
        pg.wait_for_selector("#compare-table tbody tr")
        wrap = pg.locator(".scroll", has=pg.locator("#compare-table"))
        assert wrap.evaluate("el => el.scrollWidth <= el.clientWidth"), "the table scrolls"
        assert pg.evaluate("document.documentElement.scrollWidth") <= 1366
        sticky = pg.locator("#compare-table tbody th").first.evaluate(
            "el => getComputedStyle(el).position"
        )
        assert sticky == "sticky"
        assert pg.locator("#compare-winner").inner_text().startswith("Lowest cost:")
        # each machine at its own estimated cost; an edited cost is used by the next run
        assert pg.locator("#compare-table td.setting .tag").count() == 10
        pg.fill("#cmp-operating_cost-0", "250")
        pg.locator("#cmp-operating_cost-0").dispatch_event("change")
        pg.click("#compare")
        pg.wait_for_function(
            "document.getElementById('cmp-operating_cost-0').value === '250' && "
            "document.querySelectorAll('#compare-table td.setting .tag').length === 9"
        )
        # a rut limit not reached shows "> 500", never "500"
        trips = pg.locator(
            "#compare-table tr", has=pg.locator("th:text-is('Fewest round trips to rut limit')")
        )
        cells = trips.locator("td.num").all_inner_texts()
        assert all(c.startswith("> 500") or not c.startswith("500") for c in cells)
    finally:
        context.close()


def test_phone_width_keeps_a_segment_note_in_view(phone: Any) -> None:
    pg = phone
    pg.locator('[id="f-segment[3].slope"]').fill("95")
    run(pg)
    note = pg.locator('[id="d-segment[3]"]')
    assert note.inner_text().strip()
    box = note.bounding_box()
    assert box is not None and box["x"] >= 0 and box["x"] + box["width"] <= 390
    assert note.evaluate("el => el.scrollWidth <= el.clientWidth + 1")
    assert pg.evaluate("document.documentElement.scrollWidth") <= 390


def test_slip_at_the_model_floor_is_noted(page: Any) -> None:
    run(page)
    assert grid_cell(page, "Slip (loaded)", 1).startswith("9.1")
    assert "model's floor" in page.locator("#grid-note").inner_text()
    assert grid_cell(page, "Winch tension", 1).endswith("0")  # forces to 10 lb


def test_a_rut_limit_before_the_required_trips_is_a_finding(page: Any) -> None:
    set_value(page, "segment[2].max_rut_depth", 1)
    set_value(page, "operation.required_trips", 200)
    run(page)
    assert page.locator("#rut tr[data-short='true']").count() >= 1
    assert "Runs, but the rut limit comes before" in page.locator("#diagnostics").inner_text()
    assert page.locator("#bar-results .chip.bad").count() == 1
    assert page.locator("#diagnostics .ok").count() == 0


# ---------------------------------------------------------------------------- issue 12: the endpoints
def test_check_answers_200_with_problems_and_warnings(api: httpx.Client) -> None:
    bad = copy.deepcopy(EXAMPLE)
    bad["segment"][0]["cone_index"] = -1
    r = api.post("/api/check", json=bad)
    assert r.status_code == 200
    assert r.json() == {
        "ok": False,
        "problems": ["segment[1].cone_index = -1: Input should be greater than 0"],
        "warnings": [],
    }
    assert api.post("/api/check", json=EXAMPLE).json() == {
        "ok": True,
        "problems": [],
        "warnings": [],
    }
    odd = copy.deepcopy(EXAMPLE)
    odd["operation"]["suspension"] = "full"
    (w,) = api.post("/api/check", json=odd).json()["warnings"]
    assert w["code"] == "implausible_combination" and w["severity"] == "warning"
    assert api.post("/api/check", json=[1, 2]).json()["ok"] is False


def test_kind_defaults_carry_the_machines_cost_and_payload(api: httpx.Client) -> None:
    d = api.get("/api/kind-defaults/forwarder", params={"units": "si"}).json()
    machine = next(m for m in api.get("/api/vehicles").json() if m["kind"] == "forwarder")
    assert d["machine"] == machine["name"] and d["scenario"]["units"] == "si"
    assert d["operation"]["operating_cost"] == machine["operating_cost"]
    catalogue_turn = machine["turn_weight_lb"] * 0.45359237
    if d["origin"]["turn_weight"] == "catalogue estimate":
        assert d["operation"]["turn_weight"] == pytest.approx(catalogue_turn, abs=0.1)
    else:  # the catalogue's turn does not pass on the default trail: the largest that does
        assert d["origin"]["turn_weight"] == "largest passing load on the default trail"
        assert d["operation"]["turn_weight"] < catalogue_turn
        assert d["operation"]["turn_weight"] % 50 == 0 and d["notes"]
    assert d["scenario"]["operation"]["suspension"] == "full"
    assert api.get("/api/kind-defaults/tractor").status_code == 404


def test_drafts_save_and_open_with_their_problems(api: httpx.Client) -> None:
    bad = copy.deepcopy(EXAMPLE)
    bad["vehicle"]["weight"] = -5
    text = api.post("/api/draft/toml", json=bad).text
    assert text.startswith("# DRAFT") and "vehicle.weight = -5" in text
    opened = api.post(
        "/api/draft/open", content=text.encode(), headers={"Content-Type": "text/plain"}
    ).json()
    assert opened["ok"] is False and opened["scenario"]["vehicle"]["weight"] == -5
    assert any(p.startswith("vehicle.weight = -5") for p in opened["problems"])
    good = api.post("/api/draft/toml", json=EXAMPLE).text
    assert not good.startswith("#") and tomllib.loads(good)["vehicle"]["weight"] == 22000


def test_fair_compare_endpoint(api: httpx.Client) -> None:
    machines = [m for m in api.get("/api/vehicles").json() if m["kind"] == "rubber_tired_skidder"][
        :2
    ]
    body = {
        "scenario": EXAMPLE,
        "machines": [
            {"preset": machines[0]["name"]},
            {"preset": machines[1]["name"], "operating_cost": 99},
        ],
    }
    d = api.post("/api/compare/machines", json=body).json()
    assert [s["operating_cost"] for s in d["settings"]] == [machines[0]["operating_cost"], 99]
    assert d["settings"][1]["origin"]["operating_cost"] == "given"
    assert [s["turn_weight"] for s in d["settings"]] == [m["turn_weight_lb"] for m in machines]
    trips = next(r for r in d["rows"] if r["unit"] == "trips")
    for text, exceeds, value in zip(trips["texts"], trips["exceeds"], trips["values"], strict=True):
        assert text == (f"> {value:.0f}" if exceeds else f"{value:,.0f}")
    assert d["winner"].startswith("Lowest cost:") or d["winner"].startswith("No machine")
    bad = api.post(
        "/api/compare/machines", json={**body, "machines": [{"preset": "x"}, {"preset": "y"}]}
    )
    assert bad.status_code == 422


def test_about(api: httpx.Client) -> None:
    from skidpc import __version__

    d = api.get("/api/about").json()
    assert d["version"] == __version__ and "not been field validated" in d["limits"]
    assert d["slip_floor_percent"] == pytest.approx(9.100001) and d["max_round_trips"] == 500


# ---------------------------------------------------------------------------- issue 21
def page_scenario(page: Any) -> dict[str, Any]:
    """The scenario as the page keeps it (what it runs and saves)."""
    return page.evaluate("window.skidpc.scenario()")


def test_a_decimal_comma_is_read_or_refused_never_dropped(page: Any) -> None:
    # 21.1: Chromium's number inputs dropped the comma: "12,5" ran as 125
    set_value(page, "segment[1].distance", "12,5")
    set_value(page, "vehicle.weight", "22000,5")
    wait_valid(page)
    sc = page_scenario(page)
    assert sc["segment"][0]["distance"] == 12.5
    assert sc["vehicle"]["weight"] == 22000.5
    # "1,250" could be 1250 or 1.25: refused beside the field, the scenario keeps its value
    set_value(page, "operation.turn_weight", "1,250")
    page.wait_for_function(
        "document.getElementById('f-operation.turn_weight').getAttribute('aria-invalid') === 'true'"
    )
    msg = page.locator('[id="m-operation.turn_weight"]').inner_text()
    assert "1250" in msg and "1.25" in msg
    assert page.locator("#run").is_disabled()
    assert page_scenario(page)["operation"]["turn_weight"] == EXAMPLE["operation"]["turn_weight"]
    # text is refused with one message, not two
    set_value(page, "operation.turn_weight", "1e400")
    page.wait_for_function(
        "document.getElementById('m-operation.turn_weight').textContent.includes('1e400')"
    )
    assert page.locator("#error-list li").count() == 1
    set_value(page, "operation.turn_weight", "8000")
    wait_valid(page)
    # the paste box and the compare settings read the same way
    page.click("details.paste summary")
    page.fill("#paste-area", "40,5\t-5,5\t120\n")
    page.click("#paste-append")
    assert page_scenario(page)["segment"][3]["distance"] == 40.5
    assert page_scenario(page)["segment"][3]["slope"] == -5.5
    assert page.js_errors == []


def test_a_catalogue_machine_brings_its_own_cost_and_turn(page: Any, api: httpx.Client) -> None:
    # 21.3: picking a machine kept the previous one's $/hr and turn weight (and title),
    # while Compare ran the same machine at its own
    m = next(
        m
        for m in api.get("/api/vehicles").json()
        if m["kind"] == "rubber_tired_skidder"
        and m["operating_cost"] != EXAMPLE["operation"]["operating_cost"]
    )
    page.select_option("#machine", m["name"])
    page.wait_for_function(
        "c => document.getElementById('f-operation.operating_cost').value === String(c)",
        arg=m["operating_cost"],
    )
    assert field(page, "operation.turn_weight").input_value() == f"{m['turn_weight_lb']:g}"
    assert field(page, "title").input_value() == f"{m['label']} on this trail"
    note = page.locator('[id="c-operation.operating_cost"]').inner_text()
    assert "catalogue" in note and m["label"] in note
    run(page)
    page.check(f"#compare-list input[value='{m['name']}']")
    other = next(x["name"] for x in api.get("/api/vehicles").json() if x["name"] != m["name"])
    page.check(f"#compare-list input[value='{other}']")
    page.click("#compare")
    page.wait_for_selector("#compare-table tbody tr")
    assert page.input_value("#cmp-operating_cost-0") == f"{m['operating_cost']:g}"
    assert page.input_value("#cmp-turn_weight-0") == f"{m['turn_weight_lb']:g}"
    # the page's run and Compare give the same cost for the same machine
    shown = page.locator("#summary tr", has=page.locator("th:text-is('Cost')")).first
    cost = shown.locator("td.num").inner_text()
    row = page.locator("#compare-table tr", has=page.locator("th:text-is('Cost')")).first
    assert row.locator("td.num").first.inner_text().startswith(cost)
    # an edit makes the figure the user's
    set_value(page, "operation.operating_cost", 120)
    assert page.locator('[id="c-operation.operating_cost"]').count() == 0
    assert page.js_errors == []


@pytest.mark.parametrize("kind", ["forwarder", "clambunk_skidder", "tracked_skidder"])
def test_each_kinds_default_machine_passes_on_the_default_trail(page: Any, kind: str) -> None:
    # 21.8: a kind's default machine and turn failed at once (tire_load_exceeded)
    page.select_option('[id="f-vehicle.kind"]', kind)
    page.wait_for_function(
        "k => document.getElementById('status').textContent.startsWith('Vehicle kind:')",
        arg=kind,
    )
    run(page)
    assert page.locator("#diagnostics .diag.error").count() == 0
    assert "Stopped" not in page.locator("#bar-results").inner_text()


def test_a_failed_run_is_marked_out_of_date_after_an_edit(page: Any) -> None:
    # 21.4: "Stopped: tire_load_exceeded" stayed unmarked beside "The scenario is valid"
    set_value(page, "operation.turn_weight", 20000)
    run(page)
    assert "Stopped" in page.locator("#bar-results").inner_text()
    set_value(page, "operation.turn_weight", 8000)
    wait_valid(page)
    assert "out of date" in page.locator("#bar-results").inner_text()
    assert page.locator("#stale").is_visible()
    # a unit switch: no US figures left in the bar, unmarked
    run(page)
    assert "MBF" in page.locator("#bar-results").inner_text()
    page.select_option('[id="f-units"]', "si")
    page.wait_for_function("document.getElementById('status').textContent.startsWith('Converted')")
    bar = page.locator("#bar-results").inner_text()
    assert "run again" in bar and "MBF" not in bar and "min" not in bar


def test_a_unit_switch_keeps_the_machines_of_the_other_kinds(page: Any) -> None:
    # 21.5: an edited skidder came back as the catalogue machine after a unit switch
    set_value(page, "vehicle.weight", 23000)
    wait_valid(page)
    page.select_option('[id="f-vehicle.kind"]', "forwarder")
    page.wait_for_selector('[id="f-vehicle.bogie_tracks.width"]')
    wait_valid(page)
    page.select_option('[id="f-units"]', "si")
    page.wait_for_function("document.getElementById('status').textContent.startsWith('Converted')")
    wait_valid(page)
    page.select_option('[id="f-vehicle.kind"]', "rubber_tired_skidder")
    page.wait_for_function("!document.getElementById('f-vehicle.bogie_tracks.width')")
    assert full_value(page, "vehicle.weight") == pytest.approx(23000 * 0.45359237, rel=1e-9)
    assert field(page, "title").input_value() == EXAMPLE["title"]
    page.select_option('[id="f-units"]', "us")
    page.wait_for_function("document.getElementById('f-vehicle.weight').value === '23000'")
    assert page.js_errors == []


def test_a_failed_run_shows_every_segments_inputs(page: Any) -> None:
    # 21.9: the grid blanked distance, slope and cone index; the slip chart was an
    # empty 0-400 % plot
    set_value(page, "operation.turn_weight", 20000)
    run(page)
    for j, seg in enumerate(EXAMPLE["segment"], start=1):
        assert grid_cell(page, "Distance", j) == f"{seg['distance']:,.1f}"
        assert grid_cell(page, "Slope", j) == f"{seg['slope']:,.1f}"
        assert grid_cell(page, "Cone index", j) == f"{seg['cone_index']:,.1f}"
    assert grid_cell(page, "Speed (loaded)", 1) == "—"
    assert "No slip to draw" in page.locator("#chart-slip").inner_text()
    assert page.locator("#chart-slip .main-svg").count() == 0
    set_value(page, "operation.turn_weight", 8000)
    run(page)
    assert page.locator("#chart-slip .main-svg").count() > 0


def test_compare_flags_machines_that_rut_the_trail_first(page: Any, api: httpx.Client) -> None:
    # 21.10: a machine reaching the rut limit after few round trips was "fastest turn"
    # with no caveat; rank by cost, soil damage or both
    names = [
        m["name"] for m in api.get("/api/vehicles").json() if m["kind"] == "rubber_tired_skidder"
    ]
    scenario = copy.deepcopy(EXAMPLE)
    scenario["operation"]["required_trips"] = 400
    d = api.post(
        "/api/compare/machines",
        json={"scenario": scenario, "machines": [{"preset": n} for n in names]},
    ).json()
    short = [r["machine"] for r in d["rut"] if r["short"]]
    assert short, "the test needs a machine that ruts the trail before 400 trips"
    set_value(page, "operation.required_trips", 400)
    for n in names:
        page.check(f"#compare-list input[value='{n}']")
    wait_valid(page)
    page.click("#compare")
    page.wait_for_selector("#compare-table tbody tr")
    assert page.locator("#compare-table td[data-short='true']").count() == len(short)
    label = next(m["label"] for m in api.get("/api/vehicles").json() if m["name"] == short[0])
    caveats = page.locator("#compare-caveats").inner_text()
    assert label in caveats and "before the 400 required" in caveats
    page.select_option("#compare-rank", "both")
    page.click("#compare")
    page.wait_for_function(
        "document.getElementById('compare-winner').textContent.includes('required round trips')"
    )
    winner = page.locator("#compare-winner").inner_text()
    assert label not in winner
    page.select_option("#compare-rank", "soil")
    page.click("#compare")
    page.wait_for_function(
        "document.getElementById('compare-winner').textContent.startsWith('Least soil damage')"
    )
    assert page.js_errors == []


def test_the_first_load_does_not_wait_for_the_chart_library(browser: Any, base_url: str) -> None:
    # 21.18: plotly.min.js (4.8 MB) held the first load for 4-6 s; it now comes after
    context = browser.new_context(bypass_csp=True)
    pg = context.new_page()
    try:
        seen: list[str] = []
        pg.on("request", lambda r: seen.append(r.url))
        t0 = time.monotonic()
        pg.goto(base_url + "/")
        pg.wait_for_selector("body[data-ready='true']", timeout=30_000)
        ready = time.monotonic() - t0
        print(f"first load: ready in {ready:.2f} s")
        plotly_at = [i for i, u in enumerate(seen) if u.endswith("/static/plotly.min.js")]
        api_at = [i for i, u in enumerate(seen) if "/api/check" in u]
        assert api_at and (not plotly_at or plotly_at[0] > api_at[0])
        assert ready < 3.0  # 1.5 s on an idle machine; the test machine is shared
        pg.wait_for_function("typeof window.Plotly === 'object'", timeout=30_000)
        wait_valid(pg)
        pg.click("#run")
        pg.wait_for_selector("#chart-rut .main-svg", timeout=30_000)
    finally:
        context.close()


def _long_trail(n: int) -> dict[str, Any]:
    sc = copy.deepcopy(EXAMPLE)
    sc["segment"] = [dict(EXAMPLE["segment"][k % 3]) for k in range(n)]
    return sc


@pytest.mark.parametrize(("n", "limit", "run_limit"), [(200, 2.0, 2.0), (2000, 4.0, 4.0)])
def test_a_long_trail_opens_and_runs_in_seconds(
    page: Any, tmp_path: Path, n: int, limit: float, run_limit: float
) -> None:
    # 21.18: a 2,000-segment trail took 11-16 s to display (a million rut depths sent,
    # 80,000 grid cells drawn); the results grid and the rut table show 50 segments a
    # page, and only the page's rut curves (and those reaching their limit first) are sent.
    # Then 3.7-5.6 s: the profile editor's 22,000 inputs, each a layer the browser walks at
    # every layout the charts force; past 100 segments the editor shows 50 rows a page too,
    # and the chart library's first-chart cost is paid by a warm-up once it is loaded
    path = tmp_path / "long.json"
    path.write_text(json.dumps(_long_trail(n)), encoding="utf-8")
    page.wait_for_function("typeof window.Plotly === 'object'", timeout=30_000)
    wait_valid(page)
    t0 = time.monotonic()
    page.set_input_files("#open-file", str(path))
    page.wait_for_function(
        f"document.getElementById('profile-range').textContent === 'Segments 1–50 of {n}'",
        timeout=60_000,
    )
    shown = time.monotonic() - t0
    assert page.locator("#profile-body tr.seg-row").count() == 50
    assert page.evaluate("window.skidpc.scenario().segment.length") == n
    wait_valid(page)
    t1 = time.monotonic()
    page.click("#run")
    page.wait_for_selector("#chart-rut .main-svg", timeout=120_000)
    page.wait_for_function(
        "document.getElementById('status').textContent.startsWith('Run complete')"
    )
    ran = time.monotonic() - t1
    print(f"{n} segments: profile shown in {shown:.2f} s, run shown in {ran:.2f} s")
    legend = page.evaluate("document.getElementById('chart-rut').data.length")
    assert legend <= 14
    cols = "document.querySelectorAll('#grid thead th[data-col]').length"
    rows = "document.querySelectorAll('#rut tbody tr').length"
    assert page.evaluate(cols) == 50 and page.evaluate(rows) == 50
    assert page.locator("#page-range").text_content() == f"Segments 1–50 of {n}"
    # the summary stays whole: the trail's production, not a page's
    assert page.locator("#summary tbody tr").count() > 3
    page.click("#page-next")
    expect_first = "document.querySelector('#grid thead th[data-col]').dataset.col === '51'"
    page.wait_for_function(expect_first)
    assert page.locator("#rut tbody tr th").first.text_content() == "51"
    page.fill("#page-seg", str(n - 3))
    page.press("#page-seg", "Enter")
    page.wait_for_function(
        f"[...document.querySelectorAll('#grid thead th[data-col]')].some("
        f"(th) => th.dataset.col === '{n - 3}')"
    )
    # the rut chart's curves follow the page shown
    page.wait_for_function(
        f"document.getElementById('chart-rut').data.some((t) => (t.text || []).includes("
        f"'Seg {n - 3}'))",
        timeout=30_000,
    )
    assert page.js_errors == []
    # benchmarks/bench_page.py (median of 3, Run to results painted, a shared 2-CPU
    # machine under load): 200 segments 0.73 s before, 0.62 s after; 2,000 3.74 s before,
    # 0.99 s after. The limits leave room for the test machine's load.
    assert shown < limit and ran < run_limit


def test_a_long_profile_is_edited_a_page_at_a_time(page: Any, tmp_path: Path) -> None:
    # 21.18: past 100 segments the editor shows 50 rows a page; edits, moves, deletions
    # and the error summary's links reach every segment
    path = tmp_path / "long.json"
    path.write_text(json.dumps(_long_trail(150)), encoding="utf-8")
    page.set_input_files("#open-file", str(path))
    page.wait_for_function(
        "document.getElementById('profile-range').textContent === 'Segments 1–50 of 150'"
    )
    assert page.locator("#profile-body tr.seg-row").count() == 50
    assert page.locator("#profile-prev").is_disabled()
    page.click("#profile-next")
    page.wait_for_function(
        "document.getElementById('profile-range').textContent === 'Segments 51–100 of 150'"
    )
    assert page.locator("#profile-body tr.seg-row").first.get_attribute("data-seg") == "51"
    set_value(page, "segment[60].distance", 123)
    page.wait_for_function("window.skidpc.scenario().segment[59].distance === 123")
    # a move across the page boundary shows the moved row where it went
    page.click('[data-seg-up="50"]')
    page.wait_for_function(
        "document.getElementById('profile-range').textContent === 'Segments 1–50 of 150'"
    )
    moved = [s["distance"] for s in page.evaluate("window.skidpc.scenario().segment")[49:51]]
    assert moved == [EXAMPLE["segment"][50 % 3]["distance"], EXAMPLE["segment"][49 % 3]["distance"]]
    # an error on a segment of another page: its summary line brings it into view
    page.fill("#profile-seg", "140")
    page.press("#profile-seg", "Enter")
    page.wait_for_function(
        "document.getElementById('profile-range').textContent === 'Segments 101–150 of 150'"
    )
    assert page.evaluate("document.activeElement.id") == "f-segment[140].distance"
    set_value(page, "segment[140].distance", -5)
    page.wait_for_function("document.querySelectorAll('#error-list li button').length > 0")
    page.click("#profile-prev")
    page.click("#profile-prev")
    page.wait_for_function(
        "document.getElementById('profile-range').textContent === 'Segments 1–50 of 150'"
    )
    page.locator("#error-list li button").first.click()
    page.wait_for_function("document.activeElement.id === 'f-segment[140].distance'")
    assert field(page, "segment[140].distance").get_attribute("aria-invalid") == "true"
    # a deletion keeps the page and its numbering
    page.click('[data-seg-del="100"]')
    page.wait_for_function(
        "document.getElementById('profile-range').textContent === 'Segments 101–149 of 149'"
    )
    assert page.evaluate("window.skidpc.scenario().segment.length") == 149
    assert page.js_errors == []


def test_messages_name_the_field_in_words(page: Any) -> None:
    # 21.14: labels, not field paths; words, not codes, in the bar; a turn of 0 warned
    set_value(page, "vehicle.weight", -5000)
    page.wait_for_function(
        "document.getElementById('f-vehicle.weight').getAttribute('aria-invalid') === 'true'"
    )
    item = page.locator("#error-list li").first.inner_text()
    assert item == "Empty machine weight must be greater than 0 (-5000 given)"
    assert page.locator('[id="m-vehicle.weight"]').inner_text() == "must be greater than 0"
    set_value(page, "vehicle.weight", 22000)
    set_value(page, "operation.turn_weight", 0)
    page.wait_for_function(
        "document.getElementById('warning-list').textContent.includes('no logs')"
    )
    beside = page.locator('[id="f-operation.turn_weight"]').locator("xpath=../..").inner_text()
    assert "A turn weight of 0" in beside
    set_value(page, "operation.turn_weight", 20000)
    run(page)
    bar = page.locator("#bar-results").inner_text()
    assert "tire_load_exceeded" not in bar and "Stopped on segment" in bar
    assert page.js_errors == []


def test_run_leads_to_the_results(page: Any) -> None:
    # 21.15: Enter in a field runs; the results scroll into view with the focus; Run is
    # early in the Tab order
    field(page, "operation.operating_cost").fill("100")
    field(page, "operation.operating_cost").press("Enter")
    page.wait_for_function(
        "document.getElementById('status').textContent.startsWith('Run complete')",
        timeout=30_000,
    )
    assert page.evaluate("document.activeElement.id") == "h-results"
    box = page.locator("#h-results").bounding_box()
    assert box is not None and -2 <= box["y"] < 900
    order = page.evaluate(
        """() => [...document.querySelectorAll('a[href], button, input, select, textarea')]
            .filter(e => !e.disabled && e.offsetParent !== null).map(e => e.id)"""
    )
    assert order.index("run") < order.index("f-title")


def test_a_machine_level_warning_is_shown_once(page: Any) -> None:
    # 21.23: the bogie-track rut-model warning came once a segment
    page.select_option('[id="f-vehicle.kind"]', "forwarder")
    page.wait_for_selector('[id="f-vehicle.bogie_tracks.width"]')
    set_value(page, "vehicle.bogie_tracks.width", 30)
    set_value(page, "vehicle.bogie_tracks.contact_length", 75)
    run(page)
    text = page.locator("#diagnostics").inner_text()
    assert text.count("rut_model_out_of_range") == 1
    assert "on segments 1, 2, 3" in text
    assert page.locator(".diag-note:has-text('rut_model_out_of_range')").count() == 0


def test_the_rut_chart_marks_the_required_round_trips(page: Any) -> None:
    # 21.16
    set_value(page, "operation.required_trips", 300)
    run(page)
    page.wait_for_selector("#chart-rut .main-svg", timeout=30_000)  # drawn once Plotly loads
    names = page.evaluate("document.getElementById('chart-rut').data.map(t => t.name)")
    assert "Required: 300 round trips" in names
    top = page.evaluate("document.getElementById('chart-rut').layout.xaxis.range[1]")
    assert top >= 300
    assert "Required round trips" in page.locator("#rut thead").inner_text()


def test_speed_hints_and_the_map_panel_have_units(page: Any) -> None:
    # 21.12: "1.5 mph" in SI; the terrain panel's fields without a unit
    assert "1.5 mph" in page.locator('[id="h-vehicle.min_speed"]').inner_text()
    assert "(ft)" in page.locator("label[for='terrain-min_length']").inner_text()
    page.select_option('[id="f-units"]', "si")
    page.wait_for_function("document.getElementById('status').textContent.startsWith('Converted')")
    assert page.locator('[id="h-vehicle.min_speed"]').inner_text() == "empty or 0: 2.41 km/h"
    assert "km/h" in page.locator('[id="h-vehicle.max_speed"]').inner_text()
    assert "mph" not in page.locator("#vehicle-fields").inner_text()
    assert "(m)" in page.locator("label[for='terrain-min_length']").inner_text()
    assert "(kPa)" in page.locator("label[for='terrain-cone_index']").inner_text()


CONTRAST = """() => {
  const lum = (c) => {
    const [r, g, b] = c.map((v) => { v /= 255; return v <= 0.03928 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4; });
    return 0.2126 * r + 0.7152 * g + 0.0722 * b;
  };
  const rgba = (s) => (s.match(/[\\d.]+/g) || []).map(Number);
  const bg = (el) => {
    for (let e = el; e; e = e.parentElement) {
      const c = rgba(getComputedStyle(e).backgroundColor);
      if (c.length === 3 || (c.length === 4 && c[3] > 0.5)) return c.slice(0, 3);
    }
    return [255, 255, 255];
  };
  const bad = [];
  for (const el of document.querySelectorAll('body *')) {
    if (!el.offsetParent && getComputedStyle(el).position !== 'fixed') continue;
    if (el.closest('button:disabled, [disabled], .js-plotly-plot, option')) continue;
    const own = [...el.childNodes].some((n) => n.nodeType === 3 && n.textContent.trim());
    if (!own) continue;
    const fg = rgba(getComputedStyle(el).color).slice(0, 3);
    const [a, b] = [lum(fg), lum(bg(el))];
    const ratio = (Math.max(a, b) + 0.05) / (Math.min(a, b) + 0.05);
    if (ratio < 4.5) bad.push(`${el.tagName}.${el.className} "${el.textContent.trim().slice(0, 30)}" ${ratio.toFixed(2)}`);
  }
  return bad;
}"""


def test_every_text_has_a_contrast_of_4_5(page: Any, api: httpx.Client) -> None:
    # 21.21: the green "valid" was 3.25:1, the best cells 2.91:1
    wait_valid(page)
    assert page.evaluate(CONTRAST) == []
    set_value(page, "operation.required_trips", 400)
    run(page)
    names = [
        m["name"] for m in api.get("/api/vehicles").json() if m["kind"] == "rubber_tired_skidder"
    ]
    for n in names[-3:]:
        page.check(f"#compare-list input[value='{n}']")
    page.click("#compare")
    page.wait_for_selector("#compare-table tbody tr")
    assert page.evaluate(CONTRAST) == []


def test_fields_and_hints_for_the_current_kind_only(page: Any) -> None:
    # 21.24: a forwarder showed the arch and skidding-resistance fields and every kind's hint
    assert (
        "lead point, behind the rear axle" in page.locator('[id="h-vehicle.hitch_x"]').inner_text()
    )
    assert field(page, "operation.arch").count() == 1
    page.select_option('[id="f-vehicle.kind"]', "forwarder")
    page.wait_for_selector('[id="f-vehicle.bogie_tracks.width"]')
    hint = page.locator('[id="h-vehicle.hitch_x"]').inner_text()
    assert hint == "the load centre, ahead of the bogie"
    assert field(page, "operation.arch").count() == 0
    assert field(page, "operation.skid_resistance").count() == 0
    # a forwarder dragging its logs takes them again
    page.select_option('[id="f-operation.suspension"]', "dragged")
    page.wait_for_selector('[id="f-operation.arch"]')
    assert field(page, "operation.skid_resistance").count() == 1
    wait_valid(page)


def test_a_saved_file_has_the_numbers_shown_after_a_unit_switch(page: Any, tmp_path: Path) -> None:
    # 21.22: weight = 9979.032140000001 after US -> SI
    page.select_option('[id="f-units"]', "si")
    page.wait_for_function("document.getElementById('status').textContent.startsWith('Converted')")
    wait_valid(page)
    with page.expect_download() as info:
        page.click("#save-toml")
    out = tmp_path / "si.toml"
    info.value.save_as(out)
    text = out.read_text(encoding="utf-8")
    assert "weight = 9979.03214\n" in text
    assert "00000" not in text and "99999" not in text


# ---------------------------------------------------------------------------- issue 21: the page is the command line
# The summary rows of the page (quantity, unit) and the result JSON's summary field each is.
SUMMARY_FIELDS = {
    "Turn weight": "turn_weight",
    "Turn time": "turn_time",
    ("Production", "MBF/hr"): "production_mbf_per_hour",
    ("Production", "CCF/hr"): "production_ccf_per_hour",
    ("Production", "m³/hr"): "production_m3_per_hour",
    ("Cost", "$/MBF"): "cost_per_mbf",
    ("Cost", "$/CCF"): "cost_per_ccf",
    ("Cost", "$/m³"): "cost_per_m3",
}


def _shown_full_values(page: Any) -> tuple[dict[str, list[float | None]], dict[str, float]]:
    """The grid's rows and the summary's as the page holds them: each cell's full value
    (its hover text), None for a dash."""
    grid = page.evaluate(
        """() => Object.fromEntries([...document.querySelectorAll('#grid tbody tr')]
            .filter(tr => !tr.classList.contains('diag-row') && tr.querySelector('td.num'))
            .map(tr => [tr.querySelector('th').textContent,
              [...tr.querySelectorAll('td.num')].map(td => {
                const t = (td.getAttribute('title') || '').split(' — ')[0];
                return t === '' ? null : Number(t); })]))"""
    )
    summary = page.evaluate(
        """() => [...document.querySelectorAll('#summary tbody tr')].map(tr => [
            tr.querySelector('th').textContent, tr.querySelector('td.unit').textContent,
            Number(tr.querySelector('td.num').getAttribute('title')
              || tr.querySelector('td.num').textContent.replace(/,/g, ''))])"""
    )
    out: dict[str, float] = {}
    for quantity, unit, value in summary:
        key = SUMMARY_FIELDS.get(quantity) or SUMMARY_FIELDS[(quantity, unit)]
        out[str(key)] = value
    return grid, out


@pytest.mark.parametrize("units", ["us", "si"])
@pytest.mark.parametrize(
    "kind", ["rubber_tired_skidder", "forwarder", "clambunk_skidder", "tracked_skidder"]
)
def test_the_pages_run_is_skidpc_run_of_the_saved_toml(
    page: Any, tmp_path: Path, kind: str, units: str
) -> None:
    """Issue 21: what the page shows after Run is ``skidpc run --format json`` of the TOML
    the page saves, for every vehicle kind in both unit systems: the summary and every
    segment's speeds, slips and loads (each cell's full value) to 1e-9 relative."""
    import subprocess
    import sys

    from skidpc.report import TRACKED_DIRECTION_ROWS, WHEELED_DIRECTION_ROWS

    if kind != "rubber_tired_skidder":
        page.select_option('[id="f-vehicle.kind"]', kind)
        page.wait_for_function(
            "() => document.getElementById('status').textContent.startsWith('Vehicle kind:')"
        )
    wait_valid(page)
    if units == "si":
        page.select_option('[id="f-units"]', "si")
        page.wait_for_function(
            "() => document.getElementById('status').textContent.startsWith('Converted')"
        )
    run(page)
    with page.expect_download() as info:
        page.click("#save-toml")
    saved = tmp_path / "page.toml"
    info.value.save_as(saved)
    cli = subprocess.run(
        [sys.executable, "-m", "skidpc", "run", str(saved), "--format", "json"],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert cli.returncode == 0, cli.stderr
    result = json.loads(cli.stdout)
    assert result["units"] == units and result["vehicle_kind"] == kind and result["ok"]
    grid, summary = _shown_full_values(page)
    # the summary: every row shown is the command's, and every non-null figure is shown
    expected = {k: v for k, v in result["summary"].items() if k in SUMMARY_FIELDS.values()}
    assert set(summary) == {k for k, v in expected.items() if v is not None}
    for key, value in summary.items():
        assert value == pytest.approx(expected[key], rel=1e-9, abs=0), key
    # per segment, loaded and unloaded: speeds, slips (shown in %), loads or pressures
    rows = TRACKED_DIRECTION_ROWS if kind == "tracked_skidder" else WHEELED_DIRECTION_ROWS
    segments = result["segments"]
    assert len(segments) == len(page.evaluate("window.skidpc.scenario().segment"))
    checked = 0
    for direction in ("loaded", "unloaded"):
        for attr, name, _, _ in rows:
            shown = grid[f"{name} ({direction})"]
            want = [s[direction][attr] for s in segments]
            if attr == "slip":
                want = [None if v is None else 100 * v for v in want]
            assert len(shown) == len(want), name
            for got, exp in zip(shown, want, strict=True):
                assert (got is None) == (exp is None), (name, direction)
                if exp is not None:
                    assert got == pytest.approx(exp, rel=1e-9, abs=1e-12), (name, direction)
                    checked += 1
    for name, attr in (
        ("Log normal force", "log_normal_force"),
        ("Log tangential force", "log_tangential_force"),
        ("Winch tension", "winch_tension"),
    ):
        for got, seg in zip(grid[name], segments, strict=True):
            assert (got is None) == (seg[attr] is None), name
            if got is not None:
                assert got == pytest.approx(seg[attr], rel=1e-9, abs=1e-12), name
    assert checked >= 2 * len(rows) * len(segments) - 2 * len(segments)
    assert page.js_errors == []


# ---------------------------------------------------------------------------- issue 20: Part D in the editor
def test_the_editor_takes_every_part_d_field(page: Any, tmp_path: Path) -> None:
    """Issue 20: each segment's surface (a select of the schema's classes), its speed
    ceilings loaded and unloaded (optional numbers) and, for a forwarder or a clambunk
    skidder only, the front bogie; a refusal beside its field; the saved TOML carries them
    and an opened file shows them."""
    schema = page.evaluate("fetch('/api/schema').then(r => r.json())")
    allowed = schema["$defs"]["Segment"]["properties"]["surface"]["anyOf"][0]["enum"]
    options = page.eval_on_selector_all(
        '[id="f-segment[1].surface"] option', "os => os.map(o => o.value)"
    )
    assert options == ["", *allowed]
    assert field(page, "segment[1].speed_limit_loaded").input_value() == ""
    assert field(page, "vehicle.front_bogie").count() == 0  # a skidder has no front bogie
    page.select_option('[id="f-segment[2].surface"]', "skid_road")
    set_value(page, "segment[1].speed_limit_loaded", "2,5")
    set_value(page, "segment[3].speed_limit_unloaded", 3)
    wait_valid(page)
    sc = page.evaluate("window.skidpc.scenario()")
    assert sc["segment"][1]["surface"] == "skid_road"
    assert sc["segment"][0]["speed_limit_loaded"] == 2.5
    assert sc["segment"][2]["speed_limit_unloaded"] == 3
    # a refusal beside its field
    set_value(page, "segment[3].speed_limit_unloaded", 0)
    page.wait_for_function(
        "document.getElementById('f-segment[3].speed_limit_unloaded')"
        ".getAttribute('aria-invalid') === 'true'"
    )
    assert "greater than 0" in page.locator('[id="m-segment[3].speed_limit_unloaded"]').inner_text()
    set_value(page, "segment[3].speed_limit_unloaded", 3)
    wait_valid(page)
    run(page)
    # the ceiling governs: segment 1's loaded speed is at most 2.5 mph
    assert float(grid_cell(page, "Speed (loaded)", 1)) <= 2.5
    # a forwarder takes the front bogie; a surface without its published speeds is
    # refused beside the segment's select
    page.select_option('[id="f-vehicle.kind"]', "forwarder")
    page.wait_for_selector('[id="f-vehicle.front_bogie"]')
    page.check('[id="f-vehicle.front_bogie"]')
    page.wait_for_function(
        "document.getElementById('m-segment[2].surface').textContent.includes('no published speeds')"
    )
    assert page.locator('[id="f-segment[2].surface"]').get_attribute("aria-invalid") == "true"
    page.select_option('[id="f-segment[2].surface"]', "skid_trail")
    wait_valid(page)
    assert page.evaluate("window.skidpc.scenario().vehicle.front_bogie") is True
    with page.expect_download() as info:
        page.click("#save-toml")
    out = tmp_path / "part_d.toml"
    info.value.save_as(out)
    data = tomllib.loads(out.read_text(encoding="utf-8"))
    assert data["vehicle"]["front_bogie"] is True
    assert data["segment"][1]["surface"] == "skid_trail"
    assert data["segment"][0]["speed_limit_loaded"] == 2.5
    assert data["segment"][2]["speed_limit_unloaded"] == 3
    # the clambunk takes it too, the crawler not
    for kind, name in (("clambunk_skidder", "Clambunk"), ("tracked_skidder", "Tracked")):
        page.select_option('[id="f-vehicle.kind"]', kind)
        page.wait_for_function(
            "n => document.getElementById('status').textContent.startsWith('Vehicle kind: ' + n)",
            arg=name,
        )
        if kind == "clambunk_skidder":
            assert field(page, "vehicle.front_bogie").count() == 1
    assert field(page, "vehicle.front_bogie").count() == 0
    # an opened file shows them
    page.set_input_files("#open-file", str(out))
    page.wait_for_function(
        "document.getElementById('status').textContent.startsWith('Opened part_d.toml')"
    )
    assert page.locator('[id="f-vehicle.front_bogie"]').is_checked()
    assert field(page, "segment[2].surface").input_value() == "skid_trail"
    assert field(page, "segment[1].speed_limit_loaded").input_value() == "2.5"
    assert field(page, "segment[3].speed_limit_unloaded").input_value() == "3"
    wait_valid(page)
    assert page.js_errors == []


# ---------------------------------------------------------------------------- issue 21 item 19: undo and redo
def test_every_edit_can_be_undone_and_redone(page: Any, tmp_path: Path) -> None:
    """Issue 21 item 19: a field's edit, a segment's deletion, "Replace the profile" and
    "Read the trail into the profile" are each undone and redone, and the status line says
    what is loaded after each."""
    from .test_terrain import write_gpx

    status = page.locator("#status")
    rows = page.locator("#profile-body tr.seg-row")
    assert page.locator("#undo").is_disabled() and page.locator("#redo").is_disabled()
    set_value(page, "vehicle.weight", 2)
    set_value(page, "vehicle.weight", 23)
    set_value(page, "vehicle.weight", 23500)  # typing in one field: one edit
    wait_valid(page)
    page.click("#undo")
    assert field(page, "vehicle.weight").input_value() == "22000"
    assert status.inner_text() == (
        f"Undone: the edit of Empty machine weight. Loaded now: {EXAMPLE['title']} — "
        "Rubber-tired skidder, 3 segments, US units."
    )
    page.click("#redo")
    assert field(page, "vehicle.weight").input_value() == "23500"
    assert status.inner_text().startswith("Redone: the edit of Empty machine weight.")
    # a segment's deletion
    page.click("button:has-text('Delete segment 2')")
    assert rows.count() == 2
    page.click("#undo")
    assert rows.count() == 3
    assert field(page, "segment[2].distance").input_value() == str(
        EXAMPLE["segment"][1]["distance"]
    )
    assert "Loaded now:" in status.inner_text() and "3 segments" in status.inner_text()
    page.click("#redo")
    assert rows.count() == 2
    page.click("#undo")
    # "Replace the profile"
    page.click("details.paste summary")
    page.fill("#paste-area", "400\t-5\t120\n")
    page.click("#paste-replace")
    assert rows.count() == 1
    page.click("#undo")
    assert rows.count() == 3
    assert status.inner_text().startswith("Undone: Replace the profile.")
    page.click("#redo")
    assert rows.count() == 1 and field(page, "segment[1].distance").input_value() == "400"
    page.click("#undo")
    # "Read the trail into the profile"
    ele = [100.0 + 4.0 * i for i in range(11)]
    gpx = write_gpx(tmp_path / "trail.gpx", [(-123.0, 45.0 + 0.001 * i, ele[i]) for i in range(11)])
    page.set_input_files("#terrain-gpx", str(gpx))
    page.fill("#terrain-by", "200")
    page.fill("#terrain-cone_index", "120")
    page.click("#terrain-read")
    page.wait_for_function(
        "() => document.getElementById('terrain-note').textContent.includes('profile table is filled')"
    )
    n = rows.count()
    assert n != 3
    page.click("#undo")
    assert rows.count() == 3
    assert status.inner_text().startswith("Undone: Read the trail into the profile.")
    page.click("#redo")
    assert rows.count() == n
    # and back to the start, step by step; the scenario is then the example's
    while page.locator("#undo").is_enabled():
        page.click("#undo")
    assert page.evaluate("window.skidpc.scenario()") == EXAMPLE
    wait_valid(page)
    assert page.js_errors == []


def _pdf_pages(page: Any) -> int:
    # Chromium's PDF: one "/Type /Page" object a page (and one "/Type /Pages" tree)
    pdf = page.pdf(prefer_css_page_size=True, print_background=True)
    return pdf.count(b"/Type /Page") - pdf.count(b"/Type /Pages")


def _display(page: Any, selector: str) -> list[str]:
    return page.eval_on_selector_all(
        selector, "els => els.map((el) => getComputedStyle(el).display)"
    )


def test_a_plain_run_prints_on_one_page_without_the_editor(page: Any, api: httpx.Client) -> None:
    # 21.20: the printed run is its inputs and results on one page; the editor's controls,
    # the panels and the bottom bar are not printed, and Compare prints its table alone
    run(page)
    page.emulate_media(media="print")
    page.evaluate("window.dispatchEvent(new Event('beforeprint'))")
    for sel in (
        "#scenario-form",
        "#action-bar",
        "#terrain-section",
        "#plan-section",
        "#uncertainty-section",
        "#maxload-section",
        "#compare-section",
        "header.top .toolbar",
        "#results button",
    ):
        assert set(_display(page, sel)) <= {"none"}, sel
    assert page.locator("#grid").is_visible() and page.locator("#print-inputs").is_visible()
    assert _pdf_pages(page) == 1
    page.evaluate("window.dispatchEvent(new Event('afterprint'))")
    page.emulate_media(media="screen")
    names = [m["name"] for m in api.get("/api/vehicles").json()][:3]
    for name in names:
        page.check(f"#compare-list input[value='{name}']")
    page.click("#compare")
    page.wait_for_selector("#compare-table tbody tr")
    page.emulate_media(media="print")
    page.evaluate("window.dispatchEvent(new Event('beforeprint'))")
    assert page.locator("#compare-table").is_visible()
    shown = page.eval_on_selector_all(
        "#compare-section input, #compare-section select, #compare-section button, "
        "#compare-section .pill, #compare-section fieldset",
        "els => els.filter((el) => getComputedStyle(el).display !== 'none'"
        " && el.getClientRects().length).map((el) => el.outerHTML.slice(0, 80))",
    )
    assert shown == []
    assert page.js_errors == []


def test_a_phone_keeps_the_bar_small_and_the_targets_and_captions_whole(phone: Any) -> None:
    # 21.25: on a 390 x 844 phone, after a run: the bottom bar under 15 % of the height,
    # no caption clipped, touch targets of 24 px at least, the chart toolbar off the legend
    pg = phone
    run(pg)
    pg.wait_for_function("typeof window.Plotly === 'object'", timeout=30_000)
    pg.wait_for_selector("#chart-rut .main-svg", timeout=30_000)
    bar = pg.locator("#action-bar").bounding_box()
    assert bar is not None and bar["height"] < 0.15 * 844, bar
    clipped = pg.eval_on_selector_all(
        "figcaption, caption, .caption, h2, h3, label",
        "els => els.filter((el) => el.getClientRects().length && !el.closest('.vh') && "
        "(el.scrollWidth > el.clientWidth + 1 || el.scrollHeight > el.clientHeight + 1) && "
        "getComputedStyle(el).overflow !== 'visible').map((el) => el.textContent.slice(0, 40))",
    )
    assert clipped == [], clipped
    small = pg.eval_on_selector_all(
        "button, select, input:not([type=hidden]), summary, a[href]",
        "els => els.filter((el) => { const r = el.getBoundingClientRect();"
        " return r.width && r.height && !el.closest('.vh') && !el.closest('.modebar')"
        " && (r.width < 24 || r.height < 24); })"
        ".map((el) => `${el.id || el.textContent.trim().slice(0, 30) || el.outerHTML.slice(0, 60)}"
        " ${Math.round(el.getBoundingClientRect().width)}x"
        "${Math.round(el.getBoundingClientRect().height)}`)",
    )
    assert small == [], " | ".join(small)
    for chart in ("chart-profile", "chart-slip", "chart-rut"):
        overlap = pg.evaluate(
            """(id) => {
                const el = document.getElementById(id);
                const bar = el.querySelector('.modebar');
                const legend = el.querySelector('.legend');
                if (!bar || !legend) return false;
                const a = bar.getBoundingClientRect(), b = legend.getBoundingClientRect();
                return a.left < b.right && b.left < a.right && a.top < b.bottom && b.top < a.bottom;
            }""",
            chart,
        )
        assert not overlap, chart


PAGE_LABELS = """() => [...document.querySelectorAll('#scenario-form [data-path]')].map((el) => {
  const lab = document.querySelector(`label[for="${el.id}"]`);
  if (!lab) return [el.dataset.path, null];
  const own = lab.classList.contains('vh') ? lab.textContent : lab.childNodes[0].textContent;
  return [el.dataset.path, own.trim()];
})"""


def test_the_workbook_inputs_carry_the_pages_labels(page: Any, tmp_path: Path) -> None:
    # 21.14: the workbook's Inputs sheet names each field with the page's label
    # (skidpc.field_labels): the same words for every field of a wheeled and a tracked
    # machine
    from skidpc.field_labels import LABELS

    def table_key(path: str) -> tuple[str, str]:
        parts = path.split(".")
        if path.startswith("segment["):
            return "segment", parts[-1]
        if ".gears[" in path:
            return "gears", parts[-1]
        return (parts[-2].split("[")[0] if len(parts) > 1 else "", parts[-1])

    path = tmp_path / "tracked.toml"
    path.write_text(TRACKED_TOML, encoding="utf-8")
    checked = 0
    for opened in (None, path):
        if opened:
            page.set_input_files("#open-file", str(opened))
            page.wait_for_selector('[id="f-vehicle.gears[1].speed"]')
        for p, shown in page.evaluate(PAGE_LABELS):
            table, key = table_key(p)
            if p in {"title", "units"} or shown is None:
                continue
            want = LABELS[(table, key)]
            if p.startswith("segment["):
                n = p[len("segment[") : p.index("]")]
                assert shown.startswith(f"Segment {n} {want.lower()}"), (p, shown)
            elif table == "gears":
                n = p[p.index("[") + 1 : p.index("]")]
                assert shown.startswith(f"Gear {n} {want.lower()}"), (p, shown)
            else:
                assert shown == want, (p, shown, want)
            checked += 1
    assert checked > 60
    # and the page's export writes them
    with page.expect_download() as info:
        page.click("#export-xlsx")
    out = tmp_path / "book.xlsx"
    info.value.save_as(out)
    ws = openpyxl.load_workbook(out)["Inputs"]
    rows = {r[0]: r[1:3] for r in ws.iter_rows(min_row=5, values_only=True)}
    assert rows["Empty machine weight"] == (17500, "lb")
    assert rows["Gear 2: Drawbar pull"] == (9100, "lb")
    assert rows["Segment 2: Slope"] == (-15, "%")


def test_a_crawlers_drawbar_pull_is_in_kn_on_an_si_page(page: Any, tmp_path: Path) -> None:
    # 21.12: in SI the gears' drawbar pull showed kg (the file's weight) beside results in
    # kN; the page shows and takes kN and writes the file's kg back
    path = tmp_path / "tracked.toml"
    path.write_text(TRACKED_TOML, encoding="utf-8")
    page.set_input_files("#open-file", str(path))
    page.wait_for_selector('[id="f-vehicle.gears[1].speed"]')
    page.select_option('[id="f-units"]', "si")
    page.wait_for_function("window.skidpc.scenario().units === 'si'", timeout=15_000)
    kg = page.evaluate("window.skidpc.scenario().vehicle.gears[0].drawbar_pull")
    assert kg == pytest.approx(15000 * 0.45359237, rel=1e-6)  # the file's kg
    pull = field(page, "vehicle.gears[1].drawbar_pull")
    assert float(pull.input_value()) == pytest.approx(kg * 0.00980665, abs=0.01)
    label = page.locator('label[for="f-vehicle.gears[1].drawbar_pull"]').text_content()
    assert label == "Gear 1 drawbar pull (kN)"
    assert "kN" in page.locator("#gears thead").inner_text()
    pull.fill("70")
    page.wait_for_function(
        "Math.abs(window.skidpc.scenario().vehicle.gears[0].drawbar_pull - 70 / 0.00980665) < 1e-6"
    )
    wait_valid(page)
    with page.expect_download() as info:
        page.click("#save-toml")
    out = tmp_path / "saved.toml"
    info.value.save_as(out)
    saved = tomllib.loads(out.read_text(encoding="utf-8"))
    assert saved["vehicle"]["gears"][0]["drawbar_pull"] == pytest.approx(70 / 0.00980665)
    assert page.js_errors == []


def test_a_long_trail_prints_its_whole_grid_across_pages(page: Any, tmp_path: Path) -> None:
    # printing a long trail printed the screen's page of 50 segments of the grid and the
    # rut table; now every segment, 10 to a grid table, across as many pages as they take
    pages = {}
    for n in (60, 150):
        path = tmp_path / f"long{n}.json"
        path.write_text(json.dumps(_long_trail(n)), encoding="utf-8")
        page.emulate_media(media="screen")
        page.set_input_files("#open-file", str(path))
        page.wait_for_function(f"window.skidpc.scenario().segment.length === {n}")
        wait_valid(page)
        page.click("#run")
        page.wait_for_function(
            "document.getElementById('status').textContent.startsWith('Run complete')",
            timeout=60_000,
        )
        page.emulate_media(media="print")
        page.wait_for_function(
            f"document.querySelectorAll('#print-results .print-block').length === {-(-n // 10)}"
        )
        cols = page.evaluate(
            "[...document.querySelectorAll('#print-results .print-block thead th[data-col]')]"
            ".map((th) => Number(th.dataset.col))"
        )
        assert cols == list(range(1, n + 1))
        assert page.locator("#print-results .print-rut tbody tr").count() == n
        # the screen's page of the grid is not printed, the whole trail is, unclipped
        assert not page.locator("#grid").is_visible()
        widths = page.evaluate(
            "[...document.querySelectorAll('#print-results .print-block')].map((t) => "
            "t.scrollWidth <= t.parentElement.clientWidth)"
        )
        assert all(widths)
        pages[n] = _pdf_pages(page)
    assert 1 < pages[60] < pages[150]
    page.emulate_media(media="screen")
    assert page.js_errors == []
