"""``skidpc compare`` (one trail, several machines) and ``skidpc unit`` (a sale unit)."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path
from typing import Annotated, Any

import typer

from .common import (
    CatalogOption,
    Format,
    OutputOption,
    OutputUnitsOption,
    TableFormat,
    emit,
    exit_for,
    fail_invalid,
    load_all,
    load_machines,
    output_format,
    say,
    show,
    wrote,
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
    fmt: Annotated[
        TableFormat | None,
        typer.Option("--format", help="table, json or csv (default: what -o's name ends in)."),
    ] = None,
    output: OutputOption = None,
    catalog: CatalogOption = None,
) -> None:
    """Run one trail with several catalogue machines, side by side (best value marked),
    each at its own hourly cost and payload."""
    from ..compare import compare, machine_operation, with_machine
    from ..scenario import ScenarioError, read_raw

    fmt = output_format(fmt, output, ("table", "json", "csv"))  # type: ignore[assignment]

    if len(presets) < 2:
        raise fail_invalid("give at least two machines: --preset A --preset B")
    machines = load_machines(catalog)
    unknown = [p for p in presets if p not in machines]
    if unknown:
        raise fail_invalid(unknown_preset(unknown, sorted(machines)))
    cost_of = per_preset("--cost", costs, presets)
    weight_of = per_preset("--turn-weight", turn_weights, presets)
    from .files import check_files

    check_files([scenario], [("-o", output)], catalog=catalog)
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
    comparison = replace(compare(scenarios, units, origins), source=str(path))
    if fmt == "json":
        emit(json.dumps(comparison.to_dict(), indent=2, allow_nan=False) + "\n", output)
    elif fmt == "csv":
        from ..csv_tables import comparison_csv

        emit(comparison_csv(comparison.to_dict()), output)
    else:
        from ..report import comparison_table

        show(comparison_table(comparison, str(path)), output)
    _errors([(t.source, t.result) for t in comparison.trails])
    raise exit_for(comparison.trails)


def _errors(results: list[tuple[str, Any]]) -> None:
    """Each failed run's error, one red line on stderr (whatever the output)."""
    for source, result in results:
        if result.error is not None:
            say(f"{source}: {result.error.message}", "red", stderr=True)


def unit_command(
    file: Annotated[Path, typer.Argument(help="Sale-unit file (.toml or .json).")],
    fmt: Annotated[
        Format | None,
        typer.Option(
            "--format", help="table, json, csv or xlsx (default: what -o's name ends in)."
        ),
    ] = None,
    output: OutputOption = None,
    catalog: CatalogOption = None,
) -> None:
    """Report each trail of a sale unit and the unit's volume-weighted production and cost."""
    from ..catalogue import resolver
    from ..sale_unit import analyse_unit, load_unit
    from ..scenario import ScenarioError
    from .files import check_files

    fmt = output_format(fmt, output, ("table", "json", "csv", "xlsx"))  # type: ignore[assignment]
    check_files([file], [("-o", output)], catalog=catalog)  # a bad input; -o onto it
    try:
        unit_file, scenarios = load_unit(file, resolver(catalog))
    except ScenarioError as exc:
        raise fail_invalid(exc.report()) from None
    # the trails' scenario files are inputs too (read, so -o is checked only now)
    read = [file.parent / t.scenario for t in unit_file.trail if t.scenario is not None]
    words = "a trail scenario of the sale unit"
    check_files([], [("-o", output)], others=[(f, words) for f in read], catalog=catalog)
    unit = replace(analyse_unit(unit_file, scenarios), source=str(file))
    trails = [t.trail for t in unit.trails]
    if fmt == "json":
        emit(json.dumps(unit.to_dict(), indent=2, allow_nan=False) + "\n", output)
    elif fmt == "xlsx":
        from ..export import write_workbook

        if output is None or output.suffix.lower() != ".xlsx":
            raise fail_invalid("--format xlsx needs -o FILE.xlsx")
        try:
            write_workbook(trails, output, unit)
        except OSError as exc:
            raise fail_invalid(f"{output}: cannot write ({exc.strerror})") from None
        wrote(output)
    elif fmt == "csv":
        from ..csv_tables import sale_unit_csv

        emit(sale_unit_csv(unit.to_dict()), output)
    else:
        from ..report import sale_unit_table

        show(sale_unit_table(unit, unit.title or str(file)), output)
    _errors([(t.name, t.trail.result) for t in unit.trails])
    raise exit_for(trails)
