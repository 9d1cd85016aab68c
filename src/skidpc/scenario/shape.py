"""Limits on the shape of a JSON text (a request body, checked before anything parses
it; a scenario file the parser could not read for its nesting, to say where).

A scenario nests three or four levels (``{"segment": [{"cone_index": {"dist": ...}}]}``)
and its numbers have a few digits; a body nested a thousand levels deep makes the
parser, the validation and the pickling to a worker recurse past Python's limit, and an
integer of more than 4,300 digits cannot be read at all (``int`` refuses it). Such a
body is refused (422) with the path of the field where it goes over
(:func:`json_shape_problems`); a body within the limits costs two ``bytes.translate``
and a few ``bytes.replace`` calls (about 1 ms for 1 MB).
"""

from __future__ import annotations

import json
import re
from typing import Any

#: Levels of lists and tables a JSON body may nest.
MAX_DEPTH = 32
#: Digits of one number's integer part.
MAX_DIGITS = 1000
#: Problems named in one refusal of a body's shape.
MAX_SHAPE_PROBLEMS = 20
#: Characters of a path in a message (a path 32 levels deep is long).
MAX_PATH_CHARS = 80

_BRACKETS = bytes(b for b in range(256) if b not in b"[]{}")
_DIGITS = bytes(48 if 48 <= b <= 57 else 32 for b in range(256))  # digits to "0"
_TOKEN = re.compile(
    r'"(?:[^"\\]|\\.)*"|[\[\]{}:,]|-?[0-9][0-9.eE+-]*|[^\s\[\]{}:,"]+|\s+', re.DOTALL
)


def _too_deep(structure: bytes, depth: int) -> bool:
    """Whether a body's brackets (strings removed) nest more than ``depth`` levels (or
    do not pair up): each pass removes the innermost pairs."""
    for _ in range(depth):
        if not structure:
            return False
        shorter = structure.replace(b"[]", b"").replace(b"{}", b"")
        if shorter == structure:
            return True  # unpaired brackets: let the locator say where
        structure = shorter
    return bool(structure)


def shape_is_fine(body: bytes, depth: int = MAX_DEPTH, digits: int = MAX_DIGITS) -> bool:
    """The fast check (about 1 ms a megabyte, all in C): True when ``body`` has no run of
    more than ``digits`` digits and its brackets nest at most ``depth`` levels. Strings
    are not told apart here, so False may be a false alarm (brackets or digits inside a
    string): :func:`locate_shape_problems` then finds nothing; and a string's brackets
    may hide a deeper nesting, which the parser's and the workers' RecursionError guard
    then catches."""
    if b"0" * (digits + 1) in body.translate(_DIGITS):
        return False
    return not _too_deep(body.translate(None, _BRACKETS), depth)


def _path(frames: list[list[Any]]) -> str:
    out = ""
    for frame in frames:
        if frame[0] == "{":
            if frame[1] is not None:
                out = f"{out}.{frame[1]}" if out else str(frame[1])
        else:
            out += f"[{frame[1]}]"
    out = "body" + out if not out or out[0] == "[" else out
    out = out.encode("utf-8", "replace").decode("utf-8")
    return out if len(out) <= MAX_PATH_CHARS else out[: MAX_PATH_CHARS - 1] + "…"


def _key(token: str) -> str:
    try:
        return str(json.loads(token))[:40]
    except ValueError:
        return token[1:-1][:40]


def locate_shape_problems(text: str, depth: int = MAX_DEPTH, digits: int = MAX_DIGITS) -> list[str]:
    """``<path>: ...`` for each place a JSON text nests more than ``depth`` levels (the
    first only) or has a number of more than ``digits`` digits; lists counted from 1.
    A tokenizer in Python (0.2 s a megabyte): for a body the fast check refused."""
    frames: list[list[Any]] = []  # ["{", key, expecting_key] or ["[", index]
    problems: list[str] = []
    for match in _TOKEN.finditer(text):
        token = match.group()
        first = token[0]
        top = frames[-1] if frames else None
        if first in "[{":
            if top is not None and top[0] == "[" and top[1] == 0:
                top[1] = 1
            if len(frames) >= depth:
                problems.append(f"{_path(frames)}: nested more than {depth} levels deep")
                break
            frames.append(["{", None, True] if first == "{" else ["[", 0])
        elif first in "]}":
            if frames:
                frames.pop()
        elif first == ",":
            if top is not None and top[0] == "{":
                top[2] = True
            elif top is not None:
                top[1] += 1
        elif first == ":" or first.isspace():
            continue
        elif top is not None and top[0] == "{" and top[2]:
            top[1], top[2] = _key(token), False
        else:
            if top is not None and top[0] == "[" and top[1] == 0:
                top[1] = 1
            whole = token.lstrip("-").split(".")[0].split("e")[0].split("E")[0]
            if first in "-0123456789" and len(whole) > digits:
                problems.append(
                    f"{_path(frames)}: a number of {len(whole):,} digits; numbers have at "
                    f"most {digits:,}"
                )
        if len(problems) >= MAX_SHAPE_PROBLEMS:
            break
    return problems


def json_shape_problems(body: bytes) -> list[str]:
    """The problems of a JSON body's shape (none for a body within the limits)."""
    if shape_is_fine(body):
        return []
    return locate_shape_problems(body.decode("utf-8", "replace"))


def data_shape_problems(data: Any, depth: int = MAX_DEPTH, where: str = "") -> list[str]:
    """The same limit on parsed data (a TOML file's): the first path nested more than
    ``depth`` levels; iterative, so it never recurses."""
    stack: list[tuple[str, Any, int]] = [(where, data, 0)]
    while stack:
        path, value, level = stack.pop()
        if not isinstance(value, (dict, list)):
            continue
        if level >= depth:
            return [
                f"{_path([['{', path, False]]) if path else 'body'}: nested more than "
                f"{depth} levels deep"
            ]
        if isinstance(value, dict):
            stack.extend(
                (f"{path}.{k}" if path else str(k), v, level + 1) for k, v in value.items()
            )
        else:
            stack.extend((f"{path}[{i + 1}]", v, level + 1) for i, v in enumerate(value))
    return []
