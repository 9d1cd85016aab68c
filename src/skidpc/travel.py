"""The direction of travel along a trail, checked in one line.

Segments run from the loading point (where the machine takes its turn) to the landing;
a negative slope is downhill for the loaded machine, and the unloaded return runs the
other way. :func:`travel_line` says what a scenario's profile means in those terms
(``loaded: 800 ft downhill, 200 ft uphill, from the loading point to the landing``);
:func:`reversed_profile` says when the profile looks listed from the landing instead.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from .units import UnitSystem, label, output_factor

if TYPE_CHECKING:  # pragma: no cover
    from .scenario import Scenario

#: The sign convention, as the results table restates it.
SIGN_CONVENTION = (
    "Slope: negative is downhill for the loaded machine (segments from the loading point "
    "to the landing; the unloaded return climbs it)"
)


def _distances(sc: Scenario) -> tuple[float, float, float]:
    """Loaded distance downhill, uphill and level [the scenario's units]."""
    down = sum(s.distance for s in sc.segment if s.slope < 0)
    up = sum(s.distance for s in sc.segment if s.slope > 0)
    level = sum(s.distance for s in sc.segment if s.slope == 0)
    return down, up, level


def travel_line(sc: Scenario, units: UnitSystem | None = None) -> str:
    """``loaded: 800 ft downhill, 200 ft uphill, from the loading point to the landing``
    (distances along the trail, in ``units``, default the scenario's)."""
    system: UnitSystem = units or sc.units
    us = sc.to_us() if system != sc.units else sc
    f = output_factor("trail_length", system) if system != sc.units else 1.0
    unit = label("trail_length", system)
    parts = [
        f"{d * f:,.0f} {unit} {what}"
        for d, what in zip(_distances(us), ("downhill", "uphill", "level"), strict=True)
        if d > 0
    ]
    return f"loaded: {', '.join(parts)}, from the loading point to the landing"


#: How developed a trail surface is, from the stand to the road: a trail runs from
#: unprepared ground at the loading point to the landing beside a road.
SURFACE_RANK = {"unprepared": 0, "skid_trail": 1, "skid_road": 2, "forest_road": 3}
_SURFACE_WORDS = {
    "unprepared": "unprepared ground",
    "skid_trail": "a skid trail",
    "skid_road": "a skid road",
    "forest_road": "a forest road",
}
#: Traffic: the turns of a unit converge on the trail's end at the landing.
TRAFFIC_RANK = {"single": 0, "multiple": 1}


def _ends_say_reversed(sc: Scenario) -> str | None:
    """Why the trail's two ends look swapped, or None: it starts on a more developed
    surface than it ends on (a forest road first, unprepared ground last), or it starts
    with multiple-pass traffic and ends with single-pass traffic. Segments without a
    surface of their own take the scenario's ``[operation] surface``."""
    default = sc.operation.surface
    surfaces = [s.surface or default for s in sc.segment]
    given = [x for x in surfaces if x is not None]
    if len(given) > 1 and SURFACE_RANK[given[0]] > SURFACE_RANK[given[-1]]:
        return (
            f"the first segment is on {_SURFACE_WORDS[given[0]]} and the last on "
            f"{_SURFACE_WORDS[given[-1]]} (a landing is at the road end)"
        )
    traffic = [s.traffic for s in sc.segment]
    if TRAFFIC_RANK[traffic[0]] > TRAFFIC_RANK[traffic[-1]]:
        return (
            "the first segment has multiple-pass traffic and the last single-pass "
            "(the turns converge on the landing end)"
        )
    return None


def reversed_profile(sc: Scenario) -> str | None:
    """Why the profile looks listed from the landing, or None: the title says downhill
    (uphill) while the loaded travel gains (loses) height overall; or, whatever the title,
    the trail's ends are swapped by their surfaces or traffic (:func:`_ends_say_reversed`).
    A trail that climbs on every segment is not flagged for that alone: uphill skidding
    to a ridge-top landing is common."""
    rise = sum(s.distance * s.slope / 100 for s in sc.segment)
    title = (sc.title or "").lower()
    says_down = re.search(r"\bdownhill\b", title) is not None
    says_up = re.search(r"\b(uphill|adverse)\b", title) is not None
    if says_down and not says_up and rise > 0:
        why: str | None = "the title says downhill but the loaded travel climbs overall"
    elif says_up and not says_down and rise < 0:
        why = "the title says uphill but the loaded travel descends overall"
    else:
        why = _ends_say_reversed(sc)
    if why is None:
        return None
    return (
        f"the profile looks reversed: {why} ({travel_line(sc)}); if the segments are "
        "listed from the landing, reverse their order and their slopes' signs"
    )
