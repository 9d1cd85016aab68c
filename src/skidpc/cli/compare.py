"""``skidpc compare`` (one trail, several machines) and ``skidpc unit`` (a sale unit)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

from .common import (
    CatalogOption,
    Format,
    ListFormat,
    Units,
    console,
    emit,
    exit_for,
    fail_invalid,
    load_all,
)


def compare_command(
    scenario: Annotated[Path, typer.Argument(help="The trail (a scenario file).")],
    presets: Annotated[
        list[str], typer.Option("--preset", help="A catalogue machine; give two or more.")
    ],
    units: Annotated[Units | None, typer.Option("--units", help="Units of the output.")] = None,
    fmt: Annotated[ListFormat, typer.Option("--format", help="table or json.")] = ListFormat.table,
    catalog: CatalogOption = None,
) -> None:
    """Run one trail with several catalogue machines, side by side (best value marked)."""
    from ..catalogue import resolver
    from ..compare import compare, with_machine
    from ..scenario import ScenarioError, read_raw

    if len(presets) < 2:
        raise fail_invalid("give at least two machines: --preset A --preset B")
    ((path, _),) = load_all([scenario], catalog)  # the trail itself must be valid
    raw = read_raw(path)
    presets_resolver = resolver(catalog)
    scenarios, problems = [], []
    for name in presets:
        try:
            scenarios.append((name, with_machine(raw, name, presets_resolver, str(path))))
        except ScenarioError as exc:
            problems.append(exc.report())
    if problems:
        raise fail_invalid("\n".join(problems))
    comparison = compare(scenarios, units.value if units else None)
    if fmt is ListFormat.json:
        sys.stdout.write(json.dumps(comparison.to_dict(), indent=2, allow_nan=False) + "\n")
    else:
        from ..report import comparison_table

        out = console()
        out.print(comparison_table(comparison, str(path)))
        for t in comparison.trails:
            if t.result.error is not None:
                out.print(f"{t.source}: {t.result.error.message}", style="red", markup=False)
    raise exit_for(comparison.trails)


def unit_command(
    file: Annotated[Path, typer.Argument(help="Sale-unit file (.toml or .json).")],
    fmt: Annotated[Format, typer.Option("--format", help="table, json or xlsx.")] = Format.table,
    output: Annotated[
        Path | None, typer.Option("-o", "--output", help="Write to this file.")
    ] = None,
    catalog: CatalogOption = None,
) -> None:
    """Report each trail of a sale unit and the unit's volume-weighted production and cost."""
    from ..catalogue import resolver
    from ..sale_unit import analyse_unit, load_unit
    from ..scenario import ScenarioError

    if output is not None and output.suffix.lower() == ".xlsx":
        fmt = Format.xlsx
    try:
        unit_file, scenarios = load_unit(file, resolver(catalog))
    except ScenarioError as exc:
        raise fail_invalid(exc.report()) from None
    unit = analyse_unit(unit_file, scenarios)
    trails = [t.trail for t in unit.trails]
    if fmt is Format.json:
        emit(json.dumps(unit.to_dict(), indent=2, allow_nan=False) + "\n", output)
    elif fmt is Format.xlsx:
        from ..export import write_workbook

        if output is None:
            raise fail_invalid("--format xlsx needs -o FILE.xlsx")
        write_workbook(trails, output, unit)
    elif fmt is Format.csv:
        raise fail_invalid("unit reports are table, json or xlsx")
    else:
        from ..report import sale_unit_table

        out = console()
        out.print(sale_unit_table(unit, unit.title or str(file)))
        for t in unit.trails:
            if t.trail.result.error is not None:
                out.print(f"{t.name}: {t.trail.result.error.message}", style="red", markup=False)
    raise exit_for(trails)
