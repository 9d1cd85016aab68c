"""The scenario's pydantic models and their rules; each field's unit is declared once.

A scenario is validated in the units it is written in (every range rule is unit-free:
signs, order, ratios), then converted once to the seed's US units with
:meth:`Scenario.to_us`. The field names are the contract of ``scenario-format.md``.
A numeric field with a unit is declared with :func:`quantity`, which writes the unit
kind into the JSON Schema (``x-unit``) and the ``[US | SI]`` suffix of its description;
:data:`FIELD_UNITS` is derived from those declarations.
"""

# No ``from __future__ import annotations`` in the model modules (schema, base,
# extensions): pydantic then reads each field's type as an object instead of evaluating a
# string, which every command pays for at start-up.

from collections.abc import Mapping
from typing import Annotated, Any, Literal, Self

from pydantic import BaseModel, Field, model_validator

from ..units import INPUT_UNITS
from . import rules
from .base import (
    UNIT_KEY,
    UPPER,
    Percent,
    StrictModel,
    _plain,
    quantity,
)
from .base import NonNegative as NonNegative  # re-exported
from .base import Positive as Positive  # re-exported
from .base import unit_suffix as unit_suffix  # re-exported
from .extensions import BogieTracks, Brakes, MaxLoad, ModelOptions, Surface
from .rules import (
    DEFAULT_MAX_SPEED,
    DEFAULT_MIN_SPEED,
    DEFAULT_SKID_RESISTANCE,
    DEFAULT_WORKPACE,
)

# Physical upper bounds (docs/scenario.md, "Upper bounds"): far above any logging machine
# or trail in either unit system; the number applies as written and, in an SI file, once
# more after conversion to US units (as every range does).
Weight = Annotated[float, Field(gt=0, le=500_000)]  # lb | kg
Load = Annotated[float, Field(ge=0, le=500_000)]  # lb | kg
Power = Annotated[float, Field(gt=0, le=5_000)]  # hp | kW
Size = Annotated[float, Field(gt=0, le=2_000)]  # in | cm
Height = Annotated[float, Field(ge=0, le=2_000)]  # in | cm
Offset = Annotated[float, Field(ge=-2_000, le=2_000)]  # in | cm
Speed = Annotated[float, Field(ge=0, le=200)]  # mph | km/h
GearSpeed = Annotated[float, Field(gt=0, le=200)]  # mph | km/h
SpeedCeiling = Annotated[float, Field(gt=0, le=200)]  # mph | km/h
TireSize = Annotated[str, Field(min_length=1, max_length=40)]
Inflation = Annotated[float, Field(gt=0, le=5_000)]  # psi | kPa
Distance = Annotated[float, Field(gt=0, le=100_000)]  # ft | m
LogLength = Annotated[float, Field(gt=0, le=500)]  # ft | m
PerSide = Annotated[int, Field(ge=0, le=20)]  # rollers or road wheels on one side
Coefficient = Annotated[float, Field(ge=0, le=10)]
#: Segments of one scenario.
MAX_SEGMENTS = 10_000

WHEELED_KINDS = ("rubber_tired_skidder", "forwarder", "clambunk_skidder")
TRACKED_KINDS = ("tracked_skidder",)
VEHICLE_KINDS = TRACKED_KINDS + WHEELED_KINDS
BOGIE_KINDS = ("forwarder", "clambunk_skidder")


# --------------------------------------------------------------------------- vehicle
class VehicleCommon(StrictModel):
    preset: str | None = Field(None, description="catalogue machine the fields override")
    weight: Weight = quantity("weight", "empty machine weight")
    engine_power: Power = quantity("power", "flywheel power")
    driveline_efficiency: Percent = quantity("percent", "percent of flywheel power delivered")
    cg_x: Offset = quantity(
        "machine_length", "centre of gravity behind the front axle / track front"
    )
    cg_height: Height = quantity("machine_length", "centre of gravity height")
    hitch_x: Offset = quantity("machine_length", "lead point / load centre position")
    hitch_height: Height = quantity("machine_length", "lead point height")
    min_speed: Speed | None = quantity(
        "speed", "lowest usable speed; absent or 0: 1.5 mph (2.414 km/h)", None
    )
    max_speed: Speed | None = quantity("speed", "speed cap; absent or 0: 18 mph (28.97 km/h)", None)

    @property
    def effective_min_speed(self) -> float:
        """min_speed with SkidPC's default, in US units (call on ``Scenario.to_us()``)."""
        return self.min_speed or DEFAULT_MIN_SPEED

    @property
    def effective_max_speed(self) -> float:
        """max_speed with SkidPC's default, in US units (call on ``Scenario.to_us()``)."""
        return self.max_speed or DEFAULT_MAX_SPEED


class Tires(StrictModel):
    size: TireSize | None = Field(
        None,
        description=(
            'tire size as makers print it, e.g. "23.1-26" or "710/45-26.5"; with its ply '
            "rating in the tire table (skidpc tires), the published rating at the "
            "inflation becomes the default of front_rated_load and rear_rated_load"
        ),
    )
    diameter: Size = quantity("machine_length", "overall tire diameter")
    width: Size = quantity("machine_length", "section width")
    rim_diameter: Size = quantity("machine_length", "rim diameter")
    ply_rating: Annotated[float, Field(gt=0, le=100)] = Field(description="ply rating [-]")
    front_inflation: Inflation = quantity("pressure", "front tire inflation pressure")
    rear_inflation: Inflation = quantity("pressure", "rear tire inflation pressure")
    # Part C (extensions.md): C-0 published ratings, C-1 the deflection of the tire
    front_rated_load: Weight | None = quantity(
        "weight", "published rated load of one front tire (C-0); absent: the seed's formula", None
    )
    rear_rated_load: Weight | None = quantity(
        "weight", "published rated load of one rear tire (C-0); absent: the seed's formula", None
    )
    deflection_ratio: Annotated[float, Field(gt=0, le=0.5)] | None = Field(
        None,
        description=(
            "tire deflection over section height, delta/h, for the brixius traction model "
            "and the footprint of bogie tracks (C-1, C-5); absent: 0.20 [-]"
        ),
    )

    @property
    def effective_deflection_ratio(self) -> float:
        """deflection_ratio with its default 0.20 (C-1)."""
        return (
            rules.DEFAULT_DEFLECTION_RATIO
            if self.deflection_ratio is None
            else self.deflection_ratio
        )

    @model_validator(mode="after")
    def _rim_inside_tire(self) -> Self:
        if not rules.rim_inside_tire(self.rim_diameter, self.diameter):
            rim, tire = self.rim_diameter, self.diameter
            raise ValueError(  # one line at each field (a leading "." is the table's path)
                f".rim_diameter = {rim:g}: must be smaller than the tire diameter ({tire:g})\n"
                f".diameter = {tire:g}: must be larger than the rim diameter ({rim:g})"
            )
        return self


class WheeledVehicle(VehicleCommon):
    wheelbase: Size = quantity("machine_length", "front axle to rear axle or bogie centre")
    ballast_per_front_wheel: Load = quantity("weight", "ballast per front wheel", 0.0)
    tires: Tires
    brakes: Brakes | None = Field(None, description="braking analysis settings (C-2)")


class RubberTiredSkidder(WheeledVehicle):
    kind: Literal["rubber_tired_skidder"]


#: ``front_bogie`` of a forwarder or clambunk skidder (D-5).
FRONT_BOGIE_DESCRIPTION = (
    "the front axle is a bogie of four tires, as on eight-wheel machines (D-5); "
    "absent or false: one axle of two tires, SkidPC 2000's model"
)


class Forwarder(WheeledVehicle):
    kind: Literal["forwarder"]
    bogie_tracks: BogieTracks | None = Field(None, description="tracks over the bogies (C-5)")
    front_bogie: bool | None = Field(None, description=FRONT_BOGIE_DESCRIPTION)


class ClambunkSkidder(WheeledVehicle):
    kind: Literal["clambunk_skidder"]
    bogie_tracks: BogieTracks | None = Field(None, description="tracks over the bogies (C-5)")
    front_bogie: bool | None = Field(None, description=FRONT_BOGIE_DESCRIPTION)


class Gear(StrictModel):
    speed: GearSpeed = quantity("speed", "gear speed")
    drawbar_pull: Weight = quantity("weight", "drawbar pull at that speed")


class TrackedSkidder(VehicleCommon):
    kind: Literal["tracked_skidder"]
    driveline_efficiency: Percent | None = quantity(  # type: ignore[assignment]
        "percent",
        "percent of flywheel power delivered; not used by the crawler "
        "model, whose drawbar-pull curve carries the power (B-11)",
        None,
    )
    track_length: Size = quantity("machine_length", "length of track on the ground")
    track_width: Size = quantity("machine_length", "track shoe width")
    grouser_height: Size = quantity("machine_length", "grouser height")
    shoe_area: Annotated[float, Field(gt=0, le=100_000)] = quantity(
        "area", "ground area of one shoe"
    )
    track_rollers: PerSide = Field(0, description="rollers per side (rigid)")
    road_wheels: PerSide = Field(0, description="road wheels per side (flexible)")
    road_wheel_diameter: Size | None = quantity(
        "machine_length", "track roller / road wheel diameter, needed for rut depth", None
    )
    track_type: Literal["rigid", "flexible"] = "rigid"
    min_clearance: Size = quantity("machine_length", "minimum ground clearance")
    powershift: bool = False
    compaction_resistance_factor: Annotated[float, Field(gt=0, le=10)] = 1.0
    gears: list[Gear] = Field(min_length=1, max_length=6, description="lowest gear first")

    @model_validator(mode="after")
    def _track_layout(self) -> Self:
        if not rules.rigid_track_ok(self.track_type, self.track_rollers):
            raise ValueError("a rigid track needs track_rollers >= 1")
        if not rules.flexible_track_ok(self.track_type, self.road_wheels):
            raise ValueError("a flexible track needs road_wheels >= 1")
        speeds = [g.speed for g in self.gears]
        pulls = [g.drawbar_pull for g in self.gears]
        if not rules.rising(speeds):
            raise ValueError(_out_of_order("speed", speeds, "rise"))
        if not rules.falling(pulls):
            raise ValueError(_out_of_order("drawbar_pull", pulls, "fall"))
        return self


def _out_of_order(name: str, values: list[float], way: str) -> str:
    """The lines of a gear order broken between neighbours: one at each gear of every
    pair out of order (a leading "." is the table's path), with the whole list."""
    what = "speeds" if name == "speed" else "drawbar pulls"
    rule = f"gear {what} must {way} from the lowest gear; got {values}"
    lines: dict[str, None] = {}
    for i in range(len(values) - 1):
        a, b = values[i], values[i + 1]
        if (b > a) if way == "rise" else (b < a):
            continue
        lines[f".gears[{i + 1}].{name} = {a:g}: {rule}"] = None
        lines[f".gears[{i + 2}].{name} = {b:g}: {rule}"] = None
    return "\n".join(lines)


Vehicle = Annotated[
    RubberTiredSkidder | Forwarder | ClambunkSkidder | TrackedSkidder, Field(discriminator="kind")
]

VEHICLE_MODELS: dict[str, type[VehicleCommon]] = {
    "rubber_tired_skidder": RubberTiredSkidder,
    "forwarder": Forwarder,
    "clambunk_skidder": ClambunkSkidder,
    "tracked_skidder": TrackedSkidder,
}

WHEELED_ONLY_FIELDS = frozenset({"wheelbase", "ballast_per_front_wheel", "tires", "brakes"})
#: Vehicle tables that only some kinds take (their own messages when refused).
VEHICLE_TABLES = ("tires", "gears", "brakes", "bogie_tracks")
TRACKED_ONLY_FIELDS = (
    frozenset(TrackedSkidder.model_fields) - frozenset(VehicleCommon.model_fields) - {"kind"}
)


# --------------------------------------------------------------------------- operation
class Operation(StrictModel):
    turn_weight: Load = quantity("weight", "weight of the logs of one turn")
    log_length: LogLength | None = quantity("trail_length", "tree/log length", None)
    butt_first: bool = True
    arch: bool = False
    skid_resistance: Coefficient = DEFAULT_SKID_RESISTANCE
    suspension: Literal["dragged", "full"] | None = Field(
        None, description='"dragged" or "full"; default "full" for a forwarder'
    )
    workpace: Annotated[float, Field(ge=0, le=100)] = quantity("percent", default=DEFAULT_WORKPACE)
    terminal_time: Annotated[float, Field(ge=0, le=1_440)] | None = quantity(
        "time",
        "minutes per turn not travelling; absent: a published figure for the machine kind "
        "(skidpc terminal-times)",
        None,
    )
    delay: Annotated[float, Field(ge=0, lt=100)] = quantity("percent", default=0.0)
    operating_cost: Annotated[float, Field(ge=0, le=100_000)] = quantity(
        "cost", "machine and operator cost"
    )
    weight_per_mbf: Weight | None = quantity(
        "weight", "log weight of 1000 board feet (at least one weight_per_* is required)", None
    )
    weight_per_ccf: Weight | None = quantity("weight", "log weight of 100 cubic feet", None)
    weight_per_m3: Weight | None = quantity(
        "weight", "log weight of one cubic metre; adds production per m3 and cost per m3", None
    )
    required_trips: Annotated[int, Field(ge=1, le=500)] | None = Field(
        None,
        description="round trips the trail must carry, 1 to 500; needs max_rut_depth on "
        "every segment; a segment whose rut limit comes first is warned about",
    )
    # Field realism: speed ceilings of the trail and the operator (every segment's default)
    surface: Surface | None = Field(
        None, description="trail surface of every segment without its own (speed ceilings)"
    )
    speed_limit_loaded: SpeedCeiling | None = quantity(
        "speed", "speed ceiling loaded on every segment without its own", None
    )
    speed_limit_unloaded: SpeedCeiling | None = quantity(
        "speed", "speed ceiling unloaded on every segment without its own", None
    )
    # Part C (extensions.md): C-2 braking (wheeled machines), C-4 the rigid log
    stopping_distance: Annotated[float, Field(gt=0, le=10_000)] | None = quantity(
        "trail_length",
        "distance within which the machine must stop; enables the braking analysis "
        "(C-2, wheeled machines)",
        None,
    )
    reaction_time: Annotated[float, Field(ge=0, le=60)] | None = quantity(
        "seconds", "driver's reaction time before braking (C-2); absent: 1.5 s", None
    )
    hold_distance: Annotated[float, Field(ge=0, le=500)] | None = quantity(
        "trail_length",
        "from the held end of the log to the hold point, rigid log model (C-4); absent: 0",
        None,
    )
    log_cg_distance: LogLength | None = quantity(
        "trail_length",
        "from the held end of the log to its centre of gravity, rigid log model (C-4); "
        "absent: 0.4 x log_length, x 1.5 top first",
        None,
    )

    @property
    def effective_reaction_time(self) -> float:
        """reaction_time with its default 1.5 s (C-2)."""
        return rules.DEFAULT_REACTION_TIME if self.reaction_time is None else self.reaction_time

    @property
    def effective_hold_distance(self) -> float:
        """hold_distance with its default 0 (C-4), in the scenario's units."""
        return rules.DEFAULT_HOLD_DISTANCE if self.hold_distance is None else self.hold_distance

    @property
    def effective_log_cg_distance(self) -> float | None:
        """log_cg_distance, or its default 0.4·l3·T8 (C-4) in the scenario's units; None
        without a log_length."""
        if self.log_cg_distance is not None:
            return self.log_cg_distance
        if self.log_length is None:
            return None
        return float(rules.default_log_cg_distance(self.log_length, self.butt_first))


class Segment(StrictModel):
    distance: Distance = quantity("trail_length", "slope distance")
    slope: Annotated[float, Field(ge=-100, le=100)] = quantity(
        "percent", "percent, + adverse in the loaded direction"
    )
    cone_index: Annotated[float, Field(gt=0, le=20_000)] = quantity("pressure", "rating cone index")
    soil: Literal["fine", "coarse"] = "fine"
    traffic: Literal["single", "multiple"] = "single"
    slash: Annotated[float, Field(ge=0, le=1_000)] = quantity("slash", "slash on the trail", 0.0)
    max_rut_depth: Size | None = quantity("machine_length", "largest acceptable rut", None)
    surface: Surface | None = Field(
        None, description="trail surface: its published speed ceilings apply (skidpc surfaces)"
    )
    speed_limit_loaded: SpeedCeiling | None = quantity(
        "speed", "speed ceiling loaded on this segment (overrides the surface's)", None
    )
    speed_limit_unloaded: SpeedCeiling | None = quantity(
        "speed", "speed ceiling unloaded on this segment (overrides the surface's)", None
    )


class Scenario(StrictModel):
    units: Literal["us", "si"] = "us"
    title: str = ""
    vehicle: Vehicle
    operation: Operation
    segment: list[Segment] = Field(min_length=1, max_length=MAX_SEGMENTS)
    model: ModelOptions | None = Field(None, description="the equations used (Part C)")
    max_load: MaxLoad | None = Field(
        None, description="the maximum-load search (C-3); present, even empty, turns it on"
    )

    # ---- derived, unit-free facts
    @property
    def kind(self) -> str:
        return self.vehicle.kind

    @property
    def is_tracked(self) -> bool:
        return self.vehicle.kind in TRACKED_KINDS

    @property
    def suspension(self) -> Literal["dragged", "full"]:
        if self.operation.suspension is not None:
            return self.operation.suspension
        return "full" if self.vehicle.kind == "forwarder" else "dragged"

    @property
    def uses_arch_model(self) -> bool:
        """Dragged logs on the arch model: forwarder/clambunk always (A-8), else ``arch``;
        never with the rigid log model (C-4)."""
        if self.suspension == "full" or self.log_model_name == "rigid":
            return False
        return self.vehicle.kind in BOGIE_KINDS or self.operation.arch

    @property
    def uses_rigid_log_model(self) -> bool:
        """Dragged logs on the rigid log model (C-4)."""
        return self.suspension == "dragged" and self.log_model_name == "rigid"

    @property
    def wants_rut(self) -> bool:
        return all(s.max_rut_depth is not None for s in self.segment)

    # ---- Part C (extensions.md)
    @property
    def traction_model(self) -> str:
        """``model.traction``, ``"ashmore"`` when absent (and for a tracked machine)."""
        return self.model.traction_model if self.model is not None else rules.DEFAULT_TRACTION

    @property
    def rut_model(self) -> str:
        """``model.rut``, ``"wronski_humphreys"`` when absent."""
        rut = self.model.rut if self.model is not None else None
        return rut or "wronski_humphreys"

    @property
    def log_model_name(self) -> str:
        """``model.log``: ``"whole_tree"`` (default) or ``"rigid"``."""
        return self.model.log if self.model is not None else rules.DEFAULT_LOG_MODEL

    @property
    def braking_enabled(self) -> bool:
        """The braking analysis runs (C-2): ``operation.stopping_distance`` is given."""
        return not self.is_tracked and self.operation.stopping_distance is not None

    @property
    def brakes(self) -> Brakes | None:
        """``vehicle.brakes`` with its defaults when absent; None for a tracked machine."""
        if not isinstance(self.vehicle, WheeledVehicle):
            return None
        return self.vehicle.brakes if self.vehicle.brakes is not None else Brakes()

    @property
    def bogie_tracks(self) -> BogieTracks | None:
        """``vehicle.bogie_tracks`` (C-5), None when absent or on another kind."""
        return getattr(self.vehicle, "bogie_tracks", None)

    @property
    def wants_max_load(self) -> bool:
        """The maximum-load search runs (C-3): the ``[max_load]`` table is present."""
        return self.max_load is not None

    @model_validator(mode="after")
    def _cross_checks(self) -> Self:
        problem = UPPER.first_problem(self)
        if problem is not None:
            raise ValueError(problem)
        return self

    # ---- units
    def to_us(self) -> "Scenario":
        """The same scenario with every number in the seed's US customary units.

        Raises :class:`ScenarioError` (with the field's path) if a value valid in the
        file's units is not once converted (e.g. an SI weight that overflows in lb).
        """
        if self.units == "us":
            return self
        new = UPPER.us_form(self)
        assert isinstance(new, Scenario)
        return new

    # ---- changes
    def replace(self, changes: Mapping[str, Any]) -> "Scenario":
        """A new, fully validated scenario with ``changes`` applied (same units as self).

        ``changes`` maps paths to values in this scenario's units: ``title``,
        ``operation.turn_weight``, ``vehicle.weight``, ``vehicle.tires.diameter``,
        ``vehicle.gears[2].speed`` (gears from 1), ``segment[2].cone_index`` (segments
        from 1, as in error messages), ``segment[*].cone_index`` (every segment). A value
        ``None`` removes the field (its default applies). NumPy scalars are taken as the
        equivalent Python values; an integral float is taken as an int for an int field.
        The new data goes through :func:`validate_scenario`, as a file does: a bad value
        raises :class:`ScenarioError` with the line a file with that value would give; an
        unknown path or an index out of range raises it naming the path.
        """
        new = UPPER.validate_scenario(UPPER.apply_changes(self, changes), "replace")
        assert isinstance(new, Scenario)
        return new

    def model_copy(self, *, update: Mapping[str, Any] | None = None, deep: bool = False) -> Self:
        """A copy; with ``update`` (top-level fields), validated as a file is.

        Prefer :meth:`replace`, which takes paths such as ``segment[2].cone_index``.
        """
        if not update:
            return super().model_copy(deep=deep)
        data = {**self.model_dump(exclude_none=True), **_plain(update)}
        new = UPPER.validate_scenario(data, "model_copy")
        assert isinstance(new, type(self))
        return new


SECTION_MODELS: dict[str, type[StrictModel]] = {
    "": Scenario,
    "tires": Tires,
    "brakes": Brakes,
    "bogie_tracks": BogieTracks,
    "gears": Gear,
    "operation": Operation,
    "segment": Segment,
    "model": ModelOptions,
    "max_load": MaxLoad,
}


def _unit_kinds() -> dict[tuple[str, str], str]:
    """(section, field) → unit kind, read from the :func:`quantity` declarations."""
    out: dict[tuple[str, str], str] = {}
    tables: list[tuple[str, type[BaseModel]]] = [
        ("vehicle", VehicleCommon),
        ("vehicle", WheeledVehicle),
        ("tires", Tires),
        ("brakes", Brakes),
        ("bogie_tracks", BogieTracks),
        ("vehicle", TrackedSkidder),
        ("gears", Gear),
        ("operation", Operation),
        ("segment", Segment),
        ("model", ModelOptions),
        ("max_load", MaxLoad),
    ]
    for section, model in tables:
        for name, info in model.model_fields.items():
            extra = info.json_schema_extra
            if isinstance(extra, dict) and isinstance(extra.get(UNIT_KEY), str):
                out.setdefault((section, name), str(extra[UNIT_KEY]))
    return out


#: Unit kind of every scenario field that has one, converted or not (``%``, ``min``,
#: ``$/hr`` included): (section, field) → a key of :data:`skidpc.units.UNIT_LABELS`.
FIELD_QUANTITIES: dict[tuple[str, str], str] = _unit_kinds()

#: Unit kind of every numeric scenario field converted between systems, (section, field)
#: → kind in :data:`skidpc.units.INPUT_UNITS` (for :func:`skidpc.units.input_to_us`).
FIELD_UNITS: dict[tuple[str, str], str] = {
    key: kind for key, kind in FIELD_QUANTITIES.items() if kind in INPUT_UNITS
}

#: What an absent optional field means, where the schema's default is None so that a
#: scenario without the field dumps as before (the properties ``effective_*`` and
#: ``Scenario.traction_model`` apply these): (section, field) → value, the same in US and
#: SI units. For templates and documentation.
IMPLIED_DEFAULTS: dict[tuple[str, str], Any] = {
    ("tires", "deflection_ratio"): rules.DEFAULT_DEFLECTION_RATIO,
    ("operation", "reaction_time"): rules.DEFAULT_REACTION_TIME,
    ("operation", "hold_distance"): rules.DEFAULT_HOLD_DISTANCE,
    ("model", "traction"): rules.DEFAULT_TRACTION,
    ("model", "rut"): "wronski_humphreys",
}
