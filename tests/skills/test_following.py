"""Known answers of the following algorithm (skills/navigation/following.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skills.navigation.following import FollowParams, Trail, WalkWatch, spot_behind


def test_spot_behind_walks_back_along_the_trail_round_a_corner() -> None:
    # the person walked east 2 m, then north 1 m; 1.5 m back along that is 0.5 m before
    # the corner, on the eastward leg
    trail = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0]])
    x, y, th = spot_behind(trail, robot_xy_m=(-3.0, 0.0), gap_m=1.5)
    assert (x, y) == pytest.approx((1.5, 0.0))
    assert th == pytest.approx(math.atan2(1.0, 0.5))  # facing the person at (2, 1)


def test_spot_behind_a_short_trail_is_on_the_line_to_the_robot() -> None:
    trail = np.array([[0.0, 0.0], [0.3, 0.0]])
    x, y, th = spot_behind(trail, robot_xy_m=(0.3, -4.0), gap_m=1.2)
    assert (x, y) == pytest.approx((0.3, -1.2))
    assert th == pytest.approx(math.pi / 2)


def test_spot_behind_stays_put_when_the_robot_is_near_enough() -> None:
    trail = np.array([[0.0, 0.0], [3.0, 0.0]])
    x, y, th = spot_behind(trail, robot_xy_m=(2.0, 0.5), gap_m=1.2)
    assert (x, y) == (2.0, 0.5)
    assert th == pytest.approx(math.atan2(-0.5, 1.0))


def test_spot_behind_needs_a_trail() -> None:
    with pytest.raises(ValueError, match="empty"):
        spot_behind(np.zeros((0, 2)), (0.0, 0.0), 1.0)


def test_trail_keeps_a_point_every_step() -> None:
    trail = Trail(step_m=0.5)
    for x in np.arange(0.0, 2.01, 0.1):
        trail.add(float(x), 0.0)
    assert len(trail) == 5  # 0, 0.5, 1.0, 1.5, 2.0
    assert trail.xy_m((2.2, 0.0))[-1].tolist() == [2.2, 0.0]


def _walk(watch: WalkWatch, times: np.ndarray, xs: np.ndarray) -> None:
    for t, x in zip(times, xs, strict=True):
        watch.update(float(t), float(x), 0.0)


def test_walk_watch_sets_off_after_min_travel_and_arrives_after_still_for() -> None:
    p = FollowParams(min_travel_m=1.0, still_for_s=3.0, still_radius_m=0.3)
    watch = WalkWatch(p)
    t = np.arange(0.0, 10.01, 0.5)
    x = np.minimum(t, 4.0) * 0.8  # walks 0.8 m/s for 4 s (3.2 m), then stands still
    _walk(watch, t[t <= 1.0], x[t <= 1.0])
    assert not watch.set_off  # 0.8 m so far
    _walk(watch, t[(t > 1.0) & (t <= 6.5)], x[(t > 1.0) & (t <= 6.5)])
    assert watch.set_off and watch.set_off_s == 1.5  # 1.2 m at 1.5 s
    assert watch.still_since_s() == 4.0
    assert not watch.arrived(6.5)  # still for 2.5 s
    watch.update(7.0, float(x[-1]), 0.0)
    assert watch.arrived(7.0)  # still since 4 s: 3 s
    _walk(watch, t[t > 7.0], x[t > 7.0])
    assert watch.arrived(10.0)  # the window kept is enough to tell


def test_walk_watch_a_person_who_never_walks_never_arrives() -> None:
    watch = WalkWatch(FollowParams())
    for k in range(100):
        watch.update(k * 0.5, 0.05 * (k % 2), 0.0)  # jitter on the spot
    assert not watch.set_off and not watch.arrived(50.0)


def test_walk_watch_a_pause_shorter_than_still_for_is_not_arrival() -> None:
    p = FollowParams(still_for_s=3.0)
    watch = WalkWatch(p)
    track = [(0.0, 0.0), (1.0, 1.0), (2.0, 2.0), (3.0, 2.0), (4.0, 2.0), (4.5, 2.0), (5.0, 3.0)]
    for t, x in track:
        watch.update(t, x, 0.0)
    assert watch.set_off and not watch.arrived(5.0)  # stood 2.5 s at x = 2, then walked on


def test_follow_params_reject_nonsense() -> None:
    with pytest.raises(ValueError, match="gap_m"):
        FollowParams(gap_m=0.0)
    with pytest.raises(ValueError, match="still_for_s"):
        FollowParams(still_for_s=math.nan)
