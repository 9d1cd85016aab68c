"""Array helpers the physics share."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt


def select(conditions: Sequence[Any], choices: Sequence[Any], default: Any) -> npt.NDArray[Any]:
    """``np.select(conditions, choices, default)`` by nested ``np.where``: each element takes
    the choice of its first true condition, else ``default``. The same values and dtype;
    written out because ``np.select`` broadcasts and stacks every choice first, which costs
    several times more on the small arrays of one trail (a run's evaluation makes about ten
    such selections).

    >>> select([np.array([True, False, False]), np.array([True, True, False])], [1, 2], 3)
    array([1, 2, 3])
    """
    out = np.asarray(default)
    for condition, choice in zip(reversed(conditions), reversed(choices), strict=True):
        out = np.where(condition, choice, out)
    return out
