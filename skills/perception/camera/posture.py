"""Body posture (standing / sitting / lying) from 2D keypoints by a scoring system (seed 000).

Seed 000 scores each posture with one or several criteria on the limbs and joints of
interest, under its hypothesis H1: the camera's view is parallel to the ground, so the image
row of the horizon (:func:`horizon_row_px`; the middle row for a level camera, moved by the
camera's tilt) separates what is above the camera's height from what is below it. The
criteria here (each worth the points in :class:`PostureThresholds`):

- **standing**: upright torso; thighs long and vertical in the image (relative to the
  torso); legs reaching well below the hips; the head above the horizon (Th1, H1).
- **sitting**: upright torso; thighs short in the image (horizontal, or foreshortened when
  pointing at the camera); the head below the horizon (Th1, H1) while the hips are far below
  it: the horizon ratio ``(v_hip - v_h) / (v_neck - v_h)`` above Th2 (equal depths: the ratio
  of the hips' and the neck's heights below the camera).
- **lying**: a torso far from upright in the image; a body wider than tall; the neck and the
  hips at about the same height below the horizon (horizon ratio near 1, below Th2).

With an RGB-D camera the 3D body parts (:mod:`.body3d`, map frame, ``z`` up) add two
criteria that need no hypothesis on the camera, each worth :attr:`PostureThresholds.depth_points`:
the height of the neck (or shoulders) above the floor (standing above
``standing_neck_m``, lying below ``lying_neck_m``, sitting between) and the torso's 3D angle
from the vertical (lying beyond ``flat_deg``). Without depth the 2D criteria decide alone
(the seed's method; the benchmark reports both).

The posture with the highest score wins (ties: standing, then sitting, then lying); with no
criterion measurable (too few keypoints) the posture is unknown.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from executive.port import CameraIntrinsics, Pose3D
from skills.perception.camera.coco import (
    L_ANKLE,
    L_EAR,
    L_EYE,
    L_HIP,
    L_KNEE,
    L_SHOULDER,
    NECK,
    NOSE,
    R_ANKLE,
    R_EAR,
    R_EYE,
    R_HIP,
    R_KNEE,
    R_SHOULDER,
)

MIN_CONFIDENCE = 0.2
"""Keypoints below this confidence are not used."""


class BodyPosture(StrEnum):
    STANDING = "standing"
    SITTING = "sitting"
    LYING = "lying"
    UNKNOWN = "unknown"


@dataclass(frozen=True, slots=True)
class PostureThresholds:
    """The scoring system's thresholds (angles [deg], ratios of the torso's image length)."""

    upright_deg: float = 30.0
    """Torso within this of the image vertical: upright."""
    flat_deg: float = 55.0
    """Torso further than this from vertical: lying."""
    long_thigh: float = 0.55
    """Thigh's vertical image extent over the torso's length above this: standing."""
    short_thigh: float = 0.40
    """... below this: sitting."""
    long_leg: float = 1.1
    """Ankle below hip by more than this many torso lengths: standing."""
    horizon_ratio: float = 1.8
    """Th2: the horizon ratio above this: sitting; in (1 / this, this): lying."""
    head_margin: float = 0.05
    """Th1: the head counts as above/below the horizon beyond this many torso lengths."""
    wide_aspect: float = 1.2
    """Keypoints' bounding box this much wider than tall: lying."""
    standing_neck_m: float = 1.08
    """3D: a neck higher than this above the floor: standing [m]."""
    lying_neck_m: float = 0.72
    """3D: a neck lower than this: lying [m]."""
    depth_points: float = 2.0
    """Points each 3D criterion is worth."""


@dataclass(frozen=True, slots=True)
class PostureScores:
    """Each posture's score and the winner."""

    standing: float
    sitting: float
    lying: float
    posture: BodyPosture


def horizon_row_px(intrinsics: CameraIntrinsics, camera_pose: Pose3D | None) -> float:
    """Image row of the horizon [px]: ``cy`` for a level camera (H1), ``cy + fy tan(tilt)``
    for one tilted up by ``tilt`` (the optical axis' elevation, from the camera pose)."""
    if camera_pose is None:
        return intrinsics.cy_px
    axis = np.asarray(camera_pose.rotation, dtype=float)[:, 2]
    tilt = math.atan2(float(axis[2]), math.hypot(float(axis[0]), float(axis[1])))
    return intrinsics.cy_px + intrinsics.fy_px * math.tan(tilt)


def _mean(kp: np.ndarray, idx: tuple[int, ...]) -> tuple[float, float] | None:
    ok = [i for i in idx if kp[i, 2] > MIN_CONFIDENCE]
    if not ok:
        return None
    return (sum(float(kp[i, 0]) for i in ok) / len(ok), sum(float(kp[i, 1]) for i in ok) / len(ok))


def posture_scores(
    keypoints: np.ndarray,
    horizon_px: float,
    th: PostureThresholds | None = None,
    parts_m: np.ndarray | None = None,
) -> PostureScores:
    """Score one detection ``(18, 3)`` with the horizon at image row ``horizon_px``, and its
    3D body parts ``parts_m`` ``(18, 3)`` (map frame, ``nan`` = unknown) when given."""
    th = th or PostureThresholds()
    kp = keypoints
    neck = (
        _mean(kp, (NECK,)) if kp[NECK, 2] > MIN_CONFIDENCE else _mean(kp, (R_SHOULDER, L_SHOULDER))
    )
    hip = _mean(kp, (R_HIP, L_HIP))
    knee = _mean(kp, (R_KNEE, L_KNEE))
    ankle = _mean(kp, (R_ANKLE, L_ANKLE))
    head = _mean(kp, (NOSE, R_EYE, L_EYE, R_EAR, L_EAR))
    stand = sit = lie = 0.0
    measured = False
    torso = None
    if neck is not None and hip is not None:
        dv, du = hip[1] - neck[1], hip[0] - neck[0]
        torso = math.hypot(du, dv)
        if torso > 1.0:
            measured = True
            angle = math.degrees(math.atan2(abs(du), dv))  # 0: neck straight above the hips
            if angle < th.upright_deg:
                stand += 1.0
                sit += 1.0
            elif angle > th.flat_deg:
                lie += 2.0
            # H1: the hips far below the horizon while the neck is just below it.
            a, b = hip[1] - horizon_px, neck[1] - horizon_px
            if b > th.head_margin * torso and a > 0:
                ratio = a / b
                if ratio > th.horizon_ratio:
                    sit += 1.0
                elif ratio > 1.0 / th.horizon_ratio:
                    lie += 1.0
        else:
            torso = None
    if torso is not None and hip is not None and knee is not None:
        thigh = (knee[1] - hip[1]) / torso
        if thigh > th.long_thigh:
            stand += 1.0
        elif thigh < th.short_thigh and lie == 0.0:
            sit += 1.0
    if torso is not None and hip is not None and ankle is not None:
        if (ankle[1] - hip[1]) / torso > th.long_leg:
            stand += 1.0
    if torso is not None and head is not None:
        above = (horizon_px - head[1]) / torso
        if above > th.head_margin:
            stand += 1.0
        elif above < -th.head_margin:
            sit += 0.5
            lie += 0.5
    seen = kp[:, 2] > MIN_CONFIDENCE
    if seen.sum() >= 4:
        u, v = kp[seen, 0], kp[seen, 1]
        w, h = float(u.max() - u.min()), float(v.max() - v.min())
        if h > 0 and w > th.wide_aspect * h:
            lie += 1.0
        measured = True
    if parts_m is not None:
        s3, t3, l3 = _depth_scores(parts_m, th)
        stand, sit, lie = stand + s3, sit + t3, lie + l3
        measured = measured or (s3 + t3 + l3) > 0
    best = max((stand, BodyPosture.STANDING), (sit, BodyPosture.SITTING), (lie, BodyPosture.LYING),
               key=lambda s: s[0])  # fmt: skip
    posture = best[1] if measured and best[0] > 0 else BodyPosture.UNKNOWN
    return PostureScores(stand, sit, lie, posture)


def _depth_scores(parts_m: np.ndarray, th: PostureThresholds) -> tuple[float, float, float]:
    """The 3D criteria's points (standing, sitting, lying)."""
    finite = np.isfinite(parts_m).all(axis=1)
    pick = [i for i in (NECK,) if finite[i]] or [i for i in (R_SHOULDER, L_SHOULDER) if finite[i]]
    stand = sit = lie = 0.0
    if pick:
        neck = parts_m[pick].mean(axis=0)
        z = float(neck[2])
        if z > th.standing_neck_m:
            stand += th.depth_points
        elif z < th.lying_neck_m:
            lie += th.depth_points
        else:
            sit += th.depth_points
        hips = [i for i in (R_HIP, L_HIP) if finite[i]]
        if hips:
            axis = neck - parts_m[hips].mean(axis=0)
            norm = float(np.linalg.norm(axis))
            if norm > 0.15:
                angle = math.degrees(math.acos(max(-1.0, min(1.0, float(axis[2]) / norm))))
                if angle > th.flat_deg:
                    lie += th.depth_points
    return stand, sit, lie


def body_posture(
    keypoints: np.ndarray,
    intrinsics: CameraIntrinsics,
    camera_pose: Pose3D | None = None,
    th: PostureThresholds | None = None,
    parts_m: np.ndarray | None = None,
) -> BodyPosture:
    """The posture of one detection ``(18, 3)`` seen by a camera (level if no pose given),
    with its 3D body parts if depth is available."""
    horizon = horizon_row_px(intrinsics, camera_pose)
    return posture_scores(keypoints, horizon, th, parts_m).posture
