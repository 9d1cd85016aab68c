"""The page's uncertainty and terrain panels: ``POST /api/mc``, ``POST /api/sensitivity``,
``GET /api/uncertainty`` and ``POST /api/profile`` (FastAPI test client).

Every number answered is the library's for the same inputs and seed
(:func:`skidpc.monte_carlo`, :func:`skidpc.sensitivity`,
:func:`skidpc.terrain.profile_from_upload`); refusals name their paths and limits. The
rasters, lines and tracks are made in ``tmp_path`` (planes of known slope, see
``tests/test_terrain.py``).
"""

from __future__ import annotations

import copy
import json
from importlib import resources
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

import skidpc
from skidpc.terrain import profile_from_upload
from skidpc.web.app import create_app
from skidpc.web.terrain import MAX_UPLOAD_BYTES
from skidpc.web.uncertainty import MAX_DRAW_SEGMENTS, MAX_DRAWS

from .test_terrain import GRID_SLOPE, P1, P2, k_mid, plane, write_gpx, write_line, write_raster

EXAMPLE: dict[str, Any] = json.loads(
    (resources.files("skidpc.web") / "static" / "example.json").read_text(encoding="utf-8")
)
CONE = {"dist": "normal", "mean": 80, "sd": 30}
TURN = {"dist": "triangular", "low": 6000, "mode": 7500, "high": 9000}


@pytest.fixture(scope="module")
def client() -> TestClient:
    return TestClient(create_app(), base_url="http://127.0.0.1")


def scenario() -> dict[str, Any]:
    return copy.deepcopy(EXAMPLE)


def expected(dists: dict[str, Any], correlate: bool = False) -> Any:
    return skidpc.uncertain(skidpc.load(scenario()), dists, correlate_segments=correlate)


def errors(r: Any) -> list[str]:
    assert r.headers["content-type"].startswith("application/problem+json")
    out: list[str] = r.json()["errors"]
    return out


# ---------------------------------------------------------------------------- Monte Carlo
def test_mc_is_the_librarys(client: TestClient) -> None:
    dists = {"segment[*].cone_index": CONE, "operation.turn_weight": TURN}
    body = {"scenario": scenario(), "distributions": dists, "draws": 800, "seed": 7}
    r = client.post("/api/mc", json=body)
    assert r.status_code == 200, r.text
    data = r.json()
    mc = skidpc.monte_carlo(expected(dists), draws=800, seed=7)
    assert data["result"] == mc.to_dict()
    fields = [h["field"] for h in data["histograms"]]
    assert fields == ["production_mbf_per_hour", "cost_per_mbf"]
    for h in data["histograms"]:
        assert {k: h[k] for k in ("edges", "counts", "shares", "p5", "p50", "p95")} == (
            mc.histogram(h["field"])
        )
    assert data["histograms"][0]["unit"] == "MBF/hr"
    assert [s["failure_probability"] for s in data["segments"]] == [
        s.failure_probability for s in mc.segments
    ]
    assert len(data["profile"]["horizontal"]) == len(mc.segments) + 1
    assert data["labels"] == {"trail_length": "ft"}


def test_mc_same_seed_same_numbers_and_options(client: TestClient) -> None:
    dists = {"segment[*].cone_index": CONE}
    body = {"scenario": scenario(), "distributions": dists, "draws": 300, "seed": 3}
    one = client.post("/api/mc", json={**body, "correlate_segments": True, "units": "si"})
    two = client.post("/api/mc", json={**body, "correlate_segments": True, "units": "si"})
    assert one.status_code == 200 and one.json() == two.json()
    mc = skidpc.monte_carlo(expected(dists, correlate=True), draws=300, seed=3, units="si")
    assert one.json()["result"] == mc.to_dict()
    assert one.json()["result"]["distributions"]["correlate_segments"] is True
    assert one.json()["labels"] == {"trail_length": "m"}


def test_bad_distributions_are_refused_with_their_paths(client: TestClient) -> None:
    dists = {
        "segment[2].cone_index": {"dist": "normal", "mean": 80, "sd": -3},
        "segment[1].slash": {"dist": "uniform", "low": 8, "high": 2},
        "operation.turn_weight": {"dist": "uniforn", "low": 1, "high": 2},
        "segment[9].slope": CONE,
    }
    r = client.post("/api/mc", json={"scenario": scenario(), "distributions": dists})
    assert r.status_code == 422
    lines = errors(r)
    for path in ("segment[2].cone_index.sd", "segment[1].slash", "operation.turn_weight.dist"):
        assert any(line.startswith(path) for line in lines), (path, lines)
    assert any("segment[9]" in line for line in lines)
    assert any("did you mean 'uniform'" in line for line in lines)


def test_invalid_scenario_and_no_distribution(client: TestClient) -> None:
    bad = scenario()
    bad["segment"][0]["cone_index"] = -1
    r = client.post("/api/mc", json={"scenario": bad, "distributions": {"operation.delay": CONE}})
    assert r.status_code == 422
    assert any(e.startswith("segment[1].cone_index = -1") for e in errors(r))
    r = client.post("/api/mc", json={"scenario": scenario(), "distributions": {}})
    assert r.status_code == 422 and errors(r)[0].startswith("distributions:")
    r = client.post("/api/mc", json={"scenario": scenario(), "distributions": {"x": 5}})
    assert r.status_code == 422


def test_draws_are_capped(client: TestClient) -> None:
    body = {"scenario": scenario(), "distributions": {"segment[*].cone_index": CONE}}
    r = client.post("/api/mc", json={**body, "draws": MAX_DRAWS + 1})
    assert r.status_code == 422
    assert errors(r) == [
        f"draws = {MAX_DRAWS + 1:,}: at most {MAX_DRAWS:,} draws per request "
        "(skidpc mc on the command line draws more)"
    ]
    for draws in (0, -5):
        assert client.post("/api/mc", json={**body, "draws": draws}).status_code == 422
    assert client.post("/api/mc", json={**body, "seed": -1}).status_code == 422
    long = scenario()
    long["segment"] = long["segment"] * 20  # 60 segments x 20,000 draws
    r = client.post("/api/mc", json={**body, "scenario": long, "draws": MAX_DRAWS, "seed": 1})
    assert r.status_code == 413
    assert f"at most {MAX_DRAW_SEGMENTS:,}" in errors(r)[0]


# ---------------------------------------------------------------------------- sensitivity
@pytest.mark.parametrize(
    ("method", "output", "samples"),
    [("oat", "failure", None), ("sobol", "production_mbf_per_hour", 64), ("morris", "failure", 8)],
)
def test_sensitivity_is_the_librarys(
    client: TestClient, method: str, output: str, samples: int | None
) -> None:
    dists = {"segment[*].cone_index": CONE, "operation.turn_weight": TURN}
    body = {
        "scenario": scenario(),
        "distributions": dists,
        "method": method,
        "output": output,
        "samples": samples,
        "seed": 5,
    }
    r = client.post("/api/sensitivity", json=body)
    assert r.status_code == 200, r.text
    lib = skidpc.sensitivity(expected(dists), method, output, samples=samples, seed=5)  # type: ignore[arg-type]
    assert r.json()["result"] == lib.to_dict()
    assert r.json()["output"]["field"] == output


def test_sensitivity_refusals(client: TestClient) -> None:
    body = {"scenario": scenario(), "distributions": {"segment[*].cone_index": CONE}}
    r = client.post("/api/sensitivity", json={**body, "method": "sobol", "samples": 100})
    assert r.status_code == 422 and "power of 2" in errors(r)[0]
    r = client.post("/api/sensitivity", json={**body, "method": "sobol", "samples": 8192})
    assert r.status_code == 422 and "at most 4,096" in errors(r)[0]
    r = client.post("/api/sensitivity", json={**body, "method": "morris", "samples": 501})
    assert r.status_code == 422 and "at most 500" in errors(r)[0]
    r = client.post("/api/sensitivity", json={**body, "output": "speed"})
    assert r.status_code == 422 and errors(r)[0].startswith("output = 'speed'")
    r = client.post("/api/sensitivity", json={**body, "method": "fast"})
    assert r.status_code == 422 and errors(r)[0].startswith("method")
    bad = {"segment[1].cone_index": {"dist": "lognormal", "mean": -1, "sd": 1}}
    r = client.post("/api/sensitivity", json={**body, "distributions": bad})
    assert r.status_code == 422 and errors(r)[0].startswith("segment[1].cone_index")


def test_options_and_assets(client: TestClient) -> None:
    data = client.get("/api/uncertainty").json()
    assert set(data["distributions"]) == {"normal", "lognormal", "uniform", "triangular"}
    assert data["distributions"]["triangular"]["required"] == ["low", "mode", "high"]
    assert data["methods"] == ["sobol", "morris", "oat"] and "failure" in data["quantities"]
    assert data["max_draws"] == MAX_DRAWS
    for name, media in (
        ("uncertainty.js", "text/javascript"),
        ("terrain.js", "text/javascript"),
        ("panels.css", "text/css"),
    ):
        r = client.get(f"/static/{name}")
        assert r.status_code == 200 and r.headers["content-type"].startswith(media)
    page = client.get("/").text
    for tag in ('src="/static/uncertainty.js"', 'src="/static/terrain.js"', "panels.css"):
        assert tag in page


# ---------------------------------------------------------------------------- terrain
def upload(client: TestClient, files: dict[str, Path], **form: Any) -> Any:
    parts = {k: (p.name, p.read_bytes()) for k, p in files.items()}
    return client.post("/api/profile", files=parts, data={k: str(v) for k, v in form.items()})


def test_profile_of_a_line_on_a_plane(client: TestClient, tmp_path: Path) -> None:
    dem = write_raster(tmp_path / "dem.tif", plane)
    line = write_line(tmp_path / "trail.geojson", [P1, P2])
    form = {"units": "si", "segment_length": 200, "cone_index": 700, "max_rut_depth": 15}
    r = upload(client, {"line": line, "dem": dem}, **form)
    assert r.status_code == 200, r.text
    data = r.json()
    files = {"line": (line.name, line.read_bytes()), "dem": (dem.name, dem.read_bytes())}
    assert data == profile_from_upload(files, {k: str(v) for k, v in form.items()})
    assert data["units"] == "si" and len(data["segments"]) == 6
    for seg in data["segments"]:  # the plane's gradient along the line, on the ground
        assert seg["slope"] == pytest.approx(GRID_SLOPE * k_mid(), abs=0.01)
        assert abs(seg["slope"] - GRID_SLOPE) < 0.1
        assert seg["cone_index"] == 700 and seg["max_rut_depth"] == 15
    assert data["profile"]["elevation"][-1] - data["profile"]["elevation"][0] == pytest.approx(
        112.0, abs=0.05
    )
    r = upload(client, {"line": line, "dem": dem}, **{**form, "reverse": "true"})
    assert [s["slope"] for s in r.json()["segments"]] == [
        -s["slope"] for s in reversed(data["segments"])
    ]


def test_profile_of_a_gpx_track(client: TestClient, tmp_path: Path) -> None:
    ele = [100.0 + 5.0 * i for i in range(6)] + [125.0 - 5.0 * i for i in range(1, 6)]
    gpx = write_gpx(tmp_path / "v.gpx", [(-123.0, 45.0 + 0.001 * i, ele[i]) for i in range(11)])
    form = {"units": "us", "slope_break": 2, "min_length": 150, "cone_index": 120}
    r = upload(client, {"gpx": gpx}, **form)
    assert r.status_code == 200, r.text
    data = r.json()
    expect = profile_from_upload({"gpx": (gpx.name, gpx.read_bytes())}, form)
    assert data == expect
    assert [s["slope"] > 0 for s in data["segments"]] == [True, False]


def test_profile_refusals(client: TestClient, tmp_path: Path) -> None:
    flat = write_gpx(tmp_path / "flat.gpx", [(-123.0, 45.0 + 0.001 * i, None) for i in range(3)])
    r = upload(client, {"gpx": flat}, segment_length=50, cone_index=100)
    assert r.status_code == 422
    assert errors(r) == ["flat.gpx: 3 of 3 points have no elevation; give a DEM with --dem DEM.tif"]
    r = client.post("/api/profile", files={"dem": ("x.tif", b"not a raster")}, data={"a": "1"})
    assert r.status_code == 422
    r = client.post("/api/profile", data={"segment_length": "50"}, files={"gpx": ("", b"")})
    assert r.status_code == 422 and r.json()["title"] == "No trail"
    gpx = write_gpx(tmp_path / "v.gpx", [(-123.0, 45.0, 10.0), (-123.0, 45.001, 12.0)])
    r = upload(client, {"gpx": gpx}, segment_length=50, cone_index=100, colour="red")
    assert r.status_code == 422 and "unknown field 'colour'" in errors(r)[0]
    r = client.post("/api/profile", json={"gpx": "x"})
    assert r.status_code == 415
    r = client.post(
        "/api/profile",
        files={"gpx": ("t.gpx", gpx.read_bytes())},
        headers={"Origin": "http://evil.example"},
    )
    assert r.status_code == 403


def test_profile_upload_limit(client: TestClient) -> None:
    big = b"0" * (MAX_UPLOAD_BYTES + 1)
    r = client.post("/api/profile", files={"dem": ("dem.tif", big)}, data={"units": "us"})
    assert r.status_code == 413
    assert r.json()["detail"] == f"the limit is {MAX_UPLOAD_BYTES:,} bytes"
    # a JSON endpoint keeps the 1 MB limit
    r = client.post(
        "/api/run",
        content=b"[" + b"0," * 600_000 + b"0]",
        headers={"Content-Type": "application/json"},
    )
    assert r.status_code == 413
