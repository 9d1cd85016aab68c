"""``skidpc maxload``: the largest turn weight the machine can carry on the trail (C-3)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

from .common import (
    EXIT_MODEL_ERROR,
    EXIT_OK,
    CatalogOption,
    OutputUnitsOption,
    TableJsonOption,
    console,
    load_all,
)
from .files import check_files


def maxload_command(
    file: Annotated[Path, typer.Argument(help="Scenario file (.toml or .json).")],
    units: OutputUnitsOption = None,
    fmt: TableJsonOption = "table",
    catalog: CatalogOption = None,
) -> None:
    """The maximum load for the conditions: the largest turn weight every segment lets
    through (with the scenario's [max_load] limits, or their defaults), what binds it and
    where, the smallest load that passes when there is one, and each segment's own.
    Exit 1 when no load passes."""
    from ..api import max_load
    from ..report import max_load_table

    check_files([file])
    ((path, sc),) = load_all([file], catalog)
    system = units or sc.units
    found = max_load(sc, system)
    if fmt == "json":
        sys.stdout.write(json.dumps({"units": system, **found.model_dump()}, indent=2) + "\n")
    else:
        console().print(max_load_table(found, system, f"{path}: maximum load"))
    raise typer.Exit(EXIT_OK if found.turn_weight is not None else EXIT_MODEL_ERROR)
