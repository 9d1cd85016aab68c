"""Distributions in a scenario file (planning.md §1): parsed out before validation.

Any numeric field may be written as a distribution instead of a number::

    cone_index = { dist = "normal", mean = 150, sd = 30 }
    turn_weight = { dist = "triangular", low = 6000, mode = 8000, high = 11000 }
    slash = { dist = "uniform", low = 0, high = 10 }
    weight_per_mbf = { dist = "lognormal", mean = 12000, sd = 1500 }

:func:`split_distributions` takes the raw data of a file (as parsed, presets merged in)
and returns the *central* data — every distribution replaced by its central value (the
mean, mode or midpoint, inside its truncation interval) — and the :class:`Distributions`
found (field path → :class:`Distribution`, in the file's units). The deterministic
:class:`~skidpc.scenario.Scenario` model is unchanged: the central data are validated as
any file is. Each distribution's *truncation interval* is its own ``low``/``high``
(optional on normal and lognormal) intersected with the field's valid range, read from
the field's metadata (a cone index > 0, a slope within ±100 %). Bad parameters are
refused with their path (``segment[2].cone_index.sd = -30: ...``).

Only the standard library is used here (the sampling, with SciPy, is
:mod:`skidpc.uncertainty.distributions`).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from itertools import chain
from typing import Any, Literal, NamedTuple

from pydantic import BaseModel

from .errors import MAX_INTEGER, ScenarioError, close_match, plain_name, shown
from .schema import MAX_SEGMENTS, SECTION_MODELS, VEHICLE_MODELS

DistName = Literal["normal", "lognormal", "uniform", "triangular"]

#: Each distribution's required and optional parameters.
PARAMETERS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "normal": (("mean", "sd"), ("low", "high")),
    "lognormal": (("mean", "sd"), ("low", "high")),
    "uniform": (("low", "high"), ()),
    "triangular": (("low", "mode", "high"), ()),
}
DIST_NAMES: tuple[str, ...] = tuple(PARAMETERS)
#: The one table of uncertainty settings and its fields.
UNCERTAINTY_TABLE = "uncertainty"
_SETTINGS = ("correlate_segments",)
#: A truncation interval holding less probability than this is refused.
MIN_MASS = 1e-9
#: A lognormal's sd must be at least this share of its mean: below it the spread of the
#: underlying normal (sigma ≈ sd/mean) is lost in floating point (a fixed value, not a
#: distribution).
MIN_LOGNORMAL_RATIO = 1e-150
#: Above this sd/mean, sigma² = ln(1 + (sd/mean)²) is computed as 2·ln(sd/mean) (the same
#: number in floating point), so that (sd/mean)² cannot overflow.
_BIG_RATIO = 1e150
#: Vehicle tables whose fields may be distributions (``vehicle.TABLE.FIELD``).
_VEHICLE_TABLES = ("tires", "brakes", "bogie_tracks")


class Distribution(NamedTuple):  # not a dataclass: made at once, as every command starts
    """One field's distribution, in the file's units.

    lower, upper : the truncation interval: ``low``/``high`` intersected with the field's
    valid range (a strict bound such as ``> 0`` as the next float above it);
    integer : the field takes whole numbers (draws are rounded).
    """

    dist: DistName
    mean: float | None = None
    sd: float | None = None
    low: float | None = None
    high: float | None = None
    mode: float | None = None
    lower: float = -math.inf
    upper: float = math.inf
    integer: bool = False

    @property
    def central(self) -> float:
        """The value ``skidpc run`` uses: mean (normal, lognormal), mode (triangular) or
        midpoint (uniform), inside the truncation interval (rounded for a whole-number
        field)."""
        if self.dist in ("normal", "lognormal"):
            value = self.mean
        elif self.dist == "triangular":
            value = self.mode
        else:
            assert self.low is not None and self.high is not None
            value = (self.low + self.high) / 2
            if math.isinf(value):  # low + high beyond the largest float
                value = self.low / 2 + self.high / 2
        assert value is not None
        value = min(max(value, self.lower), self.upper)
        if not self.integer:
            return value
        low, high = self.whole_numbers()
        return float(min(max(round(value), low), high))

    def whole_numbers(self) -> tuple[float, float]:
        """The whole numbers of the truncation interval, as (first, last): where the rounded
        draws of a whole-number field go (``low = 2.5`` samples from 2.5 and gives 3)."""
        return float(math.ceil(self.lower)), float(math.floor(self.upper))

    def parameters(self) -> dict[str, Any]:
        """The distribution as the file writes it: ``{"dist": "normal", "mean": ...}``."""
        out: dict[str, Any] = {"dist": self.dist}
        for name in ("low", "mode", "high", "mean", "sd"):
            value = getattr(self, name)
            if value is not None:
                out[name] = value
        return out

    def describe(self) -> str:
        """``normal(mean 150, sd 30)`` (for tables)."""
        params = ", ".join(f"{k} {v:g}" for k, v in self.parameters().items() if k != "dist")
        return f"{self.dist}({params})"

    def interval(self) -> str:
        """The truncation interval as text: ``(0, inf)``, ``[6000, 11000]``."""

        def end(x: float, toward: float) -> tuple[str, bool]:
            if math.isinf(x):
                return f"{x}", True
            near = math.nextafter(x, toward)
            if near == 0 or (float(f"{near:.12g}") == near and float(f"{x:.12g}") != x):
                return f"{near:.6g}", True  # a strict bound (> 0, < 100)
            return f"{x:.6g}", False

        (lo, lo_open), (hi, hi_open) = end(self.lower, -math.inf), end(self.upper, math.inf)
        return f"{'(' if lo_open else '['}{lo}, {hi}{')' if hi_open else ']'}"

    def mass(self) -> float:
        """Probability of the untruncated distribution within the truncation interval."""
        return _cdf(self, self.upper) - _cdf(self, self.lower)


@dataclass(frozen=True)
class Distributions:
    """The distributions of a scenario: field path (``segment[2].cone_index``, segments
    and gears from 1) → :class:`Distribution`, in file order, and the ``[uncertainty]``
    settings. Empty for a file of plain numbers."""

    fields: dict[str, Distribution] = field(default_factory=dict)
    correlate_segments: bool = False

    def __len__(self) -> int:
        return len(self.fields)

    def __iter__(self) -> Iterator[str]:
        return iter(self.fields)

    def __getitem__(self, path: str) -> Distribution:
        return self.fields[path]

    def items(self) -> Iterator[tuple[str, Distribution]]:
        return iter(self.fields.items())

    def to_dict(self) -> dict[str, Any]:
        """``{path: {"dist": ..., params}}`` plus the settings (JSON)."""
        return {
            "correlate_segments": self.correlate_segments,
            "fields": {p: d.parameters() for p, d in self.fields.items()},
        }


def _phi(z: float) -> float:
    return 0.5 * math.erfc(-z / math.sqrt(2.0))


def lognormal_parameters(mean: float, sd: float) -> tuple[float, float]:
    """(mu, sigma) of the underlying normal of a lognormal variable of ``mean`` and ``sd``:
    sigma² = ln(1 + sd²/mean²), mu = ln(mean) − sigma²/2 (for sd/mean beyond 1e150,
    sigma² = 2·ln(sd/mean), the same number, without overflow)."""
    ratio = sd / mean
    if ratio > _BIG_RATIO:  # also when sd / mean overflows
        sigma2 = 2.0 * (math.log(sd) - math.log(mean))
    else:
        sigma2 = math.log1p(ratio * ratio)
    return math.log(mean) - sigma2 / 2, math.sqrt(sigma2)


def _spans(origin: float, *ends: float) -> tuple[float, ...]:
    """``end − origin`` of each end; all halved when one of them overflows (the ratios
    of the spans are what is used, and halving is exact)."""
    out = tuple(e - origin for e in ends)
    if any(math.isinf(x) for x in out):
        out = tuple(e / 2 - origin / 2 for e in ends)
    return out


def _cdf(d: Distribution, x: float) -> float:
    """The untruncated distribution function (standard library only)."""
    if math.isinf(x):
        return 0.0 if x < 0 else 1.0
    if d.dist == "normal":
        assert d.mean is not None and d.sd is not None
        return _phi((x - d.mean) / d.sd)
    if d.dist == "lognormal":
        assert d.mean is not None and d.sd is not None
        if x <= 0:
            return 0.0
        mu, sigma = lognormal_parameters(d.mean, d.sd)
        return _phi((math.log(x) - mu) / sigma)
    assert d.low is not None and d.high is not None
    if x <= d.low:
        return 0.0
    if x >= d.high:
        return 1.0
    if d.dist == "uniform":
        at, width = _spans(d.low, x, d.high)
        return at / width
    # triangular, as products of ratios in [0, 1] (no overflow, no underflow to 0 / 0)
    assert d.mode is not None
    if x <= d.mode:  # here mode > x > low
        at, width, peak = _spans(d.low, x, d.high, d.mode)
    else:  # high > x > mode: the same from the high end
        at, width, peak = _spans(-d.high, -x, -d.low, -d.mode)
    share = (at / width) * (at / peak)
    return share if x <= d.mode else 1.0 - share


# --------------------------------------------------------------------------- parsing
def _kind_of(value: Any) -> str:
    """What a value that is not a number is, for a line (never the value itself when
    it is a table or a list: those may be nested thousands deep)."""
    if isinstance(value, Mapping):
        return "a table"
    if isinstance(value, list | tuple):
        return "a list"
    return shown(value)


def _number(path: str, name: str, value: Any, problems: list[str]) -> float | None:
    """A parameter as a float; None (and a line) when it is not a finite number that a
    float holds: text ('NaN', 'inf'), true/false, a table or list, NaN or infinity, an
    integer beyond ±2**53."""
    at = f"{path}.{name}"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        if isinstance(value, Mapping | list | tuple):
            problems.append(f"{at}: give a number, not {_kind_of(value)}")
        else:
            problems.append(f"{at} = {shown(value)}: give a number")
        return None
    if isinstance(value, numbers.Integral) and abs(int(value)) > MAX_INTEGER:
        problems.append(
            f"{at} = {shown(value)}: out of range (no parameter takes a number this large; "
            f"integers are taken up to ±2**53 = {MAX_INTEGER})"
        )
        return None
    try:
        number = float(value)
    except (OverflowError, ValueError, TypeError):
        number = math.nan
    if not math.isfinite(number):
        problems.append(f"{at} = {shown(value)}: must be a finite number (not NaN or infinity)")
        return None
    return number


def _unknown_dist(path: str, name: Any) -> str:
    allowed = ", ".join(DIST_NAMES)
    if not isinstance(name, str):
        given = _kind_of(name) if isinstance(name, Mapping | list | tuple) else shown(name)
        return f"{path}.dist: give the distribution's name, not {given} (allowed: {allowed})"
    hint = close_match(name, DIST_NAMES) if len(name) <= 64 else ""
    return f"{path}.dist = {shown(name)}: unknown distribution{hint} (allowed: {allowed})"


def _unknown_parameter(path: str, key: Any, name: str, known: tuple[str, ...]) -> str:
    allowed = ", ".join(known)
    if plain_name(key):
        hint = close_match(key, known)
        return (
            f"{path}.{key}: unknown parameter of a {name} distribution{hint} (allowed: {allowed})"
        )
    return f"{path}: unknown parameter {shown(key)} of a {name} distribution (allowed: {allowed})"


def _parameters(path: str, raw: Mapping[str, Any], problems: list[str]) -> dict[str, Any] | None:
    """The distribution's name and parameters, checked one by one; None if refused."""
    if "dist" not in raw:
        problems.append(
            f'{path}: a distribution is written {{dist = "normal", mean = ..., sd = ...}}; '
            f"give dist (allowed: {', '.join(DIST_NAMES)})"
        )
        return None
    name = raw["dist"]
    if not isinstance(name, str) or name not in PARAMETERS:
        problems.append(_unknown_dist(path, name))
        return None
    required, optional = PARAMETERS[name]
    before = len(problems)
    out: dict[str, Any] = {"dist": name}
    for key, value in raw.items():
        if key == "dist":
            continue
        if key not in required + optional:
            problems.append(_unknown_parameter(path, key, name, required + optional))
            continue
        out[key] = _number(path, key, value, problems)
    for key in required:
        if key not in raw:
            problems.append(f"{path}.{key}: required parameter of a {name} distribution is missing")
    return out if len(problems) == before else None


def _relations(path: str, p: Mapping[str, Any], problems: list[str]) -> None:
    """sd > 0, low < high, low <= mode <= high, a lognormal's mean > 0."""
    if p.get("sd") is not None and p["sd"] <= 0:
        problems.append(
            f"{path}.sd = {p['sd']:g}: the standard deviation must be greater than 0 "
            "(write the number itself for a fixed value)"
        )
    if p["dist"] == "lognormal" and p.get("mean") is not None and p["mean"] <= 0:
        problems.append(f"{path}.mean = {p['mean']:g}: a lognormal's mean must be greater than 0")
    elif p["dist"] == "lognormal" and p["sd"] > 0 and p["sd"] < MIN_LOGNORMAL_RATIO * p["mean"]:
        problems.append(
            f"{path}.sd = {p['sd']:g}: too small for a lognormal of mean {p['mean']:g} (at "
            f"least {MIN_LOGNORMAL_RATIO:g} times the mean; write the number itself for a "
            "fixed value)"
        )
    low, high = p.get("low"), p.get("high")
    if low is not None and high is not None and not low < high:  # a line at each
        problems.append(f"{path}.low = {low:g}: must be below high ({high:g})")
        problems.append(f"{path}.high = {high:g}: must be above low ({low:g})")
    mode = p.get("mode")
    if mode is not None and low is not None and high is not None and not low <= mode <= high:
        problems.append(
            f"{path}.mode = {mode:g}: must lie within [low, high] = [{low:g}, {high:g}]"
        )
        if mode < low:
            problems.append(f"{path}.low = {low:g}: must be at most the mode ({mode:g})")
        if mode > high:
            problems.append(f"{path}.high = {high:g}: must be at least the mode ({mode:g})")


def _field_range(path: str, raw: Mapping[str, Any]) -> tuple[float, float, bool] | str | None:
    """(lower, upper, integer) of the field at ``path``; a refusal for a field that takes
    no number; None when the path names no field (the validator words that)."""
    from .paths import field_spec, parse_path  # only for a file with distributions

    try:
        fp = parse_path(path)
    except ScenarioError:
        return None
    model: type[BaseModel] | None
    if fp.section == "vehicle":
        vehicle = raw.get("vehicle")
        kind = vehicle.get("kind") if isinstance(vehicle, Mapping) else None
        model = VEHICLE_MODELS.get(kind) if isinstance(kind, str) else None
    else:
        model = SECTION_MODELS.get(fp.section)
    if model is None or fp.field not in model.model_fields:
        return None
    spec = field_spec(model, fp.field)
    if spec.type not in ("float", "int"):
        allowed = "true or false" if spec.type == "bool" else "a name"
        return f"{path}: a distribution needs a numeric field; this one takes {allowed}"
    lower, upper = -math.inf, math.inf
    if spec.ge is not None:
        lower = float(spec.ge)
    if spec.gt is not None:
        lower = math.nextafter(float(spec.gt), math.inf)
    if spec.le is not None:
        upper = float(spec.le)
    if spec.lt is not None:
        upper = math.nextafter(float(spec.lt), -math.inf)
    if spec.type == "int":  # whole numbers: the bounds rounded inwards
        lower = math.ceil(lower) if math.isfinite(lower) else lower
        upper = math.floor(upper) if math.isfinite(upper) else upper
    return lower, upper, spec.type == "int"


def parse_distribution(
    path: str, raw: Mapping[str, Any], scenario_raw: Mapping[str, Any], problems: list[str]
) -> Distribution | None:
    """The distribution written at ``path`` (its table ``raw``); None (and a line in
    ``problems``) when it is refused. ``scenario_raw`` gives the vehicle kind."""
    params = _parameters(path, raw, problems)
    if params is None:
        return None
    before = len(problems)
    _relations(path, params, problems)
    limits = _field_range(path, scenario_raw)
    if isinstance(limits, str):
        problems.append(limits)
    if len(problems) > before:
        return None
    lower, upper, integer = limits if isinstance(limits, tuple) else (-math.inf, math.inf, False)
    if params.get("low") is not None:
        lower = max(lower, params["low"])
    if params.get("high") is not None:
        upper = min(upper, params["high"])
    d = Distribution(**params, lower=lower, upper=upper, integer=integer)
    if integer and lower <= upper and d.whole_numbers()[0] > d.whole_numbers()[1]:
        problems.append(f"{path}: {d.describe()} holds no whole number (the field takes one)")
        return None
    if not lower <= upper or d.mass() < MIN_MASS:
        whole = None
        if isinstance(limits, tuple):
            whole = Distribution(d.dist, lower=limits[0], upper=limits[1])
        valid = "" if whole is None else whole.interval()
        problems.append(
            f"{path}: {d.describe()} has (almost) no probability within the field's valid "
            f"range {valid}".rstrip()
        )
        return None
    return d


def _settings(raw: Any, problems: list[str]) -> bool:
    if not isinstance(raw, Mapping):
        problems.append(f"{UNCERTAINTY_TABLE}: must be a table (correlate_segments = true)")
        return False
    allowed = ", ".join(_SETTINGS)
    for key in raw:
        if key in _SETTINGS:
            continue
        if plain_name(key):
            hint = close_match(key, _SETTINGS)
            problems.append(f"{UNCERTAINTY_TABLE}.{key}: unknown field{hint} (allowed: {allowed})")
        else:
            problems.append(f"{UNCERTAINTY_TABLE}: unknown field {shown(key)} (allowed: {allowed})")
    value = raw.get("correlate_segments", False)
    if not isinstance(value, bool):
        given = f": give true or false, not {_kind_of(value)}"
        if not isinstance(value, Mapping | list | tuple):
            given = f" = {shown(value)}: give true or false"
        problems.append(f"{UNCERTAINTY_TABLE}.correlate_segments{given}")
        return False
    return value


def _tables(raw: Mapping[str, Any]) -> Iterator[tuple[str, Mapping[str, Any], tuple[Any, ...]]]:
    """(path prefix, table, location in raw) of every table whose fields may be numbers."""
    vehicle = raw.get("vehicle")
    if isinstance(vehicle, Mapping):
        yield "vehicle.", vehicle, ("vehicle",)
        for name in _VEHICLE_TABLES:
            table = vehicle.get(name)
            if isinstance(table, Mapping) and "dist" not in table:
                yield f"vehicle.{name}.", table, ("vehicle", name)
        gears = vehicle.get("gears")
        if isinstance(gears, list):
            for i, gear in enumerate(gears):
                if isinstance(gear, Mapping):
                    yield f"vehicle.gears[{i + 1}].", gear, ("vehicle", "gears", i)
    for name in ("operation", "model", "max_load"):
        table = raw.get(name)
        if isinstance(table, Mapping):
            yield f"{name}.", table, (name,)
    segments = raw.get("segment")
    if isinstance(segments, list) and not _plain_tables(segments):
        for i, seg in enumerate(segments):
            if isinstance(seg, Mapping):
                yield f"segment[{i + 1}].", seg, ("segment", i)


#: Values that are never a distribution (a distribution is a table).
_PLAIN = frozenset({float, int, str, bool, type(None)})


def _plain_tables(tables: list[Any]) -> bool:
    """True when ``tables`` are dicts of plain values only (no table among them, so no
    distribution): a trail's 10,000 segments looked at in one pass."""
    if not set(map(type, tables)) <= _DICT:
        return False
    return set(map(type, chain.from_iterable(map(dict.values, tables)))) <= _PLAIN


_DICT = frozenset({dict})


def _is_table(prefix: str, key: str, value: Any) -> bool:
    """A sub-table of ``[vehicle]`` (tires, brakes, bogie_tracks) rather than a value."""
    return prefix == "vehicle." and key in _VEHICLE_TABLES and "dist" not in value


def _copy_at(data: dict[str, Any], loc: tuple[Any, ...], copied: set[int]) -> Any:
    """The table at ``loc`` in ``data``, copied (with its parents, each once: ``copied``
    holds the ids of the copies) so it can be changed."""
    table: Any = data
    for part in loc:
        child = table[part]
        if id(child) not in copied:
            child = dict(child) if isinstance(child, Mapping) else list(child)
            copied.add(id(child))
            table[part] = child
        table = child
    return table


def split_distributions(raw: Any, source: str = "scenario") -> tuple[Any, Distributions]:
    """(central data, :class:`Distributions`) of parsed scenario data.

    Every distribution table is replaced by its central value; the ``[uncertainty]``
    table is taken out. Data without distributions come back unchanged (the same
    object). Raises :class:`ScenarioError` with every refused distribution's path.
    """
    if not isinstance(raw, Mapping):
        return raw, Distributions()
    segments = raw.get("segment")
    if isinstance(segments, list) and len(segments) > MAX_SEGMENTS:  # before any parsing
        raise ScenarioError(
            source,
            [
                f"segment: {len(segments):,} segments; a scenario has at most {MAX_SEGMENTS:,} segments"
            ],
        )
    problems: list[str] = []
    found: dict[str, Distribution] = {}
    changes: list[tuple[tuple[Any, ...], str, Distribution]] = []
    for prefix, table, loc in _tables(raw):
        for key, value in table.items():
            if not isinstance(value, Mapping) or _is_table(prefix, key, value):
                continue
            d = parse_distribution(f"{prefix}{key}", value, raw, problems)
            if d is not None:
                found[f"{prefix}{key}"] = d
                changes.append((loc, key, d))
    correlate = False
    if UNCERTAINTY_TABLE in raw:
        correlate = _settings(raw[UNCERTAINTY_TABLE], problems)
    if problems:
        raise ScenarioError(source, problems)
    if not found and UNCERTAINTY_TABLE not in raw:
        return raw, Distributions()
    data = {k: v for k, v in raw.items() if k != UNCERTAINTY_TABLE}
    copied: set[int] = set()
    for loc, key, d in changes:
        _copy_at(data, loc, copied)[key] = int(d.central) if d.integer else d.central
    return data, Distributions(found, correlate)
