"""How long a path keeps the robot in other people's intimate and personal space.

Along a driven path (robot positions at times, with the people's positions at the same
times) or a planned one (resampled at a constant speed past people standing still), the
time [s] the robot's centre is closer than :data:`~skills.navigation.proxemics.INTIMATE_M`
(0.45 m) and :data:`~skills.navigation.proxemics.PERSONAL_M` (1.2 m) to any of the people
counted (the person being approached is left out by the caller).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from skills.navigation.proxemics import INTIMATE_M, PERSONAL_M, PersonState


@dataclass(frozen=True, slots=True)
class SpaceTime:
    """Time [s] in others' intimate and personal space, the closest approach [m] (``inf``
    with nobody around) and the whole duration [s]."""

    intimate_s: float
    personal_s: float
    min_distance_m: float
    duration_s: float


def driven_space_time(
    times_s: np.ndarray, robot_xy_m: np.ndarray, people_xy_m: np.ndarray
) -> SpaceTime:
    """Time in others' space along a driven path.

    ``times_s`` (T,), ``robot_xy_m`` (T, 2), ``people_xy_m`` (T, K, 2) (NaN for a person
    not present at a sample). Sample ``i`` stands for the interval to sample ``i + 1``.
    """
    t = np.asarray(times_s, dtype=np.float64)
    robot = np.asarray(robot_xy_m, dtype=np.float64).reshape(-1, 2)
    people = np.asarray(people_xy_m, dtype=np.float64)
    if t.ndim != 1 or len(t) != len(robot) or (people.size and people.shape[0] != len(t)):
        raise ValueError("times_s, robot_xy_m and people_xy_m must have one row per sample")
    if len(t) < 2:
        return SpaceTime(0.0, 0.0, np.inf, 0.0)
    dt = np.diff(t)
    if np.any(dt < 0):
        raise ValueError("times_s must not decrease")
    if people.size == 0:
        return SpaceTime(0.0, 0.0, np.inf, float(t[-1] - t[0]))
    d = np.hypot(*(people - robot[:, None, :]).transpose(2, 0, 1))
    nearest = np.nanmin(np.where(np.isnan(d), np.inf, d), axis=1)
    near = nearest[:-1]
    return SpaceTime(
        intimate_s=float(dt[near < INTIMATE_M].sum()),
        personal_s=float(dt[near < PERSONAL_M].sum()),
        min_distance_m=float(nearest.min()),
        duration_s=float(t[-1] - t[0]),
    )


def planned_space_time(
    path_m: np.ndarray, people: Sequence[PersonState], speed_mps: float = 0.5,
    step_m: float = 0.05,
) -> SpaceTime:  # fmt: skip
    """Time in others' space driving along the (P, 2) polyline at ``speed_mps`` past
    ``people`` standing where they are."""
    if not speed_mps > 0:
        raise ValueError(f"speed_mps must be > 0, got {speed_mps!r}")
    pts = resample(np.asarray(path_m, dtype=np.float64).reshape(-1, 2), step_m)
    if len(pts) < 2:
        return SpaceTime(0.0, 0.0, np.inf, 0.0)
    seg = np.hypot(*np.diff(pts, axis=0).T)
    times = np.concatenate([[0.0], np.cumsum(seg) / speed_mps])
    xy = np.array([[p.x_m, p.y_m] for p in people], dtype=np.float64).reshape(-1, 2)
    return driven_space_time(times, pts, np.broadcast_to(xy, (len(pts), *xy.shape)))


def resample(path_m: np.ndarray, step_m: float) -> np.ndarray:
    """Points every ``step_m`` along a polyline (its ends included)."""
    if len(path_m) < 2:
        return path_m
    seg = np.hypot(*np.diff(path_m, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= 0.0:
        return path_m[:1]
    at = np.append(np.arange(0.0, s[-1], step_m), s[-1])
    return np.stack([np.interp(at, s, path_m[:, 0]), np.interp(at, s, path_m[:, 1])], axis=1)
