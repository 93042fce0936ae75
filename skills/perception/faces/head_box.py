"""Which face belongs to which pose detection: the head box from the COCO-18 keypoints.

The head box is centred on the mean of the detected head keypoints (nose, eyes, ears) and
sized from their spread, or from the neck-to-nose distance, or (head unseen) from the
shoulders' width, so that a face detector or a face reported by the camera can be given to
the right person. A face goes to the detection whose head box holds its centre, the nearest
head centre winning when several do, each detection getting at most one face (optimal
assignment on the centre distance, scipy).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.optimize import linear_sum_assignment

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
    neck or shoulders was seen."""
    kp = np.asarray(keypoints, dtype=np.float64)
    seen = kp[:, 2] > MIN_CONFIDENCE
    head = [i for i in _HEAD if seen[i]]
    side = 0.0
    if head:
        pts = kp[head, :2]
        cx, cy = pts.mean(axis=0)
        if len(head) >= 2:
            side = 1.5 * float(np.ptp(pts[:, 0]))
        if seen[_NECK] and seen[_NOSE]:
            side = max(side, HEAD_PER_NECK_NOSE * float(np.hypot(*(kp[_NOSE, :2] - kp[_NECK, :2]))))
    elif seen[_NECK]:
        cx, cy = kp[_NECK, :2]  # moved up once the size is known
    else:
        return None
    if all(seen[i] for i in _SHOULDERS):
        width = float(np.hypot(*(kp[_SHOULDERS[0], :2] - kp[_SHOULDERS[1], :2])))
        side = max(side, HEAD_PER_SHOULDERS * width)
    if side <= 0.0:
        return None
    if not head:  # only the neck: the head's centre is ~0.8 shoulder widths above it
        cy -= 1.3 * side
    return (float(cx - side / 2), float(cy - side / 2), side, side)


def assign_faces(
    face_boxes: Sequence[tuple[float, float, float, float]], keypoints: np.ndarray
) -> list[int | None]:
    """For each detection in ``keypoints`` ``(P, 18, 3)``, the index of its face among
    ``face_boxes`` (x, y, w, h) [px], or None."""
    n = int(np.asarray(keypoints).shape[0]) if len(keypoints) else 0
    out: list[int | None] = [None] * n
    if n == 0 or not face_boxes:
        return out
    heads = [head_box(keypoints[p]) for p in range(n)]
    fc = np.array([(x + w / 2, y + h / 2) for x, y, w, h in face_boxes])
    cost = np.full((n, len(face_boxes)), 1e9)
    for p, hb in enumerate(heads):
        if hb is None:
            continue
        x, y, w, h = hb
        centre = np.array([x + w / 2, y + h / 2])
        d = np.linalg.norm(fc - centre, axis=1)
        inside = (fc[:, 0] >= x) & (fc[:, 0] <= x + w) & (fc[:, 1] >= y) & (fc[:, 1] <= y + h)
        cost[p, inside] = d[inside]
    rows, cols = linear_sum_assignment(cost)
    for r, c in zip(rows, cols, strict=True):
        if cost[r, c] < 1e9:
            out[int(r)] = int(c)
    return out
