"""Every number of a result finite, or null with a diagnostic that says why (issue 15).

The models guard their divisions where valid inputs reach them; what is left — inputs far
from any logging machine that still pass validation (a 1e200 ft stopping distance, a log
weight of 1e-300 lb per MBF) — is caught here, once, on the typed result: a non-finite
number becomes null and the run gets a ``not_finite`` warning naming the fields. A cost per
unit of a run that produces nothing (a turn weight of 0) is null with the info
``cost_undefined``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from itertools import repeat
from operator import itemgetter
from typing import Any

from pydantic import BaseModel

from ..results import Diagnostic, MaxLoad, RunResult, Summary

VOLUME_UNITS = ("mbf", "ccf", "m3")
_UNIT_NAMES = {"mbf": "MBF", "ccf": "CCF", "m3": "m3"}

NOT_FINITE_SUGGESTION = (
    "check the magnitudes and units of the inputs: these values are far outside those of "
    "logging machines and trails, where the equations overflow"
)


def _nulled(obj: BaseModel, prefix: str, found: list[str]) -> BaseModel:
    """``obj`` with its non-finite float fields (nested models too) set to None; the
    paths of those fields are appended to ``found``."""
    update: dict[str, Any] = {}
    for name in type(obj).model_fields:
        value = getattr(obj, name)
        if isinstance(value, float) and not math.isfinite(value):
            update[name] = None
            found.append(f"{prefix}{name}")
        elif isinstance(value, BaseModel):
            new = _nulled(value, f"{prefix}{name}.", found)
            if new is not value:
                update[name] = new
    return obj.model_copy(update=update) if update else obj


def _finite(obj: BaseModel) -> bool:
    """True when :func:`_nulled` has nothing to null in ``obj`` (a quick look first: a
    result of 10,000 segments has some 200,000 numbers)."""
    for value in obj.__dict__.values():
        if isinstance(value, float):
            if not math.isfinite(value):
                return False
        elif isinstance(value, BaseModel):
            for inner in value.__dict__.values():  # a segment's directions, in place
                if isinstance(inner, float):
                    if not math.isfinite(inner):
                        return False
                elif isinstance(inner, BaseModel) and not _finite(inner):
                    return False
    return True


def _note(segment: int | None, where: str, fields: list[str]) -> Diagnostic:
    return Diagnostic.worded(
        "warning",
        "not_finite",
        segment,
        "{where}: {fields} not finite for these inputs (the equations overflow); reported as null",
        NOT_FINITE_SUGGESTION,
        where=where,
        fields=", ".join(fields) + (" is" if len(fields) == 1 else " are"),
    )


def curve_note(segment: int) -> Diagnostic:
    """``not_finite`` for a rut curve (rut depth after each round trip) that overflows; its
    non-finite points are null in the JSON of ``skidpc rut``."""
    return _note(segment, f"Rut depth, segment {segment}", ["the rut curve"])


def _max_load_nulled(ml: MaxLoad, notes: list[Diagnostic]) -> MaxLoad:
    found: list[str] = []
    segments: list[Any] = ml.segments
    if not all_finite(segments):
        segments = [
            s if _finite(s) else _nulled(s, f"max_load.segments[{s.index}].", found)
            for s in segments
        ]
    out = _nulled(ml.model_copy(update={"segments": segments}), "max_load.", found)
    if found:
        notes.append(_note(None, "Maximum load", found))
    assert isinstance(out, MaxLoad)
    return out


def all_finite(objs: Sequence[Any]) -> bool:
    """True when every float field of every one of ``objs`` (and of their nested models)
    is finite, found column by column: the sum of a column of floats is finite only when
    each of them is. False also when a sum of finite floats overflows, or the objects are
    not all alike; :func:`finite_result` then looks at each object (:func:`_finite`). A
    result of 10,000 segments has some 200,000 numbers."""
    if not objs:
        return True
    cls = type(objs[0])
    if set(map(type, objs)) != {cls} or not issubclass(cls, BaseModel):
        return False
    dicts = [o.__dict__ for o in objs]
    names = list(cls.model_fields)
    if not names:
        return True
    # each object's fields in one call (a tuple), the tuples then turned into columns
    rows = map(itemgetter(*names), dicts) if len(names) > 1 else ((d[names[0]],) for d in dicts)
    for column in zip(*rows, strict=True):
        if isinstance(column[0], BaseModel):
            if not all_finite(column):
                return False
            continue
        try:
            total = sum(column)  # numbers only (None, text or a model: TypeError)
        except TypeError:
            if any(map(isinstance, column, repeat(BaseModel))):
                return False  # a model among other values: the long way
            total = sum([x for x in column if isinstance(x, float)])
        if not math.isfinite(total):
            return False
    return True


def finite_result(result: RunResult, rows_checked: bool = False) -> RunResult:
    """``result`` with every non-finite number null and a ``not_finite`` warning for each
    segment (and for the summary, the rut table, the maximum load) that had one;
    ``rows_checked``: the segments' and the rut table's rows are known finite."""
    segments_ok = rows_checked or all_finite(result.segments)
    rut_ok = rows_checked or result.rut is None or all_finite(result.rut)
    if segments_ok and rut_ok and result.summary is None and result.max_load is None:
        return result
    notes: list[Diagnostic] = []
    update: dict[str, Any] = {}
    if not segments_ok:
        update["segments"] = _nulled_rows(result.segments, "Segment", notes)
    if result.summary is not None:
        found: list[str] = []
        summary = _nulled(result.summary, "", found)
        if found:
            update["summary"] = summary
            notes.append(_note(None, "Summary", found))
    if result.rut is not None and not rut_ok:
        update["rut"] = _nulled_rows(result.rut, "Rut depth, segment", notes)
    if result.max_load is not None:
        max_load = _max_load_nulled(result.max_load, notes)
        if max_load is not result.max_load:
            update["max_load"] = max_load
    if not notes:
        return result
    update["diagnostics"] = [*result.diagnostics, *notes]
    return result.model_copy(update=update)


def _nulled_rows(rows: list[Any], where: str, notes: list[Diagnostic]) -> list[Any]:
    """``rows`` (segment results or rut rows) with their non-finite numbers null, and a
    ``not_finite`` note for each row that had one (``where``: "Segment" and its index)."""
    out: list[Any] = []
    for row in rows:
        if _finite(row):
            out.append(row)
            continue
        found: list[str] = []
        out.append(_nulled(row, "", found))
        if found:
            notes.append(_note(row.index, f"{where} {row.index}", found))
    return out


def finite_summary(summary: Summary) -> Summary:
    """The summary as :func:`finite_result` leaves it: its non-finite numbers null."""
    out = _nulled(summary, "", [])
    assert isinstance(out, Summary)
    return out


def cost_notes(summary: Summary, weights: dict[str, float | None]) -> list[Diagnostic]:
    """``cost_undefined`` for each volume unit whose log weight is given but whose cost is
    null: the run produces nothing (turn weight 0) or its turn time is not finite."""
    out = []
    for unit in VOLUME_UNITS:
        if weights.get(unit) is None or getattr(summary, f"cost_per_{unit}") is not None:
            continue
        finite_time = math.isfinite(summary.turn_time)
        if summary.turn_weight == 0:
            reason = "the turn weight is 0, so production is 0"
        elif not finite_time:
            reason = "the turn time is not finite (a speed of 0), so production is 0"
        else:
            reason = "production is 0 or not finite"
        out.append(
            Diagnostic.worded(
                "info",
                "cost_undefined",
                None,
                "The cost per {unit} is undefined: {reason}; it is reported as null",
                None,
                unit=_UNIT_NAMES[unit],
                reason=reason,
            )
        )
    return out
