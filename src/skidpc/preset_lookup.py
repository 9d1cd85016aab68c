"""The machine catalogue's preset lookup, the catalogue read on the first preset.

Apart from :mod:`skidpc._lazy` (which the scenario package imports, and the catalogue
imports the scenario package), so that no import circle runs through it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from pathlib import Path


def lazy_resolver(catalog: list[Path] | None = None) -> Callable[[str], dict[str, Any] | None]:
    """``skidpc.catalogue.resolver(catalog)``, the catalogue module imported on the first
    ``vehicle.preset`` (a scenario without one never loads the catalogue, whose vehicle
    validator takes some 0.07 s to build)."""
    resolve: Callable[[str], dict[str, Any] | None] | None = None

    def lookup(name: str) -> dict[str, Any] | None:
        nonlocal resolve
        if resolve is None:
            from .catalogue import resolver

            resolve = resolver(catalog)
        return resolve(name)

    return lookup
