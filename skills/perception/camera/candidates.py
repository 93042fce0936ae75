"""Candidate filtering (seed 001, section 2.1): the overall certainty of a detected person.

Seed 001 averages the scores of a skeleton's body parts into one certainty
``Gamma in [0, 1]``, drops the detections below ``Gamma = 0.5`` (set empirically there) and
keeps only the ``N`` best for the costlier 3D stages. OpenPose reports only the parts it
found, so the mean is over the detected keypoints (confidence above 0).
"""

from __future__ import annotations

import numpy as np

MIN_CERTAINTY = 0.5
"""Seed 001's threshold on Gamma."""


def certainty(keypoints: np.ndarray) -> np.ndarray:
    """Gamma per detection: the mean confidence of its detected keypoints (0 if none).

    ``keypoints`` is ``(18, 3)`` or ``(P, 18, 3)``; returns a float (array of shape ``(P,)``).
    """
    conf = np.asarray(keypoints, dtype=np.float64)[..., 2]
    seen = conf > 0.0
    n = seen.sum(axis=-1)
    total = np.where(seen, conf, 0.0).sum(axis=-1)
    return np.where(n > 0, total / np.maximum(n, 1), 0.0)


def select_candidates(
    keypoints: np.ndarray, min_certainty: float = MIN_CERTAINTY, max_people: int | None = None
) -> np.ndarray:
    """Indices of the detections in ``keypoints`` ``(P, 18, 3)`` whose certainty is at least
    ``min_certainty``, best first, at most ``max_people`` of them (``None``: all)."""
    kp = np.asarray(keypoints, dtype=np.float64)
    if kp.ndim != 3 or kp.shape[1:] != (18, 3):
        raise ValueError(f"keypoints must have shape (P, 18, 3), got {kp.shape}")
    if max_people is not None and max_people < 0:
        raise ValueError(f"max_people must be >= 0, got {max_people}")
    gamma = certainty(kp)
    order = np.argsort(-gamma, kind="stable")
    keep = order[gamma[order] >= min_certainty]
    return keep if max_people is None else keep[:max_people]
