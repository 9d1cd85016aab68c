"""Catalogue, templates, CSV/xlsx, plots, sale units and comparisons."""

from __future__ import annotations

import csv
import io
import json
import shutil
import tomllib
from pathlib import Path
from typing import Any

import openpyxl
import pytest
from typer.testing import CliRunner

from skidpc.analysis import run
from skidpc.catalogue import load_catalogue
from skidpc.cli import app
from skidpc.plausibility import plausibility_warnings
from skidpc.scenario import load_scenario

from .conftest import CASES, EXAMPLES, load_toml

runner = CliRunner()
KINDS = ["tracked_skidder", "rubber_tired_skidder", "forwarder", "clambunk_skidder"]
EXAMPLE_OF_KIND = {
    "tracked_skidder": "tracked_skidder.toml",
    "rubber_tired_skidder": "cable_skidder.toml",
    "forwarder": "forwarder.toml",
    "clambunk_skidder": "clambunk_skidder.toml",
}


def invoke(*args: str, **kw: Any) -> Any:
    return runner.invoke(app, list(args), **kw)


# ------------------------------------------------------------------ examples and templates
@pytest.mark.parametrize("example", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.stem)
def test_every_example_runs_clean(example: Path) -> None:
    result = run(load_scenario(example))
    assert result.ok, result.diagnostics
    assert not [d for d in result.diagnostics if d.severity == "error"]


def test_examples_cover_every_kind() -> None:
    kinds = {load_toml(p)["vehicle"]["kind"] for p in EXAMPLES.glob("*.toml")}
    assert kinds == set(KINDS)


@pytest.mark.parametrize("units", ["us", "si"])
@pytest.mark.parametrize("kind", KINDS)
def test_new_template_runs(tmp_path: Path, kind: str, units: str) -> None:
    out = tmp_path / "new.toml"
    r = invoke("new", "--kind", kind, "--units", units, "-o", str(out))
    assert r.exit_code == 0, r.output
    text = out.read_text()
    assert f'kind = "{kind}"' in text
    assert ("in psi;" if units == "us" else "in kPa;") in text  # the unit beside cone_index
    # plain words: no "None", the unit of the cost, the allowed soils and traffic
    assert "None" not in text and "in $/hr; required" in text
    assert '"fine" or "coarse"' in text and '"single" or "multiple"' in text
    sc = load_scenario(out)
    assert run(sc).ok
    assert plausibility_warnings(sc) == []  # the template's values are plausible


def test_new_refuses_to_overwrite(tmp_path: Path) -> None:
    out = tmp_path / "x.toml"
    out.write_text("keep")
    r = invoke("new", "--kind", "forwarder", "-o", str(out))
    assert r.exit_code == 2 and out.read_text() == "keep"


# ------------------------------------------------------------------ catalogue
def test_catalogue_has_three_of_each_kind() -> None:
    machines = load_catalogue()
    counts = {k: sum(m.kind == k for m in machines.values()) for k in KINDS}
    assert all(n >= 3 for n in counts.values()), counts
    cable = [n for n in machines if n.startswith("cable-skidder")]
    grapple = [n for n in machines if n.startswith("grapple-skidder")]
    assert len(cable) >= 3 and len(grapple) >= 3


def test_every_shipped_figure_is_cited_or_estimated() -> None:
    # Each [vehicle] field of a shipped machine is either a published figure with its
    # citation ([catalogue.sources]) or an estimate saying how it was made.
    for m in load_catalogue().values():
        assert m.source, m.name
        assert m.unaccounted_fields() == [], m.name
        # (a field in both tables is refused by the loader: see the user-catalogue test)


def spelled(value: Any) -> set[str]:
    """The ways a citation may write a number: 37300 -> {"37300", "37,300"}."""
    if isinstance(value, bool):
        return {str(value).lower()}
    if isinstance(value, str):  # a tire size
        return {value}
    text = f"{value:g}" if isinstance(value, float) else str(value)
    return {text, f"{value:,}", f"{value:,.1f}", f"{value:,.2f}"}


def field_value(vehicle: dict[str, Any], field: str) -> Any:
    top, _, sub = field.partition(".")
    return vehicle[top][sub] if sub else vehicle[top]


def test_every_citation_states_the_value_it_supports() -> None:
    # A published figure's citation starts with the value the file holds (units after),
    # so a value edited without its citation is caught. Gears: every speed and pull.
    for m in load_catalogue().values():
        for field, citation in m.sources.items():
            value = field_value(m.vehicle, field)
            if field == "gears":
                for gear in value:
                    assert spelled(gear["speed"]) & set(citation.replace("/", " ").split()), m.name
                    assert f"{gear['drawbar_pull']:,}" in citation, (m.name, citation)
                continue
            first = citation.split()[0].rstrip(":")
            assert first in spelled(value), (m.name, field, value, citation)


def user_machine_with_notes(folder: Path, notes: str) -> Path:
    path = user_machine(folder)
    text = path.read_text().replace(
        'source = "my own scale"\n', f'source = "my own scale"\n{notes}'
    )
    path.write_text(text)
    return path


def test_user_catalogue_note_must_name_a_field(tmp_path: Path) -> None:
    path = user_machine_with_notes(tmp_path / "cat", '[catalogue.sources]\nwieght = "spec sheet"\n')
    r = invoke("vehicles", "--catalog", str(path.parent))
    assert r.exit_code == 2 and str(path) in r.output
    assert "catalogue.sources.wieght: names no field of this [vehicle] table" in r.output


def test_user_catalogue_notes_must_be_a_table(tmp_path: Path) -> None:
    path = user_machine(tmp_path / "cat")
    path.write_text(path.read_text().replace('source = "my own scale"', 'sources = "scale"'))
    r = invoke("vehicles", "--catalog", str(path.parent))
    assert r.exit_code == 2 and 'catalogue.sources: must be a table of field = "text"' in r.output


def test_user_catalogue_figure_cannot_be_cited_and_estimated(tmp_path: Path) -> None:
    notes = '[catalogue.sources]\nweight = "spec sheet"\n[catalogue.estimates]\nweight = "guess"\n'
    path = user_machine_with_notes(tmp_path / "cat", notes)
    r = invoke("vehicles", "--catalog", str(path.parent))
    assert r.exit_code == 2 and "catalogue.sources.weight: also in catalogue.estimates" in r.output


def test_vehicles_show_and_json_carry_citations(tmp_path: Path) -> None:
    path = user_machine_with_notes(
        tmp_path / "cat", '[catalogue.sources]\nweight = "scale ticket"\n'
    )
    shown = invoke("vehicles", "--catalog", str(path.parent), "show", "my-skidder")
    assert shown.exit_code == 0 and "# published weight: scale ticket" in shown.output
    rows = json.loads(invoke("vehicles", "--catalog", str(path.parent), "--format", "json").output)
    mine = next(row for row in rows if row["name"] == "my-skidder")
    assert mine["sources"] == {"weight": "scale ticket"} and mine["estimates"] == {}


def test_user_guide_catalogue_table_is_the_catalogue() -> None:
    # docs/catalogue.md carries `skidpc vehicles --format markdown` verbatim.
    listed = invoke("vehicles", "--format", "markdown")
    assert listed.exit_code == 0
    guide = (Path(__file__).resolve().parents[1] / "docs" / "catalogue.md").read_text()
    region = guide.split("<!-- catalogue:start", 1)[1].split("\n", 1)[1]
    assert region.split("<!-- catalogue:end -->", 1)[0] == listed.output


@pytest.mark.parametrize("name", sorted(load_catalogue()))
def test_every_catalogue_machine_runs_its_example(tmp_path: Path, name: str) -> None:
    machine = load_catalogue()[name]
    raw = load_toml(EXAMPLES / EXAMPLE_OF_KIND[machine.kind])
    raw["vehicle"] = {"preset": name}
    p = tmp_path / "s.json"
    p.write_text(json.dumps(raw))
    r = invoke("run", str(p), "--format", "json")
    assert r.exit_code == 0, r.output
    assert json.loads(r.output)["ok"] is True


def test_vehicles_list_and_show() -> None:
    r = invoke("vehicles", "--format", "json")
    assert r.exit_code == 0
    rows = json.loads(r.output)
    assert {row["kind"] for row in rows} == set(KINDS)
    name = rows[0]["name"]
    shown = invoke("vehicles", "show", name)
    assert shown.exit_code == 0 and "[vehicle]" in shown.output and "source:" in shown.output
    missing = invoke("vehicles", "show", name + "x")
    assert missing.exit_code == 2 and "did you mean" in missing.output


def test_vehicles_filtered_by_kind() -> None:
    rows = json.loads(invoke("vehicles", "--kind", "forwarder", "--format", "json").output)
    expected = sorted(n for n, m in load_catalogue().items() if m.kind == "forwarder")
    assert sorted(row["name"] for row in rows) == expected and len(expected) >= 3
    bad = invoke("vehicles", "--kind", "harvester")
    assert bad.exit_code == 2


def test_vehicles_show_in_si_units() -> None:
    # Cat 535B: 37,300 lb x 0.45359237 = 16,919.0 kg; wheelbase 139 in x 2.54 = 353.06 cm;
    # 22 psi x 6.894757 = 151.685 kPa (6 significant digits).
    shown = invoke("vehicles", "show", "grapple-skidder-cat-535b-class", "--units", "si")
    assert shown.exit_code == 0
    table = tomllib.loads(shown.output)["vehicle"]
    assert table["weight"] == pytest.approx(16919.0, abs=0.05)
    assert table["wheelbase"] == pytest.approx(353.06, rel=1e-9)
    assert table["tires"]["front_inflation"] == pytest.approx(151.685, abs=5e-4)


def user_machine(folder: Path, name: str = "my-skidder", weight: Any = 21000) -> Path:
    folder.mkdir(exist_ok=True)
    text = (CASES / "cable_skidder_us.toml").read_text()
    vehicle = text[text.index("[vehicle]") : text.index("[operation]")]
    vehicle = vehicle.replace("weight = 22000", f"weight = {json.dumps(weight)}")
    path = folder / f"{name}.toml"
    path.write_text(f'[catalogue]\nname = "{name}"\nsource = "my own scale"\n\n{vehicle}')
    return path


def preset_scenario(tmp_path: Path, preset: str, extra: str = "") -> Path:
    text = (CASES / "cable_skidder_us.toml").read_text()
    head, rest = text.split("[vehicle]", 1)
    rest = rest[rest.index("[operation]") :]
    p = tmp_path / "preset.toml"
    p.write_text(f'{head}[vehicle]\npreset = "{preset}"\n{extra}\n{rest}')
    return p


def test_preset_from_user_catalogue_equals_explicit(tmp_path: Path) -> None:
    folder = tmp_path / "cat"
    user_machine(folder, weight=22000)
    scenario = preset_scenario(tmp_path, "my-skidder")
    r = invoke("run", str(scenario), "--format", "json", "--catalog", str(folder))
    assert r.exit_code == 0, r.output
    expected = json.loads((CASES / "cable_skidder_us.json").read_text())
    assert json.loads(r.output)["summary"]["turn_time"] == pytest.approx(
        expected["summary"]["turn_time"], rel=1e-9
    )


def test_preset_fields_are_overridden(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    folder = tmp_path / "cat"
    user_machine(folder, weight=30000)
    monkeypatch.setenv("SKIDPC_CATALOG", str(folder))  # the environment variable route
    scenario = preset_scenario(tmp_path, "my-skidder", "weight = 22000")
    data = json.loads(invoke("run", str(scenario), "--format", "json").output)
    expected = json.loads((CASES / "cable_skidder_us.json").read_text())
    assert data["segments"][0]["loaded"]["front_load"] == pytest.approx(
        expected["segments"][0]["loaded"]["front_load"], rel=1e-9
    )


def test_broken_user_catalogue_names_file_and_field(tmp_path: Path) -> None:
    folder = tmp_path / "cat"
    path = user_machine(folder, weight="heavy")
    r = invoke("vehicles", "--catalog", str(folder))
    assert r.exit_code == 2
    assert str(path) in r.output and "vehicle.weight" in r.output
    r = invoke("run", str(preset_scenario(tmp_path, "my-skidder")), "--catalog", str(folder))
    assert r.exit_code == 2 and "vehicle.weight" in r.output


def test_unknown_preset(tmp_path: Path) -> None:
    r = invoke("run", str(preset_scenario(tmp_path, "no-such-machine")))
    assert r.exit_code == 2 and "vehicle.preset = 'no-such-machine'" in r.output


# ------------------------------------------------------------------ csv and xlsx
def test_csv_numbers_full_precision() -> None:
    r = invoke("run", str(CASES / "cable_skidder_us.toml"), "--format", "csv")
    assert r.exit_code == 0
    rows = list(csv.reader(io.StringIO(r.output)))
    winch = next(row for row in rows if row and row[0] == "Winch tension")
    assert float(winch[2]) == pytest.approx(4654.8041404122, rel=1e-10)
    turn = next(row for row in rows if row and row[0] == "Turn time")
    assert float(turn[2]) == pytest.approx(16.1351535408, rel=1e-10)


def test_xlsx_single_trail(tmp_path: Path) -> None:
    out = tmp_path / "book.xlsx"
    r = invoke("run", str(CASES / "cable_skidder_us.toml"), "-o", str(out))
    assert r.exit_code == 0, r.output
    wb = openpyxl.load_workbook(out)
    assert wb.sheetnames == ["Inputs", "Segments", "Profile", "Production", "Rut depth"]
    seg = wb["Segments"]
    header = [c.value for c in seg[1]]
    assert header == ["Quantity", "Unit", "Segment 1", "Segment 2", "Segment 3"]
    rows = {row[0]: row for row in seg.iter_rows(min_row=2, values_only=True) if row[0]}
    assert rows["Winch tension"][1] == "lb"
    assert isinstance(rows["Winch tension"][2], float)
    assert rows["Winch tension"][2] == pytest.approx(4654.8041404122, rel=1e-10)
    prod = {row[1]: row[2] for row in wb["Production"].iter_rows(min_row=2, values_only=True)}
    assert prod["MBF/hr"] == pytest.approx(2.2311532338, rel=1e-9)
    rut = list(wb["Rut depth"].iter_rows(min_row=2, max_row=4, values_only=True))
    assert rut[1][:3] == (2, 500, True)
    assert wb["Profile"]._charts and wb["Rut depth"]._charts  # native Excel charts
    inputs = {
        (r[3], r[4]): (r[1], r[2]) for r in wb["Inputs"].iter_rows(min_row=5, values_only=True)
    }
    assert inputs[("vehicle", "weight")] == (22000.0, "lb")
    assert inputs[("segment[2]", "cone_index")] == (100.0, "psi")


def test_xlsx_inputs_are_labelled_as_on_the_page(tmp_path: Path) -> None:
    # 21.14: the Inputs sheet named fields by their paths (vehicle / weight); now the
    # page's label, the value and its unit, then the table and key of the file
    out = tmp_path / "book.xlsx"
    for name in ("cable_skidder_us.toml", "tracked_small_fine_single.toml"):
        r = invoke("run", str(CASES / name), "-o", str(out))
        assert r.exit_code == 0, r.output
        ws = openpyxl.load_workbook(out)["Inputs"]
        assert [c.value for c in ws[4]] == ["Field", "Value", "Unit", "Table", "Key"]
        rows = {r[0]: r[1:3] for r in ws.iter_rows(min_row=5, values_only=True)}
        raw = load_toml(CASES / name)
        weight = raw["vehicle"]["weight"]
        assert rows["Empty machine weight"] == (weight, "lb")
        assert rows["Turn weight (logs of one turn)"] == (raw["operation"]["turn_weight"], "lb")
        cone = raw["segment"][0]["cone_index"]
        assert rows["Segment 1: Cone index"] == (cone, "psi")
        assert rows["Segment 1: Distance"] == (raw["segment"][0]["distance"], "ft")
        if "gears" in raw["vehicle"]:
            pull = raw["vehicle"]["gears"][0]["drawbar_pull"]
            assert rows["Gear 1: Drawbar pull"] == (pull, "lb")
            assert rows["Track length on the ground"][1] == "in"
        else:
            assert rows["Tire diameter"] == (raw["vehicle"]["tires"]["diameter"], "in")
        assert not any(k and "." in k and " " not in k for k in rows)  # no bare paths


def test_xlsx_inputs_carry_the_model_and_max_load_tables(tmp_path: Path) -> None:
    # the workbook records the choices that made its numbers: [model] and [max_load]
    ext = CASES / "ext"
    out = tmp_path / "book.xlsx"
    files = ["traction_brixius_immobile_forwarder_us.toml", "maxload_rear_brakes_skidder_si.toml"]
    invoke("run", *(str(ext / f) for f in files), "-o", str(out))
    wb = openpyxl.load_workbook(out)
    brixius, maxload = (
        {(r[3], r[4]): (r[1], r[2]) for r in wb[name].iter_rows(min_row=5, values_only=True)}
        for name in ("T1 Inputs", "T2 Inputs")
    )
    assert brixius[("model", "traction")] == ("brixius", None)  # no unit
    assert brixius[("model", "log")] == ("whole_tree", None)
    assert not any(section == "max_load" for section, _ in brixius)
    assert maxload[("max_load", "max_slip")] == (0.55, None)
    assert ("model", "traction") not in maxload  # no [model] table: the defaults, not listed


def test_xlsx_many_trails_summary(tmp_path: Path) -> None:
    out = tmp_path / "unit.xlsx"
    files = [
        CASES / "cable_skidder_us.toml",
        CASES / "forwarder_us.toml",
        CASES / "err_cable_load_exceeds_us.toml",
    ]
    r = invoke("run", *map(str, files), "-o", str(out))
    assert r.exit_code == 1  # the third trail stops on an error; the book is still written
    wb = openpyxl.load_workbook(out)
    summary = list(wb["Summary"].iter_rows(values_only=True))
    assert summary[0][:4] == ("Trail", "Source", "Machine", "Trail length (ft)")
    cable, forwarder, failed = summary[1:4]
    # trail length 300 + 500 + 200 = 1000 ft; fewest round trips: no segment reaches its
    # limit in 500 (a bound, written "> 500", never the number 500); the forwarder: 52
    assert cable[3] == 1000 and cable[4] == pytest.approx(16.1351535408, rel=1e-9)
    assert cable[9] == "> 500" and forwarder[9] == 52  # forwarder case, segment 1
    assert forwarder[5] == pytest.approx(2.3551471707, rel=1e-9)
    assert failed[4] is None and failed[10] is False
    assert "T3 Segments" in wb.sheetnames


def test_xlsx_needs_output_file() -> None:
    r = invoke("run", str(CASES / "cable_skidder_us.toml"), "--format", "xlsx")
    assert r.exit_code == 2 and "-o FILE.xlsx" in r.output


# ------------------------------------------------------------------ plots
@pytest.mark.parametrize("suffix", [".png", ".svg", ".pdf"])
def test_plot_files(tmp_path: Path, suffix: str) -> None:
    out = tmp_path / f"plot{suffix}"
    r = invoke("run", str(EXAMPLES / "forwarder.toml"), "--plot", str(out))
    assert r.exit_code == 0, r.output
    head = out.read_bytes()[:8]
    assert {
        ".png": head.startswith(b"\x89PNG"),
        ".svg": b"<?xml" in head,
        ".pdf": head.startswith(b"%PDF"),
    }[suffix]


def test_plot_refuses_other_formats(tmp_path: Path) -> None:
    r = invoke("run", str(EXAMPLES / "forwarder.toml"), "--plot", str(tmp_path / "p.gif"))
    assert r.exit_code == 2


# ------------------------------------------------------------------ sale units
def write_unit(tmp_path: Path) -> Path:
    for name in ("cable_skidder_us.toml", "forwarder_us.toml"):
        shutil.copy(CASES / name, tmp_path / name)
    inline = load_toml(CASES / "cable_skidder_us.toml")
    unit = {
        "title": "North unit",
        "volume_unit": "mbf",
        "trail": [
            {"name": "cable", "scenario": "cable_skidder_us.toml", "volume": 120},
            {"name": "forwarder", "scenario": "forwarder_us.toml", "volume": 80},
            {"name": "inline cable", "inline": inline, "volume": 100},
        ],
    }
    p = tmp_path / "unit.json"
    p.write_text(json.dumps(unit))
    return p


def test_unit_volume_weighted(tmp_path: Path) -> None:
    r = invoke("unit", str(write_unit(tmp_path)), "--format", "json")
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    # hours = volume / MBF/hr: 120/2.2311532338 + 80/2.3551471707 + 100/2.2311532338
    hours = 120 / 2.2311532338 + 80 / 2.3551471707 + 100 / 2.2311532338
    assert data["total_hours"] == pytest.approx(hours, rel=1e-9)
    assert data["production_per_hour"] == pytest.approx(300 / hours, rel=1e-9)
    # cost = hours × $/hr (95 for the skidders, 150 for the forwarder) over 300 MBF
    cost = (220 / 2.2311532338) * 95 + (80 / 2.3551471707) * 150
    assert data["cost_per_unit"] == pytest.approx(cost / 300, rel=1e-9)
    # not the arithmetic mean of the trails' costs per MBF
    assert data["cost_per_unit"] != pytest.approx((42.5788773992 + 63.6902873268) / 2, rel=1e-3)


def test_an_si_unit_counts_its_volume_in_m3(tmp_path: Path) -> None:
    """``units = "si"`` without ``volume_unit``: the volumes are m³ and the production per
    m³ comes from the CCF figure (the cases give weight_per_ccf, not weight_per_m3):
    4.4623064677 CCF/hr (twice the 2.2311532338 MBF/hr at 2 CCF per MBF of weight) ×
    2.8316846592 m³/CCF = 12.6358 m³/hr for the cable skidder."""
    path = write_unit(tmp_path)
    unit = json.loads(path.read_text())
    del unit["volume_unit"]
    unit["units"] = "si"
    path.write_text(json.dumps(unit))
    r = invoke("unit", str(path), "--format", "json")
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    assert data["volume_unit"] == "m3"
    cable = 2 * 2.2311532338 * 2.8316846592  # m³/hr
    forwarder = 2 * 2.3551471707 * 2.8316846592
    hours = 220 / cable + 80 / forwarder
    assert data["total_hours"] == pytest.approx(hours, rel=1e-9)
    table = invoke("unit", str(path), env={"COLUMNS": "120"})
    assert "Volume (m³)" in table.output and "$/m³" in table.output
    assert "MBF" not in table.output


def test_unit_xlsx(tmp_path: Path) -> None:
    out = tmp_path / "sale.xlsx"
    r = invoke("unit", str(write_unit(tmp_path)), "-o", str(out))
    assert r.exit_code == 0, r.output
    wb = openpyxl.load_workbook(out)
    rows = list(wb["Sale unit"].iter_rows(min_row=4, values_only=True))
    assert [row[0] for row in rows] == [
        "cable",
        "forwarder",
        "inline cable",
        "Unit (volume-weighted)",
    ]
    assert rows[3][1] == 300
    assert rows[0][2] == pytest.approx(2.2311532338, rel=1e-9)


def test_unit_file_errors(tmp_path: Path) -> None:
    p = tmp_path / "bad.toml"
    p.write_text('[[trail]]\nscenario = "missing.toml"\nvolume = -3\n')
    r = invoke("unit", str(p))
    assert r.exit_code == 2 and "trail[1].volume = -3" in r.output


def test_a_scenario_given_as_a_sale_unit_and_misspelt_unit_fields(tmp_path: Path) -> None:
    """A scenario is told from a sale unit in one line; a misspelt field of a unit file
    gets the unit's own names (it got the scenario's: "unknown field 'vehicle'; did you
    mean 'vehicle'?")."""
    r = invoke("unit", str(EXAMPLES / "cable_skidder.toml"))
    assert r.exit_code == 2
    lines = r.output.strip().splitlines()
    assert lines[0].endswith("cable_skidder.toml: invalid sale unit (1 problem)")
    assert lines[1].startswith("  - trail: required field is missing; this file is a scenario")
    p = tmp_path / "typo.toml"
    p.write_text('volum_unit = "mbf"\n[[trail]]\nscenario = "a.toml"\nvolume = 1\nnam = "x"\n')
    out = invoke("unit", str(p)).output
    assert "invalid sale unit (2 problems)" in out
    assert (
        "trail[1].nam: unknown field 'nam'; did you mean 'name'? "
        "(allowed: inline, name, scenario, volume)"
    ) in out
    assert "did you mean 'volume_unit'? (allowed: title, trail, units, volume_unit)" in out


# ------------------------------------------------------------------ comparisons
def test_compare_marks_best(tmp_path: Path) -> None:
    names = sorted(n for n, m in load_catalogue().items() if m.kind == "rubber_tired_skidder")[:3]
    args = ["compare", str(EXAMPLES / "cable_skidder.toml")]
    for n in names:
        args += ["--preset", n]
    r = invoke(*args, "--format", "json")
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    assert data["machines"] == names
    turn = next(row for row in data["rows"] if row["quantity"] == "Turn time")
    fastest = min(range(3), key=lambda i: turn["values"][i])
    assert turn["best"] == [names[fastest]]
    prod = next(row for row in data["rows"] if row["unit"] == "MBF/hr")
    assert prod["best"] == [names[max(range(3), key=lambda i: prod["values"][i])]]
    table = invoke(*args)
    assert table.exit_code == 0 and "*" in table.output


def test_compare_needs_two_machines() -> None:
    r = invoke("compare", str(EXAMPLES / "cable_skidder.toml"), "--preset", "x")
    assert r.exit_code == 2


def test_xlsx_marks_a_rut_limit_before_the_required_trips(tmp_path: Path) -> None:
    data = load_toml(EXAMPLES / "cable_skidder.toml")
    data["segment"][1]["max_rut_depth"] = 1
    data["operation"]["required_trips"] = 200
    p = tmp_path / "short.json"
    p.write_text(json.dumps(data))
    out = tmp_path / "short.xlsx"
    assert invoke("run", str(p), "-o", str(out)).exit_code == 0
    ws = openpyxl.load_workbook(out)["Rut depth"]
    rows = list(ws.iter_rows(min_row=1, max_row=4, values_only=True))
    assert rows[0][4] == "Limit before the required round trips"
    assert [r[4] for r in rows[1:]] == [False, True, False]
    assert ws.cell(3, 2).font.color.rgb.endswith("C01C28")  # segment 2 in red
    table = invoke("run", str(p))
    assert "rut_limit_before_required_trips" in table.output


def test_a_warning_repeated_on_many_segments_is_shown_five_times_then_in_one_line(
    tmp_path: Path,
) -> None:
    # the forwarder example's third segment (cone index 300 psi) is outside the rut
    # model's 80-240 psi: repeated 12 times, the trail warns on segments 3, 6, ..., 36
    data = load_toml(EXAMPLES / "forwarder.toml")
    data["segment"] = [dict(data["segment"][i % 3]) for i in range(36)]
    path = tmp_path / "long.toml"
    import tomli_w

    path.write_bytes(tomli_w.dumps(data).encode())
    table = CliRunner().invoke(app, ["run", str(path)]).stdout
    full = [line for line in table.splitlines() if "[rut_cone_index_out_of_range] Rut" in line]
    assert [line.split("segment ")[1].split(":")[0] for line in full] == ["3", "6", "9", "12", "15"]
    assert (
        "WARNING [rut_cone_index_out_of_range] the same warning on 7 more segments: "
        "18, 21, 24, 27, 30, 33, 36 (every one is in the JSON and CSV outputs)"
    ) in " ".join(table.split())
    out = json.loads(CliRunner().invoke(app, ["run", str(path), "--format", "json"]).stdout)
    codes = [d["segment"] for d in out["diagnostics"] if d["code"] == "rut_cone_index_out_of_range"]
    assert codes == list(range(3, 37, 3))  # the JSON keeps all twelve


def test_loads_rounded_to_tens_read_as_pythons_round() -> None:
    # The grid's loads are rounded to tens on the array (NumPy's round, checked exactly
    # against half a step) and must read as format(round(v, -1), ",.0f"): ties go to the
    # even ten (25 -> 20, 35 -> 40, -25 -> -20), a value a hair off a tie goes to its
    # side, -3 gives "-0" (a negative zero), and large or odd values take Python's way.
    import math
    import random
    from itertools import repeat

    from skidpc.report import fmt_all

    ties = [k * 10 + 5.0 for k in range(-300, 300)]
    near = [math.nextafter(v, side) for v in ties for side in (math.inf, -math.inf)]
    rng = random.Random(7)
    spread = [rng.uniform(-1e6, 1e6) for _ in range(20_000)]
    odd = [-0.0, 0.0, -3.0, 3.0, 4.999999999, 5.0, -5.0, 1e15, 2.0**53, 13_556.0, 16_348.6]
    for decimals in (-1, -2):
        for values in (ties, near, spread, odd):
            expected = list(map(format, map(round, values, repeat(decimals)), repeat(",.0f")))
            assert fmt_all(values, decimals) == expected
    assert fmt_all([25.0, 35.0, -25.0, -3.0, 13_556.0], -1) == ["20", "40", "-20", "-0", "13,560"]
