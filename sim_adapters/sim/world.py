"""The simulated world: ground-truth state advanced in fixed physics steps.

One :meth:`SimWorld.step` (``dt_s``, 0.05 s by default) runs, in this order: the people's
scripts (at the step's start time); then, at its end time, the base (controller ->
differential drive -> collision check), the head, the pointing gesture, speech (finished
sentences are heard, questions answered, listens resolved), the referee, and a ground-truth
sample every ``truth_period_s``. Time is ``step count * dt_s``, so it never drifts. All
randomness comes from one :class:`numpy.random.SeedSequence` seeded with the trial's seed and
split per subsystem; nothing reads the wall clock.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from executive.events import DOOR, TRUTH, Event, EventSink, NullSink
from executive.port import CameraFrame, Capability, LaserScan
from sim_adapters.sim.arena import ArenaGeometry
from sim_adapters.sim.base_control import BaseController
from sim_adapters.sim.body import Body
from sim_adapters.sim.crowd import Crowd, footprints
from sim_adapters.sim.doors import DoorState
from sim_adapters.sim.gestures import Gestures
from sim_adapters.sim.head import HeadController
from sim_adapters.sim.house import House
from sim_adapters.sim.localisation import Localisation, LocalisationParams
from sim_adapters.sim.motion import RobotMotion
from sim_adapters.sim.nav.diff_drive import DiffDriveLimits, DiffDriveState, wrap_angle
from sim_adapters.sim.nav_host import WorldNavHost
from sim_adapters.sim.people import PERSON_RADIUS_M, Person, run_script
from sim_adapters.sim.people_host import WorldPeopleHost
from sim_adapters.sim.referee import SimReferee
from sim_adapters.sim.scenario.schema import Scenario
from sim_adapters.sim.sensors import Scheduled, SensorSchedule
from sim_adapters.sim.sensors.camera import CameraSensor
from sim_adapters.sim.sensors.laser import SimLaser
from sim_adapters.sim.speech import NoiseConfig, SpeechNoise
from sim_adapters.sim.speech_room import SpeechRoom, Voices


@dataclass(frozen=True, slots=True)
class WorldConfig:
    """Tunable constants of the simulation (SI units)."""

    dt_s: float = 0.05
    truth_period_s: float = 0.5
    grid_resolution_m: float = 0.05
    robot_inflation_margin_m: float = 0.05
    clearance_max_range_m: float = 10.0
    person_words_per_s: float = 2.5
    answer_delay_s: tuple[float, float] = (0.8, 1.2)
    addressed_half_angle_rad: float = math.radians(60.0)
    point_duration_s: float = 1.5
    contact_release_m: float = 0.03
    start_button_press_s: float = 2.0
    localisation: LocalisationParams = LocalisationParams()
    """The robot's localisation error (:mod:`.localisation`)."""
    lazy_sensor_idle_s: float | None = None
    """``None``: laser and camera capture at their rate all the time; a number: they capture
    only while read, idling after that long without a read [s] (trials use 1 s)."""

    def __post_init__(self) -> None:
        if not self.dt_s > 0:
            raise ValueError(f"dt_s must be positive, got {self.dt_s}")
        if self.truth_period_s < self.dt_s:
            raise ValueError("truth_period_s must be at least one step")


class SimWorld:
    """Ground truth of one trial, and the order things happen in a physics step.

    Its parts, one role each: :attr:`house` (doors, places, seats, the arena's geometry),
    :attr:`crowd` (the scripted people and their bodies), :attr:`motion` (the robot base's
    true state and its collisions), :attr:`head`, :attr:`speech` (sentences in the air),
    :attr:`gestures`, the sensors, and the two views the scripts and the base's navigation
    see the world through (:attr:`people_host`, :attr:`nav`).
    """

    def __init__(
        self,
        scenario: Scenario,
        seed: int = 0,
        *,
        config: WorldConfig | None = None,
        sink: EventSink | None = None,
    ) -> None:
        self.scenario = scenario
        self.seed = seed
        self.config = cfg = config if config is not None else WorldConfig()
        self.dt_s = cfg.dt_s
        self._step = 0
        per_s = round(1.0 / cfg.dt_s)
        self._per_s = per_s if abs(per_s * cfg.dt_s - 1.0) < 1e-12 else 0
        self._truth_every = max(1, round(cfg.truth_period_s / cfg.dt_s))
        self.sink: EventSink = sink if sink is not None else NullSink()
        self.referee: SimReferee | None = None
        if seed < 0:
            raise ValueError(f"seed must be >= 0, got {seed}")
        # One seed sequence, one child per subsystem (a new subsystem appends a child, so
        # existing streams stay as they are).
        seeds = np.random.SeedSequence(seed).spawn(6)
        noise_seed, answer_seed, body_seed, laser_seed, camera_seed, pose_seed = seeds

        spec = scenario.robot
        self.robot_radius_m = spec.radius_m
        self.capabilities = frozenset(spec.capabilities)
        self.house = House(
            scenario.arena,
            robot_radius_m=spec.radius_m,
            resolution_m=cfg.grid_resolution_m,
            robot_margin_m=cfg.robot_inflation_margin_m,
        )
        self.crowd = Crowd(scenario.people, np.random.default_rng(body_seed))
        limits = DiffDriveLimits(
            max_linear_mps=spec.max_linear_mps,
            max_angular_radps=spec.max_angular_radps,
            max_linear_accel_mps2=spec.max_linear_accel_mps2,
        )
        self.motion = RobotMotion(self, spec.start, spec.radius_m, limits, cfg.contact_release_m)
        self.localisation = Localisation(
            cfg.localisation, np.random.default_rng(pose_seed), cfg.dt_s
        )
        self.localisation.step(0.0, spec.start, 0.0, 0.0)
        self.head = HeadController(
            spec.head.max_pan_rad, spec.head.max_tilt_rad, spec.head.speed_radps
        )
        sp = scenario.speech
        mix = sp.error_mix
        noise = SpeechNoise(
            NoiseConfig(
                sp.error_rate, mix.similar_word, mix.dropped_words, mix.silence, sp.confidence_mean
            ),
            np.random.default_rng(noise_seed),
        )
        voices = Voices(
            spec.voice_wps, cfg.person_words_per_s, cfg.answer_delay_s, sp.earshot_m,
            cfg.addressed_half_angle_rad,
        )  # fmt: skip
        self.speech = SpeechRoom(self, voices, noise, np.random.default_rng(answer_seed))
        self.gestures = Gestures(self, cfg.point_duration_s)
        self.people_host = WorldPeopleHost(self)

        # Sensors (laser, camera) register here; see sim_adapters.sim.sensors.
        self.sensors = SensorSchedule(cfg.lazy_sensor_idle_s)
        self.laser: Scheduled[LaserScan] | None = None
        arena, doors = scenario.arena, self.house.doors
        if Capability.LASER in self.capabilities:
            laser = SimLaser(spec.laser, arena, doors, np.random.default_rng(laser_seed))
            self.laser = self.sensors.add(laser)
        self.camera: Scheduled[CameraFrame] | None = None
        if Capability.CAMERA in self.capabilities:
            self.camera = self.sensors.add(CameraSensor(spec.camera, arena, doors, camera_seed))
        self.nav = WorldNavHost(self)
        self.step_hooks: list[Callable[[], None]] = []
        """Called after each step's speech and gestures, before the referee (fault injection)."""

    # ================================================================== time
    @property
    def t_s(self) -> float:
        # step / rate is the double nearest to the decimal time when 1/dt is an integer.
        if self._per_s:
            return self._step / self._per_s
        return self._step * self.dt_s

    @property
    def step_count(self) -> int:
        return self._step

    def advance_to(self, t_s: float) -> None:
        """Step until the clock reads at least ``t_s`` (never backwards)."""
        target = math.ceil(t_s / self.dt_s - 1e-6)
        while self._step < target:
            self.step()

    def run_for(self, duration_s: float) -> None:
        self.advance_to(self.t_s + duration_s)

    def step(self) -> None:
        """One physics step of ``dt_s``."""
        if self._step == 0:
            self._sample_truth()
        dt = self.dt_s
        # People act at the start of the step (a script's ``wait_until 3`` acts at t = 3) ...
        host, doors = self.people_host, self.house.door_names
        for p in self.crowd.people:
            run_script(p, host, dt, doors)
        self.crowd.advance_gaits(dt)
        # ... then time advances and the robot moves over the step.
        self._step += 1
        before = self.motion.state
        self.motion.step(dt)
        after = self.motion.state
        self.localisation.step(
            self.t_s, (after.x_m, after.y_m, after.theta_rad),
            math.hypot(after.x_m - before.x_m, after.y_m - before.y_m),
            abs(wrap_angle(after.theta_rad - before.theta_rad)),
        )  # fmt: skip
        self.head.step(dt)
        self.gestures.step()
        self.speech.step()
        for hook in self.step_hooks:
            hook()
        if self.referee is not None:
            self.referee.on_step(self)
        if self.sensors.entries:
            self.sensors.step(self, self.t_s)
        if self._step % self._truth_every == 0:
            self._sample_truth()

    # ================================================================== events
    def attach(self, sink: EventSink) -> None:
        self.sink = sink

    def emit(self, kind: str, data: dict[str, Any]) -> None:
        self.sink.emit(Event(kind, self.t_s, data))

    def _sample_truth(self) -> None:
        r = self.robot
        people = {
            p.id: [round(p.x_m, 3), round(p.y_m, 3), round(p.theta_rad, 3)] if p.present else None
            for p in self.crowd.people
        }
        self.emit(
            TRUTH,
            {"robot": [round(r.x_m, 3), round(r.y_m, 3), round(r.theta_rad, 3)], "people": people},
        )

    # ================================================================== ground truth
    @property
    def robot(self) -> DiffDriveState:
        """The robot base's true state."""
        return self.motion.state

    @property
    def base(self) -> BaseController:
        return self.motion.base

    @property
    def collisions(self) -> list[tuple[float, str]]:
        """Every contact onset so far as ``(t_s, "kind:name")``."""
        return self.motion.collisions

    def robot_xyth(self) -> tuple[float, float, float]:
        r = self.motion.state
        return (r.x_m, r.y_m, r.theta_rad)

    def robot_speed(self) -> tuple[float, float]:
        r = self.motion.state
        return (r.v_mps, r.w_radps)

    def believed_xyth(self) -> tuple[float, float, float]:
        """The base pose as the robot believes it (its localisation, not the truth)."""
        return self.localisation.believed(self.robot_xyth())

    @property
    def people(self) -> list[Person]:
        return self.crowd.people

    def person(self, person_id: str) -> Person:
        return self.crowd.person(person_id)

    def present_people(self) -> list[Person]:
        return self.crowd.present()

    def bodies(self) -> list[Body]:
        """The present people's bodies now (ground truth for the sensors)."""
        return self.crowd.bodies(self.t_s)

    @property
    def doors(self) -> dict[str, DoorState]:
        return self.house.doors

    @property
    def geometry(self) -> ArenaGeometry:
        return self.house.geometry

    def door(self, name: str) -> DoorState:
        return self.house.doors[name]

    def closed_doors(self) -> list[str]:
        return self.house.closed_doors()

    def place_xyth(self, name: str) -> tuple[float, float, float]:
        return self.house.place_xyth(name)

    def set_door(self, name: str, is_open: bool, by: str = "") -> None:
        """Open or close a door: grids, collisions and plans follow; a DOOR event records it."""
        door = self.house.doors[name]
        if door.is_open == is_open:
            return
        door.is_open = is_open
        self.house.geometry.update_doors()
        for p in self.crowd.people:
            if p.runner is not None:
                p.runner.doors_changed()
        self.emit(DOOR, {"door": name, "open": is_open, "by": by or None})

    # ================================================================== signals
    def door_clearance_m(self) -> float:
        """Range straight ahead from the robot's front [m], ``inf`` beyond the sensor range."""
        r = self.robot
        xy, radii = footprints(self.crowd.present())
        rng = self.house.geometry.ray_range_m(
            r.x_m, r.y_m, r.theta_rad, self.config.clearance_max_range_m + self.robot_radius_m,
            xy, radii,
        )  # fmt: skip
        if math.isinf(rng):
            return math.inf
        return max(0.0, rng - self.robot_radius_m)

    def start_button_pressed(self) -> bool:
        return self.t_s >= self.config.start_button_press_s

    # ================================================================== description
    def describe(self) -> dict[str, Any]:
        """The scenario's description plus the simulator's own facts."""
        out = dict(self.scenario.describe())
        out["simulator"] = {
            "dt_s": self.dt_s,
            "seed": self.seed,
            "grid_resolution_m": self.config.grid_resolution_m,
            "robot_radius_m": self.robot_radius_m,
            "person_radius_m": PERSON_RADIUS_M,
            "robot_start": list(self.scenario.robot.start),
            "capabilities": sorted(c.value for c in self.capabilities),
            "earshot_m": self.speech.earshot_m,
        }
        return out
