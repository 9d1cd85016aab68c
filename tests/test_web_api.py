"""The JSON API of ``skidpc serve`` (FastAPI test client)."""

from __future__ import annotations

import io
import json
import tomllib
from typing import Any

import openpyxl
import pytest
from fastapi.testclient import TestClient
from typer.testing import CliRunner

import skidpc
from skidpc.analysis import run, rut_curves
from skidpc.catalogue import catalogue_json, load_catalogue, resolver
from skidpc.cli import app as cli
from skidpc.report import grid_rows, summary_rows
from skidpc.scenario import FIELD_QUANTITIES, validate_scenario
from skidpc.units import UNIT_LABELS
from skidpc.web.app import MAX_BODY_BYTES, create_app

from .conftest import CASES, load_toml


@pytest.fixture(scope="module")
def client() -> TestClient:
    return TestClient(create_app(), base_url="http://127.0.0.1")


@pytest.fixture
def scenario() -> dict[str, Any]:
    return load_toml(CASES / "cable_skidder_us.toml")


def test_run_identical_to_cli(client: TestClient, scenario: dict[str, Any]) -> None:
    r = client.post("/api/run", json=scenario)
    assert r.status_code == 200
    assert r.json() == run(validate_scenario(scenario)).to_dict()
    expected = json.loads((CASES / "cable_skidder_us.json").read_text())
    assert r.json()["summary"]["turn_time"] == pytest.approx(
        expected["summary"]["turn_time"], rel=1e-9
    )


def test_run_in_si(client: TestClient, scenario: dict[str, Any]) -> None:
    r = client.post("/api/run?units=si", json=scenario)
    assert r.json()["units"] == "si"
    assert r.json()["segments"][0]["distance"] == pytest.approx(300 * 0.3048, rel=1e-12)


def test_model_error_is_a_result_not_an_http_error(client: TestClient) -> None:
    r = client.post("/api/run", json=load_toml(CASES / "err_cable_load_exceeds_us.toml"))
    assert r.status_code == 200
    body = r.json()
    assert body["ok"] is False and body["diagnostics"][0]["code"] == "load_exceeds_capacity"


def test_invalid_gives_422_problem_with_cli_paths(
    client: TestClient, scenario: dict[str, Any]
) -> None:
    scenario["segment"][2]["cone_index"] = -5
    scenario["vehicle"]["track_width"] = 16
    for endpoint in ("/api/run", "/api/validate", "/api/rut-curve", "/api/export/toml"):
        r = client.post(endpoint, json=scenario)
        assert r.status_code == 422
        assert r.headers["content-type"].startswith("application/problem+json")
        errors = r.json()["errors"]
        assert "segment[3].cone_index = -5: Input should be greater than 0" in errors
        assert any(e.startswith("vehicle.track_width") for e in errors)


def test_validate_ok(client: TestClient, scenario: dict[str, Any]) -> None:
    r = client.post("/api/validate", json=scenario)
    assert r.json() == {"valid": True, "kind": "rubber_tired_skidder", "segments": 3, "units": "us"}


def test_rut_curve(client: TestClient) -> None:
    raw = load_toml(CASES / "forwarder_us.toml")
    body = client.post("/api/rut-curve", json=raw).json()
    seg = body["segments"][0]
    assert seg["passes"] == 52 and seg["max_rut_depth"] == 5
    assert len(seg["rut_depth_after_round_trip"]) == 500
    assert seg["rut_depth_after_round_trip"][51] < 5 <= seg["rut_depth_after_round_trip"][52]
    # The JSON of 'skidpc rut --format json', with the run's result JSON beside it.
    out = CliRunner().invoke(cli, ["rut", str(CASES / "forwarder_us.toml"), "--format", "json"])
    assert out.exit_code == 0, out.output
    command = json.loads(out.stdout)
    assert command.pop("source") == str(CASES / "forwarder_us.toml")  # the page has no file
    assert {k: v for k, v in body.items() if k != "result"} == command
    assert body["rut_unit"] == "in"
    assert body["result"] == run(validate_scenario(raw)).to_dict()


def test_rut_curve_in_si(client: TestClient) -> None:
    body = client.post("/api/rut-curve?units=si", json=load_toml(CASES / "forwarder_us.toml"))
    seg = body.json()["segments"][0]
    assert body.json()["rut_unit"] == "cm" and body.json()["result"]["units"] == "si"
    assert seg["max_rut_depth"] == pytest.approx(5 * 2.54, rel=1e-12)
    assert seg["passes"] == 52  # the same trips, whatever the units


def test_rut_curve_of_a_run_that_stops_before_the_rut(client: TestClient) -> None:
    raw = load_toml(CASES / "err_cable_load_exceeds_us.toml")
    for s in raw["segment"]:
        s["max_rut_depth"] = 4
    r = client.post("/api/rut-curve", json=raw)
    assert r.status_code == 200  # a physical failure is a result, not an HTTP error
    body = r.json()
    assert body["segments"] is None and body["rut_unit"] == "in"
    assert body["result"]["ok"] is False
    assert body["result"]["diagnostics"][0]["code"] == "load_exceeds_capacity"


def test_rut_curve_needs_rut_limits(client: TestClient, scenario: dict[str, Any]) -> None:
    for s in scenario["segment"]:
        s.pop("max_rut_depth", None)
    r = client.post("/api/rut-curve", json=scenario)
    assert r.status_code == 422 and "max_rut_depth" in r.json()["detail"]


def test_report_is_the_library_rendering_of_one_run(client: TestClient) -> None:
    raw = load_toml(CASES / "forwarder_us.toml")
    sc = validate_scenario(raw)
    body = client.post("/api/report?units=si", json=raw).json()
    result, curves, limits = rut_curves(sc, "si")
    assert body["result"] == result.to_dict()
    assert [(r["quantity"], r["unit"], r["values"], r["decimals"]) for r in body["grid"]] == [
        (q, u, v, d) for q, u, v, d in grid_rows(result)
    ]
    assert [(r["quantity"], r["unit"], r["value"], r["decimals"]) for r in body["summary"]] == [
        (q, u, v, d) for q, u, v, d in summary_rows(result)
    ]
    assert curves is not None and limits is not None
    first = body["rut"]["segments"][0]
    assert first["rut_depth_after_round_trip"] == curves[0].tolist()
    assert first["max_rut_depth"] == pytest.approx(limits[0], rel=1e-15)
    assert body["labels"]["force"] == "kN" and body["labels"]["trail_length"] == "m"
    # the profile: horizontal distance and elevation of every segment end, in metres
    d = [s["distance"] * 0.3048 for s in raw["segment"]]
    assert body["profile"]["horizontal"][0] == 0 and len(body["profile"]["elevation"]) == len(d) + 1
    assert body["profile"]["horizontal"][-1] <= sum(d) + 1e-9


def test_report_without_rut_limits(client: TestClient, scenario: dict[str, Any]) -> None:
    for s in scenario["segment"]:
        s.pop("max_rut_depth", None)
    body = client.post("/api/report", json=scenario).json()
    assert body["rut"] is None
    summary = run(validate_scenario(scenario)).summary
    assert summary is not None
    assert body["result"]["summary"]["turn_time"] == pytest.approx(summary.turn_time, rel=1e-12)


def test_fields_give_each_units_kind_and_labels(client: TestClient) -> None:
    body = client.get("/api/fields").json()
    assert body["fields"]["vehicle.weight"] == "weight"
    assert body["fields"]["tires.front_inflation"] == "pressure"
    assert body["fields"]["gears.drawbar_pull"] == "weight"
    assert body["fields"]["operation.terminal_time"] == "time"
    assert body["fields"]["segment.slope"] == "percent"
    assert "vehicle.ply_rating" not in body["fields"]  # a count: no unit
    assert body["fields"] == {f"{s}.{k}": kind for (s, k), kind in FIELD_QUANTITIES.items()}
    assert body["labels"]["slash"] == {"us": "tons/acre", "si": "t/ha"}
    assert body["labels"] == {k: {"us": us, "si": si} for k, (us, si) in UNIT_LABELS.items()}


def test_fields_agree_with_the_schema(client: TestClient) -> None:
    fields = client.get("/api/fields").json()["fields"]
    schema = client.get("/api/schema").json()
    props = schema["$defs"]["Segment"]["properties"]
    assert props["cone_index"]["x-unit"] == fields["segment.cone_index"] == "pressure"
    assert props["distance"]["x-unit"] == fields["segment.distance"] == "trail_length"


def test_vehicles_are_the_cli_catalogue_json(client: TestClient) -> None:
    listed = client.get("/api/vehicles").json()
    out = CliRunner().invoke(cli, ["vehicles", "--format", "json"])
    assert out.exit_code == 0, out.output
    assert listed == json.loads(out.stdout) == catalogue_json(load_catalogue())
    d6t = {m["name"]: m for m in listed}["tracked-skidder-cat-d6t-class"]
    assert d6t["kind"] == "tracked_skidder" and d6t["origin"] == "built-in"
    vehicle = resolver()("tracked-skidder-cat-d6t-class")
    assert vehicle is not None
    assert (
        d6t["weight_lb"] == vehicle["weight"] and d6t["engine_power_hp"] == vehicle["engine_power"]
    )


def test_vehicles(client: TestClient) -> None:
    machines = client.get("/api/vehicles").json()
    assert len(machines) >= 12
    name = machines[0]["name"]
    one = client.get(f"/api/vehicles/{name}").json()
    assert one["vehicle"]["kind"] == machines[0]["kind"]
    # the machine's catalogue row, then its [vehicle] table in the units asked for
    extra = ("units", "vehicle", "operation", "operation_origin")
    assert {k: v for k, v in one.items() if k not in extra} == machines[0]
    # and its hourly cost and turn weight, as Compare runs it (issue 21 item 3)
    assert one["operation"]["operating_cost"] == machines[0]["operating_cost"]
    assert one["operation_origin"]["operating_cost"] == "catalogue estimate"
    assert one["units"] == "us" and one["vehicle"]["weight"] == machines[0]["weight_lb"]
    si = client.get(f"/api/vehicles/{name}?units=si").json()
    # weights convert lb → kg
    assert si["vehicle"]["weight"] == pytest.approx(
        one["vehicle"]["weight"] * 0.45359237, rel=1e-12
    )
    missing = client.get("/api/vehicles/no-such-machine")
    assert missing.status_code == 404 and missing.json()["status"] == 404


def test_vehicles_carry_citations_and_estimates(client: TestClient) -> None:
    # The Cat 535B's weight is the published 16,920 kg (FERIC); its tire diameter estimated.
    listed = {m["name"]: m for m in client.get("/api/vehicles").json()}
    one = client.get("/api/vehicles/grapple-skidder-cat-535b-class").json()
    assert "16,920 kg" in one["sources"]["weight"]
    assert "tires.diameter" in one["estimates"] and "weight" not in one["estimates"]
    assert listed["grapple-skidder-cat-535b-class"]["sources"] == one["sources"]


def test_schema(client: TestClient) -> None:
    assert "vehicle" in client.get("/api/schema").json()["properties"]


def test_convert_round_trip(client: TestClient, scenario: dict[str, Any]) -> None:
    si = client.post("/api/convert", json={"scenario": scenario, "units": "si"}).json()
    assert si["units"] == "si"
    assert si["vehicle"]["weight"] == pytest.approx(22000 * 0.45359237, rel=1e-12)
    assert si["segment"][0]["cone_index"] == pytest.approx(150 * 6.89475729317, rel=1e-10)
    back = client.post("/api/convert", json={"scenario": si, "units": "us"}).json()
    assert back["vehicle"]["weight"] == pytest.approx(22000, rel=1e-12)
    us_run = client.post("/api/run", json=scenario).json()
    si_run = client.post("/api/run?units=us", json=si).json()
    assert si_run["summary"]["turn_time"] == pytest.approx(us_run["summary"]["turn_time"], rel=1e-9)


def test_compare(client: TestClient, scenario: dict[str, Any]) -> None:
    names = [
        m["name"] for m in client.get("/api/vehicles").json() if m["kind"] == "rubber_tired_skidder"
    ][:2]
    r = client.post("/api/compare", json={"scenario": scenario, "presets": names})
    assert r.status_code == 200 and r.json()["machines"] == names
    # each machine at its own catalogue cost and payload, as /api/compare/machines with
    # no overrides gives (it adds the shown texts)
    fair = client.post(
        "/api/compare/machines",
        json={"scenario": scenario, "machines": [{"preset": n} for n in names]},
    ).json()
    assert r.json()["settings"] == fair["settings"]
    assert [row["values"] for row in r.json()["rows"]] == [row["values"] for row in fair["rows"]]
    costs = [s["operating_cost"] for s in r.json()["settings"]]
    assert costs != [scenario["operation"]["operating_cost"]] * 2
    assert all(s["origin"]["operating_cost"] == "catalogue estimate" for s in r.json()["settings"])
    assert r.json()["rows"][0]["quantity"] == "Mean speed loaded" and len(r.json()["results"]) == 2
    bad = client.post("/api/compare", json={"scenario": scenario, "presets": ["x", "y"]})
    assert bad.status_code == 422 and "no catalogue machine named 'x'" in bad.json()["detail"]


def test_export_xlsx(client: TestClient, scenario: dict[str, Any]) -> None:
    r = client.post("/api/export/xlsx", json={"scenario": scenario})
    assert r.status_code == 200
    wb = openpyxl.load_workbook(io.BytesIO(r.content))
    rows = {row[0]: row for row in wb["Segments"].iter_rows(values_only=True) if row[0]}
    assert rows["Winch tension"][2] == pytest.approx(4654.8041404122, rel=1e-10)


def test_export_and_import_toml(client: TestClient, scenario: dict[str, Any]) -> None:
    r = client.post("/api/export/toml", json=scenario)
    assert r.status_code == 200 and "attachment" in r.headers["content-disposition"]
    data = tomllib.loads(r.text)
    assert data["vehicle"]["tires"]["width"] == 28.1
    back = client.post("/api/import/toml", content=r.text.encode())
    assert back.status_code == 200 and back.json()["segment"][1]["cone_index"] == 100
    bad = client.post("/api/import/toml", content=b"units = [")
    assert bad.status_code == 422 and "neither TOML nor JSON" in bad.json()["detail"]


def test_body_size_limit(client: TestClient) -> None:
    r = client.post(
        "/api/run",
        content=b" " * (MAX_BODY_BYTES + 1),
        headers={"content-type": "application/json"},
    )
    assert r.status_code == 413 and r.json()["title"] == "Request body too large"


def test_malformed_json_is_a_problem(client: TestClient) -> None:
    r = client.post("/api/run", content=b"{nope", headers={"content-type": "application/json"})
    assert r.status_code == 422 and r.headers["content-type"].startswith("application/problem")


def test_not_an_object(client: TestClient) -> None:
    r = client.post("/api/run", json=[1, 2, 3])
    assert r.status_code == 422


def test_static_assets_are_a_fixed_list(client: TestClient) -> None:
    assert client.get("/static/plotly.min.js").status_code == 200
    for name in ("..%2F..%2Fapp.py", "app.py", "%2Fetc%2Fpasswd"):
        assert client.get(f"/static/{name}").status_code == 404


def test_openapi_documents_the_api(client: TestClient) -> None:
    paths = client.get("/openapi.json").json()["paths"]
    for p in (
        "/api/run",
        "/api/validate",
        "/api/rut-curve",
        "/api/vehicles",
        "/api/vehicles/{name}",
        "/api/fields",
        "/api/report",
        "/api/schema",
        "/api/export/xlsx",
        "/api/export/toml",
        "/api/maxload",
    ):
        assert p in paths


def test_server_timing(client: TestClient, scenario: dict[str, Any]) -> None:
    r = client.post("/api/run", json=scenario)
    name, _, dur = r.headers["server-timing"].partition(";dur=")
    assert name == "app" and 0 < float(dur) < 10_000
    assert "server-timing" in client.get("/api/vehicles/no-such-machine").headers


def test_streamed_body_size_limit(client: TestClient) -> None:
    def chunks():  # no Content-Length: the body arrives in chunks
        for _ in range(MAX_BODY_BYTES // 10_000 + 2):
            yield b" " * 10_000

    r = client.post("/api/run", content=chunks(), headers={"content-type": "application/json"})
    assert r.status_code == 413


# ---------------------------------------------------------------------------- Part C (extensions.md)
EXT = CASES / "ext"


def test_maxload_is_the_run_max_load(client: TestClient) -> None:
    raw = load_toml(EXT / "maxload_rear_brakes_skidder_us.toml")
    r = client.post("/api/maxload", json=raw)
    assert r.status_code == 200
    body = r.json()
    expected = skidpc.run(skidpc.load(raw)).max_load
    assert expected is not None
    assert body == expected.model_dump(mode="json")
    assert body["turn_weight"] == 22259.375 and body["min_turn_weight"] == 9909.375
    assert body["segment"] == 2 and body["binding"] == "tire_load_exceeded"
    assert body["contiguous"] is True
    assert [s["index"] for s in body["segments"]] == [1, 2]


def test_maxload_in_si_is_in_kg(client: TestClient) -> None:
    raw = load_toml(EXT / "maxload_rear_brakes_skidder_si.toml")
    body = client.post("/api/maxload", json=raw).json()
    expected = skidpc.run(skidpc.load(raw)).max_load
    assert expected is not None
    assert body == expected.model_dump(mode="json")
    # the search is made in lb whatever the file's units: the same load, in kg
    assert body["turn_weight"] == pytest.approx(22259.375 * 0.45359237, rel=1e-9)
    assert body["min_turn_weight"] == pytest.approx(9909.375 * 0.45359237, rel=1e-9)
    us = load_toml(EXT / "maxload_rear_brakes_skidder_us.toml")
    in_si = client.post("/api/maxload?units=si", json=us).json()
    assert in_si["turn_weight"] == pytest.approx(body["turn_weight"], rel=1e-9)


def test_maxload_without_a_table_takes_the_defaults(
    client: TestClient, scenario: dict[str, Any]
) -> None:
    assert "max_load" not in scenario
    body = client.post("/api/maxload", json=scenario).json()
    expected = skidpc.run(skidpc.load({**scenario, "max_load": {}})).max_load
    assert expected is not None and body == expected.model_dump(mode="json")
    assert body["turn_weight"] is not None


def test_maxload_refuses_a_bad_setting_with_its_path(
    client: TestClient, scenario: dict[str, Any]
) -> None:
    r = client.post("/api/maxload", json={**scenario, "max_load": {"max_slip": 0.9}})
    assert r.status_code == 422
    assert r.headers["content-type"].startswith("application/problem+json")
    assert any(e.startswith("max_load.max_slip = 0.9") for e in r.json()["errors"])
    r = client.post("/api/maxload", json={**scenario, "max_load": {"max_slip": "a lot"}})
    assert r.status_code == 422 and "max_load.max_slip" in r.json()["errors"][0]


def test_report_braking_rows(client: TestClient) -> None:
    raw = load_toml(EXT / "brake_limits_skidder_us.toml")
    body = client.post("/api/report", json=raw).json()
    result = body["result"]
    rows = {r["quantity"]: r for r in body["braking"]}
    names = {
        "power": "power",
        "max_speed": "speed cap",
        "stopping_distance": "stopping distance",
        "brake_capacity": "brake capacity",
    }
    for direction in ("loaded", "unloaded"):
        dirs = [s[direction] for s in result["segments"]]
        limit = rows[f"Speed limit ({direction})"]
        assert limit["values"] == [names[d["speed_limit"]] for d in dirs]
        assert limit["unit"] == "" and limit["decimals"] is None
        stop = rows[f"Stopping speed ({direction})"]
        assert stop["values"] == [d["stopping_speed"] for d in dirs] and stop["unit"] == "mph"
        cap = rows[f"Brake-capacity speed ({direction})"]
        assert cap["values"] == [d["brake_capacity_speed"] for d in dirs]
        decel = rows[f"Braking deceleration ({direction})"]
        assert decel["values"] == [d["braking_deceleration"] for d in dirs]
        assert decel["unit"] == "ft/s²"
        force = rows[f"Free-rolling force ({direction})"]
        assert force["values"] == [d["free_rolling_force"] for d in dirs]
    # the case shows every limit
    shown = rows["Speed limit (loaded)"]["values"] + rows["Speed limit (unloaded)"]["values"]
    assert set(shown) == set(names.values())
    si = client.post("/api/report?units=si", json=raw).json()
    assert {r["quantity"]: r["unit"] for r in si["braking"]}["Stopping speed (loaded)"] == "km/h"


def test_report_without_braking_has_no_braking_rows(
    client: TestClient, scenario: dict[str, Any]
) -> None:
    assert client.post("/api/report", json=scenario).json()["braking"] == []


def test_report_carries_max_load_only_with_a_table(
    client: TestClient, scenario: dict[str, Any]
) -> None:
    raw = load_toml(EXT / "maxload_rear_brakes_skidder_us.toml")
    body = client.post("/api/report", json=raw).json()
    assert body["result"]["max_load"] == client.post("/api/maxload", json=raw).json()
    assert "max_load" not in client.post("/api/report", json=scenario).json()["result"]


def test_fields_carry_the_part_c_units(client: TestClient) -> None:
    fields = client.get("/api/fields").json()["fields"]
    assert fields["tires.front_rated_load"] == "weight"
    assert fields["brakes.brake_power"] == "power"
    assert fields["bogie_tracks.contact_length"] == "machine_length"
    assert fields["operation.stopping_distance"] == "trail_length"
    assert fields["operation.reaction_time"] == "seconds"
    assert fields["max_load.max_rear_axle_load"] == "weight"


def test_app_functions_are_short() -> None:
    """The web modules: no function over 80 lines, no module over 600."""
    import ast
    from importlib import resources

    for name in ("app.py", "render.py", "middleware.py", "limits.py"):
        text = (resources.files("skidpc.web") / name).read_text(encoding="utf-8")
        assert len(text.splitlines()) <= 600, name
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                assert node.end_lineno is not None
                length = node.end_lineno - node.lineno + 1
                assert length <= 80, f"{name}: {node.name} has {length} lines"


# ---------------------------------------------------------------------------- safety (issue 15)
def test_only_loopback_hosts_are_answered(client: TestClient, scenario: dict[str, Any]) -> None:
    for host in ("evil.example", "evil.example:8765", "127.0.0.2", "localhost.evil.example"):
        r = client.post("/api/run", json=scenario, headers={"host": host})
        assert r.status_code == 421, host
        assert r.headers["content-type"] == "application/problem+json"
    for host in ("localhost:8765", "127.0.0.1", "[::1]:8765", "LOCALHOST"):
        assert client.get("/api/vehicles", headers={"host": host}).status_code == 200, host


def test_the_host_given_to_serve_is_answered(scenario: dict[str, Any]) -> None:
    from skidpc.web.middleware import allowed_hosts

    app = create_app(hosts=allowed_hosts("192.168.1.20", ["skidpc.lan"]))
    c = TestClient(app, base_url="http://192.168.1.20:8765")
    assert c.get("/api/vehicles").status_code == 200
    assert c.get("/api/vehicles", headers={"host": "skidpc.lan"}).status_code == 200
    assert c.get("/api/vehicles", headers={"host": "evil.example"}).status_code == 421
    assert allowed_hosts("0.0.0.0") == allowed_hosts()  # a wildcard adds no name


def test_cross_origin_writes_are_refused(client: TestClient, scenario: dict[str, Any]) -> None:
    for origin in ("http://evil.example", "null", "http://127.0.0.1:9999"):
        r = client.post("/api/run", json=scenario, headers={"origin": origin})
        assert r.status_code == 403, origin
    r = client.post("/api/run", json=scenario, headers={"sec-fetch-site": "cross-site"})
    assert r.status_code == 403
    same = client.post("/api/run", json=scenario, headers={"origin": "http://127.0.0.1"})
    assert same.status_code == 200
    # reads are not writes: a cross-origin GET is answered (the browser keeps it from
    # the other page without CORS headers)
    assert client.get("/api/vehicles", headers={"origin": "http://evil.example"}).status_code == 200


def test_text_plain_on_a_json_endpoint_is_415(client: TestClient, scenario: dict[str, Any]) -> None:
    body = json.dumps(scenario).encode()
    for kind in ("text/plain", "text/plain; charset=utf-8", "application/x-www-form-urlencoded"):
        r = client.post("/api/run", content=body, headers={"content-type": kind})
        assert r.status_code == 415, kind
    r = client.post("/api/run", content=body, headers={"content-type": "application/json"})
    assert r.status_code == 200
    # the file endpoints take text
    toml = client.post("/api/export/toml", json=scenario).content
    r = client.post("/api/import/toml", content=toml, headers={"content-type": "text/plain"})
    assert r.status_code == 200


def test_security_headers(client: TestClient) -> None:
    for path in ("/", "/api/vehicles", "/static/app.js", "/api/nope"):
        h = client.get(path).headers
        csp = h["content-security-policy"]
        assert "default-src 'self'" in csp and "script-src 'self';" in csp, path
        assert "unsafe-inline" not in csp.split("script-src")[1].split(";")[0]
        assert h["x-content-type-options"] == "nosniff"
        assert h["referrer-policy"] == "no-referrer"


def test_the_page_has_no_inline_script_or_style(client: TestClient) -> None:
    import re

    html = client.get("/").text
    assert not re.search(r"<script(?![^>]*\bsrc=)[^>]*>", html)
    assert "<style" not in html and " style=" not in html
    assert not re.search(r"\son[a-z]+=", html)


def test_a_lone_surrogate_is_refused_with_its_path(
    client: TestClient, scenario: dict[str, Any]
) -> None:
    body = json.dumps({**scenario, "title": "trail \ud800 3"}).encode()
    assert b"\\ud800" in body
    r = client.post("/api/run", content=body, headers={"content-type": "application/json"})
    assert r.status_code == 422
    assert r.json()["errors"] == ["title: text with a lone surrogate (not valid Unicode)"]
    seg = json.dumps({**scenario, "segment": [{"soil": "\udc00"}]}).encode()
    r = client.post("/api/validate", content=seg, headers={"content-type": "application/json"})
    assert r.status_code == 422 and r.json()["errors"][0].startswith("segment[1].soil: ")
    pair = json.dumps({**scenario, "title": "\U0001f332"}).encode()  # a pair: valid
    r = client.post("/api/run", content=pair, headers={"content-type": "application/json"})
    assert r.status_code == 200 and r.json()["title"] == "\U0001f332"


def test_a_deeply_nested_body_is_a_problem(client: TestClient) -> None:
    body = b"[" * 100_000 + b"]" * 100_000
    r = client.post("/api/run", content=body, headers={"content-type": "application/json"})
    assert 400 <= r.status_code < 500
    assert r.headers["content-type"] == "application/problem+json"


def test_an_unexpected_error_is_a_problem_logged_once(caplog: pytest.LogCaptureFixture) -> None:
    import logging

    app = create_app()

    @app.get("/boom")
    async def boom() -> None:
        raise RuntimeError("secret detail")

    c = TestClient(app, base_url="http://127.0.0.1", raise_server_exceptions=False)
    with caplog.at_level(logging.INFO, logger="skidpc.web"):
        r = c.get("/boom")
    assert r.status_code == 500
    assert r.headers["content-type"] == "application/problem+json"
    assert "secret" not in r.text and "Traceback" not in r.text
    records = [rec for rec in caplog.records if "/boom" in rec.getMessage()]
    assert len(records) == 1 and records[0].exc_info is not None


# ---------------------------------------------------------------------------- limits (issue 16)
def _segments(scenario: dict[str, Any], n: int) -> dict[str, Any]:
    segs = scenario["segment"]
    return {**scenario, "segment": [dict(segs[i % len(segs)]) for i in range(n)]}


def test_more_than_the_segment_limit_is_413_before_validation(
    client: TestClient, scenario: dict[str, Any]
) -> None:
    from skidpc.web.limits import MAX_SEGMENTS

    body = {**scenario, "segment": [{"distance": -1}] * (MAX_SEGMENTS + 1)}
    r = client.post("/api/validate", json=body)
    assert r.status_code == 413
    assert r.json()["errors"] == [
        "segment: 10,001 segments; a scenario has at most 10,000 segments"
    ]


def test_the_cli_refuses_more_than_the_segment_limit(scenario: dict[str, Any]) -> None:
    with pytest.raises(skidpc.ScenarioError) as err:
        validate_scenario(_segments(scenario, 10_001))
    assert "segment" in err.value.problems[0] and "10000" in err.value.problems[0]


def test_a_refusal_lists_at_most_50_problems(client: TestClient, scenario: dict[str, Any]) -> None:
    body = {**scenario, "segment": [{**scenario["segment"][0], "cone_index": -1}] * 500}
    r = client.post("/api/validate", json=body)
    assert r.status_code == 422
    errors = r.json()["errors"]
    assert len(errors) == 51 and errors[0].startswith("segment[1].cone_index = -1")
    assert errors[-1].startswith("… and ") and errors[-1].endswith(" more problems")


def test_budgets_are_413_with_the_limit(client: TestClient, scenario: dict[str, Any]) -> None:
    from skidpc.web import limits

    rut = _segments(scenario, limits.MAX_RUT_VALUES // limits.ROUND_TRIPS + 1)
    for path in ("/api/report", "/api/rut-curve"):
        r = client.post(path, json=rut)
        assert r.status_code == 413 and "1,000,000" in r.json()["detail"], path
    r = client.post("/api/maxload", json=_segments(scenario, 1000))
    assert r.status_code == 413 and "300,000" in r.json()["detail"]
    r = client.post("/api/run", json={**_segments(scenario, 1000), "max_load": {}})
    assert r.status_code == 413 and r.json()["detail"].startswith("max_load: ")
    r = client.post("/api/export/xlsx", json={"scenario": _segments(scenario, 1000)})
    assert r.status_code == 413 and "150,000" in r.json()["detail"]
    presets = [m["name"] for m in client.get("/api/vehicles").json()][:8]
    big = {"scenario": _segments(scenario, 2501), "presets": presets}
    r = client.post("/api/compare", json=big)
    assert r.status_code == 413
    assert r.json()["detail"].startswith("8 machines x 2,501 segments = 20,008 segment runs")


def test_the_budget_check(scenario: dict[str, Any]) -> None:
    from skidpc.web.limits import check_budget
    from skidpc.web.middleware import ScenarioProblemError

    sc = validate_scenario(_segments(scenario, 5_000))
    check_budget([sc])
    check_budget([sc, sc, sc, sc])
    with pytest.raises(ScenarioProblemError) as err:
        check_budget([sc], draws=5)  # Monte Carlo draws count as runs
    assert err.value.status == 413 and "5 draws x 5,000 segments" in err.value.problems[0]


def test_a_request_past_the_time_limit_is_504_and_the_next_is_answered(
    scenario: dict[str, Any],
) -> None:
    from skidpc.web.limits import Analyses
    from skidpc.web.render import init_worker

    pool = Analyses(init_worker, (None,), workers=1, seconds=0.2)
    pool.start()
    c = TestClient(create_app(analyses=pool), base_url="http://127.0.0.1")
    # 440 segments no two alike (the search evaluates each distinct segment once), under
    # the page's 300,000 search points (440 x 661 turn weights of a 22,000 lb machine):
    # the search takes about 1 s; a cone index 100 + i/10 psi keeps every soil plausible
    slow = {**_segments(scenario, 440), "max_load": {}}
    for i, seg in enumerate(slow["segment"]):
        seg["cone_index"] = 100 + i / 10
    r = c.post("/api/run", json=slow)
    assert r.status_code == 504 and "0.2 s" in r.json()["detail"]
    pool.seconds = 30.0
    assert c.post("/api/run", json=scenario).status_code == 200
    pool.close()


def test_analyses_run_in_worker_processes(client: TestClient, scenario: dict[str, Any]) -> None:
    import os

    assert client.post("/api/run", json=scenario).status_code == 200
    pids = client.app.state.analyses.pids()  # type: ignore[attr-defined]
    assert pids and os.getpid() not in pids


def test_report_and_rut_curve_send_a_page_of_curves(client: TestClient) -> None:
    # 21.18: a long trail's curves a page at a time, with those that reach the limit first
    from importlib import resources

    example = json.loads(
        (resources.files("skidpc.web") / "static" / "example.json").read_text(encoding="utf-8")
    )
    example["segment"] = [dict(example["segment"][k % 3]) for k in range(120)]
    whole = client.post("/api/report", json=example).json()["rut"]["segments"]
    assert len(whole) == 120
    first = sorted(whole, key=lambda c: (c["passes_exceed_limit"], c["passes"], c["index"]))[:10]
    for path in ("/api/report", "/api/rut-curve"):
        body = client.post(f"{path}?rut_first=51&rut_count=50", json=example).json()
        rut = body["rut"] if path == "/api/report" else body
        got = {c["index"] for c in rut["segments"]}
        assert set(range(51, 101)) <= got
        assert got - set(range(51, 101)) <= {c["index"] for c in first}
        assert rut["page"] == {"first": 51, "count": 50, "total": 120}
    assert client.post("/api/report?rut_count=0", json=example).status_code == 422
