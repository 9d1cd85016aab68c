"""The tables of the thesis's extensions (Part C of the model reference): ``[model]``,
``[vehicle.brakes]``, ``[vehicle.bogie_tracks]`` and ``[max_load]``.

Every table is optional and every field opt-in: a scenario without them gives SkidPC
2000's results. The Part C fields of ``[vehicle.tires]`` and ``[operation]`` are in
:mod:`.schema` with the tables they belong to; the cross-field rules in :mod:`.rules`.
"""

from typing import Annotated, Literal

from pydantic import Field

from . import rules
from .base import StrictModel, quantity

TractionModel = Literal["ashmore", "brixius", "wismer_luth"]
LogModel = Literal["whole_tree", "rigid"]
RutModel = Literal["wronski_humphreys", "maclaurin"]
RUT_MODELS: tuple[str, ...] = ("wronski_humphreys", "maclaurin")
BrakedAxles = Literal["all", "rear", "front"]

TRACTION_MODELS: tuple[str, ...] = ("ashmore", "brixius", "wismer_luth")
#: Trail surface classes with published speed ceilings (``skidpc/data/surfaces.toml``).
Surface = Literal["forest_road", "skid_road", "skid_trail", "unprepared"]
SURFACES: tuple[str, ...] = ("forest_road", "skid_road", "skid_trail", "unprepared")
LOG_MODELS: tuple[str, ...] = ("whole_tree", "rigid")


class ModelOptions(StrictModel):
    """``[model]``: which published equations the analysis uses (C-1, C-4)."""

    traction: TractionModel | None = Field(
        None,
        description=(
            "traction equations of the tires (C-1; wheeled machines only): Ashmore's of "
            'SkidPC 2000, Brixius 1987 or Wismer and Luth 1974; absent: "ashmore"'
        ),
    )
    log: LogModel = Field(
        "whole_tree",
        description=(
            "log model (C-4): whole_tree, the arch and no-arch models of SkidPC 2000; rigid, "
            "a rigid log held at one point and resting on the ground at its far end"
        ),
    )

    rut: RutModel | None = Field(
        None,
        description=(
            "rut-depth model of a wheeled machine: Wronski and Humphreys 1994 of SkidPC "
            "2000, or Maclaurin 1990 (WES mobility number, multi-pass after Saarilahti); "
            'absent: "wronski_humphreys"'
        ),
    )

    @property
    def traction_model(self) -> str:
        """The traction model's name, ``"ashmore"`` when none is given."""
        return self.traction or rules.DEFAULT_TRACTION


class Brakes(StrictModel):
    """``[vehicle.brakes]`` (wheeled machines): the braking analysis (C-2) is enabled by
    ``operation.stopping_distance``."""

    braked: BrakedAxles = Field("all", description="the braked axles (the others roll)")
    adhesion: Annotated[float, Field(gt=0, le=1.2)] | None = Field(
        None,
        description=(
            "braking adhesion coefficient of a braked tire; absent: the soil's traction "
            "limit at full slip (mu0 of C-2) [-]"
        ),
    )
    brake_power: Annotated[float, Field(gt=0, le=5_000)] | None = quantity(
        "power", "power the brakes and retarder absorb continuously (brake-capacity speed)", None
    )


class BogieTracks(StrictModel):
    """``[vehicle.bogie_tracks]`` (forwarder, clambunk skidder): a track over each side's
    bogie, which then acts as one wheel with the track's footprint (C-5)."""

    width: Annotated[float, Field(gt=0, le=2_000)] = quantity("machine_length", "track width")
    contact_length: Annotated[float, Field(gt=0, le=2_000)] = quantity(
        "machine_length", "length of track on the ground under one bogie"
    )


class MaxLoad(StrictModel):
    """``[max_load]``: the search for the largest turn weight (C-3); the table's presence,
    even empty, turns it on."""

    max_slip: Annotated[
        float, Field(ge=rules.LOWEST_MAX_SLIP_TRACKED, le=rules.HIGHEST_MAX_SLIP)
    ] = Field(
        rules.DEFAULT_MAX_SLIP,
        description=(
            "largest acceptable slip, loaded and unloaded, a fraction; at least the lowest "
            "slip the model reports: 0.0911 with ashmore, 0.002 with brixius, wismer_luth "
            "and tracked machines [-]"
        ),
    )
    required_trips: Annotated[int, Field(ge=1, le=500)] | None = Field(
        None,
        description=(
            "round trips each segment must carry before the rut limit; needs "
            "max_rut_depth on every segment"
        ),
    )
    max_rear_front_ratio: Annotated[float, Field(gt=1, le=100)] | None = Field(
        None, description="largest rear over front axle load, loaded; wheeled only [-]"
    )
    max_front_axle_load: Annotated[float, Field(gt=0, le=500_000)] | None = quantity(
        "weight", "largest front axle load; wheeled only", None
    )
    max_rear_axle_load: Annotated[float, Field(gt=0, le=500_000)] | None = quantity(
        "weight", "largest rear axle (or bogie) load; wheeled only", None
    )


#: Fields of ``[max_load]`` a tracked machine does not take.
WHEELED_MAX_LOAD_FIELDS = ("max_rear_front_ratio", "max_front_axle_load", "max_rear_axle_load")
#: Fields of ``[operation]`` a tracked machine does not take (the braking analysis, C-2).
WHEELED_OPERATION_FIELDS = ("stopping_distance", "reaction_time")
