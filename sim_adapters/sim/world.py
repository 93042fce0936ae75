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
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from executive.events import COLLISION, DOOR, TRUTH, Event, EventSink, NullSink
from executive.port import ActionHandle, CameraFrame, Capability, LaserScan, Utterance
from sim_adapters.sim.arena import ArenaGeometry
from sim_adapters.sim.base_control import BaseController
from sim_adapters.sim.body import Body, BodyParams, BodyState, body_params
from sim_adapters.sim.doors import DoorState
from sim_adapters.sim.gait import advance as advance_gait
from sim_adapters.sim.gait import sway_m, sway_phases
from sim_adapters.sim.head import HeadController
from sim_adapters.sim.nav.collision import Contact
from sim_adapters.sim.nav.diff_drive import DiffDriveLimits, DiffDriveState, wrap_angle
from sim_adapters.sim.nav.diff_drive import step as drive_step
from sim_adapters.sim.nav.planner import PlanResult
from sim_adapters.sim.people import (
    LIE_BESIDE_M,
    PERSON_RADIUS_M,
    SOCIAL,
    STILL_LINEAR_MPS,
    HeardSentence,
    LyingPlace,
    Person,
    new_person,
    run_script,
)
from sim_adapters.sim.referee import SimReferee
from sim_adapters.sim.scenario.schema import Scenario
from sim_adapters.sim.sensors import Scheduled, SensorSchedule
from sim_adapters.sim.sensors.camera import CameraSensor
from sim_adapters.sim.sensors.laser import SimLaser
from sim_adapters.sim.social_force import Agent
from sim_adapters.sim.speech import (
    ROBOT,
    NoiseConfig,
    SpeechBus,
    SpeechNoise,
    Spoken,
    answer_sentence,
    question_topic,
    speech_duration_s,
)

NOT_SIMULATED: frozenset[Capability] = frozenset()
"""Parts this simulator does not provide yet; they are never declared."""
LYING_SURFACE_M = {"sofa": 0.42, "bed": 0.50}
"""Height of the lying surface of a sofa or bed [m] (at most the piece's height)."""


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
    lazy_sensor_idle_s: float | None = None
    """``None``: laser and camera capture at their rate all the time; a number: they capture
    only while read, idling after that long without a read [s] (trials use 1 s)."""

    def __post_init__(self) -> None:
        if not self.dt_s > 0:
            raise ValueError(f"dt_s must be positive, got {self.dt_s}")
        if self.truth_period_s < self.dt_s:
            raise ValueError("truth_period_s must be at least one step")


@dataclass(slots=True)
class _Listen:
    handle: ActionHandle[Utterance]
    start_s: float
    deadline_s: float


@dataclass(slots=True)
class _Pointing:
    handle: ActionHandle[None]
    x_m: float
    y_m: float
    z_m: float
    done_s: float


class SimWorld:
    """Ground truth of one trial: robot, doors, people, speech in the air, the referee."""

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
        seeds = np.random.SeedSequence(seed).spawn(5)
        noise_seed, answer_seed, body_seed, laser_seed, camera_seed = seeds
        self._answer_rng = np.random.default_rng(answer_seed)

        # Robot.
        spec = scenario.robot
        self.robot_radius_m = spec.radius_m
        self.limits = DiffDriveLimits(
            max_linear_mps=spec.max_linear_mps,
            max_angular_radps=spec.max_angular_radps,
            max_linear_accel_mps2=spec.max_linear_accel_mps2,
        )
        self.robot = DiffDriveState(*spec.start)
        self.capabilities = frozenset(spec.capabilities) - NOT_SIMULATED
        self.base = BaseController(self.limits)
        self.head = HeadController(
            spec.head.max_pan_rad, spec.head.max_tilt_rad, spec.head.speed_radps
        )
        self.voice_wps = spec.voice_wps
        self._touching: set[tuple[str, str]] = set()
        self.collisions: list[tuple[float, str]] = []
        """Every contact onset so far as ``(t_s, "kind:name")``."""

        # Arena.
        arena = scenario.arena
        self.doors: dict[str, DoorState] = {
            d.name: DoorState(d.name, *d.from_, *d.to, d.open, d.rooms) for d in arena.doors
        }
        self.geometry = ArenaGeometry(
            arena,
            self.doors,
            robot_radius_m=spec.radius_m,
            person_radius_m=PERSON_RADIUS_M,
            resolution_m=cfg.grid_resolution_m,
            robot_margin_m=cfg.robot_inflation_margin_m,
        )
        self._locations = {loc.name: loc.pose for loc in arena.locations}
        self._seats = {
            s.id: (s.at[0], s.at[1], s.facing_rad) for f in arena.furniture for s in f.seats
        }
        self._door_names = tuple(self.doors)

        # People.
        self.people = [new_person(p) for p in scenario.people]
        self._people_by_id = {p.id: p for p in self.people}
        self._body_params: dict[str, BodyParams] = {p.id: body_params(p.spec) for p in self.people}
        body_rng = np.random.default_rng(body_seed)
        self._sway_phases = {p.id: sway_phases(body_rng) for p in self.people}
        self._furniture = {f.name: f for f in arena.furniture}

        # Speech.
        sp = scenario.speech
        mix = sp.error_mix
        self.noise = SpeechNoise(
            NoiseConfig(
                sp.error_rate, mix.similar_word, mix.dropped_words, mix.silence, sp.confidence_mean
            ),
            np.random.default_rng(noise_seed),
        )
        self._earshot_m = sp.earshot_m
        self.bus = SpeechBus()
        self._robot_speech: tuple[Spoken, ActionHandle[None]] | None = None
        self._listens: list[_Listen] = []
        self.robot_sentences: list[tuple[float, str]] = []
        """Every sentence the robot finished, ``(t_s, text)``."""

        # Sensors (laser, camera) register here; see sim_adapters.sim.sensors.
        self.sensors = SensorSchedule(cfg.lazy_sensor_idle_s)
        self.laser: Scheduled[LaserScan] | None = None
        if Capability.LASER in self.capabilities:
            laser = SimLaser(spec.laser, arena, self.doors, np.random.default_rng(laser_seed))
            self.laser = self.sensors.add(laser)
        self.camera: Scheduled[CameraFrame] | None = None
        if Capability.CAMERA in self.capabilities:
            camera = CameraSensor(spec.camera, arena, self.doors, camera_seed)
            self.camera = self.sensors.add(camera)

        # Gestures.
        self._pointing: _Pointing | None = None
        self._last_point: tuple[float, float, float] | None = None
        self.pointed: list[tuple[float, float, float, float]] = []
        """Every finished pointing gesture, ``(t_s, x_m, y_m, z_m)``."""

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
        for p in self.people:
            run_script(p, self, dt, self._door_names)
        for p in self.people:
            if p.present:
                pr = self._body_params[p.id]
                advance_gait(p.gait, p.x_m, p.y_m, p.theta_rad, dt, pr.height_m, pr.aid)
        # ... then time advances and the robot moves over the step.
        self._step += 1
        self._move_robot(dt)
        self.head.step(dt)
        self._step_pointing()
        self._step_speech()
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
            for p in self.people
        }
        self.emit(
            TRUTH,
            {"robot": [round(r.x_m, 3), round(r.y_m, 3), round(r.theta_rad, 3)], "people": people},
        )

    # ================================================================== truth views
    def robot_xyth(self) -> tuple[float, float, float]:
        r = self.robot
        return (r.x_m, r.y_m, r.theta_rad)

    def robot_speed(self) -> tuple[float, float]:
        return (self.robot.v_mps, self.robot.w_radps)

    def person(self, person_id: str) -> Person:
        return self._people_by_id[person_id]

    def present_people(self) -> list[Person]:
        return [p for p in self.people if p.present]

    def bodies(self) -> list[Body]:
        """The present people's bodies now (ground truth for the sensors)."""
        t = self.t_s
        out = []
        for p in self.people:
            if not p.present:
                continue
            pr = self._body_params[p.id]
            posture = p.posture
            g = p.gait
            state = BodyState(
                p.x_m, p.y_m, p.theta_rad, posture, p.arm_at(t), g.phase_rad, g.stride_m,
                sway_m(t, self._sway_phases[p.id], posture, g.stride_m, pr.height_m), t,
                g.dir_rad, p.support_m,
            )  # fmt: skip
            out.append(Body(p.id, pr, state))
        return out

    @property
    def earshot_m(self) -> float:
        return self._earshot_m

    # ================================================================== places (PeopleHost)
    def place_xyth(self, name: str) -> tuple[float, float, float]:
        try:
            return self._locations[name]
        except KeyError:
            known = ", ".join(sorted(self._locations)) or "none"
            raise KeyError(f"no location {name!r} (known: {known})") from None

    def seat_xyth(self, seat_id: str) -> tuple[float, float, float]:
        return self._seats[seat_id]

    def seat_ids(self) -> Sequence[str]:
        return tuple(self._seats)

    def taken_seats(self) -> set[str]:
        return {p.seat for p in self.people if p.present and p.seat is not None}

    def door(self, name: str) -> DoorState:
        return self.doors[name]

    def closed_doors(self) -> list[str]:
        return self.geometry.closed_doors()

    def set_door(self, name: str, is_open: bool, by: str = "") -> None:
        """Open or close a door: grids, collisions and plans follow; a DOOR event records it."""
        door = self.doors[name]
        if door.is_open == is_open:
            return
        door.is_open = is_open
        self.geometry.update_doors()
        self.base.doors_changed()
        for p in self.people:
            if p.runner is not None:
                p.runner.doors_changed()
        self.emit(DOOR, {"door": name, "open": is_open, "by": by or None})

    def door_obstructed(self, name: str) -> bool:
        door = self.doors[name]
        r = self.robot
        if door.distance_m(r.x_m, r.y_m) < self.robot_radius_m:
            return True
        return any(
            p.present and door.distance_m(p.x_m, p.y_m) < PERSON_RADIUS_M for p in self.people
        )

    def plan_walk(
        self,
        start_xy: tuple[float, float],
        goal_xy: tuple[float, float],
        around_robot: bool,
        around_people: Sequence[tuple[float, float]] = (),
    ) -> np.ndarray | None:
        rows = [[x, y, PERSON_RADIUS_M + 0.05] for x, y in around_people]
        if around_robot:
            r = self.robot
            rows.append([r.x_m, r.y_m, self.robot_radius_m + 0.05])
        obstacles = np.array(rows, dtype=np.float64) if rows else None
        return self.geometry.plan_person(start_xy, goal_xy, obstacles=obstacles)

    def robot_blocks(self, x_m: float, y_m: float) -> bool:
        r = self.robot
        reach = PERSON_RADIUS_M + self.robot_radius_m + 0.02
        dx, dy = x_m - r.x_m, y_m - r.y_m
        return dx * dx + dy * dy < reach * reach

    def last_point_at(self) -> tuple[float, float, float] | None:
        return self._last_point

    def walk_agents(self, person_id: str, x_m: float, y_m: float) -> list[Agent]:
        reach = SOCIAL.range_m
        out = [
            Agent(q.x_m, q.y_m, q.vx_mps, q.vy_mps, PERSON_RADIUS_M)
            for q in self.people
            if q.present
            and q.on_floor
            and q.id != person_id
            and abs(q.x_m - x_m) <= reach
            and abs(q.y_m - y_m) <= reach
        ]
        r = self.robot
        moving = abs(r.v_mps) > STILL_LINEAR_MPS
        if moving and abs(r.x_m - x_m) <= reach and abs(r.y_m - y_m) <= reach:
            c, s = math.cos(r.theta_rad), math.sin(r.theta_rad)
            out.append(
                Agent(r.x_m, r.y_m, r.v_mps * c, r.v_mps * s, self.robot_radius_m, person=False)
            )
        return out

    def wall_push(self, x_m: float, y_m: float) -> tuple[float, float, float]:
        g = self.geometry
        h = g.resolution_m
        d = g.clearance_m(x_m, y_m)
        gx = g.clearance_m(x_m + h, y_m) - g.clearance_m(x_m - h, y_m)
        gy = g.clearance_m(x_m, y_m + h) - g.clearance_m(x_m, y_m - h)
        n = math.hypot(gx, gy)
        if n < 1e-12:
            return d, 0.0, 0.0
        return d, gx / n, gy / n

    def walkable(self, x_m: float, y_m: float) -> bool:
        return self.geometry.people_grid.is_free(x_m, y_m)

    def lying_place(self, furniture: str, near_xy: tuple[float, float]) -> LyingPlace:
        """Lie along the long axis of the piece's footprint, head toward the axis' + end."""
        f = self._furniture[furniture]
        if f.kind not in LYING_SURFACE_M:
            raise ValueError(f"cannot lie on {furniture!r}: a {f.kind} (only sofas and beds)")
        pts = np.asarray(f.polygon(), dtype=np.float64)
        centre = pts.mean(axis=0)
        cov = np.cov((pts - centre).T)
        _, vecs = np.linalg.eigh(cov)
        axis = vecs[:, 1]  # long axis
        side = np.array([-axis[1], axis[0]])
        half_depth = float(np.max(np.abs((pts - centre) @ side)))
        surface = min(LYING_SURFACE_M[f.kind], f.height_m)
        beside = [centre + s * (half_depth + LIE_BESIDE_M) * side for s in (1.0, -1.0)]
        free = [b for b in beside if self.walkable(float(b[0]), float(b[1]))] or beside
        near = np.asarray(near_xy, dtype=np.float64)
        best = min(free, key=lambda b: float(np.hypot(*(b - near))))
        return LyingPlace(
            float(centre[0]), float(centre[1]), math.atan2(axis[1], axis[0]), surface,
            (float(best[0]), float(best[1])),
        )  # fmt: skip

    # ================================================================== navigation (NavHost)
    def plan_robot(
        self,
        start_xy: tuple[float, float],
        goal_xy: tuple[float, float],
        tolerance_m: float,
        around_people: bool,
    ) -> PlanResult:
        people = None
        if around_people:
            people = np.array(
                [[p.x_m, p.y_m, PERSON_RADIUS_M] for p in self.people if p.present],
                dtype=np.float64,
            ).reshape(-1, 3)
        return self.geometry.plan_robot(start_xy, goal_xy, tolerance_m, people)

    def person_blocking(self, points_xy: np.ndarray) -> str | None:
        r = self.robot
        reach = PERSON_RADIUS_M + self.robot_radius_m + 0.05
        horizon = reach + 1.5
        for p in self.people:
            if not p.present or abs(p.x_m - r.x_m) > horizon or abs(p.y_m - r.y_m) > horizon:
                continue
            d2 = (points_xy[:, 0] - p.x_m) ** 2 + (points_xy[:, 1] - p.y_m) ** 2
            if float(d2.min()) < reach * reach:
                return f"person {p.id}"
        return None

    def grid_blocked(self, points_xy: np.ndarray) -> bool:
        return self.geometry.robot_grid_blocked(points_xy)

    # ================================================================== the base
    def _move_robot(self, dt: float) -> None:
        s = self.robot
        v_cmd, w_cmd = self.base.command(self)
        if v_cmd == 0.0 and w_cmd == 0.0 and s.v_mps == 0.0 and s.w_radps == 0.0:
            if self._touching:
                self._release_contacts(s.x_m, s.y_m)
            return
        new = drive_step(s, v_cmd, w_cmd, dt, self.limits)
        if new.x_m != s.x_m or new.y_m != s.y_m:
            contacts = self._contacts_at(new.x_m, new.y_m, self.robot_radius_m)
            if contacts:
                # Refuse the translation that would penetrate; the turn is harmless (round robot).
                new = DiffDriveState(s.x_m, s.y_m, new.theta_rad, 0.0, new.w_radps)
                self._touch(contacts)
            elif self._touching:
                self._release_contacts(new.x_m, new.y_m)
        self.robot = new

    def _contacts_at(self, x_m: float, y_m: float, radius_m: float) -> list[Contact]:
        """Shapes a robot circle at (x, y) penetrates; cheap when nothing is near."""
        near_static = (
            self.geometry.clearance_m(x_m, y_m) <= radius_m + 2.0 * self.config.grid_resolution_m
        )
        reach = radius_m + PERSON_RADIUS_M + 0.05
        near = [
            p
            for p in self.people
            if p.present and abs(p.x_m - x_m) < reach and abs(p.y_m - y_m) < reach
        ]
        if not near_static and not near:
            return []
        if near:
            xy = np.array([[p.x_m, p.y_m] for p in near], dtype=np.float64)
            radii = np.full(len(near), PERSON_RADIUS_M)
            return self.geometry.collision.contacts(
                x_m, y_m, radius_m, xy, radii, [p.id for p in near]
            )
        return self.geometry.collision.contacts(x_m, y_m, radius_m)

    def _touch(self, contacts: list[Contact]) -> None:
        for c in contacts:
            key = (c.kind, c.name)
            if key in self._touching:
                continue
            self._touching.add(key)
            what = f"{c.kind}:{c.name}"
            self.collisions.append((self.t_s, what))
            self.emit(COLLISION, {"with": what, "kind": c.kind, "name": c.name,
                                  "x_m": round(c.x_m, 3), "y_m": round(c.y_m, 3)})  # fmt: skip
            if self.referee is not None:
                self.referee.on_collision(self, what)

    def _release_contacts(self, x_m: float, y_m: float) -> None:
        """Forget contacts the robot has moved clear of (by the release margin)."""
        still = self._contacts_at(x_m, y_m, self.robot_radius_m + self.config.contact_release_m)
        keys = {(c.kind, c.name) for c in still}
        self._touching &= keys

    def door_clearance_m(self) -> float:
        """Range straight ahead from the robot's front [m], ``inf`` beyond the sensor range."""
        r = self.robot
        present = [p for p in self.people if p.present]
        xy = np.array([[p.x_m, p.y_m] for p in present], dtype=np.float64).reshape(-1, 2)
        radii = np.full(len(present), PERSON_RADIUS_M)
        rng = self.geometry.ray_range_m(
            r.x_m, r.y_m, r.theta_rad, self.config.clearance_max_range_m + self.robot_radius_m,
            xy, radii,
        )  # fmt: skip
        if math.isinf(rng):
            return math.inf
        return max(0.0, rng - self.robot_radius_m)

    def start_button_pressed(self) -> bool:
        return self.t_s >= self.config.start_button_press_s

    # ================================================================== gestures
    def point_at(self, x_m: float, y_m: float, z_m: float) -> ActionHandle[None]:
        if self._pointing is not None:
            self._pointing.handle.fail("preempted by a new pointing gesture")
        # The hook runs only on cancel, after ``pointing`` below is bound (closures bind late).
        handle: ActionHandle[None] = ActionHandle(
            "point_at", on_cancel=lambda: self._cancel_point(pointing)
        )
        pointing = _Pointing(handle, x_m, y_m, z_m, self.t_s + self.config.point_duration_s)
        self._pointing = pointing
        return handle

    def _cancel_point(self, pointing: _Pointing) -> None:
        if self._pointing is pointing:
            self._pointing = None

    def _step_pointing(self) -> None:
        pt = self._pointing
        if pt is None or self.t_s < pt.done_s - 1e-9:
            return
        self._pointing = None
        self._last_point = (self.t_s, pt.x_m, pt.y_m)
        self.pointed.append((self.t_s, pt.x_m, pt.y_m, pt.z_m))
        if self.referee is not None:
            self.referee.on_robot_pointed(self, pt.x_m, pt.y_m, pt.z_m)
        pt.handle.succeed()

    # ================================================================== speech
    def robot_say(self, text: str) -> ActionHandle[None]:
        """Start saying ``text``; a sentence still being spoken is cut off (and not heard)."""
        if self._robot_speech is not None:
            old, old_handle = self._robot_speech
            self.bus.cancel(old)
            old_handle.fail("interrupted by a new sentence")
        spoken = self.bus.schedule(ROBOT, text, self.t_s, speech_duration_s(text, self.voice_wps))
        handle: ActionHandle[None] = ActionHandle("say", on_cancel=lambda: self._cancel_say(spoken))
        self._robot_speech = (spoken, handle)
        return handle

    def _cancel_say(self, spoken: Spoken) -> None:
        if self._robot_speech is not None and self._robot_speech[0] is spoken:
            self.bus.cancel(spoken)
            self._robot_speech = None

    def listen(self, timeout_s: float) -> ActionHandle[Utterance]:
        """Listen for the next utterance starting within ``timeout_s`` [s]."""
        handle: ActionHandle[Utterance] = ActionHandle("listen")
        if not timeout_s > 0:
            handle.fail(f"timeout_s must be positive, got {timeout_s}")
            return handle
        self._listens.append(_Listen(handle, self.t_s, self.t_s + timeout_s))
        return handle

    def person_say(self, person_id: str, text: str, start_s: float | None = None) -> float:
        start = self.t_s if start_s is None else start_s
        spoken = self.bus.schedule(
            person_id, text, start, speech_duration_s(text, self.config.person_words_per_s)
        )
        return spoken.end_s

    def _step_speech(self) -> None:
        t = self.t_s
        if len(self.bus):
            for spoken in self.bus.pop_finished(t):
                if spoken.speaker == ROBOT:
                    self._robot_finished(spoken)
                else:
                    self._person_finished(spoken)
        if self._listens:
            self._expire_listens(t)

    def _robot_finished(self, spoken: Spoken) -> None:
        if self._robot_speech is not None and self._robot_speech[0] is spoken:
            handle = self._robot_speech[1]
            self._robot_speech = None
            handle.succeed()
        t, text = self.t_s, spoken.text
        self.robot_sentences.append((t, text))
        r = self.robot
        for p in self.people:
            if p.present:
                p.heard.append(HeardSentence(t, text, math.hypot(p.x_m - r.x_m, p.y_m - r.y_m)))
        if self.referee is not None:
            self.referee.on_robot_said(self, text)
        topic = question_topic(text)
        if topic is None:
            return
        person = self.addressed_person()
        if person is None:
            return
        answer = person.spec.answers.get(topic) or answer_sentence(
            topic, getattr(person.spec, topic)
        )
        lo, hi = self.config.answer_delay_s
        self.person_say(person.id, answer, t + float(self._answer_rng.uniform(lo, hi)))

    def addressed_person(self) -> Person | None:
        """The person the robot faces or looks at: nearest in earshot within the gaze cone."""
        r = self.robot
        gaze = r.theta_rad + (self.head.pan_rad if Capability.HEAD in self.capabilities else 0.0)
        best, best_d = None, math.inf
        for p in self.people:
            if not p.present:
                continue
            d = math.hypot(p.x_m - r.x_m, p.y_m - r.y_m)
            if d > self._earshot_m or d >= best_d:
                continue
            bearing = math.atan2(p.y_m - r.y_m, p.x_m - r.x_m)
            if abs(wrap_angle(bearing - gaze)) <= self.config.addressed_half_angle_rad:
                best, best_d = p, d
        return best

    def _in_earshot(self, person: Person) -> bool:
        r = self.robot
        return (
            person.present and math.hypot(person.x_m - r.x_m, person.y_m - r.y_m) <= self._earshot_m
        )

    def _person_finished(self, spoken: Spoken) -> None:
        person = self._people_by_id.get(spoken.speaker)
        if person is None or not self._in_earshot(person):
            return
        waiting = [
            lis
            for lis in self._listens
            if not lis.handle.status.done
            and lis.start_s <= spoken.start_s + 1e-9
            and spoken.start_s < lis.deadline_s - 1e-9
        ]
        if not waiting:
            return
        heard = self.noise.recognise(spoken.text)
        if heard.text is None:
            return
        utterance = Utterance(heard.text, heard.confidence, spoken.end_s)
        for lis in waiting:
            lis.handle.succeed(utterance)

    def _expire_listens(self, t: float) -> None:
        keep: list[_Listen] = []
        for lis in self._listens:
            if lis.handle.status.done:
                continue
            if t >= lis.deadline_s - 1e-9 and not self._pending_for(lis, t):
                lis.handle.succeed(None, "timeout: nothing heard")
                continue
            keep.append(lis)
        self._listens = keep

    def _pending_for(self, lis: _Listen, t: float) -> bool:
        """Whether someone in earshot is still saying something that began in the window."""
        for spoken in self.bus.in_progress(t):
            if spoken.speaker == ROBOT or not (lis.start_s <= spoken.start_s + 1e-9):
                continue
            if spoken.start_s >= lis.deadline_s - 1e-9:
                continue
            person = self._people_by_id.get(spoken.speaker)
            if person is not None and self._in_earshot(person):
                return True
        return False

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
            "not_simulated": sorted(c.value for c in NOT_SIMULATED),
            "earshot_m": self._earshot_m,
        }
        return out
