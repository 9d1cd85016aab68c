"""The ``skidpc`` command line (typer + rich).

Exit statuses: 0 every run succeeded; 1 a run reports an error diagnostic (the model
could not go on); 2 invalid input (nothing computed).

Every command starts at once: this package imports only typer and the modules of its
commands, and those import the scenario schema, the models, rich, openpyxl, matplotlib,
pint or the web app inside the command that needs them (``tests/test_startup.py``).
The console script, :func:`main`, builds only the command it is asked for (typer reads
every registered command's signature before it runs one); ``app`` has them all.
Modules: :mod:`.common` (console, exits, options), :mod:`.run` (run, validate, schema,
rut), :mod:`.compare` (compare, unit), :mod:`.serve`, :mod:`.vehicles` (vehicles, new).
"""

from __future__ import annotations

import gc
import os
import sys
from collections.abc import Callable, Sequence
from typing import Annotated, Any

import typer

from .batch import batch_command
from .common import EXIT_INVALID, EXIT_MODEL_ERROR, EXIT_OK
from .compare import compare_command, unit_command
from .maxload import maxload_command
from .profile import profile_command
from .run import run_command, rut_command, schema_command, validate_command
from .serve import serve_command
from .uncertainty import mc_command, sensitivity_command
from .vehicles import new_command, vehicles_app

__all__ = ["EXIT_INVALID", "EXIT_MODEL_ERROR", "EXIT_OK", "app", "main"]

#: The commands in the order ``skidpc --help`` lists them.
COMMANDS: dict[str, Callable[..., Any]] = {
    "run": run_command,
    "validate": validate_command,
    "schema": schema_command,
    "rut": rut_command,
    "maxload": maxload_command,
    "batch": batch_command,
    "profile": profile_command,
    "compare": compare_command,
    "unit": unit_command,
    "serve": serve_command,
    "mc": mc_command,
    "sensitivity": sensitivity_command,
    "new": new_command,
}
GROUPS = {"vehicles": vehicles_app}


def _version(value: bool) -> None:
    if value:
        from .. import __version__

        print(f"skidpc {__version__}")
        raise typer.Exit()


def _main(
    version: Annotated[
        bool,
        typer.Option(
            "--version", callback=_version, is_eager=True, help="Show the version and exit."
        ),
    ] = False,
) -> None:
    """skidpc: describe a machine, a load and a skid trail; get speeds, slips, loads,
    production, cost and rut depth per segment."""


def build_app(names: Sequence[str] | None = None) -> typer.Typer:
    """The ``skidpc`` command group with the named commands (default: all of them)."""
    group = typer.Typer(
        name="skidpc",
        help="Mobility, production and rut depth of ground-based logging machines "
        "(the successor of SkidPC 2000).",
        no_args_is_help=True,
        add_completion=False,
        pretty_exceptions_enable=False,
    )
    group.callback()(_main)
    for name in names if names is not None else [*COMMANDS, *GROUPS]:
        if name in COMMANDS:
            group.command(name)(COMMANDS[name])
        else:
            group.add_typer(GROUPS[name], name=name)
    return group


app = build_app()


def main(argv: Sequence[str] | None = None) -> None:
    """The console script: a known command first on the line (``skidpc run …``) builds
    only that command; anything else (``--help``, ``--version``, a misspelt command, which
    gets its "did you mean") builds them all."""
    args = list(sys.argv[1:] if argv is None else argv)
    # skidpc's own models are validated here; a third-party pydantic plugin has nothing to
    # observe, and discovering plugins scans every installed package's metadata.
    os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
    first = args[0] if args else ""
    known = first in COMMANDS or first in GROUPS
    try:
        build_app([first] if known else None)(args, prog_name="skidpc")
    finally:
        # The interpreter's last garbage collection at exit walks every object the command
        # made (about 50 ms after a run): frozen, they are left to the process's end.
        # Exit handlers, flushing and closing still run.
        gc.freeze()
