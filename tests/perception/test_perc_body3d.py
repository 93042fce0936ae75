"""3D body parts from depth, the body centre and the flat-"person" test."""

from __future__ import annotations

import math

import numpy as np
import pytest
from perception_helpers import IDENTITY, K, depth_of, keypoints_at, level_camera, project

from skills.perception.camera.body3d import Body3D, body_parts_3d, keypoint_depths
from skills.perception.camera.flat_filter import (
    FlatFilter,
    depth_relief_m,
    depth_spread_m,
    plane_parts,
    surround_gap_m,
    surround_gaps_m,
)


def grid_points(z_m: np.ndarray) -> np.ndarray:
    """18 optical-frame points on a 3 x 6 grid (0.15 m apart) at depths ``z_m``."""
    x = np.tile([-0.15, 0.0, 0.15], 6)
    y = np.repeat(np.linspace(-0.6, 0.6, 6), 3)
    return np.stack([x, y, z_m], axis=1)


def test_parts_back_project_onto_a_wall_and_the_centre_is_their_mean() -> None:
    depth = depth_of(lambda u, v: np.full_like(u, 2.0))
    pts = grid_points(np.full(18, 2.0))
    kp = keypoints_at(project(pts))
    body = body_parts_3d(kp, depth, K, IDENTITY)
    assert np.allclose(body.parts_m, pts, atol=0.01)
    assert np.allclose(body.centre_m, pts.mean(axis=0), atol=0.005)
    assert body.n_parts == 18 and body.range_m == pytest.approx(2.0)


def test_parts_go_into_the_map_frame_with_the_camera_pose() -> None:
    # A camera 1.25 m up at (1, 2) looking along +y: a point 3 m ahead on the optical axis
    # is at (1, 5, 1.25) in the map.
    depth = depth_of(lambda u, v: np.full_like(u, 3.0))
    kp = keypoints_at(np.tile([[K.cx_px, K.cy_px]], (18, 1)))
    body = body_parts_3d(kp, depth, K, level_camera(1.0, 2.0, math.pi / 2))
    assert body.centre_m == pytest.approx([1.0, 5.0, 1.25], abs=1e-6)


def test_missing_keypoints_and_holes_and_background_are_left_out() -> None:
    # The body at 2 m covers the left half of the image; the wall behind at 4 m.
    depth = depth_of(lambda u, v: np.where(u < 160, 2.0, 4.0))
    depth[50:60, 50:60] = np.nan  # a hole the size of a window
    uv = np.full((18, 2), 100.0)
    uv[0] = (55, 55)  # in the hole
    uv[1] = (250, 120)  # on the wall: an outlier more than 1 m behind
    kp = keypoints_at(uv)
    kp[2, 2] = 0.0  # not detected
    body = body_parts_3d(kp, depth, K, IDENTITY)
    assert math.isnan(body.parts_m[0, 0]) and math.isnan(body.parts_m[2, 0])
    assert not body.inliers[[0, 1, 2]].any() and body.n_parts == 15
    assert body.centre_m[2] == pytest.approx(2.0)


def test_a_keypoint_on_a_depth_edge_reads_the_nearer_surface() -> None:
    depth = depth_of(lambda u, v: np.where(u < 101, 2.0, 3.5))
    kp = keypoints_at(np.tile([[100.0, 120.0]], (18, 1)))  # 2 of the 5 columns are the body
    assert keypoint_depths(kp, depth) == pytest.approx(np.full(18, 2.0))


def test_bad_arrays_are_refused() -> None:
    with pytest.raises(ValueError, match="keypoints"):
        body_parts_3d(np.zeros((17, 3)), np.ones((240, 320)), K, IDENTITY)
    with pytest.raises(ValueError, match="depth image"):
        body_parts_3d(np.zeros((18, 3)), np.ones((0, 0)), K, IDENTITY)


def relief_case(z_m: np.ndarray, noise_m: float = 0.0, seed: int = 0):  # type: ignore[no-untyped-def]
    pts = grid_points(z_m)
    depth = np.full((240, 320), np.nan, dtype=np.float32)
    uv = project(pts)
    rng = np.random.default_rng(seed)
    for (u, v), z in zip(uv, z_m, strict=True):
        ui, vi = round(u), round(v)
        depth[vi - 2 : vi + 3, ui - 2 : ui + 3] = z + noise_m * rng.standard_normal((5, 5))
    return body_parts_3d(keypoints_at(uv), depth, K, IDENTITY)


def test_a_frontal_picture_is_flat_and_a_body_is_not() -> None:
    flt = FlatFilter()
    picture = relief_case(np.full(18, 3.0), noise_m=0.004)
    assert depth_relief_m(picture) < 0.003 and flt.is_flat(picture)
    # A body: nose and chest 8-10 cm nearer than the shoulders and hips (made-up relief).
    relief = np.tile([0.0, -0.09, 0.0], 6) + np.repeat([0.0, 0.04, 0.0, 0.03, 0.0, -0.03], 3)
    person = relief_case(3.0 + relief, noise_m=0.004)
    assert depth_relief_m(person) > 0.02 and not flt.is_flat(person)


def test_an_oblique_picture_is_flat_though_its_depths_spread() -> None:
    pts_x = np.tile([-0.15, 0.0, 0.15], 6)
    picture = relief_case(3.0 + pts_x * math.tan(math.radians(50)))  # turned 50 deg
    assert depth_spread_m(picture) > 0.1  # seed 001's plain variance would call it a body
    assert depth_relief_m(picture) < 0.005 and FlatFilter().is_flat(picture)


def test_a_body_along_the_line_of_sight_is_not_flat() -> None:
    # Parts stacked along the optical axis (a profile seen end-on): no display plane fits.
    z = 3.0 + np.tile([-0.12, 0.0, 0.12], 6)
    pts = grid_points(z)
    pts[:, 0] = 0.002 * np.arange(18)  # nearly one image column
    depth = np.full((240, 320), np.nan, dtype=np.float32)
    uv = project(pts)
    for (u, v), zz in zip(uv, z, strict=True):
        depth[round(v), round(u)] = zz
    body = body_parts_3d(keypoints_at(uv), depth, K, IDENTITY, half_px=0)
    assert depth_relief_m(body) > 0.05 and not FlatFilter().is_flat(body)


def test_too_few_parts_are_not_called_flat_and_the_threshold_grows_with_range() -> None:
    pts = grid_points(np.full(18, 2.0))
    kp = keypoints_at(project(pts))
    kp[3:, 2] = 0.0
    body = body_parts_3d(kp, depth_of(lambda u, v: np.full_like(u, 2.0)), K, IDENTITY)
    assert body.n_parts == 3 and not FlatFilter().is_flat(body)
    f = FlatFilter(min_relief_m=0.01, noise_ratio=1.0, depth_noise_per_m=1e-3)
    assert f.threshold_m(0.0) == pytest.approx(0.01) and f.threshold_m(4.0) == pytest.approx(0.026)


def surround_case(body_z_m: float, wall_z_m: float, nearer_beside: bool = False):  # type: ignore[no-untyped-def]
    """A flat-faced body (its 18 parts on one plane) at ``body_z_m`` before a wall at
    ``wall_z_m``; optionally someone nearer (1.5 m) just right of it."""
    pts = grid_points(np.full(18, body_z_m))
    uv = project(pts)
    depth = np.full((240, 320), wall_z_m, dtype=np.float32)
    u0, u1 = int(uv[:, 0].min()) - 6, int(uv[:, 0].max()) + 7
    v0, v1 = int(uv[:, 1].min()) - 6, int(uv[:, 1].max()) + 7
    depth[v0:v1, u0:u1] = body_z_m
    if nearer_beside:
        depth[:, u1 + 12 :] = 1.5
    kp = keypoints_at(uv)
    return body_parts_3d(kp, depth, K, IDENTITY), kp, depth


def test_the_surround_of_a_picture_lies_on_its_plane_and_a_real_body_stands_off_it() -> None:
    flt = FlatFilter()
    picture, kp, depth = surround_case(3.0, 3.0)
    gap = surround_gap_m(picture, kp, depth, K.fx_px)
    assert gap == pytest.approx(0.0, abs=0.01) and flt.is_flat(picture, gap)
    # A real person whose parts happen to be coplanar (no relief) 1 m before the wall: the
    # relief alone calls them flat, the surround does not.
    person, kp, depth = surround_case(2.0, 3.0)
    gap = surround_gap_m(person, kp, depth, K.fx_px)
    assert gap == pytest.approx(1.0, abs=0.02)
    assert flt.is_flat(person) and not flt.is_flat(person, gap)
    # Someone nearer beside the picture (a surround point in front) does not make it real.
    picture, kp, depth = surround_case(3.0, 3.0, nearer_beside=True)
    gap = surround_gap_m(picture, kp, depth, K.fx_px)
    assert gap == pytest.approx(0.0, abs=0.01) and flt.is_flat(picture, gap)


def test_with_the_surround_fewer_parts_suffice_and_holes_fall_back_to_the_relief() -> None:
    flt = FlatFilter()
    picture, kp, depth = surround_case(3.0, 3.0)
    weak = kp.copy()
    weak[4:, 2] = 0.0  # only 4 parts seen: too few for the relief alone
    body = body_parts_3d(weak, depth, K, IDENTITY)
    gap = surround_gap_m(body, weak, depth, K.fx_px)
    assert body.n_parts == 4 and not flt.is_flat(body) and flt.is_flat(body, gap)
    body, kp, depth = surround_case(3.0, 5.0)
    depth[depth == 5.0] = np.nan  # the surround reads nothing (out of range, holes)
    gap = surround_gap_m(body, kp, depth, K.fx_px)
    assert math.isnan(gap) and flt.is_flat(body, gap)  # the relief alone decides


def test_is_flat_in_reads_the_surround_from_the_depth_image() -> None:
    flt = FlatFilter()
    picture, kp, depth = surround_case(3.0, 3.0)
    assert flt.is_flat_in(picture, kp, depth, K.fx_px)
    person, kp, depth = surround_case(2.0, 3.0)
    assert not flt.is_flat_in(person, kp, depth, K.fx_px)
    relief = np.tile([0.0, -0.09, 0.0], 6) + np.repeat([0.0, 0.04, 0.0, 0.03, 0.0, -0.03], 3)
    body = relief_case(3.0 + relief, noise_m=0.004)  # relief far above: no surround needed
    assert not flt.is_flat_in(body, keypoints_at(np.zeros((18, 2))), np.zeros((1, 1)), K.fx_px)


def test_the_surround_gap_limit_grows_with_the_sensor_noise() -> None:
    flt = FlatFilter()
    assert flt.max_gap_at(0.0) == pytest.approx(0.07)
    assert flt.max_gap_at(4.0) == pytest.approx(0.07 + 3 * 1.5e-3 * 16)


def test_finite_median_is_numpys_nanmedian() -> None:
    from skills.perception.camera.body3d import finite_median

    rng = np.random.default_rng(3)
    for n in range(1, 20):
        x = rng.normal(2.0, 1.0, n)
        x[rng.random(n) < 0.3] = np.nan
        want = float(np.nanmedian(x)) if np.isfinite(x).any() else math.nan
        got = finite_median(x)
        assert got == want or (math.isnan(got) and math.isnan(want))
    assert math.isnan(finite_median(np.zeros(0)))


def test_a_picture_partly_hidden_by_someone_in_front_stays_flat() -> None:
    """Three of its parts read a person a metre nearer (a least-squares plane tilts toward
    them and hides them among the good parts): the plane most parts agree on leaves them out,
    and the surround is read beside that plane."""
    pts_x = np.tile([-0.15, 0.0, 0.15], 6)
    z = 3.0 + pts_x * math.tan(math.radians(30))
    z[[6, 11, 12]] = 2.0
    picture = relief_case(z)
    relief, parts = plane_parts(picture)
    assert relief < 0.005 and parts.sum() == 15 and not parts[[6, 11, 12]].any()
    assert FlatFilter().is_flat(picture)
    # A body with its arms held forward keeps its relief once they are left out.
    relief_z = np.tile([0.0, -0.09, 0.0], 6) + np.repeat([0.0, 0.04, 0.0, 0.03, 0.0, -0.03], 3)
    relief_z[[3, 4, 6, 7]] = -0.5
    person = relief_case(3.0 + relief_z, noise_m=0.004)
    assert depth_relief_m(person) > 0.02 and not FlatFilter().is_flat(person)


def test_one_side_showing_the_room_behind_makes_a_body_real() -> None:
    """A coplanar body 2.5 m away and 1 m before the wall, with a neighbour at its own depth
    touching its right side and something at its depth above it: most surround points lie on
    its plane (the overall gap is 0, which alone would call it a picture), but the left side
    shows the wall 1 m behind."""
    flt = FlatFilter()
    body, kp, depth = surround_case(2.5, 3.5)
    uv = project(grid_points(np.full(18, 2.5)))
    depth[:, int(uv[:, 0].max()) + 7 :] = 2.5
    depth[: int(uv[:, 1].min()) - 6, :] = 2.5
    gap, side, points = surround_gaps_m(body, kp, depth, K.fx_px)
    assert gap == pytest.approx(0.0, abs=0.01) and side == pytest.approx(1.0, abs=0.02)
    assert points == 37  # 18 parts' rows each side and one above
    assert flt.is_flat(body, gap) and not flt.is_flat(body, gap, side)
    assert not flt.is_flat_in(body, kp, depth, K.fx_px)
    # A picture: every side on its plane.
    picture, kp, depth = surround_case(3.0, 3.0)
    gap, side, _ = surround_gaps_m(picture, kp, depth, K.fx_px)
    assert abs(gap) < 0.01 and abs(side) < 0.01 and flt.is_flat_in(picture, kp, depth, K.fx_px)


def test_a_single_surround_point_on_the_plane_is_a_surround() -> None:
    """Only the point above the body has a depth reading (left and right: holes): its gap is
    the surround's, so a picture of 4 parts is flat (the relief alone needs 6)."""
    picture, kp, depth = surround_case(3.0, 3.0)
    weak = kp.copy()
    weak[4:, 2] = 0.0
    body = body_parts_3d(weak, depth, K, IDENTITY)
    uv = weak[:4, :2]
    depth[:, : int(uv[:, 0].min()) - 3] = np.nan
    depth[:, int(uv[:, 0].max()) + 4 :] = np.nan
    gap, side, points = surround_gaps_m(body, weak, depth, K.fx_px)
    assert gap == pytest.approx(0.0, abs=0.01) and side == gap and points == 1
    assert FlatFilter().is_flat_in(body, weak, depth, K.fx_px)
    # One point is weak evidence: a relief between 1 and 3 thresholds is flat with 3 surround
    # points, not with 1.
    noisy = relief_case(np.full(18, 3.0), noise_m=0.004)
    r = depth_relief_m(noisy)
    assert 0.0 < r < 0.003
    mid = FlatFilter(min_relief_m=r / 2.0, noise_ratio=0.0)
    assert mid.is_flat(noisy, 0.0, 0.0, surround_points=3)
    assert not mid.is_flat(noisy, 0.0, 0.0, surround_points=1)
    depth[:] = np.nan  # no surround at all: the relief alone, too few parts
    assert math.isnan(surround_gaps_m(body, weak, depth, K.fx_px)[0])


def test_a_picture_of_six_parts_with_one_hidden_keeps_five() -> None:
    """Six parts seen, one reading someone 0.9 m nearer: the plane most parts agree on keeps
    the other five (at least TRIM_FROM = 4 must remain), so the relief is the picture's."""
    z = np.full(18, 2.0)
    picture = relief_case(z)
    conf = picture.confidence.copy()
    conf[6:] = 0.0  # six parts seen
    optical = picture.optical_m.copy()
    optical[1, 2] = 1.1
    inl = conf > 0
    body = Body3D(picture.parts_m, optical, inl, picture.centre_m, conf)
    relief, parts = plane_parts(body)
    assert relief < 0.002 and int(parts.sum()) == 5 and not parts[1]
    assert FlatFilter().is_flat(body, 0.0, 0.0)
    assert not FlatFilter().is_flat(body)  # without a surround: 5 parts are too few
