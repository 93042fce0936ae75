"""People and faces in a real photograph without a pose model: OpenCV's HOG people detector
(Dalal & Triggs 2005, the default linear SVM OpenCV ships) and its Haar frontal-face cascade
(Viola & Jones 2001, ``haarcascade_frontalface_default.xml`` from ``cv2.data.haarcascades``).

- The image is scaled down so its longer side is at most ``max_side_px`` for detection (HOG
  cost grows with the pixel count); boxes are reported in the original image's pixels.
- HOG detections below ``min_hog_score`` (the SVM margin) are dropped and the rest reduced by
  non-maximum suppression (IoU ``nms_iou``).
- Each face is given to the HOG body whose upper :data:`HEAD_SPAN` it lies in (the largest
  such face per body); a face no body claims (a portrait: HOG needs the whole body) becomes a
  person of its own, its box derived from the face with the proportions below; a HOG body
  with at least half its area (:data:`INSIDE_FACE_PERSON`) inside such a person's box is
  dropped: it is part of that person, whom HOG saw only in part, or something in front of
  them (a helmet on a lap).

Boxes are ``(x, y, w, h)`` in pixels, clipped to the image.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import cv2
import numpy as np

HEAD_SPAN = 0.4
"""A face belongs to a body whose box's upper this fraction contains the face's centre."""
BODY_WIDTH_FACES = 3.0
"""A face-derived person box is this many face widths wide (the shoulders)..."""
BODY_HEIGHT_FACES = 7.5
"""...and this many face heights tall from the top of the head (an adult is ~7.5 heads)."""
HEAD_TOP_FACES = 0.25
"""The detector's face box starts at the eyebrows; the head begins this many face heights above."""

INSIDE_FACE_PERSON = 0.5
"""A HOG body with this share of its area inside a face-derived person's box is dropped."""

Box = tuple[int, int, int, int]


@dataclass(frozen=True, slots=True)
class DetectParams:
    max_side_px: int = 640
    min_hog_score: float = 0.5
    nms_iou: float = 0.4
    hog_scale: float = 1.05
    face_min_px: int = 24
    face_neighbours: int = 5


@dataclass(frozen=True, slots=True)
class ImagePerson:
    """One person found in an image: ``box`` (x, y, w, h) [px]; ``source`` "hog" (the body
    detector) or "face" (derived from a face alone); ``score`` the HOG SVM margin (None for
    face-derived people); ``face`` the face box, or None if no face was found."""

    box: Box
    source: str
    score: float | None
    face: Box | None


@cache
def _hog() -> cv2.HOGDescriptor:
    hog = cv2.HOGDescriptor()
    hog.setSVMDetector(cv2.HOGDescriptor_getDefaultPeopleDetector())
    return hog


@cache
def _face_cascade() -> cv2.CascadeClassifier:
    path = cv2.data.haarcascades + "haarcascade_frontalface_default.xml"
    cascade = cv2.CascadeClassifier(path)
    if cascade.empty():
        raise FileNotFoundError(f"OpenCV's face cascade is missing: {path}")
    return cascade


def _clip(x: float, y: float, w: float, h: float, shape_hw: tuple[int, int]) -> Box:
    H, W = shape_hw
    x0, y0 = max(0, round(x)), max(0, round(y))
    x1, y1 = min(W, round(x + w)), min(H, round(y + h))
    return x0, y0, max(0, x1 - x0), max(0, y1 - y0)


def face_body_box(face: Box, shape_hw: tuple[int, int]) -> Box:
    """The person box a face implies: :data:`BODY_WIDTH_FACES` face widths wide, centred on
    the face, from :data:`HEAD_TOP_FACES` above it down :data:`BODY_HEIGHT_FACES` face
    heights, clipped to the image."""
    fx, fy, fw, fh = face
    w = BODY_WIDTH_FACES * fw
    top = fy - HEAD_TOP_FACES * fh
    return _clip(fx + fw / 2 - w / 2, top, w, BODY_HEIGHT_FACES * fh, shape_hw)


def detect_faces(grey: np.ndarray, params: DetectParams | None = None) -> list[Box]:
    """Frontal faces (x, y, w, h) in a greyscale uint8 image, largest first."""
    p = params or DetectParams()
    found = _face_cascade().detectMultiScale(
        grey, scaleFactor=1.1, minNeighbors=p.face_neighbours, minSize=(p.face_min_px,) * 2
    )
    faces = [tuple(int(v) for v in f) for f in np.asarray(found).reshape(-1, 4)]
    return sorted(faces, key=lambda f: -f[2] * f[3])  # type: ignore[return-value]


def detect_bodies(grey: np.ndarray, params: DetectParams | None = None) -> list[tuple[Box, float]]:
    """Whole-body HOG detections ((x, y, w, h), SVM score) in a greyscale uint8 image, best
    first, after the score threshold and non-maximum suppression."""
    p = params or DetectParams()
    h, w = grey.shape[:2]
    if h < 128 or w < 64:  # smaller than the detector's window
        return []
    rects, weights = _hog().detectMultiScale(
        grey, winStride=(8, 8), padding=(8, 8), scale=p.hog_scale
    )
    rects = np.asarray(rects).reshape(-1, 4)
    scores = np.asarray(weights, dtype=np.float64).reshape(-1)
    if rects.shape[0] == 0:
        return []
    keep = cv2.dnn.NMSBoxes(
        [list(map(int, r)) for r in rects], scores.tolist(), p.min_hog_score, p.nms_iou
    )
    order = sorted((int(i) for i in np.asarray(keep).reshape(-1)), key=lambda i: -scores[i])
    return [(tuple(int(v) for v in rects[i]), float(scores[i])) for i in order]  # type: ignore[misc]


def _scaled(box: Box, factor: float, shape_hw: tuple[int, int]) -> Box:
    return _clip(*(v * factor for v in box), shape_hw)


def detect_people(rgb: np.ndarray, params: DetectParams | None = None) -> list[ImagePerson]:
    """The people in an (H, W, 3) uint8 RGB image: HOG bodies (best first, each with the
    face in its head span if any), then people derived from the faces no body claimed
    (largest first)."""
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.shape[0] == 0 or rgb.shape[1] == 0:
        raise ValueError(f"image must be a non-empty (H, W, 3) array, got shape {rgb.shape}")
    p = params or DetectParams()
    shape = (int(rgb.shape[0]), int(rgb.shape[1]))
    factor = min(1.0, p.max_side_px / max(shape))
    small = rgb if factor == 1.0 else cv2.resize(rgb, None, fx=factor, fy=factor,
                                                 interpolation=cv2.INTER_AREA)  # fmt: skip
    grey = cv2.cvtColor(small, cv2.COLOR_RGB2GRAY)
    inv = 1.0 / factor
    bodies = [(_scaled(b, inv, shape), s) for b, s in detect_bodies(grey, p)]
    faces = [_scaled(f, inv, shape) for f in detect_faces(grey, p)]
    claimed: set[int] = set()
    people = []
    for box, score in bodies:
        bx, by, bw, bh = box
        face = None
        for i, (fx, fy, fw, fh) in enumerate(faces):  # largest first
            cx, cy = fx + fw / 2, fy + fh / 2
            if i not in claimed and bx <= cx <= bx + bw and by <= cy <= by + HEAD_SPAN * bh:
                face = faces[i]
                claimed.add(i)
                break
        people.append(ImagePerson(box, "hog", score, face))
    from_faces = [
        ImagePerson(face_body_box(face, shape), "face", None, face)
        for i, face in enumerate(faces)
        if i not in claimed
    ]
    people = [
        p
        for p in people
        if p.face is not None
        or all(_inside_share(p.box, q.box) < INSIDE_FACE_PERSON for q in from_faces)
    ]
    return people + from_faces


def _inside_share(a: Box, b: Box) -> float:
    """The share of box ``a``'s area that lies inside box ``b``."""
    w = min(a[0] + a[2], b[0] + b[2]) - max(a[0], b[0])
    h = min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1])
    return max(0, w) * max(0, h) / max(1, a[2] * a[3])
