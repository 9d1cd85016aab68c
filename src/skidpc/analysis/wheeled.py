"""A wheeled machine (rubber-tired skidder, forwarder, clambunk) over a trail profile.

Orchestration of model-notes Part A §2–§5 on top of :mod:`skidpc.models`. The core,
:func:`wheeled_segments`, evaluates any number of segments (and machines) at once as
NumPy arrays; :func:`analyze_wheeled` runs one scenario and builds the result.
Everything here is in the seed's US units.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from ..models.logforces import LOG_MODELS
from ..models.rut import wheel_pass_loads, wheel_rut_per_pass
from ..results import Diagnostic, RunResult, WheeledDirection
from ..scenario import Scenario
from .pipeline import ArrayModel
from .values import ScenarioValues, require_us
from .wheeled_checks import CHECKS
from .wheeled_core import WheeledInputs, WheeledSegments, wheeled_segments

FloatArray = npt.NDArray[np.float64]
ArrayLike = npt.ArrayLike
__all__ = ["CHECKS", "LOG_MODELS", "MODEL", "WheeledInputs", "WheeledSegments"]
__all__ += ["analyze_wheeled", "inputs_from_scenario", "wheeled_segments"]
__all__ += ["wheel_pass_loads", "wheeled_rut_per_pass", "wheeled_pass_ruts"]
wheeled_rut_per_pass = wheel_rut_per_pass  # its home is skidpc.models.rut


def inputs_from_scenario(sc: Scenario | ScenarioValues) -> WheeledInputs:
    """The array core's inputs of a US scenario (or of its swept values)."""
    x = sc if isinstance(sc, ScenarioValues) else ScenarioValues(require_us(sc))
    tire = lambda name: x.scalar("tires", name)  # noqa: E731
    machine = lambda name: x.scalar("vehicle", name)  # noqa: E731
    return WheeledInputs(
        bogie=x.is_bogie,
        weight=machine("weight"),
        engine_power=machine("engine_power"),
        driveline_efficiency=machine("driveline_efficiency"),
        cg_x=machine("cg_x"),
        cg_height=machine("cg_height"),
        hitch_x=machine("hitch_x"),
        hitch_height=machine("hitch_height"),
        wheelbase=machine("wheelbase"),
        ballast_per_front_wheel=machine("ballast_per_front_wheel"),
        diameter=tire("diameter"),
        width=tire("width"),
        rim_diameter=tire("rim_diameter"),
        ply_rating=tire("ply_rating"),
        front_inflation=tire("front_inflation"),
        rear_inflation=tire("rear_inflation"),
        min_speed=x.min_speed(),
        max_speed=x.max_speed(),
        **x.load_and_profile(),
    )


def wheeled_pass_ruts(sc: Scenario | ScenarioValues, r: WheeledSegments) -> FloatArray:
    """Rut of each wheel pass of a round trip for every segment [in], shape (..., S, passes)
    (:func:`skidpc.models.rut.wheel_pass_loads` and :func:`~skidpc.models.rut.wheel_rut_per_pass`)."""
    x = sc if isinstance(sc, ScenarioValues) else ScenarioValues(require_us(sc))
    loads = wheel_pass_loads(
        r.front_load, r.rear_load, r.unloaded_front_load, r.unloaded_rear_load, x.is_bogie
    )
    return wheel_rut_per_pass(
        loads,
        np.asarray(x.scalar("tires", "width"), dtype=float),
        np.asarray(x.scalar("tires", "diameter"), dtype=float),
        x.segment("cone_index"),
        x.segment("slash"),
    )


class WheeledModel(ArrayModel):
    """Rubber-tired skidders, forwarders and clambunks (model-notes Part A), for the pipeline."""

    def __init__(self) -> None:
        super().__init__(CHECKS, False, inputs_from_scenario, wheeled_segments, wheeled_pass_ruts)

    def clearance(self, values: ScenarioValues) -> Any:
        """Half the tire diameter [in] (model-notes A-22)."""
        return np.asarray(values.scalar("tires", "diameter"), dtype=float) / 2.0

    def directions(
        self, r: WheeledSegments, v: int, j: int
    ) -> tuple[WheeledDirection, WheeledDirection]:
        def direction(
            speed: FloatArray, slip: FloatArray, front: FloatArray, rear: FloatArray
        ) -> WheeledDirection:
            return WheeledDirection(
                speed=float(speed[v, j]),
                slip=float(slip[v, j]),
                front_load=float(front[v, j]),
                rear_load=float(rear[v, j]),
                contact_stress_front=float(r.contact_stress_front[v, j]),
                contact_stress_rear=float(r.contact_stress_rear[v, j]),
            )

        loaded = direction(r.speed, r.slip, r.front_load, r.rear_load)
        unloaded = direction(
            r.unloaded_speed, r.unloaded_slip, r.unloaded_front_load, r.unloaded_rear_load
        )
        return loaded, unloaded

    def limits(self, r: WheeledSegments) -> dict[str, FloatArray]:
        """Slips and axle loads of both directions, for the maximum-load search (C-3)."""
        return {
            "slip": r.slip,
            "unloaded_slip": r.unloaded_slip,
            "front_load": r.front_load,
            "rear_load": r.rear_load,
            "unloaded_front_load": r.unloaded_front_load,
            "unloaded_rear_load": r.unloaded_rear_load,
        }

    def error(self, r: WheeledSegments, values: ScenarioValues, v: int, j: int) -> Diagnostic:
        check = CHECKS[int(r.failure[v, j]) - 1]
        direction = check.direction
        if direction is None:  # the speed fell below min_speed loaded or unloaded
            direction = "loaded" if r.speed[v, j] < r.min_speed[v, j] else "unloaded"
        return check.diagnostic(j + 1, direction, r, v, j)


MODEL = WheeledModel()


def analyze_wheeled(sc: Scenario) -> RunResult:
    """Run a wheeled scenario given in US units (the result in US units; TypeError for an
    SI scenario). :func:`skidpc.run` takes any units."""
    from .pipeline import evaluate, result_of

    return result_of(evaluate(ScenarioValues(require_us(sc, "analyze_wheeled"))))
