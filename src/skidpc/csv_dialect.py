"""The dialect of a CSV file that a person wrote or a spreadsheet exported: commas between
cells and decimal points, or semicolons between cells and decimal commas (``237,7``), as a
spreadsheet in a decimal-comma locale exports it. Read by ``skidpc calibrate`` (a time
study) and ``skidpc batch`` (a table of variants)."""

from __future__ import annotations

import re

#: A number written with a decimal comma, alone in its cell (``-16,3``).
_DECIMAL_COMMA = re.compile(r"^(\s*[+-]?\d+),(\d+\s*)$")


def semicolons(header: str) -> bool:
    """True when the header line has more semicolons than commas: cells separated by
    semicolons, numbers with decimal commas."""
    return header.count(";") > header.count(",")


def decimal_points(rows: list[list[str]]) -> list[list[str]]:
    """The rows of a semicolon-separated file with the decimal comma of each number alone
    in its cell written as a point (``-16,3`` -> ``-16.3``); any other text as it is."""
    return [[_DECIMAL_COMMA.sub(r"\1.\2", cell) for cell in row] for row in rows]
