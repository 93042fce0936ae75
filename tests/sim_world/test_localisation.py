"""Localisation error: the believed pose drifts like AMCL's, sensors' poses follow it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sim_world_helpers import scenario, wait

from executive.port import Pose3D
from sim_adapters.sim.localisation import Localisation, LocalisationParams
from sim_adapters.sim.robot import SimRobot
from sim_adapters.sim.world import SimWorld
from world_model.geometry import Pose2D

P = LocalisationParams()


def drive(seed: int, steps: int, moved_m: float = 0.025, turned_rad: float = 0.0) -> np.ndarray:
    """Errors ``(steps, 3)`` of a robot that moves ``moved_m`` per 0.05 s step."""
    loc = Localisation(P, np.random.default_rng(seed), 0.05)
    out = np.empty((steps, 3))
    for k in range(steps):
        loc.step(k * 0.05, (0.0, 0.0, 0.0), moved_m, turned_rad)
        out[k] = loc.error
    return out


def test_error_is_a_few_cm_and_a_degree_bounded_and_seeded() -> None:
    e = drive(3, 40_000)  # 1 km at 0.5 m/s
    rms_xy = math.sqrt(float(np.mean(e[:, 0] ** 2 + e[:, 1] ** 2)))
    rms_th = math.degrees(math.sqrt(float(np.mean(e[:, 2] ** 2))))
    assert 0.02 < rms_xy < 0.05, rms_xy
    assert 0.5 < rms_th < 1.5, rms_th
    assert np.abs(e[:, :2]).max() <= P.bound_sigmas * P.sigma_xy_m + 1e-12
    assert np.abs(e[:, 2]).max() <= P.bound_sigmas * P.sigma_theta_rad + 1e-12
    assert np.array_equal(e[:2000], drive(3, 2000)) and not np.array_equal(e[:2000], drive(4, 2000))


def test_error_is_correlated_over_seconds_of_driving_and_smooth() -> None:
    e = drive(5, 40_000)[:, 0]
    e = e - e.mean()

    def corr(lag: int) -> float:
        return float(np.dot(e[:-lag], e[lag:]) / np.dot(e, e))

    # 0.5 m/s: 1 s is 0.5 m, 4 s is one correlation length (2 m).
    assert corr(20) > 0.7
    assert 0.15 < corr(80) < 0.6
    assert corr(400) < 0.15
    # Continuous: one step (2.5 cm of driving) moves the error by millimetres.
    assert float(np.abs(np.diff(e)).max()) < 0.01


def test_error_stays_put_while_the_robot_stands_and_turning_counts() -> None:
    still = drive(6, 200, moved_m=0.0)
    assert np.all(still == still[0]) and np.any(still[0] != 0.0)
    turning = drive(6, 200, moved_m=0.0, turned_rad=0.05)
    assert np.any(turning[-1] != turning[0])


def test_zero_sigma_is_exact() -> None:
    loc = Localisation(LocalisationParams(0.0, 0.0), np.random.default_rng(1), 0.05)
    loc.step(0.0, (1.0, 2.0, 0.3), 0.1, 0.1)
    assert loc.believed((1.0, 2.0, 0.3)) == (1.0, 2.0, 0.3)


def test_bad_parameters_are_refused() -> None:
    with pytest.raises(ValueError, match="sigma_xy_m"):
        LocalisationParams(sigma_xy_m=-0.01)
    with pytest.raises(ValueError, match="correlation_m"):
        LocalisationParams(correlation_m=0.0)


def _xyth(pose: Pose3D) -> tuple[float, float, float]:
    m = pose.matrix()
    return (float(m[0, 3]), float(m[1, 3]), math.atan2(m[1, 0], m[0, 0]))


def test_the_port_reports_the_believed_pose_and_sensors_follow_it() -> None:
    world = SimWorld(scenario(), seed=7)
    robot = SimRobot(world)
    assert robot.base is not None and robot.laser is not None and robot.camera is not None
    handle = robot.base.navigate_to(Pose2D(4.0, 2.6, 0.0))
    wait(world, handle, 40.0)
    world.run_for(0.1)
    for _ in range(20):  # on to a step where laser (7.5 Hz) and camera (10 Hz) both captured
        scan, frame = robot.laser.latest_scan(), robot.camera.latest_frame()
        if (scan is not None and frame is not None and scan.stamp_s == pytest.approx(world.t_s)
                and frame.stamp_s == pytest.approx(world.t_s)):  # fmt: skip
            break
        world.run_for(0.05)
    truth = world.robot_xyth()
    pose = robot.base.pose()
    off_m = math.hypot(pose.x_m - truth[0], pose.y_m - truth[1])
    assert 0.001 < off_m < 3 * math.sqrt(2) * P.sigma_xy_m
    off_rad = abs(pose.theta_rad - truth[2])
    assert 0.0 < off_rad < 3 * P.sigma_theta_rad
    # The navigation goal is reached as the robot believes it (within its tolerance).
    assert math.hypot(pose.x_m - 4.0, pose.y_m - 2.6) < 0.15 + 1e-6
    # The laser measures from the truth but is told the believed pose: its pose is the
    # mount (0.15 m ahead) seen from the believed base pose.
    scan = robot.laser.latest_scan()
    assert scan is not None and scan.stamp_s == pytest.approx(world.t_s)
    sx, sy, sth = _xyth(scan.sensor_pose)
    mount = world.scenario.robot.laser.mount_x_m
    expected = (
        pose.x_m + mount * math.cos(pose.theta_rad),
        pose.y_m + mount * math.sin(pose.theta_rad),
    )
    assert (sx, sy) == pytest.approx(expected, abs=1e-9)
    assert sth == pytest.approx(pose.theta_rad, abs=1e-9)
    frame = robot.camera.latest_frame()
    assert frame is not None
    cam = frame.camera_pose.matrix()
    assert cam[:2, 3] == pytest.approx([pose.x_m, pose.y_m], abs=0.02)  # the head is central
    assert math.atan2(cam[1, 2], cam[0, 2]) == pytest.approx(pose.theta_rad, abs=1e-9)
