"""The laser in the world and behind the robot port: timing, doors, people, seeds, no leaks."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sim_laser_helpers import clusters_near, person_entry, room

from executive.port import Capability, LaserScan
from sim_adapters.sim.robot import SimRobot
from sim_adapters.sim.scenario.loader import SCENARIO_DIR, load_scenario
from sim_adapters.sim.world import SimWorld

WALKER_SCRIPT = [{"do": "go_to", "target": [4.5, 6.5]}, {"do": "go_to", "target": [4.5, 1.5]}]


def world_in_room(seed: int = 0, people: list[dict] | None = None, **kw: object) -> SimWorld:
    return SimWorld(room(8.0, 8.0, people=people, **kw), seed=seed)  # type: ignore[arg-type]


def test_scans_on_the_10hz_grid_through_the_port() -> None:
    world = world_in_room()
    robot = SimRobot(world)
    assert Capability.LASER in robot.capabilities
    assert robot.laser is not None
    assert robot.laser.latest_scan() is None  # nothing before the first period
    stamps = []
    while world.t_s < 2.0 - 1e-9:
        world.step()
        scan = robot.laser.latest_scan()
        if world.t_s < 0.1 - 1e-9:
            assert scan is None
            continue
        assert scan is not None
        # The newest scan is the last 10 Hz tick at or before now.
        assert scan.stamp_s == pytest.approx(math.floor(world.t_s * 10 + 1e-6) / 10, abs=1e-9)
        stamps.append(scan.stamp_s)
    ticks = sorted(set(stamps))
    assert ticks == pytest.approx([0.1 * k for k in range(1, 21)], abs=1e-9)
    scan = robot.laser.latest_scan()
    assert scan is not None and scan.scan_time_s == pytest.approx(0.1)


def test_rate_follows_the_spec() -> None:
    world = world_in_room(laser={"rate_hz": 5.0})
    robot = SimRobot(world)
    assert robot.laser is not None
    world.advance_to(0.15)
    assert robot.laser.latest_scan() is None
    world.advance_to(0.35)
    scan = robot.laser.latest_scan()
    assert scan is not None and scan.stamp_s == pytest.approx(0.2)
    assert scan.scan_time_s == pytest.approx(0.2)
    world.advance_to(0.4)
    scan = robot.laser.latest_scan()
    assert scan is not None and scan.stamp_s == pytest.approx(0.4)


def test_undeclared_laser_is_absent() -> None:
    world = world_in_room(capabilities=["base", "speech_out"])
    assert world.laser is None and SimRobot(world).laser is None
    assert not world.sensors.entries


def ahead_m(scan: LaserScan) -> float:
    mid = scan.ranges_m.shape[0] // 2
    return float(np.median(scan.ranges_m[mid - 2 : mid + 2]))


def test_the_inspection_door_opening_is_seen() -> None:
    """The shipped Robot Inspection start: the robot faces the closed entrance door; the
    referee opens it at 3 s and the range straight ahead jumps."""
    world = SimWorld(load_scenario(SCENARIO_DIR / "apartment_inspection.yaml"), seed=1)
    robot = SimRobot(world)
    assert robot.laser is not None
    world.advance_to(2.0)
    closed = robot.laser.latest_scan()
    assert closed is not None
    # Scanner at y = -1.2 + 0.15, the door leaf's outer face at y = -0.02.
    assert ahead_m(closed) == pytest.approx(1.03, abs=0.05)
    world.advance_to(4.0)
    opened = robot.laser.latest_scan()
    assert opened is not None and ahead_m(opened) > 2.0


def test_walking_person_seen_as_legs_and_scans_never_name_them() -> None:
    people = [person_entry("walker", [4.5, 1.5, 1.5708], WALKER_SCRIPT)]
    world = world_in_room(people=people, start=(1.0, 4.0, 0.0))
    robot = SimRobot(world)
    assert robot.laser is not None
    seen = 0
    for k in range(1, 31):
        world.advance_to(0.1 * k)
        scan = robot.laser.latest_scan()
        assert scan is not None
        p = world.person("walker")
        near = clusters_near(scan, (p.x_m, p.y_m), 0.5)
        assert 1 <= len(near) <= 3  # one or two legs (three if noise splits one)
        seen += len(near)
    assert seen > 30
    # The same trial with the person renamed scans identically: no id reaches the sensor.
    renamed = [person_entry("someone_else", [4.5, 1.5, 1.5708], WALKER_SCRIPT)]
    other = world_in_room(people=renamed, start=(1.0, 4.0, 0.0))
    other.advance_to(3.0)
    assert other.laser is not None and world.laser is not None
    a, b = world.laser.latest, other.laser.latest
    assert a is not None and b is not None
    assert np.array_equal(a.ranges_m, b.ranges_m)


def test_world_seed_decides_the_noise_and_nothing_else() -> None:
    people = [person_entry("walker", [4.5, 1.5, 1.5708], WALKER_SCRIPT)]

    def run(seed: int, caps: list[str] | None = None) -> SimWorld:
        world = world_in_room(seed=seed, people=people, capabilities=caps)
        world.advance_to(2.0)
        return world

    a, b, c = run(3), run(3), run(4)
    assert a.laser is not None and b.laser is not None and c.laser is not None
    ra, rb, rc = (w.laser.latest.ranges_m for w in (a, b, c))  # type: ignore[union-attr]
    assert np.array_equal(ra, rb)
    assert not np.array_equal(ra, rc)
    # The laser's stream is its own: without a laser, people sway and walk the same.
    no_laser = run(3, caps=["base", "head", "speech_out", "speech_in"])
    assert no_laser.laser is None
    assert [x.state for x in no_laser.bodies()] == [x.state for x in a.bodies()]
