"""Known-answer tests of the laser modality of the people tracker: the gates, the optimal
assignment, no birth from the laser, and a named person kept while out of the camera's view."""

from __future__ import annotations

import math

import numpy as np
import pytest

from world_model import PeopleModel, PersonObservation, Pose2D
from world_model.assignment import gated_assignment as assign
from world_model.laser_association import gated_distances
from world_model.people_tracker import PeopleTracker, TrackerConfig

RED = (45.0, 60.0, 40.0)
GREY = (55.0, 0.0, 0.0)
BLUE = (35.0, 20.0, -60.0)
LASER_COV = np.diag([0.1**2, 0.1**2])


def cam(x: float, y: float, upper=RED, lower=GREY) -> PersonObservation:  # type: ignore[no-untyped-def]
    return PersonObservation(pose=Pose2D(x, y), upper_lab=upper, lower_lab=lower, source="test")


def laser(*xy: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    z = np.array(xy, dtype=np.float64).reshape(-1, 2)
    return z, np.tile(LASER_COV, (z.shape[0], 1, 1))


def test_the_mahalanobis_and_the_metric_gate() -> None:
    eye = np.eye(2)[None]
    # S = 0.25 I + 0.25 I: d2 = 1 / 0.5 = 2 <= 9.21, distance 1.0 <= 1.0
    d = gated_distances(np.array([[1.0, 0.0]]), 0.25 * eye, np.zeros((1, 2)), 0.25 * eye, 9.21, 1.0)
    assert d[0, 0] == pytest.approx(1.0)
    # S = 0.02 I: d2 = 0.25 / 0.02 = 12.5 > 9.21 although only 0.5 m away
    d = gated_distances(np.array([[0.5, 0.0]]), 0.01 * eye, np.zeros((1, 2)), 0.01 * eye, 9.21, 1.0)
    assert math.isinf(d[0, 0])
    # a wide prediction (P = 4 I) passes Mahalanobis at 1.5 m but not the 1 m metric gate
    d = gated_distances(np.array([[1.5, 0.0]]), 0.01 * eye, np.zeros((1, 2)), 4.0 * eye, 9.21, 1.0)
    assert math.isinf(d[0, 0])
    # an elongated covariance: along its long axis 0.8 m is inside, across it outside
    p = np.array([[[0.25, 0.0], [0.0, 0.01]]])
    z = np.array([[0.8, 0.0], [0.0, 0.8]])
    d = gated_distances(z, np.zeros((2, 2, 2)), np.zeros((1, 2)), p, 9.21, 1.0)
    assert d[0, 0] == pytest.approx(0.8) and math.isinf(d[1, 0])


def test_the_assignment_is_optimal_not_greedy_and_never_crosses_a_gate() -> None:
    inf = math.inf
    # greedy would take (0, 0) at 1.0 and leave row 1 without a track
    assert sorted(assign(np.array([[1.0, 2.0], [1.2, inf]]))) == [(0, 1), (1, 0)]
    assert assign(np.array([[inf, inf]])) == []
    assert assign(np.zeros((0, 3))) == []
    # more observations than tracks: the nearest takes the track
    assert assign(np.array([[0.4], [0.1], [inf]])) == [(1, 0)]


def _named_walker(model: PeopleModel, tracker: PeopleTracker) -> int:
    """Anna walks along +x at 1 m/s, seen by the camera for 2 s; named."""
    anna = None
    for k in range(21):
        (anna,) = tracker.step([cam(0.1 * k, 0.0)], 0.1 * k)
    assert anna is not None
    model.identify(anna, name="Anna", t_s=2.0)
    return anna


def test_laser_keeps_a_named_walker_out_of_view_and_the_camera_finds_the_same_track() -> None:
    rng = np.random.default_rng(7)
    seen_again = {}
    for with_laser in (True, False):
        model = PeopleModel()
        tracker = PeopleTracker(model)
        anna = _named_walker(model, tracker)
        # 6 s out of the camera's view, still walking; the laser (15 Hz) sees her and a chair
        for k in range(1, 91):
            t = 2.0 + k / 15.0
            x = 2.0 + (t - 2.0) * 1.0
            if with_laser:
                z, r = laser((x + rng.normal(0, 0.05), rng.normal(0, 0.05)), (x + 3.0, 2.0))
                got = tracker.step_laser(z, r, t)
                assert got == [anna, None]  # the chair's legs are outside every gate
        # back in view at x = 8.2, seen from behind in poor light: no colour, no face
        (seen_again[with_laser],) = tracker.step(
            [PersonObservation(pose=Pose2D(8.2, 0.05), source="test")], 8.2
        )
        if with_laser:
            track = model.get(anna)
            assert track.name == "Anna"
            assert abs(track.pose.x_m - 8.2) < 0.3
            assert track.velocity_mps is not None and 0.7 < track.velocity_mps[0] < 1.3
            assert len(model) == 1  # no track from the chair
    assert seen_again[True] == anna
    # without the laser she was lost after coast_s and nothing but appearance can take her
    assert seen_again[False] != anna and seen_again[False] is not None


def test_laser_starts_no_track_and_ignores_far_and_lost_tracks() -> None:
    model = PeopleModel()
    tracker = PeopleTracker(model)
    z, r = laser((1.0, 1.0), (2.0, 2.0))
    assert tracker.step_laser(z, r, 0.0) == [None, None]
    assert len(model) == 0
    anna = _named_walker(model, tracker)
    z, r = laser((5.0, 5.0))
    assert tracker.step_laser(z, r, 2.1) == [None]  # outside the gates
    assert len(model) == 1
    # lost: unseen for longer than coast_s (2 s); the laser does not re-identify
    z, r = laser((2.3, 0.0))
    assert tracker.step_laser(z, r, 4.5) == [None]
    assert model.get(anna).last_seen_s == pytest.approx(2.0)


def test_two_walkers_two_laser_points_go_to_the_nearest_tracks() -> None:
    model = PeopleModel()
    tracker = PeopleTracker(model)
    a = b = None
    for k in range(10):
        a, b = tracker.step([cam(0.0, 0.0), cam(0.0, 0.7, upper=BLUE)], 0.1 * k)
    z, r = laser((0.05, 0.65), (0.02, -0.03))
    assert tracker.step_laser(z, r, 1.0) == [b, a]


def test_laser_hold_limits_how_long_the_laser_alone_keeps_a_track() -> None:
    model = PeopleModel()
    tracker = PeopleTracker(model, TrackerConfig(laser_hold_s=3.0))
    anna = _named_walker(model, tracker)
    got = []
    for k in range(1, 41):  # standing at x = 2 m, laser only, 10 Hz for 4 s
        z, r = laser((2.0, 0.0))
        got.append(tracker.step_laser(z, r, 2.0 + 0.1 * k)[0])
    assert got[:29] == [anna] * 29  # up to 3 s after the camera's last frame
    assert set(got[31:]) == {None}


def test_camera_only_results_are_unchanged_by_empty_laser_updates() -> None:
    """The camera path is the same code with or without laser calls that carry nothing: ids,
    poses, covariances and velocities match exactly on a crossing with noise and a miss."""
    runs = []
    for interleave in (False, True):
        rng = np.random.default_rng(11)
        model = PeopleModel()
        tracker = PeopleTracker(model)
        ids = []
        for k in range(80):
            t = 0.1 * k
            xa, xb = -3.0 + t, 3.0 - t
            na, nb = rng.normal(0, 0.1, 2), rng.normal(0, 0.1, 2)
            frame = [cam(xb + nb[0], 0.1 + nb[1], upper=BLUE), cam(xa + na[0], -0.1 + na[1])]
            if 30 <= k < 55:
                frame = frame[:1]  # one person unseen for 2.5 s
            ids.append(tuple(tracker.step(frame, t)))
            if interleave:
                assert tracker.step_laser(np.zeros((0, 2)), np.zeros((0, 2, 2)), t + 0.05) == []
        runs.append(
            (ids, [(tr.id, tr.pose, tr.pose_cov.tolist(), tr.velocity_mps) for tr in model.all()])
        )
    assert runs[0] == runs[1]


def test_bad_laser_input_is_a_value_error() -> None:
    tracker = PeopleTracker(PeopleModel())
    with pytest.raises(ValueError, match="2 positions but 1 covariances"):
        tracker.step_laser(np.zeros((2, 2)), np.zeros((1, 2, 2)), 0.0)
    with pytest.raises(ValueError, match="finite"):
        tracker.step_laser(np.array([[np.nan, 0.0]]), np.zeros((1, 2, 2)), 0.0)
