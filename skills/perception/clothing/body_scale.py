"""Where a person's limbs are in the image, and how big: keypoint points and the torso length.

Region sizes are in torso lengths (the neck, or the shoulders' middle, to the hips' middle in
the image), so they scale with distance and build without a depth reading; an adult's torso
is about 0.29 of their height (Drillis & Contini), a forearm 0.07 torso lengths in radius, a
thigh 0.15.
"""

from __future__ import annotations

import math

import numpy as np

from skills.perception.camera.coco import L_HIP, L_SHOULDER, NECK, R_HIP, R_SHOULDER

MIN_CONFIDENCE = 0.3
"""A keypoint below this confidence is not used (a pose network's guess at a hidden joint)."""


def point(kp: np.ndarray, i: int, min_confidence: float = MIN_CONFIDENCE) -> np.ndarray | None:
    """Keypoint ``i`` of ``kp`` (18, 3) as an image point (2,) [px], None if not seen well."""
    return kp[i, :2].astype(np.float64) if kp[i, 2] > min_confidence else None


def torso_px(kp: np.ndarray) -> float:
    """The torso's image length [px] (0 when the neck or shoulders or the hips are unseen)."""
    top = point(kp, NECK)
    if top is None:
        sh = [p for p in (point(kp, R_SHOULDER), point(kp, L_SHOULDER)) if p is not None]
        top = np.mean(sh, axis=0) if sh else None
    hips = [p for p in (point(kp, R_HIP), point(kp, L_HIP)) if p is not None]
    if top is None or not hips:
        return 0.0
    d = np.mean(hips, axis=0) - top
    return math.hypot(float(d[0]), float(d[1]))
