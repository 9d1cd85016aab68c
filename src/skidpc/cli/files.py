"""Checks of the command line's files before anything is read or written (issue 15, 7).

Each refusal is one line naming the file, and the command exits 2: an input that is a
folder, missing, unreadable, empty or binary, or whose name cannot be looked up (a part
over 255 bytes, a loop of symbolic links); an output (``-o``, ``--plot``) that is one of
the command's inputs, a folder, in a folder that does not exist, or a name that cannot be
looked up. The inputs of every command include the user's own files the scenario may
read: the machine files of the catalogue folders (``--catalog``, ``$SKIDPC_CATALOG``) and
the tire tables of ``$SKIDPC_TIRES``; no command writes over them.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from ..file_names import name_problem
from .common import CATALOG_ENV_VAR, TIRES_ENV_VAR, fail_invalid, given_catalog

#: Bytes read to tell a binary file from text.
_SNIFF = 8192
#: Characters of a file name a refusal shows (the rest is counted, not echoed).
SHOWN_NAME = 100


def shown(path: Path | str) -> str:
    """``path`` as a refusal names it: at most :data:`SHOWN_NAME` characters of it."""
    text = str(path)
    if len(text) <= SHOWN_NAME:
        return text
    return f"{text[:SHOWN_NAME]}… ({len(text)} characters)"


def input_problem(path: Path) -> str | None:
    """Why ``path`` cannot be a scenario file, in one line; None if it may be one."""
    name = shown(path)
    lookup = name_problem(path)
    if lookup is not None:
        return f"{name}: {lookup}"
    if not path.exists():
        from .common import missing_file

        return missing_file(path)  # "no such file; did you mean …?"
    if path.is_dir():
        return f"{name}: is a folder, not a scenario file (give a .toml or .json file)"
    try:
        with path.open("rb") as fh:
            head = fh.read(_SNIFF)
    except OSError as exc:
        return f"{name}: cannot be read ({exc.strerror or exc})"
    if not head.strip():
        return f"{name}: is empty; a scenario needs [vehicle], [operation] and [[segment]]"
    if b"\0" in head:
        return f"{name}: is a binary file, not a TOML or JSON scenario"
    try:
        path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        return (
            f"{name}: is not UTF-8 text (byte {exc.start}); a scenario is a TOML or JSON "
            "file in UTF-8"
        )
    except OSError as exc:
        return f"{name}: cannot be read ({exc.strerror or exc})"
    return None


def _resolved(path: Path) -> Path:
    """``path`` made absolute with its links followed, as far as they can be."""
    try:
        return path.resolve()
    except (OSError, RuntimeError, ValueError):  # a loop of links, a name too long
        return Path(os.path.abspath(path))


def same_file(a: Path, b: Path) -> bool:
    """Whether ``a`` and ``b`` name one file (by its inode when ``a`` exists, else by the
    resolved name); never raises."""
    try:
        if os.path.exists(a):
            return os.path.samefile(a, b)
    except (OSError, ValueError):
        pass
    return _resolved(a) == _resolved(b)


def user_inputs(catalog: list[Path] | None = None) -> list[tuple[Path, str]]:
    """The user's files a command may read besides those named on its line, each with
    how a refusal words it: every machine file (``*.toml``, what the catalogue reads) of
    the catalogue folders of ``catalog`` (default: the running command's ``--catalog``)
    and of ``$SKIDPC_CATALOG``, and the tire tables of ``$SKIDPC_TIRES``."""
    if catalog is None:
        catalog = given_catalog()
    folders = [(Path(f), f"--catalog {shown(f)}") for f in catalog or []]
    env = os.environ.get(CATALOG_ENV_VAR, "")
    folders += [(Path(f), f"${CATALOG_ENV_VAR}") for f in env.split(os.pathsep) if f]
    found: list[tuple[Path, str]] = []
    for folder, named in folders:
        try:
            files = sorted(folder.glob("*.toml")) if folder.is_dir() else []
        except (OSError, ValueError):
            continue
        found += [(p, f"a machine file of the catalogue ({named})") for p in files]
    tires = os.environ.get(TIRES_ENV_VAR, "")
    found += [(Path(p), f"a tire table of ${TIRES_ENV_VAR}") for p in tires.split(os.pathsep) if p]
    return found


def output_problem(
    output: Path,
    inputs: Iterable[Path],
    option: str = "-o",
    what: str = "an input scenario",
    *,
    others: Iterable[tuple[Path, str]] = (),
    catalog: list[Path] | None = None,
) -> str | None:
    """Why ``output`` cannot be written, in one line; None if it may be. ``what`` words
    an input it would overwrite; ``others`` are more inputs, each with its own words; the
    user's catalogue machines and tire tables (:func:`user_inputs` of ``catalog``) are
    inputs of every command."""
    name = shown(output)
    lookup = name_problem(output)
    if lookup is not None:
        return f"{option} {name}: {lookup}"
    protected = [(p, what) for p in inputs] + list(others) + user_inputs(catalog)
    for source, words in protected:
        if same_file(output, source):
            return f"{option} {name}: is {words}; refusing to overwrite it"
    if output.is_dir():
        return f"{option} {name}: is a folder; give a file name"
    folder = output.parent
    if not folder.exists():
        return f"{option} {name}: the folder {shown(folder)} does not exist"
    if not folder.is_dir():
        return f"{option} {name}: {shown(folder)} is not a folder"
    return None


def check_files(
    inputs: list[Path],
    outputs: Iterable[tuple[str, Path | None]] = (),
    *,
    others: Iterable[tuple[Path, str]] = (),
    catalog: list[Path] | None = None,
) -> None:
    """Exit 2 with one line per problem when an input or an output cannot be used.

    ``inputs`` are scenario files (checked as such); ``others`` are more files the
    command reads, each with the words of a refusal to overwrite it (a sale unit's trail
    files); the user's catalogue machines and tire tables are inputs too
    (:func:`output_problem`)."""
    problems = [p for p in (input_problem(f) for f in inputs) if p is not None]
    others = list(others)
    for option, out in outputs:
        if out is not None:
            problem = output_problem(out, inputs, option, others=others, catalog=catalog)
            if problem is not None:
                problems.append(problem)
    if problems:
        raise fail_invalid("\n".join(problems))
