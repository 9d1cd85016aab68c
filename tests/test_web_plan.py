"""The page's plan panel's endpoints (issue 23, item 6): ``POST /api/plan/dem`` and
``POST /api/plan`` (FastAPI test client), and the library glue they use
(:mod:`skidpc.plan.web`). The answers are :func:`skidpc.plan.plan`'s for the same inputs;
refusals are one line naming the uploaded file, 422 (200 with ``?refusal=200``), 413 over
the budget; the example DEM ``examples/plan/dem.tif``."""

from __future__ import annotations

import copy
import json
from importlib import resources
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

import skidpc
from skidpc.plan import plan
from skidpc.plan.errors import PlanTooLargeError
from skidpc.plan.web import dem_preview, plan_with_routes
from skidpc.web import plan as web_plan
from skidpc.web.app import create_app
from skidpc.web.middleware import ScenarioProblemError

from .conftest import EXAMPLES

EXAMPLE: dict[str, Any] = json.loads(
    (resources.files("skidpc.web") / "static" / "example.json").read_text(encoding="utf-8")
)
DEM = EXAMPLES / "plan" / "dem.tif"
UNIT = EXAMPLES / "plan" / "unit.geojson"
LANDING = (500500.0, 4500035.0)


@pytest.fixture(scope="module")
def client() -> TestClient:
    return TestClient(create_app(), base_url="http://127.0.0.1")


def files(boundary: bool = True) -> dict[str, Any]:
    out = {"dem": ("dem.tif", DEM.read_bytes(), "image/tiff")}
    if boundary:
        out["boundary"] = ("unit.geojson", UNIT.read_bytes(), "application/geo+json")
    return out


def form(sc: dict[str, Any] | None = None, **extra: str) -> dict[str, str]:
    return {
        "scenario": json.dumps(sc or EXAMPLE),
        "landings": json.dumps([list(LANDING)]),
        **extra,
    }


@pytest.mark.parametrize("units", ["us", "si"])
def test_plan_with_routes_is_plan(units: str) -> None:
    sc = skidpc.load(copy.deepcopy(EXAMPLE))
    if units == "si":
        sc = skidpc.load(skidpc.scenario.scenario_in_units(sc, "si"))
    unit = json.loads(UNIT.read_text(encoding="utf-8"))
    got, steps = plan_with_routes(sc, DEM, [LANDING], boundary=unit, volume=300)
    want = plan(sc, DEM, [LANDING], boundary=unit, volume=300)
    for name in ("turn_time", "skid_distance", "traffic", "rut_depth"):
        assert np.array_equal(getattr(got, name), getattr(want, name), equal_nan=True), name
    assert np.array_equal(got.reason, want.reason)
    # each reachable cell's steps add up to its skidding distance along the route
    r, c = 40, 50
    cell = r * got.shape[1] + c
    route = steps.route(cell)
    assert route[-1] == (
        int((LANDING[1] - got.transform.f) // got.transform.e) * got.shape[1]
        + int((LANDING[0] - got.transform.c) // got.transform.a)
    )
    assert sum(steps.distance[k] for k in route[:-1]) == pytest.approx(
        got.skid_distance[r, c], rel=1e-9
    )
    ci = sc.segment[0].cone_index
    assert all(steps.cone_index[k] == pytest.approx(ci, rel=1e-12) for k in route[:-1])
    with pytest.raises(PlanTooLargeError, match="at most 100"):
        plan_with_routes(sc, DEM, [LANDING], max_cells=100)


def test_dem_preview(client: TestClient) -> None:
    d = dem_preview(DEM, max_side=30)
    assert d["step"] == 4 and d["elevation"].shape == (25, 25) and d["shape"] == [100, 100]
    r = client.post("/api/plan/dem", files={"dem": ("dem.tif", DEM.read_bytes(), "image/tiff")})
    assert r.status_code == 200
    body = r.json()
    assert body["crs"] == "EPSG:32610" and body["bounds"] == [500000, 4500000, 501000, 4501000]
    assert len(body["elevation"]) == 100 and min(min(row) for row in body["shade"]) >= 0


def test_plan_answer_is_the_librarys(client: TestClient) -> None:
    r = client.post("/api/plan", files=files(), data=form(volume="300"))
    assert r.status_code == 200, r.text
    d = r.json()
    want = plan(skidpc.load(copy.deepcopy(EXAMPLE)), DEM, [LANDING], boundary=str(UNIT), volume=300)
    cost = np.array([[np.nan if v is None else v for v in row] for row in d["cost"]])
    assert d["cost_unit"] == "mbf" and d["labels"]["cost"] == "$/MBF"
    assert np.allclose(cost, want.cost["mbf"], rtol=1e-5, atol=0, equal_nan=True)
    assert d["summary"]["cost_per_mbf"] == want.summary["cost_per_mbf"]
    assert len(d["trails"]["x0"]) == want.trails.start.size
    assert d["route"]["segment"] == {"slash": 0, "max_rut_depth": 6}


def test_plan_refusals(client: TestClient) -> None:
    r = client.post(
        "/api/plan?refusal=200", files={"dem": ("x.tif", b"no", "image/tiff")}, data=form()
    )
    assert r.status_code == 200
    (line,) = r.json()["refused"]["errors"]
    assert line.startswith("x.tif: not a DEM that can be read") and "/tmp" not in line
    far = form(landings=json.dumps([[400000, 4500000]]))
    r = client.post("/api/plan", files=files(False), data=far)
    assert r.status_code == 422
    assert r.json()["errors"][0].startswith("landing 400000,4.5e+06: outside the DEM dem.tif")
    for bad, words in (
        ("[]", "click at least one landing"),
        ("[[1, 2, 3]]", "landing 1: give x and y"),
        ("nope", "landings: not JSON"),
    ):
        r = client.post("/api/plan", files=files(False), data=form(landings=bad))
        assert r.status_code == 422 and words in r.json()["errors"][0]
    r = client.post("/api/plan", files=files(False), data=form(volume="-3"))
    assert "volume: -3 must be greater than 0" in r.json()["errors"][0]
    sc = copy.deepcopy(EXAMPLE)
    sc["segment"][0]["cone_index"] = -1
    r = client.post("/api/plan", files=files(False), data=form(sc))
    assert r.status_code == 422 and r.json()["errors"][0].startswith("segment[1].cone_index")
    r = client.post("/api/plan", files=files(False), data={**form(), "extra": "1"})
    assert r.status_code == 422 and "extra: not a field" in r.json()["errors"][0]
    boundary_only = {"boundary": ("unit.geojson", UNIT.read_bytes(), "application/geo+json")}
    r = client.post("/api/plan", files=boundary_only, data=form())
    assert r.status_code == 422 and "choose an elevation model" in r.json()["errors"][0]
    r = client.post("/api/plan", json={"scenario": EXAMPLE})
    assert r.status_code == 415  # a multipart upload only


def test_a_grid_over_the_budget_is_refused_413(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(web_plan, "MAX_PLAN_CELLS", 5_000)
    up = {"dem": ("dem.tif", DEM.read_bytes())}
    with pytest.raises(ScenarioProblemError) as info:
        web_plan.plan_answer(up, form())
    assert info.value.status == 413
    assert "10,000 cells; the page plans at most 5,000" in info.value.problems[0]


def test_the_dem_upload_read_from_its_bytes_gives_the_answer_of_its_files() -> None:
    # /api/plan/dem hands the body's bytes to a worker, which reads the form there
    # (dem_body_answer); its answer must be that of the files as a form gives them
    import httpx

    request = httpx.Request(
        "POST", "http://127.0.0.1/api/plan/dem", files={"dem": ("dem.tif", DEM.read_bytes())}
    )
    body, kind = request.read(), request.headers["content-type"]
    assert kind.startswith("multipart/form-data; boundary=")
    by_bytes = web_plan.dem_body_answer(body, kind)
    assert by_bytes == web_plan.dem_answer({"dem": ("dem.tif", DEM.read_bytes())})
    assert json.loads(by_bytes)["name"] == "dem.tif"


@pytest.mark.parametrize(
    ("kind", "body", "status", "words"),
    [
        ("multipart/form-data", b"--x\r\n\r\n--x--\r\n", 422, "names no boundary"),
        ("multipart/form-data; boundary=x", b'{"a":1}', 422, "its parts are malformed"),
        (
            "multipart/form-data; boundary=x",
            b"--x\r\nContent-Type: text/plain\r\n\r\n1\r\n--x--\r\n",
            422,
            "a part has no Content-Disposition",
        ),
        (
            "multipart/form-data; boundary=x",
            b"".join(
                b'--x\r\nContent-Disposition: form-data; name="f%d"\r\n\r\n1\r\n' % i
                for i in range(50)
            )
            + b"--x--\r\n",
            413,
            "Too many fields",
        ),
    ],
)
def test_a_form_the_parser_cannot_read_is_refused_in_the_worker(
    kind: str, body: bytes, status: int, words: str
) -> None:
    # the worker reads the form (dem_body_answer, plan_body_answer): the parser's
    # MultiPartException becomes the endpoint's problem, not CatchAll's 500
    for answer in (web_plan.dem_body_answer, web_plan.plan_body_answer):
        with pytest.raises(ScenarioProblemError) as info:
            answer(body, kind)
        assert info.value.status == status
        (line,) = info.value.problems
        assert line.startswith("body: ") and words in line


def test_malformed_uploads_to_the_plan_endpoints_are_problems(client: TestClient) -> None:
    for path in ("/api/plan/dem", "/api/plan"):
        r = client.post(path, content=b'{"a":1}', headers={"content-type": "multipart/form-data"})
        assert r.status_code == 422, (path, r.text[:300])
        assert "no boundary" in r.json()["errors"][0]
        long_name = (
            b'--x\r\nContent-Disposition: form-data; name="' + b"n" * 5000 + b'"\r\n\r\n1\r\n'
        )
        r = client.post(
            path,
            content=long_name + b"--x--\r\n",
            headers={"content-type": "multipart/form-data; boundary=x"},
        )
        assert r.status_code == 422 and "too long" in r.json()["errors"][0]
