"""Time spent in other people's intimate and personal space along a path."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skills.navigation.path_checks import driven_space_time, planned_space_time, resample
from skills.navigation.proxemics import PersonState


def test_planned_path_past_a_person() -> None:
    path = np.array([[0.0, 0.0], [10.0, 0.0]])
    person = PersonState(1, 5.0, 0.3)
    st = planned_space_time(path, [person], speed_mps=0.5, step_m=0.01)
    chord = lambda r: 2 * math.sqrt(r * r - 0.3 * 0.3)  # noqa: E731
    assert st.intimate_s == pytest.approx(chord(0.45) / 0.5, abs=0.05)
    assert st.personal_s == pytest.approx(chord(1.2) / 0.5, abs=0.05)
    assert st.min_distance_m == pytest.approx(0.3, abs=0.01)
    assert st.duration_s == pytest.approx(20.0)
    far = planned_space_time(path, [PersonState(2, 5.0, 2.0)])
    assert far.intimate_s == far.personal_s == 0.0


def test_driven_path_with_a_moving_person() -> None:
    t = np.arange(0.0, 10.0, 0.1)
    robot = np.stack([t * 0.5, np.zeros_like(t)], axis=1)
    # The person walks beside the robot at 1 m for the first half, then leaves.
    people = np.stack([robot[:, 0], np.where(t < 5.0, 1.0, 5.0)], axis=1)[:, None, :]
    st = driven_space_time(t, robot, people)
    assert st.personal_s == pytest.approx(5.0, abs=0.11) and st.intimate_s == 0.0
    absent = np.full_like(people, np.nan)
    assert driven_space_time(t, robot, absent).personal_s == 0.0
    with pytest.raises(ValueError, match="one row per sample"):
        driven_space_time(t[:-1], robot, people)


def test_resample_keeps_ends() -> None:
    pts = resample(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]), 0.3)
    assert pts[0].tolist() == [0, 0] and pts[-1].tolist() == [1, 1]
    assert np.all(np.hypot(*np.diff(pts, axis=0).T) <= 0.3 + 1e-9)
