"""Array types and the float conversion shared by the tracked-skidder modules."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]


def _f(x: ArrayLike) -> FloatArray:
    return np.asarray(x, dtype=float)
