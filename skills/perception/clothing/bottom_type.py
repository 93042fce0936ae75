"""Bottom type: trousers, shorts or a skirt, from the lower legs and the hem.

1. **Bare shins?** Along each lower leg seen (knee and ankle keypoints above the
   confidence), a band from :attr:`BottomParams.shin_start` to ``shin_end`` of the way from
   the knee to the ankle (clear of the knee and the shoe), ``shin_half_width`` torso lengths
   wide on each side, near the leg's depth. Its pixels are split into skin and cloth as the
   forearms are (:mod:`.sleeve_length`), against the skin reference and the colour of the
   thighs (a band along each thigh, ``thigh_start`` to ``thigh_end`` of the way from the hip
   to the knee). A skin share of at most ``covered_share``: trousers; at least ``bare_share``:
   bare shins; between, or with fewer than ``min_pixels``: ``unknown``.
2. **A hem wider than the thighs?** Bare shins are shorts or a skirt. A skirt flares: at the
   hem, cloth reaches past the thighs' own outline. On each side of each thigh, a band
   parallel to it at ``flank_offset`` torso lengths from its axis (a thigh is about 0.15
   across its radius), from ``flank_start`` to ``flank_end`` of the way down, leaving out
   pixels within ``inside_thigh`` of either thigh's axis (a hidden leg's guessed keypoints
   count here: in profile the far leg is behind the near one) or within ``arm_half_width``
   of an arm (a seated person's hands rest on the lap; a shirt of the thighs' colour would
   pass for cloth). The share of those pixels that
   have the thighs' colour (within ``max_distance``) and lie at the leg's depth, of those with
   a depth reading (pixels at the silhouette's edge and on black cloth have none), is the
   flank share: a skirt at ``skirt_share`` or more, shorts below.
   Fewer than ``min_flank_pixels`` (a seated person's thighs seen end-on): ``unknown``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skills.perception.camera.coco import (
    L_ANKLE,
    L_ELBOW,
    L_HIP,
    L_KNEE,
    L_SHOULDER,
    L_WRIST,
    R_ANKLE,
    R_ELBOW,
    R_HIP,
    R_KNEE,
    R_SHOULDER,
    R_WRIST,
)
from skills.perception.clothing.body_scale import point
from skills.perception.clothing.limb_pixels import (
    band_pixels,
    lab_distance,
    near_depth,
    skin_share,
)
from skills.perception.clothing.sleeve_length import UNKNOWN, GarmentGuess

LEG_CONFIDENCE = 0.4
"""Legs are followed only where their keypoints reach this confidence (as the trouser colour's
band, :mod:`skills.perception.colour.clothing_regions`): a seated person's hidden shins are
guessed onto the sofa."""
GUESS_CONFIDENCE = 0.05
"""Flank pixels are kept off every thigh whose hip and knee keypoints reach this confidence."""
_LEGS = ((R_HIP, R_KNEE, R_ANKLE), (L_HIP, L_KNEE, L_ANKLE))


@dataclass(frozen=True, slots=True)
class BottomParams:
    shin_start: float = 0.3
    shin_end: float = 0.75
    shin_half_width: float = 0.05
    thigh_start: float = 0.3
    thigh_end: float = 0.8
    thigh_half_width: float = 0.08
    depth_band_m: float = 0.3
    max_distance: float = 30.0
    covered_share: float = 0.35
    bare_share: float = 0.65
    min_pixels: int = 8
    min_contrast: float = 12.0
    flank_offset: float = 0.24
    flank_half_width: float = 0.03
    flank_start: float = 0.6
    flank_end: float = 0.95
    inside_thigh: float = 0.17
    arm_half_width: float = 0.1
    skirt_share: float = 0.5
    min_flank_pixels: int = 6


@dataclass(frozen=True, slots=True)
class LegRegions:
    """Flat pixel indices of the lower legs' bands, the thighs' bands and the flanks."""

    shins: np.ndarray
    thighs: np.ndarray
    flanks: np.ndarray


def _depth_ref(zs: np.ndarray, rows: list[int]) -> float:
    v = zs[rows]
    return float(np.nanmedian(v)) if np.isfinite(v).any() else math.nan


def _dist_to_segment(px: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = b - a
    t = np.clip(((px - a) @ d) / max(float(d @ d), 1e-9), 0.0, 1.0)
    e = px - (a + t[:, None] * d)
    return np.hypot(e[:, 0], e[:, 1])


def _arm_segments(kp: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Upper arm, forearm and hand (half a forearm past the wrist) of each arm seen."""
    segs = []
    for chain in ((R_SHOULDER, R_ELBOW, R_WRIST), (L_SHOULDER, L_ELBOW, L_WRIST)):
        sh, el, wr = (point(kp, i, GUESS_CONFIDENCE) for i in chain)
        if sh is not None and el is not None:
            segs.append((sh, el))
        if el is not None and wr is not None:
            segs.append((el, wr + 0.6 * (wr - el)))
    return segs


def leg_regions(
    kp: np.ndarray,
    shape_hw: tuple[int, int],
    torso_px: float,
    depth_m: np.ndarray | None = None,
    part_depths_m: np.ndarray | None = None,
    params: BottomParams | None = None,
) -> LegRegions:
    """The regions of the module's two tests (empty where the keypoints are not seen)."""
    p = params or BottomParams()
    h, w = shape_hw
    zs = part_depths_m if part_depths_m is not None else np.full(18, np.nan)
    empty = np.zeros(0, dtype=np.int64)
    shins, thighs, flank_parts, axes = [], [], [], []
    for hip_i, knee_i, _ in _LEGS:  # a leg guessed at (hidden) still keeps flanks off it
        hip, knee = point(kp, hip_i, GUESS_CONFIDENCE), point(kp, knee_i, GUESS_CONFIDENCE)
        if hip is not None and knee is not None:
            axes.append((hip, knee))
    for hip_i, knee_i, ankle_i in _LEGS:
        hip, knee, ankle = (point(kp, i, LEG_CONFIDENCE) for i in (hip_i, knee_i, ankle_i))
        if knee is not None and ankle is not None:
            idx = band_pixels(knee, ankle, p.shin_start, p.shin_end,
                              p.shin_half_width * torso_px, (h, w))  # fmt: skip
            shins.append(near_depth(idx, depth_m, _depth_ref(zs, [knee_i, ankle_i]),
                                    p.depth_band_m))  # fmt: skip
        if hip is None or knee is None:
            continue
        idx = band_pixels(hip, knee, p.thigh_start, p.thigh_end, p.thigh_half_width * torso_px,
                          (h, w))  # fmt: skip
        thighs.append(near_depth(idx, depth_m, _depth_ref(zs, [hip_i, knee_i]), p.depth_band_m))
        d = knee - hip
        n = np.array([-d[1], d[0]]) / max(math.hypot(float(d[0]), float(d[1])), 1e-9)
        for side in (-1.0, 1.0):
            off = side * p.flank_offset * torso_px * n
            flank_parts.append(band_pixels(hip + off, knee + off, p.flank_start, p.flank_end,
                                           p.flank_half_width * torso_px, (h, w)))  # fmt: skip
    flanks = np.unique(np.concatenate(flank_parts)) if flank_parts else empty
    if flanks.size and axes:
        ys, xs = np.divmod(flanks, w)
        pts = np.stack([xs, ys], axis=1).astype(np.float64)
        inside = np.zeros(flanks.size, dtype=bool)
        for a, b in axes:
            inside |= _dist_to_segment(pts, a, b) < p.inside_thigh * torso_px
        for a, b in _arm_segments(kp):
            inside |= _dist_to_segment(pts, a, b) < p.arm_half_width * torso_px
        flanks = flanks[~inside]
    return LegRegions(np.concatenate(shins) if shins else empty,
                      np.concatenate(thighs) if thighs else empty, flanks)  # fmt: skip


def flank_share(
    flank_lab: np.ndarray,
    flank_depth_m: np.ndarray | None,
    thigh_lab: np.ndarray,
    leg_depth_m: float,
    params: BottomParams | None = None,
) -> float:
    """The share of the flank pixels with the thighs' colour at the leg's depth (see the
    module); NaN without pixels."""
    p = params or BottomParams()
    if flank_lab.shape[0] == 0:
        return math.nan
    cloth = lab_distance(flank_lab, thigh_lab) < p.max_distance
    if flank_depth_m is not None and math.isfinite(leg_depth_m):
        read = np.isfinite(flank_depth_m)
        if not read.any():
            return math.nan
        cloth &= np.abs(flank_depth_m - leg_depth_m) <= p.depth_band_m
        return float(np.count_nonzero(cloth[read])) / float(np.count_nonzero(read))
    return float(np.count_nonzero(cloth)) / flank_lab.shape[0]


def bottom_type(
    shin_lab: np.ndarray,
    skin_lab: np.ndarray | None,
    thigh_lab: np.ndarray | None,
    flank: float,
    flank_pixels: int,
    params: BottomParams | None = None,
) -> GarmentGuess:
    """``trousers`` / ``shorts`` / ``skirt`` / ``unknown`` from the shins' CIELAB pixels
    (N, 3), the skin reference, the thighs' colour (CIELAB (3,)) and the flank share over
    ``flank_pixels`` pixels (:func:`flank_share`)."""
    p = params or BottomParams()
    if skin_lab is None or thigh_lab is None:
        return GarmentGuess(UNKNOWN)
    if float(lab_distance(thigh_lab, skin_lab)) < p.min_contrast:
        return GarmentGuess(UNKNOWN)
    share, n = skin_share(shin_lab, skin_lab, thigh_lab, p.max_distance)
    if n < p.min_pixels:
        return GarmentGuess(UNKNOWN, share, n)
    if share <= p.covered_share:
        return GarmentGuess("trousers", share, n)
    if share < p.bare_share:
        return GarmentGuess(UNKNOWN, share, n)
    if flank_pixels < p.min_flank_pixels or not math.isfinite(flank):
        return GarmentGuess(UNKNOWN, share, n)
    return GarmentGuess("skirt" if flank >= p.skirt_share else "shorts", share, n)
