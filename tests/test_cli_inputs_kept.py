"""No command writes onto one of its inputs, nor crashes on a name it cannot look up: the
audit's failures, each refused in one line with exit 2 and the input's bytes unchanged.

The inputs include more than the files on the command line: a sale unit's trail files, the
files plan writes in its folder when one of them is an input, the machine files of the
user's catalogue (``--catalog``, ``$SKIDPC_CATALOG``) and the tire tables of
``$SKIDPC_TIRES``.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from skidpc.catalogue import builtin_files

from .conftest import EXAMPLES
from .test_cli_files import invoke, one_line_refusal

LONG = "x" * 300  # one path component over the 255 bytes of the file system
SHOWN = "x" * 100 + "…"


@pytest.fixture
def scenario(tmp_path: Path) -> Path:
    path = tmp_path / "trail.toml"
    shutil.copy(EXAMPLES / "cable_skidder.toml", path)
    return path


def short_refusal(result: object, *fragments: str) -> str:
    """One line, exit 2, echoing at most 100 characters of the long name."""
    line = one_line_refusal(result, *fragments)
    assert "x" * 101 not in line, line
    return line


# --- 1. names that cannot be looked up -------------------------------------------------
@pytest.mark.parametrize(
    ("command", "option"),
    [("run", "-o"), ("run", "--plot"), ("rut", "-o"), ("maxload", "-o"), ("mc", "-o")],
)
def test_an_output_name_too_long_is_one_line(
    tmp_path: Path, scenario: Path, command: str, option: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    line = short_refusal(invoke(command, scenario, option, LONG), option, SHOWN, "too long")
    assert "(300 characters)" in line
    short_refusal(invoke(command, scenario, option, f"{LONG}/out.csv"), option, "too long")


@pytest.mark.parametrize("command", ["run", "validate", "rut", "maxload"])
def test_an_input_name_too_long_is_one_line(
    tmp_path: Path, command: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    short_refusal(invoke(command, LONG), SHOWN, "too long")


def test_a_loop_of_links_is_one_line(
    tmp_path: Path, scenario: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    os.symlink("loop2", "loop1")
    os.symlink("loop1", "loop2")
    one_line_refusal(invoke("run", scenario, "-o", "loop1"), "-o loop1", "loop of symbolic links")
    one_line_refusal(invoke("run", scenario, "-o", "loop1/out.csv"), "-o loop1/out.csv", "loop")
    one_line_refusal(invoke("validate", "loop1"), "loop1", "loop of symbolic links")


def test_a_batch_scenario_cell_too_long_is_that_row_s_refusal(
    tmp_path: Path, scenario: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("t.csv").write_text(f"scenario,operation.turn_weight\n{LONG},1\ntrail.toml,9000\n")
    result = invoke("batch", "t.csv", "--scenario", scenario, "-o", "o.csv")
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output
    (line,) = [ln for ln in result.output.splitlines() if ln.startswith("row ")]
    assert line.startswith(f"row 1: scenario = '{'x' * 100}'… (300 characters): the name is too")
    assert "2 rows: 1 ok, 1 refused" in result.output
    assert "x" * 101 not in line
    # the table, --scenario or -o named so: one line, exit 2
    short_refusal(invoke("batch", LONG, "--scenario", scenario), SHOWN, "too long")
    short_refusal(invoke("batch", "t.csv", "--scenario", LONG), "--scenario", "too long")
    short_refusal(invoke("batch", "t.csv", "-o", f"{LONG}/o.csv"), "-o", "too long")


# --- 2. a sale unit's trail files ------------------------------------------------------
def test_unit_output_onto_one_of_its_trail_files_refused(tmp_path: Path) -> None:
    (tmp_path / "sub").mkdir()
    unit = tmp_path / "sub" / "north_unit.toml"
    shutil.copy(EXAMPLES / "sale_unit" / "north_unit.toml", unit)  # ../cable_skidder.toml …
    for name in ("cable_skidder.toml", "forwarder.toml"):
        shutil.copy(EXAMPLES / name, tmp_path / name)
    trail = tmp_path / "forwarder.toml"
    before = trail.read_bytes()
    for out in (trail, tmp_path / "sub" / ".." / "forwarder.toml"):
        result = invoke("unit", unit, "-o", out)
        one_line_refusal(result, "-o", "forwarder.toml", "a trail scenario of the sale unit")
    assert trail.read_bytes() == before
    assert invoke("unit", unit, "-o", tmp_path / "unit.csv").exit_code == 0


# --- 3. the files plan writes in its folder --------------------------------------------
def test_plan_refuses_an_input_that_is_one_of_its_outputs(tmp_path: Path) -> None:
    pytest.importorskip("rasterio")
    from skidpc.cli.plan import plan_writes

    for name in ("dem.tif", "unit.geojson"):
        shutil.copy(EXAMPLES / "plan" / name, tmp_path / name)
    out = tmp_path / "out"
    common = ("--landing", "500500,4500035", "--volume", "300", "-o", out)
    sc = EXAMPLES / "cable_skidder.toml"
    first = invoke("plan", sc, "--dem", tmp_path / "dem.tif", "--boundary", tmp_path / "unit.geojson", *common)  # fmt: skip
    assert first.exit_code == 0, first.output
    assert all(plan_writes(p.name) for p in out.iterdir()), sorted(out.iterdir())
    dem, trails = out / "turn_time.tif", out / "trails.geojson"
    kept = {p: p.read_bytes() for p in (dem, trails)}
    result = invoke("plan", sc, "--dem", dem, "--boundary", tmp_path / "unit.geojson", *common)
    one_line_refusal(result, "--dem", "turn_time.tif", "plan writes in -o", "refusing")
    result = invoke("plan", sc, "--dem", tmp_path / "dem.tif", "--boundary", trails, *common)
    one_line_refusal(result, "--boundary", "trails.geojson", "plan writes in -o", "refusing")
    assert {p: p.read_bytes() for p in kept} == kept


# --- 4. the user's catalogue -----------------------------------------------------------
@pytest.fixture
def catalogue(tmp_path: Path) -> Path:
    folder = tmp_path / "cat"
    folder.mkdir()
    shipped = next(p for p in builtin_files() if p.name == "cable-skidder-jd-640-class.toml")
    lines = shipped.read_text(encoding="utf-8").splitlines(keepends=True)
    name = next(i for i, ln in enumerate(lines) if ln.startswith("name = "))
    lines[name] = 'name = "my-machine"\n'
    (folder / "M.toml").write_text("".join(lines), encoding="utf-8")
    return folder


@pytest.fixture
def preset_scenario(tmp_path: Path) -> Path:
    text = (EXAMPLES / "cable_skidder.toml").read_text(encoding="utf-8")
    path = tmp_path / "P.toml"
    path.write_text(text.replace("[vehicle]\n", '[vehicle]\npreset = "my-machine"\n', 1))
    return path


def test_a_catalogue_machine_file_is_not_overwritten(
    catalogue: Path, preset_scenario: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    machine = catalogue / "M.toml"
    before = machine.read_bytes()
    result = invoke("run", preset_scenario, "--catalog", catalogue, "-o", machine)
    one_line_refusal(result, "-o", "M.toml", "machine file of the catalogue (--catalog")
    for command in ("rut", "maxload", "mc", "sensitivity"):
        result = invoke(command, preset_scenario, "--catalog", catalogue, "-o", machine)
        one_line_refusal(result, "-o", "M.toml", "catalogue")
    presets = ("--preset", "my-machine", "--preset", "cable-skidder-jd-640-class")
    result = invoke("compare", EXAMPLES / "cable_skidder.toml", "--catalog", catalogue, *presets, "-o", machine)  # fmt: skip
    one_line_refusal(result, "-o", "M.toml", "catalogue")
    monkeypatch.setenv("SKIDPC_CATALOG", str(catalogue))
    result = invoke("run", preset_scenario, "-o", machine)
    one_line_refusal(result, "-o", "M.toml", "machine file of the catalogue ($SKIDPC_CATALOG)")
    assert machine.read_bytes() == before
    # the scenario runs with the machine, written elsewhere
    assert invoke("run", preset_scenario, "-o", catalogue.parent / "out.csv").exit_code == 0


# --- 5. the user's tire table ----------------------------------------------------------
def test_the_tire_table_of_skidpc_tires_is_not_overwritten(
    tmp_path: Path, scenario: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from importlib import resources

    table = tmp_path / "mytires.toml"
    table.write_bytes(resources.files("skidpc").joinpath("data/tires.toml").read_bytes())
    before = table.read_bytes()
    monkeypatch.setenv("SKIDPC_TIRES", str(table))
    for args in (("tires",), ("run", scenario), ("surfaces",)):
        result = invoke(*args, "-o", table)
        one_line_refusal(result, "-o", "mytires.toml", "tire table of $SKIDPC_TIRES")
    assert table.read_bytes() == before
    assert invoke("tires", "-o", tmp_path / "tires.txt").exit_code == 0


def test_the_command_line_names_the_modules_environment_variables() -> None:
    from skidpc import catalogue, tire_table
    from skidpc.cli.common import CATALOG_ENV_VAR, TIRES_ENV_VAR

    assert (CATALOG_ENV_VAR, TIRES_ENV_VAR) == (catalogue.ENV_VAR, tire_table.ENV_VAR)
