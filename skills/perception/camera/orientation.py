"""A person's orientation from 2D keypoints: seed 001's four-way head rule and seed 000's
continuous estimate (eq. 1).

Both give the heading relative to the *line of sight*: 0 = facing away from the camera
(looking where the camera looks), ``pi`` = facing the camera, ``+pi/2`` = turned to the
camera's left (showing their left side), ``-pi/2`` = to its right. :func:`heading_in_map`
turns it into a map-frame heading with the bearing from the camera to the person.

- **Four-way** (seed 001, 2.2.2): from the presence of the eyes and ears only. Both eyes:
  looking toward the robot; only left-side features (eye and/or ear): looking left (the right
  ones are hidden behind the head); only right-side ones: looking right; none of the four
  (but a person was detected): looking backward. Mixed evidence (both ears and no eye, one
  eye and the opposite ear) is settled by the summed confidences; both ears and no eye is the
  back of the head.
- **Continuous** (seed 000, eq. 1): ``psi = (sum conf_right - sum conf_left) / (sum conf_right
  + sum conf_left)`` over the face parts (eyes, ears) and the shoulders, and the heading
  ``alpha * psi + beta`` with ``alpha = +pi/2, beta = pi`` when the person's front is seen
  and ``alpha = -pi/2, beta = 0`` for the back. The front is seen when the nose is detected,
  else when the right shoulder appears left of the left shoulder in the image (seed 000:
  "front or back side are defined by shoulder sides and/or nose presence"). A pose network
  swaps left and right now and then (most often from behind), which mirrors psi; the sign of
  psi is checked against the head's geometry (nose and single-ear offsets from the neck),
  which a swap does not change (``swap_check``, on by default; the benchmark reports both).
"""

from __future__ import annotations

import math
from enum import StrEnum

import numpy as np

from skills.perception.camera.coco import (
    L_EAR,
    L_EYE,
    L_SHOULDER,
    NECK,
    NOSE,
    R_EAR,
    R_EYE,
    R_SHOULDER,
)

PRESENT_CONFIDENCE = 0.3
"""A head keypoint counts as present for the four-way rule above this confidence."""
NOSE_CONFIDENCE = 0.2
"""The nose counts as seen (front side) above this confidence."""
SIGN_MARGIN = 0.03
"""A head offset counts for the swap check beyond this fraction of the person's image size."""
_RIGHT = (R_EYE, R_EAR, R_SHOULDER)
_LEFT = (L_EYE, L_EAR, L_SHOULDER)


class FourWay(StrEnum):
    """Seed 001's four orientations, relative to the robot."""

    TOWARD = "toward"
    LEFT = "left"
    RIGHT = "right"
    BACKWARD = "backward"

    @property
    def relative_rad(self) -> float:
        """The heading relative to the line of sight this class stands for [rad]."""
        return _RELATIVE[self]


_RELATIVE = {
    FourWay.TOWARD: math.pi,
    FourWay.LEFT: math.pi / 2,
    FourWay.RIGHT: -math.pi / 2,
    FourWay.BACKWARD: 0.0,
}


def wrap_rad(a: float) -> float:
    """``a`` wrapped to ``(-pi, pi]``."""
    w = math.remainder(a, 2.0 * math.pi)
    return math.pi if w == -math.pi else w


def four_way(keypoints: np.ndarray, present: float = PRESENT_CONFIDENCE) -> FourWay:
    """Seed 001's rule on one detection ``(18, 3)``."""
    c = keypoints[:, 2]
    r_eye, l_eye, r_ear, l_ear = (bool(c[i] > present) for i in (R_EYE, L_EYE, R_EAR, L_EAR))
    if r_eye and l_eye:
        return FourWay.TOWARD
    right, left = r_eye or r_ear, l_eye or l_ear
    if not right and not left:
        return FourWay.BACKWARD
    if left and not right:
        return FourWay.LEFT
    if right and not left:
        return FourWay.RIGHT
    if not (r_eye or l_eye):  # both ears, no eye: the back of the head
        return FourWay.BACKWARD
    sr = float(c[R_EYE] + c[R_EAR])
    sl = float(c[L_EYE] + c[L_EAR])
    return FourWay.RIGHT if sr > sl else FourWay.LEFT


def four_way_of(relative_rad: float) -> FourWay:
    """The four-way class whose sector (90 deg wide) contains a relative heading."""
    a = wrap_rad(relative_rad)
    if abs(a) <= math.pi / 4:
        return FourWay.BACKWARD
    if abs(a) >= 3 * math.pi / 4:
        return FourWay.TOWARD
    return FourWay.LEFT if a > 0 else FourWay.RIGHT


def side_balance(keypoints: np.ndarray) -> float:
    """Seed 000's eq. 1, ``psi`` in [-1, 1] (0 if no face or shoulder part is seen)."""
    c = keypoints[:, 2]
    r = float(c[list(_RIGHT)].sum())
    lft = float(c[list(_LEFT)].sum())
    return (r - lft) / (r + lft) if r + lft > 0 else 0.0


def front_seen(keypoints: np.ndarray, nose: float = NOSE_CONFIDENCE) -> bool:
    """Seed 000's front/back decision: the nose (or an eye); with no face part at all but an
    ear, the back; with no head part, the shoulders' order in the image (the person's right
    shoulder on the image's left is the front). Face presence first because a pose network's
    left/right swaps, most common from behind, reverse the shoulders' order but not it."""
    c = keypoints[:, 2]
    if c[NOSE] > nose or c[R_EYE] > PRESENT_CONFIDENCE or c[L_EYE] > PRESENT_CONFIDENCE:
        return True
    if c[R_EAR] > 0 or c[L_EAR] > 0:
        return False
    if c[R_SHOULDER] > 0 and c[L_SHOULDER] > 0:
        return bool(keypoints[R_SHOULDER, 0] < keypoints[L_SHOULDER, 0])
    return False


def _swap_free_sign(keypoints: np.ndarray, front: bool) -> float:
    """The sign of psi from the head's geometry alone (0: cannot tell), which a left/right
    swap does not change: seen from the front the nose points to the side the person turns
    to (image right: psi > 0), and a single visible ear lies on the side of the head that
    faces the camera (from the front on the image's left for the right ear, psi > 0; from
    behind on the image's right). Offsets are compared with the neck's column."""
    c = keypoints[:, 2]
    if c[NECK] <= 0:
        return 0.0
    u_neck = float(keypoints[NECK, 0])
    seen = keypoints[:, 2] > 0
    u, v = keypoints[seen, 0], keypoints[seen, 1]
    margin = max(1.5, SIGN_MARGIN * float(max(u.max() - u.min(), v.max() - v.min())))
    if front and c[NOSE] > NOSE_CONFIDENCE:
        off = float(keypoints[NOSE, 0]) - u_neck
        if abs(off) > margin:
            return math.copysign(1.0, off)
    ears = [i for i in (R_EAR, L_EAR) if c[i] > PRESENT_CONFIDENCE]
    if len(ears) == 1:
        off = float(keypoints[ears[0], 0]) - u_neck
        if abs(off) > margin:
            return math.copysign(1.0, -off if front else off)
    return 0.0


def continuous_relative_rad(keypoints: np.ndarray, swap_check: bool = True) -> float:
    """Seed 000's orientation ``alpha * psi + beta`` relative to the line of sight, wrapped
    to ``(-pi, pi]``. With ``swap_check`` the sign of psi is taken from the head's geometry
    (:func:`_swap_free_sign`) where it tells, so that a left/right swap of the pose network
    does not mirror the estimate; ``swap_check=False`` is eq. 1 as the seed states it."""
    psi = side_balance(keypoints)
    front = front_seen(keypoints)
    if swap_check:
        sign = _swap_free_sign(keypoints, front)
        if sign != 0.0:
            psi = math.copysign(abs(psi), sign)
    alpha, beta = (math.pi / 2, math.pi) if front else (-math.pi / 2, 0.0)
    return wrap_rad(alpha * psi + beta)


SHOULDER_CONFIDENCE = 0.3
"""Both shoulders must be seen this well for the 3D shoulder heading."""
SHOULDER_SPAN_M = (0.2, 0.7)
"""A plausible 3D distance between the shoulders [m] (else a depth reading is off)."""


def shoulder_heading_rad(
    keypoints: np.ndarray, parts_m: np.ndarray, camera_xy_m: tuple[float, float]
) -> float | None:
    """The map heading from the 3D shoulder line (depth), ``None`` if it cannot be had.

    Seed 001 found its orientation errors "considerably high, suggesting that more elaborated
    methods must be considered, for example by also accounting for depth data": the person
    faces perpendicular to the line from their right to their left shoulder. A pose network's
    left/right swap would turn that by 180 deg, so the face decides the side instead of the
    labels: with the face seen (:func:`front_seen`) the heading is the perpendicular that
    points toward the camera, otherwise the one that points away.
    """
    c = keypoints[:, 2]
    if c[R_SHOULDER] < SHOULDER_CONFIDENCE or c[L_SHOULDER] < SHOULDER_CONFIDENCE:
        return None
    r, lft = parts_m[R_SHOULDER], parts_m[L_SHOULDER]
    if not (np.all(np.isfinite(r)) and np.all(np.isfinite(lft))):
        return None
    dx, dy = float(lft[0] - r[0]), float(lft[1] - r[1])
    span = math.hypot(dx, dy)
    if not SHOULDER_SPAN_M[0] <= span <= SHOULDER_SPAN_M[1]:
        return None
    heading = math.atan2(-dx, dy)  # right-to-left turned clockwise by 90 deg
    mid = (0.5 * float(lft[0] + r[0]), 0.5 * float(lft[1] + r[1]))
    to_cam = math.atan2(camera_xy_m[1] - mid[1], camera_xy_m[0] - mid[0])
    toward = abs(wrap_rad(heading - to_cam)) < math.pi / 2
    if toward != front_seen(keypoints):
        heading += math.pi
    return wrap_rad(heading)


def line_of_sight_rad(camera_xy_m: tuple[float, float], person_xy_m: tuple[float, float]) -> float:
    """Bearing [rad] in the map frame from the camera to the person."""
    return math.atan2(person_xy_m[1] - camera_xy_m[1], person_xy_m[0] - camera_xy_m[0])


def heading_in_map(relative_rad: float, line_of_sight: float) -> float:
    """A relative heading turned into the map frame, wrapped to ``(-pi, pi]``."""
    return wrap_rad(line_of_sight + relative_rad)
