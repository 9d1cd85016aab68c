"""Error wording: :class:`ScenarioError` and the lines that name a field by its path.

A line reads ``segment[3].cone_index = -1: Input should be greater than 0``: the path
(segments and gears counted from 1), the value given and what is allowed.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping, Sequence
from typing import Any, get_args, get_origin

from pydantic import BaseModel

from .schema import (
    BOGIE_KINDS,
    SECTION_MODELS,
    TRACKED_KINDS,
    TRACKED_ONLY_FIELDS,
    VEHICLE_KINDS,
    VEHICLE_MODELS,
    VEHICLE_TABLES,
    WHEELED_KINDS,
    WHEELED_ONLY_FIELDS,
    RubberTiredSkidder,
)

#: The most characters of a bad value a line echoes (then "…").
MAX_ECHO = 100
#: The most problems one report lists; then "… and N more problems".
MAX_PROBLEMS = 50
#: The longest line a refusal keeps (a safety net: lines echo at most MAX_ECHO of a value).
MAX_LINE = 1000
#: The largest integer a field takes: floats hold integers exactly up to 2**53.
MAX_INTEGER = 2**53


def shown(value: Any) -> str:
    """``repr(value)`` for a line: at most :data:`MAX_ECHO` characters (then "…"), lone
    surrogates escaped, an integer too long to print named by its size."""
    try:
        text = repr(value)
    except (ValueError, RecursionError):  # an int over Python's 4300-digit limit
        text = f"<an integer of {value.bit_length()} bits>" if isinstance(value, int) else "…"
    return text if len(text) <= MAX_ECHO else text[: MAX_ECHO - 1] + "…"


def cut(text: str) -> str:
    """``text`` (a name or path of the input, quoted in a line as given) cut to at most
    :data:`MAX_ECHO` characters, then "…"."""
    return text if len(text) <= MAX_ECHO else text[: MAX_ECHO - 1] + "…"


def _clean_line(line: str) -> str:
    """A line that encodes as UTF-8 and is at most :data:`MAX_LINE` characters."""
    line = line.encode("utf-8", "backslashreplace").decode("utf-8")
    return line if len(line) <= MAX_LINE else line[: MAX_LINE - 1] + "…"


def _is_more_line(line: str) -> bool:
    return line.startswith("… and ") and line.rstrip("s").endswith("more problem")


def capped(problems: list[str], count: int | None = None) -> list[str]:
    """At most :data:`MAX_PROBLEMS` lines, then one line saying how many more there are
    (of ``count`` problems in all; default: the lines given)."""
    lines = [p for p in problems if not _is_more_line(p)]
    total = len(lines) if count is None else max(count, len(lines))
    lines = lines[:MAX_PROBLEMS]
    more = total - len(lines)
    if more > 0:
        lines.append(f"… and {more} more problem{'s' if more != 1 else ''}")
    return lines


class ScenarioError(Exception):
    """A scenario that cannot be read or is invalid; ``problems`` are lines for the user.

    The lines are capped (:data:`MAX_PROBLEMS`, then "… and N more problems"); ``count``
    is the number of problems found (give it when ``problems`` is already capped).
    ``notes`` ("note: ...") follow the problems as lines of their own, not counted.
    """

    def __init__(
        self,
        source: str,
        problems: list[str],
        count: int | None = None,
        what: str = "scenario",
        notes: Sequence[str] = (),
    ):
        self.source = source
        self.what = what  # what the file is meant to be: "scenario", "sale unit"
        real = [p for p in problems if not _is_more_line(p) and p not in notes]
        self.count = len(real) if count is None else max(count, len(real))
        self.notes = list(notes)
        self.problems = capped([_clean_line(p) for p in real], self.count) + self.notes
        super().__init__(f"{source}: " + "; ".join(self.problems))

    def report(self) -> str:
        lines = [
            f"{self.source}: invalid {self.what} ({self.count} problem"
            f"{'s' if self.count != 1 else ''})"
        ]
        lines += [f"  - {p}" for p in self.problems]
        return "\n".join(lines)


class BudgetError(ScenarioError):
    """A job over its budget of segment evaluations, refused before anything is evaluated
    (Monte Carlo and sensitivity, sweeps, the maximum-load search); its one line says how
    large the job is, the limit, and what to ask for instead."""

    def __init__(self, source: str, line: str, evaluations: int, limit: int):
        super().__init__(source, [line])
        self.evaluations = evaluations
        self.limit = limit


def evaluation_count(n: int) -> str:
    """A count of segment evaluations as a budget's line writes it: ``10 M``, ``2.5 M``;
    below a million with separators (``80,000``); past 10^15 by its number of digits
    (a count of draws or samples may be any integer)."""
    if n >= 10**15:
        return count_text(n)
    if n < 1_000_000:
        return f"{n:,}"
    millions = f"{n / 1e6:.3g}"
    return f"{millions if 'e' not in millions else format(round(n / 1e6), ',')} M"


#: How a budget's line ends its advice of a shorter trail.
SHORTER_TRAIL = "(join segments of the same slope and soil)"


def over_the_limit(cells: int, limit: int) -> str:
    """``10 M segment evaluations; the limit is 5 M``, as a budget's line says it: the
    count rounded by :func:`evaluation_count`, in full where the rounding would make it
    read as the limit (``1,001,000 segment evaluations; the limit is 1 M``)."""
    count, most = evaluation_count(cells), evaluation_count(limit)
    if count == most and cells != limit:
        count = f"{cells:,}"
    return f"{count} segment evaluations; the limit is {most}"


def count_text(n: int) -> str:
    """A count with separators (``80,000``), past 10^15 as ``about 10^k``."""
    return f"about 10^{int(math.log10(n))}" if n >= 10**15 else f"{n:,}"


def count_problem(value: Any, name: str, at_least: int = 1) -> str | None:
    """The line refusing ``value`` as a count (draws, samples, chunk): a whole number of
    at least ``at_least`` (a bool is not one); None for a good count."""
    import numbers

    whole = isinstance(value, numbers.Integral) and not isinstance(value, bool)
    if whole and value >= at_least:
        return None
    return f"{name} = {shown(value)}: give a whole number of at least {at_least}"


_PLAIN_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,63}")


def plain_name(name: object) -> bool:
    """A field name a path can show: an identifier of at most 64 characters."""
    return isinstance(name, str) and _PLAIN_NAME.fullmatch(name) is not None


def format_path(loc: Iterable[int | str]) -> str:
    """``('segment', 2, 'cone_index')`` → ``segment[3].cone_index`` (segments from 1).

    The path stops before a name that is not an identifier (a key with a lone surrogate,
    a 500-character key): the line then names the table holding it.
    """
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part + 1}]"
        elif not plain_name(part):
            break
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


def _allowed_fields(
    raw: Mapping[str, Any], loc: tuple[int | str, ...], root: type[BaseModel] | None = None
) -> list[str]:
    """Field names allowed at the table holding ``loc[-1]``, for "did you mean"; in a file
    of another model than the scenario, ``root`` (its tables found through its fields)."""
    parent = tuple(str(p) for p in loc[:-1] if not isinstance(p, int))
    if root is not None:
        return sorted(_nested_model(root, parent).model_fields)
    kind = raw.get("vehicle", {}).get("kind") if isinstance(raw.get("vehicle"), Mapping) else None
    model: type[BaseModel] | None
    if parent == ("vehicle",):
        model = VEHICLE_MODELS.get(str(kind), RubberTiredSkidder)
    elif parent[:1] == ("vehicle",):  # a vehicle table: tires, gears, brakes, bogie_tracks
        table = parent[1] if len(parent) == 2 and parent[1] in VEHICLE_TABLES else None
        model = SECTION_MODELS.get(table) if table else None
    else:  # the scenario itself or a top-level section
        section = ".".join(parent)
        model = None if section in VEHICLE_TABLES else SECTION_MODELS.get(section)
    return sorted(model.model_fields) if model else []


#: A table's own rules (model validators) whose line names a field of the table rather
#: than the table: (the message's start, the field).
_VALIDATOR_FIELDS = (
    ("gear ", "gears"),
    ("a rigid track needs track_rollers", "track_rollers"),
    ("a flexible track needs road_wheels", "road_wheels"),
)


def _validator_path(path: str, msg: str) -> str:
    if path == "vehicle":
        for start, name in _VALIDATOR_FIELDS:
            if msg.startswith(start):
                return f"vehicle.{name}"
    return path


def _nested_model(model: type[BaseModel], names: tuple[str, ...]) -> type[BaseModel]:
    """The model of the table ``names`` below ``model`` (a field's model, or the model of
    its list's items); ``model`` itself where a name holds no table of a model."""
    for name in names:
        field = model.model_fields.get(name)
        inner = getattr(field, "annotation", None)
        while get_origin(inner) is not None and not isinstance(inner, type):
            inner = next((a for a in get_args(inner) if a is not type(None)), None)
        if not (isinstance(inner, type) and issubclass(inner, BaseModel)):
            return model
        model = inner
    return model


def describe_error(
    err: Mapping[str, Any], raw: Mapping[str, Any], model: type[BaseModel] | None = None
) -> str:
    """One line for one of pydantic's errors of ``raw``: the field's path, the value given
    and what is allowed; ``model``: the file's model when it is not the scenario."""
    loc = _clean_loc(tuple(err["loc"]))
    path = format_path(loc)
    etype = err["type"]
    found, value = _lookup(raw, loc)
    plain = all(plain_name(p) for p in loc if not isinstance(p, int))
    given = f" = {shown(value)}" if found and plain and not isinstance(value, dict | list) else ""
    if etype == "extra_forbidden":
        name = str(loc[-1])
        kind = raw["vehicle"].get("kind") if isinstance(raw.get("vehicle"), Mapping) else None
        if model is None and loc[0] == "vehicle" and len(loc) == 2:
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
        allowed = _allowed_fields(raw, loc, model)
        hint = close_match(name, allowed)
        given_name = f"'{name}'" if plain_name(name) else shown(name)
        path = cut(path) or "scenario"  # a name no path can show, at the top level
        return f"{path}: unknown field {given_name}{hint} (allowed: {', '.join(allowed)})"
    if etype == "missing":
        return f"{path}: required field is missing"
    if etype == "union_tag_not_found":
        return f"vehicle.kind: required field is missing; allowed: {', '.join(VEHICLE_KINDS)}"
    if etype == "union_tag_invalid":
        kind = raw["vehicle"].get("kind")
        hint = close_match(kind, VEHICLE_KINDS) if isinstance(kind, str) else ""
        return (
            f"vehicle.kind = {shown(kind)}: unknown vehicle kind{hint}; "
            f"allowed: {', '.join(VEHICLE_KINDS)}"
        )
    if etype in ("finite_number",):
        return f"{path}{given}: must be a finite number (not NaN or infinity)"
    msg = str(err["msg"])
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    if not path:
        return msg  # a scenario's cross-field rules: lines that start with their paths
    if msg.startswith("."):  # a table's rule, a line at each field (".gears[2].speed = …")
        return "\n".join(f"{path}{line}" for line in msg.split("\n"))
    path = _validator_path(path, msg)
    if etype.endswith("_type") or etype.endswith("_parsing"):
        msg = f"wrong type ({type(value).__name__}); {msg[0].lower()}{msg[1:]}"
    return f"{path}{given}: {msg}"


#: Deepest nesting a scenario has (``vehicle.gears[1].speed`` is 4 levels), with margin.
MAX_DEPTH = 8


def has_lone_surrogate(text: str) -> bool:
    """True when ``text`` holds a lone surrogate: it does not encode as UTF-8."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return True
    return False


def _clean(data: Any, depth: int) -> bool:
    """True when :func:`_find_non_finite` finds nothing in ``data`` (plain dicts, lists
    and values only; anything else takes the long way): one quick pass over a trail of
    10,000 segments."""
    if type(data) is dict:
        if depth >= MAX_DEPTH:
            return False
        for key in data:
            if type(key) is not str or not (key.isascii() or not has_lone_surrogate(key)):
                return False
        values: Any = data.values()
    elif type(data) is list:
        if depth >= MAX_DEPTH:
            return False
        values = data
    else:
        return _clean_value(data)
    for value in values:
        t = type(value)
        if t is float:
            if not math.isfinite(value):
                return False
        elif t is int:
            if abs(value) > MAX_INTEGER:
                return False
        elif t is str:
            if not value.isascii() and has_lone_surrogate(value):
                return False
        elif t is bool or value is None:
            continue
        elif not _clean(value, depth + 1):
            return False
    return True


def _clean_value(value: Any) -> bool:
    t = type(value)
    if t is float:
        return math.isfinite(value)
    if t is int:
        return abs(value) <= MAX_INTEGER
    if t is str:
        return value.isascii() or not has_lone_surrogate(value)
    return t is bool or value is None


def _find_non_finite(data: Any, loc: tuple[int | str, ...] = ()) -> list[str]:
    """What pydantic would not word by path, found in the raw data before it: NaN/inf
    anywhere (pydantic stops at the union otherwise), integers beyond ±2**53 (as out of
    range, not an OverflowError later), text that is not valid Unicode (a lone surrogate:
    refused, so every result encodes as UTF-8 JSON), and data nested deeper than any
    scenario."""
    if _clean(data, len(loc)):
        return []
    out: list[str] = []
    stack: list[tuple[Any, tuple[int | str, ...]]] = [(data, loc)]
    while stack:
        value, at = stack.pop()
        if isinstance(value, float) and not math.isfinite(value):
            out.append(
                f"{format_path(at)} = {value!r}: must be a finite number (not NaN or infinity)"
            )
        elif isinstance(value, int) and not isinstance(value, bool) and abs(value) > MAX_INTEGER:
            out.append(
                f"{format_path(at)} = {shown(value)}: out of range (no field takes a number "
                f"this large; integers are taken up to ±2**53 = {MAX_INTEGER})"
            )
        elif isinstance(value, str) and has_lone_surrogate(value):
            out.append(
                f"{format_path(at)} = {shown(value)}: not valid Unicode text (a lone "
                "surrogate); the scenario's text must encode as UTF-8"
            )
        elif isinstance(value, Mapping | list) and len(at) >= MAX_DEPTH:
            out.append(f"{format_path(at)}: nested too deeply for a scenario")
        elif isinstance(value, Mapping):
            for k in value:
                if isinstance(k, str) and has_lone_surrogate(k):
                    out.append(
                        f"{format_path(at) or 'scenario'}: the field name {shown(k)} is not "
                        "valid Unicode text (a lone surrogate)"
                    )
            stack += reversed([(v, (*at, k)) for k, v in value.items()])
        elif isinstance(value, list):
            stack += reversed([(v, (*at, i)) for i, v in enumerate(value)])
    return out


#: British spellings of the scenario's names, and the name meant.
BRITISH = {"tyres": "tires", "tyre": "tires", "tyre_size": "size", "metres": "distance"}


def american(name: str) -> str:
    """``name`` spelt as the scenario spells it: ``tyre`` → ``tire``, ``metre`` → ``meter``
    (``rubber_tyred_skidder`` → ``rubber_tired_skidder``)."""
    return name.replace("tyre", "tire").replace("metre", "meter")


def close_match(name: str, allowed: Iterable[str]) -> str:
    """``"; did you mean 'weight'?"`` when ``name`` is close to one of ``allowed``, or is
    a British spelling of one (:data:`BRITISH`, :func:`american`)."""
    import difflib

    allowed = list(allowed)
    for meant in (BRITISH.get(name), american(name)):
        if meant in allowed and meant != name:
            return f"; did you mean '{meant}'?"
    near = difflib.get_close_matches(name[:200], allowed, n=1, cutoff=0.6)
    return f"; did you mean '{near[0]}'?" if near else ""
