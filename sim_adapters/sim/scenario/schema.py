"""The scenario file format as frozen pydantic models (YAML names, SI units).

Coordinates are in the map frame [m], headings [rad] counter-clockwise from +x. Field-local
rules (ranges, finite numbers, polygon shape, colour names) are checked here; references
between tables (a script naming a door...) are checked by :mod:`.checks` when a whole
:class:`Scenario` is validated. See ``docs/scenarios.md`` for the format.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    field_validator,
    model_validator,
)

from executive.port import Capability
from sim_adapters.sim.scenario.checks import check_scenario
from sim_adapters.sim.scenario.colours import HAIR_COLOURS, SKIN_COLOURS, check_colour
from sim_adapters.sim.scenario.garments import Cut, Sleeves, cut_of, sleeves_of
from sim_adapters.sim.scenario.laser_profiles import DEFAULT_PROFILE, PROFILE_FIELDS, with_profile
from sim_adapters.sim.scenario.shapes import box_polygon, cut_doors, polygon_area_m2
from sim_adapters.sim.scenario.steps import Step
from sim_adapters.sim.scenario.strict import Bool, Float, Int, short
from world_model.geometry import Pose2D
from world_model.places import (
    Door,
    Furniture,
    NamedLocation,
    Room,
    Seat,
    SemanticMap,
    Wall,
    point_in_polygon,
)

Point = tuple[Float, Float]
"""``[x, y]`` in the map frame [m]."""
PoseXYT = tuple[Float, Float, Float]
"""``[x, y, theta]``: position [m] and heading [rad]."""
Polygon = tuple[Point, ...]

Slug = Annotated[str, Field(pattern=r"^[a-z0-9][a-z0-9_-]*$")]
"""A name used as a reference: lower-case letters, digits, ``_`` and ``-``."""
Text = Annotated[str, Field(min_length=1)]

FurnitureKind = Literal[
    "sofa",
    "armchair",
    "chair",
    "table",
    "coffee_table",
    "shelf",
    "cabinet",
    "bed",
    "tv_stand",
    "counter",
    "plant",
    "other",
]
Role = Literal["host", "guest", "passive", "operator", "barman", "cab_driver", "referee"]
WalkingAid = Literal["none", "crutch", "walker", "wheelchair"]
Gender = Literal["female", "male", "other"]

DEFAULT_CAPABILITIES: tuple[Capability, ...] = tuple(
    c for c in Capability if c is not Capability.START_BUTTON
)
"""Robot parts when ``robot.capabilities`` is not given: all but the start button."""


class Spec(BaseModel):
    """Base of every scenario model: unknown keys rejected, immutable, finite numbers."""

    model_config = ConfigDict(
        extra="forbid", frozen=True, allow_inf_nan=False, validate_by_name=True
    )


def _polygon(value: Polygon) -> Polygon:
    if len(value) < 3:
        raise ValueError(f"a polygon needs at least 3 vertices, got {len(value)}")
    if abs(polygon_area_m2(value)) < 1e-6:
        raise ValueError("polygon has zero area (its vertices are collinear or repeated)")
    return value


PolygonField = Annotated[Polygon, AfterValidator(_polygon)]
"""A simple polygon, >= 3 vertices, non-zero area, either winding."""


# --------------------------------------------------------------------------- arena


class WallSpec(Spec):
    """A straight wall from ``from`` to ``to`` (centre line) [m]; doors on it are cut out."""

    from_: Point = Field(alias="from")
    to: Point
    thickness_m: Float = Field(default=0.12, gt=0, le=1.0)

    @model_validator(mode="after")
    def _not_a_point(self) -> WallSpec:
        if math.dist(self.from_, self.to) < 1e-6:
            raise ValueError("wall has zero length ('from' equals 'to')")
        return self


class LightingSpec(Spec):
    brightness: Float = Field(default=1.0, ge=0, le=2)
    """Relative brightness: 0 dark, 1 normal, 2 very bright."""
    colour_temperature_k: Float = Field(default=4000.0, ge=2000, le=10000)


class RoomSpec(Spec):
    name: Slug
    polygon: PolygonField
    lighting: LightingSpec = LightingSpec()


class DoorSpec(Spec):
    """A doorway from ``from`` to ``to`` on a wall, between ``rooms``; closed, it blocks."""

    name: Slug
    from_: Point = Field(alias="from")
    to: Point
    rooms: tuple[Slug, Slug]
    open: Bool = True

    @model_validator(mode="after")
    def _shape(self) -> DoorSpec:
        if math.dist(self.from_, self.to) < 0.3:
            raise ValueError("door is narrower than 0.3 m ('from' and 'to' too close)")
        if self.rooms[0] == self.rooms[1]:
            raise ValueError(f"door joins room {self.rooms[0]!r} to itself")
        return self

    @property
    def width_m(self) -> float:
        return math.dist(self.from_, self.to)


class FootprintSpec(Spec):
    """Either a box (``centre``, ``size = [width, depth]``, ``yaw_rad``) or a ``polygon``."""

    centre: Point | None = None
    size: tuple[Annotated[Float, Field(gt=0)], Annotated[Float, Field(gt=0)]] | None = None
    yaw_rad: Float = 0.0
    polygon: PolygonField | None = None

    @model_validator(mode="after")
    def _one_form(self) -> FootprintSpec:
        box = self.centre is not None or self.size is not None
        if self.polygon is not None and (box or self.yaw_rad != 0.0):
            raise ValueError("give either 'polygon' or 'centre' + 'size' (+ 'yaw_rad'), not both")
        if self.polygon is None and (self.centre is None or self.size is None):
            raise ValueError("needs 'polygon', or both 'centre' and 'size'")
        return self

    def as_polygon(self) -> Polygon:
        """The footprint's outline [m], whichever way it was given."""
        if self.polygon is not None:
            return self.polygon
        assert self.centre is not None and self.size is not None
        return box_polygon(self.centre, self.size, self.yaw_rad)


class SeatSpec(Spec):
    """A place to sit: where the seated person's hips are [m], and which way they face."""

    id: Slug
    at: Point
    facing_rad: Float


class FurnitureSpec(Spec):
    name: Slug
    kind: FurnitureKind
    room: Slug
    footprint: FootprintSpec
    height_m: Float = Field(gt=0, le=3.0)
    legs: Bool = False
    """True: stands on legs (a laser 30 cm above the floor sees 4 legs); false: solid."""
    seats: tuple[SeatSpec, ...] = ()

    def polygon(self) -> Polygon:
        """The footprint outline [m]."""
        return self.footprint.as_polygon()


class DrinkSpec(Spec):
    name: Text
    on: Slug
    at: Point


class DisplaySpec(Spec):
    """A picture or TV on a wall showing ``people_shown`` people (not real people)."""

    name: Slug
    kind: Literal["picture", "tv"]
    at: Point
    facing_rad: Float
    width_m: Float = Field(gt=0)
    height_m: Float = Field(gt=0)
    bottom_m: Float = Field(ge=0)
    people_shown: Int = Field(ge=0)


class LocationSpec(Spec):
    name: Slug
    pose: PoseXYT
    room: Slug | None = None


class ArenaSpec(Spec):
    walls: tuple[WallSpec, ...] = ()
    rooms: tuple[RoomSpec, ...] = Field(min_length=1)
    doors: tuple[DoorSpec, ...] = ()
    furniture: tuple[FurnitureSpec, ...] = ()
    drinks: tuple[DrinkSpec, ...] = ()
    displays: tuple[DisplaySpec, ...] = ()
    locations: tuple[LocationSpec, ...] = ()

    def room_at(self, x_m: float, y_m: float) -> str | None:
        """Name of the first room containing the point, or None."""
        return next((r.name for r in self.rooms if point_in_polygon(x_m, y_m, r.polygon)), None)

    def wall_segments(self) -> list[tuple[Point, Point, float]]:
        """Walls with every doorway cut out: ``(a, b, thickness_m)`` pieces [m]."""
        gaps = [(d.from_, d.to) for d in self.doors]
        return [
            (a, b, w.thickness_m)
            for w in self.walls
            for a, b in cut_doors(w.from_, w.to, w.thickness_m, gaps)
        ]


# --------------------------------------------------------------------------- robot


def _capability(value: Any) -> Capability:
    if isinstance(value, Capability):
        return value
    try:
        return Capability(value)
    except ValueError:
        valid = ", ".join(c.value for c in Capability)
        raise ValueError(f"unknown capability {short(value)} (valid: {valid})") from None


class HeadSpec(Spec):
    max_pan_rad: Float = Field(default=2.0, gt=0, le=math.pi)
    max_tilt_rad: Float = Field(default=0.6, gt=0, le=math.pi / 2)
    speed_radps: Float = Field(default=1.5, gt=0)


_LASER_DEFAULTS = PROFILE_FIELDS[DEFAULT_PROFILE]


class LaserSpec(Spec):
    """A planar laser scanner on the base. ``profile`` (:mod:`.laser_profiles`) sets every
    field not given here, and the scanner's artefacts; the defaults are the default profile's."""

    profile: Literal["hokuyo_768", "hokuyo_512", "generic_772"] = DEFAULT_PROFILE

    fov_deg: Float = Field(default=_LASER_DEFAULTS["fov_deg"], gt=0, le=360)
    resolution_deg: Float = Field(default=_LASER_DEFAULTS["resolution_deg"], gt=0, le=10)
    rate_hz: Float = Field(default=_LASER_DEFAULTS["rate_hz"], gt=0, le=100)
    range_min_m: Float = Field(default=_LASER_DEFAULTS["range_min_m"], ge=0)
    range_max_m: Float = Field(default=_LASER_DEFAULTS["range_max_m"], gt=0)
    height_m: Float = Field(default=0.30, gt=0, le=2.0)
    """Mounting height of the scan plane above the floor [m]."""
    mount_x_m: Float = Field(default=0.15)
    """Forward offset of the scanner from the base centre [m]."""
    range_sigma_m: Float = Field(default=_LASER_DEFAULTS["range_sigma_m"], ge=0, le=1.0)
    """Range noise: constant part of the Gaussian standard deviation [m]."""
    range_sigma_fraction: Float = Field(
        default=_LASER_DEFAULTS["range_sigma_fraction"], ge=0, le=0.2
    )
    """Range noise: part of the standard deviation proportional to the range [m per m]."""
    dropout_prob: Float = Field(default=_LASER_DEFAULTS["dropout_prob"], ge=0, le=1)
    """Probability that a beam returns nothing (reported as +inf, like a real driver)."""
    mixed_pixel_prob: Float = Field(default=_LASER_DEFAULTS["mixed_pixel_prob"], ge=0, le=1)
    """Probability that a beam whose footprint straddles a depth edge returns a range between
    the foreground and the background."""
    beam_divergence_deg: Float = Field(default=_LASER_DEFAULTS["beam_divergence_deg"], ge=0, le=10)
    """Full divergence angle of the beam [deg]; with the exit diameter it sets the footprint."""
    beam_exit_diameter_m: Float = Field(
        default=_LASER_DEFAULTS["beam_exit_diameter_m"], ge=0, le=0.1
    )
    """Diameter of the beam where it leaves the scanner [m]."""
    range_resolution_m: Float = Field(default=_LASER_DEFAULTS["range_resolution_m"], ge=0, le=0.1)
    """Ranges are reported in steps of this size (drivers report mm) [m]; 0: unquantised."""

    @model_validator(mode="before")
    @classmethod
    def _profile_fields(cls, data: Any) -> Any:
        return with_profile(data)

    @model_validator(mode="after")
    def _range_order(self) -> LaserSpec:
        if self.range_min_m >= self.range_max_m:
            raise ValueError(
                f"range_min_m ({self.range_min_m}) must be below range_max_m ({self.range_max_m})"
            )
        return self


class CameraSpec(Spec):
    """An RGB-D camera on the pan/tilt head (defaults: a typical structured-light sensor)."""

    width_px: Int = Field(default=320, ge=16, le=1920)
    height_px: Int = Field(default=240, ge=12, le=1080)
    hfov_deg: Float = Field(default=58.0, gt=10, lt=170)
    rate_hz: Float = Field(default=10.0, gt=0, le=60)
    height_m: Float = Field(default=1.25, gt=0, le=2.5)
    """Height of the optical centre above the floor at zero tilt [m]."""
    depth_min_m: Float = Field(default=0.4, ge=0)
    depth_max_m: Float = Field(default=6.0, gt=0)
    fx_px: Float | None = Field(default=None, gt=0)
    """Intrinsics [px]; all four or none (then square pixels from ``hfov_deg``, centred)."""
    fy_px: Float | None = Field(default=None, gt=0)
    cx_px: Float | None = None
    cy_px: Float | None = None
    depth_noise_per_m: Float = Field(default=1.5e-3, ge=0, le=0.1)
    """Depth noise standard deviation ``k z^2`` [m] at depth ``z`` [m] (structured light)."""
    depth_edge_holes_px: Int = Field(default=2, ge=0, le=10)
    """Depth readings missing this many pixels around depth discontinuities."""
    depth_hole_fraction: Float = Field(default=0.005, ge=0, le=0.5)
    """Fraction of pixels with no depth reading at random."""
    rgb_noise: Float = Field(default=2.0, ge=0, le=50)
    """Colour noise standard deviation in normal light [0..255 levels]; grows in the dark."""
    white_balance: Float = Field(default=0.6, ge=0, le=1)
    """Fraction of a light's colour cast the camera's white balance removes."""
    auto_exposure: Float = Field(default=0.5, ge=0, le=1)
    """Fraction of a room's brightness difference the camera's exposure removes."""
    keypoint_confidence: Float = Field(default=0.85, gt=0, le=1)
    """Pose detector: confidence of a clearly seen keypoint."""
    keypoint_min_confidence: Float = Field(default=0.1, ge=0, lt=1)
    """Pose detector: keypoints below this confidence are reported missing."""
    keypoint_noise_px: Float = Field(default=1.0, ge=0, le=20)
    """Pose detector: pixel noise of a keypoint on a 100 px tall person [px]."""
    spurious_rate: Float = Field(default=0.03, ge=0, le=1)
    """Pose detector: probability per frame of a spurious detection on clutter."""

    @model_validator(mode="after")
    def _consistent(self) -> CameraSpec:
        if self.depth_min_m >= self.depth_max_m:
            raise ValueError(
                f"depth_min_m ({self.depth_min_m}) must be below depth_max_m ({self.depth_max_m})"
            )
        given = [v is not None for v in (self.fx_px, self.fy_px, self.cx_px, self.cy_px)]
        if any(given) and not all(given):
            raise ValueError("give all of fx_px, fy_px, cx_px, cy_px or none of them")
        return self


class RobotSpec(Spec):
    start: PoseXYT
    radius_m: Float = Field(default=0.25, gt=0, le=1.0)
    max_linear_mps: Float = Field(default=0.6, gt=0)
    max_angular_radps: Float = Field(default=1.2, gt=0)
    max_linear_accel_mps2: Float = Field(default=0.8, gt=0)
    capabilities: tuple[Annotated[Capability, BeforeValidator(_capability)], ...] = (
        DEFAULT_CAPABILITIES
    )
    head: HeadSpec = HeadSpec()
    laser: LaserSpec = LaserSpec()
    camera: CameraSpec = CameraSpec()
    voice_wps: Float = Field(default=2.5, gt=0)
    """Speaking speed [words/s]: how long the robot's sentences take."""

    @field_validator("capabilities")
    @classmethod
    def _no_repeats(cls, value: tuple[Capability, ...]) -> tuple[Capability, ...]:
        seen: set[Capability] = set()
        for c in value:
            if c in seen:
                raise ValueError(f"capability {c.value!r} listed twice")
            seen.add(c)
        return value


# --------------------------------------------------------------------------- speech


class ErrorMixSpec(Spec):
    """Relative weights of the ways an utterance gets corrupted (normalised on use)."""

    similar_word: Float = Field(default=0.5, ge=0)
    dropped_words: Float = Field(default=0.3, ge=0)
    silence: Float = Field(default=0.2, ge=0)

    @model_validator(mode="after")
    def _not_all_zero(self) -> ErrorMixSpec:
        if self.similar_word + self.dropped_words + self.silence <= 0:
            raise ValueError("error_mix weights are all 0")
        return self

    def normalised(self) -> dict[str, float]:
        """``{kind: probability}`` summing to 1."""
        total = self.similar_word + self.dropped_words + self.silence
        return {
            "similar_word": self.similar_word / total,
            "dropped_words": self.dropped_words / total,
            "silence": self.silence / total,
        }


class SpeechSpec(Spec):
    earshot_m: Float = Field(default=4.0, gt=0)
    """People farther than this [m] neither hear the robot nor are heard by it."""
    error_rate: Float = Field(default=0.1, ge=0, le=1)
    """Probability that an utterance reaching the robot is corrupted."""
    error_mix: ErrorMixSpec = ErrorMixSpec()
    confidence_mean: Float = Field(default=0.8, ge=0, le=1)


# --------------------------------------------------------------------------- people


ClothingColour = Annotated[str, AfterValidator(check_colour)]
HairColour = Annotated[str, AfterValidator(lambda v: check_colour(v, HAIR_COLOURS))]
SkinColour = Annotated[str, AfterValidator(lambda v: check_colour(v, SKIN_COLOURS))]


class GarmentSpec(Spec):
    colour: ClothingColour
    type: Text
    """Free text such as ``t-shirt``, ``sweater``, ``jacket``, ``jeans``, ``skirt``."""


class UpperGarmentSpec(GarmentSpec):
    sleeves: Sleeves | None = None
    """``long`` or ``short`` (forearms bare); None: from the type's words (:mod:`.garments`)."""

    @property
    def sleeve_length(self) -> str:
        return self.sleeves if self.sleeves is not None else sleeves_of(self.type)


class LowerGarmentSpec(GarmentSpec):
    cut: Cut | None = None
    """``trousers``, ``shorts`` (shins bare), ``skirt`` (flared to the knees, shins bare) or
    ``long_skirt``; None: from the type's words (:mod:`.garments`)."""

    @property
    def drawn_cut(self) -> str:
        return self.cut if self.cut is not None else cut_of(self.type)


class ClothingSpec(Spec):
    upper: UpperGarmentSpec
    lower: LowerGarmentSpec
    shoes_colour: ClothingColour


class PersonSpec(Spec):
    id: Slug
    name: Text
    role: Role
    drink: Text | None = None
    interest: Text | None = None
    clothing: ClothingSpec
    height_m: Float = Field(ge=1.0, le=2.2)
    age_range: tuple[Annotated[Int, Field(ge=0, le=120)], Annotated[Int, Field(ge=0, le=120)]]
    hair_colour: HairColour
    glasses: Bool = False
    walking_aid: WalkingAid = "none"
    gender: Gender | None = None
    skin_colour: SkinColour = "medium"
    shoulder_width_m: Float | None = Field(default=None, ge=0.25, le=0.7)
    """Shoulder (biacromial) width [m]; None: 0.25 x height."""
    leg_radius_m: Float | None = Field(default=None, ge=0.03, le=0.12)
    """Shin radius [m] (what a laser sees of a leg); None: 0.06."""
    start: PoseXYT | None
    """Where the person stands at t = 0, or ``None``: not in the arena until ``arrive``."""
    answers: dict[Slug, Text] = {}
    """Question topic (``name``, ``drink``, ``interest``...) -> answer replacing the default."""
    answers_questions: bool = True
    """False: the person never answers the robot's questions (a guest who does not reply)."""
    script: tuple[Step, ...] = ()

    @field_validator("age_range")
    @classmethod
    def _ordered(cls, value: tuple[int, int]) -> tuple[int, int]:
        if value[0] > value[1]:
            raise ValueError(f"age_range [{value[0]}, {value[1]}] is not [low, high]")
        return value


# --------------------------------------------------------------------------- top level


def _year_as_text(value: Any) -> Any:
    return str(value) if isinstance(value, int) and not isinstance(value, bool) else value


class TrialSpec(Spec):
    """Overrides of the task defaults for trials run on this scenario."""

    rules: Annotated[Text | None, BeforeValidator(_year_as_text)] = None
    """Rulebook version, e.g. ``"2025"`` (a bare number is read as text)."""
    time_limit_s: Float | None = Field(default=None, gt=0)
    params: dict[Slug, Any] = {}
    """Task parameters for trials on this scenario (what the team tells the robot; the
    task's model validates them, ``--param`` overrides them)."""
    randomise: Bool | None = None
    """False: trials of a task with a vocabulary run this scenario as written (the seed
    drives only the noise); None / true: the seed draws people, seats, lighting, noise."""


class Scenario(Spec):
    """A whole scenario; validating one also checks every cross-reference."""

    name: Text
    description: str = ""
    arena: ArenaSpec
    robot: RobotSpec
    speech: SpeechSpec = SpeechSpec()
    people: tuple[PersonSpec, ...] = ()
    trial: TrialSpec | None = None

    @model_validator(mode="after")
    def _cross_references(self) -> Scenario:
        check_scenario(self)
        return self

    # look-ups -------------------------------------------------------------------
    def person(self, person_id: str) -> PersonSpec:
        for p in self.people:
            if p.id == person_id:
                return p
        known = ", ".join(p.id for p in self.people) or "none"
        raise KeyError(f"no person {person_id!r} (known: {known})")

    def location_pose(self, name: str) -> Pose2D:
        for loc in self.arena.locations:
            if loc.name == name:
                return Pose2D(*loc.pose)
        known = ", ".join(loc.name for loc in self.arena.locations) or "none"
        raise KeyError(f"no location {name!r} (known: {known})")

    # views ----------------------------------------------------------------------
    def semantic_map(self) -> SemanticMap:
        """The arena as prior knowledge: rooms, furniture with seats, doors, locations, walls
        (doorways cut out; whether a door is open is not prior knowledge)."""
        arena = self.arena
        return SemanticMap(
            rooms=[Room(r.name, r.polygon) for r in arena.rooms],
            furniture=[
                Furniture(
                    f.name,
                    f.kind,
                    f.polygon(),
                    f.height_m,
                    tuple(Seat(s.id, f.name, Pose2D(*s.at, s.facing_rad)) for s in f.seats),
                    f.room,
                )
                for f in arena.furniture
            ],
            doors=[Door(d.name, d.from_, d.to, d.rooms) for d in arena.doors],
            locations=[
                NamedLocation(loc.name, Pose2D(*loc.pose), loc.room or arena.room_at(*loc.pose[:2]))
                for loc in arena.locations
            ],
            walls=[Wall(a, b, t) for a, b, t in arena.wall_segments()],
        )

    def describe(self) -> dict[str, Any]:
        """JSON-serialisable arena description for the trace and the report."""
        arena = self.arena
        walls = [[a[0], a[1], b[0], b[1]] for a, b, _ in arena.wall_segments()]
        polygons = [r.polygon for r in arena.rooms] + [f.polygon() for f in arena.furniture]
        xs = [x for poly in polygons for x, _ in poly] + [c for w in walls for c in w[0::2]]
        ys = [y for poly in polygons for _, y in poly] + [c for w in walls for c in w[1::2]]
        return {
            "name": self.name,
            "bounds_m": [min(xs), min(ys), max(xs), max(ys)],
            "walls": walls,
            "rooms": [
                {"name": r.name, "polygon": [list(p) for p in r.polygon]} for r in arena.rooms
            ],
            "furniture": [
                {"name": f.name, "kind": f.kind, "polygon": [list(p) for p in f.polygon()]}
                for f in arena.furniture
            ],
            "doors": [
                {"name": d.name, "a": list(d.from_), "b": list(d.to), "open": d.open}
                for d in arena.doors
            ],
            "locations": [
                {"name": loc.name, "x": loc.pose[0], "y": loc.pose[1], "theta": loc.pose[2]}
                for loc in arena.locations
            ],
            "people": [{"id": p.id, "name": p.name, "role": p.role} for p in self.people],
        }
