"""Height and hair colour of one detected person, from RGB-D keypoints.

- **Height** (standing people only): the eyes' height above the floor from their 3D
  keypoints over the share of the stature the eyes are at, 0.936 (Drillis & Contini's body
  segment proportions, the same table seed 000's limb ratios come from); the ears when no
  eye has depth (they are at eye level). Classes: "short" below 1.60 m, "tall" from 1.80 m,
  else "average".
- **Hair colour**: the pixels of the top of the head. The head is taken as a sphere of
  :data:`HEAD_RADIUS_M` centred :data:`HEAD_CENTRE_ABOVE_EYES` radii above the eye line at
  the eyes' (or ears') depth; the hair region is the part of its image disc between
  :data:`HAIR_FROM` and :data:`HAIR_TO` radii above the eye line and within half a radius of
  its centre column, kept where the depth is within :data:`HEAD_DEPTH_M` of the head (so the
  wall behind does not count). Its colour (grey-world corrected, k-means on hue as for
  clothes) is named, then mapped to hair words: yellow / orange / light brown -> "blond",
  brown and dark orange or red -> "brown" or "red", black and dark grey -> "black", grey ->
  "grey", white -> "white".
"""

from __future__ import annotations

import numpy as np

from executive.port import CameraIntrinsics
from skills.perception.camera.body3d import Body3D
from skills.perception.camera.coco import L_EAR, L_EYE, R_EAR, R_EYE
from skills.perception.colour.clothing_colour import region_colour
from skills.perception.colour.colour_constancy import corrected, unsaturated
from skills.perception.colour.colour_names import ColourName

EYE_HEIGHT_SHARE = 0.936
"""Eye height over stature (Drillis & Contini 1966)."""
SHORT_BELOW_M = 1.60
TALL_FROM_M = 1.80
HEAD_RADIUS_M = 0.09
"""An adult head's radius [m] (head breadth about 15-16 cm, length about 19-20 cm)."""
HEAD_CENTRE_ABOVE_EYES = 0.3
"""The head's centre above the eye line [head radii]."""
HAIR_FROM, HAIR_TO = 0.75, 1.2
"""The hair band above the eye line [head radii]: above the forehead, below the crown."""
HEAD_DEPTH_M = 0.25
"""Pixels whose depth is this far from the head's are not the head [m]."""
MIN_HAIR_PX = 12


def _mean_visible(parts: np.ndarray, idx: tuple[int, int]) -> np.ndarray | None:
    pts = parts[list(idx)]
    ok = np.all(np.isfinite(pts), axis=1)
    return pts[ok].mean(axis=0) if ok.any() else None


def stature_m(body: Body3D) -> float | None:
    """A standing person's height from their eyes' (else ears') map-frame height [m]; call it
    for standing people only (seated, the eyes are lower for another reason)."""
    eye = _mean_visible(body.parts_m, (R_EYE, L_EYE))
    if eye is None:
        eye = _mean_visible(body.parts_m, (R_EAR, L_EAR))
    if eye is None or not eye[2] > 0.5:
        return None
    return float(eye[2] / EYE_HEIGHT_SHARE)


def height_class(height_m: float | None) -> str | None:
    if height_m is None:
        return None
    if height_m < SHORT_BELOW_M:
        return "short"
    return "tall" if height_m >= TALL_FROM_M else "average"


def hair_pixels(
    keypoints: np.ndarray,
    body: Body3D,
    rgb: np.ndarray,
    depth_m: np.ndarray,
    intrinsics: CameraIntrinsics,
) -> np.ndarray:
    """The hair region's pixels (N, 3) uint8 (empty when the head is not seen with depth)."""
    head = None
    for pair in ((R_EYE, L_EYE), (R_EAR, L_EAR)):
        seen = [i for i in pair if keypoints[i, 2] > 0 and np.isfinite(body.optical_m[i, 2])]
        if seen:
            head = seen
            break
    if head is None:
        return np.zeros((0, 3), dtype=np.uint8)
    z = float(np.mean(body.optical_m[head, 2]))
    u0 = float(np.mean(keypoints[head, 0]))
    v_eye = float(np.mean(keypoints[head, 1]))
    r_px = intrinsics.fy_px * HEAD_RADIUS_M / z
    h, w = depth_m.shape
    top, bottom = int(v_eye - HAIR_TO * r_px), int(np.ceil(v_eye - HAIR_FROM * r_px))
    left, right = int(u0 - 0.5 * r_px), int(np.ceil(u0 + 0.5 * r_px))
    top, left = max(top, 0), max(left, 0)
    bottom, right = min(bottom, h), min(right, w)
    if bottom <= top or right <= left:
        return np.zeros((0, 3), dtype=np.uint8)
    d = depth_m[top:bottom, left:right]
    keep = np.isfinite(d) & (np.abs(d - z) <= HEAD_DEPTH_M)
    return rgb[top:bottom, left:right][keep]


_HAIR_WORDS = {"yellow": "blond", "orange": "blond", "red": "red", "brown": "brown",
               "black": "black", "grey": "grey", "white": "white"}  # fmt: skip


def hair_word(colour: ColourName) -> str | None:
    """The hair word for a named colour (None for colours hair does not come in)."""
    if colour.basic == "brown" and colour.modifier == "light":
        return "blond"
    if colour.basic == "grey" and colour.modifier == "dark":
        return "black"
    if colour.basic in ("orange", "red") and colour.modifier == "dark":
        return "brown" if colour.basic == "orange" else "red"
    return _HAIR_WORDS.get(colour.basic)


def hair_colour(
    keypoints: np.ndarray,
    body: Body3D,
    rgb: np.ndarray,
    depth_m: np.ndarray,
    intrinsics: CameraIntrinsics,
    gain: np.ndarray,
) -> str | None:
    """The hair word of one person in one frame (``gain``: the frame's grey-world gain), or
    None when too little of the head top is seen or its colour is no hair colour."""
    px = hair_pixels(keypoints, body, rgb, depth_m, intrinsics)
    if px.shape[0] < MIN_HAIR_PX:
        return None
    return hair_word(region_colour(corrected(unsaturated(px), gain)))
