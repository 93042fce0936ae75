"""The camera behind the robot port: schedule, stamps, head motion, capability."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sim_camera_helpers import room

from executive.port import CameraFrame, Capability
from sim_adapters.sim.robot import SimRobot
from sim_adapters.sim.scenario.schema import Scenario
from sim_adapters.sim.world import SimWorld


def with_robot(**robot: object) -> Scenario:
    base = room(6.0, 6.0).model_dump(by_alias=True)
    base["robot"].update(robot)
    return Scenario.model_validate(base)


def test_frames_on_the_10hz_grid_through_the_port() -> None:
    world = SimWorld(room(6.0, 6.0), seed=2)
    robot = SimRobot(world)
    assert Capability.CAMERA in robot.capabilities and robot.camera is not None
    assert robot.camera.latest_frame() is None  # before the first period
    stamps = []
    for step in range(1, 21):
        robot.clock.sleep_until(0.05 * step)
        frame = robot.camera.latest_frame()
        assert frame is not None or step == 1
        if frame is not None:
            stamps.append(frame.stamp_s)
    assert sorted(set(stamps)) == pytest.approx([0.1 * i for i in range(1, 11)])
    last = robot.camera.latest_frame()
    assert isinstance(last, CameraFrame)
    assert last.rgb.shape == (240, 320, 3) and last.rgb.dtype == np.uint8
    assert last.depth_m.shape == (240, 320) and last.depth_m.dtype == np.float32
    assert last.keypoints.ndim == 3 and last.keypoints.shape[1:] == (18, 3)
    assert last.frame_id == "head_camera_optical"


def test_rate_from_the_spec() -> None:
    world = SimWorld(with_robot(camera={"rate_hz": 5.0}), seed=2)
    robot = SimRobot(world)
    assert robot.camera is not None
    robot.clock.sleep_until(1.0)
    frame = robot.camera.latest_frame()
    assert frame is not None and frame.stamp_s == pytest.approx(1.0)
    robot.clock.sleep_until(1.15)
    assert robot.camera.latest_frame().stamp_s == pytest.approx(1.0)  # type: ignore[union-attr]


def test_camera_pose_follows_the_head_and_base() -> None:
    world = SimWorld(room(6.0, 6.0), seed=2)
    robot = SimRobot(world)
    assert robot.head is not None and robot.camera is not None
    robot.head.set_pan_tilt(0.6, 0.0)
    robot.clock.sleep_until(2.0)
    frame = robot.camera.latest_frame()
    assert frame is not None and robot.base is not None
    pose = robot.base.pose()  # the camera pose follows the pose the robot believes it has
    x, y, th = pose.x_m, pose.y_m, pose.theta_rad
    m = frame.camera_pose.matrix()
    assert m[:3, 2] == pytest.approx([math.cos(th + 0.6), math.sin(th + 0.6), 0.0], abs=1e-9)
    assert m[:3, 3] == pytest.approx([x, y, 1.25])
    robot.head.set_pan_tilt(0.0, -0.3)
    robot.clock.sleep_until(4.0)
    down = robot.camera.latest_frame()
    assert down is not None
    assert down.camera_pose.matrix()[2, 2] == pytest.approx(math.sin(-0.3), abs=1e-9)
    # Looking down, the image is mostly floor: close readings in the lower half.
    assert np.nanmedian(down.depth_m[180:, :]) < np.nanmedian(frame.depth_m[180:, :])


def test_no_camera_part_without_the_capability() -> None:
    caps = [c.value for c in Capability if c not in (Capability.CAMERA, Capability.START_BUTTON)]
    world = SimWorld(with_robot(capabilities=caps), seed=2)
    assert world.camera is None
    robot = SimRobot(world)
    assert robot.camera is None and Capability.CAMERA not in robot.capabilities
