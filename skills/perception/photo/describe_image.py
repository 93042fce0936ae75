"""Describing the people in one real photograph (``athome describe``): who is there, where,
whether their face was found, and their shirt and trouser colours.

Detection is :mod:`.image_people` (HOG bodies, Haar faces), the regions
:mod:`.box_clothing`, and the colours the same code the robot's pipeline uses
(:mod:`.colour_constancy` over the whole image, then :func:`.clothing_colour.region_colour`).
Without a pose model there are no keypoints: each person's ``keypoints`` is None.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from skills.perception.colour.box_clothing import Box, box_clothing_regions
from skills.perception.colour.clothing_colour import region_colour
from skills.perception.colour.clothing_regions import clothing_regions
from skills.perception.colour.colour_constancy import corrected, correction_gain, unsaturated
from skills.perception.colour.colour_names import ColourName
from skills.perception.photo.image_people import DetectParams, ImagePerson, detect_people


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


class PoseModel(Protocol):
    """A pose network on photographs: COCO-18 keypoints ``(P, 18, 3)`` of the people."""

    name: str

    def keypoints(self, rgb: np.ndarray) -> np.ndarray: ...


def _pixels_box(idx: np.ndarray, width: int) -> Box | None:
    if idx.size == 0:
        return None
    v, u = np.divmod(idx, width)
    return int(u.min()), int(v.min()), int(u.max() - u.min() + 1), int(v.max() - v.min() + 1)


def _kp_colour(rgb: np.ndarray, idx: np.ndarray, gain: np.ndarray) -> ColourName | None:
    return (
        region_colour(corrected(unsaturated(rgb.reshape(-1, 3)[idx]), gain)) if idx.size else None
    )


def _kp_box(kp: np.ndarray, shape: tuple[int, int]) -> Box:
    seen = kp[:, 2] > 0
    u, v = kp[seen, 0], kp[seen, 1]
    pad = 0.1 * max(float(np.ptp(u)), float(np.ptp(v)), 10.0)
    x0, y0 = max(0, int(u.min() - pad)), max(0, int(v.min() - 2 * pad))
    x1, y1 = min(shape[1], int(u.max() + pad) + 1), min(shape[0], int(v.max() + pad) + 1)
    return x0, y0, x1 - x0, y1 - y0


def _owner(kp: np.ndarray, people: list[ImagePerson]) -> int | None:
    """The person a detection belongs to: the one whose face holds the nose, else whose box
    holds the keypoints' centre (the largest such)."""
    seen = kp[:, 2] > 0
    if not seen.any():
        return None
    cu, cv = kp[seen, 0].mean(), kp[seen, 1].mean()
    nose = kp[0] if kp[0, 2] > 0 else None
    best, best_area = None, -1
    for i, p in enumerate(people):
        if nose is not None and p.face is not None:
            fx, fy, fw, fh = p.face
            if fx <= nose[0] <= fx + fw and fy <= nose[1] <= fy + fh:
                return i
        x, y, w, h = p.box
        if x <= cu <= x + w and y <= cv <= y + h and w * h > best_area:
            best, best_area = i, w * h
    return best


def describe_image(
    rgb: np.ndarray, params: DetectParams | None = None, pose: PoseModel | None = None
) -> list[PersonDescription]:
    """One :class:`PersonDescription` per person found in an (H, W, 3) uint8 RGB image.

    With a ``pose`` model each of its detections is given to the person it overlaps (or is a
    person of its own, ``source`` "pose"), that person's ``keypoints`` are set and the shirt
    and trousers are read from the keypoint regions of
    :func:`~skills.perception.colour.clothing_regions.clothing_regions`, as on the robot."""
    people = detect_people(rgb, params)
    shape = (int(rgb.shape[0]), int(rgb.shape[1]))
    kps: dict[int, np.ndarray] = {}
    if pose is not None:
        for kp in pose.keypoints(rgb):
            if int((kp[:, 2] > 0).sum()) < 3:
                continue
            i = _owner(kp, people)
            if i is None or i in kps:
                people.append(ImagePerson(_kp_box(kp, shape), "pose", None, None))
                i = len(people) - 1
            kps[i] = kp
    if not people:
        return []
    gain = correction_gain(rgb)
    out = []
    for i, p in enumerate(people):
        kp = kps.get(i)
        if kp is not None:
            shirt_px, trouser_px = clothing_regions(kp, shape)
            shirt_r, trouser_r = _pixels_box(shirt_px, shape[1]), _pixels_box(trouser_px, shape[1])
            shirt, trousers = _kp_colour(rgb, shirt_px, gain), _kp_colour(rgb, trouser_px, gain)
        else:
            shirt_r, trouser_r = box_clothing_regions(p.box, p.face, shape)
            shirt, trousers = _colour(rgb, shirt_r, gain), _colour(rgb, trouser_r, gain)
        out.append(
            PersonDescription(
                box=p.box,
                source=p.source,
                score=p.score,
                face=p.face,
                shirt_region=shirt_r,
                trouser_region=trouser_r,
                shirt=shirt,
                trousers=trousers,
                keypoints=kp,
            )
        )
    return out
