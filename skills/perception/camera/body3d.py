"""3D body parts from depth and the body centre (seed 001, section 2.2.1).

Each detected keypoint is looked up in the registered depth image and back-projected through
the pinhole intrinsics into the map frame with the camera pose. Seed 001 reads the point of
the dense cloud at the keypoint's pixel; here a small window is read instead, keeping its
nearest surface (keypoints lie on the body, in front of whatever is behind it, and thin limbs
sit on depth edges whose readings are missing). The body centre is the mean of the body parts
(seed 001), over the parts whose depth lies within :data:`MAX_PART_OFFSET_M` of the median
part depth (a keypoint whose window saw only the wall behind is not part of the body).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from executive.port import CameraIntrinsics, Pose3D
from skills.perception.camera.coco import N_KEYPOINTS

WINDOW_HALF_PX = 2
"""Half size of the depth window read around each keypoint [px] (5 x 5)."""
SURFACE_BAND_M = 0.15
"""Depths within this of the window's nearest reading belong to the same surface [m]."""
MAX_PART_OFFSET_M = 1.0
"""A part whose depth is further than this from the median part depth is an outlier [m]."""


@dataclass(frozen=True, slots=True)
class Body3D:
    """One person's body parts in 3D.

    ``parts_m`` ``(18, 3)`` map-frame points [m] (``nan`` where the keypoint is missing or has
    no depth); ``optical_m`` the same points in the camera's optical frame (x right, y down,
    z forward); ``inliers`` ``(18,)`` the parts used for the centre; ``centre_m`` ``(3,)`` the
    body centre in the map frame, ``None`` without any inlier.
    """

    parts_m: np.ndarray
    optical_m: np.ndarray
    inliers: np.ndarray
    centre_m: np.ndarray | None
    confidence: np.ndarray
    """The keypoints' confidences (18,)."""
    range_m: float = field(init=False)
    """Median optical depth of the inlier parts [m] (``nan`` without any)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "range_m", finite_median(self.optical_m[self.inliers, 2]))

    @property
    def n_parts(self) -> int:
        return int(self.inliers.sum())


def finite_median(x: np.ndarray) -> float:
    """The median of the finite values of a small 1-D array (``nan`` without any): np.median's
    value, without its overhead (which dominates on the 18 parts of a body)."""
    s = np.sort(x[np.isfinite(x)])
    n = s.size
    if n == 0:
        return float("nan")
    return float(s[n // 2]) if n % 2 else float(0.5 * (s[n // 2 - 1] + s[n // 2]))


def keypoint_depths(
    keypoints: np.ndarray, depth_m: np.ndarray, half_px: int = WINDOW_HALF_PX
) -> np.ndarray:
    """Depth [m] ``(18,)`` at each visible keypoint of ``keypoints`` ``(18, 3)``: the median of
    the window readings within :data:`SURFACE_BAND_M` of the nearest one; ``nan`` for a
    missing keypoint or a window without readings. ``keypoints`` may be ``(P, 18, 3)`` (all
    of a frame's detections at once: ``(P, 18)`` depths)."""
    if keypoints.ndim == 3:
        flat = keypoint_depths(keypoints.reshape(-1, 3), depth_m, half_px)
        return flat.reshape(keypoints.shape[:2])
    h, w = depth_m.shape
    out = np.full(keypoints.shape[0], np.nan)
    seen = np.flatnonzero(keypoints[:, 2] > 0)
    if seen.size == 0:
        return out
    uv = np.rint(keypoints[seen, :2]).astype(np.int64)
    np.clip(uv, 0, (w - 1, h - 1), out=uv)
    offs = np.arange(-half_px, half_px + 1)
    uu = np.clip(uv[:, 0, None, None] + offs[None, None, :], 0, w - 1)
    vv = np.clip(uv[:, 1, None, None] + offs[None, :, None], 0, h - 1)
    win = depth_m[vv, uu].reshape(seen.size, -1).astype(np.float64)
    # The median of the readings within SURFACE_BAND_M of the nearest one (no reading: nan),
    # by sorting with missing readings pushed to the end (nanmedian is slow on small rows).
    win = np.sort(np.where(np.isnan(win), np.inf, win), axis=1)
    near = win[:, :1]
    win = np.where(win <= near + SURFACE_BAND_M, win, np.inf)
    k = np.isfinite(win).sum(axis=1)  # the band's readings are the first k, in order
    rows = np.arange(seen.size)
    lo = win[rows, np.maximum(k - 1, 0) // 2]
    hi = win[rows, np.minimum(k // 2, win.shape[1] - 1)]
    med = 0.5 * (lo + hi)  # inf (no warning) where the window has no reading
    med[k == 0] = np.nan
    out[seen] = med
    return out


def back_project(uv_px: np.ndarray, z_m: np.ndarray, intrinsics: CameraIntrinsics) -> np.ndarray:
    """Optical-frame points ``(N, 3)`` [m] of pixels ``(N, 2)`` at optical depths ``(N,)``."""
    k = intrinsics
    x = (uv_px[:, 0] - k.cx_px) / k.fx_px * z_m
    y = (uv_px[:, 1] - k.cy_px) / k.fy_px * z_m
    return np.stack([x, y, z_m], axis=1)


def to_map(optical_m: np.ndarray, camera_pose: Pose3D) -> np.ndarray:
    """Optical-frame points ``(N, 3)`` in the map frame."""
    rot = np.asarray(camera_pose.rotation, dtype=np.float64)
    return optical_m @ rot.T + np.asarray(camera_pose.position_m, dtype=np.float64)


def body_parts_3d(
    keypoints: np.ndarray,
    depth_m: np.ndarray,
    intrinsics: CameraIntrinsics,
    camera_pose: Pose3D,
    half_px: int = WINDOW_HALF_PX,
    part_depths_m: np.ndarray | None = None,
) -> Body3D:
    """The 3D body parts and centre of one detection ``(18, 3)`` from the registered depth
    image ``(H, W)`` [m] (``nan`` = no reading); ``part_depths_m`` (18,) are its keypoints'
    depths if already read (:func:`keypoint_depths` of the frame's detections at once)."""
    if keypoints.shape != (N_KEYPOINTS, 3):
        raise ValueError(f"keypoints must have shape ({N_KEYPOINTS}, 3), got {keypoints.shape}")
    if depth_m.ndim != 2 or depth_m.size == 0:
        raise ValueError(f"depth image must be a non-empty (H, W) array, got {depth_m.shape}")
    z = keypoint_depths(keypoints, depth_m, half_px) if part_depths_m is None else part_depths_m
    optical = back_project(keypoints[:, :2].astype(np.float64), z, intrinsics)
    parts = to_map(optical, camera_pose)
    finite = np.isfinite(z)
    inliers = finite.copy()
    if finite.any():
        med = finite_median(z)
        inliers &= np.abs(np.where(finite, z, med) - med) <= MAX_PART_OFFSET_M
    centre = parts[inliers].mean(axis=0) if inliers.any() else None
    return Body3D(parts, optical, inliers, centre, keypoints[:, 2].astype(np.float64))
