"""The camera's geometry: pose on the head, pinhole projection and depth of walls and floor."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sim_camera_helpers import back_project, body, camera_of, patch, project, room, shoot

from sim_adapters.sim.sensors.camera import camera_view


def test_wall_straight_ahead_reads_its_distance() -> None:
    cam = camera_of(room(6.0, 6.0))
    frame = shoot(cam, [], at=(1.0, 3.0, 0.0))
    k = frame.intrinsics
    wall_m = 6.0 - 0.06 - 1.0  # inner face of the east wall (0.12 m thick) from the camera
    centre = patch(frame.depth_m, k.cx_px, k.cy_px, half=3)
    assert abs(float(np.nanmedian(centre)) - wall_m) < 0.03
    # A frontal wall has the same optical depth across the image (not the same range).
    assert abs(float(np.nanmedian(patch(frame.depth_m, 20, k.cy_px, 3))) - wall_m) < 0.03


def test_floor_and_ceiling_back_project_onto_their_planes_at_any_tilt() -> None:
    cam = camera_of(room(12.0, 10.0))
    for tilt in (-0.5, -0.2, 0.0, 0.3, 0.55):
        frame = shoot(cam, [], at=(2.0, 5.0, 0.3), tilt_rad=tilt)
        h, w = frame.depth_m.shape
        u, v = np.meshgrid(np.arange(0, w, 7), np.arange(0, h, 7))
        pts = back_project(frame, u.ravel(), v.ravel())
        ok = np.isfinite(pts[:, 2])
        assert ok.sum() > 100, tilt
        z = pts[ok, 2]
        on_floor = np.abs(z) < 0.05
        on_ceiling = np.abs(z - 2.5) < 0.05
        on_wall = (np.abs(pts[ok, 0] - 11.94) < 0.08) | (np.abs(pts[ok, 1] - 9.94) < 0.08)
        on_wall |= (np.abs(pts[ok, 0] - 0.06) < 0.08) | (np.abs(pts[ok, 1] - 0.06) < 0.08)
        # Every reading lies on a surface of the empty room.
        assert np.mean(on_floor | on_ceiling | on_wall) > 0.99, tilt
        if tilt < -0.1:
            assert on_floor.mean() > 0.3, tilt
        if tilt > 0.2:
            assert on_ceiling.mean() > 0.3, tilt


def test_camera_pose_from_robot_and_head() -> None:
    view = camera_view(1.0, 2.0, 0.3, 0.5, 0.0, 1.25)
    assert view.position_m == pytest.approx([1.0, 2.0, 1.25])
    forward = view.rotation[:, 2]
    assert forward == pytest.approx([math.cos(0.8), math.sin(0.8), 0.0])
    assert view.rotation[:, 1] == pytest.approx([0.0, 0.0, -1.0])  # image down is down
    assert np.linalg.det(view.rotation) == pytest.approx(1.0)
    tilted = camera_view(1.0, 2.0, 0.0, 0.0, 0.4, 1.25)
    assert tilted.rotation[:, 2] == pytest.approx([math.cos(0.4), 0.0, math.sin(0.4)])
    # The optical centre sits above the tilt axis, so tilting moves it back and down.
    assert tilted.position_m[0] < 1.0 and tilted.position_m[2] < 1.25


def test_frame_pose_maps_optical_to_map() -> None:
    cam = camera_of(room())
    person = body(3.5, 3.0, math.pi)
    frame = shoot(cam, [person], at=(1.0, 3.0, 0.0), pan_rad=0.2)
    m = frame.camera_pose.matrix()
    assert m[:3, 3] == pytest.approx([1.0, 3.0, 1.25])
    assert m[:3, 2] == pytest.approx([math.cos(0.2), math.sin(0.2), 0.0])
    # Panned left by 0.2 rad, a person straight ahead of the base appears right of centre.
    u, _, _ = project(frame, np.array([3.5, 3.0, 1.3]))
    assert u > frame.intrinsics.cx_px + 0.15 * frame.intrinsics.fx_px


def test_intrinsics_from_the_spec() -> None:
    cam = camera_of(room(camera={"width_px": 160, "height_px": 120, "hfov_deg": 70.0}))
    frame = shoot(cam, [])
    k = frame.intrinsics
    assert (k.width_px, k.height_px) == (160, 120)
    assert frame.rgb.shape == (120, 160, 3) and frame.depth_m.shape == (120, 160)
    assert k.fx_px == pytest.approx(80.0 / math.tan(math.radians(35.0)))
    given = {"fx_px": 300.0, "fy_px": 290.0, "cx_px": 150.0, "cy_px": 110.0}
    k2 = shoot(camera_of(room(camera=given)), []).intrinsics
    assert (k2.fx_px, k2.fy_px, k2.cx_px, k2.cy_px) == (300.0, 290.0, 150.0, 110.0)


def test_incomplete_intrinsics_are_refused() -> None:
    with pytest.raises(ValueError, match="fx_px, fy_px, cx_px, cy_px"):
        room(camera={"fx_px": 300.0})
    with pytest.raises(ValueError, match="depth_min_m"):
        room(camera={"depth_min_m": 3.0, "depth_max_m": 2.0})


def test_depth_range_and_holes() -> None:
    cam = camera_of(room(12.0, 6.0))
    frame = shoot(cam, [], at=(1.0, 3.0, 0.0))
    d = frame.depth_m
    k = frame.intrinsics
    # The far wall is 10.9 m away: beyond the 6 m range, no reading.
    assert np.isnan(patch(d, k.cx_px, k.cy_px, 3)).all()
    finite = d[np.isfinite(d)]
    assert finite.min() >= 0.4 - 0.05 and finite.max() <= 6.0 + 0.3  # 5.5 sigma at 6 m
    # Random holes: about the configured fraction of the near floor.
    floor = d[200:, :]
    assert 0.001 < np.isnan(floor).mean() < 0.03


def test_depth_holes_along_depth_edges() -> None:
    cam = camera_of(room(6.0, 6.0, camera={"depth_hole_fraction": 0.0}))
    person = body(3.0, 3.0, math.pi)
    frame = shoot(cam, [person], at=(1.0, 3.0, 0.0))
    d = frame.depth_m
    row = d[150, :]
    # Along a row through the legs: person (~2 m) and wall (~4.9 m) with holes between.
    near = np.flatnonzero(np.nan_to_num(row, nan=99.0) < 2.5)
    assert near.size > 10
    left, right = near.min(), near.max()
    assert np.isnan(row[left - 2 : left]).all() and np.isnan(row[right + 1 : right + 3]).all()
    assert np.isfinite(row[5:40]).all()  # plain wall: no holes without an edge
