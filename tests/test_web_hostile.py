"""Hostile requests to ``skidpc serve``, in process (issue 24, item 4): the Host header
parsed exactly, every write refused from another origin whatever its content type, no
500 for any body (deep nesting, huge integers, lone surrogates, distributions) but a
problem naming the field, and the worker pool's fair queue."""

from __future__ import annotations

import asyncio
import json
import math
import os
import time
from collections.abc import Iterator
from importlib import resources
from typing import Any

import pytest
from fastapi.testclient import TestClient

from skidpc.scenario.shape import MAX_DEPTH, MAX_DIGITS, json_shape_problems
from skidpc.web.app import create_app
from skidpc.web.limits import Analyses

from .conftest import EXAMPLES

EXAMPLE = json.loads((resources.files("skidpc.web") / "static" / "example.json").read_text())


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    with TestClient(create_app(), base_url="http://127.0.0.1") as c:
        yield c


# ---------------------------------------------------------------------------- Host
@pytest.mark.parametrize(
    "host",
    [
        "127.0.0.1:8822, evil.example",
        "localhost:8822@evil.example",
        "localhost:evil",
        "[::1]evil.example",
        "localhost:",
        "localhost:8822:1",
        "localhost 8822",
        "[::1",
        "localhost/",
        "",
    ],
)
def test_a_host_header_that_is_not_exactly_a_host_and_port_is_421(
    client: TestClient, host: str
) -> None:
    r = client.get("/api/vehicles", headers={"host": host})
    assert r.status_code == 421, host
    assert r.headers["content-type"] == "application/problem+json"


def test_two_host_headers_are_421(client: TestClient) -> None:
    r = client.get("/api/vehicles", headers=[("host", "127.0.0.1"), ("host", "evil.example")])
    assert r.status_code == 421


@pytest.mark.parametrize("host", ["127.0.0.1", "localhost:8822", "[::1]:80", "LocalHost:1"])
def test_a_loopback_host_with_or_without_port_is_answered(client: TestClient, host: str) -> None:
    assert client.get("/api/vehicles", headers={"host": host}).status_code == 200


# ---------------------------------------------------------------------------- Origin
def _write_routes(client: TestClient) -> list[tuple[str, str]]:
    out = []
    for route in client.app.routes:  # type: ignore[attr-defined]
        for method in sorted(getattr(route, "methods", None) or ()):
            if method in ("POST", "PUT", "DELETE", "PATCH"):
                out.append((method, route.path))  # type: ignore[attr-defined]
    return out


FOREIGN = [
    {"origin": "http://evil.example"},
    {"origin": "null"},
    {"origin": "http://127.0.0.1.evil.example"},
    {"sec-fetch-site": "cross-site"},
    {"sec-fetch-site": "same-site"},
]
CONTENT_TYPES = [
    "text/plain",
    "multipart/form-data; boundary=x",
    "application/x-www-form-urlencoded",
    "application/json",
    None,
]


def test_every_write_endpoint_refuses_a_foreign_origin_whatever_its_content_type(
    client: TestClient,
) -> None:
    routes = _write_routes(client)
    assert ("POST", "/api/check") in routes and ("POST", "/api/profile") in routes
    refused = []
    for method, path in [*routes, ("PUT", "/api/run"), ("DELETE", "/api/run")]:
        for headers in FOREIGN:
            for kind in CONTENT_TYPES:
                sent = {**headers, **({"content-type": kind} if kind else {})}
                r = client.request(method, path, content=b"{}", headers=sent)
                refused.append(r.status_code == 403)
                assert r.status_code == 403, (method, path, sent, r.status_code)
    assert all(refused) and len(refused) > 100


# ---------------------------------------------------------------------------- bodies
def _json_endpoints(client: TestClient) -> list[str]:
    uploads = {"/api/profile", "/api/plan", "/api/plan/dem"}
    return [p for m, p in _write_routes(client) if m == "POST" and p not in uploads]


def _deep(depth: int) -> Any:
    value: Any = 1
    for _ in range(depth):
        value = [value]
    return value


HOSTILE: dict[str, tuple[bytes, str]] = {
    # name: (body, the field the problem must name)
    "nested 5,000 deep": (b"[" * 5000 + b"]" * 5000, "body"),
    "title nested 900 deep": (b'{"title":' + b"[" * 900 + b"]" * 900 + b"}", "title"),
    "5,000-digit integer": (
        b'{"title":"x","operation":{"turn_weight":' + b"9" * 5000 + b"}}",
        "operation.turn_weight",
    ),
    "lone surrogate": (b'{"title":"trail \\ud800 3"}', "title"),
    "nested scenario": (
        json.dumps({"scenario": {**EXAMPLE, "title": _deep(200)}, "units": "si"}).encode(),
        "scenario.title",
    ),
}


@pytest.mark.parametrize("name", list(HOSTILE))
def test_no_500_for_a_hostile_body_and_the_problem_names_the_field(
    client: TestClient, name: str
) -> None:
    body, field = HOSTILE[name]
    for path in _json_endpoints(client):
        for kind in ("application/json", "text/plain"):
            r = client.post(path, content=body, headers={"content-type": kind})
            assert r.status_code < 500, (path, kind, r.status_code, r.text[:300])
            if r.status_code == 415:  # text/plain on a JSON endpoint
                continue
            files = ("/api/draft/open", "/api/import/toml")  # JSON when it starts with {
            if path in ("/api/check", "/api/draft/toml") or (
                path in files and body.startswith(b"{")
            ):
                assert field in r.text, (path, r.text[:300])


def test_the_lone_surrogate_scan_runs_off_the_event_loop_and_only_when_needed(
    client: TestClient, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The scan for a lone surrogate's escape tries every byte (some 24 ms a megabyte);
    20 heavy bodies scanned on the event loop stalled every other request for 0.4 s. A
    body without a surrogate's escape is not scanned; one with it is scanned in a thread
    (no event loop running there), and still refused at its field."""
    import asyncio
    import re

    from skidpc.web import middleware

    real = middleware._LONE_SURROGATE
    loops: list[bool] = []

    class Watched:
        def search(self, body: bytes) -> re.Match[bytes] | None:
            try:
                asyncio.get_running_loop()
                loops.append(True)
            except RuntimeError:
                loops.append(False)
            return real.search(body)

    monkeypatch.setattr(middleware, "_LONE_SURROGATE", Watched())
    as_json = {"content-type": "application/json"}
    plain = json.dumps({**EXAMPLE, "title": "Trail \u00e9 3"}).encode()  # escaped: \u00e9
    assert b"\\u00e9" in plain
    assert client.post("/api/check", content=plain, headers=as_json).json()["ok"] is True
    assert loops == []
    r = client.post("/api/run", content=b'{"title":"trail \\ud800 3"}', headers=as_json)
    assert r.status_code == 422 and r.json()["errors"][0].startswith("title: text with a lone")
    assert loops == [False]  # scanned once, in a worker thread
    emoji = json.dumps({**EXAMPLE, "title": "Trail \U0001f332"}).encode()  # a pair: fine
    assert b"\\ud83c" in emoji
    assert client.post("/api/check", content=emoji, headers=as_json).json()["ok"] is True
    assert loops == [False, False]


def test_a_deep_body_names_the_path_where_it_goes_over(client: TestClient) -> None:
    raw = {**EXAMPLE, "segment": [EXAMPLE["segment"][0], {"soil": _deep(MAX_DEPTH + 5)}]}
    r = client.post("/api/run", json=raw)
    assert r.status_code == 422
    assert r.json()["errors"][0].startswith("segment[2].soil[1][1]")
    assert f"nested more than {MAX_DEPTH} levels deep" in r.json()["errors"][0]
    check = client.post("/api/check", json=raw)
    assert check.status_code == 200 and check.json()["ok"] is False
    assert check.json()["problems"][0].startswith("segment[2].soil")
    opened = client.post("/api/draft/open?refusal=200", content=json.dumps(raw).encode())
    assert opened.status_code == 200 and "segment[2].soil" in opened.json()["refused"]["errors"][0]


def test_a_nesting_hidden_by_brackets_in_strings_is_still_a_problem(client: TestClient) -> None:
    # "]" inside strings pairs up with the real "[" in the fast check; the parse-time
    # check of the parsed data still finds the depth
    body = b'{"title":' + b'["]",' * 200 + b"1" + b"]" * 200 + b"}"
    for path in ("/api/run", "/api/check", "/api/draft/toml", "/api/export/toml"):
        r = client.post(path, content=body, headers={"content-type": "application/json"})
        assert r.status_code < 500, (path, r.text[:200])
        assert "title" in r.text or "body" in r.text


def test_a_toml_file_nested_deep_or_with_a_huge_integer_is_a_problem(client: TestClient) -> None:
    files = [
        b"title = " + b"[" * 5000 + b"]" * 5000,
        b"a = " + b"{b = " * 3000 + b"1" + b"}" * 3000,
        b"title = 'x'\n[operation]\nturn_weight = " + b"9" * 5000,
        b"title = " + b"[" * 60 + b"]" * 60,
    ]
    for body in files:
        for path in ("/api/import/toml", "/api/draft/open"):
            r = client.post(path, content=body, headers={"content-type": "text/plain"})
            assert r.status_code == 422, (path, body[:40], r.text[:200])
        r = client.post("/api/draft/open?refusal=200", content=body)
        assert r.status_code == 200 and r.json()["refused"]["errors"]


def test_distribution_tables_of_every_shape_are_no_500(client: TestClient) -> None:
    shapes: list[Any] = [
        {"dist": {}},
        {"dist": ["normal"]},
        {"dist": "normal", "mean": 10**400, "sd": 1},
        {"dist": "lognormal", "mean": 1e308, "sd": 1e200},
        {"dist": "triangular", "low": 0, "mode": 9.2e-188, "high": 1.8e-187},
        {"dist": "uniform", "low": 1, "high": _deep(20)},
    ]
    for shape in shapes:
        raw = {**EXAMPLE, "vehicle": {**EXAMPLE["vehicle"], "weight": shape}}
        text = json.dumps(raw).encode()
        for path in _json_endpoints(client):
            r = client.post(path, content=text, headers={"content-type": "application/json"})
            assert r.status_code < 500, (path, shape, r.text[:300])
        for path in ("/api/draft/open", "/api/import/toml"):
            r = client.post(path, content=text)
            assert r.status_code < 500, (path, shape, r.text[:300])


def test_the_fast_shape_check_passes_a_large_trail_quickly() -> None:
    segs = EXAMPLE["segment"]
    body = json.dumps({**EXAMPLE, "segment": [segs[i % 3] for i in range(10_000)]}).encode()
    t0 = time.perf_counter()
    assert json_shape_problems(body) == []
    assert time.perf_counter() - t0 < 1.0  # about 2 ms; on the event loop
    long = b'{"a":[1,{"b":' + b"7" * (MAX_DIGITS + 1) + b"}]}"
    assert json_shape_problems(long) == [
        f"a[2].b: a number of {MAX_DIGITS + 1:,} digits; numbers have at most {MAX_DIGITS:,}"
    ]
    assert json_shape_problems(b'{"s": "' + b"1" * 2000 + b'"}') == []  # a string's digits


# ---------------------------------------------------------------------------- lanes
def test_a_light_call_does_not_wait_behind_the_heavy_ones() -> None:
    pool = Analyses(workers=1, light_workers=1)
    pool.start()
    order: list[str] = []

    async def heavy(i: int) -> None:
        await pool.call(time.sleep, 0.5, lane="heavy")
        order.append(f"heavy{i}")

    async def light() -> None:
        await asyncio.sleep(0.2)  # the heavy ones are queued by then
        await pool.call(os.getpid, lane="light")
        order.append("light")

    async def main() -> None:
        await asyncio.gather(*(heavy(i) for i in range(6)), light())

    try:
        asyncio.run(main())
    finally:
        pool.close(wait=True)
    assert order.index("light") <= 1, order  # not behind the queued heavy ones
    assert sorted(order) == sorted(["light", *(f"heavy{i}" for i in range(6))])


def test_a_heavy_lane_never_takes_the_light_worker() -> None:
    pool = Analyses(workers=1, light_workers=1)
    pool.start()
    seen: list[int] = []

    async def main() -> None:
        calls = [pool.call(time.sleep, 0.3, lane="heavy") for _ in range(3)]

        async def watch() -> None:
            for _ in range(8):
                await asyncio.sleep(0.1)
                seen.append(len(pool._busy["heavy"]))

        await asyncio.gather(*calls, watch())

    try:
        asyncio.run(main())
    finally:
        pool.close(wait=True)
    assert max(seen) == 1 and pool.pending == 0


def test_a_call_that_gives_up_waiting_passes_its_turn_on() -> None:
    pool = Analyses(workers=1, light_workers=0, seconds=0.3)
    pool.start()

    async def main() -> list[Any]:
        calls = [pool.call(time.sleep, 0.2, lane="heavy") for _ in range(4)]
        return await asyncio.gather(*calls, return_exceptions=True)

    try:
        results = asyncio.run(main())
        assert any(isinstance(r, Exception) for r in results)  # 504 while waiting
        assert pool.pending == 0
        pool.seconds = 30.0
        assert asyncio.run(pool.call(os.getpid, lane="heavy")) > 0
    finally:
        pool.close(wait=True)


def test_a_heavy_analysis_stopped_past_its_time_spares_the_light_lane() -> None:
    pool = Analyses(workers=1, light_workers=1, seconds=2.0)
    pool.start()

    async def light() -> Any:
        await asyncio.sleep(1.0)  # the heavy one runs; it is stopped at 2 s
        return await pool.call(time.sleep, 1.5, lane="light")

    async def main() -> list[Any]:
        heavy = pool.call(time.sleep, 5.0, lane="heavy")
        return await asyncio.gather(heavy, light(), return_exceptions=True)

    try:
        heavy, answered = asyncio.run(main())
    finally:
        pool.close(wait=True)
    assert getattr(heavy, "status", None) == 504
    assert answered is None  # time.sleep's answer: the light worker was not stopped


def test_a_body_that_is_not_utf8_is_a_problem_naming_the_byte(client: TestClient) -> None:
    # a surrogate written as raw UTF-8 bytes (not valid UTF-8); json.loads reads it
    body = b'{"title": "a \xed\xa0\x80 b"}'
    for path in ("/api/draft/toml", "/api/run", "/api/export/toml"):
        r = client.post(path, content=body, headers={"content-type": "application/json"})
        assert r.status_code == 422, (path, r.text[:200])
        assert r.json()["errors"] == ["body: not UTF-8 text (byte 13)"]


def test_a_file_with_nan_opens_with_the_field_empty(client: TestClient) -> None:
    text = json.dumps({**EXAMPLE, "operation": {**EXAMPLE["operation"], "delay": math.nan}})
    assert "NaN" in text
    r = client.post("/api/draft/open", content=text.encode())
    assert r.status_code == 200
    assert r.json()["scenario"]["operation"]["delay"] is None
    assert any(p.startswith("operation.delay") for p in r.json()["problems"])


def test_an_unknown_long_preset_is_echoed_short(client: TestClient) -> None:
    body = {"scenario": EXAMPLE, "machines": [{"preset": "x" * 300}, {"preset": "y"}]}
    r = client.post("/api/compare/machines", json=body)
    assert r.status_code == 422
    assert "x" * 101 not in r.text and r.json()["errors"][0].startswith("machines: ")


def test_compare_and_the_vehicle_page_echo_a_long_unknown_name_short(client: TestClient) -> None:
    # fuzz_web (seed 5) found /api/compare echoing a 500-character preset in full
    body = {"scenario": EXAMPLE, "presets": ["x" * 500, "cable-skidder-cat-518-class"]}
    r = client.post("/api/compare", json=body)
    assert r.status_code == 422 and r.json()["errors"][0].startswith("presets: ")
    assert "x" * 101 not in r.text
    r = client.get("/api/vehicles/" + "z" * 500)
    assert r.status_code == 404 and "z" * 101 not in r.text


# ---------------------------------------------------------------------------- uploads
UPLOADS = ("/api/profile", "/api/plan/dem", "/api/plan")
GPX = (EXAMPLES / "terrain" / "skid_trail.gpx").read_bytes()
DEM = (EXAMPLES / "plan" / "dem.tif").read_bytes()
_X = "multipart/form-data; boundary=x"


def _part(name: bytes, value: bytes = b"1") -> bytes:
    return b'--x\r\nContent-Disposition: form-data; name="' + name + b'"\r\n\r\n' + value + b"\r\n"


MALFORMED: dict[str, tuple[str, bytes, int, str]] = {
    # name: (content type, body, status, words of the problem)
    "no boundary": ("multipart/form-data", _part(b"a") + b"--x--\r\n", 422, "no boundary"),
    "JSON under a boundary": (_X, b'{"a":1}', 422, "its parts are malformed"),
    "a part without Content-Disposition": (
        _X,
        b"--x\r\nContent-Type: text/plain\r\n\r\n1\r\n--x--\r\n",
        422,
        "a part has no Content-Disposition",
    ),
    "a disposition without a name": (
        _X,
        b"--x\r\nContent-Disposition: attachment\r\n\r\n1\r\n--x--\r\n",
        422,
        "a part has no Content-Disposition",
    ),
    "a 5,000-character field name": (
        _X,
        _part(b"n" * 5000) + b"--x--\r\n",
        422,
        "a part's header, with its field name and file name, is too long",
    ),
    "5,000 parts": (
        _X,
        b"".join(_part(b"f%d" % i) for i in range(5000)) + b"--x--\r\n",
        413,
        "Too many fields",
    ),
}


@pytest.mark.parametrize("name", list(MALFORMED))
@pytest.mark.parametrize("path", UPLOADS)
def test_a_malformed_multipart_body_is_a_problem_not_a_500(
    client: TestClient, path: str, name: str
) -> None:
    # the form parser's MultiPartException (read in a worker) was the 500 of CatchAll
    kind, body, status, words = MALFORMED[name]
    r = client.post(path, content=body, headers={"content-type": kind})
    assert r.status_code == status, (path, r.status_code, r.text[:300])
    assert r.headers["content-type"] == "application/problem+json"
    (line,) = r.json()["errors"]
    assert line.startswith("body: ") and words in line, line
    assert len(line) < 300


def test_an_unknown_long_field_name_is_echoed_short(client: TestClient) -> None:
    uploads = {
        "/api/profile": {"gpx": ("t.gpx", GPX)},
        "/api/plan/dem": {"dem": ("dem.tif", DEM)},
        "/api/plan": {"dem": ("dem.tif", DEM)},
    }
    for path, files in uploads.items():
        r = client.post(path, files=files, data={"n" * 3000: "1"})
        assert r.status_code == 422, (path, r.text[:200])
        (line,) = r.json()["errors"]
        assert "n" * 101 not in line and "nnnn" in line, (path, line)


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("segment_length", "5e-324", "segment_length = '5e-324': must be from 1 to 100,000 ft"),
        ("segment_length", "nan", "segment_length = 'nan': not a finite number"),
        ("slash", "inf", "slash = 'inf': not a finite number"),
        ("max_rut_depth", "1e9", "max_rut_depth = '1e9': must be > 0 and at most 2,000 in"),
        ("cone_index", "-1", "cone_index = '-1': must be > 0 and at most 20,000 psi"),
    ],
)
def test_a_profile_number_out_of_range_is_a_422_naming_the_field(
    client: TestClient, field: str, value: str, message: str
) -> None:
    form = {"segment_length": "300", "cone_index": "150", field: value}
    r = client.post("/api/profile", files={"gpx": ("t.gpx", GPX)}, data=form)
    assert r.status_code == 422, r.text[:300]
    assert r.json()["errors"] == [message]


def test_a_profile_line_with_a_5000_digit_integer_is_a_422(client: TestClient) -> None:
    big = b'{"type":"LineString","coordinates":[[1' + b"0" * 5000 + b",2],[3,4]]}"
    files = {"line": ("big.geojson", big), "dem": ("dem.tif", DEM)}
    r = client.post(
        "/api/profile", files=files, data={"segment_length": "100", "cone_index": "150"}
    )
    assert r.status_code == 422, r.text[:300]
    (line,) = r.json()["errors"]
    assert line.startswith("big.geojson: a coordinate is not a finite number") and len(line) < 300


@pytest.mark.parametrize("name", ["a" * 300 + ".gpx", ".."])
def test_a_profile_upload_named_past_a_file_names_limit_is_answered(
    client: TestClient, name: str
) -> None:
    form = {"segment_length": "300", "cone_index": "150"}
    r = client.post("/api/profile", files={"gpx": (name, GPX)}, data=form)
    assert r.status_code == 200, r.text[:300]
