"""Which variants of a scenario are invalid, for many variants at once (NumPy).

A sweep varies a few fields of a base scenario over thousands of rows;
:func:`invalid_variants` says, row by row, whether :meth:`Scenario.replace` would refuse
that row, without building a pydantic model per row. It checks each varied field's
constraints (read from the model's field metadata: type, finite, ``Gt/Ge/Lt/Le``,
literal choices) and the cross-field rules of :mod:`.rules` — the same functions the
model validators call — in the scenario's units and, for an SI scenario, once more in
US units, as :func:`validate_scenario` does.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, cast

import numpy as np
import numpy.typing as npt
from pydantic_core import PydanticUndefined

from ..units import UnitSystem, input_to_us
from . import rules
from .errors import ScenarioError
from .extensions import WHEELED_MAX_LOAD_FIELDS, WHEELED_OPERATION_FIELDS
from .paths import FieldPath, FieldSpec, field_model, field_spec, parse_path, table_locations
from .schema import BOGIE_KINDS, SECTION_MODELS, Scenario, TrackedSkidder, WheeledVehicle

BoolArray = npt.NDArray[np.bool_]
Key = tuple[str, int | None, str]  # (section, 0-based index or None, field)

#: dtype kinds the array checks understand; other columns are checked row by row.
_VECTOR_KINDS = "biufU"
_INT_LIMIT = 2.0**53


def _column_ok(spec: FieldSpec, col: np.ndarray) -> BoolArray | None:
    """Rows whose value the field takes (type, finite, bounds); None: no row can be."""
    kind = col.dtype.kind
    numeric = kind in "iuf"
    if spec.type == "float" and numeric:
        x = col.astype(float)
        return _bounds(spec, x) & np.isfinite(x)
    if spec.type == "int" and kind in "iu":
        return _bounds(spec, col)
    if spec.type == "int" and kind == "f":
        finite = np.isfinite(col)
        whole = finite & (np.floor(np.where(finite, col, 0.0)) == col)
        return whole & (np.abs(col) < _INT_LIMIT) & _bounds(spec, col)
    if (spec.type == "bool" and kind == "b") or (spec.type == "str" and kind == "U"):
        return np.ones(col.shape, dtype=bool)
    if spec.type == "literal" and kind == "U":
        return np.isin(col, np.array(spec.choices, dtype=str))
    return None


def _bounds(spec: FieldSpec, x: np.ndarray) -> BoolArray:
    ok = np.ones(x.shape, dtype=bool)
    if spec.gt is not None:
        ok &= x > spec.gt
    if spec.ge is not None:
        ok &= x >= spec.ge
    if spec.lt is not None:
        ok &= x < spec.lt
    if spec.le is not None:
        ok &= x <= spec.le
    return ok


class _Variants:
    """The varied fields (arrays) over a base scenario (scalars), in one unit system."""

    def __init__(self, base: Scenario, values: dict[Key, tuple[FieldPath, FieldSpec, Any]]):
        self.base = base
        self.values = values

    def _table(self, section: str, index: int | None) -> Any:
        """The base's table of ``section`` (None: an optional table it lacks)."""
        b = self.base
        if section == "gears":
            assert isinstance(b.vehicle, TrackedSkidder) and index is not None
            return b.vehicle.gears[index]
        if section == "segment":
            assert index is not None
            return b.segment[index]
        if section in ("tires", "brakes", "bogie_tracks"):
            return getattr(b.vehicle, section, None)
        if section == "":
            return b
        return getattr(b, section)  # vehicle, operation, model, max_load

    def get(self, section: str, index: int | None, field: str) -> Any:
        """The field's values: the varied column, or the base's value (its default in an
        optional table the base lacks; None for a required one)."""
        key = (section, index, field)
        if key in self.values:
            return self.values[key][2]
        table = self._table(section, index)
        if table is None:
            default = SECTION_MODELS[section].model_fields[field].default
            return None if default is PydanticUndefined else default
        return getattr(table, field)

    def has_table(self, section: str) -> bool:
        """The optional table is in every variant: the base has it or a column sets it."""
        return self._table(section, None) is not None or any(k[0] == section for k in self.values)

    def tables_complete(self) -> bool:
        """Every optional table a column creates gets its required fields."""
        for section in ("brakes", "bogie_tracks", "model", "max_load"):
            if self._table(section, None) is None and self.has_table(section):
                required = SECTION_MODELS[section].model_fields.items()
                if any(f.is_required() and not self.varied(n) for n, f in required):
                    return False
        return True

    def varied(self, field: str, section: str | None = None) -> bool:
        return any(k[2] == field and section in (None, k[0]) for k in self.values)

    def in_us(self, base_us: Scenario) -> _Variants:
        """The same variants in US units (converted columns; ``base_us`` = base.to_us())."""
        values = {}
        for key, (fp, spec, x) in self.values.items():
            if fp.unit_kind is not None and spec.type == "float":
                x = input_to_us(
                    cast(Any, np.asarray(x, dtype=float)), fp.unit_kind, self.base.units
                )
            values[key] = (fp, spec, x)
        return _Variants(base_us, values)

    def field_ok(self) -> BoolArray:
        ok = np.array(True)
        for _fp, spec, x in self.values.values():
            if spec.type in ("float", "int"):
                ok = ok & _bounds(spec, np.asarray(x)) & np.isfinite(np.asarray(x, dtype=float))
        return np.asarray(ok)

    def rules_hold(self, units: UnitSystem) -> BoolArray:
        ok = self._vehicle_rules(units) & self._extension_rules()
        kind = self.base.vehicle.kind
        suspension = self.get("operation", None, "suspension")
        if suspension is None:
            suspension = "full" if kind == "forwarder" else "dragged"
        dragged = np.asarray(suspension) == "dragged"
        log_length = self.get("operation", None, "log_length")
        if log_length is None:
            return ok & ~dragged
        arch = self.get("operation", None, "arch")
        rigid = dragged & (np.asarray(self.get("model", None, "log")) == "rigid")
        uses_arch = dragged & (kind in BOGIE_KINDS or np.asarray(arch)) & ~rigid
        hitch_height = self.get("vehicle", None, "hitch_height")
        fits = rules.arch_fits(
            hitch_height, log_length, units, tracked=isinstance(self.base.vehicle, TrackedSkidder)
        )
        terms = rules.rigid_log_terms(
            hitch_height,
            log_length,
            self.get("operation", None, "hold_distance"),
            self.get("operation", None, "log_cg_distance"),
            self.get("operation", None, "butt_first"),
            units,
        )
        rigid_fits = rules.rigid_log_fits(terms)
        return ok & (~uses_arch | fits) & (~rigid | rigid_fits)

    def _extension_rules(self) -> BoolArray:
        """The Part C rules but the rigid log's: tables, vehicle family, [max_load]."""
        tracked = isinstance(self.base.vehicle, TrackedSkidder)
        if not self.tables_complete():
            return np.array(False)
        traction = self.get("model", None, "traction")
        wheeled_only = [("model", "traction")] + [
            ("operation", f) for f in WHEELED_OPERATION_FIELDS
        ]
        if self.has_table("max_load"):
            wheeled_only += [("max_load", f) for f in WHEELED_MAX_LOAD_FIELDS]
        if tracked and any(self.get(s, None, f) is not None for s, f in wheeled_only):
            return np.array(False)
        segments = range(len(self.base.segment))
        wants_rut = all(self.get("segment", i, "max_rut_depth") is not None for i in segments)
        if self.get("operation", None, "required_trips") is not None and not wants_rut:
            return np.array(False)
        if not self.has_table("max_load"):
            return np.array(True)
        ok = rules.max_slip_ok(self.get("max_load", None, "max_slip"), traction, tracked=tracked)
        if self.get("max_load", None, "required_trips") is not None and not wants_rut:
            return np.array(False)
        return ok

    def _vehicle_rules(self, units: UnitSystem) -> BoolArray:
        v = self.base.vehicle
        low = self.get("vehicle", None, "min_speed")
        high = self.get("vehicle", None, "max_speed")
        ok = rules.speeds_ordered(0.0 if low is None else low, 0.0 if high is None else high, units)
        if isinstance(v, WheeledVehicle):
            rim = self.get("tires", None, "rim_diameter")
            return ok & rules.rim_inside_tire(rim, self.get("tires", None, "diameter"))
        assert isinstance(v, TrackedSkidder)
        track_type = self.get("vehicle", None, "track_type")
        ok = ok & rules.rigid_track_ok(track_type, self.get("vehicle", None, "track_rollers"))
        ok = ok & rules.flexible_track_ok(track_type, self.get("vehicle", None, "road_wheels"))
        gears = range(len(v.gears))
        speeds = np.stack(np.broadcast_arrays(*(self.get("gears", i, "speed") for i in gears)), -1)
        pulls = np.stack(
            np.broadcast_arrays(*(self.get("gears", i, "drawbar_pull") for i in gears)), -1
        )
        ok = ok & rules.rising(speeds) & rules.falling(pulls)
        wants_rut = all(
            self.get("segment", i, "max_rut_depth") is not None
            for i in range(len(self.base.segment))
        )
        if wants_rut and self.get("vehicle", None, "road_wheel_diameter") is None:
            ok = ok & np.array(False)
        return ok


def _columns(columns: Mapping[str, Any]) -> tuple[dict[str, np.ndarray], int]:
    cols = {p: np.asarray(c) for p, c in columns.items()}
    lengths = {c.shape for c in cols.values()}
    if any(c.ndim != 1 for c in cols.values()) or len(lengths) > 1:
        shapes = ", ".join(f"{p}: {c.shape}" for p, c in cols.items())
        raise ValueError(f"columns must be 1-D arrays of one length; got {shapes}")
    return cols, (next(iter(lengths))[0] if lengths else 0)


def _row_by_row(base: Scenario, cols: Mapping[str, np.ndarray], n: int) -> BoolArray:
    """The reference: ``replace`` on each row (for columns of other dtypes, e.g. object)."""
    out = np.zeros(n, dtype=bool)
    for i in range(n):
        try:
            base.replace({p: c[i] for p, c in cols.items()})
        except ScenarioError:
            out[i] = True
    return out


def invalid_variants(base: Scenario, columns: Mapping[str, Any]) -> BoolArray:
    """True where ``base.replace({path: columns[path][i] for path in columns})`` raises.

    ``columns`` maps paths (as :meth:`Scenario.replace` takes them; ``segment[*].x``
    sets every segment) to 1-D arrays of one length n, in the base's units; returns a
    bool array of shape (n,). Bool, int, float and str columns are checked as arrays;
    a column of another dtype (e.g. object, holding None) falls back to ``replace`` row
    by row. A path no variant can take (unknown, index out of range, a field this
    vehicle kind lacks, ``units``) raises :class:`ScenarioError`; columns that are not
    1-D of one length raise ValueError.
    """
    cols, n = _columns(columns)
    values: dict[Key, tuple[FieldPath, FieldSpec, Any]] = {}
    for path, col in cols.items():
        fp = parse_path(path, base)
        locations = table_locations(fp, base)
        spec = field_spec(field_model(fp, base), fp.field)
        if col.dtype.kind not in _VECTOR_KINDS:
            return _row_by_row(base, cols, n)
        for loc in locations:
            index = loc[-1] if fp.section in ("gears", "segment") else None
            assert index is None or isinstance(index, int)
            values[(fp.section, index, fp.field)] = (fp, spec, col)
    if base.units != "us":
        try:
            base.to_us()
        except ScenarioError:  # only a base not built by validate_scenario
            return _row_by_row(base, cols, n)
    with np.errstate(all="ignore"):
        return _check(base, values, n)


def _check(
    base: Scenario, values: dict[Key, tuple[FieldPath, FieldSpec, Any]], n: int
) -> BoolArray:
    ok = np.ones(n, dtype=bool)
    typed: dict[Key, tuple[FieldPath, FieldSpec, Any]] = {}
    for key, (fp, spec, col) in values.items():
        col_ok = _column_ok(spec, col)
        if col_ok is None:  # wrong type on every row
            return np.ones(n, dtype=bool)
        ok &= col_ok
        typed[key] = (fp, spec, col.astype(float) if spec.type == "float" else col)
    view = _Variants(base, typed)
    ok &= view.rules_hold(base.units)
    if base.units != "us":
        us = view.in_us(base.to_us())
        ok &= us.field_ok() & us.rules_hold("us")
    return ~ok
