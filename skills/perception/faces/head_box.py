"""Which face belongs to which pose detection: the head box from the COCO-18 keypoints.

The head box is centred on the mean of the detected head keypoints (nose, eyes, ears) and
sized from their spread, or from the neck-to-nose distance, or (head unseen) from the
shoulders' width, so that a face detector or a face reported by the camera can be given to
the right person. A face goes to the detection whose head box holds its centre, the nearest
head centre winning when several do, each detection getting at most one face (pairs taken
nearest first).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from executive.port import COCO18_KEYPOINTS

_IDX = {name: i for i, name in enumerate(COCO18_KEYPOINTS)}
_HEAD = [_IDX[n] for n in ("nose", "r_eye", "l_eye", "r_ear", "l_ear")]
_NECK, _NOSE = _IDX["neck"], _IDX["nose"]
_SHOULDERS = (_IDX["r_shoulder"], _IDX["l_shoulder"])
MIN_CONFIDENCE = 0.1
"""Keypoints below this confidence are not used."""
HEAD_PER_NECK_NOSE = 1.6
"""Head box side per neck-to-nose distance (the neck keypoint is the shoulder line's middle,
the nose about 0.6 head heights above it)."""
HEAD_PER_SHOULDERS = 0.6
"""Head box side per shoulder width (a head is about 0.4-0.6 shoulder widths)."""


def head_box(keypoints: np.ndarray) -> tuple[float, float, float, float] | None:
    """(x, y, w, h) [px] around the head of one detection ``(18, 3)``; None if no head part,
    neck or shoulders was seen. (Plain floats: this runs for every person of every frame.)"""
    kp = np.asarray(keypoints, dtype=np.float64).tolist()
    seen = [row[2] > MIN_CONFIDENCE for row in kp]
    head = [kp[i] for i in _HEAD if seen[i]]
    side = 0.0
    if head:
        us, vs = [p[0] for p in head], [p[1] for p in head]
        cx, cy = sum(us) / len(us), sum(vs) / len(vs)
        if len(head) >= 2:
            side = 1.5 * (max(us) - min(us))
        if seen[_NECK] and seen[_NOSE]:
            nose, neck = kp[_NOSE], kp[_NECK]
            side = max(side, HEAD_PER_NECK_NOSE * math.hypot(nose[0] - neck[0], nose[1] - neck[1]))
    elif seen[_NECK]:
        cx, cy = kp[_NECK][0], kp[_NECK][1]  # moved up once the size is known
    else:
        return None
    rs, ls = _SHOULDERS
    if seen[rs] and seen[ls]:
        width = math.hypot(kp[rs][0] - kp[ls][0], kp[rs][1] - kp[ls][1])
        side = max(side, HEAD_PER_SHOULDERS * width)
    if side <= 0.0:
        return None
    if not head:  # only the neck: the head's centre is ~0.8 shoulder widths above it
        cy -= 1.3 * side
    return (cx - side / 2, cy - side / 2, side, side)


def assign_faces(
    face_boxes: Sequence[tuple[float, float, float, float]], keypoints: np.ndarray
) -> list[int | None]:
    """For each detection in ``keypoints`` ``(P, 18, 3)``, the index of its face among
    ``face_boxes`` (x, y, w, h) [px], or None. Pairs (a face centre inside a head box) are
    taken nearest first, each face and each detection at most once."""
    n = len(keypoints)
    out: list[int | None] = [None] * n
    if n == 0 or not face_boxes:
        return out
    centres = [(x + w / 2, y + h / 2) for x, y, w, h in face_boxes]
    pairs = []
    for p in range(n):
        hb = head_box(keypoints[p])
        if hb is None:
            continue
        x, y, w, h = hb
        hx, hy = x + w / 2, y + h / 2
        for j, (fx, fy) in enumerate(centres):
            if x <= fx <= x + w and y <= fy <= y + h:
                pairs.append((math.hypot(fx - hx, fy - hy), p, j))
    used: set[int] = set()
    for _, p, j in sorted(pairs):
        if out[p] is None and j not in used:
            out[p] = j
            used.add(j)
    return out
