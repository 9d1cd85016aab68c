"""Browser tests of the page's uncertainty and terrain panels: Playwright driving Debian's
chromium headless against the app under uvicorn on 127.0.0.1 (the server, browser and page
fixtures of ``tests/conftest.py``, shared with ``tests/test_web_browser.py``; the page under
the app's Content-Security-Policy, both panels ready). The console stays free of errors
(``page.noise``); the figures shown are the library's for the same inputs and seed."""

from __future__ import annotations

import copy
import json
from importlib import resources
from pathlib import Path
from typing import Any

import pytest

import skidpc
from skidpc.terrain import profile_from_upload

from .conftest import PageSetup
from .test_terrain import write_gpx

EXAMPLE: dict[str, Any] = json.loads(
    (resources.files("skidpc.web") / "static" / "example.json").read_text(encoding="utf-8")
)
PAGE_SETUP = PageSetup(csp=True, sections=("uncertainty-section", "terrain-section"))


def cone_index_distribution(page: Any) -> None:
    page.click("#unc-add")
    assert page.input_value("#unc-path-1") == "segment[*].cone_index"
    # the segments' cone indexes differ (150, 100, 200): no one mean, each keeps its own
    assert page.input_value("#unc-mean-1") == ""
    assert page.get_attribute("#unc-mean-1", "placeholder") == "each segment's own"
    page.select_option("#unc-dist-1", "normal")
    page.fill("#unc-mean-1", "80")
    page.fill("#unc-sd-1", "30")


def library_unc() -> Any:
    sc = skidpc.load(copy.deepcopy(EXAMPLE))
    dist = {"dist": "normal", "mean": 80, "sd": 30}
    return skidpc.uncertain(sc, {"segment[*].cone_index": dist})


def test_monte_carlo_of_a_normal_cone_index(page: Any) -> None:
    cone_index_distribution(page)
    page.fill("#unc-draws", "500")
    page.wait_for_selector("#unc-mc-run:not([disabled])", timeout=15_000)
    page.click("#unc-mc-run")
    page.wait_for_selector("#unc-hist-production .main-svg", timeout=30_000)
    page.wait_for_selector("#unc-failure-chart .main-svg", timeout=30_000)
    mc = skidpc.monte_carlo(library_unc(), draws=500, seed=1)
    text = page.inner_text("#unc-failure")
    assert text == f"Failure probability: {100 * mc.failure_probability:.1f} % of 500 draws"
    # the histogram: one bar per bin of the library's, p5/p50/p95 marked
    hist = mc.histogram("production_mbf_per_hour")
    bars = page.evaluate("document.getElementById('unc-hist-production').data[0].y")
    assert bars == hist["counts"]
    notes = page.locator("#unc-hist-production .annotation-text").all_text_contents()
    assert notes == ["p5", "p50", "p95"]
    assert page.locator("#unc-hist-cost .main-svg").count() >= 1
    stats = page.locator("#unc-stats tbody tr").first.inner_text()
    assert stats.startswith("Production (MBF/hr)")
    assert page.noise == []


def test_sensitivity_tornado(page: Any) -> None:
    cone_index_distribution(page)
    page.select_option("#unc-method", "oat")
    page.select_option("#unc-output", "production_mbf_per_hour")
    page.wait_for_selector("#unc-sa-run:not([disabled])", timeout=15_000)
    page.click("#unc-sa-run")
    page.wait_for_selector("#unc-tornado .main-svg", timeout=30_000)
    lib = skidpc.sensitivity(library_unc(), "oat", "production_mbf_per_hour")
    rows = page.locator("#unc-ranking tbody th").all_inner_texts()
    assert rows == [r.input for r in lib.inputs]
    assert page.noise == []


def test_a_bad_distribution_is_shown_with_its_path(page: Any) -> None:
    cone_index_distribution(page)
    page.fill("#unc-sd-1", "-3")
    page.wait_for_selector("#unc-mc-run:not([disabled])", timeout=15_000)
    page.click("#unc-mc-run")
    page.wait_for_selector("#unc-problem:not([hidden])", timeout=30_000)
    assert "segment[1].cone_index.sd = -3" in page.inner_text("#unc-problem")
    # asked first (/api/uncertainty/check answers 200): no failed request in the console
    assert page.noise == []


def test_upload_a_gpx_fills_the_profile_and_draws_it(page: Any, tmp_path: Path) -> None:
    ele = [100.0 + 4.0 * i for i in range(6)] + [120.0 - 3.0 * i for i in range(1, 6)]
    gpx = write_gpx(tmp_path / "trail.gpx", [(-123.0, 45.0 + 0.001 * i, ele[i]) for i in range(11)])
    page.set_input_files("#terrain-gpx", str(gpx))
    page.select_option("#terrain-cut", "segment_length")
    page.fill("#terrain-by", "500")
    page.fill("#terrain-cone_index", "120")
    page.fill("#terrain-max_rut_depth", "6")
    page.click("#terrain-read")
    page.wait_for_selector("#terrain-chart .main-svg", timeout=30_000)
    form = {"units": "us", "segment_length": "500", "cone_index": "120", "max_rut_depth": "6"}
    expected = profile_from_upload({"gpx": (gpx.name, gpx.read_bytes())}, form)
    n = len(expected["segments"])
    assert page.locator("#profile-body tr.seg-row").count() == n
    for i, seg in enumerate(expected["segments"], start=1):
        distance = page.input_value(f'[id="f-segment[{i}].distance"]')
        slope = page.input_value(f'[id="f-segment[{i}].slope"]')
        assert float(distance) == pytest.approx(seg["distance"], rel=1e-3)
        assert float(slope) == pytest.approx(seg["slope"], abs=0.01)
        assert float(page.input_value(f'[id="f-segment[{i}].cone_index"]')) == 120
    assert page.inner_text("#terrain-note").startswith(f"{n} segments")
    xs = page.evaluate("document.getElementById('terrain-chart').data[0].x")
    assert xs == expected["profile"]["horizontal"]
    # the scenario with its new profile is valid and runs
    page.wait_for_selector("#run:not([disabled])", timeout=15_000)
    assert page.noise == []


def test_a_track_of_one_point_is_refused_in_the_panel(page: Any, tmp_path: Path) -> None:
    # the server's problem document shown in the panel's own box (app.js's problemBox)
    gpx = write_gpx(tmp_path / "one.gpx", [(-123.0, 45.0, 100.0)])
    page.set_input_files("#terrain-gpx", str(gpx))
    page.click("#terrain-read")
    page.wait_for_selector("#terrain-problem:not([hidden])", timeout=30_000)
    text = page.inner_text("#terrain-problem")
    assert "one.gpx: has 1 point; a trail needs at least two" in text, text
    assert page.locator("#profile-body tr.seg-row").count() == 3  # the example's, unchanged
    page.click("#terrain-read")  # read again: the box is hidden while it asks
    page.wait_for_selector("#terrain-problem:not([hidden])", timeout=30_000)


# ---------------------------------------------------------------------------- issue 21
UNCERTAIN = (
    Path(__file__).resolve().parents[1] / "examples" / "uncertain" / "cable_skidder_uncertain.toml"
)


def _requests(page: Any, path: str) -> list[str]:
    seen: list[str] = []
    page.on("request", lambda r: seen.append(r.url) if r.url.endswith(path) else None)
    return seen


def test_a_distributions_mean_follows_its_field(page: Any) -> None:
    # 21.2: the mean stayed at the cone index's 150 when the field became the turn weight
    page.click("#unc-add")
    page.fill("#unc-path-1", "operation.turn_weight")
    page.locator("#unc-path-1").dispatch_event("change")
    assert page.input_value("#unc-mean-1") == str(EXAMPLE["operation"]["turn_weight"])
    page.select_option("#unc-dist-1", "normal")
    page.fill("#unc-sd-1", "1000")
    page.fill("#unc-draws", "300")
    page.wait_for_selector("#unc-mc-run:not([disabled])", timeout=15_000)
    page.click("#unc-mc-run")
    page.wait_for_selector("#unc-hist-production .main-svg", timeout=30_000)
    sc = skidpc.load(copy.deepcopy(EXAMPLE))
    dist = {"dist": "normal", "mean": EXAMPLE["operation"]["turn_weight"], "sd": 1000}
    mc = skidpc.monte_carlo(
        skidpc.uncertain(sc, {"operation.turn_weight": dist}), draws=300, seed=1
    )
    p50 = mc.summary["production_mbf_per_hour"].p50
    stats = page.locator("#unc-stats tbody tr").first.locator("td").all_inner_texts()
    assert stats[3] == f"{p50:,.2f}"  # production to 0.01 (skidpc.precision)
    assert 2.0 < p50 < 2.5  # about the run's 2.23 MBF/hr, not 0.24
    # a typed mean is the user's: a new field does not overwrite it
    page.fill("#unc-mean-1", "7000")
    page.fill("#unc-path-1", "operation.operating_cost")
    page.locator("#unc-path-1").dispatch_event("change")
    assert page.input_value("#unc-mean-1") == "7000"
    assert page.noise == []


def test_an_uncertain_file_keeps_its_distributions(page: Any, tmp_path: Path) -> None:
    # 21.6: opening the example dropped its distributions; a reload lost them; a save
    # did not write them; Monte Carlo with none answered "Invalid scenario"
    mc_calls = _requests(page, "/api/mc")
    page.click("#unc-mc-run")
    page.wait_for_selector("#unc-problem:not([hidden])")
    assert "Add a distribution first" in page.inner_text("#unc-problem")
    assert mc_calls == []
    page.set_input_files("#open-file", str(UNCERTAIN))
    page.wait_for_selector("#status:has-text('4 distributions')")
    paths = [page.input_value(f"#unc-path-{k}") for k in range(1, 5)]
    assert paths == [
        "operation.turn_weight",
        "segment[1].cone_index",
        "segment[2].cone_index",
        "segment[3].cone_index",
    ]
    assert page.input_value("#unc-mean-3") == "100"
    assert page.is_checked("#unc-correlate")
    page.reload()
    page.wait_for_selector("#uncertainty-section[data-ready='true']", timeout=30_000)
    assert page.locator("#unc-rows .unc-row").count() == 4
    assert page.input_value("#unc-mode-1") == "8000"
    # saved with the scenario, as skidpc mc reads it
    page.wait_for_selector("#run:not([disabled])", timeout=15_000)
    with page.expect_download() as info:
        page.click("#save-toml")
    out = tmp_path / "saved.toml"
    info.value.save_as(out)
    unc = skidpc.load_uncertain(out)
    assert set(unc.distributions) == set(skidpc.load_uncertain(UNCERTAIN).distributions)
    assert unc.distributions.correlate_segments
    # and the tornado shows every segment's own p5 of the correlated cone index
    page.select_option("#unc-method", "oat")
    page.click("#unc-sa-run")
    page.wait_for_selector("#unc-tornado .main-svg", timeout=30_000)
    row = page.locator(
        "#unc-ranking tbody tr", has=page.locator("th:text-is('segment[*].cone_index')")
    )
    low = row.locator("td").nth(1).inner_text()
    assert "seg 1" in low and "seg 2" in low and "seg 3" in low
    assert page.noise == []


def test_the_failure_charts_share_axis_runs_to_at_least_10_percent(page: Any) -> None:
    """Issue 21 item 11: the share of draws failing on a segment is drawn on an axis from 0
    to at least 10 % (a 0.4 % share is not the whole plot), and above the largest share."""
    cone_index_distribution(page)
    page.fill("#unc-mean-1", "150")
    page.fill("#unc-sd-1", "20")
    page.fill("#unc-draws", "500")
    page.wait_for_selector("#unc-mc-run:not([disabled])", timeout=15_000)
    page.click("#unc-mc-run")
    page.wait_for_selector("#unc-failure-chart .main-svg", timeout=30_000)
    axis = page.evaluate("document.getElementById('unc-failure-chart')._fullLayout.yaxis2.range")
    probs = page.evaluate("document.getElementById('unc-failure-chart').data[1].y")
    top = max(p for p in probs if p is not None)
    assert axis[0] == 0
    assert axis[1] >= max(0.1, top)
    assert axis[1] <= max(0.1, 1.2 * top) + 1e-12
    assert page.noise == []


def test_the_map_panels_elevation_chart_fits_the_trail(page: Any, tmp_path: Path) -> None:
    """Issue 21 item 26: the elevation axis of a trail read from a map spans its
    elevations (from about 800 m, not from 0)."""
    ele = [800.0 + 4.0 * i for i in range(6)] + [820.0 - 3.0 * i for i in range(1, 6)]
    gpx = write_gpx(tmp_path / "high.gpx", [(-123.0, 45.0 + 0.001 * i, ele[i]) for i in range(11)])
    page.set_input_files("#terrain-gpx", str(gpx))
    page.fill("#terrain-by", "200")
    page.fill("#terrain-cone_index", "120")
    page.click("#terrain-read")
    page.wait_for_selector("#terrain-chart .main-svg", timeout=30_000)
    ys = page.evaluate("document.getElementById('terrain-chart').data[0].y")
    low, high = page.evaluate("document.getElementById('terrain-chart')._fullLayout.yaxis.range")
    span = max(ys) - min(ys)
    assert low <= min(ys) and high >= max(ys)
    assert min(ys) - low <= 0.25 * span and high - max(ys) <= 0.25 * span
    assert page.noise == []


def test_sensitivity_numbers_follow_the_precision_policy(page: Any) -> None:
    # 21.13: the table showed 6,300.0000 lb and 2.5018 MBF/hr; an input's low and high as
    # its field shows it, outputs to the output's decimals (skidpc.precision)
    page.click("#unc-add")
    page.fill("#unc-path-1", "operation.turn_weight")
    page.locator("#unc-path-1").dispatch_event("change")
    page.select_option("#unc-dist-1", "normal")
    page.fill("#unc-sd-1", "1000")
    page.select_option("#unc-method", "oat")
    page.select_option("#unc-output", "production_mbf_per_hour")
    page.wait_for_selector("#unc-sa-run:not([disabled])", timeout=15_000)
    page.click("#unc-sa-run")
    page.wait_for_selector("#unc-tornado .main-svg", timeout=30_000)
    sc = skidpc.load(copy.deepcopy(EXAMPLE))
    mean = EXAMPLE["operation"]["turn_weight"]
    dist = {"dist": "normal", "mean": mean, "sd": 1000}
    lib = skidpc.sensitivity(
        skidpc.uncertain(sc, {"operation.turn_weight": dist}), "oat", "production_mbf_per_hour"
    )
    row = lib.inputs[0]
    cells = page.locator("#unc-ranking tbody tr").first.locator("td").all_inner_texts()[1:]
    low, high, out_low, out_high, swing = cells
    # 4 significant digits, as the turn weight's field shows it (thousands of lb)
    lo, hi = row.indices["low"], row.indices["high"]
    assert lo is not None and hi is not None and 1000 <= lo < hi < 100_000
    assert low == f"{float(f'{lo:.4g}'):,.0f}" and high == f"{float(f'{hi:.4g}'):,.0f}"
    assert out_low == f"{row.indices['output_low']:,.2f}"
    assert out_high == f"{row.indices['output_high']:,.2f}"
    assert swing == f"{row.indices['swing']:,.2f}"
    caption = page.inner_text("#unc-ranking caption")
    assert caption.endswith(f"{lib.base:,.2f}")
    assert page.noise == []
