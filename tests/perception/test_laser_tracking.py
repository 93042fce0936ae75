"""Leg pairing, the laser person tracker and the context features on synthetic input."""

from __future__ import annotations

import numpy as np
import pytest

from skills.perception.laser.laser_boost import average_precision
from skills.perception.laser.laser_context import CONTEXT_FEATURES, context_features
from skills.perception.laser.laser_people import pair_legs
from skills.perception.laser.laser_segments import segment, valid_beams
from skills.perception.laser.laser_tracker import LaserTracker


def test_pairs_close_legs_and_keeps_a_lone_leg() -> None:
    legs = np.array([[2.0, 0.0], [2.0, 0.3], [5.0, 1.0]])
    p = pair_legs(legs, np.array([0.4, 0.2, 0.9]))
    assert p.xy_m.shape == (2, 2)
    pair = np.flatnonzero(p.legs[:, 1] >= 0)
    assert pair.shape[0] == 1
    np.testing.assert_allclose(p.xy_m[pair[0]], [2.0, 0.15])
    assert p.scores[pair[0]] == pytest.approx(0.3)
    lone = np.flatnonzero(p.legs[:, 1] < 0)[0]
    np.testing.assert_allclose(p.xy_m[lone], [5.0, 1.0])
    # the pair's covariance is wider along the line between the legs (y) than across it
    assert p.cov[pair[0], 1, 1] > p.cov[pair[0], 0, 0]
    assert pair_legs(np.zeros((0, 2)), np.zeros(0)).xy_m.shape == (0, 2)


def test_tracker_keeps_ids_through_crossing_and_a_missed_scan() -> None:
    tr = LaserTracker()
    ids_a, ids_b = set(), set()
    for k in range(40):
        t = 0.1 * k
        a = np.array([-2.0 + 1.0 * t, 0.5])  # walking +x at 1 m/s
        b = np.array([2.0 - 1.0 * t, -0.5])  # walking -x, passes a at t = 2 s, 1 m apart
        z = np.array([a, b]) if k != 15 else np.array([b])  # a missed once
        rep = tr.step(t, z, np.ones(z.shape[0]))
        for tid, xy in zip(rep.ids, rep.xy_m, strict=True):
            (ids_a if np.hypot(*(xy - a)) < 0.3 else ids_b).add(int(tid))
        if k >= 2:
            assert rep.ids.shape[0] == 2, k  # the missed person keeps its track
    assert len(ids_a) == 1 and len(ids_b) == 1 and ids_a != ids_b
    v = tr.x[np.argsort(tr.ids), 2]
    np.testing.assert_allclose(v, [1.0, -1.0], atol=0.1)


def test_tracker_confirms_and_forgets() -> None:
    tr = LaserTracker()
    assert tr.step(0.0, np.array([[1.0, 1.0]]), np.array([0.5])).ids.shape[0] == 0
    assert tr.step(0.1, np.array([[1.0, 1.0]]), np.array([0.5])).ids.shape[0] == 1
    assert tr.step(0.4, np.zeros((0, 2)), np.zeros(0)).ids.shape[0] == 1  # unseen 0.3 s
    assert tr.step(0.8, np.zeros((0, 2)), np.zeros(0)).ids.shape[0] == 0  # unseen 0.7 s
    tr.step(2.0, np.zeros((0, 2)), np.zeros(0))
    assert tr.x.shape[0] == 0
    with pytest.raises(ValueError, match="older"):
        tr.step(1.0, np.zeros((0, 2)), np.zeros(0))


def test_context_features_see_gaps_and_neighbours() -> None:
    n = 200
    a = np.linspace(-1.0, 1.0, n)
    r = np.full(n, 5.0)
    r[90:100] = 2.0  # an object in front of the wall
    r[100:104] = 0.0  # no returns just after it
    ok = valid_beams(r, 0.05, 10.0)
    seg = segment(r, a, ok, 0.1)
    f = context_features(seg, r)
    assert f.shape == (seg.count, len(CONTEXT_FEATURES))
    k = int(np.flatnonzero(np.abs(f[:, 0] - 2.0) < 0.1)[0])
    assert f[k, 1] == 0 and f[k, 2] == 4  # no gap before, 4 invalid beams after
    assert f[k, 3] == pytest.approx(3.0) and f[k, 4] == pytest.approx(3.0)  # the wall behind
    assert f[k, 5] > 2.0  # the wall segments' centroids are far


def test_average_precision() -> None:
    assert average_precision(np.array([0.9, 0.8, 0.1]), np.array([1, 0, 1]), 2) == pytest.approx(
        0.5 * (1.0 + 2.0 / 3.0)
    )
    assert average_precision(np.array([0.9]), np.array([1]), 4) == pytest.approx(0.25)
