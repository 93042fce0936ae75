"""Differential-drive kinematics: limits and exact arc integration."""

import math

import pytest

from sim_adapters.sim.nav.diff_drive import DiffDriveLimits, DiffDriveState, step, wrap_angle

LIMITS = DiffDriveLimits()


def test_speed_and_acceleration_limits():
    s = DiffDriveState(0.0, 0.0, 0.0)
    s = step(s, 5.0, -5.0, 0.1, LIMITS)
    assert s.v_mps == pytest.approx(0.08)  # 0.8 m/s^2 * 0.1 s
    assert s.w_radps == pytest.approx(-0.25)  # 2.5 rad/s^2 * 0.1 s
    for _ in range(100):
        s = step(s, 5.0, -5.0, 0.1, LIMITS)
    assert s.v_mps == pytest.approx(LIMITS.max_linear_mps)
    assert s.w_radps == pytest.approx(-LIMITS.max_angular_radps)
    # Braking is acceleration-limited too.
    s = step(s, 0.0, 0.0, 0.1, LIMITS)
    assert s.v_mps == pytest.approx(0.6 - 0.08)
    assert s.w_radps == pytest.approx(-1.2 + 0.25)


def test_straight_line():
    s = DiffDriveState(1.0, 2.0, math.pi / 2, v_mps=0.5)
    s = step(s, 0.5, 0.0, 2.0, LIMITS)
    assert (s.x_m, s.y_m) == pytest.approx((1.0, 3.0))
    assert s.theta_rad == pytest.approx(math.pi / 2)


def test_constant_arc_traces_the_exact_circle():
    v, w = 0.5, 1.0  # radius 0.5 m, centre at (0, 0.5) starting from the origin facing +x
    s = DiffDriveState(0.0, 0.0, 0.0, v_mps=v, w_radps=w)
    n = 7
    dt = 2.0 * math.pi / w / n
    for _ in range(n):
        s = step(s, v, w, dt, LIMITS)
        assert math.hypot(s.x_m - 0.0, s.y_m - 0.5) == pytest.approx(0.5, abs=1e-12)
    assert (s.x_m, s.y_m) == pytest.approx((0.0, 0.0), abs=1e-12)
    assert wrap_angle(s.theta_rad) == pytest.approx(0.0, abs=1e-12)
    # A quarter turn in one big step lands exactly on the circle's top-right point.
    q = step(DiffDriveState(0.0, 0.0, 0.0, v, w), v, w, math.pi / 2, LIMITS)
    assert (q.x_m, q.y_m, q.theta_rad) == pytest.approx((0.5, 0.5, math.pi / 2))


def test_angle_wrapping():
    assert wrap_angle(math.pi) == pytest.approx(math.pi)
    assert wrap_angle(-math.pi) == pytest.approx(math.pi)
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    s = step(DiffDriveState(0.0, 0.0, 3.1, 0.0, 1.0), 0.0, 1.0, 0.1, LIMITS)
    assert -math.pi < s.theta_rad <= math.pi
    assert s.theta_rad == pytest.approx(3.2 - 2 * math.pi)


def test_bad_input():
    with pytest.raises(ValueError, match="dt_s"):
        step(DiffDriveState(0.0, 0.0, 0.0), 0.1, 0.0, 0.0, LIMITS)
    with pytest.raises(ValueError, match="max_linear_mps"):
        DiffDriveLimits(max_linear_mps=0.0)
