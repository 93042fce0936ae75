"""The mistakes a bottom-up pose network (OpenPose-like) makes, applied to clean detections.

Each function works on detections ``(D, 18, 3)`` ``(u_px, v_px, confidence)`` (COCO-18
order, missing keypoints all zero) and draws only from the generator it is given, so a
trial's camera seed reproduces every mistake:

- :func:`swap_probability` / :func:`swap_left_right`: left and right exchanged, rarely on a
  person facing the camera and often from behind (the network learnt mostly frontal people)
  and from the side; sometimes only the legs are swapped (crossed legs);
- :func:`border_factor`: keypoints near the image border lose confidence (the network's
  receptive field is cut off), so joints at the border are often lost;
- :func:`merge_and_split`: when people overlap in the image the limb-grouping stage merges
  a limb of the person behind into the person in front, or splits one person into an upper
  and a lower skeleton;
- :func:`blur_factor`: confidence falls with motion blur (image-plane speed x exposure).

Occluded-joint guesses and the skeleton-shaped false positives on chairs, coats and
pictures are in :mod:`.keypoints` and :mod:`.false_positives`.
"""

from __future__ import annotations

import numpy as np

N_KEYPOINTS = 18
(NOSE, NECK, R_SH, R_EL, R_WR, L_SH, L_EL, L_WR, R_HIP, R_KNEE, R_ANK, L_HIP, L_KNEE, L_ANK,
 R_EYE, L_EYE, R_EAR, L_EAR) = range(N_KEYPOINTS)  # fmt: skip

MIRROR = np.array(
    [NOSE, NECK, L_SH, L_EL, L_WR, R_SH, R_EL, R_WR, L_HIP, L_KNEE, L_ANK, R_HIP, R_KNEE, R_ANK,
     L_EYE, R_EYE, L_EAR, R_EAR]
)  # fmt: skip
"""Index of each keypoint's left/right counterpart (itself for the nose and neck)."""
LEGS_MIRROR = np.arange(N_KEYPOINTS)
LEGS_MIRROR[[R_HIP, R_KNEE, R_ANK, L_HIP, L_KNEE, L_ANK]] = [L_HIP, L_KNEE, L_ANK, R_HIP, R_KNEE,
                                                           R_ANK]  # fmt: skip
"""Only the legs exchanged (the other keypoints stay)."""

LIMB_GROUPS: tuple[tuple[int, ...], ...] = (
    (R_HIP, R_KNEE, R_ANK),
    (L_HIP, L_KNEE, L_ANK),
    (R_KNEE, R_ANK, L_KNEE, L_ANK),
    (R_EL, R_WR),
    (L_EL, L_WR),
)
"""What a merge takes from the person behind: a leg, both lower legs, or a forearm."""
UPPER = np.array([NOSE, NECK, R_SH, R_EL, R_WR, L_SH, L_EL, L_WR, R_EYE, L_EYE, R_EAR, L_EAR])
LOWER = np.array([R_HIP, R_KNEE, R_ANK, L_HIP, L_KNEE, L_ANK])
"""A split detection: the upper body and the legs as two skeletons."""


def swap_probability(view_deg: np.ndarray, front: float, side: float, back: float) -> np.ndarray:
    """Probability of a left/right swap for a person whose face points ``view_deg`` away from
    the camera (0: facing it, 90: profile, 180: back): ``front`` up to 30 deg, linear to
    ``side`` at 90 and to ``back`` at 180."""
    a = np.clip(np.asarray(view_deg, dtype=np.float64), 0.0, 180.0)
    return np.where(
        a <= 30.0,
        front,
        np.where(a <= 90.0, front + (side - front) * (a - 30.0) / 60.0,
                 side + (back - side) * (a - 90.0) / 90.0),
    )  # fmt: skip


def swap_left_right(
    det: np.ndarray, p_swap: np.ndarray, legs_only_share: float, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Detections with left and right exchanged where a draw falls below ``p_swap`` (D,);
    a share ``legs_only_share`` of the swaps exchange the legs only. Returns the detections
    and the kind per detection (0 none, 1 whole body, 2 legs)."""
    d = det.shape[0]
    u = rng.random(d)
    kind = np.where(u < p_swap, np.where(rng.random(d) < legs_only_share, 2, 1), 0)
    if not kind.any():
        return det, kind
    out = det.copy()
    out[kind == 1] = det[kind == 1][:, MIRROR]
    out[kind == 2] = det[kind == 2][:, LEGS_MIRROR]
    return out, kind


def border_factor(
    u: np.ndarray, v: np.ndarray, width: int, height: int, margin_px: float, floor: float
) -> np.ndarray:
    """Confidence kept by keypoints near the image border: ``floor`` on the border pixel,
    rising linearly to 1 at ``margin_px`` inside it."""
    if margin_px <= 0.0:
        return np.ones_like(u)
    d = np.minimum(np.minimum(u + 0.5, width - 0.5 - u), np.minimum(v + 0.5, height - 0.5 - v))
    return np.clip(floor + (1.0 - floor) * d / margin_px, floor, 1.0)


def boxes(det: np.ndarray) -> np.ndarray:
    """Bounding boxes ``(D, 4)`` ``(u0, v0, u1, v1)`` of the visible keypoints."""
    seen = det[:, :, 2] > 0
    big = np.float64(1e9)
    u, v = det[:, :, 0].astype(np.float64), det[:, :, 1].astype(np.float64)
    return np.stack(
        [np.where(seen, u, big).min(1), np.where(seen, v, big).min(1),
         np.where(seen, u, -big).max(1), np.where(seen, v, -big).max(1)], axis=1
    )  # fmt: skip


def overlap_matrix(b: np.ndarray) -> np.ndarray:
    """Intersection over the smaller box's area, for every pair of boxes (D, D), 0 on the
    diagonal."""
    iw = np.minimum(b[:, None, 2], b[None, :, 2]) - np.maximum(b[:, None, 0], b[None, :, 0])
    ih = np.minimum(b[:, None, 3], b[None, :, 3]) - np.maximum(b[:, None, 1], b[None, :, 1])
    inter = np.clip(iw, 0.0, None) * np.clip(ih, 0.0, None)
    area = np.clip(b[:, 2] - b[:, 0], 1.0, None) * np.clip(b[:, 3] - b[:, 1], 1.0, None)
    out = inter / np.minimum(area[:, None], area[None, :])
    np.fill_diagonal(out, 0.0)
    return out


def merge_and_split(
    det: np.ndarray,
    depth_m: np.ndarray,
    *,
    merge_rate: float,
    split_base: float,
    split_overlap: float,
    min_overlap: float,
    keeps: tuple[int, float],
    rng: np.random.Generator,
) -> tuple[np.ndarray, int, int]:
    """Grouping errors between overlapping people.

    For every pair whose boxes overlap by more than ``min_overlap`` (of the smaller box),
    with probability ``merge_rate * overlap`` one limb group (:data:`LIMB_GROUPS`) of the
    person behind (larger ``depth_m``) is given to the one in front (replacing theirs); the
    person behind keeps the rest. Every detection is split into its upper body and its legs
    with probability ``split_base + split_overlap * (its largest overlap)``. Parts left
    with fewer than ``keeps[0]`` keypoints or less than ``keeps[1]`` summed confidence
    disappear. Returns the detections and the numbers of merges and splits.
    """
    d = det.shape[0]
    if d == 0:
        return det, 0, 0
    out = det.copy()
    merges = 0
    ov_max = np.zeros(d)
    if d > 1:
        ov = overlap_matrix(boxes(det))
        ov_max = ov.max(axis=1)
        pairs = np.argwhere(ov > min_overlap).tolist() if merge_rate > 0.0 else []
        for i, j in pairs:
            if j <= i:
                continue
            o = float(ov[i, j])
            if rng.random() >= merge_rate * o:
                continue
            front, back = (i, j) if depth_m[i] <= depth_m[j] else (j, i)
            group = np.array(LIMB_GROUPS[int(rng.integers(len(LIMB_GROUPS)))])
            given = group[out[back, group, 2] > 0]
            if given.size == 0:
                continue
            out[front, given] = out[back, given]
            out[back, given] = 0.0
            merges += 1
    p_split = split_base + split_overlap * ov_max
    split = rng.random(d) < p_split
    parts = [out[~split]]
    for k in np.flatnonzero(split):
        for idx in (UPPER, LOWER):
            part = np.zeros_like(out[k])
            part[idx] = out[k, idx]
            parts.append(part[None])
    res = np.concatenate(parts, axis=0)
    conf = res[:, :, 2]
    ok = ((conf > 0).sum(axis=1) >= keeps[0]) & (conf.sum(axis=1) >= keeps[1])
    return res[ok], merges, int(split.sum())


def blur_factor(blur_px: np.ndarray, reference_px: float) -> np.ndarray:
    """Confidence kept under a motion blur of ``blur_px``: 1 / (1 + (blur / reference)^2)."""
    if reference_px <= 0.0:
        return np.ones_like(blur_px)
    r = blur_px / reference_px
    return 1.0 / (1.0 + r * r)


def exposure_s(brightness: float, normal_s: float, longest_s: float) -> float:
    """Exposure time of an auto-exposing camera: ``normal_s`` in normal light (brightness 1),
    longer in the dark (inversely), at most ``longest_s``."""
    return min(longest_s, normal_s / max(brightness, 1e-3))
