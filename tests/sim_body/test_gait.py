"""Gait phase and stride from the distance walked; standing sway."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_adapters.sim.body import Aid, Posture
from sim_adapters.sim.gait import Gait, advance, step_length_m, sway_m, sway_phases

DT = 0.05


def walk(g: Gait, speed_mps: float, seconds: float, heading: float = 0.0) -> None:
    """Walk straight along ``heading`` (facing +x) at ``speed_mps``."""
    for _ in range(round(seconds / DT)):
        x = (0.0 if math.isnan(g.x_m) else g.x_m) + speed_mps * DT * math.cos(heading)
        y = (0.0 if math.isnan(g.y_m) else g.y_m) + speed_mps * DT * math.sin(heading)
        advance(g, x, y, 0.0, DT, 1.75, Aid.NONE)


def test_step_length_is_about_0_4_height_at_normal_speed() -> None:
    assert step_length_m(1.2, 1.75, Aid.NONE) == pytest.approx(0.4 * 1.75)
    assert step_length_m(0.5, 1.75, Aid.NONE) < step_length_m(1.0, 1.75, Aid.NONE)
    assert step_length_m(1.0, 1.75, Aid.WALKER) < step_length_m(1.0, 1.75, Aid.NONE)
    assert step_length_m(1.0, 1.75, Aid.WHEELCHAIR) == 0.0
    assert step_length_m(0.0, 1.75, Aid.NONE) == 0.0


def test_phase_advances_pi_per_step_with_distance() -> None:
    g = Gait()
    advance(g, 0.0, 0.0, 0.0, DT, 1.75, Aid.NONE)  # first sample: no motion yet
    speed = 1.2
    step = step_length_m(speed, 1.75, Aid.NONE)
    total = 0.0
    for i in range(1, 41):  # 2 s
        before = g.phase_rad
        advance(g, speed * DT * i, 0.0, 0.0, DT, 1.75, Aid.NONE)
        total += (g.phase_rad - before) % (2 * math.pi)
    assert total == pytest.approx(math.pi * speed * 2.0 / step, rel=1e-6)
    cadence = total / math.pi / 2.0  # steps per second
    assert 1.4 < cadence < 2.2, "a normal walking cadence"
    assert g.stride_m == pytest.approx(0.5 * step, rel=0.01)
    assert g.dir_rad == pytest.approx(0.0)


def test_stopping_brings_the_feet_together() -> None:
    g = Gait()
    walk(g, 1.0, 2.0)
    assert g.stride_m > 0.2
    x, y = g.x_m, g.y_m
    for _ in range(30):
        advance(g, x, y, 0.0, DT, 1.75, Aid.NONE)
    assert g.stride_m == 0.0
    assert abs(math.sin(g.phase_rad)) < 1e-6, "stopped at mid-stance"


def test_jumps_are_not_steps() -> None:
    g = Gait()
    walk(g, 1.0, 1.0)
    phase = g.phase_rad
    advance(g, g.x_m + 2.0, g.y_m, 0.0, DT, 1.75, Aid.NONE)  # sat down, teleported
    assert g.stride_m == 0.0
    assert g.phase_rad == pytest.approx(phase)


def test_side_steps_have_a_sideways_direction() -> None:
    g = Gait()
    walk(g, 0.4, 1.0, heading=math.pi / 2)  # facing +x, moving +y: stepping left
    assert g.dir_rad == pytest.approx(math.pi / 2)


def test_sway_is_small_slow_and_seeded() -> None:
    phases = sway_phases(np.random.default_rng(3))
    assert phases == sway_phases(np.random.default_rng(3))
    assert phases != sway_phases(np.random.default_rng(4))
    ts = np.arange(0.0, 60.0, 0.05)
    xy = np.array([sway_m(float(t), phases, Posture.STANDING, 0.0, 1.75) for t in ts])
    assert np.max(np.hypot(xy[:, 0], xy[:, 1])) < 0.03
    assert np.ptp(xy[:, 0]) > 0.01, "it does sway"
    assert np.max(np.abs(np.diff(xy, axis=0))) < 0.002, "slowly (under 4 cm/s)"
    assert sway_m(1.0, phases, Posture.LYING, 0.0, 1.75) == (0.0, 0.0)
    walking = sway_m(1.0, phases, Posture.STANDING, 0.35, 1.75)
    assert walking == pytest.approx((0.0, 0.0), abs=1e-12), "no sway at full stride"
    seated = np.array([sway_m(float(t), phases, Posture.SITTING, 0.0, 1.75) for t in ts])
    assert np.ptp(seated[:, 0]) < np.ptp(xy[:, 0])
