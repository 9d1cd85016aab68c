"""Error wording: :class:`ScenarioError` and the lines that name a field by its path.

A line reads ``segment[3].cone_index = -1: Input should be greater than 0``: the path
(segments and gears counted from 1), the value given and what is allowed.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Mapping
from typing import Any

from pydantic import BaseModel

from .schema import (
    BOGIE_KINDS,
    TRACKED_KINDS,
    TRACKED_ONLY_FIELDS,
    VEHICLE_KINDS,
    WHEELED_KINDS,
    WHEELED_ONLY_FIELDS,
    BogieTracks,
    Brakes,
    ClambunkSkidder,
    Forwarder,
    Gear,
    MaxLoad,
    ModelOptions,
    Operation,
    RubberTiredSkidder,
    Scenario,
    Segment,
    Tires,
    TrackedSkidder,
)


class ScenarioError(Exception):
    """A scenario that cannot be read or is invalid; ``problems`` are lines for the user."""

    def __init__(self, source: str, problems: list[str]):
        self.source = source
        self.problems = problems
        super().__init__(f"{source}: " + "; ".join(problems))

    def report(self) -> str:
        lines = [
            f"{self.source}: invalid scenario ({len(self.problems)} problem"
            f"{'s' if len(self.problems) != 1 else ''})"
        ]
        lines += [f"  - {p}" for p in self.problems]
        return "\n".join(lines)


def format_path(loc: Iterable[int | str]) -> str:
    """``('segment', 2, 'cone_index')`` → ``segment[3].cone_index`` (segments from 1)."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part + 1}]"
        else:
            out += ("." if out else "") + part
    return out


def _clean_loc(loc: tuple[int | str, ...]) -> tuple[int | str, ...]:
    # The discriminated union inserts the tag (``vehicle.forwarder.tires``); drop it.
    return tuple(
        p for i, p in enumerate(loc) if not (i == 1 and loc[0] == "vehicle" and p in VEHICLE_KINDS)
    )


def _lookup(data: Any, loc: tuple[int | str, ...]) -> tuple[bool, Any]:
    for part in loc:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return False, None
    return True, data


def _allowed_fields(raw: Mapping[str, Any], loc: tuple[int | str, ...]) -> list[str]:
    """Field names allowed at the table holding ``loc[-1]``, for "did you mean"."""
    parent = tuple(p for p in loc[:-1] if not isinstance(p, int))
    kind = raw.get("vehicle", {}).get("kind") if isinstance(raw.get("vehicle"), Mapping) else None
    vehicle_models: dict[str, type[BaseModel]] = {
        "tracked_skidder": TrackedSkidder,
        "forwarder": Forwarder,
        "clambunk_skidder": ClambunkSkidder,
    }
    vehicle_model = vehicle_models.get(str(kind), RubberTiredSkidder)
    models: dict[tuple[str, ...], type[BaseModel]] = {
        (): Scenario,
        ("vehicle",): vehicle_model,
        ("vehicle", "tires"): Tires,
        ("vehicle", "brakes"): Brakes,
        ("vehicle", "bogie_tracks"): BogieTracks,
        ("vehicle", "gears"): Gear,
        ("operation",): Operation,
        ("segment",): Segment,
        ("model",): ModelOptions,
        ("max_load",): MaxLoad,
    }
    model = models.get(parent)
    return sorted(model.model_fields) if model else []


def describe_error(err: Mapping[str, Any], raw: Mapping[str, Any]) -> str:
    loc = _clean_loc(tuple(err["loc"]))
    path = format_path(loc)
    etype = err["type"]
    found, value = _lookup(raw, loc)
    given = f" = {value!r}" if found and not isinstance(value, dict | list) else ""
    if etype == "extra_forbidden":
        name = str(loc[-1])
        kind = raw["vehicle"].get("kind") if isinstance(raw.get("vehicle"), Mapping) else None
        if loc[0] == "vehicle" and len(loc) == 2:
            if name == "bogie_tracks" and kind in VEHICLE_KINDS and kind not in BOGIE_KINDS:
                return (
                    f"{path}: a {kind} has no bogie; [vehicle.bogie_tracks] is for a "
                    f"{' or '.join(BOGIE_KINDS)}"
                )
            if name in TRACKED_ONLY_FIELDS and kind in WHEELED_KINDS:
                return (
                    f"{path}: '{name}' is a tracked-machine field; a {kind} does not take it "
                    f"(allowed: wheelbase, ballast_per_front_wheel, [vehicle.tires])"
                )
            if name in WHEELED_ONLY_FIELDS and kind in TRACKED_KINDS:
                return (
                    f"{path}: '{name}' is a wheeled-machine field; a tracked_skidder does "
                    "not take it"
                )
        allowed = _allowed_fields(raw, loc)
        near = difflib.get_close_matches(name, allowed, n=1, cutoff=0.6)
        hint = f"; did you mean '{near[0]}'?" if near else ""
        return f"{path}: unknown field '{name}'{hint} (allowed: {', '.join(allowed)})"
    if etype == "missing":
        return f"{path}: required field is missing"
    if etype == "union_tag_not_found":
        return f"vehicle.kind: required field is missing; allowed: {', '.join(VEHICLE_KINDS)}"
    if etype == "union_tag_invalid":
        kind = raw["vehicle"].get("kind")
        return f"vehicle.kind = {kind!r}: unknown vehicle kind; allowed: {', '.join(VEHICLE_KINDS)}"
    if etype in ("finite_number",):
        return f"{path}{given}: must be a finite number (not NaN or infinity)"
    msg = str(err["msg"])
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    if not path:
        return msg
    if etype.endswith("_type") or etype.endswith("_parsing"):
        msg = f"wrong type ({type(value).__name__}); {msg[0].lower()}{msg[1:]}"
    return f"{path}{given}: {msg}"


#: Deepest nesting a scenario has (``vehicle.gears[1].speed`` is 4 levels), with margin.
MAX_DEPTH = 8


def _find_non_finite(data: Any, loc: tuple[int | str, ...] = ()) -> list[str]:
    """NaN/inf anywhere in the raw data (pydantic stops at the union otherwise), and
    data nested deeper than any scenario (refused before it reaches pydantic)."""
    out: list[str] = []
    stack: list[tuple[Any, tuple[int | str, ...]]] = [(data, loc)]
    while stack:
        value, at = stack.pop()
        if isinstance(value, float) and not math.isfinite(value):
            out.append(
                f"{format_path(at)} = {value!r}: must be a finite number (not NaN or infinity)"
            )
        elif isinstance(value, Mapping | list) and len(at) >= MAX_DEPTH:
            out.append(f"{format_path(at)}: nested too deeply for a scenario")
        elif isinstance(value, Mapping):
            stack += reversed([(v, (*at, k)) for k, v in value.items()])
        elif isinstance(value, list):
            stack += reversed([(v, (*at, i)) for i, v in enumerate(value)])
    return out


def close_match(name: str, allowed: Iterable[str]) -> str:
    """``"; did you mean 'weight'?"`` when ``name`` is close to one of ``allowed``."""
    near = difflib.get_close_matches(name, list(allowed), n=1, cutoff=0.6)
    return f"; did you mean '{near[0]}'?" if near else ""
