"""The ``skidpc`` command line (typer + rich).

Exit statuses: 0 every run succeeded; 1 a run reports an error diagnostic (the model
could not go on); 2 invalid input (nothing computed).

Every command starts at once: this package imports only typer and the modules of its
commands, and those import the scenario schema, the models, rich, openpyxl, matplotlib,
pint or the web app inside the command that needs them (``tests/test_startup.py``).
Modules: :mod:`.common` (console, exits, options), :mod:`.run` (run, validate, schema,
rut), :mod:`.compare` (compare, unit), :mod:`.serve`, :mod:`.vehicles` (vehicles, new).
"""

from __future__ import annotations

from typing import Annotated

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

__all__ = ["EXIT_INVALID", "EXIT_MODEL_ERROR", "EXIT_OK", "app"]

app = typer.Typer(
    name="skidpc",
    help="Mobility, production and rut depth of ground-based logging machines "
    "(the successor of SkidPC 2000).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        from .. import __version__

        print(f"skidpc {__version__}")
        raise typer.Exit()


@app.callback()
def main(
    version: Annotated[
        bool,
        typer.Option(
            "--version", callback=_version, is_eager=True, help="Show the version and exit."
        ),
    ] = False,
) -> None:
    """skidpc: describe a machine, a load and a skid trail; get speeds, slips, loads,
    production, cost and rut depth per segment."""


app.command("run")(run_command)
app.command("validate")(validate_command)
app.command("schema")(schema_command)
app.command("rut")(rut_command)
app.command("maxload")(maxload_command)
app.command("batch")(batch_command)
app.command("profile")(profile_command)
app.command("compare")(compare_command)
app.command("unit")(unit_command)
app.command("serve")(serve_command)
app.command("mc")(mc_command)
app.command("sensitivity")(sensitivity_command)
app.command("new")(new_command)
app.add_typer(vehicles_app, name="vehicles")
