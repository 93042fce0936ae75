"""Pixels along a keypoint segment, and their colours in a shading-tolerant CIELAB.

A band is drawn along ``a -> b`` from ``t0`` to ``t1`` of the way (OpenCV thick line, in a
small window around the band only) and, with a depth image, keeps only pixels whose depth
is within ``band_m`` of a reference (the person's limb, not the wall behind it). Colours are
compared in CIELAB with lightness down-weighted (:data:`L_WEIGHT`): cloth creases and the
capsule's round shading move L* by tens of units across one garment, much less a* and b*.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

L_WEIGHT = 0.5
"""Weight of the L* difference in :func:`lab_distance` (a* and b* weigh 1)."""


def band_pixels(
    a: np.ndarray,
    b: np.ndarray,
    t0: float,
    t1: float,
    half_width_px: float,
    shape_hw: tuple[int, int],
) -> np.ndarray:
    """Flat indices of the pixels within ``half_width_px`` of the part ``t0..t1`` of the
    segment ``a -> b`` (image points ``(2,)`` [px]), inside an image of ``shape_hw``."""
    h, w = shape_hw
    p0, p1 = a + t0 * (b - a), a + t1 * (b - a)
    r = max(1.0, half_width_px)
    x0 = max(int(math.floor(min(p0[0], p1[0]) - r)) - 1, 0)
    y0 = max(int(math.floor(min(p0[1], p1[1]) - r)) - 1, 0)
    x1 = min(int(math.ceil(max(p0[0], p1[0]) + r)) + 1, w - 1)
    y1 = min(int(math.ceil(max(p0[1], p1[1]) + r)) + 1, h - 1)
    if x1 < x0 or y1 < y0:
        return np.zeros(0, dtype=np.int64)
    mask = np.zeros((y1 - y0 + 1, x1 - x0 + 1), dtype=np.uint8)
    q0 = (round(float(p0[0]) - x0), round(float(p0[1]) - y0))
    q1 = (round(float(p1[0]) - x0), round(float(p1[1]) - y0))
    cv2.line(mask, q0, q1, 1, max(1, round(2.0 * r)))
    ys, xs = np.nonzero(mask)
    return (ys + y0).astype(np.int64) * w + (xs + x0)


def near_depth(
    idx: np.ndarray, depth_m: np.ndarray | None, ref_m: float, band_m: float
) -> np.ndarray:
    """The indices whose depth is within ``band_m`` of ``ref_m`` (all of them without a depth
    image or a finite reference; none with no finite depth among them)."""
    if depth_m is None or idx.size == 0 or not math.isfinite(ref_m):
        return idx
    z = depth_m.reshape(-1)[idx]
    return idx[np.abs(z - ref_m) <= band_m]  # NaN compares False: holes are dropped


def lab(pixels_rgb: np.ndarray) -> np.ndarray:
    """CIELAB ``(N, 3)`` (L* 0..100) of float RGB pixels ``(N, 3)`` in [0, 1] (clipped)."""
    px = np.clip(np.asarray(pixels_rgb, dtype=np.float32), 0.0, 1.0)
    if px.shape[0] == 0:
        return np.zeros((0, 3), dtype=np.float32)
    return cv2.cvtColor(px[:, None, :], cv2.COLOR_RGB2Lab)[:, 0, :]


def lab_distance(x: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """The distance of CIELAB colours ``x`` (N, 3) (or one, (3,)) from ``ref`` (3,), with
    L* weighted :data:`L_WEIGHT`."""
    d = np.asarray(x, dtype=np.float32) - np.asarray(ref, dtype=np.float32)
    d[..., 0] *= L_WEIGHT
    return np.sqrt(np.sum(d * d, axis=-1))


def skin_share(
    pixels_lab: np.ndarray, skin_lab: np.ndarray, cloth_lab: np.ndarray, max_distance: float
) -> tuple[float, int]:
    """Of the pixels nearer than ``max_distance`` to the skin or the cloth colour (the rest
    is neither: background, a shadow, a hand in front), the share nearer to the skin, and
    how many pixels that share is of."""
    if pixels_lab.shape[0] == 0:
        return math.nan, 0
    ds, dc = lab_distance(pixels_lab, skin_lab), lab_distance(pixels_lab, cloth_lab)
    skin = (ds < dc) & (ds < max_distance)
    cloth = (dc <= ds) & (dc < max_distance)
    n = int(np.count_nonzero(skin) + np.count_nonzero(cloth))
    return (float(np.count_nonzero(skin)) / n if n else math.nan), n
