"""Long trails (issue 24, item 3): the fast paths give the text and JSON of the slow ones.

The tables of many cells are written by :class:`skidpc.report.TextTable`'s own writer,
the JSON by :func:`skidpc.results.json_text`, the results built column by column; each
is checked here against what rich, ``json.dumps`` and the short trail give.
"""

from __future__ import annotations

import io
import json
import math
import re
import subprocess
import sys
import tomllib
from pathlib import Path
from typing import Any

import pytest
from rich.console import Console

import skidpc
from skidpc import report, writers
from skidpc.analysis import rut_curves
from skidpc.report import render, rut_curve_table
from skidpc.results import finite_json
from skidpc.scenario import validate_scenario
from skidpc.writers import TextTable, json_text

from .conftest import EXAMPLES

KINDS = ["cable_skidder", "clambunk_skidder", "forwarder", "tracked_skidder", "cable_skidder_si"]


def _text(renderable: Any, width: int = 200) -> str:
    console = Console(file=io.StringIO(), width=width, highlight=False)
    console.print(renderable)
    assert isinstance(console.file, io.StringIO)
    return console.file.getvalue()


def _same_json(text: str, data: Any) -> None:
    """``text`` is ``json.dumps(data, indent=2)`` but for how numbers are spelt (the result
    JSON is written by pydantic-core's serializer: ``2.24e-5`` or ``0.0000224`` where the
    standard library writes ``2.24e-05``): the same values, in the same layout."""
    assert json.loads(text) == data
    number = re.compile(r"-?\d[\d.eE+-]*")
    assert number.sub("0", text) == number.sub("0", json.dumps(data, indent=2))


def _long(kind: str, segments: int) -> skidpc.Scenario:
    data = tomllib.loads((EXAMPLES / f"{kind}.toml").read_text())
    first = data["segment"]
    data["segment"] = [dict(first[i % len(first)]) for i in range(segments)]
    return validate_scenario(data, kind)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("units", ["us", "si"])
def test_fast_table_writer_gives_rich_text(
    kind: str, units: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A run's grid, rut table and rut-curve table that fit the width: the plain writer
    prints exactly what rich prints."""
    sc = skidpc.load(EXAMPLES / f"{kind}.toml")
    result, curves, _ = rut_curves(sc, units)  # type: ignore[arg-type]
    assert curves is not None
    slow = _text(render(result, "x.toml", "travel")), _text(rut_curve_table(result, curves, "t"))
    monkeypatch.setattr(writers, "FAST_CELLS", 0)
    monkeypatch.setattr(writers, "FAST_DIAGNOSTICS", 0)
    fast = _text(render(result, "x.toml", "travel")), _text(rut_curve_table(result, curves, "t"))
    assert fast == slow
    assert "│ Winch tension" in fast[0] or "│ Track contact length" in fast[0]
    assert fast[1].splitlines()[-2].startswith("│ trips to limit")


@pytest.mark.parametrize("kind", KINDS)
def test_a_long_trail_printed_to_a_file_is_what_rich_prints(kind: str) -> None:
    """400 segments (grid in blocks, rut table of 400 rows) on a console that writes no
    styles: ``print_result`` writes the big tables' lines itself (``print_all``), and the
    text is what rich prints for the same parts."""
    result = skidpc.run(_long(kind, 400))
    slow = _text(render(result, "x.toml", "travel"))
    console = Console(file=io.StringIO(), width=200, highlight=False)
    assert console.color_system is None
    report.print_result(result, console, "x.toml", "travel")
    assert isinstance(console.file, io.StringIO)
    assert console.file.getvalue() == slow
    assert slow.count("┃ Quantity") > 1  # the grid's blocks


@pytest.mark.parametrize(
    "name", ["maxload_noncontiguous_skidder_us", "maxload_rear_brakes_skidder_si", None]
)
def test_to_json_written_from_the_model_is_to_dict(name: str | None) -> None:
    """``RunResult.to_json`` serializes the model itself, then the additions (version,
    source, units): the same keys in the same order as ``to_dict``, with ``max_load``
    only when the search ran, and ``source`` when the result has one."""
    from .conftest import CASES

    path = CASES / "ext" / f"{name}.toml" if name else EXAMPLES / "forwarder.toml"
    result = skidpc.run(skidpc.load(path)).with_source("trail.toml")
    data = result.to_dict()
    assert ("max_load" in data) == (name is not None)
    assert data["source"] == "trail.toml" and list(data)[-1] == "quantity_units"
    text = result.to_json()
    assert list(json.loads(text)) == list(data)
    _same_json(text, data)


@pytest.mark.parametrize("kind", KINDS)
def test_a_result_with_its_rows_made_in_si_is_the_converted_copy(kind: str) -> None:
    """A result whose rows ``result_of`` made in SI, the rest converted by
    ``_with_rows_in`` (what the analysis does), gives what ``in_units`` gives of the US
    result; ``in_units`` leaves the result it converts as it was."""
    from skidpc.analysis import evaluate_scenario
    from skidpc.analysis.pipeline import result_of
    from skidpc.results import output_factors

    sc = skidpc.load(EXAMPLES / f"{kind}.toml")
    us = result_of(evaluate_scenario(sc))
    before = us.to_dict()
    copied = us.in_units("si").to_dict()
    assert us.to_dict() == before
    rows_in_si = result_of(evaluate_scenario(sc), factors=output_factors("si"))
    assert rows_in_si._with_rows_in("si").to_dict() == copied
    assert copied["segments"][0]["distance"] == pytest.approx(
        before["segments"][0]["distance"] * 0.3048
    )


def test_finite_json_text_nulls_what_finite_json_nulls() -> None:
    """The result JSON's writer: every non-finite float null, NumPy values too."""
    import numpy as np

    from skidpc.results import finite_json_text

    data: Any = {"a": [1.0, float("inf"), 2.5e-7], "b": {"c": float("nan")}, "d": "é"}
    _same_json(finite_json_text(data), finite_json(data))
    assert '"e": null' in finite_json_text({"e": float("-inf")})
    numpy_floats = {"x": [np.float64(0.5), np.float64("inf")]}
    assert finite_json_text(numpy_floats) == json.dumps({"x": [0.5, None]}, indent=2)


def test_array_json_writes_arrays_as_lists_of_the_same_numbers() -> None:
    """The rut curves' writer: NumPy arrays written as the lists of their floats (every
    digit kept), non-finite numbers null, each array on one line in json.dumps's
    indented layout (5 million numbers a line each were a third of the file's bytes)."""
    import numpy as np

    from skidpc.writers import array_json

    curve = np.array([2.246240133131107e-05, 0.1, np.inf, np.nan, 1 / 3])
    data: Any = {"units": "us", "segments": [{"index": 1, "curve": curve, "note": "m³"}]}
    text = array_json(data).decode("utf-8")
    plain = {"units": "us", "segments": [{"index": 1, "curve": curve.tolist(), "note": "m³"}]}
    assert json.loads(text) == finite_json(plain)
    assert json.loads(text)["segments"][0]["curve"][4] == 1 / 3
    layout = re.compile(r"-?\d[\d.eE+-]*|null")
    marked = {"units": "us", "segments": [{"index": 1, "curve": "CURVE", "note": "m³"}]}
    dumped = json.dumps(marked, indent=2, ensure_ascii=False).replace('"CURVE"', "[0,0,0,0,0]")
    assert layout.sub("0", text) == layout.sub("0", dumped)
    assert '      "curve": [0.00002246240133131107,0.1,null,null,0.3333333333333333],\n' in text


@pytest.mark.parametrize("count", [0, 1, 3, 4, 5, 8, 9])
@pytest.mark.parametrize("tail", [False, True])
def test_array_json_in_pieces_is_array_json(count: int, tail: bool) -> None:
    """The rut curves' JSON made 4 segments at a time is the same bytes as made at once:
    the lists' lengths around the chunk's (4), with and without a key after the list
    (the rut JSON's ``diagnostics``), a head with a nested list and non-ASCII text."""
    import numpy as np

    from skidpc.writers import array_json, array_json_pieces

    segments = [
        {"index": j, "curve": np.array([j / 7, np.nan, 1e-7]), "note": "é\n[x]"}
        for j in range(1, count + 1)
    ]
    data: dict[str, Any] = {"units": "si", "head": {"segments": [1, 2]}, "segments": segments}
    if tail:
        data["diagnostics"] = [{"code": "not_finite", "segment": None}]
    for newline in (False, True):
        joined = b"".join(array_json_pieces(data, "segments", newline, chunk=4))
        assert joined == array_json(data, newline)


def test_a_long_list_of_segments_is_shortened_to_runs() -> None:
    """The slip-floor note under the grid named all 20,000 directions of a 10,000-segment
    trail; runs of consecutive segments are now one item, and past 12 runs the list is
    cut: the first ten, the last, and the count."""
    assert report._list([1, 2, 3, 5, 7, 8]) == "1–3, 5, 7, 8"
    assert report._list(list(range(1, 10_001))) == "1–10,000"
    every_third = list(range(1, 100, 3))  # 1, 4, ..., 97: 33 runs of one
    assert report._list(every_third) == "1, 4, 7, 10, 13, 16, 19, 22, 25, 28, …, 97 (33 segments)"


def test_fast_writer_matches_rich_on_odd_tables(monkeypatch: pytest.MonkeyPatch) -> None:
    """Empty cells, one row, no rows, wide characters, a title wider than the table; text
    that rich would read as markup or an emoji code, printed as written by both writers
    (on a console that reads markup)."""
    tables = []
    for rows in (0, 1, 3):
        t = TextTable(
            "A title longer than the narrow table it heads, so rich wraps it [north] [/x]",
            [("", "left"), ("Max (m³)", "right"), ("—", "left")],
            subtitle="[bold]b[/bold] :smile:",
        )
        for i in range(rows):
            t.add_row(f"Segment {i}", "" if i == 1 else f"{i * 1234:,}", "漢字—", style="bold")
        t.add_row("[red]r[/red]", ":smile:", "[/]")
        tables.append(t)
    slow = [_text(t) for t in tables]
    monkeypatch.setattr(writers, "FAST_CELLS", 0)
    assert [_text(t) for t in tables] == slow
    assert slow[2].count("│ Segment") == 3
    for text in slow:
        assert "[north] [/x]" in text and "[bold]b[/bold] :smile:" in text
        assert "│ [red]r[/red] │" in text and " :smile: │" in text and "│ [/]" in text


def test_a_wide_grid_is_printed_in_blocks_of_segments() -> None:
    """Thousands of segments: blocks of as many segments as fit in 200 columns, each
    block what rich prints for those columns, the segments in order, none lost."""
    sc = _long("cable_skidder", 400)
    result = skidpc.run(sc)
    text = _text(render(result, "x.toml"))
    lines = text.splitlines()
    assert max(len(line) for line in lines) <= 200
    heads = [line for line in lines if line.startswith("┃ Quantity") and "Seg" in line]
    shown = [c.strip() for h in heads for c in h.split("┃")[3:-1]]
    assert shown == [f"Seg {i}" for i in range(1, 401)]
    assert len(heads) == math.ceil(400 / 15)  # "Seg 400" columns: 8 wide + a border
    grid = TextTable("g", [("Quantity", "left"), ("Unit", "left")], key_columns=2)
    grid.columns += [(f"Seg {s.index}", "right") for s in result.segments]
    for name, unit, values, dec in report.grid_rows(result):
        grid.add_row(name, unit, *(report.fmt(v, dec) for v in values))
    first = _text(grid.rich_table(0, 15, title=False)).splitlines()
    assert first == lines[2 : 2 + len(first)]
    last = _text(grid.rich_table(390, 405, title=False)).splitlines()
    top = lines.index(heads[-1]) - 1
    assert last == lines[top : top + len(last)]
    winch = [line for line in lines if line.startswith("│ Winch tension")]
    assert len(winch) == len(heads) and "4,650" in winch[0]


@pytest.mark.parametrize("segments", [12, 40])
def test_a_grid_too_wide_for_its_console_is_printed_in_blocks_not_squeezed(
    segments: int,
) -> None:
    """A trail of a few dozen segments (a GPX profile cut every 50 ft) on a console too
    narrow for its grid: blocks of as many segments as fit, each what rich prints for
    those columns, no cell cut short; rich squeezed every column to 4 characters
    ("5…"). The 12-segment grid fits 200 columns and is rich's whole table."""
    sc = _long("cable_skidder", segments)
    result = skidpc.run(sc)
    text = _text(render(result, "x.toml"))
    lines = text.splitlines()
    assert max(len(line) for line in lines) <= 200 and "…" not in text
    heads = [line for line in lines if line.startswith("┃ Quantity") and "Seg" in line]
    shown = [c.strip() for h in heads for c in h.split("┃")[3:-1]]
    assert shown == [f"Seg {i}" for i in range(1, segments + 1)]
    grid = [p for p in render(result, "x.toml").renderables if isinstance(p, TextTable)][0]
    per = len(heads[0].split("┃")[3:-1])
    first = _text(grid.rich_table(0, per, title=False)).splitlines()
    assert first == lines[2 : 2 + len(first)]
    if segments == 12:
        assert len(heads) == 1 and _text(grid.rich_table()) in text
    else:
        assert len(heads) == math.ceil(segments / per) > 1


@pytest.mark.parametrize("kind", KINDS)
def test_a_long_trail_gives_the_short_trails_rows(kind: str) -> None:
    """3,000 segments (the example's repeated): every row of the result JSON, both unit
    systems, is the short trail's row of that segment (the result is built column by
    column, the short one by the same code: the long one must not mix rows up)."""
    short, long = skidpc.load(EXAMPLES / f"{kind}.toml"), _long(kind, 3_000)
    n = len(short.segment)
    for units in ("us", "si"):
        a, b = skidpc.run(short, units).to_dict(), skidpc.run(long, units).to_dict()  # type: ignore[arg-type]
        assert len(b["segments"]) == 3_000
        for j in (0, 1, n - 1, 1_234, 2_999):
            row = dict(b["segments"][j], index=a["segments"][j % n]["index"])
            assert row == a["segments"][j % n]
            if a["rut"] is not None:
                rut = dict(b["rut"][j], index=a["rut"][j % n]["index"])
                assert rut == a["rut"][j % n]
        assert b["summary"]["turn_weight"] == a["summary"]["turn_weight"]


@pytest.mark.parametrize("kind", KINDS)
def test_result_json_is_json_dumps_but_for_number_spelling(kind: str) -> None:
    """The result JSON and the rut-curve JSON: the text ``json.dumps(indent=2)`` writes."""
    sc = skidpc.load(EXAMPLES / f"{kind}.toml")
    result = skidpc.run(sc)
    data = result.to_dict()
    assert json_text(data) == json.dumps(data, indent=2, allow_nan=False)
    _same_json(result.to_json(), data)
    curves = result.rut_curves()
    rows = finite_json({"curves": [c.tolist() for c in curves.curves], "units": "us"})
    assert json_text(rows) == json.dumps(rows, indent=2)


def test_json_text_of_odd_data() -> None:
    """Nested and empty containers, non-string keys, escapes, NumPy floats, big ints."""
    import numpy as np

    data: Any = {
        "a": [1, 2.5, None, True, "x, y", [], {}],
        "b": {"é": "\u2014\n", 1: 2, 2.5: [[1.0], {"c": [np.float64(0.1), 10**30]}]},
        "": (1, -0.0, 1e-310, 1e300),
    }
    for indent in (0, 2, 4):
        assert json_text(data, indent) == json.dumps(data, indent=indent, allow_nan=False)
    with pytest.raises(ValueError):
        json_text({"a": [1.0, float("nan")]})
    odd = {"a": [1.0, float("nan")], "b": float("-inf"), float("inf"): [float("inf")]}
    assert json_text(odd, allow_nan=True) == json.dumps(odd, indent=2)


def test_many_diagnostics_print_as_rich_prints_them(monkeypatch: pytest.MonkeyPatch) -> None:
    """Short and long messages (wrapped by rich), non-ASCII ones, with and without a
    suggestion, at two widths."""
    from skidpc.results import Diagnostic

    sc = skidpc.load(EXAMPLES / "forwarder.toml")
    result = skidpc.run(sc)
    extra = [
        Diagnostic(severity="warning", code="w", segment=1, message="short", suggestion=None),
        Diagnostic(severity="error", code="e", segment=None, message="long " * 60, suggestion="s"),
        Diagnostic(severity="info", code="i", segment=2, message="2 m³ — ok ", suggestion="x"),
    ]
    result = result.model_copy(update={"diagnostics": [*result.diagnostics, *extra]})
    slow = [_text(render(result), w) for w in (80, 200)]
    monkeypatch.setattr(writers, "FAST_DIAGNOSTICS", 0)
    assert [_text(render(result), w) for w in (80, 200)] == slow
    assert "ERROR [e] long long" in slow[1] and "  suggestion: s" in slow[1]


def test_fmt_all_is_fmt() -> None:
    values = [None, 0.0, -0.04, 1234.5678, -1e6, 5.0, 15.0, 25.0, 1e20]
    for decimals in (-1, 0, 1, 2, 4):
        assert report.fmt_all(values, decimals) == [report.fmt(v, decimals) for v in values]


def test_finite_json_nulls_every_non_finite_number() -> None:
    import numpy as np

    data = {"a": [1.0, float("inf"), 2.0], "b": [1e308, 1e308], "c": (np.float64("nan"), 1)}
    assert finite_json(data) == {"a": [1.0, None, 2.0], "b": [1e308, 1e308], "c": [None, 1]}


def test_cli_json_of_a_long_trail_is_json_dumps_but_for_number_spelling(tmp_path: Path) -> None:
    """``skidpc run`` and ``skidpc rut`` of 600 segments write what ``json.dumps`` writes
    (the rut curves in two pieces of 500 segments and 100), but that each rut curve is on
    one line: ``[0.61,0.86,…]``."""
    from typer.testing import CliRunner

    from skidpc.cli import app

    sc = _long("tracked_skidder", 600)
    path = tmp_path / "long.json"
    path.write_text(json.dumps(sc.model_dump(mode="json", exclude_none=True)))
    for command in ("run", "rut"):
        out = tmp_path / f"{command}.json"
        r = CliRunner().invoke(app, [command, str(path), "--units", "si", "-o", str(out)])
        assert r.exit_code == 0, r.output
        text = out.read_text()
        assert text.endswith("}\n")
        if command == "run":
            _same_json(text[:-1], json.loads(text))
            continue
        marked = json.loads(text)  # each curve a marker, then the marker a line of 500
        for segment in marked["segments"]:
            segment["rut_depth_after_round_trip"] = "CURVE"
        one_line = "[" + ",".join(["0"] * 500) + "]"
        dumped = json.dumps(marked, indent=2).replace('"CURVE"', one_line)
        number = re.compile(r"-?\d[\d.eE+-]*")
        assert number.sub("0", text[:-1]) == number.sub("0", dumped)
    data = json.loads((tmp_path / "rut.json").read_text())
    assert len(data["segments"]) == 600
    assert len(data["segments"][599]["rut_depth_after_round_trip"]) == 500


def _trail_of(path: Path, order: list[int]) -> skidpc.Scenario:
    data = tomllib.loads(path.read_text())
    first = data["segment"]
    data["segment"] = [dict(first[i]) for i in order]
    return validate_scenario(data, path.name)


@pytest.mark.parametrize(
    "name", ["maxload_noncontiguous_skidder_us", "maxload_rear_brakes_skidder_si"]
)
def test_max_load_searches_a_segment_given_twice_once(
    name: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A trail whose segments repeat: the search of each distinct segment once gives what
    the search of every segment gives, each segment under its own index, the trail bound
    at the first appearance of its binding segment."""
    import numpy as np

    from skidpc.analysis import maxload

    from .conftest import CASES

    path = CASES / "ext" / f"{name}.toml"
    n = len(tomllib.loads(path.read_text())["segment"])
    order = [0, 0, *range(n), n - 1, 0, n - 1][: 3 * n + 2]
    sc = _trail_of(path, order).to_us()
    fast = maxload.max_load(sc)

    def every(us: skidpc.Scenario) -> Any:
        k = np.arange(len(us.segment), dtype=np.intp)
        return us, k, k

    monkeypatch.setattr(maxload, "_distinct_segments", every)
    slow = maxload.max_load(sc)
    assert fast == slow
    assert [s.index for s in fast.segments] == list(range(1, len(order) + 1))
    assert fast.segment is None or order[fast.segment - 1] == order[slow.segment - 1]
    assert fast.summary is not None and fast.turn_weight is not None


def test_summary_of_is_the_results_summary() -> None:
    """The maximum load's summary at the found weight: the run's summary, or None after a
    mobility error."""
    import numpy as np

    from skidpc.analysis.maxload import _evaluate
    from skidpc.analysis.pipeline import result_of, summary_of

    sc = skidpc.load(EXAMPLES / "cable_skidder.toml").to_us()
    for load in (0.0, 8000.0, 30000.0, 80000.0):
        ev = _evaluate(sc, np.array([load]))
        assert summary_of(ev) == result_of(ev).summary
    assert summary_of(_evaluate(sc, np.array([80000.0]))) is None


def _long_toml(inline: bool, segments: int = 800, quoted: bool = True) -> str:
    """A long scenario; ``quoted``: each segment with a string (``soil = "fine"``), else
    numbers and booleans only (the segment list the quick reader reads as JSON)."""
    head = 'units = "us"\ntitle = "a [long] trail, # not a comment"\n'
    rows = [
        (
            f"distance = {100 + i}",
            f"slope = {-20 + i % 40}.5",
            "cone_index = 1.5e2",
            'soil = "fine"' if quoted else f"slash = {i % 7}",
        )
        for i in range(segments)
    ]
    tail = '[vehicle]\nkind = "rubber_tired_skidder"\n[operation]\nturn_weight = 8000\n'
    if inline:
        body = "".join("    { " + ", ".join(r) + " },\n" for r in rows)
        return head + "segment = [\n" + body + "]\n" + tail
    return head + tail + "".join("\n[[segment]]\n" + "\n".join(r) + "\n" for r in rows)


_TOKENS = [
    "1_000",
    "0x10",
    "inf",
    "-nan",
    '"a\\tb"',
    "'lit'",
    "1e5",
    "+1",
    "01",
    "true",
    "1.",
    "1979-05-27",
    "[1, 2]",
    "{ a = 1 }",
    '"x, y = z"',
    "-0",
    "1e999",
    "9" * 5000,
    '"é"',
    "1E5",
    "-0.0",
    "5e-324",
    "1.5E+3",
    "false",
    "12345678901234567890",
    "0.1e-2",
    # what the JSON reader would take and TOML does not, or reads otherwise
    "Infinity",
    "-Infinity",
    "NaN",
    "null",
    '"a\\/b"',
    '"del\x7f"',
    '"tab\there"',
    '"o\'clock"',
    '"a # b"',
    '"[[segment]]"',
    '"x = y"',
]
#: Lines a table-form segment list may hold in place of one of its lines.
_ODD_LINES = [
    "a.b = 1",
    '"distance" = 1',
    "  distance = 1",
    "distance  = 1",
    "distance=1",
    "distance =1",
    "= 1",
    " = 1",
    "distance = 1 = 2",
    "[[segment]] ",
    " [[segment]]",
    "[[ segment ]]",
    "[[segment]]#c",
    "[[segment]]",
    "distance = [1, 2]",
    "distance = { a = 1 }",
    "\t",
]


#: Tables after the ``[[segment]]`` run (a file with its [model] written last).
_AFTER = (
    '\n[model]\ntraction = "brixius"\n\n[vehicle.brakes]  # more of [vehicle]\nbrake_power = 5\n'
)


@pytest.mark.parametrize(
    "inline, after, quoted",
    [(True, "", True), (True, "", False), (False, "", True), (False, _AFTER, True)],
)
def test_the_quick_toml_reader_reads_what_tomllib_reads(
    inline: bool, after: str, quoted: bool
) -> None:
    """A long scenario's segment list, mutated line by line (values the quick reader does
    not take, keys twice, missing commas, other tables after the list, comments), with
    or without tables after the ``[[segment]]`` run, with or without strings in the
    segments: the same data in the same key order as tomllib, or the same error."""
    import random

    from skidpc.scenario import fast_toml

    base = _long_toml(inline, quoted=quoted) + after
    assert len(base) >= fast_toml.MIN_LENGTH
    read = fast_toml._inline if inline else fast_toml._tables
    assert read(base.split("\n")) is not None  # the quick way
    if not inline:  # at once, by the JSON reader, strings and all
        lines = base.split("\n")
        start = lines.index("[[segment]]")
        end = len(lines) if not after else start + lines[start:].index("[model]")
        assert fast_toml._json_tables(lines[start:end]) is not None
    assert fast_toml.loads(base) == tomllib.loads(base)
    assert list(fast_toml.loads(base)) == list(tomllib.loads(base))
    rng = random.Random(24)
    lines = base.split("\n")
    for _ in range(400):
        mutated = list(lines)
        k = rng.randrange(len(mutated))
        line = mutated[k]
        choice = rng.randrange(8)
        if choice == 0 and "=" in line:
            key, _, value = line.partition("=")
            first = value.split(",")[0]
            mutated[k] = line.replace(first, " " + rng.choice(_TOKENS), 1)
        elif choice == 1:
            mutated[k] = line.replace("slope", "distance", 1)  # a key twice
        elif choice == 2:
            mutated[k] = line.replace("},", "}", 1)
        elif choice == 3:
            mutated.insert(k, rng.choice(["# a comment", "[max_load]", "segment = 1", "  "]))
        elif choice == 4:
            mutated[k] = line + rng.choice([" # note", "\t", " x", "#\x01"])
        elif choice == 5:
            mutated.append(
                rng.choice(
                    ["[max_load]", "max_slip = 0.5", "[[segment]]", "]", "[segment.x]", "units = 1"]
                )
            )
        elif choice == 6:
            mutated[k] = line.replace("segment", "segments", 1)
        else:
            mutated[k] = rng.choice(_ODD_LINES)
        text = "\n".join(mutated)
        try:
            expected: Any = tomllib.loads(text)
        except (tomllib.TOMLDecodeError, ValueError) as exc:
            expected = (type(exc), str(exc))
        try:
            got: Any = fast_toml.loads(text)
        except (tomllib.TOMLDecodeError, ValueError) as exc:
            got = (type(exc), str(exc))
        assert repr(got) == repr(expected)  # the key order too; NaN is not NaN


def test_a_tracked_grid_solves_the_unloaded_direction_once(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Loads × segments of the tracked skidder: the unloaded direction solved for one row
    of loads and repeated gives every array of solving it in every row, and the same
    maximum load."""
    from dataclasses import fields

    import numpy as np

    from skidpc.analysis import maxload, tracked

    data = tomllib.loads((EXAMPLES / "tracked_skidder.toml").read_text())
    first = data["segment"]
    data["segment"] = [
        dict(first[i % len(first)], slope=first[i % len(first)]["slope"] + i / 40)
        for i in range(40)
    ]
    sc = validate_scenario(data, "tracked").to_us()
    loads = np.arange(0.0, 60_000.0, 2_500.0)
    once = maxload._evaluate(sc, loads).segments
    found = maxload.max_load(sc)
    monkeypatch.setattr(tracked, "first_row", lambda *args: None)
    every = maxload._evaluate(sc, loads).segments
    for name in ("loaded", "unloaded"):
        for f in fields(getattr(once, name)):
            a, b = getattr(getattr(once, name), f.name), getattr(getattr(every, name), f.name)
            assert np.array_equal(a, b, equal_nan=True), f.name
    assert np.array_equal(once.failure, every.failure)
    assert maxload.max_load(sc) == found
    assert once.unloaded.speed.shape == (loads.size, 40)


def _arrays(value: Any, prefix: str = "") -> dict[str, Any]:
    """Every array of a model core's result, by its path."""
    from dataclasses import fields, is_dataclass

    if is_dataclass(value) and not isinstance(value, type):
        out: dict[str, Any] = {}
        for f in fields(value):
            out.update(_arrays(getattr(value, f.name), f"{prefix}{f.name}."))
        return out
    if isinstance(value, tuple):
        out = {}
        for i, v in enumerate(value):
            out.update(_arrays(v, f"{prefix}{i}."))
        return out
    return {prefix: value}


@pytest.mark.parametrize(
    "path",
    [
        EXAMPLES / "cable_skidder.toml",
        EXAMPLES / "forwarder.toml",
        EXAMPLES / "clambunk_skidder.toml",
        *sorted((Path(__file__).parent / "cases" / "ext").glob("*skidder*_us.toml")),
        *sorted((Path(__file__).parent / "cases" / "ext").glob("*forwarder*_us.toml")),
        *sorted((Path(__file__).parent / "cases" / "ext").glob("*clambunk*_us.toml")),
    ],
    ids=lambda p: p.stem,
)
def test_a_wheeled_grid_computes_the_return_trip_once(
    path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Loads × segments of a wheeled machine (braking, bogie tracks, the new traction
    models): the unloaded trip computed for one row of loads and repeated gives every
    array of computing it in every row."""
    import numpy as np

    from skidpc.analysis import maxload, wheeled_core

    sc = skidpc.load(path).to_us()
    loads = np.arange(0.0, 40_000.0, 1_000.0)
    once = _arrays(maxload._evaluate(sc, loads).segments)
    monkeypatch.setattr(wheeled_core, "first_row", lambda *args: None)
    every = _arrays(maxload._evaluate(sc, loads).segments)
    assert once.keys() == every.keys()
    for name, a in once.items():
        assert (
            np.array_equal(a, every[name], equal_nan=True) if a is not None else every[name] is None
        ), name


def test_a_short_toml_file_is_read_without_the_quick_reader() -> None:
    """The quick reader is imported only for a long file (``skidpc validate`` of a short
    one starts without it); the two thresholds are one."""
    from skidpc.scenario import fast_toml, files

    assert files.LONG_TOML == fast_toml.MIN_LENGTH
    code = (
        "import sys, skidpc\n"
        "skidpc.load('examples/cable_skidder.toml')\n"
        "print('skidpc.scenario.fast_toml' in sys.modules)\n"
    )
    from .conftest import ROOT

    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert out.stdout.strip() == "False", out.stderr


def test_a_long_result_with_one_bad_number_is_nulled_there() -> None:
    """``finite_result`` on a long result: nothing to null gives the same object; an
    infinity or a NaN in one segment's direction (or its rut row) is nulled with a
    ``not_finite`` note naming that segment, and numbers each finite but whose sum
    overflows are left as they are."""
    from skidpc.analysis import finite

    result = skidpc.run(_long("cable_skidder", 50))
    assert finite.finite_result(result) is result  # nothing to null: the same object
    seg = result.segments[1]
    bad = seg.model_copy(update={"loaded": seg.loaded.model_copy(update={"speed": math.inf})})
    assert result.rut is not None
    rut = result.rut[3].model_copy(update={"end_rut_depth": math.nan})
    odd = result.model_copy(
        update={
            "segments": [result.segments[0], bad, *result.segments[2:]],
            "rut": [*result.rut[:3], rut, *result.rut[4:]],
        }
    )
    fixed = finite.finite_result(odd)
    assert fixed.segments[1].loaded.speed is None and fixed.segments[0] is result.segments[0]
    assert fixed.rut is not None and fixed.rut[3].end_rut_depth is None
    notes = [
        (d.segment, d.message.split(":")[0]) for d in fixed.diagnostics if d.code == "not_finite"
    ]
    assert notes == [(2, "Segment 2"), (4, "Rut depth, segment 4")]
    huge = [s.model_copy(update={"distance": 1e308}) for s in result.segments[:3]]
    kept = finite.finite_result(result.model_copy(update={"segments": huge}))
    assert [s.distance for s in kept.segments] == [1e308] * 3
    assert not [d for d in kept.diagnostics if d.code == "not_finite"]


def test_all_finite_looks_at_every_float_column() -> None:
    """The column-wise quick look says True only when every float is finite; mixed rows,
    a NumPy float and an overflowing sum of finite floats send it the long way."""
    import numpy as np

    from skidpc.analysis import finite

    result = skidpc.run(_long("forwarder", 20))
    segs = result.segments
    assert finite.all_finite(segs) and finite.all_finite([]) and result.rut is not None
    assert finite.all_finite(result.rut)
    seg = segs[7]
    inner = seg.unloaded.model_copy(update={"slip": np.float64(np.inf)})  # a float subclass
    assert not finite.all_finite([*segs[:7], seg.model_copy(update={"unloaded": inner})])
    assert not finite.all_finite([*segs[:3], seg.model_copy(update={"slope": math.nan})])
    huge = [s.model_copy(update={"cone_index": 1e308}) for s in segs[:2]]  # sum: inf
    assert not finite.all_finite(huge) and all(finite._finite(s) for s in huge)
    assert not finite.all_finite([segs[0], result.rut[0]])  # not alike: the long way


@pytest.mark.parametrize("kind", ["forwarder", "tracked_skidder", "cable_skidder_si"])
def test_rut_only_curves_are_the_full_runs_without_the_segments(kind: str) -> None:
    """``rut_curves(..., rut_only=True)`` (``skidpc rut``): the same rut table, curves,
    limits, summary, diagnostics and ``ok`` as the full run, in both unit systems, with
    no segment results and no maximum-load search."""
    import numpy as np

    sc = _long(kind, 40).replace({"max_load.required_trips": 5})
    for units in ("us", "si"):
        full = rut_curves(sc, units)
        quick = rut_curves(sc, units, rut_only=True)
        assert full.result.max_load is not None and len(full.result.segments) == 40
        assert quick.result.segments == [] and quick.result.max_load is None
        assert quick.result.rut == full.result.rut and quick.result.ok == full.result.ok
        assert quick.result.summary == full.result.summary
        assert quick.result.diagnostics == full.result.diagnostics
        assert quick.limits == full.limits and quick.curves is not None
        assert full.curves is not None
        assert all(np.array_equal(a, b) for a, b in zip(quick.curves, full.curves, strict=True))


def test_a_distribution_on_the_last_of_many_segments_is_found() -> None:
    """The one-pass look at plain segments does not hide a distribution: on a trail of
    5,000 segments, one on the last segment's slope is split out with its path."""
    from skidpc.scenario.distributions import split_distributions

    data = tomllib.loads((EXAMPLES / "cable_skidder.toml").read_text())
    first = data["segment"]
    data["segment"] = [dict(first[i % len(first)]) for i in range(5000)]
    assert split_distributions(data)[0] is data  # nothing to split: the same data
    data["segment"][-1]["slope"] = {"dist": "normal", "mean": 5, "sd": 1}
    central, found = split_distributions(data)
    assert central["segment"][-1]["slope"] == 5 and central["segment"][0]["slope"] == -20
    assert list(found) == ["segment[5000].slope"]


@pytest.mark.parametrize("name", ["cable_skidder", "tracked_skidder", "cable_skidder_si"])
def test_the_json_pieces_are_the_json_text(name: str) -> None:
    """``skidpc run --format json`` writes ``RunResult.json_chunks()``: the bytes of
    ``to_json()`` and a newline, in both unit systems and with a maximum load."""
    sc = skidpc.load(EXAMPLES / f"{name}.toml")
    for result in (skidpc.run(sc, "us"), skidpc.run(sc, "si")):
        text = b"".join(bytes(piece) for piece in result.json_chunks())
        assert text == (result.to_json() + "\n").encode("ascii")
    with_max_load = skidpc.run(sc.replace({"max_load.max_slip": 0.5}))
    assert with_max_load.max_load is not None
    text = b"".join(bytes(piece) for piece in with_max_load.json_chunks())
    assert text == (with_max_load.to_json() + "\n").encode("ascii")


def test_objects_built_with_every_field_share_one_set_of_them() -> None:
    """``results.built`` gives objects made with every field the class's one set of all
    fields (a set per object was half its time), and its own set to an object made with
    fewer: ``model_dump(exclude_unset=True)`` is as with ``model_construct``."""
    from skidpc.results import RutResult, built

    full = {"index": 1, "passes": 3, "passes_exceed_limit": False, "end_rut_depth": 2.5}
    a, b = built(RutResult, dict(full)), built(RutResult, {**full, "index": 2})
    assert a.model_fields_set is b.model_fields_set == set(RutResult.model_fields)
    assert a.model_dump(exclude_unset=True) == RutResult.model_construct(**full).model_dump(
        exclude_unset=True
    )
    part = built(RutResult, {"index": 1, "passes": 3})
    assert part.model_fields_set == {"index", "passes"}
    assert part.model_fields_set is not a.model_fields_set


def test_run_and_rut_of_10000_segments_end_before_the_collector_runs(tmp_path: Path) -> None:
    """The console script's young threshold (``skidpc._console.YOUNG_THRESHOLD``) is above
    what ``skidpc run`` and ``skidpc rut`` of 10,000 segments allocate, tables and JSON
    written: no collection walks their rows (at 100,000 there were one or two, each
    walking some 100,000 live objects)."""
    import gc

    from typer.testing import CliRunner

    from skidpc._console import YOUNG_THRESHOLD
    from skidpc.cli import app

    sc = _long("forwarder", 10_000)
    path = tmp_path / "long.json"
    path.write_text(json.dumps(sc.model_dump(mode="json", exclude_none=True)))
    started: list[int] = []

    def count(phase: str, info: dict[str, int]) -> None:
        if phase == "start":
            started.append(info["generation"])

    before = gc.get_threshold()
    for command in ("run", "rut"):
        for suffix in ("txt", "json"):
            gc.collect()  # the counts start from nothing, as in a fresh process
            gc.set_threshold(YOUNG_THRESHOLD, *before[1:])
            gc.callbacks.append(count)
            try:
                out = tmp_path / f"{command}.{suffix}"
                r = CliRunner().invoke(app, [command, str(path), "-o", str(out)])
            finally:
                gc.callbacks.remove(count)
                gc.set_threshold(*before)
            assert r.exit_code == 0, r.output
            assert started == [], (command, suffix)


def test_finite_columns_finds_every_non_finite_number() -> None:
    """The rows' check as they are built: a blank (None) or a name among the numbers is
    passed over; an overflowing sum of finite numbers says "look again" (False)."""
    from skidpc.analysis.machine import finite_columns

    assert finite_columns([[1.0, 2.5], [None, 3.0, "rimpull"], [4, True]])
    assert finite_columns([])
    assert not finite_columns([[1.0], [2.0, float("inf")]])
    assert not finite_columns([[None, float("nan"), "slip"]])
    assert not finite_columns([[1e308, 1e308]])  # each finite, the sum not: the long way
