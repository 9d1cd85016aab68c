"""What the commands share: the console, exits and messages, options, reading scenarios.

Only light modules are imported here; each command imports what it needs when it runs.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Iterable, Sequence
from contextvars import ContextVar
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import typer
from typer.core import TyperCommand, TyperGroup, TyperOption

from ..preset_lookup import lazy_resolver
from ..units import UnitSystem

if TYPE_CHECKING:  # pragma: no cover
    from rich.console import Console

    from ..catalogue import Machine
    from ..export import Trail
    from ..scenario import Scenario

EXIT_OK, EXIT_MODEL_ERROR, EXIT_INVALID = 0, 1, 2

#: The catalogue's environment variable, ``skidpc.catalogue.ENV_VAR`` (not imported from
#: there: the catalogue loads the scenario schema, which ``--help`` does not need).
CATALOG_ENV_VAR = "SKIDPC_CATALOG"
#: The tire table's environment variable, ``skidpc.tire_table.ENV_VAR`` (likewise).
TIRES_ENV_VAR = "SKIDPC_TIRES"


#: The choices of the options (typer lists them in --help and refuses any other).
Units = UnitSystem
Format = Literal["table", "json", "csv", "xlsx"]
ListFormat = Literal["table", "json"]
CatalogueFormat = Literal["table", "json", "markdown"]
RutFormat = Literal["table", "json", "csv"]
#: Commands with a table, the JSON and a CSV of one table (maxload, compare, sensitivity).
TableFormat = Literal["table", "json", "csv"]
Kind = Literal["tracked_skidder", "rubber_tired_skidder", "forwarder", "clambunk_skidder"]


#: The options and arguments several commands take, each defined once.
ScenarioFilesArgument = Annotated[
    list[Path], typer.Argument(help="Scenario files (.toml or .json).")
]
OutputUnitsOption = Annotated[
    Units | None,
    typer.Option("--units", help="Units of the output (default: each scenario's own)."),
]
TableJsonOption = Annotated[ListFormat, typer.Option("--format", help="table or json.")]
OutputOption = Annotated[
    Path | None,
    typer.Option("-o", "--output", help="Write to this file instead of the terminal."),
]
CatalogOption = Annotated[
    list[Path] | None,
    typer.Option(
        "--catalog",
        help=f"Folder of your own catalogue machines (also ${CATALOG_ENV_VAR}).",
        file_okay=False,
    ),
]


# ------------------------------------------------------------------ help texts
#: What rich reads as a markup tag (rich.markup's pattern; rich is not imported for help).
_RICH_TAG = re.compile(r"(\\*)(\[[a-z#/@][^[]*?])")


def escape_markup(text: str) -> str:
    """``text`` with every ``[name]`` shown as written, not read as rich markup (as
    ``rich.markup.escape``): ``[max_load]``, ``[vehicle]``, ``[s]``, ``[ha]``."""
    out = _RICH_TAG.sub(lambda m: f"{m.group(1)}{m.group(1)}\\{m.group(2)}", text)
    return out + "\\" if out.endswith("\\") and not out.endswith("\\\\") else out


class _PlainHelp:
    """A command's help as written: brackets escaped from rich markup, its first
    paragraph one line in the list of commands (wrapped to the terminal), and a flag
    (``--strict``, ``--open``, ``--help``) shown as a flag, without a ``<bool>`` type."""

    help: str | None
    params: list[Any]

    short_help: str | None

    def _escape_help(self) -> None:
        if self.help:
            self.help = escape_markup(self.help)
            first = self.help.split("\n\n")[0]
            if not self.short_help and not first.startswith("\b"):
                # the line of the commands' list: typer keeps the docstring's line breaks
                self.short_help = " ".join(first.split())
        for param in self.params:
            if getattr(param, "help", None):
                param.help = escape_markup(param.help)

    def get_params(self, ctx: Any) -> list[Any]:
        params: list[Any] = super().get_params(ctx)  # type: ignore[misc]
        for param in params:
            if isinstance(param, TyperOption) and param.is_flag and param.metavar is None:
                param.metavar = ""  # the type column stays empty
        return params


#: The running command's ``--catalog`` folders (None outside a command, or when it has
#: none): :func:`skidpc.cli.files.user_inputs` protects their machine files from ``-o``
#: in every command that takes the option.
_CATALOG: ContextVar[list[Path] | None] = ContextVar("skidpc_catalog", default=None)


def given_catalog() -> list[Path] | None:
    """The ``--catalog`` folders of the command that is running (None when none)."""
    return _CATALOG.get()


class Command(_PlainHelp, TyperCommand):
    """Every skidpc command (``cls=Command``)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._escape_help()

    def invoke(self, ctx: Any) -> Any:
        folders = ctx.params.get("catalog")
        token = _CATALOG.set([Path(f) for f in folders] if folders else None)
        try:
            return super().invoke(ctx)
        finally:
            _CATALOG.reset(token)


class Group(_PlainHelp, TyperGroup):
    """The ``skidpc`` and ``skidpc vehicles`` groups (``cls=Group``)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._escape_help()


def console(stderr: bool = False) -> Console:
    from ..writers import literal_console

    return literal_console(
        stderr=stderr,
        highlight=False,
        soft_wrap=False,
        width=200 if not sys.stdout.isatty() else None,
    )


def say(text: str, color: str | None = None, stderr: bool = False) -> None:
    """One plain line (or lines), coloured on a terminal: typer's echo, which needs no
    rich console (rich is for tables; ``skidpc validate`` starts without it)."""
    typer.secho(text, fg=color, err=stderr)


def fail_invalid(message: str) -> typer.Exit:
    say(message, "red", stderr=True)
    return typer.Exit(EXIT_INVALID)


#: The format a file name asks for, by its suffix (``-o x.csv`` writes CSV).
SUFFIX_FORMATS = {".csv": "csv", ".json": "json", ".xlsx": "xlsx"}


def output_format(fmt: str | None, output: Path | None, allowed: Sequence[str]) -> str:
    """The format to write: ``fmt`` when given, else the one ``-o``'s suffix names (a
    table for any other name, or for stdout). Refuses a name that contradicts ``fmt``
    (``-o x.csv --format json``) or a format the command cannot write."""
    named = SUFFIX_FORMATS.get(output.suffix.lower()) if output is not None else None
    if fmt is None:
        if named is not None and named not in allowed:
            raise fail_invalid(
                f"-o {output}: this command writes {', '.join(allowed)}, not {named}"
            )
        return named or "table"
    if named is not None and named != fmt:
        suffix = "a .txt name (or any other)" if fmt == "table" else f"a .{fmt} name"
        raise fail_invalid(
            f"-o {output} names a .{named} file but --format is {fmt}: "
            f"give -o {suffix}, or leave --format out"
        )
    return fmt


def wrote(output: Path) -> None:
    """The one line every command prints (on stderr) for a file it wrote with ``-o``."""
    say(f"wrote {output}", stderr=True)


def emit(text: str | bytes | Iterable[bytes | memoryview], output: Path | None) -> None:
    """``text`` (or UTF-8 bytes, or pieces of them written one after the other) on stdout,
    or into ``output`` (then one ``wrote FILE`` line on stderr)."""
    pieces = [text] if isinstance(text, bytes) else text
    if output is None:
        if isinstance(pieces, str):
            sys.stdout.write(pieces)
            return
        sys.stdout.flush()
        for piece in pieces:
            sys.stdout.buffer.write(piece)
        sys.stdout.buffer.flush()
        return
    try:
        if isinstance(pieces, str):
            output.write_text(pieces, encoding="utf-8")
        else:
            with output.open("wb") as file:
                for piece in pieces:
                    file.write(piece)
    except OSError as exc:
        raise fail_invalid(f"{output}: cannot write ({exc.strerror})") from None
    wrote(output)


def show(render: Any, output: Path | None, width: int = 200) -> None:
    """Print a rich renderable, or write it as plain text to ``output`` (``emit``)."""
    import io

    from ..writers import literal_console, print_all

    if output is None:
        print_all(console(), [render])
        return
    out = literal_console(file=io.StringIO(), width=width, highlight=False)
    print_all(out, [render])
    assert isinstance(out.file, io.StringIO)
    emit(out.file.getvalue(), output)


def exit_for(trails: Sequence[Trail]) -> typer.Exit:
    return typer.Exit(EXIT_OK if all(t.result.ok for t in trails) else EXIT_MODEL_ERROR)


def load_all(files: list[Path], catalog: list[Path] | None = None) -> list[tuple[Path, Scenario]]:
    """Validate every file before anything is computed; exit 2 on the first bad one(s)."""
    from ..scenario import ScenarioError, load_scenario

    loaded, problems = [], []
    presets = lazy_resolver(catalog)
    for f in files:
        if not f.exists():
            problems.append(missing_file(f))
            continue
        try:
            loaded.append((f, load_scenario(f, presets)))
        except ScenarioError as exc:
            problems.append(exc.report())
    if problems:
        raise fail_invalid("\n".join(problems))
    return loaded


def missing_file(path: Path) -> str:
    """``FILE: no such file; did you mean …?`` with the nearest scenario-like names in its
    folder (and in examples/, where the README's files are)."""
    import difflib

    folder = path.parent if str(path.parent) not in ("", ".") else Path(".")
    names: list[str] = []
    for where in (folder, Path("examples")):
        if where.is_dir():
            names += [
                str(p if where != Path(".") else p.name)
                for p in sorted(where.iterdir())
                if p.suffix.lower() in (".toml", ".json")
            ]
    names = list(dict.fromkeys(names))  # examples/ may be the folder itself
    near = difflib.get_close_matches(str(path), names, n=3, cutoff=0.6)
    if not near:
        near = difflib.get_close_matches(path.name, [Path(n).name for n in names], n=3)
        near = [n for n in names if Path(n).name in near]
    hint = f"; did you mean {', '.join(near)}?" if near else ""
    return f"{path}: no such file{hint}"


def load_machines(catalog: list[Path] | None) -> dict[str, Machine]:
    """The catalogue (built-in and the user's); exit 2 when a user file is invalid."""
    from ..catalogue import load_catalogue
    from ..scenario import ScenarioError

    try:
        return load_catalogue(catalog)
    except ScenarioError as exc:
        raise fail_invalid(exc.report()) from None
