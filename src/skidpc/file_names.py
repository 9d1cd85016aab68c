"""One wording for a file name the system cannot look up (standard library only).

A name is looked up (``os.stat``) before a file is read or written; when that fails for
a reason other than "no such file" the command line (:mod:`skidpc.cli.files`), the batch
table's ``scenario`` cell (:mod:`skidpc.batch`) and the file reader
(:func:`skidpc.scenario.files.read_raw`) all word the cause with :func:`lookup_problem`:
a folder or file name over 255 bytes, a whole name over the system's limit, a loop of
symbolic links, a NUL byte, a folder that may not be searched. The words do not echo the
name: each caller names it first in its own way (its option, cell or field).

Kept free of third-party imports: every command checks its files before anything else
loads.
"""

from __future__ import annotations

import errno
import os

#: Bytes a folder or file name (one part of a path) may have on the usual file systems.
NAME_MAX = 255
#: Bytes a whole path may have when the system does not say (Linux's ``PATH_MAX``).
PATH_MAX = 4096


def _bytes(text: str) -> int:
    """Bytes of ``text`` as the system encodes a file name."""
    return len(os.fsencode(text))


def _path_max() -> int:
    """Bytes a whole path may have, as the system says (else :data:`PATH_MAX`)."""
    try:
        return int(os.pathconf("/", "PC_PATH_MAX"))
    except (OSError, ValueError, AttributeError):
        return PATH_MAX


def _too_long(path: str) -> str:
    """Why ``path`` is too long: its longest part over :data:`NAME_MAX`, or the whole."""
    longest = max((_bytes(p) for p in path.replace(os.sep, "/").split("/")), default=0)
    if longest > NAME_MAX:
        return (
            f"the name is too long (a folder or file name in it is {longest} bytes; "
            f"each may have at most {NAME_MAX})"
        )
    return (
        f"the name is too long ({_bytes(path)} bytes in all; a path may have at most {_path_max()})"
    )


def lookup_problem(path: str | os.PathLike[str], exc: OSError | ValueError) -> str:
    """The one line (without the name) saying why ``path`` cannot be looked up, given the
    error looking it up raised, and what a name may be."""
    if isinstance(exc, ValueError):
        if "null" in str(exc).lower():
            return "the name holds a NUL byte; a file name may have any character but NUL"
        return f"the name is not a usable file name ({exc})"
    if exc.errno == errno.ENAMETOOLONG:
        return _too_long(os.fspath(path))
    if exc.errno == errno.ELOOP:
        return "the name is a loop of symbolic links; each link must lead to a file or a folder"
    reason = " ".join(str(exc.strerror or exc).split())  # one line, whatever the system says
    if isinstance(exc, PermissionError):
        return (
            f"the name cannot be looked up ({reason}); each folder in it must be one you may open"
        )
    return f"the name cannot be looked up ({reason})"


def lookup_error(path: str | os.PathLike[str]) -> OSError | ValueError | None:
    """The error looking up ``path`` raises; None when it can be looked up, existing or
    not (no such file, or a part of it that is a file, is not an error here)."""
    try:
        os.stat(path)
    except (FileNotFoundError, NotADirectoryError):
        return None
    except (OSError, ValueError) as exc:
        return exc
    return None


def name_problem(path: str | os.PathLike[str]) -> str | None:
    """Why the name ``path`` cannot be looked up (:func:`lookup_problem`); None when it
    can be, existing or not."""
    exc = lookup_error(path)
    return None if exc is None else lookup_problem(path, exc)
