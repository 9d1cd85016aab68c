"""Bases of one kind and segment count evaluated together (planning.md §5).

Two base scenarios (two trail files, say) that differ only in numbers — and in the
per-segment soil and traffic classes — are one scenario with those fields swept: the rows of
both go through one evaluation of the array path, each row carrying its own base's values
of the differing fields as extra columns (placed before the row's own cells, which apply
after them). Bases are merged only when everything else agrees: units, machine kind,
segment count, which optional fields are given, every other text value (suspension, track
type, traction model …) and the distributions; and only when a trial sweep accepts the
differing paths.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..api import sweep
from ..scenario import Scenario, ScenarioError
from ..scenario.distributions import Distributions
from .cells import SWEPT_TEXT

#: Leaves that do not enter the analysis (or are merged in already).
_IGNORED = {"title", "vehicle.preset"}


def leaves(data: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """A scenario's data as field path → value (``segment[2].cone_index``, from 1)."""
    out: dict[str, Any] = {}
    for key, value in data.items():
        path = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(leaves(value, f"{path}."))
        elif isinstance(value, list):
            for i, item in enumerate(value):
                if isinstance(item, Mapping):
                    out.update(leaves(item, f"{path}[{i + 1}]."))
                else:
                    out[f"{path}[{i + 1}]"] = item
        elif path not in _IGNORED:
            out[path] = value
    return out


def _swept(path: str, value: Any) -> bool:
    if isinstance(value, str):
        return path.rsplit(".", 1)[-1] in SWEPT_TEXT
    return isinstance(value, bool | int | float)


def _signature(sc: Scenario, values: dict[str, Any], distributions: Distributions) -> Any:
    fixed = tuple(sorted((p, repr(v)) for p, v in values.items() if not _swept(p, v)))
    return (sc.units, sc.kind, len(sc.segment), frozenset(values), fixed, repr(distributions))


def merge(
    bases: Sequence[tuple[Scenario, Distributions] | None],
) -> tuple[list[int], list[dict[str, Any]]]:
    """For each base (None: a refused group), the index of the base it is evaluated with
    (itself when it leads), and the values of the paths in which its set differs, which its
    rows carry as extra columns (empty for a set of one)."""
    lead = list(range(len(bases)))
    extra: list[dict[str, Any]] = [{} for _ in bases]
    found: dict[int, dict[str, Any]] = {}
    sets: dict[Any, list[int]] = {}
    for g, b in enumerate(bases):
        if b is not None:
            found[g] = leaves(b[0].model_dump(exclude_none=True))
            sets.setdefault(_signature(b[0], found[g], b[1]), []).append(g)
    for members in sets.values():
        first = found[members[0]]
        differ = [p for p in first if any(found[m][p] != first[p] for m in members[1:])]
        base = bases[members[0]]
        if len(members) < 2 or not differ or base is None:
            continue
        if not _accepted(base[0], {p: found[members[1]][p] for p in differ}):
            continue
        for m in members:
            lead[m] = members[0]
            extra[m] = {p: found[m][p] for p in differ}
    return lead, extra


def _accepted(base: Scenario, values: Mapping[str, Any]) -> bool:
    """A sweep of ``base`` takes these paths (it refuses a field it cannot vary)."""
    try:
        sweep(base, {p: np.asarray([v]) for p, v in values.items()})
    except ScenarioError:
        return False
    return True
