"""The command line's files (issue 15, item 7): one clear line and exit 2 for an input or
an output that cannot be used; ``-o`` never overwrites the input scenario."""

from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from skidpc.cli import app

from .conftest import EXAMPLES

runner = CliRunner()


def invoke(*args: str | Path) -> Any:
    return runner.invoke(app, [str(a) for a in args])


def one_line_refusal(result: Any, *fragments: str) -> str:
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1, result.output
    for fragment in fragments:
        assert fragment in lines[0], lines[0]
    return lines[0]


@pytest.fixture
def scenario(tmp_path: Path) -> Path:
    path = tmp_path / "trail.toml"
    shutil.copy(EXAMPLES / "cable_skidder.toml", path)
    return path


@pytest.mark.parametrize("fmt", ["table", "json", "csv"])
def test_output_onto_the_input_refused(scenario: Path, fmt: str) -> None:
    before = scenario.read_bytes()
    result = invoke("run", scenario, "--format", fmt, "-o", scenario)
    one_line_refusal(result, "refusing to overwrite", "trail.toml")
    assert scenario.read_bytes() == before


def test_output_onto_the_input_by_another_name_refused(scenario: Path) -> None:
    before = scenario.read_bytes()
    other = scenario.parent / "sub" / ".." / scenario.name
    (scenario.parent / "sub").mkdir()
    one_line_refusal(invoke("run", scenario, "-o", other), "refusing to overwrite")
    link = scenario.parent / "link.toml"
    os.symlink(scenario, link)
    one_line_refusal(invoke("run", scenario, "--format", "json", "-o", link), "overwrite")
    assert scenario.read_bytes() == before


def test_plot_onto_the_input_refused(tmp_path: Path, scenario: Path) -> None:
    png = tmp_path / "trail.png"
    shutil.copy(scenario, png)
    before = png.read_bytes()
    one_line_refusal(invoke("run", png, "--plot", png), "--plot", "overwrite")
    assert png.read_bytes() == before


def test_output_in_a_missing_folder(scenario: Path, tmp_path: Path) -> None:
    out = tmp_path / "nowhere" / "out.json"
    one_line_refusal(
        invoke("run", scenario, "--format", "json", "-o", out), "does not exist", "nowhere"
    )
    assert not out.parent.exists()


def test_output_is_a_folder(scenario: Path, tmp_path: Path) -> None:
    one_line_refusal(invoke("run", scenario, "-o", tmp_path), "is a folder")


@pytest.mark.parametrize("command", ["run", "validate", "rut", "maxload"])
def test_a_folder_as_input(tmp_path: Path, command: str) -> None:
    one_line_refusal(invoke(command, tmp_path), "is a folder")


@pytest.mark.parametrize("command", ["run", "validate", "rut", "maxload"])
def test_an_empty_file(tmp_path: Path, command: str) -> None:
    empty = tmp_path / "empty.toml"
    empty.write_bytes(b"")
    one_line_refusal(invoke(command, empty), "is empty")
    blank = tmp_path / "blank.json"
    blank.write_text("  \n\n")
    one_line_refusal(invoke(command, blank), "is empty")


@pytest.mark.parametrize("command", ["run", "validate"])
def test_a_binary_file(tmp_path: Path, command: str) -> None:
    binary = tmp_path / "data.toml"
    binary.write_bytes(bytes(range(256)) * 4)
    one_line_refusal(invoke(command, binary), "binary")
    latin = tmp_path / "latin.toml"
    latin.write_bytes('title = "Sägewerk"\n'.encode("latin-1"))
    one_line_refusal(invoke(command, latin), "not UTF-8")


def test_an_unreadable_file(scenario: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    scenario.chmod(0)
    try:
        if os.access(scenario, os.R_OK):  # root reads anything: refuse the read instead
            real_open = Path.open

            def refuse(self: Path, *args: Any, **kwargs: Any) -> Any:
                if self == scenario:
                    raise PermissionError(13, "Permission denied")
                return real_open(self, *args, **kwargs)

            monkeypatch.setattr(Path, "open", refuse)
        one_line_refusal(invoke("run", scenario), "cannot be read", "Permission denied")
    finally:
        scenario.chmod(0o644)


def test_a_missing_file(tmp_path: Path) -> None:
    one_line_refusal(invoke("validate", tmp_path / "nope.toml"), "no such file")


def test_one_line_per_bad_file(tmp_path: Path, scenario: Path) -> None:
    empty = tmp_path / "e.toml"
    empty.touch()
    result = invoke("validate", scenario, empty, tmp_path)
    assert result.exit_code == 2
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 2 and "is empty" in lines[0] and "is a folder" in lines[1]


def test_a_good_output_is_written(scenario: Path, tmp_path: Path) -> None:
    out = tmp_path / "out.json"
    result = invoke("run", scenario, "--format", "json", "-o", out)
    assert result.exit_code == 0, result.output
    assert out.read_text().startswith("{")


def test_compare_checks_its_trail_file(tmp_path: Path) -> None:
    empty = tmp_path / "empty.toml"
    empty.write_bytes(b"")
    presets = ("--preset", "cable-skidder-cat-518-class", "--preset", "forwarder-jd-1110g-class")
    one_line_refusal(invoke("compare", empty, *presets), "empty.toml", "is empty")


def test_batch_output_onto_its_table_refused(tmp_path: Path, scenario: Path) -> None:
    # (onto the base scenario: a .toml output is already refused as not a results table)
    table = tmp_path / "variants.csv"
    table.write_text("operation.turn_weight\n9000\n")
    before = table.read_bytes()
    result = invoke("batch", table, "--scenario", scenario, "-o", table)
    one_line_refusal(result, "refusing to overwrite", "variants.csv")
    assert table.read_bytes() == before


def test_a_british_table_name_asks_for_the_american_one(tmp_path: Path) -> None:
    # issue 22, item 11: not a distribution message
    from typer.testing import CliRunner

    from skidpc.cli import app

    text = (EXAMPLES / "cable_skidder.toml").read_text()
    bad = tmp_path / "tyres.toml"
    bad.write_text(text.replace("[vehicle.tires]", "[vehicle.tyres]"))
    r = CliRunner().invoke(app, ["validate", str(bad)])
    assert r.exit_code == 2
    assert "vehicle.tyres: unknown table; did you mean 'tires'?" in r.output
    assert "distribution" not in r.output


@pytest.mark.parametrize(
    ("name", "said"),
    [
        (
            "sale_unit/north_unit.toml",
            "trail: this file is a sale unit, not a scenario; 'skidpc unit",
        ),
        ("plan/unit.geojson", "is GeoJSON, an input of skidpc plan, not a scenario"),
        ("batch/variants.csv", "is a table (skidpc batch runs a table of variants"),
        ("terrain/skid_trail.gpx", "is a GPS track (skidpc profile --gpx TRACK --into SCENARIO"),
    ],
)
def test_a_file_of_another_command_is_named_as_such(name: str, said: str) -> None:
    """A sale unit, GeoJSON, a batch table or a GPS track given to ``run``: one problem
    that says what the file is and which command reads it (a sale unit got five lines of
    missing and unknown fields)."""
    for command in ("run", "validate"):
        r = invoke(command, EXAMPLES / name)
        assert r.exit_code == 2
        lines = [ln for ln in r.output.splitlines() if ln.strip()]
        assert lines[0].endswith("invalid scenario (1 problem)") and said in lines[1], lines


def test_a_catalogue_machine_is_named_as_such() -> None:
    from skidpc.catalogue import builtin_files

    r = invoke("run", builtin_files()[0])
    assert r.exit_code == 2
    assert "catalogue: this file is a catalogue machine, not a scenario; a scenario names it" in (
        r.output
    )
