"""``skidpc tires`` (the published tire ratings) and ``skidpc surfaces`` (the speed
ceilings of trail surfaces): the shipped data tables, with their sources."""

from __future__ import annotations

import json
from typing import Annotated

import typer

from .common import ListFormat, OutputOption, Units, emit, fail_invalid, wrote


def _out(text: str, output: OutputOption) -> None:
    emit(text, output)


def _check_output(output: OutputOption) -> None:
    """Exit 2 in one line when ``-o`` cannot be written, or is one of the user's files (a
    tire table of ``$SKIDPC_TIRES``, a catalogue machine)."""
    from .files import check_files

    check_files([], [("-o", output)])


def tires_command(
    size: Annotated[
        str | None, typer.Option("--size", help='Only this size, e.g. "23.1-26".')
    ] = None,
    units: Annotated[Units, typer.Option("--units", help="Units of the table.")] = "us",
    fmt: Annotated[ListFormat, typer.Option("--format", help="table or json.")] = "table",
    output: OutputOption = None,
) -> None:
    """The tire table: makers' published load per tire by inflation, with the source."""
    from ..tire_table import normalize_size, rows_of_size, tire_table
    from ..units import input_from_us, label

    _check_output(output)  # not onto $SKIDPC_TIRES' table, which this command reads
    rows = list(tire_table()) if size is None else rows_of_size(size)
    if size is not None and not rows:
        sizes = sorted({normalize_size(r.size) for r in tire_table()})
        raise fail_invalid(f"--size {size!r}: not in the tire table; sizes: {', '.join(sizes)}")
    p_unit, w_unit = label("pressure", units), label("weight", units)

    def shown(values: tuple[float, ...], kind: str) -> list[float]:
        return [round(input_from_us(v, kind, units), 1) for v in values]

    if fmt == "json":
        data = [
            {
                "size": r.size,
                "ply_rating": r.ply_rating,
                "load_index": r.load_index,
                "construction": r.construction,
                "tread": r.tread,
                "maker": r.maker,
                "service": r.service,
                f"pressures_{p_unit}": shown(r.pressures, "pressure"),
                f"loads_{w_unit}": shown(r.loads, "weight"),
                "source": r.source,
                "estimated": r.estimated,
            }
            for r in rows
        ]
        return _out(json.dumps(data, indent=2) + "\n", output)
    from rich.table import Table

    table = Table(title=f"skidpc tire table ({p_unit}, {w_unit} per tire)", title_justify="left")
    for col in ("Size", "Ply", "Tread", "Maker", "Service", "Load at pressure", "Source"):
        table.add_column(col, overflow="fold")
    for r in rows:
        pairs = zip(shown(r.pressures, "pressure"), shown(r.loads, "weight"), strict=True)
        table.add_row(
            r.size,
            "—" if r.ply_rating is None else f"{r.ply_rating:g}",
            r.tread,
            r.maker,
            r.service,
            ", ".join(f"{w:,.0f} @ {p:g}" for p, w in pairs),
            ("estimated: " if r.estimated else "") + r.source,
        )
    _print(table, output)


def surfaces_command(
    units: Annotated[Units, typer.Option("--units", help="Units of the table.")] = "us",
    fmt: Annotated[ListFormat, typer.Option("--format", help="table or json.")] = "table",
    output: OutputOption = None,
) -> None:
    """The trail-surface classes: speed ceilings from published observed speeds."""
    from ..surfaces import surfaces
    from ..units import input_from_us, label

    _check_output(output)
    unit = label("speed", units)
    rows = [(s, c) for s in surfaces().values() for c in s.families.values()]
    if fmt == "json":
        data = [
            {
                "surface": s.name,
                "label": s.label,
                "family": c.family,
                f"loaded_{unit}": round(input_from_us(c.loaded, "speed", units), 2),
                f"unloaded_{unit}": round(input_from_us(c.unloaded, "speed", units), 2),
                "statistic": c.statistic,
                "machines": c.machines,
                "source": c.source,
                "estimated": c.estimated,
                "verified": c.verified,
            }
            for s, c in rows
        ]
        return _out(json.dumps(data, indent=2) + "\n", output)
    from rich.table import Table

    table = Table(title=f"skidpc trail surfaces (speed ceilings, {unit})", title_justify="left")
    for col in ("Surface", "Family", "Loaded", "Unloaded", "Statistic", "Source"):
        table.add_column(col, overflow="fold")
    for s, c in rows:
        table.add_row(
            s.name,
            c.family,
            f"{input_from_us(c.loaded, 'speed', units):.1f}",
            f"{input_from_us(c.unloaded, 'speed', units):.1f}",
            c.statistic,
            ("estimated: " if c.estimated else "")
            + ("" if c.verified else "not checked against the paper: ")
            + c.source,
        )
    _print(table, output)


def terminal_times_command(
    fmt: Annotated[ListFormat, typer.Option("--format", help="table or json.")] = "table",
    output: OutputOption = None,
) -> None:
    """Published terminal times per turn by machine kind; the default of each kind marked."""
    from dataclasses import asdict

    from ..surfaces import terminal_times

    _check_output(output)
    rows = terminal_times()
    if fmt == "json":
        return _out(json.dumps([asdict(t) for t in rows], indent=2) + "\n", output)
    from rich.table import Table

    table = Table(title="skidpc terminal times per turn (min)", title_justify="left")
    for col in ("Kind", "Minutes", "Default for", "Elements", "Source"):
        table.add_column(col, overflow="fold")
    for t in rows:
        table.add_row(
            t.kind,
            f"{t.minutes:g}",
            ", ".join(t.default_for),
            t.elements,
            ("" if t.verified else "not checked against the paper: ") + t.source,
        )
    _print(table, output)


def _print(table: object, output: OutputOption) -> None:
    from ..writers import literal_console

    if output is None:
        literal_console(width=160).print(table)
        return
    with output.open("w", encoding="utf-8") as handle:
        literal_console(file=handle, width=160).print(table)
    wrote(output)
