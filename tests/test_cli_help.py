"""The command line's help and small behaviours (issue 22, item 13): flags shown as
flags, brackets in help texts shown as written, ``unit --format`` lists what it
accepts, ``profile --into`` retitles the scenario, ``serve --open`` says when no browser
opened, and the catalogue listing fits 120 columns."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path
from typing import Any

import pytest
from typer.main import get_command
from typer.testing import CliRunner

from skidpc.cli import COMMANDS, app
from skidpc.cli.common import escape_markup

from .conftest import EXAMPLES

runner = CliRunner()


def help_of(*command: str) -> str:
    result = runner.invoke(app, [*command, "--help"], env={"COLUMNS": "300"})
    assert result.exit_code == 0, result.output
    return result.output


def every_command() -> list[tuple[str, ...]]:
    return [(), *((name,) for name in COMMANDS), ("vehicles",), ("vehicles", "show")]


def _params(*command: str) -> tuple[Any, Any]:
    group = get_command(app)
    cmd: Any = group
    for name in command:
        cmd = cmd.commands[name]
    return group, cmd


@pytest.mark.parametrize("command", every_command(), ids=lambda c: " ".join(c) or "skidpc")
def test_flags_are_shown_as_flags(command: tuple[str, ...]) -> None:
    text = help_of(*command)
    assert "<bool>" not in text
    assert re.search(r"--help\s+Show this message", text), text


def test_a_flag_keeps_its_help_and_an_option_its_type() -> None:
    text = help_of("validate")
    assert re.search(r"--strict\s+Exit 1 when a file has a warning", text)
    assert "<list[Path]>" in text  # --catalog takes a value
    assert re.search(r"--open\s+Open the page", help_of("serve"))


@pytest.mark.parametrize("command", every_command(), ids=lambda c: " ".join(c) or "skidpc")
def test_brackets_in_help_texts_are_shown(command: tuple[str, ...]) -> None:
    # rich reads [max_load] or [vehicle] as a markup tag and drops it unless escaped
    _, cmd = _params(*command)
    texts = [cmd.help or "", *(getattr(p, "help", None) or "" for p in cmd.params)]
    shown = " ".join(help_of(*command).split())
    for text in texts:
        plain = text.replace("\\[", "[")
        for token in re.findall(r"\[[a-z#/@][^\[\]\s]*\]", plain):
            assert token in shown, (command, token)


@pytest.mark.parametrize("group", [(), ("vehicles",)], ids=["skidpc", "vehicles"])
def test_the_list_of_commands_gives_each_one_line_of_help(group: tuple[str, ...]) -> None:
    """On a wide terminal each command's first paragraph is one line of the list (typer
    kept the docstrings' line breaks, which made ragged lines at any width)."""
    _, cmd = _params(*group)
    result = runner.invoke(app, [*group, "--help"], env={"COLUMNS": "2000"})
    lines = result.output.splitlines()
    for name, sub in cmd.commands.items():
        first = " ".join((sub.help or "").split("\n\n")[0].split())  # escaped already
        shown = [ln for ln in lines if re.match(rf"│ {re.escape(name)}\s", ln)]
        assert len(shown) == 1, (name, shown)
        assert first.replace("\\[", "[") in shown[0], (name, first)


def test_the_texts_named_in_the_issue() -> None:
    assert "[max_load] limits" in " ".join(help_of("maxload").split())
    assert "as a scenario [vehicle] table" in help_of("vehicles", "show")
    assert "as a scenario [vehicle] table" in help_of("vehicles")  # the commands' list
    assert escape_markup("a [b] c") == "a \\[b] c"
    assert escape_markup("[::1] and [1, 2]") == "[::1] and [1, 2]"  # not tags: kept


def test_unit_format_lists_only_what_it_accepts(tmp_path: Path) -> None:
    _, cmd = _params("unit")
    (fmt,) = [p for p in cmd.params if "--format" in p.opts]
    choices = list(fmt.type_descriptor.choices)
    assert "<" + "|".join(choices) + ">" in help_of("unit")
    unit = EXAMPLES / "sale_unit" / "north_unit.toml"
    for choice in choices:
        out = tmp_path / f"unit.{'txt' if choice == 'table' else choice}"
        result = runner.invoke(app, ["unit", str(unit), "--format", choice, "-o", str(out)])
        assert result.exit_code == 0, (choice, result.output)
        assert out.stat().st_size > 0
    refused = runner.invoke(app, ["unit", str(unit), "--format", "markdown"])
    assert refused.exit_code == 2


def test_profile_into_gives_the_scenario_the_new_trails_title(tmp_path: Path) -> None:
    pytest.importorskip("gpxpy")
    out = tmp_path / "gps_trail.toml"
    into = EXAMPLES / "cable_skidder.toml"
    result = runner.invoke(
        app,
        [
            "profile",
            "--gpx",
            str(EXAMPLES / "terrain" / "skid_trail.gpx"),
            "--segment-length",
            "300",
            "--cone-index",
            "150",
            "--max-rut-depth",
            "6",
            "--into",
            str(into),
            "-o",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    data = tomllib.loads(out.read_text())
    old = tomllib.loads(into.read_text())["title"]
    assert data["title"] == (
        "Trail from skid_trail.gpx, 7 segments, 1,973 ft, the machine and load of "
        "cable_skidder.toml"
    )
    assert f"whose title was: {old}" in out.read_text()  # kept in a comment
    # the old title's "downhill skid trail, three segments" no longer contradicts the trail
    run = runner.invoke(app, ["run", str(out), "--format", "json"])
    assert "profile_looks_reversed" not in run.output


def test_serve_open_says_when_no_browser_opened(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import webbrowser

    from skidpc.cli.serve import open_page

    monkeypatch.setattr(webbrowser, "open", lambda url: False)
    assert open_page("http://127.0.0.1:8765/") is False
    err = capsys.readouterr().err
    assert "no browser opened" in err and "http://127.0.0.1:8765/" in err

    def broken(url: str) -> bool:
        raise webbrowser.Error("could not locate runnable browser")

    monkeypatch.setattr(webbrowser, "open", broken)
    assert open_page("http://127.0.0.1:8765/") is False
    assert "no browser opened" in capsys.readouterr().err
    monkeypatch.setattr(webbrowser, "open", lambda url: True)
    assert open_page("http://127.0.0.1:8765/") is True
    assert capsys.readouterr().err == ""


def test_the_catalogue_listing_fits_120_columns() -> None:
    from rich.console import Console

    from skidpc.catalogue import load_catalogue
    from skidpc.cli.vehicles import _catalogue_table

    machines = load_catalogue()
    console = Console(width=120, record=True, color_system=None)
    console.print(_catalogue_table(machines))
    lines = console.export_text().splitlines()
    assert max(len(line.rstrip()) for line in lines) <= 120
    rows = [line for line in lines if line.startswith("│")]
    assert len(rows) == len(machines)  # one line a machine: nothing wrapped
    assert lines[-1].strip() == "Sources and estimates, field by field: skidpc vehicles show NAME"
    # the sources are in vehicles show
    name = sorted(machines)[0]
    shown = runner.invoke(app, ["vehicles", "show", name])
    assert f"# source: {machines[name].source}" in shown.output
