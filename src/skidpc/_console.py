"""The ``skidpc`` console script: :func:`skidpc.cli.main`, started with fewer collections.

Starting a command creates some 100,000 objects that live as long as the process: the
modules of typer, pydantic and skidpc, their classes and functions, the scenario's
validator. CPython's cyclic garbage collector examines its youngest objects after every
700 allocations, so it walks these about a hundred times while a command starts, and
finds nothing to free (reference counting frees everything else as usual). Here the
threshold of that youngest generation is raised before anything is imported, which takes
about a tenth off ``skidpc validate`` (``benchmarks/bench_startup.py``), and high enough
that ``run`` or ``rut`` of 10,000 segments ends before the first collection (100,000 made
two, each walking some 100,000 live rows and dicts: 30-70 ms of a second); a collection
still happens after every :data:`YOUNG_THRESHOLD` allocations, so memory stays bounded in
a long command. ``skidpc serve`` keeps CPython's default: a server's pauses stay short.

This module imports nothing heavy, and changes nothing for a script that imports
:mod:`skidpc` or :mod:`skidpc.cli`.
"""

from __future__ import annotations

import gc
import sys
from collections.abc import Sequence

#: Allocations between two collections of the youngest generation (CPython: 700).
YOUNG_THRESHOLD = 1_000_000

#: Commands that keep CPython's thresholds.
DEFAULT_GC_COMMANDS = frozenset({"serve"})


def young_threshold(args: Sequence[str]) -> int | None:
    """The youngest generation's threshold for the command line ``args`` (without the
    program name); None keeps CPython's."""
    return None if args and args[0] in DEFAULT_GC_COMMANDS else YOUNG_THRESHOLD


def main(argv: Sequence[str] | None = None) -> None:
    args = list(sys.argv[1:] if argv is None else argv)
    threshold = young_threshold(args)
    if threshold is not None:
        gc.set_threshold(threshold, *gc.get_threshold()[1:])
        from . import _memory

        _memory.allow()  # a long search may raise malloc's thresholds (skidpc._memory)
    from .cli import main as cli_main

    cli_main(args)
