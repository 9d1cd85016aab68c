"""Field paths (``segment[2].cone_index``) and the changes :meth:`Scenario.replace` makes.

A path names one field of a scenario, as error messages do: ``title``,
``vehicle.weight``, ``vehicle.tires.diameter``, ``vehicle.brakes.brake_power``,
``vehicle.bogie_tracks.width``, ``vehicle.gears[2].speed``, ``operation.turn_weight``,
``segment[2].cone_index``, ``model.traction``, ``max_load.max_slip``; gears and segments
are counted from 1, and ``[*]`` means every gear or segment.
"""

from __future__ import annotations

import re
import types
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, Any, Literal, Union, get_args, get_origin

import annotated_types as at
import numpy as np
from pydantic import BaseModel
from pydantic.fields import FieldInfo

from .errors import ScenarioError, close_match, cut, shown
from .schema import (
    BOGIE_KINDS,
    FIELD_UNITS,
    SECTION_MODELS,
    VEHICLE_MODELS,
    VEHICLE_TABLES,
    TrackedSkidder,
    WheeledVehicle,
)

if TYPE_CHECKING:
    from .schema import Scenario

Section = Literal[
    "", "vehicle", "tires", "brakes", "bogie_tracks", "gears", "operation", "segment", "model",
    "max_load",
]  # fmt: skip

#: Tables inside ``[vehicle]`` whose fields are ``vehicle.TABLE.FIELD`` (gears aside).
_VEHICLE_SUBTABLES = ("tires", "brakes", "bogie_tracks")
#: Top-level tables, besides the list of segments, whose fields are ``TABLE.FIELD``.
_TOP_TABLES = ("vehicle", "operation", "model", "max_load")
#: Every field a vehicle of some kind takes, but its tables.
_VEHICLE_FIELDS = sorted(
    {n for m in VEHICLE_MODELS.values() for n in m.model_fields} - set(VEHICLE_TABLES)
)
_SECTION_FIELDS: dict[str, list[str]] = {
    "": ["title", "units"],
    "vehicle": _VEHICLE_FIELDS,
    **{s: sorted(m.model_fields) for s, m in SECTION_MODELS.items() if s},
}
#: Paths replace refuses, with the reason.
_FIXED = {
    ("", "units"): "the numbers would keep their values; convert with scenario_in_units",
    ("vehicle", "kind"): "the fields differ between kinds; start from a scenario of that kind",
    ("vehicle", "preset"): "the catalogue machine was merged in when the file was read",
}
#: An example path for each table, for the message of a path that names a table.
_EXAMPLE = {
    "vehicle": "vehicle.weight",
    "operation": "operation.turn_weight",
    "segment": "segment[2].slope",
    "model": "model.traction",
    "max_load": "max_load.max_slip",
    "tires": "vehicle.tires.diameter",
    "gears": "vehicle.gears[1].speed",
    "brakes": "vehicle.brakes.brake_power",
    "bogie_tracks": "vehicle.bogie_tracks.width",
}
_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)(?:\[([0-9]+|\*)\])?")
_SOURCE = "replace"


@dataclass(frozen=True)
class FieldPath:
    """One parsed path: ``vehicle.gears[2].speed`` → section "gears", field "speed", index 1.

    index : 0-based gear or segment, ``"*"`` for every one, None outside lists;
    unit_kind : the field's kind in :data:`FIELD_UNITS` (for ``skidpc.units.input_to_us``),
    None for a field without a converted unit.
    """

    path: str
    section: Section
    field: str
    index: int | Literal["*"] | None
    unit_kind: str | None


def _fail(path: str, message: str) -> ScenarioError:
    """A refusal of ``path`` (at most :data:`MAX_ECHO` characters of it)."""
    return ScenarioError(_SOURCE, [f"{cut(path)}: {message}"])


def _tokens(path: str) -> list[tuple[str, str | None]]:
    out: list[tuple[str, str | None]] = []
    for part in path.split("."):
        m = _TOKEN.fullmatch(part)
        if m is None:
            raise _fail(path, "not a field path (e.g. operation.turn_weight, segment[2].slope)")
        out.append((m.group(1), m.group(2)))
    return out


def _index(path: str, name: str, raw: str | None) -> int | Literal["*"]:
    if raw is None:
        raise _fail(path, f"give the {name} as {name}[1] (counted from 1) or {name}[*] (all)")
    if raw == "*":
        return "*"
    if int(raw) < 1:
        raise _fail(path, f"{name}s are counted from 1")
    return int(raw) - 1


def _section(path: str, tokens: list[tuple[str, str | None]]) -> tuple[Section, int | Any, str]:
    """(section, index, field) of a tokenised path, or raise naming the path."""
    names = [t[0] for t in tokens]
    head, raw_index = tokens[0]
    for at_, (name, index) in enumerate(tokens):
        listed = (at_ == 0 and name == "segment") or (
            at_ == 1 and names[:2] == ["vehicle", "gears"]
        )
        if index is not None and not listed:
            raise _fail(path, f"'{name}' is not a list (only segment[n] and vehicle.gears[n])")
    if len(tokens) == 1:
        return "", None, head
    if head == "vehicle" and names[1] in _VEHICLE_SUBTABLES and len(tokens) == 3:
        return names[1], None, names[2]  # type: ignore[return-value]
    if head == "vehicle" and names[1] == "gears" and len(tokens) == 3:
        return "gears", _index(path, "gear", tokens[1][1]), names[2]
    if head in _TOP_TABLES and len(tokens) == 2:
        return head, None, names[1]  # type: ignore[return-value]
    if head == "segment" and len(tokens) == 2:
        return "segment", _index(path, "segment", raw_index), names[1]
    tops = ["title", "units", "vehicle", "operation", "segment", "model", "max_load"]
    if head not in tops:
        raise _fail(
            path, f"unknown field '{head}'{close_match(head, tops)} (allowed: {', '.join(tops)})"
        )
    raise _fail(path, "not a field path (e.g. vehicle.tires.diameter, vehicle.gears[1].speed)")


def parse_path(path: str, scenario: Scenario | None = None) -> FieldPath:
    """Parse a field path; raise :class:`ScenarioError` naming it if no scenario has it.

    With ``scenario``, the path must also fit it: a field its vehicle kind takes, an
    index within its gears or segments, not a field :meth:`Scenario.replace` refuses.
    """
    section, index, field = _section(path, _tokens(path))
    allowed = _SECTION_FIELDS[section]
    if field not in allowed:
        if scenario is not None and section == "vehicle":  # hint with this kind's fields
            kind_fields = VEHICLE_MODELS[scenario.vehicle.kind].model_fields
            allowed = sorted(set(kind_fields) - set(VEHICLE_TABLES))
        if section == "" and field in (*_TOP_TABLES, "segment"):
            raise _fail(path, f"is a table; name one of its fields (e.g. {_EXAMPLE[field]})")
        if section == "vehicle" and field in VEHICLE_TABLES:
            raise _fail(path, f"is a table; name one of its fields (e.g. {_EXAMPLE[field]})")
        raise _fail(
            path,
            f"unknown field '{cut(field)}'{close_match(field, allowed)} "
            f"(allowed: {', '.join(allowed)})",
        )
    fp = FieldPath(path, section, field, index, FIELD_UNITS.get((section, field)))
    if scenario is not None:
        table_locations(fp, scenario)
    return fp


# --------------------------------------------------------------------------- a scenario's
def field_model(fp: FieldPath, sc: Scenario) -> type[BaseModel]:
    """The model (table) that holds ``fp``'s field in ``sc``; raise if it has none."""
    kind = sc.vehicle.kind
    if fp.section == "vehicle":
        model: type[BaseModel] = VEHICLE_MODELS[kind]
        if fp.field not in model.model_fields:
            raise _fail(fp.path, f"a {kind} does not take this field")
        return model
    if fp.section == "tires" and not isinstance(sc.vehicle, WheeledVehicle):
        raise _fail(fp.path, f"a {kind} has no tires")
    if fp.section == "brakes" and not isinstance(sc.vehicle, WheeledVehicle):
        raise _fail(fp.path, f"a {kind} takes no brakes table (braking is for wheeled machines)")
    if fp.section == "bogie_tracks" and kind not in BOGIE_KINDS:
        raise _fail(
            fp.path, f"a {kind} has no bogie (bogie tracks are for a {' or '.join(BOGIE_KINDS)})"
        )
    if fp.section == "gears" and not isinstance(sc.vehicle, TrackedSkidder):
        raise _fail(fp.path, f"a {kind} has no gears (only a tracked_skidder has)")
    return SECTION_MODELS[fp.section]


def table_locations(fp: FieldPath, sc: Scenario) -> list[tuple[str | int, ...]]:
    """Where in ``sc.model_dump()`` the tables holding ``fp``'s field are."""
    reason = _FIXED.get((fp.section, fp.field))
    if reason is not None:
        raise _fail(fp.path, f"cannot be replaced: {reason}")
    field_model(fp, sc)
    if fp.section == "" or fp.section in _TOP_TABLES:
        return [(fp.section,) if fp.section else ()]
    if fp.section in _VEHICLE_SUBTABLES:
        return [("vehicle", fp.section)]
    prefix: tuple[str, ...] = ("vehicle", "gears") if fp.section == "gears" else ("segment",)
    count = len(sc.vehicle.gears) if isinstance(sc.vehicle, TrackedSkidder) else 0
    if fp.section == "segment":
        count = len(sc.segment)
    if fp.index == "*":
        return [(*prefix, i) for i in range(count)]
    assert isinstance(fp.index, int)
    if fp.index >= count:
        name = "gear" if fp.section == "gears" else "segment"
        raise _fail(fp.path, f"out of range; the scenario has {count} {name}{'s' * (count != 1)}")
    return [(*prefix, fp.index)]


@dataclass(frozen=True)
class FieldSpec:
    """A field's type and range, read from the model's metadata (for array checks)."""

    type: Literal["float", "int", "bool", "str", "literal"]
    optional: bool
    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None
    choices: tuple[Any, ...] = ()


def field_spec(model: type[BaseModel], name: str) -> FieldSpec:
    """Type, optionality and ``Gt/Ge/Lt/Le`` bounds of ``model``'s field ``name``."""
    info = model.model_fields[name]
    ann: Any = info.annotation
    metadata = list(info.metadata)
    optional = False
    if get_origin(ann) in (Union, types.UnionType):
        args = [a for a in get_args(ann) if a is not type(None)]
        optional = len(args) < len(get_args(ann))
        ann = args[0]
    if get_origin(ann) is Annotated:
        ann, *extras = get_args(ann)
        for extra in extras:
            metadata += extra.metadata if isinstance(extra, FieldInfo) else [extra]
    bounds: dict[str, float] = {}
    for m in metadata:
        for key, cls in (("gt", at.Gt), ("ge", at.Ge), ("lt", at.Lt), ("le", at.Le)):
            if isinstance(m, cls):
                bounds[key] = getattr(m, key)
    if get_origin(ann) is Literal:
        return FieldSpec("literal", optional, choices=get_args(ann))
    names = {float: "float", int: "int", bool: "bool", str: "str"}
    return FieldSpec(names[ann], optional, **bounds)  # type: ignore[arg-type]


def plain_value(value: Any, spec: FieldSpec) -> Any:
    """A value as a file would hold it: NumPy scalars as Python values; an integral
    float as an int for an int field (exactly representable, below 2**53)."""
    if isinstance(value, np.generic | np.ndarray) and np.ndim(value) == 0:
        value = value.item()
    if (
        spec.type == "int"
        and isinstance(value, float)
        and value.is_integer()
        and abs(value) < 2.0**53
    ):
        value = int(value)
    return value


def apply_changes(sc: Scenario, changes: Mapping[str, Any]) -> dict[str, Any]:
    """``sc``'s data (``model_dump(exclude_none=True)``) with ``changes`` set, in order.

    A value None removes the field, so that its default applies. Setting a field of an
    optional table the scenario lacks (``max_load.max_slip``, ``vehicle.brakes.braked``)
    creates that table; removing one leaves the table, which may then be empty.
    """
    if not isinstance(changes, Mapping):
        raise ScenarioError(
            _SOURCE, [f"give a mapping of field paths to values, not {type(changes).__name__}"]
        )
    data = sc.model_dump(exclude_none=True)
    for path, value in changes.items():
        if not isinstance(path, str):
            raise ScenarioError(_SOURCE, [f"{shown(path)}: a path is a string"])
        fp = parse_path(path, sc)
        spec = field_spec(field_model(fp, sc), fp.field)
        new = plain_value(value, spec)
        for loc in table_locations(fp, sc):
            table: Any = data
            for part in loc:
                if isinstance(part, str) and part not in table:
                    if new is None:  # nothing to remove from a table that is not there
                        break
                    table[part] = {}
                table = table[part]
            else:
                if new is None:
                    table.pop(fp.field, None)
                else:
                    table[fp.field] = new
    return data
