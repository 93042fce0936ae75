"""Synthetic keypoints, depth images and cameras for the perception unit tests."""

from __future__ import annotations

import math

import numpy as np

from executive.port import CameraIntrinsics, Pose3D

K = CameraIntrinsics.from_fov(320, 240, math.radians(58.0))
IDENTITY = Pose3D((0.0, 0.0, 0.0))


def level_camera(x_m: float = 0.0, y_m: float = 0.0, yaw_rad: float = 0.0,
                 height_m: float = 1.25) -> Pose3D:  # fmt: skip
    """A level camera at (x, y, height) looking along ``yaw`` in the map (optical -> map)."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    # optical x right, y down, z forward -> map: forward (c, s, 0), left (-s, c, 0), up z
    rot = ((s, 0.0, c), (-c, 0.0, s), (0.0, -1.0, 0.0))
    return Pose3D((x_m, y_m, height_m), rot)


def project(points_optical_m: np.ndarray, k: CameraIntrinsics = K) -> np.ndarray:
    """Pixels ``(N, 2)`` of optical-frame points ``(N, 3)``."""
    p = np.asarray(points_optical_m, dtype=float)
    return np.stack([k.fx_px * p[:, 0] / p[:, 2] + k.cx_px,
                     k.fy_px * p[:, 1] / p[:, 2] + k.cy_px], axis=1)  # fmt: skip


def keypoints_at(uv_px: np.ndarray, confidence: float | np.ndarray = 0.8) -> np.ndarray:
    """A detection ``(18, 3)`` with every keypoint at ``uv_px`` ``(18, 2)``."""
    out = np.zeros((18, 3))
    out[:, :2] = uv_px
    out[:, 2] = confidence
    return out


def depth_of(fn, k: CameraIntrinsics = K) -> np.ndarray:  # type: ignore[no-untyped-def]
    """A depth image whose pixel (u, v) reads ``fn(u, v)`` [m]."""
    v, u = np.mgrid[0 : k.height_px, 0 : k.width_px].astype(float)
    return np.asarray(fn(u, v), dtype=np.float32)
