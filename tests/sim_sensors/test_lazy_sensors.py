"""Lazy sensors: in trials the laser and the camera only work while something reads them."""

from __future__ import annotations

import math
from typing import Any

import pytest

from sim_adapters.sim.robot import SimRobot
from sim_adapters.sim.scenario import load_scenario, resolve_scenario
from sim_adapters.sim.world import SimWorld, WorldConfig


class Counting:
    def __init__(self, capture: Any) -> None:
        self.capture, self.stamps = capture, []

    def __call__(self, world: SimWorld, t_s: float) -> Any:
        self.stamps.append(round(t_s, 3))
        return self.capture(world, t_s)


def world(lazy: float | None) -> tuple[SimWorld, SimRobot, Counting, Counting]:
    w = SimWorld(load_scenario(resolve_scenario("apartment_inspection")), 1,
                 config=WorldConfig(lazy_sensor_idle_s=lazy))  # fmt: skip
    assert w.laser is not None and w.camera is not None
    laser, camera = Counting(w.laser.sensor.capture), Counting(w.camera.sensor.capture)
    w.laser.sensor.capture = laser  # type: ignore[method-assign]
    w.camera.sensor.capture = camera  # type: ignore[method-assign]
    return w, SimRobot(w), laser, camera


STEP_S = 0.05


def on_steps(first_due_s: float, period_s: float, until_s: float) -> list[float]:
    """Capture stamps of a sensor due first at ``first_due_s``: the first physics step at or
    after each due time, up to ``until_s``."""
    out, due = [], first_due_s
    while True:
        t = round(math.ceil(due / STEP_S - 1e-6) * STEP_S, 3)
        if t > until_s + 1e-9:
            return out
        out.append(t)
        due += period_s


def test_always_on_sensors_capture_at_their_rate_unread() -> None:
    w, _, laser, camera = world(None)
    w.advance_to(1.0)
    period = w.laser.sensor.period_s  # type: ignore[union-attr]
    assert period == pytest.approx(1 / 7.5)  # the default profile's scanner
    assert laser.stamps == pytest.approx(on_steps(period, period, 1.0))
    assert len(camera.stamps) == 10


def test_lazy_sensors_capture_only_while_read() -> None:
    w, robot, laser, camera = world(1.0)
    assert robot.laser is not None and robot.camera is not None
    w.advance_to(2.0)
    assert laser.stamps == [] and camera.stamps == []
    w.advance_to(2.05)
    scan = robot.laser.latest_scan()  # wakes the laser: a scan of now, then its 7.5 Hz grid
    assert scan is not None and scan.stamp_s == pytest.approx(2.05)
    period = w.laser.sensor.period_s  # type: ignore[union-attr]
    woke_due = (math.floor(2.05 / period + 1e-9) + 1) * period
    for _ in range(10):  # a skill reading it at 10 Hz for a second
        w.run_for(0.1)
        scan = robot.laser.latest_scan()
    assert laser.stamps[0] == 2.05
    assert laser.stamps[1:] == pytest.approx(on_steps(woke_due, period, 3.05))
    assert scan is not None and scan.stamp_s == pytest.approx(laser.stamps[-1])
    assert camera.stamps == [], "the camera was never read"
    n = len(laser.stamps)
    next_due = woke_due + period * (n - 1)
    w.run_for(3.0)  # nobody reads: the laser goes on for 1 s (to 4.05 s), then idles
    assert laser.stamps[n:] == pytest.approx(on_steps(next_due, period, 4.05))
    m = len(laser.stamps)
    w.run_for(2.0)
    assert len(laser.stamps) == m
