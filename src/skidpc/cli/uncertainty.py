"""``skidpc mc`` (Monte Carlo) and ``skidpc sensitivity`` (``docs/uncertainty.md``).

NumPy, SciPy, SALib, rich, openpyxl and matplotlib are imported inside the commands.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import typer

from .common import (
    EXIT_OK,
    CatalogOption,
    OutputOption,
    OutputUnitsOption,
    TableFormat,
    console,
    emit,
    fail_invalid,
    lazy_resolver,
    output_format,
    say,
    show,
    wrote,
)

if TYPE_CHECKING:  # pragma: no cover
    from rich.progress import Progress

    from ..uncertainty import UncertainScenario


McFormat = Literal["table", "json", "csv", "xlsx"]
Method = Literal["sobol", "morris", "oat"]


PlotOption = Annotated[
    Path | None,
    typer.Option("--plot", help="Draw the charts to a .png, .svg or .pdf file."),
]
SeedOption = Annotated[
    int, typer.Option("--seed", min=0, help="Seed of the draws (the same seed, the same numbers).")
]


def _load(file: Path, catalog: list[Path] | None) -> UncertainScenario:
    """The scenario with its distributions; exit 2 when invalid or without any."""
    from ..scenario import ScenarioError
    from ..uncertainty import load_uncertain

    try:
        unc = load_uncertain(file, lazy_resolver(catalog))
    except ScenarioError as exc:
        raise fail_invalid(exc.report()) from None
    if not len(unc.distributions):
        raise fail_invalid(
            f"{file}: no field is a distribution; write one as "
            'cone_index = { dist = "normal", mean = 150, sd = 30 } (docs/uncertainty.md)'
        )
    return unc


def _check_plot(plot: Path | None) -> None:
    if plot is not None and plot.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise fail_invalid(f"--plot {plot}: use a .png, .svg or .pdf file name")


def _write(write: Any, out: Path) -> None:
    try:
        write(out)
    except OSError as exc:
        raise fail_invalid(f"{out}: cannot write ({exc.strerror})") from None


class _Bar:
    """A rich progress bar on a terminal (stderr), shown once the run looks like taking
    more than about a second (estimated from the first chunks)."""

    def __init__(self) -> None:
        self.start = time.perf_counter()
        self.enabled = sys.stderr.isatty()
        self.progress: Progress | None = None
        self.task: Any = None

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled or done >= total and self.progress is None:
            return
        if self.progress is None:
            elapsed = time.perf_counter() - self.start
            if elapsed * total / done < 1.0:
                return
            from rich.progress import Progress

            self.progress = Progress(console=console(stderr=True), transient=True)
            self.progress.start()
            self.task = self.progress.add_task("Monte Carlo draws", total=total)
        self.progress.update(self.task, completed=done)

    def close(self) -> None:
        if self.progress is not None:
            self.progress.stop()


def mc_command(
    file: Annotated[Path, typer.Argument(help="Scenario file with distributions.")],
    draws: Annotated[int, typer.Option("--draws", min=1, help="Number of draws.")] = 1000,
    seed: SeedOption = 1,
    units: OutputUnitsOption = None,
    fmt: Annotated[
        McFormat | None,
        typer.Option(
            "--format", help="table, json, csv or xlsx (default: what -o's name ends in)."
        ),
    ] = None,
    output: OutputOption = None,
    plot: PlotOption = None,
    catalog: CatalogOption = None,
) -> None:
    """Monte Carlo: draw the scenario's distributions N times, each draw a full analysis
    (through the array path); failure probability by code and segment, and mean, sd, p5,
    p50, p95 of the summary and of each segment's speeds, slips and rut round trips."""
    from ..uncertainty import monte_carlo
    from .files import check_files

    check_files([file], [("-o", output), ("--plot", plot)])
    fmt = output_format(fmt, output, ("table", "json", "csv", "xlsx"))  # type: ignore[assignment]
    if fmt == "xlsx" and (output is None or output.suffix.lower() != ".xlsx"):
        raise fail_invalid("--format xlsx needs -o FILE.xlsx")
    _check_plot(plot)
    unc = _load(file, catalog)
    from ..scenario import ScenarioError

    bar = _Bar()
    try:
        result = monte_carlo(unc, draws, seed, units=units, progress=bar)
    except ScenarioError as exc:  # a job over the budget (BudgetError): one line, exit 2
        raise fail_invalid(f"{file}: {'; '.join(exc.problems)}") from None
    finally:
        bar.close()
    result = dataclasses.replace(result, source=str(file))
    if plot is not None:
        from ..plotting import plot_mc

        _write(lambda out: plot_mc(result, out), plot)
    if fmt == "json":
        emit(result.to_json() + "\n", output)
    elif fmt == "csv":
        from ..csv_tables import mc_csv

        emit(mc_csv(result.to_dict()), output)
    elif fmt == "xlsx":
        from ..export import write_mc_workbook

        assert output is not None
        _write(lambda out: write_mc_workbook(result, out), output)
        wrote(output)
    else:
        from ..report import mc_render

        show(mc_render(result, str(file)), output)
    raise typer.Exit(EXIT_OK)


def sensitivity_command(
    file: Annotated[Path, typer.Argument(help="Scenario file with distributions.")],
    method: Annotated[
        Method, typer.Option("--method", help="sobol, morris or oat (tornado).")
    ] = "sobol",
    quantity: Annotated[
        str | None,
        typer.Option(
            "--quantity",
            help="A summary field (e.g. cost_per_mbf) or 'failure' (1 where it fails); "
            "default production_mbf_per_hour.",
        ),
    ] = None,
    samples: Annotated[
        int | None,
        typer.Option(
            "--samples",
            min=1,
            help="Sobol base samples N (a power of 2, default 512) or Morris trajectories (50).",
        ),
    ] = None,
    seed: SeedOption = 1,
    units: OutputUnitsOption = None,
    fmt: Annotated[
        TableFormat | None,
        typer.Option("--format", help="table, json or csv (default: what -o's name ends in)."),
    ] = None,
    out: Annotated[
        Path | None,
        typer.Option(
            "-o", "--output", "--file", help="Write to this file instead of the terminal."
        ),
    ] = None,
    plot: PlotOption = None,
    catalog: CatalogOption = None,
) -> None:
    """Which input matters: Sobol (first-order and total indices), Morris (mu*, sigma)
    or a one-at-a-time tornado (each input at p5 and p95) of a summary field or of
    failure, over the scenario's distribution fields."""
    from ..scenario import ScenarioError
    from ..uncertainty import sensitivity

    quantity, out = _old_quantity(quantity, out)
    fmt = output_format(fmt, out, ("table", "json", "csv"))  # type: ignore[assignment]
    from .files import check_files

    check_files([file], [("-o", out), ("--plot", plot)])
    _check_plot(plot)
    unc = _load(file, catalog)
    try:
        result = sensitivity(
            unc,
            method,
            quantity or "production_mbf_per_hour",
            samples=samples,
            seed=seed,
            units=units,
        )
    except ScenarioError as exc:
        raise fail_invalid("\n".join(f"{file}: {p}" for p in exc.problems)) from None
    result = dataclasses.replace(result, source=str(file))
    if plot is not None:
        from ..plotting import plot_sensitivity

        _write(lambda path: plot_sensitivity(result, path), plot)
    if fmt == "json":
        emit(result.to_json() + "\n", out)
    elif fmt == "csv":
        import json

        from ..csv_tables import sensitivity_csv

        emit(sensitivity_csv(json.loads(result.to_json())), out)
    else:
        from ..report import sensitivity_render

        show(sensitivity_render(result, str(file)), out)
    raise typer.Exit(EXIT_OK)


def _old_quantity(quantity: str | None, out: Path | None) -> tuple[str | None, Path | None]:
    """The old spelling ``--output QUANTITY`` (before -o/--output named the file, as in
    every command): with no --quantity, a name without a suffix or a folder that is not
    a file is the quantity (a summary field or ``failure``), with a deprecation note."""
    plain = out is not None and not out.suffix and out.parent == Path(".")
    if quantity is None and out is not None and plain and not out.exists():
        say(
            f"note: --output {out} names the quantity as before; it is deprecated, "
            f"write --quantity {out} (-o/--output is the file, as in every command)",
            "yellow",
            stderr=True,
        )
        return str(out), None
    return quantity, out
