"""The vehicle catalogue: machines shipped with the package plus the user's own.

Each machine is one TOML file: a ``[catalogue]`` table (``name``, ``label``, ``source``;
per published field, the figure's citation in ``[catalogue.sources]``; per estimated
field, how it was estimated in ``[catalogue.estimates]``) and a ``[vehicle]`` table in
the scenario's format, US units. A user folder, given with
``--catalog DIR`` or the ``SKIDPC_CATALOG`` environment variable (folders separated by
the path separator), adds machines or replaces shipped ones of the same name.
"""

from __future__ import annotations

import os
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from pydantic import TypeAdapter, ValidationError

from .scenario import ScenarioError, Vehicle, describe_error

ENV_VAR = "SKIDPC_CATALOG"
#: The fields of ``[catalogue.operation]``: the machine's default hourly cost and payload.
OPERATION_DEFAULTS = ("operating_cost", "turn_weight")
_VEHICLE: TypeAdapter[Any] = TypeAdapter(Vehicle)


@dataclass(frozen=True)
class Machine:
    """One catalogue machine: its ``[vehicle]`` table and where it comes from."""

    name: str
    label: str
    source: str
    vehicle: dict[str, Any]
    estimates: dict[str, str] = field(default_factory=dict)
    origin: str = "built-in"
    sources: dict[str, str] = field(default_factory=dict)
    #: ``[catalogue.operation]``: default ``operating_cost`` ($/hr) and ``turn_weight``
    #: (lb) of this machine, used when it is compared with others on one trail.
    operation: dict[str, float] = field(default_factory=dict)

    @property
    def kind(self) -> str:
        return str(self.vehicle["kind"])

    def unaccounted_fields(self) -> list[str]:
        """Vehicle fields (``kind`` aside) neither cited in sources nor in estimates."""
        noted = set(self.sources) | set(self.estimates)
        names = vehicle_fields(self.vehicle) + [f"operation.{k}" for k in self.operation]
        return [f for f in names if f != "kind" and f not in noted]


def vehicle_fields(vehicle: dict[str, Any]) -> list[str]:
    """Field names of a ``[vehicle]`` table as the notes tables key them.

    Nested tables are dotted (``tires.width``); the gear list is one field, ``gears``.

    >>> vehicle_fields({"kind": "forwarder", "weight": 1, "tires": {"width": 2}})
    ['kind', 'weight', 'tires.width']
    """
    names: list[str] = []
    for key, value in vehicle.items():
        if isinstance(value, dict):
            names += [f"{key}.{sub}" for sub in value]
        else:
            names.append(key)
    return names


def _operation(meta: dict[str, Any]) -> tuple[dict[str, float], list[str]]:
    """``[catalogue.operation]``: positive numbers for :data:`OPERATION_DEFAULTS` only."""
    raw = meta.get("operation", {})
    if not isinstance(raw, dict):
        return {}, ["catalogue.operation: must be a table (operating_cost, turn_weight)"]
    out, problems = {}, []
    for key, value in raw.items():
        if key not in OPERATION_DEFAULTS:
            problems.append(
                f"catalogue.operation.{key}: unknown; allowed: {', '.join(OPERATION_DEFAULTS)}"
            )
        elif isinstance(value, bool) or not isinstance(value, int | float) or value <= 0:
            problems.append(f"catalogue.operation.{key} = {value!r}: must be a positive number")
        else:
            out[str(key)] = float(value)
    return out, problems


def _notes(
    meta: dict[str, Any], table: str, vehicle: dict[str, Any], operation: dict[str, float]
) -> tuple[dict[str, str], list[str]]:
    """``[catalogue.<table>]`` as field -> text, with a problem per key naming no field."""
    raw = meta.get(table, {})
    if not isinstance(raw, dict):
        return {}, [f'catalogue.{table}: must be a table of field = "text"']
    known = set(vehicle_fields(vehicle)) | {f"operation.{k}" for k in operation}
    problems = [
        f"catalogue.{table}.{key}: names no field of this [vehicle] table"
        for key in raw
        if key not in known
    ]
    return {str(k): str(v) for k, v in raw.items()}, problems


def _parse(path: Path, origin: str) -> Machine:
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8-sig"))  # a byte-order mark passed over
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(str(path), [f"cannot be read: {exc}"]) from None
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(str(path), [f"not valid TOML: {exc}"]) from None
    meta = data.get("catalogue")
    vehicle = data.get("vehicle")
    problems = []
    if not isinstance(meta, dict) or not isinstance(meta.get("name"), str):
        problems.append('catalogue.name: required (a [catalogue] table with name = "...")')
    if not isinstance(vehicle, dict):
        problems.append("vehicle: required (a [vehicle] table in the scenario's format)")
    unknown = sorted(set(data) - {"catalogue", "vehicle"})
    if unknown:
        problems.append(f"unknown table(s) {', '.join(unknown)}; allowed: catalogue, vehicle")
    if problems:
        raise ScenarioError(str(path), problems)
    assert isinstance(meta, dict) and isinstance(vehicle, dict)
    if vehicle.get("preset") is not None:
        raise ScenarioError(str(path), ["vehicle.preset: a catalogue machine cannot name a preset"])
    try:
        _VEHICLE.validate_python(vehicle)
    except ValidationError as exc:
        raw = {"vehicle": vehicle}
        lines = []
        for err in exc.errors():
            located = {**err, "loc": ("vehicle", *err["loc"])}
            lines += describe_error(located, raw).split("\n")  # a rule: a line per field
        raise ScenarioError(str(path), lines) from None
    operation, bad_operation = _operation(meta)
    sources, bad_sources = _notes(meta, "sources", vehicle, operation)
    estimates, bad_estimates = _notes(meta, "estimates", vehicle, operation)
    both = [
        f"catalogue.sources.{key}: also in catalogue.estimates; a figure is either cited or estimated"
        for key in sources
        if key in estimates
    ]
    if bad_operation or bad_sources or bad_estimates or both:
        raise ScenarioError(str(path), bad_operation + bad_sources + bad_estimates + both)
    return Machine(
        name=meta["name"],
        label=str(meta.get("label", meta["name"])),
        source=str(meta.get("source", "")),
        vehicle=vehicle,
        estimates=estimates,
        origin=origin,
        sources=sources,
        operation=operation,
    )


def markdown_table(machines: dict[str, Machine]) -> str:
    """The catalogue as Markdown: one row per machine, then each machine's references.

    The user guide's table of shipped machines is this text (a test keeps them equal).
    """

    def fields(names: list[str]) -> str:
        # the [vehicle] figures; the comparison defaults (operation.*) are listed by
        # `skidpc vehicles show` and the JSON
        return ", ".join(f"`{n}`" for n in names if not n.startswith("operation.")) or "none"

    ordered = sorted(machines.values(), key=lambda m: (m.kind, m.name))
    lines = [
        "| name | kind | weight (lb) | power (hp) | published fields | estimated fields |",
        "|---|---|---:|---:|---|---|",
    ]
    for m in ordered:
        lines.append(
            f"| `{m.name}` | {m.kind} | {m.vehicle.get('weight', 0):,.0f} "
            f"| {m.vehicle.get('engine_power', 0):,.0f} "
            f"| {fields(list(m.sources))} | {fields(list(m.estimates))} |"
        )
    lines.append("")
    for m in ordered:
        lines.append(f"- `{m.name}` ({m.label}): {m.source}")
    return "\n".join(lines) + "\n"


def builtin_files() -> list[Path]:
    folder = resources.files("skidpc") / "data" / "catalogue"
    return sorted(Path(str(p)) for p in folder.iterdir() if p.name.endswith(".toml"))


def user_folders(extra: list[Path] | None = None) -> list[Path]:
    folders = list(extra or [])
    env = os.environ.get(ENV_VAR)
    if env:
        folders += [Path(p) for p in env.split(os.pathsep) if p]
    return folders


def load_catalogue(extra: list[Path] | None = None) -> dict[str, Machine]:
    """Every machine by name: built-in first, then the user's folders (which override)."""
    machines = {m.name: m for m in (_parse(p, "built-in") for p in builtin_files())}
    for folder in user_folders(extra):
        if not folder.is_dir():
            raise ScenarioError(str(folder), ["catalogue folder not found"])
        for path in sorted(folder.glob("*.toml")):
            m = _parse(path, str(path))
            machines[m.name] = m
    return machines


def resolver(extra: list[Path] | None = None) -> Any:
    """A ``preset_resolver`` for :func:`skidpc.scenario.load_scenario`."""
    cache: dict[str, Machine] | None = None

    def resolve(name: str) -> dict[str, Any] | None:
        nonlocal cache
        if cache is None:
            cache = load_catalogue(extra)
        m = cache.get(name)
        return dict(m.vehicle) if m else None

    return resolve


def catalogue_json(machines: dict[str, Machine]) -> list[dict[str, Any]]:
    """The catalogue as JSON-ready rows: the one shape of ``skidpc vehicles --format json``
    and of the web app's ``/api/vehicles`` (weight and power in the catalogue's US units)."""
    return [
        {
            "name": m.name,
            "label": m.label,
            "kind": m.kind,
            "weight_lb": m.vehicle.get("weight"),
            "engine_power_hp": m.vehicle.get("engine_power"),
            "source": m.source,
            "sources": m.sources,
            "estimates": m.estimates,
            "origin": m.origin,
            "operating_cost": m.operation.get("operating_cost"),
            "turn_weight_lb": m.operation.get("turn_weight"),
        }
        for m in machines.values()
    ]
