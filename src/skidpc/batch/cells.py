"""Cells of a batch table as the scenario takes them: empty, numbers, booleans, text."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from ..scenario.paths import parse_path

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

#: Text fields a sweep varies; any other text value is part of the row's base.
SWEPT_TEXT = {"soil", "traffic"}


def is_missing(value: Any) -> bool:
    return value is None or (isinstance(value, float) and math.isnan(value)) or value is np.nan


def read_cell(value: Any) -> Any:
    """A cell as the scenario takes it: None when empty, a number or a boolean when it reads
    as one (CSV cells of a column with a text value are text), else the text."""
    if isinstance(value, np.generic):
        value = value.item()
    if is_missing(value):
        return None
    if isinstance(value, float) and value.is_integer() and abs(value) < 2.0**53:
        return int(value)  # a whole number in a column pandas read as float (empty cells)
    if isinstance(value, str):
        text = value.strip()
        if text == "":
            return None
        if text.lower() in ("true", "false"):
            return text.lower() == "true"
        for number in (int, float):
            try:
                return number(text)
            except ValueError:
                pass
        return text
    try:
        import pandas as pd

        if value is pd.NA:
            return None
    except ImportError:  # pragma: no cover - pandas is a dependency
        pass
    return value


def is_numeric(column: pd.Series) -> bool:
    """A column of numbers or booleans only (no cell to read as text)."""
    return column.dtype.kind in "biuf"


@dataclass(frozen=True)
class Cells:
    """One column's cells: which rows give a swept value, and each row's fixed text value
    (None where there is none; ``fixed`` is None for a numeric column, which has none)."""

    given: npt.NDArray[np.bool_]
    fixed: list[Any] | None

    @staticmethod
    def of(path: str, column: pd.Series) -> Cells:
        if is_numeric(column):
            return Cells(np.asarray(column.notna().to_numpy(), dtype=bool), None)
        cells = [read_cell(v) for v in column.tolist()]
        fixed = [c if is_fixed(path, c) else None for c in cells]
        given = [c is not None and f is None for c, f in zip(cells, fixed, strict=True)]
        return Cells(np.asarray(given, dtype=bool), fixed)


def column_values(column: pd.Series, rows: npt.NDArray[np.intp]) -> npt.NDArray[Any]:
    """The cells of ``rows`` (all given) as the array a sweep takes: bool, int (every
    value whole), float or text."""
    if not is_numeric(column):
        return sweep_values([read_cell(v) for v in column.to_numpy()[rows]])
    x = column.to_numpy()[rows]
    whole = x.dtype.kind == "f" and x.size and np.all(np.isfinite(x))
    if whole and np.all((x == np.round(x)) & (np.abs(x) < 2.0**53)):
        return x.astype(np.int64)  # whole numbers, as typed (a CSV column with blanks)
    return x


def is_fixed(path: str, value: Any) -> bool:
    """A text value that is not swept (it changes the base: suspension, traction model…)."""
    return isinstance(value, str) and parse_path(path).field not in SWEPT_TEXT


def name_of(value: Any) -> str | None:
    value = read_cell(value)
    if value is None:
        return None
    return str(int(value)) if isinstance(value, float) and value.is_integer() else str(value)


def sweep_values(cells: list[Any]) -> npt.NDArray[Any]:
    """A part's cells of one column as the array a sweep takes (bool, int, float or text)."""
    numbers = [c for c in cells if isinstance(c, int | float) and not isinstance(c, bool)]
    try:
        if all(isinstance(c, bool) for c in cells):
            return np.asarray(cells, dtype=bool)
        if len(numbers) == len(cells):
            integral = all(isinstance(c, int) for c in cells)
            return np.asarray(cells, dtype=np.int64 if integral else float)
    except OverflowError:  # an integer beyond int64: the loader words the refusal
        pass
    return np.asarray(cells, dtype=object)


def covers(given: str, other: str) -> bool:
    """The column ``given`` sets the field ``other`` (``segment[*].x`` sets every
    ``segment[j].x``)."""
    a, b = parse_path(given), parse_path(other)
    same = (a.section, a.field) == (b.section, b.field)
    return same and (a.index == "*" or a.index == b.index)
