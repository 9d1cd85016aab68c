"""What the pipeline (:mod:`.pipeline`) needs of a machine family, and the base of the
machine models (:mod:`.wheeled`, :mod:`.tracked`).

It sits below both: the pipeline chooses a model and runs it, the models know nothing of
the pipeline.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import fields, is_dataclass
from typing import Any, NamedTuple, Protocol

import numpy as np
import numpy.typing as npt

from ..results import Diagnostic, TrackedDirection, WheeledDirection, built
from . import diagnostics as diag
from .values import ScenarioValues

FloatArray = npt.NDArray[np.float64]
Direction = WheeledDirection | TrackedDirection


class MachineModel(Protocol):
    """What the pipeline needs of a machine family (implemented by :mod:`.wheeled` and
    :mod:`.tracked`). Arrays of ``segments`` are indexed ``[variant, segment]``."""

    #: The family's checks; ``segments.failure`` is 1 + the index of the failing one.
    checks: tuple[diag.Check, ...]
    tracked: bool

    def inputs(self, values: ScenarioValues) -> Any:
        """The array core's inputs (US units) from the scenario's values."""

    def segments(self, inputs: Any) -> Any:
        """The array core: every segment (and variant) at once. The result has ``failure``,
        ``travel_time``, ``log_normal_force``, ``log_tangential_force``, ``winch_tension``."""

    def clearance(self, values: ScenarioValues) -> Any:
        """The clearance the rut limit must stay below [in] (scalar or ``(V, 1)``)."""

    def pass_ruts(self, values: ScenarioValues, segments: Any) -> FloatArray:
        """Rut of each pass of a round trip [in], shape ``(V, S, passes)``."""

    def directions(self, segments: Any, v: int, j: int) -> tuple[Direction, Direction]:
        """The loaded and unloaded results of segment ``j`` of variant ``v``."""

    def direction_rows(
        self, segments: Any, v: int, count: int, factors: Factors = None
    ) -> DirectionRows:
        """:meth:`directions` of the first ``count`` segments of variant ``v``: the loaded
        ones, then the unloaded ones (built column by column; with ``factors``, the output
        factors of a unit system, each quantity in that system)."""

    def error(self, segments: Any, values: ScenarioValues, v: int, j: int) -> Diagnostic:
        """The diagnostic of the first failing check of segment ``j`` of variant ``v``."""

    def warnings(self, values: ScenarioValues, segments: Any, v: int) -> list[Diagnostic]:
        """Warnings of a run that went through (variant ``v``)."""

    def rut_warnings(self, values: ScenarioValues, count: int) -> list[Diagnostic]:
        """Warnings on the rut analysis of ``count`` segments."""

    def limits(self, segments: Any) -> dict[str, FloatArray]:
        """Per (variant, segment): ``slip``, ``unloaded_slip`` and, for wheeled machines,
        the axle loads of both directions and ``stopping_short`` (C-3 limits)."""


class DirectionRows(NamedTuple):
    """The rows of :meth:`MachineModel.direction_rows`; ``finite``: every number in them is
    finite (:func:`finite_columns` of the columns they were built from)."""

    loaded: Sequence[Direction]
    unloaded: Sequence[Direction]
    finite: bool

    @classmethod
    def of(
        cls, loaded: tuple[Sequence[Direction], bool], unloaded: tuple[Sequence[Direction], bool]
    ) -> DirectionRows:
        """The rows of two directions, each given as (rows, finite)."""
        return cls(loaded[0], unloaded[0], loaded[1] and unloaded[1])


def finite_columns(columns: Iterable[Sequence[Any]]) -> bool:
    """True when every float of ``columns`` (lists of Python numbers, None for a blank, text
    for a name) is finite, found as rows are built, so that the result's check
    (:func:`.finite.finite_result`) need not walk 10,000 rows again: the sum of floats is
    finite only when each of them is. False also when a sum of finite floats overflows
    (the rows are then looked at one by one)."""
    for values in columns:
        try:
            total = sum(values)
        except TypeError:  # None or text among the numbers
            total = sum([x for x in values if type(x) is float])
        if not math.isfinite(total):
            return False
    return True


#: The output factors of a unit system by result kind (:func:`skidpc.results.output_factors`),
#: or None for US units.
Factors = Mapping[str, float] | None


def column(values: Any, v: int, count: int, factor: float = 1.0) -> list[float]:
    """The first ``count`` segments of variant ``v`` of a ``(V, S)`` array as Python
    floats (as ``float(values[v, j])`` of each), times ``factor`` (an output factor:
    the same product as the Python float's, each element rounded once)."""
    a = np.asarray(values[v, :count], dtype=float)
    return list((a * factor if factor != 1.0 else a).tolist())


def columns(table: type[Any], arrays: Sequence[Any], v: int, count: int, factors: Factors) -> Any:
    """:func:`column` of each of ``arrays``, the fields of result table ``table`` in their
    order, each in the unit system of ``factors`` (US when None)."""
    scale = [unit_factor(table, n, factors) for n in list(table.model_fields)[: len(arrays)]]
    return [column(a, v, count, f) for a, f in zip(arrays, scale, strict=True)]


def unit_factor(table: type[Any], name: str, factors: Factors) -> float:
    """The factor of field ``name`` of result table ``table`` (its ``UNITS`` kind) in
    ``factors``; 1 for US units or a field without a unit."""
    kind = table.UNITS.get(name)
    return 1.0 if factors is None or kind is None else factors[kind]


def direction_table(
    plain: type[Any],
    limited: type[Any],
    arrays: Sequence[Any],
    limits: Any,
    v: int,
    count: int,
    factors: Factors,
) -> tuple[list[Any], bool]:
    """The rows of result table ``plain`` for the first ``count`` segments of variant
    ``v``, from ``arrays`` (its fields in order; in the unit system of ``factors``), or of
    ``limited`` (``plain`` and ``speed_limit``) when there are speed ``limits``; and
    whether every number in them is finite (:func:`finite_columns`)."""
    cols: list[list[Any]] = columns(plain, arrays, v, count, factors)
    names, cls = list(plain.model_fields), plain
    if limits is not None:
        cols.append(limit_names(limits, v, count))
        names, cls = [*names, "speed_limit"], limited
    rows = [built(cls, dict(zip(names, row, strict=True))) for row in zip(*cols, strict=True)]
    return rows, finite_columns(cols)


def limit_names(codes: Any, v: int, count: int) -> list[str]:
    """The names of the governing speed limits of variant ``v`` (:data:`SPEED_LIMITS`)."""
    from ..models.speed_limits import SPEED_LIMITS

    return [SPEED_LIMITS[int(c)] for c in column(codes, v, count)]


def first_row(arrays: list[Any], shape: tuple[int, ...]) -> int | None:
    """The length of one row of ``shape`` (variants × segments) when each of ``arrays``
    (flattened over ``shape``, trailing axes allowed) is the same in every row, NaN equal
    to NaN; else None. A maximum-load grid varies only the turn weight along its rows, so
    what does not depend on it is computed for one row and repeated (the models are
    elementwise: the same numbers)."""
    if len(shape) != 2 or shape[0] < 2:
        return None
    V, S = shape
    for values in arrays:
        rows = np.reshape(values, (V, S, -1))
        if not np.array_equal(rows, np.broadcast_to(rows[:1], rows.shape), equal_nan=True):
            return None
    return S


def alike_rows(shape: tuple[int, ...]) -> int | None:
    """:func:`first_row` of rows known to be alike: the length of one row of ``shape``
    (variants × segments; one row too, for a result kept from an evaluation of more)."""
    return shape[1] if len(shape) == 2 and shape[0] >= 1 else None


def repeated(value: Any, times: int) -> Any:
    """``value`` (an array, or a dataclass, named tuple or tuple of them) repeated
    ``times`` along its first axis; other values as they are."""
    if isinstance(value, np.ndarray):
        return np.tile(value, (times,) + (1,) * (value.ndim - 1))
    if is_dataclass(value) and not isinstance(value, type):
        return type(value)(
            **{f.name: repeated(getattr(value, f.name), times) for f in fields(value)}
        )
    if isinstance(value, tuple):
        items = [repeated(v, times) for v in value]
        return type(value)(*items) if hasattr(value, "_fields") else tuple(items)
    return value


class ArrayModel:
    """Base of the machine models: the family's checks and its array core's functions."""

    def __init__(
        self,
        checks: tuple[diag.Check, ...],
        tracked: bool,
        inputs: Callable[[ScenarioValues], Any],
        segments: Callable[[Any], Any],
        pass_ruts: Callable[[ScenarioValues, Any], FloatArray],
    ) -> None:
        self.checks, self.tracked = checks, tracked
        self.inputs, self.segments, self.pass_ruts = inputs, segments, pass_ruts

    def warnings(self, values: ScenarioValues, segments: Any, v: int) -> list[Diagnostic]:
        """Warnings of a run that went through; none unless a family adds its own."""
        return []

    def rut_warnings(self, values: ScenarioValues, count: int) -> list[Diagnostic]:
        """Warnings on the rut analysis; none unless a family adds its own."""
        return []
