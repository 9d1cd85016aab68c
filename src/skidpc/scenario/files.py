"""Reading scenario files: TOML/JSON text, files, and catalogue presets merged in."""

from __future__ import annotations

import os
import re
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

from ..file_names import name_problem
from .convert import vehicle_from_us
from .distributions import Distributions, split_distributions
from .errors import BRITISH, ScenarioError, close_match, cut, shown
from .schema import Scenario
from .validate import validate_scenario

#: TOML text this long goes to :mod:`.fast_toml` (its ``MIN_LENGTH``), shorter text to
#: ``tomllib`` without importing the quick reader.
LONG_TOML = 50_000


def parse_text(text: str, fmt: Literal["toml", "json"], source: str = "scenario") -> Any:
    """Parse scenario text; raise :class:`ScenarioError` with the parser's position. A
    byte-order mark at the start (as some Windows editors write UTF-8) is passed over."""
    text = text.removeprefix("\ufeff")
    try:
        if fmt == "json":
            return _parse_json(text, source)
        if len(text) < LONG_TOML:  # tomllib alone; the quick reader is for long trails
            return tomllib.loads(text)
        from .fast_toml import loads

        return loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(source, [f"not valid TOML: {exc}"]) from None
    except RecursionError:
        raise ScenarioError(source, _too_deep(text, fmt)) from None
    except ValueError as exc:  # e.g. an integer of more than 4,300 digits
        raise ScenarioError(
            source, [f"not valid {fmt.upper()}: a number too long to read ({exc})"]
        ) from None


#: Frames TOML text too deep for the parser may take when it is read again to say where
#: it goes too deep (tomllib is pure Python: its frames need no C stack).
_DEEP_TOML_FRAMES = 20_000


def _too_deep(text: str, fmt: Literal["toml", "json"]) -> list[str]:
    """Where a text nested too deeply for the parser goes deeper than a scenario may
    (``segment[1].cone_index.mean[1]…: nested more than 32 levels deep``): JSON by its
    brackets (:func:`.shape.locate_shape_problems`), TOML read again with room to recurse
    and its data walked (:func:`.shape.data_shape_problems`, iterative)."""
    import sys

    from .shape import data_shape_problems, locate_shape_problems

    found: list[str] = []
    if fmt == "json":  # the locator names a request's top level "body"; a file's is its own
        found = [re.sub(r"^body(?=[\[:])", "scenario", p) for p in locate_shape_problems(text)]
    else:
        limit = sys.getrecursionlimit()
        try:
            sys.setrecursionlimit(max(limit, _DEEP_TOML_FRAMES))
            found = data_shape_problems(tomllib.loads(text))
        except (RecursionError, tomllib.TOMLDecodeError, ValueError):
            pass
        finally:
            sys.setrecursionlimit(limit)
    return found or [f"not a scenario: nested too deeply ({fmt})"]


def _parse_json(text: str, source: str) -> Any:
    import json  # imported here: most scenarios are TOML

    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ScenarioError(
            source, [f"not valid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})"]
        ) from None


def read_raw(path: Path) -> Any:
    """Read a .toml or .json file into plain data; raise :class:`ScenarioError`."""
    source = str(path)
    problem = name_problem(path)  # a part over 255 bytes, a loop of links, a NUL
    if problem is not None:
        raise ScenarioError(cut(source), [problem])
    if not path.exists():
        raise ScenarioError(source, ["file not found"])
    if path.is_dir():
        raise ScenarioError(source, ["is a folder, not a scenario file"])
    suffix = path.suffix.lower()
    if suffix in OTHER_FILES:
        raise ScenarioError(source, [f"is {OTHER_FILES[suffix]}, not a scenario (.toml or .json)"])
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(source, [f"cannot be read as UTF-8 text: {exc}"]) from None
    if suffix == ".json":
        return parse_text(text, "json", source)
    if suffix == ".toml":
        return parse_text(text, "toml", source)
    # Unknown extension: try TOML, then JSON.
    try:
        return parse_text(text, "toml", source)
    except ScenarioError:
        try:
            return parse_text(text, "json", source)
        except ScenarioError:
            raise ScenarioError(
                source, ["neither TOML nor JSON (use a .toml or .json file)"]
            ) from None


def load_scenario(path: str | Path, preset_resolver: Any = None) -> Scenario:
    """Read and validate a scenario file (TOML or JSON), in the file's own units.

    ``preset_resolver(name) -> dict`` supplies the catalogue machine a ``vehicle.preset``
    names; its fields are overridden by the file's. A file with distributions
    (:mod:`.distributions`) gives its central scenario, and a note on the ``skidpc``
    logger says so (``skidpc.load_uncertain`` keeps the distributions).
    """
    scenario, found = load_uncertain_file(path, preset_resolver)
    if len(found):
        import logging

        logging.getLogger("skidpc").warning(
            "%s: %d field%s given as distributions (%s); this run uses their central "
            "values (mean, mode or midpoint); 'skidpc mc' draws them",
            path,
            len(found),
            "s" if len(found) != 1 else "",
            ", ".join(list(found)[:3]) + (", ..." if len(found) > 3 else ""),
        )
    return scenario


def load_uncertain_file(
    path: str | Path, preset_resolver: Any = None
) -> tuple[Scenario, Distributions]:
    """A scenario file's central scenario and its distributions (planning.md §1): each
    distribution replaced by its central value before validation, presets merged first."""
    if not isinstance(path, str | os.PathLike):
        raise ScenarioError(
            "scenario",
            [f"give a scenario file's path or a mapping of its tables, not {type(path).__name__}"],
        )
    raw = read_raw(Path(path))
    other = other_file(raw)
    if other is not None:
        raise ScenarioError(str(path), [other])
    if preset_resolver is not None:
        raw = apply_preset(raw, preset_resolver, str(path))
    _unknown_tables(raw, str(path))
    raw, found = split_distributions(raw, str(path))
    return validate_scenario(raw, str(path)), found


#: Files of skidpc's other commands, by suffix, as a scenario's refusal names them.
OTHER_FILES = {
    ".csv": "a table (skidpc batch runs a table of variants, skidpc calibrate a time study)",
    ".parquet": "a table of variants (skidpc batch)",
    ".xlsx": "a workbook (skidpc writes workbooks; it reads scenarios from TOML or JSON)",
    ".gpx": "a GPS track (skidpc profile --gpx TRACK --into SCENARIO makes its segments)",
    ".tif": "a raster (skidpc profile --dem, skidpc plan)",
    ".tiff": "a raster (skidpc profile --dem, skidpc plan)",
    ".geojson": "GeoJSON, an input of skidpc plan",
}
_GEOJSON_TYPES = {"FeatureCollection", "Feature", "Polygon", "MultiPolygon", "LineString"}


def other_file(raw: Any) -> str | None:
    """The refusal of a file of another of skidpc's commands (a sale unit, a catalogue
    machine, GeoJSON) read as a scenario, or None."""
    if not isinstance(raw, Mapping):
        return None
    keys = raw.keys()
    if "trail" in keys and not {"vehicle", "operation", "segment"} & keys:
        return "trail: this file is a sale unit, not a scenario; 'skidpc unit FILE' runs it"
    if "catalogue" in keys and not {"operation", "segment"} & keys:
        return (
            "catalogue: this file is a catalogue machine, not a scenario; a scenario names "
            'it with vehicle.preset = "NAME" (its folder given with --catalog)'
        )
    if raw.get("type") in _GEOJSON_TYPES and "vehicle" not in keys:
        return "type: this file is GeoJSON, an input of skidpc plan, not a scenario"
    return None


#: British spellings of the scenario's names (and the name to write).


def _unknown_tables(raw: Any, source: str) -> None:
    """A table under a name the scenario does not know (``[vehicle.tyres]``) is refused as
    an unknown field with the name meant ("did you mean 'tires'?"), before the
    distribution parser would read it as a distribution without ``dist``."""
    from .schema import VEHICLE_MODELS

    if not isinstance(raw, Mapping):
        return
    known_top = set(Scenario.model_fields)
    known_vehicle = {n for m in VEHICLE_MODELS.values() for n in m.model_fields}
    places: list[tuple[str, Mapping[str, Any], set[str]]] = [("", raw, known_top)]
    if isinstance(raw.get("vehicle"), Mapping):
        places.append(("vehicle.", raw["vehicle"], known_vehicle))
    problems = []
    for prefix, table, known in places:
        for name, value in table.items():
            if name in known or not isinstance(value, Mapping) or "dist" in value:
                continue
            if prefix == "" and name == "uncertainty":
                continue  # the Monte Carlo settings (docs/uncertainty.md)
            meant = BRITISH.get(name)
            hint = f"; did you mean '{meant}'?" if meant in known else close_match(name, known)
            problems.append(f"{prefix}{name}: unknown table{hint}")
    if problems:
        raise ScenarioError(source, problems)


def apply_preset(raw: Any, resolver: Any, source: str) -> Any:
    """Merge the catalogue machine named by ``vehicle.preset`` under the file's fields."""
    if not isinstance(raw, Mapping) or not isinstance(raw.get("vehicle"), Mapping):
        return raw
    name = raw["vehicle"].get("preset")
    if name is None:
        return raw
    if not isinstance(name, str):
        raise ScenarioError(source, [f"vehicle.preset = {shown(name)}: wrong type; give a name"])
    base = resolver(name)
    if base is None:
        raise ScenarioError(
            source,
            [
                f"vehicle.preset = {shown(name)}: no catalogue machine of that name "
                "(see 'skidpc vehicles')"
            ],
        )
    units = raw.get("units", "us")
    if units == "si":  # catalogue machines are written in US units
        base = vehicle_from_us(base, "si")
    merged = _deep_merge(base, dict(raw["vehicle"]))
    return {**raw, "vehicle": merged}


def _deep_merge(base: Mapping[str, Any], over: Mapping[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in over.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), Mapping):
            out[k] = _deep_merge(out[k], v)
        else:
            out[k] = v
    return out
