"""Which variants of a scenario are invalid, as NumPy arrays (placeholder; see below)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import numpy.typing as npt

from .schema import Scenario


def invalid_variants(base: Scenario, columns: Mapping[str, np.ndarray]) -> npt.NDArray[np.bool_]:
    """True where ``base.replace({path: columns[path][i]})`` raises (row by row)."""
    n = len(next(iter(columns.values()))) if columns else 0
    out = np.zeros(n, dtype=bool)
    for i in range(n):
        try:
            base.replace({p: c[i] for p, c in columns.items()})
        except Exception:
            out[i] = True
    return out
