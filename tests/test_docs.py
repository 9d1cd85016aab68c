"""The guide cannot drift (issue 22, item 15).

- A command output shown in the guide is marked ``<!-- output: skidpc ARGS -->`` right
  above its block; the test runs the command (from the repository's root, as the guide
  does, on the bundled examples or ``tests/cases``) and every line of the block must be a
  line of the real output (the warnings logged to stderr while
  loading, stdout, then stderr), in order (a line ``…`` stands for lines
  left out). A block that is the whole output has no ``…``.
- A JSON excerpt is marked ``<!-- json: skidpc ARGS -->`` above a ``json`` block; the
  command prints JSON. The block is a value found in that JSON, at its root or at any
  depth: an object matches one that has its keys (with matching values; other keys
  allowed), ``...`` in an object stands for keys left out, ``{...}`` for any object and
  ``"..."`` for any value; a list matches item by item and must be as long as the real one
  unless it ends in ``...`` (a prefix); a number written with d decimals is the real one
  rounded to d decimals (an integer is the real value exactly); a fragment
  ``"key": value`` is read as the object ``{"key": value}``.
- A Python session (``>>>`` lines and what they print) is run as a doctest of its page,
  from the repository's root (ellipsis and whitespace normalised).
- Outputs that depend on the machine (timings, paths, progress) or on a file the
  repository does not ship are not marked; the page says what they show.
- The guide cites no file that is not in the repository (the project's internal notes
  and specification are not published; the guide's own pages are cited instead).
"""

from __future__ import annotations

import doctest
import json
import logging
import re
import shlex
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from skidpc.cli import app

from .conftest import ROOT

PAGES = sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]
_MARKED = re.compile(r"<!-- output: (?P<command>[^>]+?) -->\n```[a-z]*\n(?P<block>.*?)```", re.S)
_JSON = re.compile(r"<!-- json: (?P<command>[^>]+?) -->\n```json\n(?P<block>.*?)```", re.S)
SKIP = "…"


def marked_blocks() -> list[tuple[str, str, str]]:
    out = []
    for page in PAGES:
        for m in _MARKED.finditer(page.read_text()):
            out.append((page.relative_to(ROOT).as_posix(), m["command"], m["block"]))
    return out


def json_blocks() -> list[tuple[str, str, str]]:
    out = []
    for page in PAGES:
        for m in _JSON.finditer(page.read_text()):
            out.append((page.relative_to(ROOT).as_posix(), m["command"], m["block"]))
    return out


def _invoke(command: str) -> Any:
    words = shlex.split(command)
    assert words[0] == "skidpc"
    return CliRunner().invoke(app, words[1:])


class _Shown(float):
    """A number as the guide writes it: its value and its decimals."""

    decimals: int

    def __new__(cls, text: str) -> _Shown:
        self = super().__new__(cls, text)
        self.decimals = len(text.split(".")[1].split("e")[0]) if "." in text else 0
        return self


_ANY = "\u2063any"  # "..." in the block: any value
_MORE = "\u2063more"  # a trailing ... in a list: a prefix


def parse_excerpt(block: str) -> Any:
    text = block.strip()
    text = re.sub(r"\{\s*\.\.\.\s*\}", "{}", text)
    text = re.sub(r",\s*\.\.\.\s*\}", "}", text)
    text = re.sub(r",\s*\.\.\.\s*\]", f', "{_MORE}"]', text)
    text = text.replace('"..."', f'"{_ANY}"')
    if not text.startswith(("{", "[")):
        text = "{" + text + "}"
    return json.loads(text, parse_float=_Shown)


def matches(shown: Any, real: Any) -> bool:
    if shown == _ANY:
        return True
    if isinstance(shown, dict):
        return isinstance(real, dict) and all(
            k in real and matches(v, real[k]) for k, v in shown.items()
        )
    if isinstance(shown, list):
        if not isinstance(real, list):
            return False
        prefix = bool(shown) and shown[-1] == _MORE
        items = shown[:-1] if prefix else shown
        if len(real) < len(items) or (not prefix and len(real) != len(items)):
            return False
        return all(matches(s, r) for s, r in zip(items, real, strict=False))
    if isinstance(shown, _Shown):
        ok = isinstance(real, (int, float)) and not isinstance(real, bool)
        return ok and abs(real - shown) <= 0.5 * 10.0**-shown.decimals * (1 + 1e-9) + 1e-12
    if isinstance(shown, bool) or shown is None or isinstance(shown, str):
        return shown == real and type(shown) is type(real)
    return isinstance(real, (int, float)) and not isinstance(real, bool) and real == shown


def found_in(shown: Any, real: Any) -> bool:
    if matches(shown, real):
        return True
    values = real.values() if isinstance(real, dict) else real if isinstance(real, list) else ()
    return any(found_in(shown, v) for v in values)


def test_excerpts_match_by_their_rules() -> None:
    shown = parse_excerpt('"a": {"x": 1.25, "l": [1, ...], "o": {...}, "s": "...", ...}')
    assert found_in(shown, {"z": {"a": {"x": 1.2549, "l": [1, 2], "o": {"k": 0}, "s": 3}}})
    assert not matches(shown, {"a": {"x": 1.256, "l": [1], "o": {}, "s": 3}})
    assert not matches(parse_excerpt("[1, 2]"), [1, 2, 3])
    assert not matches(parse_excerpt('{"n": 60}'), {"n": 60.5})
    assert not matches(parse_excerpt('{"n": null}'), {"n": 0})


def test_the_drifted_sample_is_marked() -> None:
    pages = {(page, command) for page, command, _ in marked_blocks()}
    assert ("docs/getting-started.md", "skidpc run examples/cable_skidder.toml") in pages
    text = (ROOT / "docs" / "getting-started.md").read_text()
    assert "0.091000" not in text and "13,500.9860" not in text


@pytest.mark.parametrize(
    ("page", "command", "block"), marked_blocks(), ids=lambda v: v if "\n" not in v else ""
)
def test_every_marked_output_is_the_commands_own(
    page: str,
    command: str,
    block: str,
    monkeypatch: pytest.MonkeyPatch,
    caplog: pytest.LogCaptureFixture,
) -> None:
    monkeypatch.chdir(ROOT)  # the guide runs from a clone's root; nothing is written
    with caplog.at_level(logging.WARNING, logger="skidpc"):
        result = _invoke(command)
    logged = "".join(f"{r.getMessage()}\n" for r in caplog.records)
    real = [line.rstrip() for line in (logged + result.stdout + result.stderr).splitlines()]
    at = 0
    for line in block.rstrip("\n").splitlines():
        if line.strip() == SKIP:
            continue
        assert line.rstrip() in real[at:], f"{page}: {line!r} is not in the output of {command}"
        at = real.index(line.rstrip(), at) + 1


@pytest.mark.parametrize(
    ("page", "command", "block"), json_blocks(), ids=lambda v: v if "\n" not in v else ""
)
def test_every_json_excerpt_is_in_the_commands_output(
    page: str, command: str, block: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(ROOT)
    result = _invoke(command)
    real = json.loads(result.stdout)
    assert found_in(parse_excerpt(block), real), f"{page}: the excerpt is not in {command}"


SESSIONS = [page for page in PAGES if "\n>>> " in page.read_text() and page.name != "web.md"]


def test_the_sessions_are_found() -> None:
    assert {p.name for p in SESSIONS} >= {"api.md", "uncertainty.md"}


@pytest.mark.parametrize("page", SESSIONS, ids=lambda p: p.name)
def test_every_python_session_prints_what_the_page_shows(
    page: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(ROOT)
    flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
    failed, attempted = doctest.testfile(
        str(page), module_relative=False, optionflags=flags, report=False, verbose=False
    )
    assert attempted and not failed, f"{page.name}: {failed} of {attempted} examples differ"


#: Names of sources that are not in the repository (cited by the project's history).
UNPUBLISHED = (
    "extensions.md",
    "scenario-format.md",
    "planning.md",
    "model notes",
    "model-notes",
    "the notes",
    "the rulings",
    "../shared",
)
#: Pages of others still to be changed: (page, citation). The test fails when one is gone
#: (take it off the list).
PENDING: set[tuple[str, str]] = set()


def test_the_guide_cites_only_what_the_repository_has() -> None:
    found = set()
    for page in PAGES:
        text = page.read_text().lower()
        for name in UNPUBLISHED:
            if name in text:
                found.add((page.relative_to(ROOT).as_posix(), name))
    assert found == PENDING


def test_every_markdown_file_named_in_the_guide_exists() -> None:
    # `name.md` in backticks: a page of the guide or a file of the repository
    for page in PAGES:
        for name in re.findall(r"`([\w./-]+\.md)`", page.read_text()):
            where = (page.parent / name, ROOT / name, ROOT / "docs" / name)
            if (page.relative_to(ROOT).as_posix(), name) in PENDING:
                continue
            assert any(p.exists() for p in where), f"{page.name} names {name}"
