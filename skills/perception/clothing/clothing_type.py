"""A person's clothing type in one frame: sleeve length and bottom type from the keypoints.

Joins :mod:`.skin_tone` (the person's skin colour), :mod:`.sleeve_length` (forearms against
skin and shirt) and :mod:`.bottom_type` (shins against skin and thighs, then the hem's flare)
on one detection. Pixels are colour-corrected with the frame's gain first, as for naming
colours. A person whose torso is shorter than :data:`MIN_TORSO_PX` in the image (beyond
about 6 m at 320 x 240) is ``unknown`` throughout: forearms a pixel or two wide cannot be told.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from skills.perception.camera.coco import L_KNEE, R_KNEE
from skills.perception.clothing.body_scale import torso_px
from skills.perception.clothing.bottom_type import (
    BottomParams,
    bottom_type,
    flank_share,
    leg_regions,
)
from skills.perception.clothing.limb_pixels import lab
from skills.perception.clothing.skin_tone import skin_lab
from skills.perception.clothing.sleeve_length import (
    UNKNOWN,
    GarmentGuess,
    SleeveParams,
    forearm_pixels,
    sleeve_length,
)
from skills.perception.colour.colour_constancy import corrected

MIN_TORSO_PX = 14.0
MIN_REFERENCE_PIXELS = 10
"""A shirt or thigh colour needs this many pixels."""


@dataclass(frozen=True, slots=True)
class TypeParams:
    sleeves: SleeveParams = field(default_factory=SleeveParams)
    bottom: BottomParams = field(default_factory=BottomParams)


@dataclass(frozen=True, slots=True)
class ClothingType:
    """What one frame tells of the clothing's kind: ``sleeves`` (short / long / unknown),
    ``bottom`` (trousers / shorts / skirt / unknown), where the skin reference came from, and
    the thighs' pixels (what to name the colour of shorts or a skirt by, the shins being
    skin)."""

    sleeves: GarmentGuess
    bottom: GarmentGuess
    skin_source: str | None = None
    thighs: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    flank_share: float = math.nan

    @property
    def upper_type(self) -> str | None:
        return None if self.sleeves.kind == UNKNOWN else self.sleeves.kind

    @property
    def lower_type(self) -> str | None:
        return None if self.bottom.kind == UNKNOWN else self.bottom.kind


NOT_SEEN = ClothingType(GarmentGuess(UNKNOWN), GarmentGuess(UNKNOWN))


def _median_lab(
    flat_rgb: np.ndarray, idx: np.ndarray, gain: np.ndarray | None
) -> np.ndarray | None:
    if idx.size < MIN_REFERENCE_PIXELS:
        return None
    return np.median(_lab_of(flat_rgb, idx, gain), axis=0)


def _lab_of(flat_rgb: np.ndarray, idx: np.ndarray, gain: np.ndarray | None) -> np.ndarray:
    px = flat_rgb[idx]
    rgb = corrected(px, gain) if gain is not None else px.astype(np.float32) / 255.0
    return lab(rgb)


def clothing_type(
    keypoints: np.ndarray,
    rgb: np.ndarray,
    depth_m: np.ndarray | None = None,
    *,
    shirt_px: np.ndarray | None = None,
    part_depths_m: np.ndarray | None = None,
    gain: np.ndarray | None = None,
    params: TypeParams | None = None,
) -> ClothingType:
    """The clothing type of one detection ``(18, 3)`` in an ``(H, W, 3)`` uint8 image.

    ``shirt_px``: the shirt region's flat pixel indices
    (:func:`~skills.perception.colour.clothing_regions.clothing_regions`), the colour the
    forearms are compared with; ``part_depths_m`` (18,): the keypoints' depths."""
    p = params or TypeParams()
    kp = np.asarray(keypoints, dtype=np.float64)
    torso = torso_px(kp)
    if torso < MIN_TORSO_PX:
        return NOT_SEEN
    shape = rgb.shape[:2]
    flat = rgb.reshape(-1, 3)
    zs = part_depths_m if part_depths_m is not None else np.full(18, np.nan)
    skin = skin_lab(kp, rgb, torso, depth_m, zs, gain)
    skin_ref = None if skin is None else skin[0]
    shirt = _median_lab(flat, shirt_px, gain) if shirt_px is not None else None
    arms = forearm_pixels(kp, shape, torso, depth_m, zs, p.sleeves)
    sleeves = sleeve_length(_lab_of(flat, arms, gain), skin_ref, shirt, p.sleeves)
    legs = leg_regions(kp, shape, torso, depth_m, zs, p.bottom)
    thigh = _median_lab(flat, legs.thighs, gain)
    flank = math.nan
    if thigh is not None and legs.flanks.size:
        knees = zs[[R_KNEE, L_KNEE]]
        leg_z = float(np.nanmedian(knees)) if np.isfinite(knees).any() else math.nan
        flank_depth = None if depth_m is None else depth_m.reshape(-1)[legs.flanks]
        flank = flank_share(_lab_of(flat, legs.flanks, gain), flank_depth, thigh, leg_z,
                            p.bottom)  # fmt: skip
    bottom = bottom_type(_lab_of(flat, legs.shins, gain), skin_ref, thigh, flank,
                         int(legs.flanks.size), p.bottom)  # fmt: skip
    return ClothingType(sleeves, bottom, None if skin is None else skin[1], legs.thighs, flank)
