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
    OutputOption,
    OutputUnitsOption,
    TableJsonOption,
    console,
    emit,
    exit_for,
    fail_invalid,
    load_all,
    load_machines,
)


def unknown_preset(names: list[str], known: list[str]) -> str:
    """A bad ``--preset`` named as the command-line option it is, with near names."""
    import difflib

    lines = []
    for name in names:
        near = difflib.get_close_matches(name, known, n=3, cutoff=0.5)
        hint = f"; did you mean {', '.join(near)}?" if near else ""
        lines.append(f"--preset {name}: no catalogue machine of that name{hint}")
    lines.append("(skidpc vehicles lists the catalogue)")
    return "\n".join(lines)


def per_preset(option: str, values: list[str] | None, presets: list[str]) -> dict[str, float]:
    """``--cost NAME=VALUE`` (or plain values in --preset order) as name -> value."""
    out: dict[str, float] = {}
    plain = [v for v in values or [] if "=" not in v]
    if plain and len(plain) != len(presets):
        raise fail_invalid(f"{option}: give one value per --preset ({len(presets)}), or NAME=VALUE")
    pairs = list(zip(presets, plain, strict=False))
    pairs += [tuple(v.split("=", 1)) for v in values or [] if "=" in v]  # type: ignore[misc]
    for name, text in pairs:
        if name not in presets:
            raise fail_invalid(f"{option} {name}=…: {name} is not one of the --preset machines")
        try:
            value = float(text)
        except ValueError:
            raise fail_invalid(f"{option} {name}={text}: not a number") from None
        if value < 0 or (option == "--cost" and value == 0):
            raise fail_invalid(f"{option} {name}={text}: must be positive")
        out[name] = value
    return out


def compare_command(
    scenario: Annotated[Path, typer.Argument(help="The trail (a scenario file).")],
    presets: Annotated[
        list[str], typer.Option("--preset", help="A catalogue machine; give two or more.")
    ],
    costs: Annotated[
        list[str] | None,
        typer.Option(
            "--cost",
            help="Hourly cost ($/hr) of a machine: NAME=VALUE, or VALUE in --preset order "
            "(default: the catalogue's estimate).",
        ),
    ] = None,
    turn_weights: Annotated[
        list[str] | None,
        typer.Option(
            "--turn-weight",
            help="Turn weight (the scenario's units) of a machine: NAME=VALUE, or VALUE in "
            "--preset order (default: the catalogue's payload).",
        ),
    ] = None,
    units: OutputUnitsOption = None,
    fmt: TableJsonOption = "table",
    catalog: CatalogOption = None,
) -> None:
    """Run one trail with several catalogue machines, side by side (best value marked),
    each at its own hourly cost and payload."""
    from ..compare import compare, machine_operation, with_machine
    from ..scenario import ScenarioError, read_raw

    if len(presets) < 2:
        raise fail_invalid("give at least two machines: --preset A --preset B")
    machines = load_machines(catalog)
    unknown = [p for p in presets if p not in machines]
    if unknown:
        raise fail_invalid(unknown_preset(unknown, sorted(machines)))
    cost_of = per_preset("--cost", costs, presets)
    weight_of = per_preset("--turn-weight", turn_weights, presets)
    from .files import check_files

    check_files([scenario])
    ((path, sc),) = load_all([scenario], catalog)  # the trail itself must be valid
    raw = read_raw(path)

    def lookup(name: str) -> dict[str, object] | None:
        m = machines.get(name)
        return dict(m.vehicle) if m else None

    scenarios, origins, problems = [], [], []
    for name in presets:
        op, origin = machine_operation(
            machines[name].operation, sc.units, cost_of.get(name), weight_of.get(name)
        )
        try:
            scenarios.append((name, with_machine(raw, name, lookup, str(path), op)))
            origins.append(origin)
        except ScenarioError as exc:
            problems.append(exc.report())
    if problems:
        raise fail_invalid("\n".join(problems))
    comparison = compare(scenarios, units, origins)
    if fmt == "json":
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
    fmt: Annotated[Format, typer.Option("--format", help="table, json or xlsx.")] = "table",
    output: OutputOption = None,
    catalog: CatalogOption = None,
) -> None:
    """Report each trail of a sale unit and the unit's volume-weighted production and cost."""
    from ..catalogue import resolver
    from ..sale_unit import analyse_unit, load_unit
    from ..scenario import ScenarioError
    from .files import check_files

    if output is not None and output.suffix.lower() == ".xlsx":
        fmt = "xlsx"
    check_files([file], [("-o", output)])  # missing, empty, binary input; -o onto it
    try:
        unit_file, scenarios = load_unit(file, resolver(catalog))
    except ScenarioError as exc:
        raise fail_invalid(exc.report()) from None
    unit = analyse_unit(unit_file, scenarios)
    trails = [t.trail for t in unit.trails]
    if fmt == "json":
        emit(json.dumps(unit.to_dict(), indent=2, allow_nan=False) + "\n", output)
    elif fmt == "xlsx":
        from ..export import write_workbook

        if output is None:
            raise fail_invalid("--format xlsx needs -o FILE.xlsx")
        write_workbook(trails, output, unit)
    elif fmt == "csv":
        raise fail_invalid("unit reports are table, json or xlsx")
    else:
        from ..report import sale_unit_table

        out = console()
        out.print(sale_unit_table(unit, unit.title or str(file)))
        for t in unit.trails:
            if t.trail.result.error is not None:
                out.print(f"{t.name}: {t.trail.result.error.message}", style="red", markup=False)
    raise exit_for(trails)
