"""``skidpc batch TABLE``: every row of a CSV or Parquet table as a variant (planning §5).

pandas, pyarrow and dask are imported inside the command (``tests/test_startup.py``).
"""

from __future__ import annotations

import os
import sys
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..file_names import name_problem
from .common import (
    EXIT_MODEL_ERROR,
    EXIT_OK,
    CatalogOption,
    console,
    fail_invalid,
    lazy_resolver,
    wrote,
)

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

#: At most this many refusals and failures are printed (the output holds them all).
SHOWN_MESSAGES = 20
SHOWN_ROWS = 10
DASK_TIMEOUT = "20s"


def _check_options(output: Path | None, workers: int | None, dask: str | None) -> None:
    from ..batch import OUTPUT_SUFFIXES

    if workers is not None and dask is not None:
        raise fail_invalid("--workers and --dask: give one of them")
    if workers is not None and workers < 1:
        raise fail_invalid(f"--workers {workers}: give at least 1")
    if output is not None:
        if output.suffix.lower() not in OUTPUT_SUFFIXES:
            raise fail_invalid(f"-o {output}: write a .csv, .parquet or .xlsx file")
        if not output.parent.is_dir():
            raise fail_invalid(f"-o {output}: folder {output.parent} does not exist")
        _require_writer(output.suffix.lower())


def _require_writer(suffix: str) -> None:
    """The library that writes ``suffix``, looked for before the batch runs (a missing
    extra is named in one line, exit 2)."""
    from ..extras import require

    if suffix in (".parquet", ".pq"):
        require("pyarrow")
    elif suffix == ".xlsx":
        require("openpyxl")


@contextmanager
def dask_client(workers: int | None, address: str | None) -> Iterator[Any]:
    """None (in-process), a client of a new local cluster of ``workers`` processes, or a
    client connected to the scheduler at ``address``; closed at the end."""
    if workers is None and address is None:
        yield None
        return
    import logging

    from distributed import Client, LocalCluster

    if workers is not None:
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        )
        with cluster, Client(cluster) as client:
            yield client
        return
    try:
        client = Client(address, timeout=DASK_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise fail_invalid(f"--dask {address}: cannot reach the scheduler ({exc})") from None
    with client:
        yield client


@contextmanager
def progress_bar(total: int) -> Iterator[Callable[[int], None] | None]:
    """A rich progress bar of rows done on a terminal (stderr); nothing otherwise."""
    err = console(stderr=True)
    if not err.is_terminal:
        yield None
        return
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    columns = (BarColumn(), MofNCompleteColumn(), TimeRemainingColumn())
    with Progress("rows", *columns, console=err, transient=True) as bar:
        task = bar.add_task("rows", total=total)
        yield lambda rows: bar.advance(task, rows)


def write_atomic(frame: pd.DataFrame, output: Path) -> None:
    """Write to a temporary file in the output's folder, then rename it: an interrupted
    run leaves nothing under the output name (and removes its temporary file)."""
    from ..batch import write_table

    fd, name = tempfile.mkstemp(
        dir=output.parent, prefix=f".{output.stem}.", suffix=f".partial{output.suffix}"
    )
    os.close(fd)
    temporary = Path(name)
    umask = os.umask(0o022)
    os.umask(umask)
    os.chmod(temporary, 0o666 & ~umask)  # as an ordinary new file, not mkstemp's 0600
    try:
        write_table(frame, temporary)
        os.replace(temporary, output)
    except OSError as exc:
        raise fail_invalid(f"{output}: cannot write ({exc.strerror or exc})") from None
    except ValueError as exc:  # e.g. more rows than a worksheet holds
        raise fail_invalid(f"{output}: cannot write ({exc})") from None
    finally:
        temporary.unlink(missing_ok=True)


def _rows(numbers: list[int]) -> str:
    shown = ", ".join(str(k) for k in numbers[:SHOWN_ROWS])
    return shown + (", …" if len(numbers) > SHOWN_ROWS else "")


def summarize(results: pd.DataFrame, output: Path | None) -> int:
    """Print the refusals, the failures and a summary line (stderr); the exit status."""
    err = console(stderr=True)
    bad = results[~results["ok"]]
    for message in bad["error_message"].dropna().head(SHOWN_MESSAGES):
        err.print(message, style="red", markup=False)
    refused = bad[bad["error_code"] == "invalid_input"]["row"].tolist()
    failed = bad[bad["error_code"] != "invalid_input"]["row"].tolist()
    parts = [f"{len(results)} rows: {len(results) - len(bad)} ok"]
    if failed:
        parts.append(f"{len(failed)} failed physically (rows {_rows(failed)})")
    if refused:
        parts.append(f"{len(refused)} refused as invalid input (rows {_rows(refused)})")
    err.print(", ".join(parts), markup=False)
    if output is not None:
        wrote(output)
    return EXIT_OK if bad.empty else EXIT_MODEL_ERROR


def _check_base(scenario: Path, catalog: list[Path] | None, drawn: bool) -> None:
    """Validate ``--scenario`` (exit 2 when bad); with --mc its distributions are drawn, so
    the loader's note that a run takes their central values is not printed."""
    from ..scenario import ScenarioError
    from ..uncertainty import load_uncertain
    from .common import load_all

    if not drawn:
        load_all([scenario], catalog)
        return
    try:
        load_uncertain(scenario, lazy_resolver(catalog))
    except ScenarioError as exc:
        raise fail_invalid(exc.report()) from None


def batch_command(
    table: Annotated[
        Path, typer.Argument(help="Table of variants (.csv or .parquet), columns by field path.")
    ],
    scenario: Annotated[
        Path | None,
        typer.Option("--scenario", help="Base scenario of the rows without a scenario cell."),
    ] = None,
    output: Annotated[
        Path | None,
        typer.Option("-o", "--output", help="Results (.csv, .parquet or .xlsx); CSV on stdout."),
    ] = None,
    max_load: Annotated[
        bool, typer.Option("--max-load", help="Also each row's maximum load and what binds it.")
    ] = False,
    mc: Annotated[
        int | None,
        typer.Option("--mc", min=1, help="Also N Monte Carlo draws per row (distributions)."),
    ] = None,
    seed: Annotated[int, typer.Option("--seed", help="Seed of the --mc draws.")] = 1,
    workers: Annotated[
        int | None, typer.Option("--workers", help="Run on a local Dask cluster of N processes.")
    ] = None,
    dask: Annotated[
        str | None,
        typer.Option("--dask", help="Run on the Dask scheduler at ADDRESS (tcp://host:8786)."),
    ] = None,
    catalog: CatalogOption = None,
) -> None:
    """Run every row of TABLE as a variant of its scenario: one results row per input row
    (inputs, ok, summary, first error and segment, message; with --mc N the failure
    probability and statistics of N draws of the scenario's distributions around the
    row). A bad row is reported with its
    row number and field path and does not stop the others. Exit 0 when every row ran, 1
    when some failed or were refused, 2 for a bad table or option."""
    from ..batch import TableError, read_table, run_batch
    from ..scenario import ScenarioError
    from .files import output_problem, shown

    for option, given in (("", table), ("--scenario ", scenario), ("-o ", output)):
        if given is not None and (problem := name_problem(given)) is not None:
            raise fail_invalid(f"{option}{shown(given)}: {problem}")  # a name too long
    _check_options(output, workers, dask)
    if output is not None:  # not onto the table, the base scenario or the user's files
        problem = output_problem(
            output,
            [table, *([scenario] if scenario else [])],
            what="an input (the table or --scenario)",
            catalog=catalog,
        )
        if problem is not None:
            raise fail_invalid(problem)
    if scenario is not None:  # a bad base is a bad option: exit 2
        _check_base(scenario, catalog, mc is not None)
    try:
        frame = read_table(table)
    except TableError as exc:
        raise fail_invalid("\n".join(exc.problems)) from None
    try:
        with dask_client(workers, dask) as client, progress_bar(len(frame)) as tick:
            results = run_batch(
                frame,
                scenario,
                root=table.parent,
                max_load=max_load,
                mc=mc,
                seed=seed,
                client=client,
                progress=tick,
                preset_resolver=lazy_resolver(catalog),
            )
    except (TableError, ScenarioError) as exc:
        raise fail_invalid("\n".join(f"{table}: {p}" for p in exc.problems)) from None
    if output is None:
        from ..batch import with_units

        with_units(results).to_csv(sys.stdout, index=False)
    else:
        write_atomic(results, output)
    raise typer.Exit(summarize(results, output))
