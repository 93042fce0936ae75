"""Running navigation skills in the embedded simulator, with people put into the world model
by the test (standing in for perception)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import py_trees
from py_trees.common import Status

from executive.adapter import AdapterOptions, AdapterSession
from executive.events import ListSink
from executive.scoring import ScoreSheet
from executive.task import TaskContext
from sim_adapters.sim.adapter import create_session
from sim_adapters.sim.scenario import SCENARIO_DIR
from world_model import PersonObservation, Pose2D, WorldModel

ROOT = Path(__file__).resolve().parents[2]
SCENES = SCENARIO_DIR
KNOWN_HEADING = np.diag([0.05**2, 0.05**2, 0.1**2])


@dataclass
class Sim:
    session: AdapterSession
    ctx: TaskContext
    world: WorldModel
    sink: ListSink
    _mirrored: dict = field(default_factory=dict)  # type: ignore[type-arg]

    @property
    def sim_world(self):  # type: ignore[no-untyped-def]
        return self.session.world  # type: ignore[attr-defined]

    def now(self) -> float:
        return self.ctx.now_s()

    def add_person(self, x: float, y: float, theta: float, name: str | None = None) -> int:
        obs = PersonObservation(pose=Pose2D(x, y, theta), pose_cov=KNOWN_HEADING, source="test")
        track = self.world.people.add(obs, self.now(), ttl_s=1e6)
        if name is not None:
            self.world.people.identify(track.id, name=name, t_s=self.now())
        return track.id

    def run(self, behaviour: py_trees.behaviour.Behaviour, max_s: float, dt_s: float = 0.1,
            each_tick=None) -> Status:  # type: ignore[no-untyped-def]  # fmt: skip
        behaviour.setup()
        end = self.now() + max_s
        while self.now() < end:
            if each_tick is not None:
                each_tick()
            behaviour.tick_once()
            if behaviour.status in (Status.SUCCESS, Status.FAILURE):
                return behaviour.status
            self.session.robot.clock.sleep_until(self.now() + dt_s)
        return behaviour.status

    def mirror(self) -> None:
        """Copy the simulator's people into the world model (the test's stand-in for
        perception): one track per simulated person, heading and velocity known."""
        ids = self._mirrored
        t = self.now()
        for p in self.sim_world.people:
            if not p.present:
                continue
            pose = Pose2D(p.x_m, p.y_m, p.theta_rad)
            if p.id not in ids:
                obs = PersonObservation(pose=pose, pose_cov=KNOWN_HEADING, source="test")
                ids[p.id] = (self.world.people.add(obs, t, ttl_s=1e6).id, t, pose)
                continue
            tid, t0, p0 = ids[p.id]
            dt = t - t0
            vel = ((p.x_m - p0.x_m) / dt, (p.y_m - p0.y_m) / dt) if dt > 0 else (0.0, 0.0)
            self.world.people.update(tid, PersonObservation(pose=pose, velocity_mps=vel), t)
            ids[p.id] = (tid, t, pose)

    def track_of(self, sim_id: str) -> int:
        return self._mirrored[sim_id][0]

    def robot_xy(self) -> tuple[float, float]:
        p = self.session.robot.base.pose()  # type: ignore[union-attr]
        return p.x_m, p.y_m


def sim(scenario: str | Path, seed: int = 1) -> Sim:
    path = scenario if isinstance(scenario, Path) else SCENES / f"{scenario}.yaml"
    sheet = ScoreSheet(task="navigation", rules="2026", time_limit_s=300.0, items=())
    session = create_session(
        AdapterOptions(task="navigation", rules="2026", score_sheet=sheet, scenario=path,
                       default_scenario="apartment", seed=seed)
    )  # fmt: skip
    world = WorldModel.create(session.semantic_map())
    sink = ListSink()
    ctx = TaskContext("navigation", "2026")
    ctx.bind(session.robot, world, sink)
    return Sim(session, ctx, world, sink)


def angle_off(a: float, b: float) -> float:
    return abs(math.remainder(a - b, math.tau))
