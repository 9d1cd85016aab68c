"""Batch tables on disk: CSV or Parquet in; CSV, Parquet or xlsx out."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from ..extras import require

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from ..units import UnitSystem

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


def with_units(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` (of :func:`skidpc.batch.run_batch`) with the unit in the name of every
    result column whose name does not already say it: ``turn_weight_lb``,
    ``turn_time_min``, ``max_load_kg``, ``mc.travel_time_min.p95``. A column whose unit
    depends on the row's unit system, in a table of both systems, becomes two: the US
    rows' values under the US name (``turn_weight_lb``), the SI rows' under the SI name
    (``turn_weight_kg``), empty in the other system's rows. The input columns (field paths,
    in each row's own units, as the table gave them) keep their names."""
    systems: list[UnitSystem] = [s for s in ("us", "si") if (frame["units"] == s).any()]
    rows_of = {s: frame["units"] == s for s in systems} if len(systems) > 1 else {}
    columns: dict[str, pd.Series] = {}
    for name in frame.columns:
        units = {s: u for s in systems if (u := _result_unit(name, s)) is not None}
        if not units:
            columns[name] = frame[name]
        elif len(set(units.values())) == 1:
            columns[_named(name, next(iter(units.values())))] = frame[name]
        else:
            for system, unit in units.items():
                columns[_named(name, unit)] = frame[name].where(rows_of[system])
    import pandas as pd

    return pd.DataFrame(columns)


def _mc_parts(name: str) -> tuple[str, str] | None:
    """(summary field, statistic) of an ``mc.FIELD.STAT`` column; None for another."""
    if name.startswith("mc.") and name.count(".") == 2:
        _, field, stat = name.split(".")
        return field, stat
    return None


def _result_unit(name: str, system: UnitSystem) -> str | None:
    """The unit of result column ``name`` in ``system`` when its name does not say it
    (None for an input column, a count, a flag, or a name such as ``cost_per_mbf``)."""
    from ..results import Summary
    from ..units import unit_of

    mc = _mc_parts(name)
    field = name if mc is None else mc[0]
    field = "turn_weight" if field == "max_load" else field  # the largest turn weight
    if "_per_" in field or field not in Summary.model_fields:
        return None
    return unit_of(Summary, field, system)


def _named(name: str, unit: str) -> str:
    mc = _mc_parts(name)
    return f"{name}_{unit}" if mc is None else f"mc.{mc[0]}_{unit}.{mc[1]}"


def write_table(frame: pd.DataFrame, path: Path) -> None:
    """Write ``frame`` (of :func:`skidpc.batch.run_batch`) as CSV, Parquet or xlsx (by the
    suffix) to ``path``, with the units in the result columns' names (:func:`with_units`);
    the command line writes to a temporary name and renames (see :mod:`skidpc.cli.batch`)."""
    frame = with_units(frame)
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
