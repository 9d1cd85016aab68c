"""Commented scenario templates (``skidpc new``): every field with its unit and meaning."""

from __future__ import annotations

import json
from typing import Any

from pydantic import BaseModel

from .scenario import (
    FIELD_QUANTITIES,
    FIELD_UNITS,
    ClambunkSkidder,
    Forwarder,
    Gear,
    Operation,
    RubberTiredSkidder,
    Segment,
    Tires,
    TrackedSkidder,
)
from .units import UnitSystem, input_from_us, label

KIND_MODELS: dict[str, type[BaseModel]] = {
    "rubber_tired_skidder": RubberTiredSkidder,
    "forwarder": Forwarder,
    "clambunk_skidder": ClambunkSkidder,
    "tracked_skidder": TrackedSkidder,
}

#: Example values (US units) of the worked cases, one machine per kind.
_WHEELED = {
    "weight": 22000,
    "engine_power": 120,
    "driveline_efficiency": 80,
    "cg_x": 48,
    "cg_height": 42,
    "hitch_x": 20,
    "hitch_height": 60,
    "min_speed": 1.5,
    "max_speed": 6,
    "wheelbase": 120,
    "ballast_per_front_wheel": 0,
}
_TIRES = {
    "diameter": 64,
    "width": 28.1,
    "rim_diameter": 26,
    "ply_rating": 10,
    "front_inflation": 20,
    "rear_inflation": 20,
}
_BOGIE = {
    **_WHEELED,
    "weight": 36000,
    "engine_power": 170,
    "driveline_efficiency": 78,
    "cg_x": 80,
    "cg_height": 50,
    "hitch_x": 10,
    "hitch_height": 75,
    "min_speed": 1.0,
    "max_speed": 5,
    "wheelbase": 170,
}
_BOGIE_TIRES = {
    "diameter": 54,
    "width": 28,
    "rim_diameter": 26.5,
    "ply_rating": 16,
    "front_inflation": 35,
    "rear_inflation": 35,
}
_TRACKED = {
    "weight": 17500,
    "engine_power": 80,
    "driveline_efficiency": 75,
    "cg_x": 38,
    "cg_height": 28,
    "hitch_x": 104,
    "hitch_height": 54,
    "track_length": 86,
    "track_width": 16,
    "grouser_height": 1.75,
    "shoe_area": 108,
    "track_rollers": 6,
    "road_wheels": 0,
    "road_wheel_diameter": 7.5,
    "track_type": "rigid",
    "min_clearance": 13,
    "powershift": True,
    "compaction_resistance_factor": 1.0,
}
_GEARS = [(1.4, 15000), (2.3, 9100), (3.4, 6200), (4.9, 4300)]
EXAMPLES: dict[str, dict[str, Any]] = {
    "rubber_tired_skidder": {"vehicle": _WHEELED, "tires": _TIRES},
    "forwarder": {"vehicle": _BOGIE, "tires": _BOGIE_TIRES},
    "clambunk_skidder": {
        "vehicle": {**_BOGIE, "weight": 38000, "hitch_height": 80},
        "tires": _BOGIE_TIRES,
    },
    "tracked_skidder": {"vehicle": _TRACKED},
}
_OPERATION = {
    "turn_weight": 8000,
    "log_length": 40,
    "butt_first": True,
    "arch": True,
    "skid_resistance": 0.6,
    "suspension": "dragged",
    "workpace": 100,
    "terminal_time": 12,
    "delay": 10,
    "operating_cost": 95,
    "weight_per_mbf": 12000,
    "weight_per_ccf": 6000,
}
_SEGMENTS = [
    {
        "distance": 300,
        "slope": -20,
        "cone_index": 150,
        "soil": "fine",
        "traffic": "single",
        "slash": 0,
        "max_rut_depth": 6,
    },
    {
        "distance": 500,
        "slope": 5,
        "cone_index": 120,
        "soil": "fine",
        "traffic": "single",
        "slash": 5,
        "max_rut_depth": 6,
    },
]


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def _doc(model: type[BaseModel], name: str, system: UnitSystem, section: str) -> str:
    info = model.model_fields[name]
    text = info.description or ""
    if "[" in text:  # "… [in | cm]" → the chosen system's unit
        text = text[: text.index("[")].rstrip()
    kind = FIELD_QUANTITIES.get((section, name))
    unit = f" [{label(kind, system)}]" if kind else ""
    required = info.is_required()
    default = "" if required else f"; default {_value(info.default)}"
    return f"{'required' if required else 'optional'}{default}{unit}" + (
        f": {text}" if text else ""
    )


def _lines(
    model: type[BaseModel],
    values: dict[str, Any],
    section: str,
    system: UnitSystem,
    skip: set[str] | None = None,
    commented: bool = False,
) -> list[str]:
    out = []
    for name in model.model_fields:
        if name in (skip or set()) or name not in values:
            continue
        v = values[name]
        kind = FIELD_UNITS.get((section, name))
        if kind and isinstance(v, int | float) and not isinstance(v, bool):
            v = round(input_from_us(float(v), kind, system), 4)
        prefix = "# " if commented else ""
        out.append(
            f"{prefix}{name} = {_value(v)}".ljust(34) + f"# {_doc(model, name, system, section)}"
        )
    return out


def scenario_template(
    kind: str,
    system: UnitSystem = "us",
    preset: dict[str, Any] | None = None,
    preset_name: str | None = None,
) -> str:
    """A complete, commented scenario for ``kind`` that runs as written."""
    if kind not in KIND_MODELS:
        raise ValueError(f"unknown vehicle kind {kind!r}")
    model = KIND_MODELS[kind]
    ex = EXAMPLES[kind]
    lines = [
        "# skidpc scenario — every number in the units chosen below; edit and run with",
        "#   skidpc run THIS_FILE",
        f'units = "{system}"                      # "us" or "si"',
        f'title = "New {kind.replace("_", " ")} scenario"',
        "",
        "[vehicle]",
        f'kind = "{kind}"',
    ]
    tracked = kind == "tracked_skidder"
    if preset is not None:
        lines.append(
            f'preset = "{preset_name}"          # catalogue machine; fields below override it'
        )
        lines.append("# The catalogue machine's values (uncomment a line to override it);")
        lines.append(
            f"# which are published and which estimated: skidpc vehicles show {preset_name}"
        )
        vehicle = {k: v for k, v in preset.items() if k not in {"tires", "gears"}}
        lines += _lines(model, vehicle, "vehicle", system, {"kind", "preset"}, commented=True)
    else:
        lines += _lines(model, ex["vehicle"], "vehicle", system, {"kind", "preset"})
        if not tracked:
            lines += ["", "[vehicle.tires]"]
            lines += _lines(Tires, ex["tires"], "tires", system)
        else:
            for speed, pull in _GEARS:
                lines += ["", "[[vehicle.gears]]                 # lowest gear first (1 to 6)"]
                lines += _lines(Gear, {"speed": speed, "drawbar_pull": pull}, "gears", system)
    operation = dict(_OPERATION)
    if kind == "forwarder":
        operation.update(
            {
                "turn_weight": 24000,
                "log_length": 16,
                "suspension": "full",
                "terminal_time": 38,
                "operating_cost": 150,
            }
        )
        operation.pop("arch")
    lines += ["", "[operation]"]
    lines += _lines(Operation, operation, "operation", system)
    for seg in _SEGMENTS:
        lines += ["", "[[segment]]                       # from the loading point to the landing"]
        lines += _lines(Segment, seg, "segment", system)
    return "\n".join(lines) + "\n"
