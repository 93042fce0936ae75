"""A person's own skin colour, from their hands (else their face), as the reference that bare
forearms and shins are compared with.

- **hands**: a band beyond each wrist along the forearm's direction, from
  :data:`HAND_FROM` to :data:`HAND_TO` forearm lengths past the wrist (a sleeve's cuff ends
  just past the wrist joint), :data:`HAND_HALF_WIDTH` torso lengths wide on each side;
- **face**: a disc around the nose, :data:`FACE_RADIUS` torso lengths, only when both eyes
  are seen (a face turned to the camera, not the back of the head).

Pixels are kept near the joint's depth. The reference is the median CIELAB colour of the
hands' pixels when there are at least ``min_pixels``, else the face's; None without either.
"""

from __future__ import annotations

import cv2
import numpy as np

from skills.perception.camera.coco import L_ELBOW, L_EYE, L_WRIST, NOSE, R_ELBOW, R_EYE, R_WRIST
from skills.perception.clothing.body_scale import point
from skills.perception.clothing.limb_pixels import band_pixels, lab, near_depth

HAND_FROM = 0.25
HAND_TO = 0.6
HAND_HALF_WIDTH = 0.05
FACE_RADIUS = 0.07
DEPTH_BAND_M = 0.25
MIN_PIXELS = 6


def skin_lab(
    kp: np.ndarray,
    rgb: np.ndarray,
    torso_px: float,
    depth_m: np.ndarray | None = None,
    part_depths_m: np.ndarray | None = None,
    gain: np.ndarray | None = None,
    min_pixels: int = MIN_PIXELS,
) -> tuple[np.ndarray, str] | None:
    """The skin reference (CIELAB (3,)) and where it came from (``"hands"`` / ``"face"``), or
    None. ``rgb`` (H, W, 3) uint8; ``gain``: the frame's colour-constancy gain (None: none);
    ``part_depths_m`` (18,): the keypoints' depths (NaN where unknown)."""
    h, w = rgb.shape[:2]
    flat = rgb.reshape(-1, 3)
    zs = part_depths_m if part_depths_m is not None else np.full(18, np.nan)
    hands = []
    for elbow_i, wrist_i in ((R_ELBOW, R_WRIST), (L_ELBOW, L_WRIST)):
        e, wr = point(kp, elbow_i), point(kp, wrist_i)
        if e is None or wr is None:
            continue
        idx = band_pixels(wr, 2.0 * wr - e, HAND_FROM, HAND_TO, HAND_HALF_WIDTH * torso_px, (h, w))
        hands.append(near_depth(idx, depth_m, float(zs[wrist_i]), DEPTH_BAND_M))
    idx = np.concatenate(hands) if hands else np.zeros(0, dtype=np.int64)
    source = "hands"
    if idx.size < min_pixels:
        nose = point(kp, NOSE)
        if nose is None or point(kp, R_EYE) is None or point(kp, L_EYE) is None:
            return None
        r = max(1, round(FACE_RADIUS * torso_px))
        x0, y0 = max(int(nose[0]) - r - 1, 0), max(int(nose[1]) - r - 1, 0)
        x1, y1 = min(int(nose[0]) + r + 1, w - 1), min(int(nose[1]) + r + 1, h - 1)
        if x1 < x0 or y1 < y0:
            return None
        mask = np.zeros((y1 - y0 + 1, x1 - x0 + 1), dtype=np.uint8)
        cv2.circle(mask, (round(float(nose[0])) - x0, round(float(nose[1])) - y0), r, 1, -1)
        ys, xs = np.nonzero(mask)
        idx = near_depth((ys + y0).astype(np.int64) * w + (xs + x0), depth_m, float(zs[NOSE]),
                         DEPTH_BAND_M)  # fmt: skip
        source = "face"
        if idx.size < min_pixels:
            return None
    px = flat[idx].astype(np.float32) / 255.0
    if gain is not None:
        px = px * (gain * 1.0)
    return np.median(lab(px), axis=0), source
