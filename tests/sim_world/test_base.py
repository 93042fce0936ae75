"""The simulated base: navigation through doorways, closed doors, cancelling, paths, velocity."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sim_world_helpers import run_until, scenario, wait

from executive.port import GoalStatus, Twist2D
from sim_adapters.sim.base_control import PROGRESS_TIMEOUT_S, BaseController
from sim_adapters.sim.nav.diff_drive import DiffDriveLimits
from sim_adapters.sim.nav.planner import PlanResult
from sim_adapters.sim.robot import SimRobot
from sim_adapters.sim.world import SimWorld
from world_model.geometry import Pose2D

LIVING_ROOM = Pose2D(4.0, 2.6, 0.0)


def empty_apartment(**overrides: object) -> SimWorld:
    return SimWorld(scenario({"people": [], **overrides}), seed=0)


def test_navigate_through_a_doorway() -> None:
    world = empty_apartment()
    robot = SimRobot(world)
    assert robot.base is not None
    handle = wait(world, robot.base.navigate_to(LIVING_ROOM, 0.15, 0.3), 60.0)
    assert handle.status is GoalStatus.SUCCEEDED, handle.message
    pose = robot.base.pose()
    assert pose.distance_to(LIVING_ROOM) <= 0.15
    assert abs(math.remainder(pose.theta_rad - LIVING_ROOM.theta_rad, 2 * math.pi)) <= 0.35
    assert world.geometry.closed_doors() == []
    assert not world.collisions
    # It went through the hallway-living room door: at x = 3 its y was inside the door.
    assert world.robot.x_m > 3.0


def test_closed_doors_are_seen_by_the_laser_not_known() -> None:
    # The map has no door states: the base plans through the closed door, its laser sees the
    # leaf, it stops short of it, finds no way around what it sees, and gives up saying only
    # what a robot knows.
    doors = scenario({"people": []}).arena.doors
    closed = [
        {"name": d.name, "from": list(d.from_), "to": list(d.to), "rooms": list(d.rooms),
         "open": d.name not in ("entrance", "hallway_living_room")}
        for d in doors
    ]  # fmt: skip
    world = empty_apartment(arena={"doors": closed})
    handle = world.base.navigate(world.nav, LIVING_ROOM, 0.15, 0.3)
    assert run_until(world, lambda: handle.message == "waiting: path blocked by an obstacle", 5.0)
    assert handle.status is GoalStatus.ACTIVE
    wait(world, handle, 30.0)
    assert handle.status is GoalStatus.FAILED
    assert handle.message == "path blocked by an obstacle for 20 s"
    assert not world.collisions and world.robot.x_m < 3.0 - world.robot_radius_m


def test_a_door_closing_on_the_way_stops_the_robot_short_of_it() -> None:
    world = empty_apartment()
    handle = world.base.navigate(world.nav, LIVING_ROOM, 0.15, 0.3)
    world.run_for(1.0)
    world.set_door("entrance", False, by="test")
    world.set_door("hallway_living_room", False, by="test")
    assert run_until(world, lambda: "blocked by an obstacle" in handle.message, 5.0)
    assert handle.status is GoalStatus.ACTIVE
    wait(world, handle, 30.0)
    assert handle.status is GoalStatus.FAILED and "door" not in handle.message
    assert not world.collisions


def test_a_door_closing_leads_to_a_detour() -> None:
    world = empty_apartment()
    handle = world.base.navigate(world.nav, LIVING_ROOM, 0.15, 0.3)
    world.run_for(0.5)
    world.set_door("hallway_living_room", False, by="test")
    wait(world, handle, 120.0)
    assert handle.status is GoalStatus.SUCCEEDED, handle.message
    # The detour leads outside through the entrance and back in through the exit.
    assert world.t_s > 25.0
    assert not world.collisions


def test_cancel_stops_the_robot() -> None:
    world = empty_apartment()
    robot = SimRobot(world)
    assert robot.base is not None
    handle = robot.base.navigate_to(LIVING_ROOM)
    world.run_for(3.0)
    assert robot.base.velocity().linear_mps > 0.1 or abs(robot.base.velocity().angular_radps) > 0.1
    handle.cancel()
    assert handle.status is GoalStatus.CANCELLED
    world.run_for(1.5)
    stopped = robot.base.pose()
    assert robot.base.velocity() == Twist2D(0.0, 0.0)
    world.run_for(3.0)
    assert robot.base.pose() == stopped


def test_stop_cancels_the_goal() -> None:
    world = empty_apartment()
    handle = world.base.navigate(world.nav, LIVING_ROOM, 0.15, 0.3)
    world.run_for(2.0)
    SimRobot(world).base.stop()  # type: ignore[union-attr]
    assert handle.status is GoalStatus.CANCELLED


def test_new_goal_preempts_the_old_one() -> None:
    world = empty_apartment()
    first = world.base.navigate(world.nav, LIVING_ROOM, 0.15, 0.3)
    second = world.base.navigate(world.nav, Pose2D(1.55, 2.5, 0.0), 0.15, 0.3)
    assert first.status is GoalStatus.FAILED and "preempted" in first.message
    wait(world, second, 30.0)
    assert second.status is GoalStatus.SUCCEEDED


def test_follow_path_drives_the_waypoints() -> None:
    world = empty_apartment()
    robot = SimRobot(world)
    path = [Pose2D(1.55, 2.0, 0.0), Pose2D(2.2, 2.5, 0.0), Pose2D(2.2, 1.0, -math.pi / 2)]
    handle = wait(world, robot.base.follow_path(path), 60.0)  # type: ignore[union-attr]
    assert handle.status is GoalStatus.SUCCEEDED, handle.message
    assert robot.base.pose().distance_to(path[-1]) <= 0.15  # type: ignore[union-attr]


def test_velocity_command_holds_until_stopped() -> None:
    world = empty_apartment(robot={"start": [1.55, 0.8, 1.570796]})
    robot = SimRobot(world)
    robot.base.set_velocity(Twist2D(0.3, 0.0))  # type: ignore[union-attr]
    world.run_for(2.0)
    assert robot.base.velocity().linear_mps == pytest.approx(0.3)  # type: ignore[union-attr]
    assert world.robot.y_m == pytest.approx(0.8 + 0.3 * 2.0 - 0.3**2 / (2 * 0.8), abs=0.02)
    robot.base.stop()  # type: ignore[union-attr]
    assert run_until(world, lambda: world.robot.v_mps == 0.0, 1.0)


def test_speed_limits_come_from_the_scenario() -> None:
    world = empty_apartment(robot={"start": [1.55, 0.6, 1.570796], "max_linear_mps": 0.2})
    world.base.set_velocity(1.0, 0.0)
    world.run_for(2.0)
    assert world.robot.v_mps == pytest.approx(0.2)


def test_bad_goals_fail_at_once() -> None:
    world = empty_apartment()
    nan_goal = world.base.navigate(world.nav, Pose2D(math.nan, 0.0), 0.1, 0.1)
    assert nan_goal.status is GoalStatus.FAILED
    assert world.base.navigate(world.nav, LIVING_ROOM, 0.0, 0.1).status is GoalStatus.FAILED
    assert world.base.follow(world.nav, []).status is GoalStatus.FAILED
    inside_sofa = world.base.navigate(world.nav, Pose2D(6.5, 3.95, 0.0), 0.15, 0.3)
    assert inside_sofa.status is GoalStatus.FAILED
    assert "inside an obstacle" in inside_sofa.message


class FlickeringHost:
    """A NavHost whose laser sees something on the path but for one step every 8 s, when
    the controller turns the robot a little (on the spot): the blocked and stuck timers of
    old both restarted on it, and the goal stayed active for ever."""

    def __init__(self) -> None:
        self.t_s = 0.0
        self.theta = 0.0

    def robot_xyth(self) -> tuple[float, float, float]:
        return (1.0, 1.0, self.theta)

    def plan_robot(self, start_xy, goal_xy, tolerance_m, around_obstacles):  # type: ignore[no-untyped-def]
        path = np.array([start_xy, goal_xy], dtype=np.float64)
        return PlanResult(True, path, float(np.hypot(*(path[1] - path[0]))), "")

    def clear(self) -> bool:
        return self.t_s % 8.0 < 0.05

    def obstacle_blocking(self, points_xy: np.ndarray, from_xy=None) -> bool:  # type: ignore[no-untyped-def]
        return not self.clear()

    def map_blocked(self, points_xy: np.ndarray) -> bool:
        return False


def test_a_goal_that_makes_no_progress_fails_however_often_the_way_clears() -> None:
    host = FlickeringHost()
    base = BaseController(DiffDriveLimits())
    handle = base.navigate(host, Pose2D(3.0, 1.0, 0.0), 0.15, 0.3)
    turned = 0
    while host.t_s < 60.0 and handle.status is GoalStatus.ACTIVE:
        host.t_s = round(host.t_s + 0.05, 2)
        if base.command(host) != (0.0, 0.0) and host.clear():
            turned += 1
            host.theta += 0.15 * (-1) ** turned  # the robot turns a little while it can
    assert turned >= 2  # the way did clear, and the robot did turn
    assert handle.status is GoalStatus.FAILED
    assert handle.message == (
        f"no progress: the robot has not moved for {PROGRESS_TIMEOUT_S:.0f} s "
        "(path blocked by an obstacle)"
    )
    assert PROGRESS_TIMEOUT_S <= host.t_s < PROGRESS_TIMEOUT_S + 0.2
