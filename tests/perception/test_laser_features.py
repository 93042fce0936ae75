"""Segmentation, GDIF and Arras features on scans with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skills.perception.laser.laser_arras import ARRAS_FEATURES, NO_JUMP_M, arras_features
from skills.perception.laser.laser_gdif import gdif_features
from skills.perception.laser.laser_segments import segment, valid_beams


def _angles(n: int, inc: float = 0.01) -> np.ndarray:
    return -0.5 * inc * (n - 1) + inc * np.arange(n)


def test_segments_break_at_jumps_and_skip_invalid_beams() -> None:
    r = np.array([2.0, 2.01, 0.0, 2.02, 0.008, np.nan, 2.03, 3.0, 3.01, np.inf, 3.02, 1.0])
    a = _angles(r.shape[0])
    ok = valid_beams(r, 0.02, 10.0)
    assert ok.tolist() == [1, 1, 0, 1, 0, 0, 1, 1, 1, 0, 1, 1]
    seg = segment(r, a, ok)
    assert seg.count == 3
    assert [seg.segment_beams(k).tolist() for k in range(3)] == [[0, 1, 3, 6], [7, 8, 10], [11]]
    assert seg.origin_beams.tolist() == [0, 7, 11]
    assert np.all(np.isfinite(seg.xy))  # no error code or NaN became a point
    assert np.allclose(np.hypot(*seg.xy.T), r[seg.beams])


def test_error_codes_are_invalid_even_with_range_min_zero() -> None:
    r = np.array([0.006, 0.015, 0.5, 0.0])
    assert valid_beams(r, 0.0, 5.0).tolist() == [False, False, True, False]


def test_segment_gap_and_empty_scan() -> None:
    # same range but points far apart (a big angular hole): breaks only with gap_m
    r = np.full(4, 5.0)
    a = np.array([0.0, 0.01, 0.2, 0.21])
    ok = np.ones(4, bool)
    assert segment(r, a, ok).count == 1
    assert segment(r, a, ok, gap_m=0.3).count == 2
    empty = segment(r, a, np.zeros(4, bool))
    assert empty.count == 0 and empty.beams.shape == (0,)
    with pytest.raises(ValueError):
        segment(r, a[:3], ok)


def test_gdif_flat_wall_facing_the_baseline_is_zero() -> None:
    # wall x = 2: the origin at angle -alpha puts the baseline on the wall itself
    n = 2000
    a = np.linspace(-0.6, 0.6, n)
    r = 2.0 / np.cos(a)
    ok = np.ones(n, bool)
    alpha = math.asin(0.5 / (2.0 / math.cos(0.25)))
    o = int(np.argmin(np.abs(a + 0.25)))
    r[o] = 2.0 / math.cos(a[o])
    f, c = gdif_features(r, a, ok, np.array([o]))
    assert f.shape == (1, 45)
    assert np.abs(f).max() < 0.02
    assert abs(c[0, 0] - r[o] * math.cos(alpha)) < 0.05


def test_gdif_circle_around_sensor_matches_chord_depth() -> None:
    # every beam at range R: a beam's distance behind the chord is R - rho / cos(delta)
    n_beams = 3000
    a = np.linspace(-1.0, 1.0, n_beams)
    R = 1.5
    r = np.full(n_beams, R)
    ok = np.ones(n_beams, bool)
    o = 1000
    f, c = gdif_features(r, a, ok, np.array([o]), depth_m=2.0)
    alpha = math.asin(0.5 / R)
    rho = R * math.cos(alpha)
    assert np.allclose(np.hypot(*c[0]), rho)
    avg, mn, mx = f[0, :15], f[0, 15:30], f[0, 30:]
    centre = (np.arange(15) + 0.5) / 15 - 0.5  # line segment centres along the baseline [m]
    expect = R - np.hypot(rho, centre)
    assert np.allclose(avg, expect, atol=2e-3)
    assert np.all(mn <= avg + 1e-12) and np.all(avg <= mx + 1e-12)
    assert avg[7] == pytest.approx(R - rho, abs=2e-3)  # deepest at the middle


def test_gdif_clips_and_interpolates_sparse_beams() -> None:
    # far wall 8 m away, 3 beams under the baseline: every line segment still gets a value
    a = _angles(200, 0.03)
    r = np.full(200, 8.0)
    r[120:] = 12.0  # background far behind: clipped
    ok = np.ones(200, bool)
    f, _ = gdif_features(r, a, ok, np.array([118]), depth_m=1.0)
    assert np.all(np.isfinite(f))
    assert f.max() <= 0.5 and f.min() >= -0.5
    assert f[0, 14] == pytest.approx(0.5)  # the far end sees the clipped background
    # an invalid beam inside is not a point: the same features as with it interpolated over
    ok2 = ok.copy()
    ok2[100] = False
    g, _ = gdif_features(r, a, ok2, np.array([99]), depth_m=1.0)
    assert np.all(np.isfinite(g))


def test_gdif_many_origins_match_one_at_a_time() -> None:
    rng = np.random.default_rng(3)
    a = _angles(768, 0.00614)
    r = 2.0 + 2.0 * np.abs(np.sin(np.arange(768) / 40.0)) + 0.01 * rng.standard_normal(768)
    r[rng.choice(768, 60, replace=False)] = 0.0
    ok = valid_beams(r, 0.02, 11.0)
    seg = segment(r, a, ok)
    f_all, c_all = gdif_features(r, a, ok, seg.origin_beams)
    for k in (0, seg.count // 2, seg.count - 1):
        f1, c1 = gdif_features(r, a, ok, seg.origin_beams[k : k + 1])
        assert np.allclose(f1[0], f_all[k]) and np.allclose(c1[0], c_all[k])


def test_arras_features_of_a_circle_arc_and_a_line() -> None:
    # a leg: arc of radius 6 cm around (2, 0), seen from the sensor; then a straight wall
    t = np.linspace(math.pi - 1.0, math.pi + 1.0, 11)
    leg = np.column_stack([2.0 + 0.06 * np.cos(t), 0.06 * np.sin(t)])
    wall = np.column_stack([np.full(9, 4.0), np.linspace(0.5, 1.3, 9)])
    xy = np.vstack([leg, wall])
    r, a = np.hypot(*xy.T), np.arctan2(xy[:, 1], xy[:, 0])
    order = np.argsort(a)
    r, a = r[order], a[order]
    seg = segment(r, a, np.ones(r.shape[0], bool))
    assert seg.count == 2
    f, c = arras_features(seg)
    assert f.shape == (2, len(ARRAS_FEATURES))
    col = {name: f[:, i] for i, name in enumerate(ARRAS_FEATURES)}
    leg_k = int(np.argmin(np.hypot(*(c - [2.0, 0.0]).T)))
    wall_k = 1 - leg_k
    assert col["points"][leg_k] == 11 and col["points"][wall_k] == 9
    assert col["radius_m"][leg_k] == pytest.approx(0.06, abs=1e-6)
    assert col["circularity_m2"][leg_k] < 1e-10
    assert col["linearity_m2"][wall_k] < 1e-10
    assert col["width_m"][wall_k] == pytest.approx(0.8, abs=1e-9)
    assert col["mean_curvature_per_m"][leg_k] == pytest.approx(1 / 0.06, rel=1e-6)
    assert col["mean_curvature_per_m"][wall_k] == pytest.approx(0.0, abs=1e-9)
    assert col["mean_angle_diff_rad"][leg_k] == pytest.approx(0.2, abs=1e-9)
    assert col["boundary_length_m"][wall_k] == pytest.approx(0.8, abs=1e-9)
    assert col["boundary_regularity_m"][wall_k] == pytest.approx(0.0, abs=1e-7)
    std_wall = math.sqrt(sum((v - 0.9) ** 2 for v in np.linspace(0.5, 1.3, 9)) / 8)
    assert col["std_m"][wall_k] == pytest.approx(std_wall)
    assert col["jump_prev_m"][0] == NO_JUMP_M and col["jump_next_m"][1] == NO_JUMP_M
    gap = np.hypot(*(seg.xy[seg.start[1]] - seg.xy[seg.start[1] - 1]))
    assert col["jump_next_m"][0] == pytest.approx(gap) == col["jump_prev_m"][1]


def test_arras_single_point_segment_has_zero_shape() -> None:
    seg = segment(np.array([1.0, 3.0]), np.array([0.0, 0.01]), np.ones(2, bool))
    f, _ = arras_features(seg)
    assert f.shape == (2, 13)
    assert np.all(np.isfinite(f))
    assert f[0, 0] == 1 and f[0, 8] == 0.0


def test_gdif_invalid_beams_read_as_nothing_there_not_a_ramp() -> None:
    # a leg-like cluster at 3 m, then no returns, then a near object: the cleared gap reads
    # d/2 (nothing reflected), not an interpolation towards the near object
    a = _angles(400, 0.005)
    r = np.full(400, 1.0)
    r[200:206] = 3.0
    r[206:300] = 0.0
    ok = valid_beams(r, 0.02, 10.0)
    f, _ = gdif_features(r, a, ok, np.array([200]), depth_m=1.0)
    avg = f[0, :15]
    assert abs(avg[0]) < 0.02
    assert np.all(avg[3:] == pytest.approx(0.5))
