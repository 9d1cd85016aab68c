"""Validation: plain data (a parsed file, a replaced scenario) → :class:`Scenario`.

Every way in — a file, the web page, :meth:`Scenario.replace`, ``model_copy`` — goes
through :func:`validate_scenario`, which raises only :class:`ScenarioError`.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Mapping
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from .convert import convert_tree
from .errors import ScenarioError, _find_non_finite, describe_error
from .schema import Scenario

M = TypeVar("M", bound=BaseModel)
T = TypeVar("T")

#: Added to a problem found only once an SI scenario is converted to US units.
US_FORM_NOTE = " (once converted to US units)"


def _problems(exc: ValidationError, raw: Mapping[str, Any]) -> list[str]:
    # each line once, in order (a dict: 50,000 errors of 10,000 bad segments compared
    # with a list were 17 s)
    lines = (line for err in exc.errors() for line in describe_error(err, raw).split("\n"))
    return list(dict.fromkeys(lines))  # a rule between fields: a line at each


def _checked(
    validate: Callable[[dict[str, Any]], T],
    data: Mapping[str, Any],
    source: str,
    unexpected: tuple[type[Exception], ...] = (),
    converted: bool = False,
) -> T:
    """``validate(dict(data))``, its problems (and non-finite numbers, and the
    ``unexpected`` errors) raised as :class:`ScenarioError` lines.

    ``converted``: ``data`` is a validated scenario's, converted to other units, so the
    only new thing :func:`_find_non_finite` could find is a number the conversion took
    beyond the largest float, which the validator refuses too: it is looked for only
    then (the same lines, and one pass fewer over 10,000 segments when all is well)."""
    if not converted:
        _raise_non_finite(data, source)
    try:
        return validate(dict(data))
    except ValidationError as exc:
        if converted:
            _raise_non_finite(data, source)
        raise ScenarioError(source, _problems(exc, data)) from None
    except unexpected as exc:  # never seen
        if converted:
            _raise_non_finite(data, source)
        raise ScenarioError(source, [f"cannot be validated: {exc}"]) from None


def _raise_non_finite(data: Mapping[str, Any], source: str) -> None:
    problems = _find_non_finite(data)
    if problems:
        raise ScenarioError(source, problems)


def _validate(raw: Any, source: str, converted: bool = False) -> Scenario:
    """``raw`` as a :class:`Scenario` (``converted``: see :func:`_checked`)."""
    if not isinstance(raw, Mapping):
        raise ScenarioError(source, ["the scenario must be a table (TOML) or an object (JSON)"])
    unexpected = (ArithmeticError, ValueError, TypeError, RecursionError)
    # The model's own validator: model_dump then uses the serializer built with it (a
    # TypeAdapter would build the model's schema a second time on the first dump).
    return _checked(Scenario.model_validate, raw, source, unexpected, converted)


#: The US form of each SI scenario alive, by its id (a scenario is frozen: its US form
#: never changes): made once, when the file is validated, and not again by every
#: ``to_us`` (0.1 s for 10,000 segments each). The entry goes with its scenario.
_US_FORMS: dict[int, tuple[weakref.ref[Scenario], Scenario]] = {}


def us_form(sc: Scenario, source: str = "scenario") -> Scenario:
    """``sc`` in US units, validated; raise :class:`ScenarioError` naming the field."""
    if sc.units == "us":
        return sc
    known = _US_FORMS.get(id(sc))
    if known is not None and known[0]() is sc:
        return known[1]
    try:
        us = _validate(convert_tree(sc.model_dump(), sc.units), source, converted=True)
    except ScenarioError as exc:
        noted = [p + US_FORM_NOTE for p in exc.problems if not p.startswith("… and ")]
        raise ScenarioError(source, noted, exc.count) from None
    key = id(sc)
    _US_FORMS[key] = (weakref.ref(sc, lambda _: _US_FORMS.pop(key, None)), us)
    return us


def validate_scenario(raw: Any, source: str = "scenario") -> Scenario:
    """Validate a parsed scenario (dict) and return it; raise :class:`ScenarioError`.

    An SI scenario must also be valid once converted to US units (the units the models
    compute in), so a file that loads also runs.
    """
    try:
        sc = _validate(raw, source)
    except ScenarioError as exc:
        from .plausible import refusal_note

        note = refusal_note(raw)  # numbers in the other unit system often trip a rule
        if note is None:
            raise
        raise ScenarioError(exc.source, exc.problems, exc.count, exc.what, [note]) from None
    us_form(sc, source)
    return sc


def validate_table(model: type[M], data: Mapping[str, Any], source: str = "model_copy") -> M:
    """Validate one scenario table (``model_copy(update=...)``); paths are the table's."""
    return _checked(model.model_validate, data, source)


def scenario_json_schema() -> dict[str, Any]:
    """JSON Schema of the scenario file (exported by ``skidpc schema``): the models' and
    what is read before validation, distributions and preset vehicles
    (:mod:`skidpc.scenario.json_schema`)."""
    from .json_schema import scenario_json_schema as published

    return published()
