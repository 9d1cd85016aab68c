"""Calibration from a time study: fit speed ceilings, skid resistance and terminal time.

:func:`calibrate` fits fields of a scenario to observed legs and turns (a CSV file, a
DataFrame or a list of dicts) by bounded least squares on the residuals of time. Each row
is a one-segment trail; every evaluation of the model is one array evaluation with the
rows as the variants of a sweep, the finite-difference Jacobian one more with the
perturbed parameters stacked. ``docs/calibration.md`` describes the method.
"""

from __future__ import annotations

import csv
import io
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from .csv_dialect import decimal_points, semicolons
from .scenario import Scenario, ScenarioError
from .scenario.extensions import SURFACES
from .units import INPUT_UNITS, UnitSystem, input_from_us

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from matplotlib.figure import Figure

    from .analysis.pipeline import Evaluation

FloatArray = npt.NDArray[np.float64]
__all__ = ["CalibrationResult", "Estimate", "ObservationError", "calibrate", "FIT_PARAMETERS"]

#: What ``fit`` may name → the scenario fields it fits.
FIT_PARAMETERS: dict[str, tuple[str, ...]] = {
    "speed_limits": ("operation.speed_limit_loaded", "operation.speed_limit_unloaded"),
    "skid_resistance": ("operation.skid_resistance",),
    "terminal_time": ("operation.terminal_time",),
}
DIRECTIONS = ("loaded", "unloaded", "turn")
REQUIRED = ("distance", "slope", "direction", "time")
#: Number columns → the field of the one-segment trail they set.
PATHS = {c: f"segment[1].{c}" for c in ("distance", "slope", "cone_index")}
PATHS["turn_weight"] = "operation.turn_weight"
#: Unit kinds (skidpc.units.INPUT_UNITS) of the columns that have one.
KINDS = {"distance": "trail_length", "cone_index": "pressure", "turn_weight": "weight"}
#: The unit of each fitted field, US and SI.
_UNITS = {"speed_limit_loaded": ("mph", "km/h"), "speed_limit_unloaded": ("mph", "km/h")}
_UNITS |= {"skid_resistance": ("", ""), "terminal_time": ("min", "min")}
_MPH = 88.0  # ft/min per mph
#: The rows that identify each field best.
_LEGS = {f: "turn" if "terminal" in f else "unloaded" if "unloaded" in f else "loaded" for f in
         (f for fields in FIT_PARAMETERS.values() for f in fields)}  # fmt: skip
#: Difference steps: the slip search's grid makes the speed a staircase in skid resistance.
_STEPS = {"operation.skid_resistance": 0.03}
_NEEDS = "distance, slope, direction, time"
_HEADER = re.compile(r"^\s*([^\[\]]*?)\s*(?:\[\s*([^\]]*?)\s*\])?\s*$")


class ObservationError(ValueError):
    """Unusable observations: one line naming the row (1-based data row) and column."""


# --------------------------------------------------------------------------- reading
@dataclass(frozen=True)
class Observations:
    """The observed rows in the scenario's units (number columns NaN where not given)."""

    source: str
    rows: npt.NDArray[np.intp]  # 1-based data row of each observation
    direction: npt.NDArray[np.intp]  # index into DIRECTIONS
    time: FloatArray  # s
    numbers: dict[str, FloatArray]  # distance, slope, cone_index, turn_weight
    surface: npt.NDArray[Any] | None  # surface names, "" where not given


def _read_csv(path: Path) -> tuple[str, list[str], list[tuple[int, list[Any]]]]:
    name = path.name
    try:
        data = b"" if path.is_dir() else path.read_bytes()
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ObservationError(f"{name}: not a CSV file (not UTF-8 text)") from None
    except OSError as exc:
        raise ObservationError(f"{name}: cannot be read ({exc.strerror or exc})") from None
    problem = (
        "is a folder, not a CSV file" if path.is_dir()
        else "is a binary file, not a CSV file" if "\0" in text[:8192]
        else f"is empty; give a header row ({_NEEDS})" if not text.strip()
        else None
    )  # fmt: skip
    if problem:
        raise ObservationError(f"{name}: {problem}")
    delimiter = ";" if semicolons(text.splitlines()[0]) else ","
    reader = csv.reader(io.StringIO(text), delimiter=delimiter, strict=True)
    try:
        header, *body = list(reader)
    except csv.Error as exc:
        raise ObservationError(f"{name}, row {reader.line_num - 1}: not CSV ({exc})") from None
    body = decimal_points(body) if delimiter == ";" else body  # a spreadsheet's: 237,7
    # a blank line is counted, as a spreadsheet numbers it
    return name, header, [(i, c) for i, c in enumerate(body, start=1) if any(x.strip() for x in c)]


def _read_table(source: Any) -> tuple[str, list[str], list[tuple[int, list[Any]]]]:
    """(name, header, [(1-based row, cells)]) of a CSV path, a DataFrame or dicts."""
    if isinstance(source, str | Path):
        path = Path(source)
        if not path.exists():
            raise ObservationError(f"{path}: no such file")
        return _read_csv(path)
    if hasattr(source, "columns") and hasattr(source, "itertuples"):  # a pandas DataFrame
        header = [str(c) for c in source.columns]
        body = [list(r) for r in source.itertuples(index=False, name=None)]
    elif isinstance(source, Sequence) and all(isinstance(r, Mapping) for r in source):
        header = [str(k) for k in dict.fromkeys(k for r in source for k in r)]
        body = [[r.get(k) for k in header] for r in source]
    else:
        raise TypeError("observations: give a CSV path, a pandas DataFrame or a list of dicts")
    return "observations", header, [(i, cells) for i, cells in enumerate(body, start=1)]


def _columns(name: str, header: list[str]) -> dict[str, tuple[int, str | None]]:
    """Known column → (position, unit stated in the header or None)."""
    found: dict[str, tuple[int, str | None]] = {}
    for k, text in enumerate(header):
        m = _HEADER.match(str(text))
        key = m.group(1).strip().lower().replace(" ", "_") if m else ""
        if key not in (*REQUIRED, *PATHS, "surface"):
            continue  # other columns (an id, notes) are ignored
        if key in found:
            raise ObservationError(f"{name}, header: two columns give {key}")
        found[key] = (k, (m.group(2) or None) if m else None)
    missing = [c for c in REQUIRED if c not in found]
    if len(missing) == len(REQUIRED):
        raise ObservationError(f"{name}: not a time study CSV: none of the columns {_NEEDS}")
    if missing:
        raise ObservationError(f"{name}, header: missing column {missing[0]} (needs {_NEEDS})")
    return found


def _empty(raw: Any) -> bool:
    blank = isinstance(raw, str) and not raw.strip()
    return raw is None or blank or (isinstance(raw, float) and math.isnan(raw))


def _numbers(where: str, column: str, cells: list[tuple[int, Any]], required: bool) -> FloatArray:
    out = np.full(len(cells), np.nan)
    for k, (row, raw) in enumerate(cells):
        at = f"{where}, row {row}, column {column}"
        if _empty(raw):
            if required:
                raise ObservationError(f"{at}: is empty; give a number")
            continue
        try:
            out[k] = math.nan if isinstance(raw, bool) else float(raw)
        except (TypeError, ValueError):
            out[k] = math.nan
        if not math.isfinite(out[k]):
            raise ObservationError(f"{at}: {str(raw)[:40]!r} is not a number")
        if column == "time" and out[k] <= 0:
            sign = "negative" if out[k] < 0 else "zero"
            raise ObservationError(f"{at}: {out[k]:g} is {sign}; a time is seconds > 0")
    return out


def _choices(where: str, column: str, cells: list[tuple[int, Any]], allowed: Sequence[str]) -> Any:
    out = np.array(["" if _empty(raw) else str(raw).strip().lower() for _, raw in cells], object)
    bad = [k for k, text in enumerate(out) if text not in allowed and (text or column != "surface")]
    if bad:
        import difflib

        (row, raw), near = cells[bad[0]], difflib.get_close_matches(out[bad[0]], allowed, n=1)
        raise ObservationError(
            f"{where}, row {row}, column {column}: {str(raw)[:40]!r} is not one of "
            f"{', '.join(allowed)}" + (f"; did you mean {near[0]}?" if near else "")
        )
    return out


def _factor(where: str, column: str, unit: Any, system: UnitSystem, target: UnitSystem) -> float:
    """Factor from the column's unit (the header's, else ``system``'s) to ``target``'s."""
    units = INPUT_UNITS[KINDS[column]] if column in KINDS else ("s", "s")
    src, dst = unit or units[system == "si"], units[target == "si"]
    if column == "slope" and unit not in (None, "%", "percent"):
        raise ObservationError(f"{where}, header: column slope is in %, not {unit!r}")
    if column == "slope" or src == dst:
        return 1.0
    from .units import unit_factor

    try:
        return unit_factor(src, dst)
    except Exception:  # pint: an undefined unit or one of another dimension
        raise ObservationError(
            f"{where}, header: {column}: {src!r} is not a unit of {dst}"
        ) from None


def read_observations(
    source: Any, scenario: Scenario, units: UnitSystem | None = None
) -> Observations:
    """The observations of a CSV path, a DataFrame or a list of dicts, in the scenario's
    units (a header's unit, ``distance [m]``, beats ``units``, which beats the
    scenario's); raise :class:`ObservationError` (one line) for anything unusable."""
    name, header, body = _read_table(source)
    found = _columns(name, header)
    if not body:
        raise ObservationError(f"{name}: has a header but no data rows")
    for row, values in body:
        if len(values) > len(header) and any(str(v).strip() for v in values[len(header) :]):
            raise ObservationError(f"{name}, row {row}: {len(values)} fields, header {len(header)}")
    rows = np.array([row for row, _ in body], dtype=np.intp)

    def cells(column: str) -> list[tuple[int, Any]]:
        k = found[column][0]
        return [(row, values[k] if k < len(values) else None) for row, values in body]

    direction = _choices(name, "direction", cells("direction"), DIRECTIONS)
    numbers: dict[str, FloatArray] = {}
    for column in ("time", *PATHS):
        if column in found:
            scale = _factor(name, column, found[column][1], units or scenario.units, scenario.units)
            numbers[column] = _numbers(name, column, cells(column), column in REQUIRED) * scale
    time = numbers.pop("time")
    surface = _choices(name, "surface", cells("surface"), SURFACES) if "surface" in found else None
    codes = np.array([DIRECTIONS.index(d) for d in direction], dtype=np.intp)
    return Observations(name, rows, codes, time, numbers, surface)


def _check_ranges(obs: Observations, base: Scenario) -> None:
    """Refuse the first value the scenario file would refuse (the sweep's own checks)."""
    from .scenario.variants import invalid_variants

    for column, path in PATHS.items():
        values = obs.numbers.get(column, np.array([]))
        given = np.flatnonzero(~np.isnan(values))
        bad = np.asarray(invalid_variants(base, {path: values[given]}) if given.size else [])
        if bad.any():
            k = int(given[np.argmax(bad)])
            try:
                base.replace({path: float(values[k])})
            except ScenarioError as exc:
                why = exc.problems[0].split(": ", 1)[-1]
                at = f"{obs.source}, row {obs.rows[k]}, column {column}"
                raise ObservationError(f"{at}: {values[k]:g}: {why}") from None


# --------------------------------------------------------------------------- the model
def _one_segment(sc: Scenario, values: Mapping[str, float]) -> Scenario:
    """The trail of one row: ``sc`` with its first segment only (its soil, traffic, cone
    index), no rut analysis and no ceilings of its own, and ``values`` (fitted fields)."""
    from .scenario import validate_scenario

    data = sc.model_dump(exclude_none=True)
    drop = ("max_rut_depth", "surface", "speed_limit_loaded", "speed_limit_unloaded")
    data["segment"] = [{k: v for k, v in data["segment"][0].items() if k not in drop}]
    data["operation"].pop("required_trips", None)
    data.pop("max_load", None)
    for path, value in values.items():
        data["operation"][path.split(".", 1)[1]] = float(value)
    return validate_scenario(data, "calibration")


class _Model:
    """The rows as the variants of a sweep, once per parameter vector in ``predict``."""

    def __init__(self, obs: Observations, base: Scenario, free: list[str]) -> None:
        from .api import _locations, _to_us

        self.obs, self.units, self.evaluations = obs, base.units, 0
        paths = [PATHS[c] for c in obs.numbers]
        where = _locations(base, paths + free)
        seg = base.segment[0]
        defaults = dict(zip(PATHS, (seg.distance, seg.slope, seg.cone_index), strict=False))
        defaults["turn_weight"] = base.operation.turn_weight
        self.fixed: dict[Any, npt.NDArray[Any]] = {}
        for column, values in obs.numbers.items():
            loc, kind = where[PATHS[column]]
            filled = np.where(np.isnan(values), defaults[column], values)
            self.fixed[loc] = _to_us(filled, kind, base.units)
        if obs.surface is not None and any(obs.surface):
            self.fixed[("segment", "surface", 0)] = obs.surface
        self.params = [where[p] for p in free]
        self.to_us = _to_us
        self.base_us = base.to_us()
        self.feet = self.fixed[("segment", "distance", 0)]

    def predict(self, X: FloatArray) -> tuple[FloatArray, npt.NDArray[np.bool_], Evaluation]:
        """Predicted times [s] and failures, ``(len(X), rows)``, for parameter rows ``X``
        (the free fields, scenario's units): one array evaluation."""
        from .analysis.pipeline import evaluate
        from .analysis.values import ScenarioValues

        m, n = X.shape[0], self.obs.rows.size
        cols = {loc: np.tile(v, m) for loc, v in self.fixed.items()}
        for k, (loc, kind) in enumerate(self.params):
            cols[loc] = self.to_us(np.repeat(X[:, k], n), kind, self.units)
        ev = evaluate(ScenarioValues(self.base_us, cols))
        self.evaluations += 1
        r = ev.segments  # wheeled: speed, unloaded_speed; tracked: loaded.speed, unloaded.speed
        wheeled = hasattr(r, "unloaded_speed")
        loaded_speed = (r.speed if wheeled else r.loaded.speed)[:, 0]
        unloaded_speed = (r.unloaded_speed if wheeled else r.unloaded.speed)[:, 0]
        distance = cols[("segment", "distance", 0)]  # ft
        with np.errstate(all="ignore"):
            times = [
                distance / (loaded_speed * _MPH) * 60.0,
                distance / (unloaded_speed * _MPH) * 60.0,
                ev.summary["turn_time"] * 60.0,
            ]
        pred = np.choose(np.tile(self.obs.direction, m), times)
        failed = (ev.first_failure >= 0) | ~np.isfinite(pred)
        return pred.reshape(m, n), failed.reshape(m, n), ev


# --------------------------------------------------------------------------- fitting
def _fields(fit: str | Sequence[str]) -> list[str]:
    names = [fit] if isinstance(fit, str) else list(fit)
    unknown = [n for n in names if n not in FIT_PARAMETERS]
    if unknown or not names:
        name = unknown[0] if unknown else "nothing"
        raise ValueError(f"fit: {name!r} is not one of {', '.join(FIT_PARAMETERS)}")
    return [f for n in dict.fromkeys(names) for f in FIT_PARAMETERS[n]]


def _identifiable(obs: Observations, fields: list[str], notes: list[str]) -> list[str]:
    """The fields the kinds of rows can identify (the others are held, with a note)."""
    count = {d: int(np.sum(obs.direction == i)) for i, d in enumerate(DIRECTIONS)}
    free = []
    for f in fields:
        legs = _LEGS[f]
        if not count[legs] and (legs == "turn" or not count["turn"]):  # held
            what = "turn rows (only they carry it)" if legs == "turn" else f"{legs} legs nor turns"
            notes.append(f"{f}: not identified: no {what} in the data; not written")
            continue
        if not count[legs]:
            notes.append(f"{f}: no {legs} legs: identified only through the turn times")
        free.append(f)
    return free


def _start(model: _Model, sc: Scenario, f: str) -> float:
    """A ceiling starts at the median observed speed of its legs (2·distance/time of the
    turns without), binding on about half; another field at the scenario's value."""
    from .surfaces import default_terminal_time

    if "speed_limit" not in f:  # an absent terminal time: the kind's published default
        value = getattr(sc.operation, f.split(".", 1)[1])
        return float(default_terminal_time(sc.kind).minutes if value is None else value)
    legs = model.obs.direction == DIRECTIONS.index(_LEGS[f])
    at, trips = (legs, 1.0) if legs.any() else (model.obs.direction == 2, 2.0)
    mph = np.median(trips * model.feet[at] * 60.0 / (model.obs.time[at] * _MPH))
    return float(input_from_us(float(mph), "speed", sc.units))


def _refine(model: _Model, free: list[str], x_lo_hi: Any, pred: FloatArray, ok: Any) -> Any:
    """Terminal time starts at the median turn time travel leaves; a ceiling's range ends
    at the fastest speed of its legs without ceilings (above it a ceiling binds nowhere)."""
    (x, lo, hi), obs = (a.copy() for a in x_lo_hi), model.obs
    for k, f in enumerate(free):
        at = ok & (obs.direction == DIRECTIONS.index(_LEGS[f]))
        if f.endswith("terminal_time") and at.any():
            x[k] += np.median(obs.time[at] - pred[0, at]) / 60.0
        elif at.any():
            mph = np.max(model.feet[at] * 60.0 / (pred[1, at] * _MPH))
            hi[k] = min(hi[k], 1.001 * input_from_us(float(mph), "speed", model.units))
    return np.clip(x, lo, hi), hi


def _bounds(sc: Scenario, fields: list[str]) -> tuple[FloatArray, FloatArray]:
    """Each field's range in the scenario file (its own units)."""
    from .scenario.paths import field_model, field_spec, parse_path

    lo, hi = [], []
    for f in fields:
        spec = field_spec(field_model(fp := parse_path(f, sc), sc), fp.field)
        lo.append(spec.ge if spec.ge is not None else (spec.gt or 0.0) + 1e-2)
        hi.append(spec.le if spec.le is not None else (spec.lt or np.inf) * (1 - 1e-9))
    return np.array(lo, dtype=float), np.array(hi, dtype=float)


def _least_squares(model: _Model, x0: FloatArray, bounds: Any, used: Any, steps: Any) -> Any:
    """``least_squares`` on the ``used`` rows' times; J by forward differences of ``steps``
    in one evaluation with the base (a row failing in either counts for nothing)."""
    from scipy.optimize import least_squares

    t = model.obs.time[used]
    lo, hi = bounds

    def residuals(X: FloatArray) -> tuple[FloatArray, Any]:
        pred, failed, _ = model.predict(X)
        failed = failed[:, used]  # a row failing mid-fit: as if twice as long
        return np.where(failed, t, pred[:, used] - t), failed

    def jac(x: FloatArray) -> FloatArray:
        h = np.where(x + steps > hi, -steps, steps)
        r, failed = residuals(np.vstack([x, x + np.diag(h)]))
        dr = np.where(failed[1:] | failed[0], 0.0, r[1:] - r[0])
        return np.asarray((dr / h[:, None]).T)

    return least_squares(
        lambda x: residuals(x[None])[0][0], x0, jac=jac, bounds=(lo, hi), x_scale="jac"
    )


def _intervals(
    J: FloatArray, r: FloatArray, x: FloatArray, free: list[str], notes: list[str]
) -> Any:
    """95 % intervals from ``cov = s²·(JᵀJ)⁻¹`` (t quantile, n − p dof); a field no row's
    time depends on (a zero column of J) is not identified."""
    from scipy.stats import t as student

    rows = np.sum(np.abs(J) > 1e-9, axis=0)
    live = rows > 0
    low, high = np.full(x.size, np.nan), np.full(x.size, np.nan)
    for f, value in zip(np.array(free)[~live], x[~live], strict=True):
        why = (
            f"the ceiling binds on no leg at {value:.4g}"
            if "limit" in f
            else "no time varies with it"
        )
        notes.append(f"{f}: not identified: {why}; not written")
    dof = r.size - int(live.sum())
    A = J[:, live].T @ J[:, live]
    if live.any() and (dof <= 0 or np.linalg.cond(A) > 1e12):
        notes.append("no confidence intervals: the rows do not separate the fitted fields")
    elif live.any():
        se = np.sqrt(np.diag(np.linalg.inv(A)) * float(r @ r) / dof)
        q = float(student.ppf(0.975, dof))
        low[live], high[live] = x[live] - q * se, x[live] + q * se
    return low, high, live, rows


def _failures(obs: Observations, ev: Evaluation, failed: Any, units: UnitSystem) -> list[str]:
    from .api import _message

    bad = np.flatnonzero(failed)
    why = [_message(ev, int(k), units) or "no finite time" for k in bad[:5]]
    lines = [
        f"row {obs.rows[k]}: cannot travel ({w}); left out"
        for k, w in zip(bad[:5], why, strict=True)
    ]
    return lines + [f"… and {bad.size - 5} more rows; left out"] * (bad.size > 5)


@dataclass(frozen=True)
class Estimate:
    """A field's estimate and 95 % interval (NaN: none), scenario's units; written if identified."""

    field: str
    value: float
    low: float
    high: float
    unit: str
    identified: bool
    rows: int  # rows whose predicted time depends on the field


@dataclass(frozen=True)
class CalibrationResult:
    """The calibrated scenario, the estimates, the fit's RMSE [s], R², n and warnings;
    per row its 1-based number, direction, observed and predicted time [s] (NaN where
    the machine cannot travel) and whether it is in the fit."""

    scenario: Scenario
    estimates: tuple[Estimate, ...]
    rmse: float
    r2: float
    n: int
    warnings: tuple[str, ...]
    source: str
    evaluations: int
    rows: npt.NDArray[np.intp]
    direction: npt.NDArray[np.intp]
    observed: FloatArray
    predicted: FloatArray
    used: npt.NDArray[np.bool_]

    def residuals(self) -> pd.DataFrame:
        """One line per observation: row, direction, observed, predicted, residual, used."""
        import pandas as pd

        names = np.array(DIRECTIONS, dtype=object)[self.direction]
        table = {"row": self.rows, "direction": names, "observed": self.observed}
        table |= {"predicted": self.predicted, "residual": self.observed - self.predicted}
        return pd.DataFrame(table | {"used": self.used})

    def to_toml(self) -> str:
        """The calibrated scenario file, headed by a comment on the fit."""
        import tomli_w

        lines = [
            f"# Calibrated by skidpc calibrate from {self.source}: n = {self.n} rows, "
            f"RMSE = {self.rmse:.3g} s, R² = {self.r2:.3f}. Fitted (95 % CI):"
        ]
        for e in (e for e in self.estimates if e.identified):
            ci = "" if np.isnan(e.low) else f" ({e.low:.4g} to {e.high:.4g})"
            lines.append(f"#   {e.field} = {e.value:.4g}{' ' * bool(e.unit)}{e.unit}{ci}")
        data = self.scenario.model_dump(exclude_none=True)
        data["vehicle"] = {"kind": data["vehicle"].pop("kind"), **data["vehicle"]}
        blocks = ["[[segment]]\n" + tomli_w.dumps(s) for s in data.pop("segment")]
        return "\n".join([*lines, tomli_w.dumps(data), *blocks])

    def plot_residuals(self, path: str | Path | None = None) -> Figure:
        """Residuals (observed − predicted) against the predicted time and the row, by
        direction (a matplotlib Figure); written to ``path`` only when given."""
        from matplotlib.figure import Figure

        fig = Figure(figsize=(9, 3.6), layout="constrained")
        axes = fig.subplots(1, 2, sharey=True)
        resid = self.observed - self.predicted
        for i in np.unique(self.direction[self.used]):
            at = self.used & (self.direction == i)
            axes[0].scatter(self.predicted[at], resid[at], s=9, label=DIRECTIONS[i])
            axes[1].scatter(self.rows[at], resid[at], s=9)
        for ax, label in zip(axes, ("predicted time [s]", "row"), strict=True):
            ax.axhline(0.0, color="0.4", lw=0.8)
            ax.set_xlabel(label)
        axes[0].set_ylabel("observed − predicted [s]")
        axes[0].legend(fontsize=8)
        fig.suptitle(f"{self.source}: n = {self.n}, RMSE = {self.rmse:.3g} s")
        if path is not None:
            fig.savefig(path, dpi=120)
        return fig


def calibrate(
    scenario: Scenario,
    observations: Any,
    fit: str | Sequence[str] = ("speed_limits",),
    units: UnitSystem | None = None,
) -> CalibrationResult:
    """Fit ``fit`` (``speed_limits``, ``skid_resistance``, ``terminal_time``) of
    ``scenario`` to observed times (a CSV path, a DataFrame or a list of dicts, in the
    scenario's units unless ``units`` or the header, ``distance [m]``, say otherwise).

    Raises :class:`ObservationError` (one line, naming row and column) for unusable
    observations and ValueError for an unknown ``fit``. See ``docs/calibration.md``.
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"calibrate takes a Scenario (skidpc.load), not {type(scenario).__name__}")
    if units not in (None, "us", "si"):
        raise ValueError(f"units: {units!r} is not us or si")
    fields = _fields(fit)
    obs = read_observations(observations, scenario, units)
    _check_ranges(obs, _one_segment(scenario, {}))
    notes: list[str] = []
    free = _identifiable(obs, fields, notes)
    lo, hi = _bounds(scenario, free)
    model = _Model(obs, _one_segment(scenario, dict(zip(free, hi / 2, strict=True))), free)
    x = np.clip([_start(model, scenario, f) for f in free], lo, hi).astype(float)
    uncapped = np.where(["speed_limit" in f for f in free], hi, x)  # no ceiling binds
    pred, failed, ev = model.predict(np.vstack([x, uncapped]))
    used = ~failed[0]
    notes += _failures(obs, ev, failed[0], scenario.units)
    x, hi = _refine(model, free, (x, lo, hi), pred, used & ~failed[1])
    if used.sum() <= len(free):
        travel = f"the machine can travel {used.sum()} of the {obs.rows.size} rows"
        raise ObservationError(f"{obs.source}: {travel}; fitting {len(free)} needs more")
    J = np.zeros((int(used.sum()), 0))
    if free:
        steps = [_STEPS.get(f, 1e-6 * max(abs(v), 1.0)) for f, v in zip(free, x, strict=True)]
        solution = _least_squares(model, x, (lo, hi), used, np.array(steps))
        x, J = solution.x, solution.jac
    pred, failed, _ = model.predict(x[None])
    if np.any(failed[0] & used):
        notes.append(f"{int(np.sum(failed[0] & used))} rows fail at the fitted values")
    pred = np.where(failed[0], np.nan, pred[0])
    r = np.nan_to_num(pred[used] - obs.time[used])
    above = np.array(["limit" in f for f in free], bool) & (x >= hi / 1.001 * (1 - 1e-6))
    low, high, live, rows = _intervals(np.where(above, 0.0, J), r, x, free, notes)  # ≥ any speed
    for f, v, a, b in zip(np.array(free)[live], x[live], lo[live], hi[live], strict=True):
        if np.isclose(v, a) or np.isclose(v, b):
            notes.append(f"{f}: at the end {v:.4g} of its range; its interval assumes more room")
    estimates: list[Estimate] = []
    written: dict[str, float] = {}
    for f in fields:
        unit = _UNITS[f.split(".", 1)[1]][scenario.units == "si"]
        if f in free:
            k = free.index(f)
            low_k, high_k = max(low[k], lo[k]), min(high[k], hi[k])  # within the range
            values = (float(x[k]), float(low_k), float(high_k), unit, bool(live[k]), int(rows[k]))
            estimates.append(Estimate(f, *values))
            written |= {f: float(f"{x[k]:.4g}")} if live[k] else {}
        else:
            current = getattr(scenario.operation, f.split(".", 1)[1])
            value = np.nan if current is None else float(current)
            estimates.append(Estimate(f, value, np.nan, np.nan, unit, False, 0))
    t = obs.time[used]
    ssr, sst = float(r @ r), float(np.sum((t - t.mean()) ** 2))
    fitted = scenario.replace(written) if written else scenario
    quality = (math.sqrt(ssr / t.size), 1.0 - ssr / sst if sst > 0 else math.nan, int(t.size))
    return CalibrationResult(
        fitted, tuple(estimates), *quality, tuple(notes), obs.source, model.evaluations,
        obs.rows, obs.direction, obs.time, pred, used,
    )  # fmt: skip
