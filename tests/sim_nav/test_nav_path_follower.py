"""Pure-pursuit following driven through the diff-drive model."""

import math

import numpy as np
import pytest

from sim_adapters.sim.nav.diff_drive import DiffDriveLimits, DiffDriveState, step, wrap_angle
from sim_adapters.sim.nav.path_follower import PathFollower
from sim_adapters.sim.nav.planner import polyline_length_m

L_PATH = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 2.0]])


def _drive(follower, state, limits, dt_s=0.05, max_time_s=60.0):
    trace = [(state.x_m, state.y_m)]
    t = 0.0
    while t < max_time_s:
        v, w, done = follower.command(state.x_m, state.y_m, state.theta_rad)
        assert abs(v) <= follower.max_linear_mps + 1e-9
        assert abs(w) <= follower.max_angular_radps + 1e-9
        if done:
            return state, t, np.array(trace)
        state = step(state, v, w, dt_s, limits)
        trace.append((state.x_m, state.y_m))
        t += dt_s
    raise AssertionError(f"follower did not finish within {max_time_s} s")


def _distance_to_path(points, path):
    d = np.full(len(points), np.inf)
    for a, b in zip(path[:-1], path[1:], strict=True):
        ab = b - a
        t = np.clip(((points - a) @ ab) / (ab @ ab), 0.0, 1.0)
        d = np.minimum(d, np.hypot(*(points - (a + t[:, None] * ab)).T))
    return d


def test_follows_l_shaped_path_to_goal_pose():
    limits = DiffDriveLimits()
    follower = PathFollower(L_PATH, math.pi, max_linear_mps=0.6, max_angular_radps=1.2)
    assert follower.remaining_m == pytest.approx(5.0)
    start = DiffDriveState(0.0, 0.0, math.pi / 2)  # facing away from the path: turns first
    final, t, trace = _drive(follower, start, limits)
    assert math.hypot(final.x_m - 3.0, final.y_m - 2.0) <= follower.tolerance_m
    assert abs(wrap_angle(final.theta_rad - math.pi)) <= follower.tolerance_rad
    assert final.v_mps == pytest.approx(0.0, abs=0.05)
    # Bounded time: 5 m at 0.6 m/s is 8.3 s, plus turning and ramps.
    assert 5.0 / 0.6 < t < 20.0
    # Cuts the corner a little (lookahead) but stays close to the path.
    assert np.max(_distance_to_path(trace, L_PATH)) < 0.3
    assert follower.progress_m == pytest.approx(polyline_length_m(L_PATH))
    assert follower.remaining_m == pytest.approx(0.0)
    assert follower.command(final.x_m, final.y_m, final.theta_rad) == (0.0, 0.0, True)


def test_progress_advances_monotonically():
    follower = PathFollower(L_PATH, None)
    state = DiffDriveState(0.0, 0.0, 0.0)
    limits = DiffDriveLimits()
    last = 0.0
    for _ in range(80):
        v, w, done = follower.command(state.x_m, state.y_m, state.theta_rad)
        assert follower.progress_m >= last
        last = follower.progress_m
        state = step(state, v, w, 0.05, limits)
    assert 1.0 < follower.progress_m < 3.5
    assert follower.remaining_m == pytest.approx(5.0 - follower.progress_m)


def test_turns_in_place_when_heading_error_is_large():
    follower = PathFollower(L_PATH, None)
    v, w, done = follower.command(0.0, 0.0, math.pi)  # facing backwards
    assert v == 0.0 and abs(w) > 0.5 and not done


def test_no_goal_heading_finishes_on_position():
    follower = PathFollower(np.array([[0.0, 0.0], [1.0, 0.0]]), None)
    final, t, _ = _drive(follower, DiffDriveState(0.0, 0.0, 0.0), DiffDriveLimits())
    assert math.hypot(final.x_m - 1.0, final.y_m) <= follower.tolerance_m
    assert t < 5.0


def test_bad_path():
    with pytest.raises(ValueError, match="path_m"):
        PathFollower(np.zeros((3, 3)), None)


def test_path_ahead_samples_from_the_progress_to_the_lookout_distance():
    f = PathFollower(np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]]), None)
    pts = f.path_ahead(1.0, 5)
    assert pts is not None
    np.testing.assert_allclose(pts, [[0.0, 0.0], [0.25, 0.0], [0.5, 0.0], [0.75, 0.0], [1.0, 0.0]])
    # Around the corner, and clipped at the path's end.
    far = f.path_ahead(10.0, 3)
    assert far is not None
    np.testing.assert_allclose(far, [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]])


def test_path_ahead_is_none_at_the_end_of_the_path():
    assert PathFollower(np.array([[1.0, 1.0]]), None).path_ahead(1.0, 5) is None


def test_point_ahead_walks_along_the_path_from_its_nearest_point_and_stops_at_the_end() -> None:
    from skills.driving import point_ahead

    path = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]])
    assert np.allclose(point_ahead(path, np.array([1.0, 0.1]), 0.5), [1.5, 0.0], atol=0.02)
    assert np.allclose(point_ahead(path, np.array([1.8, 0.0]), 1.0), [2.0, 0.8], atol=0.02)
    assert np.allclose(point_ahead(path, np.array([2.0, 1.9]), 1.0), [2.0, 2.0])  # the goal
    assert point_ahead(np.zeros((0, 2)), np.array([0.0, 0.0]), 1.0) is None
