"""Checks of the command line's files before anything is read or written (issue 15, 7).

Each refusal is one line naming the file, and the command exits 2: an input that is a
folder, missing, unreadable, empty or binary; an output (``-o``, ``--plot``) that is one
of the input scenarios, a folder, or in a folder that does not exist.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from .common import fail_invalid

#: Bytes read to tell a binary file from text.
_SNIFF = 8192


def input_problem(path: Path) -> str | None:
    """Why ``path`` cannot be a scenario file, in one line; None if it may be one."""
    if not path.exists():
        from .common import missing_file

        return missing_file(path)  # "no such file; did you mean …?"
    if path.is_dir():
        return f"{path}: is a folder, not a scenario file (give a .toml or .json file)"
    try:
        with path.open("rb") as fh:
            head = fh.read(_SNIFF)
    except OSError as exc:
        return f"{path}: cannot be read ({exc.strerror or exc})"
    if not head.strip():
        return f"{path}: is empty; a scenario needs [vehicle], [operation] and [[segment]]"
    if b"\0" in head:
        return f"{path}: is a binary file, not a TOML or JSON scenario"
    try:
        path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        return (
            f"{path}: is not UTF-8 text (byte {exc.start}); a scenario is a TOML or JSON "
            "file in UTF-8"
        )
    except OSError as exc:
        return f"{path}: cannot be read ({exc.strerror or exc})"
    return None


def _same_file(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return a.resolve() == b.resolve()


def output_problem(
    output: Path, inputs: Iterable[Path], option: str = "-o", what: str = "an input scenario"
) -> str | None:
    """Why ``output`` cannot be written, in one line; None if it may be. ``what`` words
    an input it would overwrite."""
    for source in inputs:
        if _same_file(output, source) if output.exists() else output.resolve() == source.resolve():
            return f"{option} {output}: is {what}; refusing to overwrite it"
    if output.is_dir():
        return f"{option} {output}: is a folder; give a file name"
    folder = output.parent
    if not folder.exists():
        return f"{option} {output}: the folder {folder} does not exist"
    if not folder.is_dir():
        return f"{option} {output}: {folder} is not a folder"
    return None


def check_files(inputs: list[Path], outputs: Iterable[tuple[str, Path | None]] = ()) -> None:
    """Exit 2 with one line per problem when an input or an output cannot be used."""
    problems = [p for p in (input_problem(f) for f in inputs) if p is not None]
    for option, out in outputs:
        if out is not None:
            problem = output_problem(out, inputs, option)
            if problem is not None:
                problems.append(problem)
    if problems:
        raise fail_invalid("\n".join(problems))
