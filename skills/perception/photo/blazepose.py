"""A real pose model for photographs: mediapipe's BlazePose, mapped to COCO-18.

mediapipe 0.10.21's legacy ``solutions.pose`` ships BlazePose (33 landmarks, one person per
image) inside its wheel, nothing downloads. Its metadata asks for numpy < 2 and
opencv-contrib-python, which clash with ours, so it is not an extra: ``make pose`` installs it
with ``--no-deps`` beside its four runtime needs (absl-py, attrs, flatbuffers, protobuf < 5),
leaving the one OpenCV we have. When it is not importable :func:`load_blazepose` returns
None and ``athome describe`` falls back to HOG and face detection.

**Mapping to COCO-18** (:data:`executive.port.COCO18_KEYPOINTS`): nose, eyes (BlazePose's
eye centres 2 and 5), ears, shoulders, elbows, wrists, hips, knees and ankles are the
landmarks of the same name (BlazePose's "left" is the person's left, as COCO's); the neck,
which BlazePose lacks, is the shoulders' midpoint with the lower of their two confidences.
A keypoint's confidence is the landmark's ``visibility``; landmarks outside the image get 0.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

# BlazePose landmark index of each COCO-18 keypoint; the neck (-1) is computed.
BLAZEPOSE_OF_COCO18 = (
    0,  # nose
    -1,  # neck: mid-shoulders
    12, 14, 16,  # r_shoulder, r_elbow, r_wrist
    11, 13, 15,  # l_shoulder, l_elbow, l_wrist
    24, 26, 28,  # r_hip, r_knee, r_ankle
    23, 25, 27,  # l_hip, l_knee, l_ankle
    5, 2,  # r_eye, l_eye
    8, 7,  # r_ear, l_ear
)  # fmt: skip
N_BLAZEPOSE = 33
MODEL = "mediapipe-0.10.21 BlazePose (legacy solutions.pose, 33 landmarks mapped to COCO-18)"


def blazepose_to_coco18(landmarks: np.ndarray, width_px: int, height_px: int) -> np.ndarray:
    """COCO-18 keypoints ``(18, 3)`` (u_px, v_px, confidence) from BlazePose landmarks
    ``(33, 3)`` (x, y normalised to the image, visibility)."""
    lm = np.asarray(landmarks, dtype=np.float64)
    if lm.shape != (N_BLAZEPOSE, 3) or not np.all(np.isfinite(lm)):
        raise ValueError(f"BlazePose landmarks must be a finite ({N_BLAZEPOSE}, 3) array")
    u, v = lm[:, 0] * width_px, lm[:, 1] * height_px
    inside = (u >= 0) & (u <= width_px - 1) & (v >= 0) & (v <= height_px - 1)
    conf = np.where(inside, np.clip(lm[:, 2], 0.0, 1.0), 0.0)
    out = np.zeros((18, 3))
    for k, j in enumerate(BLAZEPOSE_OF_COCO18):
        if j >= 0:
            out[k] = (u[j], v[j], conf[j]) if conf[j] > 0 else (0.0, 0.0, 0.0)
    c = min(conf[11], conf[12])
    if c > 0:
        out[1] = ((u[11] + u[12]) / 2, (v[11] + v[12]) / 2, c)
    return out


class BlazePose:
    """mediapipe's BlazePose on still images (``static_image_mode``, model complexity 1)."""

    name = MODEL

    def __init__(self, mp_pose: Any) -> None:
        self._pose = mp_pose.Pose(static_image_mode=True, model_complexity=1)

    def keypoints(self, rgb: np.ndarray) -> np.ndarray:
        """``(P, 18, 3)`` COCO-18 keypoints of the people found (BlazePose finds one)."""
        h, w = rgb.shape[:2]
        result = self._pose.process(np.ascontiguousarray(rgb, dtype=np.uint8))
        if result.pose_landmarks is None:
            return np.zeros((0, 18, 3))
        lm = np.array([(p.x, p.y, p.visibility) for p in result.pose_landmarks.landmark])
        return blazepose_to_coco18(lm, w, h)[None]


def load_blazepose() -> BlazePose | None:
    """BlazePose if mediapipe is installed (``make pose``), else None."""
    os.environ.setdefault("GLOG_minloglevel", "2")  # mediapipe's C++ start-up chatter
    os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "2")
    try:
        from mediapipe.python.solutions import pose as mp_pose
    except ImportError:
        return None
    return BlazePose(mp_pose)
