"""Hand posture (seed 000): raised hand, waving, pointing or none, from 2D keypoints.

Per frame (:func:`hand_posture`), each arm is judged against the torso's image length ``T``
(neck, or mid-shoulders, to mid-hip) on an upright body (a lying person's arms are not judged):

- **raised**: the wrist above the shoulder by more than ``raised * T``;
- **pointing**: the arm held out: the wrist at about shoulder height (within
  ``level * T``) and either reaching sideways beyond ``reach * T`` or with the elbow also at
  shoulder height (an arm pointing at the camera is foreshortened but stays level);
- **none** otherwise. With the wrist hidden or outside the image, an elbow above the
  shoulder by ``raised * T`` is a raised hand. A raised hand beats pointing when the arms disagree.

Waving needs several frames (:class:`WaveDetector`): a hand raised in most frames of a short
window whose wrist swings sideways relative to its elbow by more than ``swing * T``
(standard deviation), which a still raised hand does not.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from skills.perception.camera.coco import (
    L_ELBOW,
    L_HIP,
    L_SHOULDER,
    L_WRIST,
    NECK,
    R_ELBOW,
    R_HIP,
    R_SHOULDER,
    R_WRIST,
)

MIN_CONFIDENCE = 0.1
_ARMS = ((R_SHOULDER, R_ELBOW, R_WRIST), (L_SHOULDER, L_ELBOW, L_WRIST))


class HandPosture(StrEnum):
    NONE = "none"
    RAISED = "raised_hand"
    WAVING = "waving"
    POINTING = "pointing"


@dataclass(frozen=True, slots=True)
class HandThresholds:
    """Thresholds in torso lengths."""

    raised: float = 0.25
    level: float = 0.35
    reach: float = 0.6
    elbow_level: float = 0.3
    swing: float = 0.075
    upright_deg: float = 45.0


def _torso_px(kp: np.ndarray, th: HandThresholds) -> float | None:
    """Torso image length [px] of an upright body, else ``None``."""
    hips = [i for i in (R_HIP, L_HIP) if kp[i, 2] > MIN_CONFIDENCE]
    top = [NECK] if kp[NECK, 2] > MIN_CONFIDENCE else []
    top = top or [i for i in (R_SHOULDER, L_SHOULDER) if kp[i, 2] > MIN_CONFIDENCE]
    if not top or not hips:
        return None
    d = kp[hips, :2].mean(axis=0) - kp[top, :2].mean(axis=0)
    length = math.hypot(float(d[0]), float(d[1]))
    if length < 1.0 or math.degrees(math.atan2(abs(float(d[0])), float(d[1]))) > th.upright_deg:
        return None
    return length


def _arm(
    kp: np.ndarray, arm: tuple[int, int, int], torso: float, th: HandThresholds
) -> HandPosture:
    sh, el, wr = arm
    if kp[sh, 2] <= MIN_CONFIDENCE:
        return HandPosture.NONE
    if kp[wr, 2] <= MIN_CONFIDENCE:
        # The wrist is hidden or out of the image: an elbow above the shoulder is raised.
        if kp[el, 2] > MIN_CONFIDENCE and (kp[sh, 1] - kp[el, 1]) / torso > th.raised:
            return HandPosture.RAISED
        return HandPosture.NONE
    up = (kp[sh, 1] - kp[wr, 1]) / torso
    if up > th.raised:
        return HandPosture.RAISED
    if abs(up) < th.level:
        reach = abs(kp[wr, 0] - kp[sh, 0]) / torso
        elbow_level = (
            kp[el, 2] > MIN_CONFIDENCE and abs(kp[el, 1] - kp[sh, 1]) / torso < th.elbow_level
        )
        if reach > th.reach or elbow_level:
            return HandPosture.POINTING
    return HandPosture.NONE


def hand_posture(keypoints: np.ndarray, th: HandThresholds | None = None) -> HandPosture:
    """The hand posture of one detection ``(18, 3)`` in one frame (never WAVING: that needs
    :class:`WaveDetector`)."""
    th = th or HandThresholds()
    torso = _torso_px(keypoints, th)
    if torso is None:
        return HandPosture.NONE
    found = {_arm(keypoints, arm, torso, th) for arm in _ARMS}
    for p in (HandPosture.RAISED, HandPosture.POINTING):
        if p in found:
            return p
    return HandPosture.NONE


def wrist_swing(keypoints: np.ndarray, th: HandThresholds | None = None) -> float | None:
    """The raised wrist's sideways offset from its elbow in torso lengths (``None`` if no arm
    is raised with its elbow seen)."""
    th = th or HandThresholds()
    torso = _torso_px(keypoints, th)
    if torso is None:
        return None
    for arm in _ARMS:
        _, el, wr = arm
        if (
            _arm(keypoints, arm, torso, th) is HandPosture.RAISED
            and keypoints[el, 2] > MIN_CONFIDENCE
        ):
            return float(keypoints[wr, 0] - keypoints[el, 0]) / torso
    return None


class WaveDetector:
    """One person's hand posture over the last ``window`` frames (fed by whoever tracks them).

    :meth:`update` takes that person's detection in each new frame and returns the hand
    posture: WAVING once at least ``min_frames`` frames are in and the hand was raised in at
    least ``raised_share`` of them with a sideways wrist swing above ``swing``; otherwise the
    frame's own posture.
    """

    def __init__(
        self,
        window: int = 10,
        min_frames: int = 5,
        raised_share: float = 0.6,
        th: HandThresholds | None = None,
    ) -> None:
        if not 2 <= min_frames <= window:
            raise ValueError(f"need 2 <= min_frames <= window, got {min_frames}, {window}")
        self.th = th or HandThresholds()
        self.min_frames = min_frames
        self.raised_share = raised_share
        self._swing: deque[float | None] = deque(maxlen=window)

    def update(self, keypoints: np.ndarray) -> HandPosture:
        now = hand_posture(keypoints, self.th)
        self._swing.append(wrist_swing(keypoints, self.th))
        return HandPosture.WAVING if self.waving() else now

    def waving(self) -> bool:
        n = len(self._swing)
        raised = [s for s in self._swing if s is not None]
        if n < self.min_frames or len(raised) < max(2, self.raised_share * n):
            return False
        return float(np.std(raised)) > self.th.swing

    def reset(self) -> None:
        self._swing.clear()
