"""A scripted person's ground-truth state, and what it hears."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from sim_adapters.sim.body import ArmPose, Posture
from sim_adapters.sim.gait import Gait
from sim_adapters.sim.nav.diff_drive import wrap_angle
from sim_adapters.sim.scenario.schema import PersonSpec

if TYPE_CHECKING:
    from sim_adapters.sim.people.host import StepRunner


PERSON_RADIUS_M = 0.25
"""A person's footprint as a circle [m] (for planning, collisions, door clearance)."""
TURN_RATE_RADPS = 3.0
"""How fast people turn to face the robot [rad/s]."""
STILL_LINEAR_MPS = 0.02
STILL_ANGULAR_RADPS = 0.05


class ScriptError(RuntimeError):
    """A script cannot go on (e.g. swapping seats with someone who is not seated)."""


@dataclass(frozen=True, slots=True)
class LyingPlace:
    """Pelvis position and head direction on a piece of furniture, its surface height, and
    the free spot beside it a person walks to first (map frame [m, rad])."""

    x_m: float
    y_m: float
    theta_rad: float
    surface_m: float
    beside_xy: tuple[float, float]


@dataclass(slots=True)
class HeardSentence:
    """A sentence of the robot as one person heard it."""

    t_s: float
    text: str
    distance_m: float


@dataclass(slots=True)
class Person:
    """Ground-truth state of one scripted person."""

    spec: PersonSpec
    present: bool
    x_m: float = 0.0
    y_m: float = 0.0
    theta_rad: float = 0.0
    speed_mps: float = 0.0
    seat: str | None = None
    heard: list[HeardSentence] = field(default_factory=list)
    step_index: int = 0
    runner: StepRunner | None = None
    held: bool = False
    """True while another person's step moves this one (a seat swap); its own script waits."""
    finished: bool = False
    vx_mps: float = 0.0
    vy_mps: float = 0.0
    """Walking velocity (the social-force state) [m/s]; 0 when not walking."""
    lying: bool = False
    support_m: float | None = None
    """Height of what the person lies on [m] (None: the floor or an ordinary seat)."""
    stand_xy: tuple[float, float] | None = None
    """Where the person got onto their seat or bed from (they step back there to stand)."""
    arm: ArmPose = ArmPose.DOWN
    arm_until_s: float = math.inf
    """The gesture ends (the arm drops) at this time [s]."""
    gait: Gait = field(default_factory=Gait)

    @property
    def id(self) -> str:
        return self.spec.id

    @property
    def sitting(self) -> bool:
        return self.seat is not None

    @property
    def posture(self) -> Posture:
        if self.lying:
            return Posture.LYING
        return Posture.SITTING if self.seat is not None else Posture.STANDING

    @property
    def on_floor(self) -> bool:
        """Standing or walking (an obstacle to walkers), not seated or lying."""
        return self.seat is None and not self.lying

    def stand_up(self) -> None:
        self.seat = None
        self.lying = False
        self.support_m = None
        self.stand_xy = None

    def arm_at(self, t_s: float) -> ArmPose:
        """The arm pose at ``t_s`` (a timed gesture has ended after its duration)."""
        return self.arm if t_s < self.arm_until_s - 1e-9 else ArmPose.DOWN

    def face(self, x_m: float, y_m: float, dt_s: float) -> None:
        """Turn toward a point at :data:`TURN_RATE_RADPS` (a lying person stays as they lie)."""
        if self.lying:
            return
        want = math.atan2(y_m - self.y_m, x_m - self.x_m)
        err = wrap_angle(want - self.theta_rad)
        limit = TURN_RATE_RADPS * dt_s
        self.theta_rad = wrap_angle(self.theta_rad + max(-limit, min(limit, err)))


def new_person(spec: PersonSpec) -> Person:
    """A person at its scenario start (absent if it has none)."""
    if spec.start is None:
        return Person(spec, present=False)
    x, y, th = spec.start
    return Person(spec, present=True, x_m=x, y_m=y, theta_rad=th)
