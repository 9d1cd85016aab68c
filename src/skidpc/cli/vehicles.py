"""``skidpc vehicles`` (list, ``show NAME``) and ``skidpc new`` (a scenario template)."""

from __future__ import annotations

import json
import sys
from typing import TYPE_CHECKING, Annotated, Any

import typer

from .common import (
    CatalogOption,
    CatalogueFormat,
    Command,
    Group,
    Kind,
    OutputOption,
    Units,
    console,
    emit,
    fail_invalid,
    load_machines,
)

if TYPE_CHECKING:  # pragma: no cover
    from rich.table import Table

    from ..catalogue import Machine


def new_command(
    kind: Annotated[Kind, typer.Option("--kind", help="Vehicle kind.")],
    preset: Annotated[
        str | None, typer.Option("--preset", help="Start from this catalogue machine.")
    ] = None,
    units: Annotated[Units, typer.Option("--units", help="Units of the template.")] = "us",
    output: OutputOption = None,
    catalog: CatalogOption = None,
) -> None:
    """Write a commented scenario template, with the unit beside each field."""
    from ..templates import scenario_template

    machine = None
    if preset is not None:
        machines = load_machines(catalog)
        if preset not in machines:
            raise fail_invalid(
                f"--preset {preset!r}: no catalogue machine of that name (see 'skidpc vehicles')"
            )
        machine = machines[preset]
        if machine.kind != kind:
            raise fail_invalid(f"--preset {preset!r} is a {machine.kind}, not a {kind}")
    text = scenario_template(kind, units, machine.vehicle if machine else None, preset)
    if output is not None and output.exists():
        raise fail_invalid(f"{output}: already exists; not overwritten")
    emit(text, output)


vehicles_app = typer.Typer(help="The vehicle catalogue.", no_args_is_help=False, cls=Group)


def _catalogue_table(machines: dict[str, Machine]) -> Table:
    from rich.table import Table

    table = Table(
        title="skidpc vehicle catalogue (US units)",
        title_justify="left",
        caption="Sources and estimates, field by field: skidpc vehicles show NAME",
        caption_justify="left",
    )
    for col, justify in (
        ("Name", "left"),
        ("Kind", "left"),
        ("Weight (lb)", "right"),
        ("Power (hp)", "right"),
        ("$/hr", "right"),
        ("Payload (lb)", "right"),
    ):
        table.add_column(col, justify=justify, no_wrap=True)  # type: ignore[arg-type]
    for m in sorted(machines.values(), key=lambda m: (m.kind, m.name)):
        table.add_row(
            m.name,
            m.kind,
            f"{m.vehicle.get('weight', 0):,.0f}",
            f"{m.vehicle.get('engine_power', 0):,.0f}",
            _default(m, "operating_cost"),
            _default(m, "turn_weight"),
        )
    return table


def _default(m: Machine, key: str) -> str:
    """A machine's comparison default (``[catalogue.operation]``), ``est.`` if estimated."""
    v = m.operation.get(key)
    if v is None:
        return "—"
    return f"{v:,.0f}{' est.' if f'operation.{key}' in m.estimates else ''}"


@vehicles_app.callback(invoke_without_command=True)
def vehicles_list(
    ctx: typer.Context,
    fmt: Annotated[
        CatalogueFormat, typer.Option("--format", help="table, json or markdown.")
    ] = "table",
    kind: Annotated[Kind | None, typer.Option("--kind", help="Only machines of this kind.")] = None,
    catalog: CatalogOption = None,
) -> None:
    """List the catalogue: name, kind, weight, power, and the hourly cost and payload a
    comparison uses (each machine's sources: vehicles show NAME)."""
    if ctx.invoked_subcommand is not None:
        ctx.obj = catalog
        return
    machines = load_machines(catalog)
    if kind is not None:
        machines = {n: m for n, m in machines.items() if m.kind == kind}
    if fmt == "markdown":
        from ..catalogue import markdown_table

        sys.stdout.write(markdown_table(machines))
    elif fmt == "json":
        from ..catalogue import catalogue_json

        sys.stdout.write(json.dumps(catalogue_json(machines), indent=2) + "\n")
    else:
        console().print(_catalogue_table(machines))


def _significant(tree: Any, digits: int) -> Any:
    """Floats of a nested table rounded to ``digits`` significant digits (for display)."""
    if isinstance(tree, dict):
        return {k: _significant(v, digits) for k, v in tree.items()}
    if isinstance(tree, list):
        return [_significant(v, digits) for v in tree]
    if isinstance(tree, float):
        return float(f"{tree:.{digits}g}")
    return tree


@vehicles_app.command("show", cls=Command)
def vehicles_show(
    ctx: typer.Context,
    name: Annotated[str, typer.Argument(help="Catalogue name (see 'skidpc vehicles').")],
    units: Annotated[Units, typer.Option("--units", help="Units of the table.")] = "us",
    output: OutputOption = None,
    catalog: CatalogOption = None,
) -> None:
    """Print one catalogue machine in full, as a scenario [vehicle] table (or write it
    with -o)."""
    import tomli_w

    from .files import check_files

    check_files([], [("-o", output)])

    machines = load_machines(catalog or ctx.obj)
    if name not in machines:
        import difflib

        from ..scenario.errors import shown as echoed

        near = difflib.get_close_matches(name, list(machines), n=3)
        hint = f"; did you mean {', '.join(near)}?" if near else ""
        raise fail_invalid(f"no catalogue machine named {echoed(name)}{hint}")
    m = machines[name]
    lines = [f"# {m.label}", f"# source: {m.source}"]
    lines += [f"# published {k}: {v}" for k, v in m.sources.items()]
    lines += [f"# estimated {k}: {v}" for k, v in m.estimates.items()]
    if m.operation:
        weight = m.operation.get("turn_weight")
        if weight is not None and units == "si":
            from ..units import input_from_us

            weight = input_from_us(weight, "weight", "si")
        shown = {"operating_cost": m.operation.get("operating_cost"), "turn_weight": weight}
        unit = {"operating_cost": "$/hr", "turn_weight": "kg" if units == "si" else "lb"}
        lines.append(
            "# compared at (skidpc compare, the page; --cost/--turn-weight to change): "
            + ", ".join(f"{k} = {v:,.6g} {unit[k]}" for k, v in shown.items() if v is not None)
        )
    vehicle = m.vehicle
    if units == "si":
        from ..scenario import vehicle_from_us

        lines.append(
            '# values in SI units (6 significant digits): for a scenario with units = "si"'
        )
        vehicle = _significant(vehicle_from_us(m.vehicle, "si"), 6)
    lines.append(tomli_w.dumps({"vehicle": vehicle}))
    emit("\n".join(lines), output)
