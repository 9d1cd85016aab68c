"""``skidpc maxload``: the largest turn weight the machine can carry on the trail (C-3)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .common import (
    EXIT_MODEL_ERROR,
    EXIT_OK,
    CatalogOption,
    OutputOption,
    OutputUnitsOption,
    TableFormat,
    emit,
    fail_invalid,
    load_all,
    output_format,
    show,
)
from .files import check_files


def maxload_command(
    file: Annotated[Path, typer.Argument(help="Scenario file (.toml or .json).")],
    units: OutputUnitsOption = None,
    fmt: Annotated[
        TableFormat | None,
        typer.Option("--format", help="table, json or csv (default: what -o's name ends in)."),
    ] = None,
    output: OutputOption = None,
    catalog: CatalogOption = None,
) -> None:
    """The maximum load for the conditions: the largest turn weight every segment lets
    through (with the scenario's [max_load] limits, or their defaults), what binds it and
    where, the smallest load that passes when there is one, and each segment's own.
    Exit 1 when no load passes."""
    from ..api import max_load
    from ..report import max_load_table

    fmt = output_format(fmt, output, ("table", "json", "csv"))  # type: ignore[assignment]
    check_files([file], [("-o", output)])
    ((path, sc),) = load_all([file], catalog)
    system = units or sc.units
    from ..analysis.maxload import MaxLoadBudgetError

    try:
        found = max_load(sc, system)
    except MaxLoadBudgetError as exc:  # refused before anything is evaluated
        raise fail_invalid(f"{path}: {exc.problems[0]}") from None
    if fmt == "json":
        from ..results import provenance
        from ..writers import json_text

        data = {"units": system, **found.model_dump()}
        data.update(provenance(found.quantity_units(system), str(path)))
        emit(json_text(data, allow_nan=True) + "\n", output)
    elif fmt == "csv":
        from ..csv_tables import max_load_csv

        emit(max_load_csv(found, system), output)
    else:
        show(max_load_table(found, system, f"{path}: maximum load"), output)
    raise typer.Exit(EXIT_OK if found.turn_weight is not None else EXIT_MODEL_ERROR)
