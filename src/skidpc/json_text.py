"""JSON text and data with every non-finite number as null (the result JSON's writer).

Kept apart from :mod:`skidpc.results` (which re-exports both functions) so that the
result models' module stays short; pydantic-core is imported where the text is written.
"""

from __future__ import annotations

import math
from typing import Any

_PLAIN = frozenset((str, int, bool, type(None)))


def finite_json(data: Any) -> Any:
    """JSON-ready data with every non-finite float as null (NumPy floats included). The
    analysis has already nulled them with a ``not_finite`` diagnostic; this keeps the
    output valid JSON whatever happens."""
    if isinstance(data, float):
        return data if math.isfinite(data) else None
    if isinstance(data, dict):
        return {k: _finite_item(v) for k, v in data.items()}
    if isinstance(data, list | tuple):
        if set(map(type, data)) == {float} and math.isfinite(sum(data)):
            return list(data)  # all finite (a sum that overflows takes the long way)
        return [_finite_item(v) for v in data]
    return data


def _finite_item(v: Any) -> Any:
    t = type(v)
    if t in _PLAIN:
        return v
    if t is float:
        return v if math.isfinite(v) else None
    return finite_json(v)


def finite_json_text(data: Any, indent: int = 2) -> str:
    """The indented JSON of ``finite_json(data)``, written by pydantic-core's serializer
    (compiled: a sixth of the time of the standard library's C encoder on the result of
    10,000 segments), which writes each non-finite float as null itself. The text is
    ``json.dumps(finite_json(data), indent=indent)``'s but for exponents: ``1e-7`` where the
    standard library writes ``1e-07`` (the same number)."""
    from pydantic_core import to_json

    text: str = to_json(data, indent=indent, ensure_ascii=True, inf_nan_mode="null").decode()
    return text


def provenance(
    quantity_units: dict[str, dict[str, str]], source: str | None = None
) -> dict[str, Any]:
    """The keys each JSON output ends with (additions to the contract, never renames):
    ``skidpc_version``, ``source`` (the scenario's file, when known) and
    ``quantity_units`` (the unit of every quantity, per table of the output)."""
    from ._version import VERSION

    data: dict[str, Any] = {"skidpc_version": VERSION}
    if source is not None:
        data["source"] = source
    data["quantity_units"] = quantity_units
    return data
