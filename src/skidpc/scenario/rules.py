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


# --------------------------------------------------------------------------- Part C
#: Defaults of the Part C fields (extensions.md); an absent field means these.
DEFAULT_TRACTION = "ashmore"
DEFAULT_LOG_MODEL = "whole_tree"
DEFAULT_BRAKED = "all"
DEFAULT_DEFLECTION_RATIO = 0.20  # C-1: delta/h of Wismer and Luth's tires
DEFAULT_REACTION_TIME = 1.5  # C-2 [s]
DEFAULT_HOLD_DISTANCE = 0.0  # C-4 [ft or m]: a choker at the end of the log
DEFAULT_MAX_SLIP = 0.55  # C-3
#: The largest max_slip (C-3), and the lowest slip each traction model reports: the slip
#: search's first grid value rounded up (ashmore 0.09100001, the others 0.00100001; the
#: tracked slip curves start at 0.002 too).
HIGHEST_MAX_SLIP = 0.55
LOWEST_MAX_SLIP = {"ashmore": 0.0911, "brixius": 0.002, "wismer_luth": 0.002}
LOWEST_MAX_SLIP_TRACKED = 0.002
#: The heaviest machine the maximum-load search takes [lb] (C-3): its grid runs from 0 to
#: 3 x the weight every 100 lb, 15,001 loads per segment at this weight.
MAX_LOAD_SEARCH_WEIGHT = 500_000.0


def lowest_max_slip(traction: Any, *, tracked: bool) -> Any:
    """The lowest ``max_load.max_slip`` allowed for the traction model (C-3).

    ``traction`` is a model name (``None`` means ashmore) or an array of names.
    """
    if tracked:
        return np.full(np.shape(traction), LOWEST_MAX_SLIP_TRACKED)[()]
    name = np.asarray(DEFAULT_TRACTION if traction is None else traction)
    return np.where(name == "ashmore", LOWEST_MAX_SLIP["ashmore"], LOWEST_MAX_SLIP["brixius"])[()]


def max_slip_ok(max_slip: Any, traction: Any, *, tracked: bool) -> BoolArray:
    """``lowest_max_slip ≤ max_slip ≤ 0.55`` (C-3)."""
    low = lowest_max_slip(traction, tracked=tracked)
    x = np.asarray(max_slip)
    return np.asarray((x >= low) & (x <= HIGHEST_MAX_SLIP))


def default_log_cg_distance(log_length: Any, butt_first: Any) -> Any:
    """c = 0.4·l3·T8, T8 = 1 butt first and 1.5 top first (C-4), in log_length's unit:
    :func:`skidpc.models.rigid_log.default_log_cg_distance`, the analysis's own."""
    from ..models import rigid_log  # the rigid log model (C-4) loads where it is used

    return rigid_log.default_log_cg_distance(log_length, butt_first)[()]


# The three parts of :func:`rigid_log_valid`, for the message of a refused geometry.
def rigid_log_rests(hold_height: Any, log_length: Any, hold_distance: Any) -> BoolArray:
    """``H < l3 − g``: the far end of a rigid log reaches the ground (C-4) [ft].

    H is the hold point's height ``hitch_height/12`` ft, l3 the log length and g the
    hold distance; otherwise the log would hang free.
    """
    return np.asarray(np.asarray(hold_height) < np.asarray(log_length) - np.asarray(hold_distance))


def rigid_log_cg_beyond_hold(cg_distance: Any, hold_distance: Any) -> BoolArray:
    """``c > g``: the centre of gravity lies beyond the hold point (C-4); otherwise the
    log would tip about the hold point."""
    return np.asarray(np.asarray(cg_distance) > np.asarray(hold_distance))


def rigid_log_cg_on_log(cg_distance: Any, log_length: Any) -> BoolArray:
    """``c < l3``: the centre of gravity lies on the log (C-4)."""
    return np.asarray(np.asarray(cg_distance) < np.asarray(log_length))


def rigid_log_valid(hold_height: Any, log_length: Any, hold_distance: Any, cg_distance: Any) -> Any:
    """All three C-4 rules of the rigid log, US units (H, l3, g, c in ft).

    The one rule is :func:`skidpc.models.rigid_log.rigid_log_valid`, shared with the
    analysis: ``H < l3 − g``, ``g < c < l3`` with ``H = hitch_height/12``,
    ``g = hold_distance`` (0 if absent) and ``c`` the given log_cg_distance or
    :func:`default_log_cg_distance`.
    """
    from ..models import rigid_log

    return rigid_log.rigid_log_valid(hold_height, log_length, hold_distance, cg_distance)


def rigid_log_terms(
    hitch_height: Any,
    log_length: Any,
    hold_distance: Any,
    log_cg_distance: Any,
    butt_first: Any,
    units: UnitSystem,
) -> tuple[Any, Any, Any, Any]:
    """(H, l3, g, c) in ft from a scenario's values in ``units`` (None: the default).

    H = hitch_height/12 ft, g = hold_distance or 0, c = log_cg_distance or 0.4·l3·T8.
    """
    from ..models.rigid_log import hold_point_height

    with np.errstate(all="ignore"):  # a length that overflows once in feet: refused
        H = hold_point_height(input_to_us(hitch_height, "machine_length", units))[()]
        l3 = input_to_us(log_length, "trail_length", units)
        g = 0.0 if hold_distance is None else input_to_us(hold_distance, "trail_length", units)
        if log_cg_distance is None:
            c = default_log_cg_distance(l3, butt_first)
        else:
            c = input_to_us(log_cg_distance, "trail_length", units)
    return H, l3, g, c


def rigid_log_fits(terms: tuple[Any, Any, Any, Any]) -> BoolArray:
    """:func:`rigid_log_valid` of :func:`rigid_log_terms` (H, l3, g, c), as a boolean array."""
    with np.errstate(all="ignore"):
        return np.asarray(rigid_log_valid(*terms))
