"""Batch tables on disk: CSV or Parquet in; CSV, Parquet or xlsx out."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from ..extras import require

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

TABLE_SUFFIXES = (".csv", ".parquet", ".pq")
OUTPUT_SUFFIXES = (".csv", ".parquet", ".xlsx")


class TableError(ValueError):
    """The table itself cannot be run (unreadable, empty, a column that is no field path,
    no scenario for its rows): nothing is computed. ``problems`` are the lines to print."""

    def __init__(self, problems: Sequence[str]) -> None:
        self.problems = list(problems)
        super().__init__("; ".join(self.problems))


# --------------------------------------------------------------------------- files
def read_table(path: str | Path) -> pd.DataFrame:
    """A batch table from a CSV or Parquet file (by its suffix); raises :class:`TableError`."""
    import pandas as pd

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in TABLE_SUFFIXES:
        raise TableError([f"{path}: give a .csv or .parquet table"])
    try:
        if suffix == ".csv":
            table = pd.read_csv(path, skipinitialspace=True, **_csv_dialect(path))
        else:
            require("pyarrow")  # pandas' own message names no extra
            table = pd.read_parquet(path)
    except FileNotFoundError:
        raise TableError([f"{path}: file not found"]) from None
    except (OSError, ValueError, UnicodeDecodeError) as exc:  # pandas and pyarrow parse errors
        raise TableError([f"{path}: cannot be read as a table ({exc})"]) from None
    if table.empty:
        raise TableError([f"{path}: the table has no rows"])
    return table


def _csv_dialect(path: Path) -> dict[str, str]:
    """Semicolons between cells and decimal commas when the header has more semicolons
    than commas (a spreadsheet's export in a decimal-comma locale), else pandas' own."""
    from ..csv_dialect import semicolons

    with path.open(encoding="utf-8-sig", errors="replace") as handle:
        header = handle.readline()
    return {"sep": ";", "decimal": ","} if semicolons(header) else {}


def write_table(frame: pd.DataFrame, path: Path) -> None:
    """Write ``frame`` as CSV, Parquet or xlsx (by the suffix) to ``path`` as it is; the
    command line writes to a temporary name and renames (see :mod:`skidpc.cli.batch`)."""
    suffix = path.suffix.lower()
    if suffix == ".csv":
        frame.to_csv(path, index=False)
    elif suffix in (".parquet", ".pq"):
        require("pyarrow")
        frame.to_parquet(path, index=False)
    elif suffix == ".xlsx":
        frame.to_excel(path, index=False, engine="openpyxl", sheet_name="batch")
    else:
        raise TableError([f"{path}: write a .csv, .parquet or .xlsx file"])
