"""The scenario's cross-field rules, each written once for scalars and NumPy arrays.

The pydantic model validators of :mod:`.schema` call these with one scenario's values;
:func:`skidpc.scenario.variants.invalid_variants` calls them with one array element per
variant. Every function returns True (or a boolean array) where the rule holds, and uses
only elementwise NumPy operations, so the two callers agree bit for bit.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from ..models.logforces import arch_geometry_valid, arch_span, hook_height
from ..units import UnitSystem, input_from_us, input_to_us

BoolArray = npt.NDArray[np.bool_]

#: SkidPC 2000 defaults where 0 also means the default (model-notes A-23).
DEFAULT_MIN_SPEED = 1.5
DEFAULT_MAX_SPEED = 18.0
DEFAULT_WORKPACE = 100.0
DEFAULT_SKID_RESISTANCE = 0.6


def rim_inside_tire(rim_diameter: Any, diameter: Any) -> BoolArray:
    """The rim is smaller than the tire: ``rim_diameter < diameter``."""
    return np.asarray(np.asarray(rim_diameter) < np.asarray(diameter))


def speed_limits(min_speed: Any, max_speed: Any, units: UnitSystem) -> tuple[Any, Any]:
    """min_speed and max_speed after SkidPC's defaults, in the file's units.

    An absent speed is passed as 0, which also means the default (1.5 and 18 mph).
    """
    to_file = input_from_us(1.0, "speed", units)  # mph → the file's speed unit
    low = np.where(np.asarray(min_speed) == 0, DEFAULT_MIN_SPEED * to_file, min_speed)
    high = np.where(np.asarray(max_speed) == 0, DEFAULT_MAX_SPEED * to_file, max_speed)
    return low, high


def speeds_ordered(min_speed: Any, max_speed: Any, units: UnitSystem) -> BoolArray:
    """min_speed < max_speed after the defaults (absent or 0 means the default)."""
    low, high = speed_limits(min_speed, max_speed, units)
    return np.asarray(low < high)


def arch_fits(hitch_height: Any, log_length: Any, units: UnitSystem, *, tracked: bool) -> BoolArray:
    """The arch log model's geometry holds (|H| < x), values in the file's units.

    The one rule is :func:`skidpc.models.logforces.arch_geometry_valid`, shared with the
    analyses; this only converts the file's units to inches and feet.
    """
    with np.errstate(all="ignore"):  # a length that overflows once in feet: refused
        hitch_in = input_to_us(hitch_height, "machine_length", units)
        log_ft = input_to_us(log_length, "trail_length", units)
        return np.asarray(arch_geometry_valid(hitch_in, log_ft, wheeled=not tracked))


def arch_terms(
    hitch_height: float, log_length: float, units: UnitSystem, *, tracked: bool
) -> tuple[float, float, float]:
    """(offset, H, x) of the arch rule [ft], for the message of a refused geometry."""
    offset = 1.4 if tracked else 1.0
    with np.errstate(all="ignore"):
        hitch_in = input_to_us(hitch_height, "machine_length", units)
        log_ft = input_to_us(log_length, "trail_length", units)
        H = float(hook_height(hitch_in, offset))
        x = float(arch_span(log_ft, wheeled=not tracked))
    return offset, H, x


def rigid_track_ok(track_type: Any, track_rollers: Any) -> BoolArray:
    """A rigid track needs at least one track roller per side."""
    return np.asarray((np.asarray(track_type) != "rigid") | (np.asarray(track_rollers) >= 1))


def flexible_track_ok(track_type: Any, road_wheels: Any) -> BoolArray:
    """A flexible track needs at least one road wheel per side."""
    return np.asarray((np.asarray(track_type) != "flexible") | (np.asarray(road_wheels) >= 1))


def rising(values: Any) -> BoolArray:
    """Strictly rising along the last axis (gear speeds, lowest gear first)."""
    v = np.asarray(values, dtype=float)
    return np.asarray(np.all(v[..., 1:] > v[..., :-1], axis=-1))


def falling(values: Any) -> BoolArray:
    """Strictly falling along the last axis (gear drawbar pulls, lowest gear first)."""
    v = np.asarray(values, dtype=float)
    return np.asarray(np.all(v[..., 1:] < v[..., :-1], axis=-1))
