"""``-o x.csv`` and ``-o x.json`` write that format; a name that contradicts --format is
refused (issue 22, item 8)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from skidpc.cli import app

from .conftest import EXAMPLES

runner = CliRunner()
CABLE = str(EXAMPLES / "cable_skidder.toml")
UNCERTAIN = str(EXAMPLES / "uncertain" / "cable_skidder_uncertain.toml")


def test_run_writes_the_format_its_file_names(tmp_path: Path) -> None:
    csv, js = tmp_path / "x.csv", tmp_path / "x.json"
    assert runner.invoke(app, ["run", CABLE, "-o", str(csv)]).exit_code == 0
    assert csv.read_text().startswith("scenario,")
    assert "┃" not in csv.read_text() and "│" not in csv.read_text()
    assert runner.invoke(app, ["run", CABLE, "-o", str(js)]).exit_code == 0
    assert json.loads(js.read_text())["summary"]["turn_weight"] == 8000.0


def test_mc_writes_json_for_a_json_name(tmp_path: Path) -> None:
    out = tmp_path / "mc.json"
    r = runner.invoke(app, ["mc", UNCERTAIN, "--draws", "50", "--seed", "1", "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert "mc" in json.loads(out.read_text())


@pytest.mark.parametrize(
    ("args", "name"),
    [
        (["run", CABLE, "--format", "json"], "x.csv"),
        (["mc", UNCERTAIN, "--format", "json"], "x.xlsx"),
    ],
)
def test_a_name_that_contradicts_the_format_is_refused(
    tmp_path: Path, args: list[str], name: str
) -> None:
    out = tmp_path / name
    r = runner.invoke(app, [*args, "-o", str(out)])
    assert r.exit_code == 2
    assert "but --format is json" in r.output
    assert not out.exists()


def test_a_format_the_command_cannot_write_is_refused(tmp_path: Path) -> None:
    r = runner.invoke(app, ["mc", UNCERTAIN, "--draws", "50", "-o", str(tmp_path / "x.csv")])
    assert r.exit_code == 2 and "not csv" in r.output


COMPARE = [
    "compare",
    CABLE,
    "--preset",
    "cable-skidder-jd-640-class",
    "--preset",
    "grapple-skidder-cat-535b-class",
]
UNIT = str(EXAMPLES / "sale_unit" / "north_unit.toml")


@pytest.mark.parametrize(
    ("args", "first"),
    [
        (["maxload", CABLE], "segment,turn_weight_lb,binding"),
        (["rut", CABLE], "round_trip,segment_1_rut_in"),
        (COMPARE, "quantity,unit,cable-skidder-jd-640-class"),
        (["unit", UNIT], "name,ok,volume_mbf"),
        (["sensitivity", UNCERTAIN, "--method", "oat"], "input,low,high"),
    ],
    ids=lambda a: a[0] if isinstance(a, list) else "",
)
def test_every_command_writes_the_csv_and_json_its_file_names(
    tmp_path: Path, args: list[str], first: str
) -> None:
    csv, js = tmp_path / "x.csv", tmp_path / "x.json"
    r = runner.invoke(app, [*args, "-o", str(csv)])
    assert r.exit_code == 0, r.output
    assert csv.read_text().startswith(first)
    assert "┃" not in csv.read_text()
    assert r.output.count(f"wrote {csv}") == 1
    r = runner.invoke(app, [*args, "-o", str(js)])
    assert r.exit_code == 0, r.output
    json.loads(js.read_text())
    assert r.output.count(f"wrote {js}") == 1


@pytest.mark.parametrize(
    "args", [["maxload", CABLE], ["rut", CABLE], COMPARE, ["unit", UNIT]], ids=lambda a: a[0]
)
def test_a_csv_name_with_format_json_is_refused_by_every_command(
    tmp_path: Path, args: list[str]
) -> None:
    out = tmp_path / "x.csv"
    r = runner.invoke(app, [*args, "--format", "json", "-o", str(out)])
    assert r.exit_code == 2 and "but --format is json" in r.output
    assert not out.exists()


@pytest.mark.parametrize(
    "args",
    [
        ["run", CABLE],
        ["run", CABLE, "--format", "json"],
        ["unit", UNIT, "--format", "xlsx"],
        ["mc", UNCERTAIN, "--draws", "20", "--format", "xlsx"],
        ["surfaces"],
        ["new", "--kind", "forwarder"],
        ["tires"],
    ],
    ids=lambda a: " ".join(a[:1] + a[2:]),
)
def test_o_prints_one_wrote_line(tmp_path: Path, args: list[str]) -> None:
    out = tmp_path / ("x.xlsx" if "xlsx" in args else "x.txt")
    r = runner.invoke(app, [*args, "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert out.is_file()
    assert r.output.count("wrote ") == 1 and f"wrote {out}" in r.output


def test_more_than_500_trips_is_told_from_500_in_the_csv(tmp_path: Path) -> None:
    r = runner.invoke(app, ["run", CABLE, "--format", "csv"])
    rows = [line.split(",") for line in r.output.splitlines()]
    header = next(i for i, row in enumerate(rows) if row[0] == "segment")
    assert rows[header][2] == "limit not reached in 500"
    assert rows[header + 1][1:3] == ["500", "True"]  # more than 500, not exactly 500
    out = tmp_path / "c.csv"
    assert runner.invoke(app, [*COMPARE, "-o", str(out)]).exit_code == 0
    trips = [row for row in out.read_text().splitlines() if row.startswith("Fewest round trips")]
    assert trips == ["Fewest round trips to rut limit,trips,>500,>500,"]


def test_sensitivity_quantity_and_the_old_spelling(tmp_path: Path) -> None:
    base = ["sensitivity", UNCERTAIN, "--method", "oat", "--format", "json"]
    new = runner.invoke(app, [*base, "--quantity", "cost_per_mbf"])
    assert new.exit_code == 0, new.output
    old = runner.invoke(app, [*base, "--output", "cost_per_mbf"])
    assert old.exit_code == 0, old.output
    assert "deprecated, write --quantity cost_per_mbf" in old.output
    assert not Path("cost_per_mbf").exists()
    out = tmp_path / "s.json"
    assert runner.invoke(app, [*base, "--output", str(out)]).exit_code == 0
    assert json.loads(out.read_text())["sensitivity"]["output"] == "production_mbf_per_hour"


#: A title rich would read as markup (an unknown closing tag made ``skidpc run`` fail with
#: a traceback) and as an emoji code.
ODD_TITLE = "Unit 7 [north] [/x] :smile: [bold]b[/bold]"


def _words(text: str) -> str:
    return " ".join(text.split())  # a title wider than its table wraps at spaces


@pytest.mark.parametrize("command", ["run", "rut"])
def test_a_title_and_a_file_name_print_as_written(
    tmp_path: Path, command: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The grid is headed by the title (the file name without one); the rut-curve table
    by the file name."""
    monkeypatch.chdir(tmp_path)
    text = Path(CABLE).read_text()
    Path("titled.toml").write_text(text.replace('title = "', f'title = "{ODD_TITLE} — ', 1))
    odd_name = "trail [b] :smile:.toml"
    Path(odd_name).write_text("\n".join(ln for ln in text.splitlines() if ln[:5] != "title"))
    cases = [(odd_name, odd_name)] + ([("titled.toml", ODD_TITLE)] if command == "run" else [])
    for name, shown in cases:
        r = runner.invoke(app, [command, name, "--format", "table", "-o", "out.txt"])
        assert r.exit_code == 0, r.output
        assert _words(shown) in _words(Path("out.txt").read_text())
        r = runner.invoke(app, [command, name, "--format", "table"])
        assert r.exit_code == 0 and _words(shown) in _words(r.output)
