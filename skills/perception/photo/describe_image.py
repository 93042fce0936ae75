"""Describing the people in one real photograph (``athome describe``): who is there, where,
whether their face was found, and their shirt and trouser colours.

Detection is :mod:`.image_people` (HOG bodies, Haar faces), the regions
:mod:`.box_clothing`, and the colours the same code the robot's pipeline uses
(:mod:`.colour_constancy` over the whole image, then :func:`.clothing_colour.region_colour`).
Without a pose model there are no keypoints: each person's ``keypoints`` is None.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from skills.perception.colour.box_clothing import Box, box_clothing_regions
from skills.perception.colour.clothing_colour import region_colour
from skills.perception.colour.colour_constancy import corrected, correction_gain, unsaturated
from skills.perception.colour.colour_names import ColourName
from skills.perception.photo.image_people import DetectParams, detect_people


@dataclass(frozen=True, slots=True)
class PersonDescription:
    box: Box
    source: str
    score: float | None
    face: Box | None
    shirt_region: Box | None
    trouser_region: Box | None
    shirt: ColourName | None
    trousers: ColourName | None
    keypoints: np.ndarray | None = None

    def to_dict(self) -> dict[str, Any]:
        return {
            "box_xywh_px": list(self.box),
            "source": self.source,
            "hog_score": None if self.score is None else round(self.score, 3),
            "face_found": self.face is not None,
            "face_xywh_px": None if self.face is None else list(self.face),
            "keypoints": None if self.keypoints is None else self.keypoints.tolist(),
            "shirt": _colour_dict(self.shirt, self.shirt_region),
            "trousers": _colour_dict(self.trousers, self.trouser_region),
        }


def _colour_dict(colour: ColourName | None, region: Box | None) -> dict[str, Any] | None:
    if colour is None or region is None:
        return None
    h, s, v = colour.hsv
    return {
        "name": colour.name,
        "basic": colour.basic,
        "modifier": colour.modifier,
        "fine": colour.fine,
        "hsv": [round(h, 1), round(s, 3), round(v, 3)],
        "region_xywh_px": list(region),
    }


def _colour(rgb: np.ndarray, region: Box | None, gain: np.ndarray) -> ColourName | None:
    if region is None:
        return None
    x, y, w, h = region
    px = rgb[y : y + h, x : x + w].reshape(-1, 3)
    return region_colour(corrected(unsaturated(px), gain)) if px.shape[0] else None


def describe_image(rgb: np.ndarray, params: DetectParams | None = None) -> list[PersonDescription]:
    """One :class:`PersonDescription` per person found in an (H, W, 3) uint8 RGB image."""
    people = detect_people(rgb, params)
    if not people:
        return []
    gain = correction_gain(rgb)
    shape = (int(rgb.shape[0]), int(rgb.shape[1]))
    out = []
    for p in people:
        shirt_r, trouser_r = box_clothing_regions(p.box, p.face, shape)
        out.append(
            PersonDescription(
                box=p.box,
                source=p.source,
                score=p.score,
                face=p.face,
                shirt_region=shirt_r,
                trouser_region=trouser_r,
                shirt=_colour(rgb, shirt_r, gain),
                trousers=_colour(rgb, trouser_r, gain),
            )
        )
    return out
