"""``skidpc calibrate``: fit a scenario's speed ceilings, skid resistance and terminal time
to a time study (docs/calibration.md).

SciPy, pandas, rich and matplotlib are imported inside the command.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from .common import EXIT_OK, CatalogOption, Units, console, emit, fail_invalid, load_all, say
from .files import input_problem, output_problem

if TYPE_CHECKING:  # pragma: no cover
    from rich.table import Table

    from ..calibration import CalibrationResult

#: What --fit takes (skidpc.calibration.FIT_PARAMETERS, not imported: it loads NumPy).
FITS = ("speed_limits", "skid_resistance", "terminal_time")
_PLOT_SUFFIXES = (".png", ".svg", ".pdf")


def _check_outputs(
    scenario: Path, observations: Path, output: Path | None, plot: Path | None
) -> None:
    """Exit 2 when an output would overwrite an input (or the other output) or cannot be
    written; the scenario file is checked as every command checks its inputs."""
    problems = [p for p in (input_problem(scenario),) if p is not None]
    for option, out in (("-o", output), ("--plot", plot)):
        if out is None:
            continue
        problems += [
            p
            for p in (
                output_problem(out, [scenario], option, "the scenario"),
                output_problem(out, [observations], option, "the observations CSV"),
            )
            if p is not None
        ][:1]
    if plot is not None and plot.suffix.lower() not in _PLOT_SUFFIXES:
        problems.append(f"--plot {plot}: use a .png, .svg or .pdf file name")
    if output is not None and plot is not None and output.resolve() == plot.resolve():
        problems.append(f"--plot {plot}: is the -o file too; give two names")
    if problems:
        raise fail_invalid("\n".join(problems))


def _table(result: CalibrationResult, title: str) -> Table:
    from rich.table import Table

    table = Table(title=title, title_justify="left")
    for name, justify in (("Field", "left"), ("Estimate", "right"), ("95 % CI", "right")):
        table.add_column(name, justify=justify)  # type: ignore[arg-type]
    table.add_column("Unit")
    table.add_column("Rows informing", justify="right")
    for e in result.estimates:
        if not e.identified:
            shown = "—" if e.value != e.value else f"{e.value:.4g} (kept)"
            table.add_row(e.field, shown, "not identified", e.unit, str(e.rows))
            continue
        ci = "—" if e.low != e.low else f"{e.low:.4g} to {e.high:.4g}"
        table.add_row(e.field, f"{e.value:.4g}", ci, e.unit, str(e.rows))
    table.caption = (
        f"RMSE {result.rmse:.3g} s, R² {result.r2:.3f}, n = {result.n} of "
        f"{result.rows.size} rows; {result.evaluations} array evaluations"
    )
    table.caption_justify = "left"
    return table


def calibrate_command(
    scenario: Annotated[Path, typer.Argument(help="Scenario file (.toml or .json).")],
    observations: Annotated[
        Path,
        typer.Argument(
            help="Time study CSV: distance, slope, direction (loaded, unloaded or turn), "
            "time [s]; optional turn_weight, cone_index, surface."
        ),
    ],
    fit: Annotated[
        list[str] | None,
        typer.Option(
            "--fit",
            help=f"What to fit: {', '.join(FITS)} (repeat the option); default speed_limits.",
        ),
    ] = None,
    units: Annotated[
        Units | None,
        typer.Option(
            "--units",
            help="Units of the CSV's columns whose header states none (default: the "
            "scenario's); a header such as 'distance [m]' states its own.",
        ),
    ] = None,
    plot: Annotated[
        Path | None,
        typer.Option("--plot", help="Draw the residuals to a .png, .svg or .pdf file."),
    ] = None,
    output: Annotated[
        Path | None,
        typer.Option("-o", "--output", help="Write the calibrated scenario (TOML) here."),
    ] = None,
    catalog: CatalogOption = None,
) -> None:
    """Calibrate a scenario from a time study: bounded least squares on the observed
    times of legs and turns; prints the estimates with 95 % confidence intervals, RMSE,
    R², n and what the data cannot identify. Exit 2 on bad input (nothing written)."""
    from ..calibration import ObservationError, calibrate
    from ..scenario import ScenarioError

    unknown = [f for f in fit or () if f not in FITS]
    if unknown:
        raise fail_invalid(f"--fit {unknown[0]}: not one of {', '.join(FITS)}")
    _check_outputs(scenario, observations, output, plot)
    if plot is not None:  # a missing [plot] extra is named before the fit, not after
        from ..extras import require

        require("matplotlib")
    ((path, sc),) = load_all([scenario], catalog)
    try:
        result = calibrate(sc, observations, fit or ["speed_limits"], units)
    except ObservationError as exc:
        raise fail_invalid(str(exc)) from None
    except ScenarioError as exc:
        raise fail_invalid(exc.problems[0] if exc.problems else str(exc)) from None
    console().print(_table(result, f"{path}: calibrated from {observations.name}"))
    for line in result.warnings:
        say(f"warning: {line}", "yellow")
    if plot is not None:
        try:
            result.plot_residuals(plot)
        except (OSError, ValueError) as exc:
            raise fail_invalid(f"--plot {plot}: cannot write ({exc})") from None
    if output is not None:
        emit(result.to_toml(), output)
    raise typer.Exit(EXIT_OK)
