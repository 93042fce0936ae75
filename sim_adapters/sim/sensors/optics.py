"""What the camera's optics and sensor do to the rendered image: lens blur, motion blur,
and where a structured-light depth sensor gets nothing back (black and shiny surfaces).

- **Lens blur**: a small Gaussian (:data:`LENS_BLUR_SIGMA_PX`), as a cheap RGB-D camera's
  lens and demosaicing give.
- **Motion blur**: while the head or the base turns, the image smears along the motion by
  the angular speed x focal length x exposure (:func:`motion_blur`).
- **Depth blobs**: the IR pattern is absorbed by black material (hair, dark cloth, a black
  TV stand) and mirrored away by shiny screens, so depth is missing there in blobs, not in
  isolated pixels: a pool of smooth noise thresholded to cover :data:`ABSORB_HOLE_SHARE` of
  such surfaces, read at a random offset each frame like the other noise pools.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

LENS_BLUR_SIGMA_PX = 0.5
BLOB_SIGMA_PX = 2.5
"""Size of the depth blobs (Gaussian smoothing of the noise they are cut from) [px]."""
ABSORB_HOLE_SHARE = 0.55
"""Share of a black or shiny surface's pixels without a depth reading."""
MIN_MOTION_BLUR_PX = 1.5
"""Motion blur below this is not drawn [px]."""


def lens_blur(rgb: np.ndarray) -> np.ndarray:
    """The image through the lens (a new array)."""
    return cv2.GaussianBlur(rgb, (3, 3), LENS_BLUR_SIGMA_PX)


def motion_blur(rgb: np.ndarray, blur_x_px: float, blur_y_px: float) -> np.ndarray:
    """``rgb`` smeared by a box of ``blur_x_px`` across and ``blur_y_px`` down (in place if
    nothing to do)."""
    kx = round(blur_x_px) if blur_x_px >= MIN_MOTION_BLUR_PX else 1
    ky = round(blur_y_px) if blur_y_px >= MIN_MOTION_BLUR_PX else 1
    if kx == 1 and ky == 1:
        return rgb
    return cv2.blur(rgb, (kx, ky))


def blob_pool(rng: np.random.Generator, height: int, width: int, frames: int) -> np.ndarray:
    """A flat pool (frames * H * W,) uint8 of blobs (255) covering ABSORB_HOLE_SHARE."""
    noise = rng.standard_normal((frames * height, width)).astype(np.float32)
    smooth = cv2.GaussianBlur(noise, (0, 0), BLOB_SIGMA_PX)
    level = float(np.quantile(smooth, 1.0 - ABSORB_HOLE_SHARE))
    return np.where(smooth > level, 255, 0).astype(np.uint8).reshape(-1)


def angular_rate(prev: tuple[float, float, float] | None, yaw: float, tilt: float, t_s: float,
                 max_dt_s: float = 0.25) -> tuple[float, float]:  # fmt: skip
    """Yaw and tilt rates [rad/s] since the previous frame ``(t_s, yaw, tilt)`` (0 if none
    or too long ago)."""
    if prev is None:
        return 0.0, 0.0
    dt = t_s - prev[0]
    if not 0.0 < dt <= max_dt_s:
        return 0.0, 0.0
    dyaw = math.remainder(yaw - prev[1], 2.0 * math.pi)
    return dyaw / dt, (tilt - prev[2]) / dt
