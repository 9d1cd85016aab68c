"""``skidpc run``, ``validate``, ``schema`` and ``rut``."""

from __future__ import annotations

import io
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from .common import (
    EXIT_MODEL_ERROR,
    EXIT_OK,
    CatalogOption,
    Format,
    OutputOption,
    OutputUnitsOption,
    RutFormat,
    ScenarioFilesArgument,
    Units,
    console,
    emit,
    exit_for,
    fail_invalid,
    load_all,
    output_format,
    say,
    show,
    wrote,
)
from .files import check_files

if TYPE_CHECKING:  # pragma: no cover
    from ..scenario import Scenario
    from ..trail import Trail
    from ..units import UnitSystem


def _analyse(
    files: list[tuple[Path, Scenario]], units: Units | None, curves: bool = False
) -> list[Trail]:
    """Each file's trail; its rut curves (rut after each round trip) only with ``curves``
    (a plot or a workbook draws them; the table, JSON and CSV do not show them)."""
    from ..analysis import run, rut_curves
    from ..trail import Trail  # not ..export: the JSON and CSV need no rich

    for path, sc in files:
        _check_max_load_budget(path, sc)
    trails = []
    for path, sc in files:
        if curves:
            result, ruts, limits = rut_curves(sc, units)
        else:
            result, ruts, limits = run(sc, units), None, None
        result = result.with_source(str(path), sc, rut_curves)
        trails.append(Trail(str(path), sc, result, ruts, limits))
    return trails


def _check_max_load_budget(path: Path, sc: Scenario) -> None:
    """Exit 2 with one line when the scenario's [max_load] search is over its budget."""
    if not sc.wants_max_load:
        return
    from ..analysis.maxload import MaxLoadBudgetError, check_budget

    try:
        check_budget(sc.to_us())
    except MaxLoadBudgetError as exc:
        raise fail_invalid(f"{path}: {exc.problems[0]}") from None


def _write_xlsx(trails: list[Trail], output: Path | None) -> None:
    from ..export import write_workbook

    if output is None or output.suffix.lower() != ".xlsx":
        raise fail_invalid("--format xlsx needs -o FILE.xlsx")
    try:
        write_workbook(trails, output)
    except OSError as exc:
        raise fail_invalid(f"{output}: cannot write ({exc.strerror})") from None
    wrote(output)


def _plot(trail: Trail, out: Path) -> None:
    from ..plotting import FORMATS, plot_result

    if out.suffix.lower() not in FORMATS:
        raise fail_invalid(f"--plot {out}: use a .png, .svg or .pdf file name")
    try:
        plot_result(trail.result, out, trail.rut_curves, trail.rut_limits)
    except OSError as exc:
        raise fail_invalid(f"{out}: cannot write ({exc.strerror})") from None


def _print_tables(trails: list[Trail], output: Path | None) -> None:
    from ..report import print_result
    from ..travel import travel_line
    from ..writers import literal_console

    out = (
        console()
        if output is None
        else literal_console(file=io.StringIO(), width=200, highlight=False)
    )
    for t in trails:
        print_result(t.result, out, t.source, travel_line(t.scenario, t.result.units))
    if output is not None:
        assert isinstance(out.file, io.StringIO)
        emit(out.file.getvalue(), output)


def run_command(
    files: ScenarioFilesArgument,
    units: OutputUnitsOption = None,
    fmt: Annotated[
        Format | None,
        typer.Option(
            "--format",
            help="table, json, csv or xlsx (default: table, or xlsx when -o ends in .xlsx).",
        ),
    ] = None,
    output: OutputOption = None,
    plot: Annotated[
        Path | None,
        typer.Option(
            "--plot",
            help="Draw the profile, speeds, slips and rut curves to a "
            ".png, .svg or .pdf file (one scenario).",
        ),
    ] = None,
    catalog: CatalogOption = None,
) -> None:
    """Run scenarios: the results grid per segment, production summary and rut depth.

    Several scenarios with -o book.xlsx make one workbook with a summary sheet."""
    fmt = output_format(fmt, output, ("table", "json", "csv", "xlsx"))  # type: ignore[assignment]
    if plot is not None and len(files) != 1:
        raise fail_invalid("--plot draws one scenario; give one file")
    check_files(files, [("-o", output), ("--plot", plot)])
    trails = _analyse(load_all(files, catalog), units, plot is not None or fmt == "xlsx")
    if plot is not None:
        _plot(trails[0], plot)
    if fmt == "json":
        from ..results import finite_json_text

        if len(trails) == 1:
            emit(trails[0].result.json_chunks(), output)
        else:
            emit(finite_json_text([t.result.json_data() for t in trails]) + "\n", output)
    elif fmt == "csv":
        from ..export import result_csv

        emit("\n".join(result_csv(t.result, t.source) for t in trails), output)
    elif fmt == "xlsx":
        _write_xlsx(trails, output)
    else:
        _print_tables(trails, output)
    raise exit_for(trails)


def validate_command(
    files: ScenarioFilesArgument,
    strict: Annotated[
        bool, typer.Option("--strict", help="Exit 1 when a file has a warning.")
    ] = False,
    catalog: CatalogOption = None,
) -> None:
    """Check scenario files without running them (exit 2 when one is invalid; with
    --strict, exit 1 when one has a warning)."""
    check_files(files)
    scenarios = load_all(files, catalog)
    from ..plausibility import plausibility_warnings

    warned = False
    for path, sc in scenarios:
        say(
            f"{path}: valid {sc.kind} scenario, {len(sc.segment)} segment"
            f"{'s' if len(sc.segment) != 1 else ''}, {sc.units.upper()} units"
        )
        for warning in plausibility_warnings(sc):  # valid, but worth a second look
            warned = True
            say(f"  warning: {warning.message}", "yellow")
    if strict and warned:
        raise typer.Exit(EXIT_MODEL_ERROR)


def schema_command(output: OutputOption = None) -> None:
    """Print the JSON Schema of the scenario file (or write it with -o)."""
    import json

    from ..scenario import scenario_json_schema
    from .files import check_files

    check_files([], [("-o", output)])
    emit(json.dumps(scenario_json_schema(), indent=2) + "\n", output)


def rut_command(
    file: Annotated[
        Path, typer.Argument(help="Scenario file with max_rut_depth on every segment.")
    ],
    units: OutputUnitsOption = None,
    fmt: Annotated[
        RutFormat | None,
        typer.Option("--format", help="table, json or csv (default: what -o's name ends in)."),
    ] = None,
    step: Annotated[
        int,
        typer.Option("--step", min=0, help="Round trips between table rows (0: about 20 rows)."),
    ] = 0,
    output: OutputOption = None,
    catalog: CatalogOption = None,
) -> None:
    """Print the rut curve: rut depth after each round trip, per segment."""
    from ..analysis import run, rut_curves

    fmt = output_format(fmt, output, ("table", "json", "csv"))  # type: ignore[assignment]
    check_files([file], [("-o", output)])
    ((path, sc),) = load_all([file], catalog)
    system: UnitSystem = units or sc.units
    if not sc.wants_rut:
        raise fail_invalid(f"{path}: rut depth needs max_rut_depth on every segment")
    _check_max_load_budget(path, sc)
    result, curves, limits = rut_curves(sc, system, rut_only=True)
    if curves is None or limits is None or result.rut is None:  # no rut: the whole run
        from ..report import print_result

        print_result(run(sc, system), console(), str(path))
        raise typer.Exit(EXIT_MODEL_ERROR)
    if fmt == "json":
        from ..export import rut_curve_data
        from ..writers import array_json_pieces

        data = rut_curve_data(result, curves, limits, arrays=True, source=str(path))
        emit(array_json_pieces(data, "segments", newline=True), output)
    elif fmt == "csv":
        from ..export import rut_curve_csv

        emit(rut_curve_csv(result, curves), output)
    else:
        from ..report import rut_curve_table

        show(rut_curve_table(result, curves, str(path), step), output)
    raise typer.Exit(EXIT_OK if result.ok else EXIT_MODEL_ERROR)
