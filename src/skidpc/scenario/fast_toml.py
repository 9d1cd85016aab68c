"""A quick reader for the segments of a long TOML scenario (issue 24, item 3).

``tomllib`` reads some 30,000 values a second here, a third of a second for a trail of
10,000 segments. Most of a long file is its segment list, in one of two plain shapes: a
run of ``[[segment]]`` tables that ends the file, or a root ``segment = [`` array with one
inline table a line. :func:`loads` reads such a list itself, when every line of it is a
bare key, ``=`` and a plain value (a decimal number, true/false, a string without escapes)
and the rest of the file parses without it; anything else (another shape, a value it does
not know, a duplicate key, a multi-line string anywhere) goes to ``tomllib`` whole, so the
data and the errors are ``tomllib``'s. An inline-table list of numbers and booleans only
is read by the JSON reader at once (:func:`_inline_tables`).
"""

from __future__ import annotations

import json
import re
import tomllib
from typing import Any

_KEY = r"[A-Za-z0-9_-]+"
_VALUE = (
    r"[+-]?(?:0|[1-9][0-9]*)(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?"
    r'|true|false|"[^"\\\x00-\x08\x0a-\x1f\x7f]*"'
    r"|'[^'\x00-\x08\x0a-\x1f\x7f]*'"
)
_COMMENT = r"(?:#[^\x00-\x08\x0a-\x1f\x7f]*)?"
_PAIR = re.compile(rf"[ \t]*({_KEY})[ \t]*=[ \t]*({_VALUE})[ \t]*")
_LINE = re.compile(rf"{_PAIR.pattern}{_COMMENT}")
_BLANK = re.compile(rf"[ \t]*{_COMMENT}")
_HEADER = re.compile(rf"[ \t]*\[\[segment\]\][ \t]*{_COMMENT}")
_OTHER_HEADER = re.compile(r"[ \t]*\[")  # a table's header (tomllib reads it with the rest)
#: A line of one inline table of plain pairs separated by commas (no trailing comma, not
#: empty), with the comma after it if any.
_PLAIN_PAIR = rf"[ \t]*{_KEY}[ \t]*=[ \t]*(?:{_VALUE})[ \t]*"  # :data:`_PAIR` without groups
_INLINE_PAIRS = re.compile(
    rf"[ \t]*\{{({_PLAIN_PAIR}(?:,{_PLAIN_PAIR})*)\}}[ \t]*(,?)[ \t]*{_COMMENT}"
)
_OPEN = re.compile(rf"segment[ \t]*=[ \t]*\[[ \t]*{_COMMENT}")
_CLOSE = re.compile(rf"\][ \t]*{_COMMENT}")
#: Shorter files: ``tomllib`` alone (the quick way would not be noticed).
MIN_LENGTH = 50_000
_MULTILINE = ('"' * 3, "'" * 3)


def loads(text: str) -> Any:
    """``tomllib.loads(text)``, the segment list read by this module when it can."""
    if len(text) < MIN_LENGTH or "\r" in text or any(q in text for q in _MULTILINE):
        return tomllib.loads(text)
    lines = text.split("\n")
    try:
        found = _tables(lines) or _inline(lines)
        if found is None:
            return tomllib.loads(text)
        rest, segments, keys_before = found
        data = tomllib.loads("\n".join(rest))
    except (tomllib.TOMLDecodeError, ValueError):
        return tomllib.loads(text)  # the error as tomllib words it for the whole file
    if "segment" in data:
        return tomllib.loads(text)
    if keys_before is None:  # the tables end the file: the last key, as tomllib makes it
        data["segment"] = segments
        return data
    items = list(data.items())  # the array in its place among the root's keys
    return dict([*items[:keys_before], ("segment", segments), *items[keys_before:]])


def _value(text: str) -> Any:
    """A value of :data:`_VALUE` as ``tomllib`` reads it."""
    first = text[0]
    if first in "\"'":
        return text[1:-1]
    if text == "true":
        return True
    if text == "false":
        return False
    if "." in text or "e" in text or "E" in text:
        return float(text)
    return int(text)


def _table(pairs: list[tuple[str, str]]) -> dict[str, Any] | None:
    table = {key: _value(value) for key, value in pairs}
    return table if len(table) == len(pairs) else None  # a key given twice: tomllib's error


def _pairs(text: str) -> list[tuple[str, str]] | None:
    """The ``key = value`` pairs of an inline table's inside, separated by commas."""
    pairs: list[tuple[str, str]] = []
    pos = 0
    while True:
        match = _PAIR.match(text, pos)
        if match is None:
            return None
        pairs.append((match[1], match[2]))
        pos = match.end()
        if pos == len(text):
            return pairs
        if text[pos] != ",":
            return None
        pos += 1


Found = tuple[list[str], list[dict[str, Any]], int | None]


def _tables(lines: list[str]) -> Found | None:
    """A run of ``[[segment]]`` tables, the lines before it and the tables after it (a
    ``[model]`` written last); the segments' place among the root's keys is after the
    keys of the lines before."""
    start = next((i for i, line in enumerate(lines) if _HEADER.fullmatch(line)), None)
    if start is None:
        return None
    end = next(
        (
            i
            for i in range(start + 1, len(lines))
            if "[" in lines[i] and _OTHER_HEADER.match(lines[i]) and not _HEADER.fullmatch(lines[i])
        ),
        len(lines),
    )
    block = lines[start:end]
    segments = _json_tables(block)
    if segments is None:
        segments = _tables_line_by_line(block)
    if segments is None:
        return None
    if end == len(lines):
        return lines[:start], segments, None
    keys = len(tomllib.loads("\n".join(lines[:start])))
    return lines[:start] + lines[end:], segments, keys


_SEGMENT = "[[segment]]"


def _json_tables(block: list[str]) -> list[dict[str, Any]] | None:
    """The ``[[segment]]`` tables of ``block`` read by the JSON reader at once, when each
    is the header alone on its line and lines ``key = value`` (one space each side):
    ``"key":value`` members of JSON objects. None, for the line-by-line reader, when
    anything else is there (a comment, another spelling, a tab, a backslash, DEL, a list
    or a table, ``null``, JSON's ``NaN`` or ``Infinity``, a key that is not a bare TOML
    key or given twice). What remains is read alike by both: a JSON number is a TOML
    number of the same value and type, a JSON string without escapes or control
    characters a TOML basic string, ``true`` and ``false`` the same."""
    body = [line for line in block if line]
    headers = body.count(_SEGMENT)
    if not headers or body[0] != _SEGMENT or len(body) == headers:
        return None
    text = "\n".join(body)
    pairs = len(body) - headers
    if (
        text.count(" = ") != pairs
        or text.count("[") != 2 * headers
        or text.count("]") != 2 * headers
        or any(c in text for c in ("\\", "\t", "\x7f", "{", "}"))
    ):
        return None
    inside = text[len(_SEGMENT) + 1 :]
    members = inside.replace(" = ", '":').replace(f"\n{_SEGMENT}\n", '},{"').replace("\n", ',"')
    try:
        tables = json.loads('[{"' + members + "}]", parse_constant=_no_constant)
    except (ValueError, RecursionError):
        return None
    if len(tables) != headers or sum(map(len, tables)) != pairs:
        return None  # an empty table, a key given twice: the line-by-line reader's
    if not all(_BARE_KEY.fullmatch(k) for k in set().union(*tables)):
        return None
    if not all(type(v) in _PLAIN for table in tables for v in table.values()):
        return None  # null, a list, a table
    return tables


_BARE_KEY = re.compile(_KEY)
_PLAIN = frozenset((int, float, str, bool))


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a TOML value")


def _tables_line_by_line(block: list[str]) -> list[dict[str, Any]] | None:
    """The ``[[segment]]`` tables of ``block`` (its first line the header), each line a
    plain ``key = value`` of :data:`_LINE`, a header or blank; None otherwise."""
    segments: list[dict[str, Any]] = []
    pairs: list[tuple[str, str]] = []
    for line in block[1:]:
        match = _LINE.fullmatch(line)
        if match is not None:
            pairs.append((match[1], match[2]))
        elif _HEADER.fullmatch(line):
            if (table := _table(pairs)) is None:
                return None
            segments.append(table)
            pairs = []
        elif not _BLANK.fullmatch(line):
            return None
    if (table := _table(pairs)) is None:
        return None
    segments.append(table)
    return segments


def _inline(lines: list[str]) -> Found | None:
    """A root ``segment = [`` array of one inline table a line, and the other lines."""
    start = next((i for i, line in enumerate(lines) if _OPEN.fullmatch(line)), None)
    if start is None:
        return None
    if not all(_LINE.fullmatch(line) or _BLANK.fullmatch(line) for line in lines[:start]):
        return None  # at the root, after plain keys only
    insides: list[str] = []
    comma = True
    for end in range(start + 1, len(lines)):
        line = lines[end]
        if line[:1] == "]" and _CLOSE.fullmatch(line):  # the close starts its line
            segments = _inline_tables(insides)
            if segments is None:
                return None
            keys = sum(1 for line in lines[:start] if _LINE.fullmatch(line))
            return lines[:start] + lines[end + 1 :], segments, keys
        match = _INLINE_PAIRS.fullmatch(line)
        if match is None:
            if _BLANK.fullmatch(line):
                continue
            return None  # another value, or a table that is not plain pairs
        if not comma:  # two tables without a comma between them
            return None
        insides.append(match[1])
        comma = bool(match[2])
    return None


def _inline_tables(insides: list[str]) -> list[dict[str, Any]] | None:
    """The inline tables of ``insides``, each the plain pairs of :data:`_INLINE_PAIRS`;
    None when a key is given twice (tomllib's error).

    Without quotes, comments or plus signs, the pairs are the members of JSON objects
    but for the keys' spelling (a TOML number of :data:`_VALUE` without a ``+`` is a JSON
    number of the same value and type; ``true`` and ``false`` are JSON's): they are read
    at once by the JSON reader, a key given twice found by counting the ``=``. With any
    of those characters, the tables are read pair by pair."""
    joined = "\n".join(insides)  # no inside holds a newline
    if any(c in joined for c in "\"'#+"):
        return _tables_pair_by_pair(insides)
    if not insides:
        return []
    # "distance = 600, slope = -2.5" -> {"distance":600,"slope":-2.5}: spaces and tabs
    # are only around keys and values, a comma or an equals sign only between them
    block = joined.replace(" ", "").replace("\t", "")
    block = block.replace(",", ',"').replace("=", '":').replace("\n", '},{"')
    tables: list[dict[str, Any]] = json.loads('[{"' + block + "}]")
    # each pair has one "=" and a table no more keys than pairs: the counts are equal
    # for every table only when their sums are (a key twice: tomllib's error)
    if len(tables) != len(insides) or sum(map(len, tables)) != joined.count("="):
        return None
    return tables


def _tables_pair_by_pair(insides: list[str]) -> list[dict[str, Any]] | None:
    """:func:`_inline_tables` read a pair at a time (:func:`_pairs`, :func:`_table`)."""
    tables: list[dict[str, Any]] = []
    for inside in insides:
        pairs = _pairs(inside)
        if pairs is None or (table := _table(pairs)) is None:
            return None
        tables.append(table)
    return tables
