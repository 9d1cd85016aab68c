"""A UTF-8 byte-order mark at the start of a file (as Windows Notepad and some other
editors write UTF-8) is passed over by every reader of text files: scenarios (TOML and
JSON, from the command line, the library and the page), catalogue machines and GeoJSON
inputs of the planner. Without it, tomllib and json refuse the file at line 1, column 1."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

from fastapi.testclient import TestClient
from typer.testing import CliRunner

import skidpc
from skidpc.catalogue import builtin_files, load_catalogue
from skidpc.cli import app
from skidpc.plan.inputs import read_features
from skidpc.web.app import create_app

from .conftest import EXAMPLES

BOM = "\ufeff"
CABLE = EXAMPLES / "cable_skidder.toml"


def _with_bom(path: Path, text: str) -> Path:
    path.write_text(BOM + text, encoding="utf-8")
    assert path.read_bytes()[:3] == b"\xef\xbb\xbf"
    return path


def test_a_scenario_file_with_a_byte_order_mark_loads_and_runs(tmp_path: Path) -> None:
    plain = skidpc.load(CABLE)
    toml = _with_bom(tmp_path / "bom.toml", CABLE.read_text())
    as_json = _with_bom(tmp_path / "bom.json", json.dumps(plain.model_dump(exclude_none=True)))
    for path in (toml, as_json):
        assert skidpc.load(path) == plain
        r = CliRunner().invoke(app, ["run", str(path), "--format", "json"])
        assert r.exit_code == 0, r.output
        assert json.loads(r.output)["summary"] == skidpc.run(plain).to_dict()["summary"]


def test_the_page_imports_a_file_with_a_byte_order_mark() -> None:
    client = TestClient(create_app(), base_url="http://127.0.0.1")
    r = client.post("/api/import/toml", content=(BOM + CABLE.read_text()).encode())
    assert r.status_code == 200, r.text
    assert r.json()["vehicle"]["kind"] == "rubber_tired_skidder"


def test_a_catalogue_machine_with_a_byte_order_mark_is_read(tmp_path: Path) -> None:
    source = builtin_files()[0]
    copy = _with_bom(tmp_path / source.name, source.read_text(encoding="utf-8"))
    assert copy.stat().st_size == source.stat().st_size + 3
    name = tomllib.loads(source.read_text(encoding="utf-8"))["catalogue"]["name"]
    mine = load_catalogue([tmp_path])[name]
    assert mine.origin == str(copy)  # the user's copy overrides the built-in machine
    assert mine.vehicle == load_catalogue()[name].vehicle


def test_a_geojson_input_with_a_byte_order_mark_is_read(tmp_path: Path) -> None:
    unit = EXAMPLES / "plan" / "unit.geojson"
    copy = _with_bom(tmp_path / "unit.geojson", unit.read_text(encoding="utf-8"))
    assert read_features(copy) == read_features(unit)
