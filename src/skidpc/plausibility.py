"""Plausibility of a scenario: values and combinations that are valid but unlikely.

The schema refuses what cannot be computed (a negative weight, a slope beyond 100 %);
this module warns about what can be computed but is probably a slip: a tire inflated to
20 kPa in a scenario whose ``units = "si"`` (20 psi was meant), a cone index of 150 kPa,
a forwarder dragging its logs behind an arch. Nothing here refuses a scenario: every
finding is a :class:`skidpc.results.Diagnostic` of severity ``warning``:

- ``implausible_value``: a number outside its field's plausible range in the scenario's
  unit system, naming the field path (``segment[2].cone_index``), the value, the range
  and, where the value would be plausible in the other system, ``did you mean units =
  "us"?``;
- ``implausible_combination``: fields that make no physical sense together;
- ``units_mismatch``: one verdict instead of a warning per field when the file's numbers
  look like the other unit system (``units = "si"`` with US numbers, the reverse, or a
  file without ``units`` whose numbers look SI), naming the fields that decided it;
- ``profile_looks_reversed``: the segments look listed from the landing
  (:func:`skidpc.travel.reversed_profile`).

The plausible ranges are declared once per field, in :data:`PLAUSIBLE`, for both unit
systems (round numbers in each, not conversions of each other). ``0`` in an optional
field that reads 0 as "the default" (``min_speed``, ``max_speed``, ``workpace``,
``skid_resistance``) is never flagged.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .scenario import Scenario
from .scenario.plausible import (
    PLAUSIBLE,
    Range,
    _Finding,
    _findings,
    _segment_findings,
    units_look,
)
from .units import UNIT_LABELS, UnitSystem

if TYPE_CHECKING:  # pragma: no cover
    from .results import Diagnostic, RunResult  # imported in _warnings, where used

__all__ = [
    "PLAUSIBLE",
    "Range",
    "_segment_findings",
    "check",
    "plausibility_warnings",
    "units_verdict",
]
__all__ += ["with_plausibility"]


def _unit(section: str, name: str, system: UnitSystem) -> str:
    from .scenario import FIELD_QUANTITIES

    kind = FIELD_QUANTITIES.get((section, name))
    if kind is None:
        return ""
    us, si = UNIT_LABELS.get(kind, ("", ""))
    return us if system == "us" else si


def _num(v: float) -> str:
    return f"{v:,.6g}"


def _warnings(code: str, found: list[tuple[int | None, str, str]]) -> list[Diagnostic]:
    """Warnings of ``code`` from (segment, message, suggestion); the result models load
    only when there is one (``skidpc validate`` of a plausible file does not need them)."""
    if not found:
        return []
    from .results import Diagnostic

    return [
        Diagnostic(severity="warning", code=code, segment=j, message=m, suggestion=s)
        for j, m, s in found
    ]


def units_verdict(
    data: dict[str, Any],
    system: UnitSystem,
    declared: bool = True,
    findings: tuple[list[_Finding], int] | None = None,
) -> tuple[Diagnostic | None, set[str]]:
    """One ``units_mismatch`` warning when the file's numbers look like the other unit
    system (:func:`skidpc.scenario.plausible.units_look`), and the paths it covers (their
    own warnings are then left out). ``declared``: the file gives ``units`` (without it a
    file is in US units)."""
    look = units_look(data, system, declared, findings)
    if look is None:
        return None, set()
    message, suggestion, paths = look
    (warning,) = _warnings("units_mismatch", [(None, message, suggestion)])
    return warning, paths


def value_warnings(
    data: dict[str, Any],
    system: UnitSystem,
    covered: set[str] | None = None,
    findings: list[_Finding] | None = None,
) -> list[Diagnostic]:
    """``implausible_value`` warnings for a scenario's data in its own ``system``; none
    for the paths in ``covered`` (those a :func:`units_verdict` names)."""
    other: UnitSystem = "us" if system == "si" else "si"
    out: list[tuple[int | None, str, str]] = []
    for f in _findings(data, system)[0] if findings is None else findings:
        if covered and f.path in covered:
            continue
        rng = PLAUSIBLE[(f.section, f.name)]
        low, high = rng.bounds(system)
        unit = _unit(f.section, f.name, system)
        shown = f"{_num(f.value)} {unit}".strip()
        message = (
            f"{f.path} = {shown} is outside the plausible range "
            f"{_num(low)} to {_num(high)} {unit}".rstrip()
        )
        suggestion = "check the value (the run uses it as given)"
        if f.other_ok:
            o_unit = _unit(f.section, f.name, other)
            message += f"; did you mean units = {other!r}? ({_num(f.value)} {o_unit} is plausible)"
            suggestion = f'if the numbers are in {other.upper()} units, set units = "{other}"'
        out.append((f.segment, message.replace("'", '"'), suggestion))
    return _warnings("implausible_value", out)


def combination_warnings(sc: Scenario) -> list[Diagnostic]:
    """``implausible_combination`` warnings: fields that make no physical sense together."""
    kind = sc.kind
    op = sc.operation
    found: list[tuple[str, str]] = []
    if kind == "forwarder" and sc.suspension == "dragged":
        found.append(
            (
                'a forwarder carries its load: operation.suspension = "dragged" drags the logs',
                'leave operation.suspension empty (a forwarder: "full") or pick a skidder',
            )
        )
    if kind == "forwarder" and op.arch:
        found.append(
            (
                "a forwarder has no arch or fairlead: operation.arch = true is ignored",
                "set operation.arch = false",
            )
        )
    if kind in ("rubber_tired_skidder", "tracked_skidder") and sc.suspension == "full":
        found.append(
            (
                f'a {kind.replace("_", " ")} skids its logs: operation.suspension = "full" '
                "carries the whole turn clear of the ground",
                'use "dragged", or a forwarder or clambunk skidder to carry the load',
            )
        )
    per_mbf = getattr(op, "weight_per_mbf", None)
    per_ccf = getattr(op, "weight_per_ccf", None)
    if per_mbf is not None and per_ccf is not None and per_ccf >= per_mbf:
        found.append(
            (
                "operation.weight_per_ccf is not below operation.weight_per_mbf: 100 cubic feet "
                "of logs weigh less than 1,000 board feet (about 1.6 to 2.5 CCF)",
                "check the two weights (are they swapped?)",
            )
        )
    if op.turn_weight > 2 * sc.vehicle.weight:
        found.append(
            (
                "operation.turn_weight is more than twice the machine's weight (vehicle.weight)",
                "check the turn weight and the machine weight, and their units",
            )
        )
    return _warnings("implausible_combination", [(None, m, s) for m, s in found])


def plausibility_warnings(sc: Scenario) -> list[Diagnostic]:
    """Every plausibility warning of a valid scenario: the verdict on its units when its
    numbers look like the other system's (``units_mismatch``), the implausible values it
    does not cover (in the scenario's own units), then implausible combinations."""
    data = _own_data(sc)
    findings = _findings(data, sc.units)  # once for both
    verdict, covered = units_verdict(data, sc.units, "units" in sc.model_fields_set, findings)
    values = value_warnings(data, sc.units, covered, findings[0])
    return ([verdict] if verdict else []) + values + combination_warnings(sc) + _reversed(sc)


def _own_data(sc: Scenario) -> dict[str, Any]:
    """What the findings read of ``scenario_in_units(sc, sc.units)``: the scenario's data
    in its own units, each segment's values as the validated segment holds them (its
    fields in order, an absent optional value None), not dumped afresh: the findings
    take None for a field a segment does not give, and compare only the numbers (a trail
    of 10,000 segments is not copied for them)."""
    decorators = type(sc.segment[0]).__pydantic_decorators__ if sc.segment else None
    if decorators is not None and (decorators.field_serializers or decorators.model_serializers):
        return sc.model_dump(exclude_none=True)  # a segment dumps otherwise than it holds
    data = sc.model_dump(exclude_none=True, exclude={"segment"})
    data["segment"] = list(map(vars, sc.segment))
    return data


def _reversed(sc: Scenario) -> list[Diagnostic]:
    """``profile_looks_reversed`` when the segments look listed from the landing."""
    from .travel import reversed_profile

    why = reversed_profile(sc)
    if why is None:
        return []
    fix = "segments run from the loading point to the landing; negative slopes are downhill"
    return _warnings("profile_looks_reversed", [(None, why, fix)])


def with_plausibility(result: RunResult, sc: Scenario) -> RunResult:
    """``result`` with the scenario's plausibility warnings appended to its diagnostics
    (worded in the scenario's own units, as the user wrote the values). The one call the
    analysis makes: ``result = with_plausibility(result, scenario)``."""
    have = {(d.code, d.message) for d in result.diagnostics}
    found = [d for d in plausibility_warnings(sc) if (d.code, d.message) not in have]
    if not found:
        return result  # none, or already there (idempotent)
    return result.model_copy(update={"diagnostics": [*result.diagnostics, *found]})


#: The short name the analysis and the commands call.
check = plausibility_warnings
