"""The COCO-18 keypoint layout of :data:`executive.port.COCO18_KEYPOINTS`: indices and limbs."""

from __future__ import annotations

import numpy as np

from executive.port import COCO18_KEYPOINTS

N_KEYPOINTS = len(COCO18_KEYPOINTS)
(NOSE, NECK, R_SHOULDER, R_ELBOW, R_WRIST, L_SHOULDER, L_ELBOW, L_WRIST, R_HIP, R_KNEE,
 R_ANKLE, L_HIP, L_KNEE, L_ANKLE, R_EYE, L_EYE, R_EAR, L_EAR) = range(N_KEYPOINTS)  # fmt: skip

LIMBS: dict[str, tuple[int, int]] = {
    "shoulders": (R_SHOULDER, L_SHOULDER),
    "r_torso": (NECK, R_HIP),
    "l_torso": (NECK, L_HIP),
    "r_upper_arm": (R_SHOULDER, R_ELBOW),
    "l_upper_arm": (L_SHOULDER, L_ELBOW),
    "r_forearm": (R_ELBOW, R_WRIST),
    "l_forearm": (L_ELBOW, L_WRIST),
    "r_thigh": (R_HIP, R_KNEE),
    "l_thigh": (L_HIP, L_KNEE),
    "r_shin": (R_KNEE, R_ANKLE),
    "l_shin": (L_KNEE, L_ANKLE),
}
"""Limbs (segments between two keypoints) by name, as OpenPose draws them."""


def check_keypoints(keypoints: np.ndarray, what: str = "keypoints") -> np.ndarray:
    """``keypoints`` as a float64 ``(18, 3)`` array of ``(u_px, v_px, confidence)``;
    ValueError naming the problem otherwise (wrong shape, NaN)."""
    arr = np.asarray(keypoints, dtype=np.float64)
    if arr.shape != (N_KEYPOINTS, 3):
        raise ValueError(f"{what} must have shape ({N_KEYPOINTS}, 3), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} contains NaN or inf")
    return arr


def visible(keypoints: np.ndarray, min_confidence: float = 0.0) -> np.ndarray:
    """Boolean mask ``(18,)`` (or ``(P, 18)``) of keypoints detected above ``min_confidence``."""
    return keypoints[..., 2] > min_confidence
