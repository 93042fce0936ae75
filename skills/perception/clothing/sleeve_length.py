"""Sleeve length: are the forearms bare (the skin's colour) or covered (the shirt's)?

Along each forearm seen (elbow and wrist keypoints both above the confidence), a band from
:attr:`SleeveParams.start` to :attr:`SleeveParams.end` of the way from the elbow to the
wrist (clear of the upper arm's sleeve at the elbow and of the hand), ``half_width``
torso lengths wide on each side, kept near the arm's depth. Each pixel is skin when nearer
(:func:`~.limb_pixels.lab_distance`) to the person's skin reference (:mod:`.skin_tone`) than to
the shirt's colour, cloth when nearer the shirt, neither (background, shadow) when farther
than ``max_distance`` from both. Short sleeves when the skin share of both forearms' pixels
reaches ``short_share``, long ones when it is at most ``long_share``; ``unknown`` in between,
with fewer than ``min_pixels`` skin-or-cloth pixels (the forearms hidden, out of the image or
too small), and when the shirt's colour lies within ``min_contrast`` of the skin's (a beige
top on light skin: the colours cannot tell).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skills.perception.camera.coco import L_ELBOW, L_WRIST, R_ELBOW, R_WRIST
from skills.perception.clothing.body_scale import point
from skills.perception.clothing.limb_pixels import (
    band_pixels,
    lab_distance,
    near_depth,
    skin_share,
)

UNKNOWN = "unknown"


@dataclass(frozen=True, slots=True)
class SleeveParams:
    start: float = 0.3
    end: float = 0.8
    half_width: float = 0.04
    depth_band_m: float = 0.25
    max_distance: float = 30.0
    short_share: float = 0.65
    long_share: float = 0.35
    min_pixels: int = 8
    min_contrast: float = 12.0


@dataclass(frozen=True, slots=True)
class GarmentGuess:
    """A garment's kind (or ``unknown``) with the evidence: the skin share of the limb's
    pixels it was decided on and how many pixels that was."""

    kind: str
    skin_share: float = math.nan
    pixels: int = 0


def forearm_pixels(
    kp: np.ndarray,
    shape_hw: tuple[int, int],
    torso_px: float,
    depth_m: np.ndarray | None = None,
    part_depths_m: np.ndarray | None = None,
    params: SleeveParams | None = None,
) -> np.ndarray:
    """Flat pixel indices of both forearms' bands (see the module)."""
    p = params or SleeveParams()
    zs = part_depths_m if part_depths_m is not None else np.full(18, np.nan)
    out = []
    for e_i, w_i in ((R_ELBOW, R_WRIST), (L_ELBOW, L_WRIST)):
        e, w = point(kp, e_i), point(kp, w_i)
        if e is None or w is None:
            continue
        idx = band_pixels(e, w, p.start, p.end, p.half_width * torso_px, shape_hw)
        ref = float(np.nanmedian(zs[[e_i, w_i]])) if np.isfinite(zs[[e_i, w_i]]).any() else math.nan
        out.append(near_depth(idx, depth_m, ref, p.depth_band_m))
    return np.concatenate(out) if out else np.zeros(0, dtype=np.int64)


def sleeve_length(
    forearm_lab: np.ndarray,
    skin_lab: np.ndarray | None,
    shirt_lab: np.ndarray | None,
    params: SleeveParams | None = None,
) -> GarmentGuess:
    """``short`` / ``long`` / ``unknown`` from the forearms' CIELAB pixels (N, 3), the skin
    reference and the shirt's colour (CIELAB (3,), None: not seen)."""
    p = params or SleeveParams()
    if skin_lab is None or shirt_lab is None:
        return GarmentGuess(UNKNOWN)
    if float(lab_distance(shirt_lab, skin_lab)) < p.min_contrast:
        return GarmentGuess(UNKNOWN)
    share, n = skin_share(forearm_lab, skin_lab, shirt_lab, p.max_distance)
    if n < p.min_pixels:
        return GarmentGuess(UNKNOWN, share, n)
    if share >= p.short_share:
        return GarmentGuess("short", share, n)
    if share <= p.long_share:
        return GarmentGuess("long", share, n)
    return GarmentGuess(UNKNOWN, share, n)
