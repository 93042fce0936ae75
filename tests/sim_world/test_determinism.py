"""Determinism and speed: a 5-minute receptionist-like trial driven through the robot port."""

from __future__ import annotations

import math
import time
from typing import Any

from sim_world_helpers import scenario

from executive.events import TRUTH, ListSink
from executive.port import ActionHandle, Point3D
from sim_adapters.sim.localisation import LocalisationParams
from sim_adapters.sim.robot import SimRobot
from sim_adapters.sim.world import SimWorld, WorldConfig
from world_model.geometry import Pose2D

TICK_S = 0.1  # the runner ticks the tree at 10 Hz
QUESTIONS = ("What is your name?", "What is your favourite drink?", "What is your hobby?")


class Trial:
    """Drives the robot like a simple receptionist would, ticking the clock at 10 Hz."""

    def __init__(self, seed: int, error_rate: float = 0.3, config: WorldConfig | None = None):
        self.sink = ListSink()
        sc = scenario({"speech": {"error_rate": error_rate}})
        self.world = SimWorld(sc, seed=seed, sink=self.sink, config=config)
        self.robot = SimRobot(self.world)
        self.heard: list[tuple[float, str | None, float | None]] = []

    def tick_until(self, done: Any, limit_s: float) -> None:
        clock = self.robot.clock
        end = clock.now_s() + limit_s
        while not done() and clock.now_s() < end:
            clock.sleep_until(clock.now_s() + TICK_S)

    def run(self, handle: ActionHandle[Any], limit_s: float = 60.0) -> ActionHandle[Any]:
        self.tick_until(lambda: handle.status.done, limit_s)
        return handle

    def greet_guest(self, arrives_s: float, seat: tuple[float, float]) -> None:
        base, robot = self.robot.base, self.robot
        assert base is not None and robot.speech_out and robot.speech_in and robot.gestures
        self.run(base.navigate_to(Pose2D(1.55, -0.3, -math.pi / 2)))  # in the open door
        self.tick_until(lambda: robot.clock.now_s() >= arrives_s + 1.0, 200.0)
        for q in QUESTIONS:
            self.run(robot.speech_out.say(q))
            h = self.run(robot.speech_in.listen(5.0))
            u = h.result
            self.heard.append((robot.clock.now_s(), None if u is None else u.text,
                               None if u is None else u.confidence))  # fmt: skip
        self.run(base.navigate_to(Pose2D(4.0, 2.6, 0.0)))
        self.run(robot.gestures.point_at(Point3D(seat[0], seat[1], 0.5)))
        self.tick_until(lambda: False, 8.0)

    def full(self) -> Trial:
        self.greet_guest(20.0, (5.85, 3.85))
        self.greet_guest(120.0, (7.15, 3.85))
        self.tick_until(lambda: False, 300.0 - self.robot.clock.now_s())
        return self

    def truth(self) -> list[tuple[float, Any]]:
        return [(e.t_s, e.data) for e in self.sink.of_kind(TRUTH)]


def test_same_seed_same_trial() -> None:
    a, b = Trial(11).full(), Trial(11).full()
    assert a.world.t_s >= 300.0
    assert a.truth() == b.truth()
    assert a.heard == b.heard
    assert [(e.kind, e.t_s) for e in a.sink.events] == [(e.kind, e.t_s) for e in b.sink.events]
    # The guests were greeted and seated where the robot pointed.
    assert a.world.person("guest_1").seat == "sofa_left"
    assert a.world.person("guest_2").seat == "sofa_right"
    assert any(text and "Angel" in text for _, text, _ in a.heard)


def test_other_seed_other_noise() -> None:
    # With exact localisation the seed reaches the trial only through the speech noise.
    exact = WorldConfig(localisation=LocalisationParams(sigma_xy_m=0.0, sigma_theta_rad=0.0))
    a, b = Trial(11, config=exact), Trial(12, config=exact)
    a.greet_guest(20.0, (5.85, 3.85))
    b.greet_guest(20.0, (5.85, 3.85))
    assert a.heard != b.heard
    # Until the first answer is heard (through the noise) the seeds cannot matter.
    first_answer_s = min(a.heard[0][0], b.heard[0][0]) - 2.0
    before = [(t, d) for t, d in a.truth() if t < first_answer_s]
    assert before == [(t, d) for t, d in b.truth() if t < first_answer_s] and len(before) > 40


def test_real_time_factor(capsys: Any) -> None:
    started = time.perf_counter()
    trial = Trial(5).full()
    wall_s = time.perf_counter() - started
    sim_s = trial.world.t_s
    assert sim_s >= 300.0 and trial.world.step_count == round(sim_s / trial.world.dt_s)
    with capsys.disabled():
        print(
            f"\nsim: {sim_s:.0f} s simulated with {len(trial.world.people)} people in "
            f"{wall_s:.2f} s wall: {sim_s / wall_s:.0f}x real time"
        )
