"""Shirt and trouser regions of a person from their keypoints (seed 000: ROI from the joints).

- **shirt**: the torso quadrilateral of the shoulders and hips (its upper
  :data:`TORSO_SPAN`), pulled toward its centre (``shrink``) so that arms and background at
  its sides stay out; in profile (shoulders overlapping) or with a shoulder missing, a band
  along the spine from the neck; without hips (below the image), a box under the shoulders
  as deep as they are wide.
- **trousers**: a band along each thigh (from a third of the way below the hip to the knee)
  and each shin (to above the ankle), as wide as ``thigh_width`` times the distance between
  the hips; without knees, the band runs down from the hips by half a torso.

Pixels near the arms (shoulder-elbow-wrist-hand, as wide as ``arm_width`` times the hips'
distance, at least :data:`MIN_ARM` torso lengths) are left out of both: a seated person's
forearms rest on the thighs, and an arm held across the body hides the shirt. With a
registered depth image, only pixels whose depth lies within ``depth_band_m`` of the depth at
the region's own keypoints (neck, shoulders and hips for the shirt, hips and knees for the
trousers) are kept (the wall or sofa behind, and depth-edge pixels, are dropped). Regions
are flat pixel index arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from skills.perception.camera.body3d import finite_median, keypoint_depths
from skills.perception.camera.coco import (
    L_ANKLE,
    L_ELBOW,
    L_HIP,
    L_KNEE,
    L_SHOULDER,
    L_WRIST,
    NECK,
    R_ANKLE,
    R_ELBOW,
    R_HIP,
    R_KNEE,
    R_SHOULDER,
    R_WRIST,
)

MIN_CONFIDENCE = 0.2
LEG_CONFIDENCE = 0.4
"""The trouser band follows only legs seen this well: a pose network's weak guesses at hidden
knees (seen from behind, they are behind the seat or the back) would put it on the shirt."""
TORSO_SPAN = 0.7
MIN_BAND = 0.18
"""The trouser band is at least this many torso lengths wide (hips overlap in profile)."""
MIN_ARM = 0.2
"""The arm mask is at least this many torso lengths wide (a forearm and hand, about a fifth of
a torso across, with room for the keypoints' offset): in profile the hips overlap, so a mask
as wide as the hips' distance left a seated person's hands on their lap in the trousers."""
THIGH_START = 0.3
SHIN_END = 0.8
HAND_REACH = 0.5
"""The hand reaches this fraction of the forearm's length beyond the wrist."""
PROFILE_SHOULDERS = 0.45
"""Shoulders closer than this many torso lengths in the image: a profile view."""
"""The shirt region spans this fraction of the way from the shoulders to the hips."""


@dataclass(frozen=True, slots=True)
class RegionParams:
    shrink: float = 0.3
    thigh_width: float = 0.5
    depth_band_m: float = 0.25
    min_pixels: int = 25
    arm_width: float = 0.7
    min_share: float = 0.1
    """A region keeping less than this share of its drawn pixels once the arms and the depth
    test have taken theirs is not seen (what is left of a band the arms or the seat all but
    hid is slivers at their edges: a seated person's hands on the lap, the shirt's hem)."""


_DEFAULT_PARAMS = RegionParams()


def _norm(v: np.ndarray) -> float:
    """Length of a 2-vector (np.linalg.norm costs ten times more on two numbers)."""
    return math.hypot(float(v[0]), float(v[1]))


def _pt(kp: np.ndarray, i: int, min_confidence: float = 0.2) -> np.ndarray | None:
    return kp[i, :2].astype(np.float64) if kp[i, 2] > min_confidence else None


def _shirt_polygon(kp: np.ndarray, shrink: float) -> np.ndarray | None:
    rs, ls = _pt(kp, R_SHOULDER), _pt(kp, L_SHOULDER)
    rh, lh = _pt(kp, R_HIP), _pt(kp, L_HIP)
    neck = _pt(kp, NECK)
    hips = [p for p in (rh, lh) if p is not None]
    shoulders = [p for p in (rs, ls) if p is not None]
    if rs is not None and ls is not None and rh is not None and lh is not None:
        top, hip = (rs + ls) / 2, (rh + lh) / 2
        if _norm(ls - rs) >= PROFILE_SHOULDERS * _norm(hip - top):
            # The lower torso stays out: a seated person's thighs come in front of it.
            poly = np.array([rs, ls, ls + TORSO_SPAN * (lh - ls), rs + TORSO_SPAN * (rh - rs)])
            centre = poly.mean(axis=0)
            return centre + (1.0 - shrink) * (poly - centre)
    top = neck if neck is not None else (np.mean(shoulders, axis=0) if shoulders else None)
    if top is None:
        return None
    if hips:  # a profile (shoulders overlapping) or a missing shoulder: a band along the spine
        hip = top + TORSO_SPAN * (np.mean(hips, axis=0) - top)
        half = 0.25 * _norm(hip - top)
        side = np.array([half, 0.0])
        return np.array([top - side, top + side, hip + side, hip - side])
    # No hips (below the image): a box under the shoulders, as deep as they are wide.
    if rs is not None and ls is not None:
        width = float(_norm(ls - rs))
    elif shoulders and neck is not None:
        width = 2.0 * float(_norm(shoulders[0] - neck))
    else:
        return None
    half = 0.5 * (1.0 - shrink) * width
    x0, x1 = top[0] - half, top[0] + half
    y0, y1 = top[1] + 0.15 * width, top[1] + width
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])


def _trouser_segments(kp: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Segments the trouser band is drawn along: each thigh from :data:`THIGH_START` of the
    way down from the hip (the shirt's hem and the lap lie over its top), and each shin down
    to :data:`SHIN_END` of the way to the ankle (above the shoe); a seated person facing the
    camera shows little thigh but their shins."""
    rh, lh = _pt(kp, R_HIP, LEG_CONFIDENCE), _pt(kp, L_HIP, LEG_CONFIDENCE)
    neck = _pt(kp, NECK)
    segs = []
    for hip, knee_i, ankle_i in ((rh, R_KNEE, R_ANKLE), (lh, L_KNEE, L_ANKLE)):
        knee, ankle = _pt(kp, knee_i, LEG_CONFIDENCE), _pt(kp, ankle_i, LEG_CONFIDENCE)
        if hip is not None:
            end = knee
            if end is None and neck is not None:
                end = hip + 0.5 * (hip - neck)
            if end is not None:
                segs.append((hip + THIGH_START * (end - hip), end))
        if knee is not None and ankle is not None:
            segs.append((knee, knee + SHIN_END * (ankle - knee)))
    return segs


def _torso_px(kp: np.ndarray) -> float:
    """The torso's image length (neck or mid-shoulders to mid-hips) [px], 0 if unseen."""
    top = _pt(kp, NECK)
    hips = [p for p in (_pt(kp, R_HIP), _pt(kp, L_HIP)) if p is not None]
    if top is None or not hips:
        return 0.0
    return float(_norm(np.mean(hips, axis=0) - top))


def _arm_segments(kp: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    segs = []
    for chain in ((R_SHOULDER, R_ELBOW, R_WRIST), (L_SHOULDER, L_ELBOW, L_WRIST)):
        pts = [_pt(kp, i) for i in chain]
        for a, b in ((pts[0], pts[1]), (pts[1], pts[2])):
            if a is not None and b is not None:
                segs.append((a, b))
        if pts[1] is not None and pts[2] is not None:  # the hand, beyond the wrist
            segs.append((pts[2], pts[2] + HAND_REACH * (pts[2] - pts[1])))
    return segs


def _line(mask: np.ndarray, a: np.ndarray, b: np.ndarray, value: int, thick: int) -> None:
    # round() rounds half to even, as np.rint does
    ax, ay, bx, by = (round(c) for c in (*a.tolist(), *b.tolist()))
    cv2.line(mask, (ax, ay), (bx, by), value, thick)


def _depth_filter(
    idx: np.ndarray, depth_m: np.ndarray | None, ref_m: float, band_m: float
) -> np.ndarray:
    if depth_m is None or idx.size == 0:
        return idx
    z = depth_m.reshape(-1)[idx]
    ok = np.isfinite(z)
    if not ok.any():
        return idx[:0]
    if not np.isfinite(ref_m):
        ref_m = float(np.median(z[ok]))
    return idx[ok & (np.abs(z - ref_m) <= band_m)]


def clothing_regions(
    keypoints: np.ndarray,
    shape_hw: tuple[int, int],
    depth_m: np.ndarray | None = None,
    params: RegionParams | None = None,
    part_depths_m: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Flat pixel indices (into an image of ``shape_hw``) of the shirt and trouser regions of
    one detection ``(18, 3)``; an empty array where a region cannot be placed or keeps fewer
    than ``min_pixels`` pixels or ``min_share`` of those drawn. ``part_depths_m`` (18,) are the
    keypoints' depths if already known
    (:func:`~skills.perception.camera.body3d.keypoint_depths`)."""
    p = params or _DEFAULT_PARAMS
    h, w = shape_hw
    empty = np.zeros(0, dtype=np.int64)
    out = []
    ref = {"shirt": np.nan, "trousers": np.nan}
    if depth_m is not None:
        z = part_depths_m if part_depths_m is not None else keypoint_depths(keypoints, depth_m)
        ref["shirt"] = finite_median(z[[NECK, R_SHOULDER, L_SHOULDER, R_HIP, L_HIP]])
        ref["trousers"] = finite_median(z[[R_HIP, L_HIP, R_KNEE, L_KNEE]])
    poly = _shirt_polygon(keypoints, p.shrink)
    segs = _trouser_segments(keypoints)
    rh, lh = _pt(keypoints, R_HIP), _pt(keypoints, L_HIP)
    spread = float(_norm(rh - lh)) if rh is not None and lh is not None else 0.0
    torso_px = _torso_px(keypoints)
    arm_thick = max(2, round(max(p.arm_width * spread, MIN_ARM * torso_px)))
    arms = _arm_segments(keypoints)
    for which in ("shirt", "trousers"):
        pts = poly if which == "shirt" else (np.concatenate(segs) if segs else None)
        if pts is None:
            out.append(empty)
            continue
        x0, y0 = np.floor(pts.min(axis=0)).astype(int) - 4
        x1, y1 = np.ceil(pts.max(axis=0)).astype(int) + 4
        x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, w - 1), min(y1, h - 1)
        if x1 <= x0 or y1 <= y0:
            out.append(empty)
            continue
        mask = np.zeros((y1 - y0 + 1, x1 - x0 + 1), dtype=np.uint8)
        off = np.array([x0, y0])
        if which == "shirt":
            cv2.fillConvexPoly(mask, np.rint(poly - off).astype(np.int32), 1)
        else:
            thick = max(2, round(max(p.thigh_width * spread, MIN_BAND * torso_px)))
            for a, b in segs:
                _line(mask, a - off, b - off, 1, thick)
        drawn = cv2.countNonZero(mask)
        for a, b in arms:
            _line(mask, a - off, b - off, 0, arm_thick)
        ys, xs = np.nonzero(mask)
        idx = (ys + y0).astype(np.int64) * w + (xs + x0)
        idx = _depth_filter(idx, depth_m, ref[which], p.depth_band_m)
        seen = idx.size >= max(p.min_pixels, p.min_share * drawn)
        out.append(idx if seen else empty)
    return out[0], out[1]
