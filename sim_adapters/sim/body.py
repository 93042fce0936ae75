"""People's bodies: a skeleton from height, posture, arm pose and gait, as points and capsules.

The simulator's sensors see people only through this module: the laser cuts legs and walking
aids with a horizontal plane (:func:`leg_sections`, :func:`aid_sections`, :func:`laser_scene`),
the camera renders :func:`body_capsules` and projects :func:`keypoints_3d`. Everything is in
the map frame [m]; ``z`` is height above the floor.

Proportions are Drillis & Contini's segment ratios of body height ``H`` (hip joint 0.530 H,
knee 0.285 H, ankle 0.039 H, shoulder 0.818 H, elbow 0.630 H, wrist 0.485 H, eye 0.936 H,
foot length 0.152 H); shoulder width defaults to 0.25 H and the hip joints sit 0.4 shoulder
widths apart. "Right" is always the person's own right: facing ``+x``, it is at lower ``y``.

Gait: the ankles move fore and aft in antiphase, ``+-stride_m * sin(gait_phase_rad)`` (right
foot forward for ``sin > 0``); the knees follow by two-link inverse kinematics, bending
forward as the pelvis drops at double support and the swinging foot lifts. While walking the
feet close in toward the line of progression, so at mid-stance (``sin = 0``) the two shins
overlap in a laser at 30 cm (one merged blob), and at the extremes they are far apart.
Standing people sway as an inverted pendulum about the ankles (``sway_m`` is the shoulder
offset). Wheelchair users are always seated in their wheelchair.

Additions to the agreed API (additive: defaulted fields and new functions, so callers of
the agreed API keep working): ``BodyState.gait_dir_rad`` (side-steps while pacing) and
``BodyState.support_m`` (seat or bed height); :func:`body_sections` (the whole body cut at any
height; :func:`laser_scene` uses it, so a scanner mounted at chest height sees torsos) and
:func:`effective_posture`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from sim_adapters.sim.leg_shape import (
    LONG_SKIRT_FLATNESS,
    OUTLINE_VERTICES,
    LegShape,
    ellipse_edges,
    leg_shape,
)
from sim_adapters.sim.scenario.colours import COLOURS, HAIR_COLOURS, SKIN_COLOURS

if TYPE_CHECKING:
    from sim_adapters.sim.scenario.schema import PersonSpec

RGB = tuple[int, int, int]

# --------------------------------------------------------------------------- proportions

HIP_Z = 0.530
"""Hip joint height / body height (Drillis & Contini)."""
KNEE_Z = 0.285
ANKLE_Z = 0.039
SHOULDER_Z = 0.818
ELBOW_Z = 0.630
WRIST_Z = 0.485
EYE_Z = 0.936
FOOT_LEN = 0.152
HAND_LEN = 0.108
HEAD_RADIUS = 0.052
"""Head sphere radius / body height (top of the sphere at the top of the head)."""
NECK_RADIUS = 0.03
UPPER_ARM_RADIUS = 0.026
FOREARM_RADIUS = 0.021
HAND_RADIUS = 0.022
SHOE_RADIUS = 0.025
"""Segment radii / body height."""
TORSO_RADIUS = 0.2
"""Radius of each of the two torso capsules (and the pelvis) / shoulder width."""
SHOULDER_WIDTH = 0.25
"""Default shoulder (biacromial) width / body height."""
HIP_HALF = 0.2
"""Half the distance between the hip joints / shoulder width."""
LEG_RADIUS_M = 0.06
"""Default shin radius [m]; thighs are :data:`THIGH_SCALE` times thicker."""
THIGH_SCALE = 1.3
LONG_SKIRT_EXTRA_M = 0.04
"""A long skirt's hem reaches this far beyond a leg's own outline [m]."""
WALK_FOOT_HALF_M = 0.025
"""Half the lateral distance between the ankles at full stride (feet near the line of walk)."""
SWING_LIFT_M = 0.04
"""How high the swinging foot lifts at mid-swing, at full stride [m]."""
SEAT_HEIGHT_M = 0.45
"""Hip height of a person sitting on a seat [m]."""
WHEELCHAIR_SEAT_M = 0.48
WHEELCHAIR_KNEE_RISE_M = 0.05
WHEELCHAIR_SHIN_FORWARD_M = 0.10
LYING_LIFT_M = 0.10
"""Height of a lying person's body axis above what they lie on [m]."""
WAVE_HZ = 2.0
WAVE_AMPLITUDE_RAD = 0.5
STEP_LENGTH = 0.4
"""Step length at normal walking speed / body height."""
NORMAL_SPEED_MPS = 1.2

CRUTCH_RADIUS_M = 0.0125
WALKER_WIDTH_M = 0.60
WALKER_DEPTH_M = 0.50
WALKER_TUBE_M = 0.0125
WALKER_BRACE_Z_M = 0.30
WHEELCHAIR_WIDTH_M = 0.65
WHEELCHAIR_LENGTH_M = 1.00
REAR_WHEEL_R_M = 0.30
CASTER_R_M = 0.06
TYRE_HALF_M = 0.015
FRAME_TUBE_M = 0.012

AID_RGB: dict[str, RGB] = {
    "crutch": (175, 175, 185),
    "walker": (185, 185, 195),
    "wheelchair": (55, 55, 60),
    "tyre": (20, 20, 20),
}


class Posture(StrEnum):
    STANDING = "standing"
    SITTING = "sitting"
    LYING = "lying"


class ArmPose(StrEnum):
    DOWN = "down"
    RAISED_HAND = "raised_hand"
    WAVING = "waving"
    POINTING = "pointing"


class Aid(StrEnum):
    NONE = "none"
    CRUTCH = "crutch"
    WALKER = "walker"
    WHEELCHAIR = "wheelchair"


@dataclass(frozen=True, slots=True)
class BodyParams:
    """What stays fixed for one person (from the scenario)."""

    height_m: float
    shoulder_width_m: float
    leg_radius_m: float
    aid: Aid
    skin_rgb: RGB
    hair_rgb: RGB
    upper_rgb: RGB
    lower_rgb: RGB
    shoes_rgb: RGB
    glasses: bool
    lower_type: str = "trousers"
    """The lower garment's name (trousers, jeans, skirt, shorts...): how legs look to a laser."""


@dataclass(frozen=True, slots=True)
class BodyState:
    """Where a body is and what it does at one instant."""

    x_m: float
    y_m: float
    theta_rad: float
    """Facing [rad]; lying: the direction from the pelvis to the head."""
    posture: Posture
    arm: ArmPose
    gait_phase_rad: float
    stride_m: float
    """Current fore-aft amplitude of each ankle about the pelvis [m] (0 standing still)."""
    sway_m: tuple[float, float]
    """Sway of the shoulders from upright, in the map frame [m]."""
    t_s: float
    gait_dir_rad: float = 0.0
    """Direction of stepping relative to the facing [rad] (0 forward, +-pi/2 side-steps)."""
    support_m: float | None = None
    """Height of the seat or lying surface [m]; None: a chair (sitting), the floor (lying)."""


@dataclass(frozen=True, slots=True)
class Body:
    id: str
    """Ground truth only: sensors must never output it."""
    params: BodyParams
    state: BodyState


@dataclass(frozen=True, slots=True)
class Capsule:
    """A body segment: all points within ``radius_m`` of the segment ``a_m``-``b_m``."""

    a_m: tuple[float, float, float]
    b_m: tuple[float, float, float]
    radius_m: float
    rgb: RGB
    part: str


@dataclass(frozen=True)
class LaserScene:
    """Everything of people a horizontal plane cuts: circles ``[x, y, r]`` and thin segments
    ``[x1, y1, x2, y2]`` [m], each with the id of the person it belongs to (ground truth);
    standing people's legs as closed outlines (``outlines``, edges of counter-clockwise
    polygons, seen from outside only) with their clothing's ``outline_reflectivity`` (0-1)."""

    circles: np.ndarray
    segments: np.ndarray
    circle_owner: tuple[str, ...]
    segment_owner: tuple[str, ...]
    outlines: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    outline_owner: tuple[str, ...] = ()
    outline_reflectivity: np.ndarray = field(default_factory=lambda: np.zeros(0))


def body_params(spec: PersonSpec) -> BodyParams:
    """A person's fixed body from their scenario entry (colour names -> sRGB)."""
    h = spec.height_m
    sw = spec.shoulder_width_m if spec.shoulder_width_m is not None else SHOULDER_WIDTH * h
    leg = spec.leg_radius_m if spec.leg_radius_m is not None else LEG_RADIUS_M
    skin = SKIN_COLOURS[spec.skin_colour]
    hair = skin if spec.hair_colour == "bald" else HAIR_COLOURS[spec.hair_colour]
    c = spec.clothing
    return BodyParams(
        height_m=h,
        shoulder_width_m=sw,
        leg_radius_m=leg,
        aid=Aid(spec.walking_aid),
        skin_rgb=skin,
        hair_rgb=hair,
        upper_rgb=COLOURS[c.upper.colour],
        lower_rgb=COLOURS[c.lower.colour],
        shoes_rgb=COLOURS[c.shoes_colour],
        glasses=spec.glasses,
        lower_type=c.lower.type,
    )


def effective_posture(body: Body) -> Posture:
    """The posture the body is drawn in (a wheelchair user never stands)."""
    p = body.state.posture
    if body.params.aid is Aid.WHEELCHAIR and p is Posture.STANDING:
        return Posture.SITTING
    return p


# --------------------------------------------------------------------------- skeleton

# Joint rows: the 18 COCO keypoints first, then helper points.
(NOSE, NECK, R_SH, R_EL, R_WR, L_SH, L_EL, L_WR, R_HIP, R_KNEE, R_ANK, L_HIP, L_KNEE, L_ANK,
 R_EYE, L_EYE, R_EAR, L_EAR, HEAD_C, HAIR_C, NECK_TOP, R_HAND, L_HAND, R_HEEL, R_TOE, L_HEEL,
 L_TOE, TORSO_R_LO, TORSO_R_HI, TORSO_L_LO, TORSO_L_HI, PELVIS) = range(32)  # fmt: skip
_N_JOINTS = 32


Vec = tuple[float, float, float]


def _unit(v: Vec) -> Vec:
    n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    return (v[0] / n, v[1] / n, v[2] / n) if n > 1e-12 else v


def _axpy(a: float, x: Vec, y: Vec) -> Vec:
    """``a * x + y``."""
    return (a * x[0] + y[0], a * x[1] + y[1], a * x[2] + y[2])


def _comb(a: float, x: Vec, b: float, y: Vec, c: float = 0.0, z: Vec = (0.0, 0.0, 0.0)) -> Vec:
    """``a * x + b * y + c * z``."""
    return (
        a * x[0] + b * y[0] + c * z[0],
        a * x[1] + b * y[1] + c * z[1],
        a * x[2] + b * y[2] + c * z[2],
    )


def _ik(root: Vec, end: Vec, l1: float, l2: float, bend: Vec) -> Vec:
    """Middle joint of a two-link chain from ``root`` toward ``end``, bending toward ``bend``.

    If ``end`` is out of reach the chain is straight toward it (the end is not reached).
    """
    dx, dy, dz = end[0] - root[0], end[1] - root[1], end[2] - root[2]
    d = math.sqrt(dx * dx + dy * dy + dz * dz)
    if d < 1e-9:
        return _axpy(l1, _unit(bend), root)
    u = (dx / d, dy / d, dz / d)
    if d >= l1 + l2:
        return _axpy(l1, u, root)
    d = max(d, abs(l1 - l2) + 1e-6)
    a = (l1 * l1 - l2 * l2 + d * d) / (2.0 * d)
    h = math.sqrt(max(0.0, l1 * l1 - a * a))
    bu = bend[0] * u[0] + bend[1] * u[1] + bend[2] * u[2]
    n = _unit(_axpy(-bu, u, bend))
    return _comb(1.0, root, a, u, h, n)


class _Local:
    """Skeleton in the body frame: ``f`` forward, ``l`` left, ``z`` up, origin under the pelvis."""

    __slots__ = (
        "body", "j", "posture", "wheelchair", "h", "sw", "hip_half", "thigh", "shin",
        "upper_arm", "forearm", "head_r", "hand_target", "hip_z", "j_map", "leg_shape",
    )  # fmt: skip

    def __init__(self, body: Body) -> None:
        self.body = body
        self.j: list[Vec] = [(0.0, 0.0, 0.0)] * _N_JOINTS
        self.posture = effective_posture(body)
        self.wheelchair = body.params.aid is Aid.WHEELCHAIR
        pr = body.params
        h = pr.height_m
        self.h = h
        self.sw = pr.shoulder_width_m
        self.hip_half = HIP_HALF * self.sw
        self.thigh = (HIP_Z - KNEE_Z) * h
        self.shin = (KNEE_Z - ANKLE_Z) * h
        self.upper_arm = (SHOULDER_Z - ELBOW_Z) * h
        self.forearm = (ELBOW_Z - WRIST_Z) * h
        self.head_r = HEAD_RADIUS * h
        self.hip_z = HIP_Z * h
        # Hand targets set by a walking aid (None: the arm pose decides).
        self.hand_target: list[Vec | None] = [None, None]  # right, left
        self.j_map: np.ndarray | None = None
        self.leg_shape: LegShape | None = None


_F: Vec = (1.0, 0.0, 0.0)
_L: Vec = (0.0, 1.0, 0.0)
_Z: Vec = (0.0, 0.0, 1.0)


def _walk_fraction(st: BodyState, height_m: float) -> float:
    full = 0.5 * STEP_LENGTH * height_m
    return min(1.0, st.stride_m / full) if full > 0 else 0.0


def _gait_feet(sk: _Local) -> tuple[Vec, Vec, float]:
    """Ankle positions (right, left) while standing/walking, and the pelvis drop [m]."""
    st = sk.body.state
    h = sk.h
    leg = sk.thigh + sk.shin
    walk = _walk_fraction(st, h)
    df, dl = math.cos(st.gait_dir_rad), math.sin(st.gait_dir_rad)
    s, c = math.sin(st.gait_phase_rad), math.cos(st.gait_phase_rad)
    fwd = min(1.0, 2.0 * walk) * df * df  # how much walking narrows the feet (forward only)
    sk.leg_shape = body_leg_shape(sk.body)
    stand = 0.5 * sk.leg_shape.stance_at_m(st.t_s)
    half = stand + (WALK_FOOT_HALF_M - stand) * fwd
    ankle_z = ANKLE_Z * h
    amp = st.stride_m
    feet = []
    for side, sign in ((-1.0, 1.0), (1.0, -1.0)):  # right (l = -half), left (l = +half)
        along = sign * amp * s
        lat = side * half + along * dl
        # Side-steps: the feet never cross.
        lat = min(lat, -0.02) if side < 0 else max(lat, 0.02)
        swing = max(0.0, sign * c)  # foot moving forward relative to the pelvis
        lift = SWING_LIFT_M * walk * swing * swing
        feet.append((along * df, lat, ankle_z + lift))
    drop = leg - math.sqrt(max(0.0, leg * leg - (amp * s) ** 2))
    return feet[0], feet[1], drop


def _legs(sk: _Local) -> float:
    """Hips, knees, ankles and feet; returns the sway pivot height [m]."""
    j = sk.j
    h, st = sk.h, sk.body.state
    hh = sk.hip_half
    if sk.posture is Posture.SITTING:
        seat = st.support_m
        if seat is None:
            seat = WHEELCHAIR_SEAT_M if sk.wheelchair else SEAT_HEIGHT_M
        hip_z = seat
        for hip_i, knee_i, ank_i, side in (
            (R_HIP, R_KNEE, R_ANK, -1.0),
            (L_HIP, L_KNEE, L_ANK, 1.0),
        ):
            j[hip_i] = (0.0, side * hh, hip_z)
            if sk.wheelchair:
                # Knees a little up, shins down and slightly forward onto the footplates.
                rise = WHEELCHAIR_KNEE_RISE_M
                kf = math.sqrt(sk.thigh * sk.thigh - rise * rise)
                j[knee_i] = (kf, side * hh, hip_z + rise)
                fwd = WHEELCHAIR_SHIN_FORWARD_M
                j[ank_i] = (kf + fwd, side * hh, hip_z + rise - math.sqrt(sk.shin**2 - fwd**2))
                continue
            j[knee_i] = (sk.thigh, side * hh, hip_z)
            foot_z = ANKLE_Z * h
            dz = hip_z - foot_z
            if dz >= sk.shin:  # feet hang above the floor
                j[ank_i] = (sk.thigh, side * hh, hip_z - sk.shin)
            else:  # vertical shins would put the feet below the floor: they slide forward
                dx = math.sqrt(sk.shin * sk.shin - dz * dz)
                j[ank_i] = (sk.thigh + dx, side * hh, foot_z)
        pivot_z = hip_z
    else:
        r_ank, l_ank, drop = _gait_feet(sk)
        hip_z = HIP_Z * h - drop
        j[R_HIP] = (0.0, -hh, hip_z)
        j[L_HIP] = (0.0, hh, hip_z)
        j[R_ANK] = r_ank
        j[L_ANK] = l_ank
        j[R_KNEE] = _ik(j[R_HIP], r_ank, sk.thigh, sk.shin, _F)
        j[L_KNEE] = _ik(j[L_HIP], l_ank, sk.thigh, sk.shin, _F)
        pivot_z = ANKLE_Z * h
    sk.hip_z = hip_z
    j[PELVIS] = (0.0, 0.0, hip_z)
    shoe_r = SHOE_RADIUS * h
    for ank_i, heel_i, toe_i in ((R_ANK, R_HEEL, R_TOE), (L_ANK, L_HEEL, L_TOE)):
        a = j[ank_i]
        base = a[2] - ANKLE_Z * h + shoe_r
        j[heel_i] = (a[0] - 0.01 * h, a[1], base)
        j[toe_i] = (a[0] + 0.6 * FOOT_LEN * h, a[1], base)
    return pivot_z


def _upper(sk: _Local) -> None:
    """Torso, head and arms, upright above the pelvis."""
    j, h, hip_z = sk.j, sk.h, sk.hip_z
    up = hip_z - HIP_Z * h  # shift relative to standing proportions
    sh_z = SHOULDER_Z * h + up
    j[NECK] = (0.0, 0.0, sh_z)
    j[R_SH] = (0.0, -0.5 * sk.sw, sh_z)
    j[L_SH] = (0.0, 0.5 * sk.sw, sh_z)
    hr = sk.head_r
    cz = h - hr + up
    j[HEAD_C] = (0.0, 0.0, cz)
    j[HAIR_C] = (-0.25 * hr, 0.0, cz + 0.25 * hr)
    j[NECK_TOP] = (0.0, 0.0, cz - 0.6 * hr)
    eye_z = EYE_Z * h + up
    j[NOSE] = (hr, 0.0, eye_z - 0.35 * hr)
    j[R_EYE] = (0.85 * hr, -0.35 * hr, eye_z)
    j[L_EYE] = (0.85 * hr, 0.35 * hr, eye_z)
    j[R_EAR] = (-0.1 * hr, -0.97 * hr, eye_z)
    j[L_EAR] = (-0.1 * hr, 0.97 * hr, eye_z)
    tr = TORSO_RADIUS * sk.sw
    j[TORSO_R_LO] = (0.0, -tr, hip_z + 0.5 * tr)
    j[TORSO_R_HI] = (0.0, -tr, sh_z - tr)
    j[TORSO_L_LO] = (0.0, tr, hip_z + 0.5 * tr)
    j[TORSO_L_HI] = (0.0, tr, sh_z - tr)
    _aid_hands(sk)
    _arms(sk)


_LEG_JOINTS = (R_HIP, R_KNEE, R_ANK, L_HIP, L_KNEE, L_ANK, R_HEEL, R_TOE, L_HEEL, L_TOE, PELVIS)
"""The joints :func:`_legs` places."""


def _build(body: Body, legs_only: bool = False) -> tuple[_Local, np.ndarray]:
    """The skeleton in the map frame ``(_N_JOINTS, 3)``; with ``legs_only`` the rows above
    the hips are left at the origin (cheaper, for cuts below the upper body)."""
    sk = _Local(body)
    st = body.state
    pivot_z = _legs(sk)
    if legs_only and sk.posture is not Posture.LYING:
        return sk, _legs_to_map(sk, pivot_z)
    if not legs_only:
        _upper(sk)
    j = np.array(sk.j)
    posture = sk.posture
    # Sway: inverted pendulum about the ankles (standing) or the hips (sitting).
    if posture is not Posture.LYING and (st.sway_m[0] != 0.0 or st.sway_m[1] != 0.0):
        c, s = math.cos(st.theta_rad), math.sin(st.theta_rad)
        sx, sy = st.sway_m
        sf, sl = sx * c + sy * s, -sx * s + sy * c
        sh_z = SHOULDER_Z * sk.h + sk.hip_z - HIP_Z * sk.h
        span = max(1e-6, sh_z - pivot_z)
        k = np.maximum((j[:, 2] - pivot_z) / span, 0.0)
        j[:, 0] += sf * k
        j[:, 1] += sl * k
    if posture is Posture.LYING:
        j = _lie(j, st)
    return sk, _to_map(st, j)


def _legs_to_map(sk: _Local, pivot_z: float) -> np.ndarray:
    """:func:`_build`'s sway and map transform of a legs-only skeleton, in plain floats over
    the leg joints (the same arithmetic as the array path; rows left at the body origin are
    the body's floor point)."""
    st = sk.body.state
    j = sk.j
    c, s = math.cos(st.theta_rad), math.sin(st.theta_rad)
    x0, y0 = st.x_m, st.y_m
    out = [[x0, y0, 0.0]] * _N_JOINTS
    sx, sy = st.sway_m
    sway = sx != 0.0 or sy != 0.0
    if sway:
        sf, sl = sx * c + sy * s, -sx * s + sy * c
        sh_z = SHOULDER_Z * sk.h + sk.hip_z - HIP_Z * sk.h
        span = max(1e-6, sh_z - pivot_z)
    for i in _LEG_JOINTS:
        x, y, z = j[i]
        if sway:
            k = (z - pivot_z) / span
            if k > 0.0:
                x, y = x + sf * k, y + sl * k
        out[i] = [x0 + c * x - s * y, y0 + s * x + c * y, z]
    return np.array(out)


def _upper_body_low_m(sk: _Local) -> float:
    """A height [m] below which nothing of the upper body (pelvis, torso, arms) reaches."""
    h = sk.h
    pelvis = sk.hip_z - TORSO_RADIUS * sk.sw
    if sk.posture is Posture.SITTING:
        return pelvis - 0.01
    hands = (WRIST_Z - 0.6 * HAND_LEN - HAND_RADIUS) * h - 0.02
    return min(pelvis, hands) - 0.01


def _arms(sk: _Local) -> None:
    j, st = sk.j, sk.body.state
    ua, fa = sk.upper_arm, sk.forearm
    h = sk.h
    swing = 0.35 * _walk_fraction(st, h) * math.sin(st.gait_phase_rad)
    for k, (sh_i, el_i, wr_i, hand_i, side) in enumerate(
        ((R_SH, R_EL, R_WR, R_HAND, -1.0), (L_SH, L_EL, L_WR, L_HAND, 1.0))
    ):
        sh = j[sh_i]
        out: Vec = (0.0, side, 0.0)
        pose = st.arm if side < 0 else ArmPose.DOWN
        target = sk.hand_target[k]
        if pose is ArmPose.DOWN and target is not None:
            el = _ik(sh, target, ua, fa, (-1.0, 0.5 * side, 0.0))
            d2 = _unit(_axpy(-1.0, el, target))
            wr = _axpy(fa, d2, el)
        elif pose is ArmPose.RAISED_HAND:
            el = _axpy(ua, _unit(_comb(0.3, out, 0.95, _Z)), sh)
            d2 = _Z
            wr = _axpy(fa, d2, el)
        elif pose is ArmPose.WAVING:
            el = _axpy(ua, _unit(_comb(0.8, out, 0.35, _Z, 0.2, _F)), sh)
            a = WAVE_AMPLITUDE_RAD * math.sin(2.0 * math.pi * WAVE_HZ * st.t_s)
            d2 = _comb(math.sin(a), out, math.cos(a), _Z)
            wr = _axpy(fa, d2, el)
        elif pose is ArmPose.POINTING:
            el = _axpy(ua, _F, sh)
            d2 = _F
            wr = _axpy(fa, d2, el)
        elif sk.posture is Posture.SITTING:
            # Upper arm hanging, forearm forward resting on the thigh.
            el = _axpy(ua, _unit((0.1, 0.1 * side, -1.0)), sh)
            d2 = _unit((1.0, 0.0, -0.2))
            wr = _axpy(fa, d2, el)
        else:
            a = -side * swing  # each arm swings with the opposite leg
            d1 = _unit((math.sin(a), 0.08 * side, -math.cos(a)))
            el = _axpy(ua, d1, sh)
            d2 = _unit((d1[0] + 0.15, d1[1], d1[2]))
            wr = _axpy(fa, d2, el)
        j[el_i] = el
        j[wr_i] = wr
        j[hand_i] = _axpy(0.6 * HAND_LEN * h, d2, wr)


def _lie(j: np.ndarray, st: BodyState) -> np.ndarray:
    """Turn a standing body-frame skeleton onto its back: head toward ``+f``, face up."""
    support = st.support_m if st.support_m is not None else 0.0
    rel = j - j[PELVIS]
    out = np.empty_like(j)
    out[:, 0] = rel[:, 2]
    out[:, 1] = -rel[:, 1]
    out[:, 2] = rel[:, 0] + support + LYING_LIFT_M
    return out


# --------------------------------------------------------------------------- walking aids


@dataclass(slots=True)
class _AidParts:
    """Aid primitives in the body frame: tubes ``(N, 7)`` [a xyz, b xyz, r] and vertical
    wheels ``(M, 5)`` [centre xyz, radius, half-thickness] rolling along ``f``."""

    tubes: np.ndarray
    wheels: np.ndarray
    tube_rgb: RGB


_NO_WHEELS = np.zeros((0, 5))


def _aid_parts(sk: _Local) -> _AidParts | None:
    aid = sk.body.params.aid
    if aid is Aid.NONE or sk.posture is Posture.LYING:
        return None
    h, st = sk.h, sk.body.state
    hh = sk.hip_half
    if aid is Aid.CRUTCH:
        if sk.posture is not Posture.STANDING:
            return None
        s = math.sin(st.gait_phase_rad)
        tubes = []
        for side, leg_sign in ((-1.0, -1.0), (1.0, 1.0)):
            # Each crutch moves with the opposite leg (four-point gait).
            opp = leg_sign * st.stride_m * s  # the opposite leg's fore-aft: -(own leg sign)
            tip = (0.3 + 0.8 * opp, side * (hh + 0.22), 0.0)
            grip = (0.12 + 0.3 * opp, side * (hh + 0.15), WRIST_Z * h)
            cuff = (0.06 + 0.3 * opp, side * (hh + 0.13), (WRIST_Z + 0.6 * (ELBOW_Z - WRIST_Z)) * h)
            tubes.append((*tip, *grip, CRUTCH_RADIUS_M))
            tubes.append((*grip, *cuff, CRUTCH_RADIUS_M))
            tubes.append(
                (grip[0] - 0.04, grip[1], grip[2], grip[0] + 0.08, grip[1], grip[2], 0.015)
            )
        return _AidParts(np.array(tubes), _NO_WHEELS, AID_RGB["crutch"])
    if aid is Aid.WALKER:
        if sk.posture is not Posture.STANDING:
            return None
        rear, front = 0.05, 0.05 + WALKER_DEPTH_M
        w = 0.5 * WALKER_WIDTH_M
        grip = WRIST_Z * h
        r = WALKER_TUBE_M
        tubes = []
        for side in (-1.0, 1.0):
            tubes.append((rear, side * w, 0.0, rear, side * w, grip, r))  # rear leg
            tubes.append((front, side * w, 0.13, front, side * w, grip, r))  # front leg (wheel)
            tubes.append((rear, side * w, grip, front, side * w, grip, 0.02))  # hand grip
            tubes.append((rear, side * w, WALKER_BRACE_Z_M, front, side * w, WALKER_BRACE_Z_M, r))
        tubes.append((front, -w, 0.8 * grip, front, w, 0.8 * grip, r))  # front cross bar
        wheels = [(front, side * w, 0.065, 0.065, 0.012) for side in (-1.0, 1.0)]
        return _AidParts(np.array(tubes), np.array(wheels), AID_RGB["walker"])
    # Wheelchair: the person's pelvis over the seat, 0.05 m ahead of the rear axle; the rear
    # of the wheels is 0.35 m behind the pelvis, the front of the footplates 0.65 m ahead.
    seat = WHEELCHAIR_SEAT_M - 0.02
    wr = 0.5 * WHEELCHAIR_WIDTH_M - TYRE_HALF_M
    axle = -0.05
    plate_r = 0.02
    foot_front = WHEELCHAIR_LENGTH_M - (REAR_WHEEL_R_M - axle) - plate_r
    plate_z = 0.05
    r = FRAME_TUBE_M
    tubes = []
    for side in (-1.0, 1.0):
        y = side * 0.23
        tubes.append((-0.22, y, seat, 0.28, y, seat, r))  # seat rail
        tubes.append((0.28, y, CASTER_R_M, 0.28, y, seat, r))  # front post to the caster
        tubes.append((-0.22, y, seat, -0.26, y, 0.95, r))  # back cane / push handle
        tubes.append((-0.26, y, 0.95, -0.36, y, 0.95, 0.018))  # handle grip
        tubes.append((0.28, side * 0.19, seat, 0.47, side * 0.17, plate_z, r))  # hanger
        tubes.append((-0.05, side * 0.25, seat + 0.2, 0.2, side * 0.25, seat + 0.2, 0.02))  # arm
        tubes.append((0.47, side * 0.1, plate_z, foot_front, side * 0.1, plate_z, plate_r))  # plate
    tubes.append((0.28, -0.23, seat, 0.28, 0.23, seat, r))  # front seat bar
    for z in (0.60, 0.72, 0.84):  # backrest sling
        tubes.append((-0.24, -0.22, z, -0.24, 0.22, z, 0.03))
    tubes.append((0.47, -0.17, plate_z, 0.47, 0.17, plate_z, plate_r))  # footrest cross bar
    wheels = [(axle, side * wr, REAR_WHEEL_R_M, REAR_WHEEL_R_M, TYRE_HALF_M) for side in (-1, 1)]
    wheels += [(0.30, side * 0.23, CASTER_R_M, CASTER_R_M, 0.015) for side in (-1, 1)]
    return _AidParts(np.array(tubes), np.array(wheels, dtype=float), AID_RGB["wheelchair"])


def _aid_hands(sk: _Local) -> None:
    aid = sk.body.params.aid
    h, hh = sk.h, sk.hip_half
    if aid is Aid.CRUTCH and sk.posture is Posture.STANDING:
        st = sk.body.state
        s = math.sin(st.gait_phase_rad)
        for k, (side, leg_sign) in enumerate(((-1.0, -1.0), (1.0, 1.0))):
            opp = leg_sign * st.stride_m * s
            sk.hand_target[k] = (0.12 + 0.3 * opp, side * (hh + 0.15), WRIST_Z * h)
    elif aid is Aid.WALKER and sk.posture is Posture.STANDING:
        w = 0.5 * WALKER_WIDTH_M
        for k, side in enumerate((-1.0, 1.0)):
            sk.hand_target[k] = (0.2, side * w, WRIST_Z * h)
    elif aid is Aid.WHEELCHAIR and sk.posture is Posture.SITTING:
        for k, side in enumerate((-1.0, 1.0)):
            sk.hand_target[k] = (0.1, side * 0.25, WHEELCHAIR_SEAT_M + 0.22)


# --------------------------------------------------------------------------- to the map frame


def _to_map(state: BodyState, pts: np.ndarray) -> np.ndarray:
    """Body-frame points ``(..., 3)`` to the map frame."""
    c, s = math.cos(state.theta_rad), math.sin(state.theta_rad)
    out = np.empty_like(pts)
    out[..., 0] = state.x_m + c * pts[..., 0] - s * pts[..., 1]
    out[..., 1] = state.y_m + s * pts[..., 0] + c * pts[..., 1]
    out[..., 2] = pts[..., 2]
    return out


def keypoints_3d(body: Body) -> np.ndarray:
    """``(18, 3)`` map-frame keypoints [m] in OpenPose COCO-18 order
    (:data:`executive.port.COCO18_KEYPOINTS`)."""
    _, j = _build(body)
    return j[:18].copy()


def capsules_and_keypoints(body: Body) -> tuple[list[Capsule], np.ndarray]:
    """:func:`body_capsules` and :func:`keypoints_3d` of one body from a single skeleton
    build."""
    sk, j = _build(body)
    return _capsule_list(_capsule_arrays(sk, j)), j[:18].copy()


@dataclass(frozen=True, slots=True)
class CapsuleArrays:
    """:func:`body_capsules` as arrays (what the camera needs per body and frame, without a
    :class:`Capsule` per segment): ends ``a_m``/``b_m`` (N, 3) [m], ``radius_m`` (N,),
    albedo ``rgb`` (N, 3) 0..255 (float) and each capsule's ``parts`` name."""

    a_m: np.ndarray
    b_m: np.ndarray
    radius_m: np.ndarray
    rgb: np.ndarray
    parts: tuple[str, ...]


def capsule_arrays_and_keypoints(body: Body) -> tuple[CapsuleArrays, np.ndarray]:
    """:func:`capsules_and_keypoints` as :class:`CapsuleArrays` (same values)."""
    sk, j = _build(body)
    return _capsule_arrays(sk, j), j[:18].copy()


# Capsule table: (part, joint a, joint b, radius key, colour key)
_SEGMENTS: tuple[tuple[str, int, int, str, str], ...] = (
    ("head", HEAD_C, HEAD_C, "head", "skin"),
    ("hair", HAIR_C, HAIR_C, "hair", "hair"),
    ("neck", NECK, NECK_TOP, "neck", "skin"),
    ("torso", TORSO_R_LO, TORSO_R_HI, "torso", "upper"),
    ("torso", TORSO_L_LO, TORSO_L_HI, "torso", "upper"),
    ("pelvis", R_HIP, L_HIP, "torso", "lower"),
    ("upper_arm_r", R_SH, R_EL, "upper_arm", "upper"),
    ("upper_arm_l", L_SH, L_EL, "upper_arm", "upper"),
    ("forearm_r", R_EL, R_WR, "forearm", "upper"),
    ("forearm_l", L_EL, L_WR, "forearm", "upper"),
    ("hand_r", R_WR, R_HAND, "hand", "skin"),
    ("hand_l", L_WR, L_HAND, "hand", "skin"),
    ("thigh_r", R_HIP, R_KNEE, "thigh", "lower"),
    ("thigh_l", L_HIP, L_KNEE, "thigh", "lower"),
    ("shin_r", R_KNEE, R_ANK, "shin", "lower"),
    ("shin_l", L_KNEE, L_ANK, "shin", "lower"),
    ("shoe_r", R_HEEL, R_TOE, "shoe", "shoes"),
    ("shoe_l", L_HEEL, L_TOE, "shoe", "shoes"),
)
_LEG_ROWS = np.array(
    [i for i, s in enumerate(_SEGMENTS) if s[0].startswith(("thigh", "shin", "shoe"))]
)
_LEG_CUT_ROWS = np.array([i for i, s in enumerate(_SEGMENTS) if s[0].startswith(("thigh", "shin"))])
_NOT_LEG_ROWS = np.array([i for i in range(len(_SEGMENTS)) if i not in set(_LEG_CUT_ROWS)])
_NO_CIRCLES = np.zeros((0, 3))
_LEG_ONLY_SHOE_ROWS = np.array(
    [k for k, i in enumerate(_LEG_ROWS) if _SEGMENTS[i][0].startswith("shoe")]
)
_SEG_A = np.array([s[1] for s in _SEGMENTS])
_SEG_B = np.array([s[2] for s in _SEGMENTS])
_LEG_CUT_JOINTS = tuple((int(_SEG_A[i]), int(_SEG_B[i])) for i in _LEG_CUT_ROWS)
_RADIUS_KEYS = ("head", "hair", "neck", "torso", "upper_arm", "forearm", "hand", "thigh", "shin",
                "shoe")  # fmt: skip
_SEG_RADIUS = np.array([_RADIUS_KEYS.index(s[3]) for s in _SEGMENTS])


@lru_cache(maxsize=1024)
def _segment_radii(pr: BodyParams) -> np.ndarray:
    """Radius [m] of each :data:`_SEGMENTS` row for a body with these params."""
    h, leg = pr.height_m, pr.leg_radius_m
    head_r = HEAD_RADIUS * h
    radii = np.array(
        [
            head_r,
            head_r * 1.04,
            NECK_RADIUS * h,
            TORSO_RADIUS * pr.shoulder_width_m,
            UPPER_ARM_RADIUS * h,
            FOREARM_RADIUS * h,
            HAND_RADIUS * h,
            THIGH_SCALE * leg,
            leg,
            SHOE_RADIUS * h,
        ]
    )  # in _RADIUS_KEYS order
    out = radii[_SEG_RADIUS]
    out.flags.writeable = False
    return out


def _segment_arrays(
    sk: _Local, j: np.ndarray, legs_only: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Map-frame capsule ends ``a``, ``b`` ``(N, 3)`` and radii ``(N,)`` of :data:`_SEGMENTS`
    for a built skeleton ``j`` (only the leg rows with ``legs_only``)."""
    r = _segment_radii(sk.body.params)
    if legs_only:
        rows = _LEG_ROWS
        return j[_SEG_A[rows]], j[_SEG_B[rows]], r[rows]
    return j[_SEG_A], j[_SEG_B], r


def body_capsules(body: Body) -> list[Capsule]:
    """The body (and its walking aid) as coloured capsules in the map frame."""
    return _capsule_list(_capsule_arrays(*_build(body)))


def _capsule_list(arr: CapsuleArrays) -> list[Capsule]:
    rgb = [tuple(int(v) for v in c) for c in arr.rgb.tolist()]
    return [
        Capsule(tuple(ai), tuple(bi), ri, ci, part)  # type: ignore[arg-type]
        for ai, bi, ri, ci, part in zip(arr.a_m.tolist(), arr.b_m.tolist(),
                                        arr.radius_m.tolist(), rgb, arr.parts, strict=True)
    ]  # fmt: skip


_SEG_PARTS = tuple(s[0] for s in _SEGMENTS)
_COLOUR_KEYS = ("skin", "hair", "upper", "lower", "shoes")
_SEG_COLOUR = np.array([_COLOUR_KEYS.index(s[4]) for s in _SEGMENTS])


@lru_cache(maxsize=1024)
def _segment_rgb(pr: BodyParams) -> np.ndarray:
    """Albedo (len(_SEGMENTS), 3) of each segment of a body with these params."""
    table = np.array([pr.skin_rgb, pr.hair_rgb, pr.upper_rgb, pr.lower_rgb, pr.shoes_rgb],
                     dtype=np.float64)  # fmt: skip
    out = table[_SEG_COLOUR]
    out.flags.writeable = False
    return out


def _capsule_arrays(sk: _Local, j: np.ndarray) -> CapsuleArrays:
    """:func:`body_capsules` of a built skeleton ``j``, as arrays."""
    body = sk.body
    a, b, r = _segment_arrays(sk, j)
    rgb = _segment_rgb(body.params)
    parts = _aid_parts(sk)
    if parts is None:
        return CapsuleArrays(a, b, r, rgb, _SEG_PARTS)
    st = body.state
    tubes = parts.tubes
    aa, bb, rr = [a, _to_map(st, tubes[:, 0:3])], [b, _to_map(st, tubes[:, 3:6])], [r, tubes[:, 6]]
    cols = [rgb, np.tile(np.array(parts.tube_rgb, dtype=np.float64), (tubes.shape[0], 1))]
    for w in parts.wheels:
        ring = _wheel_ring(w)
        aa.append(_to_map(st, ring[:, 0:3]))
        bb.append(_to_map(st, ring[:, 3:6]))
        rr.append(np.full(ring.shape[0], float(w[4])))
        cols.append(np.tile(np.array(AID_RGB["tyre"], dtype=np.float64), (ring.shape[0], 1)))
    n_aid = sum(x.shape[0] for x in rr[1:])
    return CapsuleArrays(np.concatenate(aa), np.concatenate(bb), np.concatenate(rr),
                         np.concatenate(cols), _SEG_PARTS + ("aid",) * n_aid)  # fmt: skip


_RING_N = 10


def _wheel_ring(w: np.ndarray) -> np.ndarray:
    """A vertical wheel as ``_RING_N`` chords ``(N, 6)`` [a xyz, b xyz] in the body frame."""
    cf, cl, cz, rad = float(w[0]), float(w[1]), float(w[2]), float(w[3])
    ang = np.linspace(0.0, 2.0 * math.pi, _RING_N + 1)
    pf = cf + (rad - w[4]) * np.cos(ang)
    pz = cz + (rad - w[4]) * np.sin(ang)
    out = np.empty((_RING_N, 6))
    out[:, 0], out[:, 1], out[:, 2] = pf[:-1], cl, pz[:-1]
    out[:, 3], out[:, 4], out[:, 5] = pf[1:], cl, pz[1:]
    return out


# --------------------------------------------------------------------------- plane sections


def _capsule_circles(a: np.ndarray, b: np.ndarray, r: np.ndarray, z: float) -> np.ndarray:
    """Circles ``(K, 3)`` [x, y, r] where capsules cut the plane at height ``z``.

    A steep capsule gives one circle of its radius where its axis crosses the plane; a
    nearly horizontal one (rise below its radius) gives a row of overlapping circles along
    its axis with the chord radius; a sphere (``a == b``) its circular cut.
    """
    out: list[tuple[float, float, float]] = []
    for (ax, ay, az), (bx, by, bz), ri in zip(a.tolist(), b.tolist(), r.tolist(), strict=True):
        dz = bz - az
        if abs(dz) >= ri:
            t = (z - az) / dz
            if 0.0 <= t <= 1.0:
                out.append((ax + t * (bx - ax), ay + t * (by - ay), ri))
            continue
        dzp = z - 0.5 * (az + bz)
        if abs(dzp) >= ri:
            continue
        rc = math.sqrt(ri * ri - dzp * dzp)
        length = math.hypot(bx - ax, by - ay)
        if length < 1e-9:
            out.append((ax, ay, rc))
            continue
        n = math.ceil(length / max(rc, 1e-3)) + 1
        for i in range(n):
            t = i / (n - 1)
            out.append((ax + t * (bx - ax), ay + t * (by - ay), rc))
    if not out:
        return np.zeros((0, 3))
    return np.array(out)


def leg_sections(body: Body, height_m: float) -> np.ndarray:
    """Where the legs (thighs, shins, shoes) cut the plane at ``height_m``: ``(K, 3)``
    [x, y, r] in the map frame [m]. Usually one circle per leg; none above the hips."""
    sk, j = _build(body, legs_only=True)
    return _capsule_circles(*_segment_arrays(sk, j, legs_only=True), height_m)


def body_sections(body: Body, height_m: float) -> np.ndarray:
    """Like :func:`leg_sections` for the whole body (torso, arms, head at their heights)."""
    return _body_sections(body, height_m)[1]


def _body_sections(
    body: Body, height_m: float, shaped_legs: bool = False
) -> tuple[_Local, np.ndarray]:
    """:func:`body_sections` and the skeleton it was cut from (its map-frame joints in
    ``sk.j_map``); with ``shaped_legs`` a standing body's thighs and shins are left out (the
    laser cuts them as shaped outlines)."""
    sk, j = _build(body, legs_only=True)
    if height_m >= _upper_body_low_m(sk):
        sk, j = _build(body)
        a, b, r = _segment_arrays(sk, j)
        rows = _NOT_LEG_ROWS if shaped_legs and sk.posture is Posture.STANDING else slice(None)
        sk.j_map = j
        return sk, _capsule_circles(a[rows], b[rows], r[rows], height_m)
    sk.j_map = j
    if shaped_legs and sk.posture is Posture.STANDING:
        if height_m > SWING_LIFT_M + 2.0 * SHOE_RADIUS * sk.h:  # above the shoes
            return sk, _NO_CIRCLES
        a, b, r = _segment_arrays(sk, j, legs_only=True)
        shoes = _LEG_ONLY_SHOE_ROWS
        return sk, _capsule_circles(a[shoes], b[shoes], r[shoes], height_m)
    return sk, _capsule_circles(*_segment_arrays(sk, j, legs_only=True), height_m)


def _aid_cut(parts: _AidParts, state: BodyState, z: float) -> tuple[np.ndarray, np.ndarray]:
    tubes = parts.tubes
    a = _to_map(state, tubes[:, 0:3])
    b = _to_map(state, tubes[:, 3:6])
    r = tubes[:, 6]
    dz = b[:, 2] - a[:, 2]
    flat = np.abs(dz) < r
    circles = _capsule_circles(a[~flat], b[~flat], r[~flat], z)
    segs: list[tuple[float, float, float, float]] = []
    for i in np.flatnonzero(flat):
        if abs(z - 0.5 * (a[i, 2] + b[i, 2])) < r[i]:
            segs.append((a[i, 0], a[i, 1], b[i, 0], b[i, 1]))
    c, s = math.cos(state.theta_rad), math.sin(state.theta_rad)
    for w in parts.wheels:
        cf, cl, cz, rad = (float(v) for v in w[:4])
        dzw = z - cz
        if abs(dzw) >= rad:
            continue
        half = math.sqrt(rad * rad - dzw * dzw)
        x0 = state.x_m + c * cf - s * cl
        y0 = state.y_m + s * cf + c * cl
        segs.append((x0 - half * c, y0 - half * s, x0 + half * c, y0 + half * s))
    seg = np.array(segs, dtype=float).reshape(-1, 4)
    return circles, seg


def aid_sections(body: Body, height_m: float) -> tuple[np.ndarray, np.ndarray]:
    """The walking aid cut at ``height_m``: circles ``(K, 3)`` [x, y, r] (crutch tubes, walker
    legs, wheelchair posts) and thin segments ``(S, 4)`` [x1, y1, x2, y2] (wheels as chords,
    horizontal bars at that height), map frame [m]. Empty without an aid."""
    parts = _aid_parts(_Local(body))
    if parts is None:
        return np.zeros((0, 3)), np.zeros((0, 4))
    return _aid_cut(parts, body.state, height_m)


def body_leg_shape(body: Body) -> LegShape:
    """The person's legs as a laser sees them (:mod:`.leg_shape`). The per-person factors
    are keyed by what the person looks like, never their id (renaming changes no scan)."""
    return _params_leg_shape(body.params)


@lru_cache(maxsize=1024)
def _params_leg_shape(p: BodyParams) -> LegShape:
    key = f"{p.height_m:.3f}/{p.shoulder_width_m:.3f}/{p.upper_rgb}/{p.lower_rgb}/{p.hair_rgb}"
    return leg_shape(key, p.lower_type, p.lower_rgb, p.skin_rgb, p.leg_radius_m, p.height_m)


def _leg_ellipses(sk: _Local, j: np.ndarray, height_m: float) -> list[tuple[float, ...]]:
    """A standing body's thighs and shins cut at ``height_m`` as ellipses
    ``(x, y, facing, half_width, half_depth, lean_x, lean_y)`` (see :mod:`.leg_shape`)."""
    shape = sk.leg_shape if sk.leg_shape is not None else body_leg_shape(sk.body)
    facing = sk.body.state.theta_rad
    out: list[tuple[float, ...]] = []
    for ia, ib in _LEG_CUT_JOINTS:
        ax, ay, az = j[ia]
        bx, by, bz = j[ib]
        dz = bz - az
        if abs(dz) < 1e-6:
            continue
        t = (height_m - az) / dz
        if 0.0 <= t <= 1.0:
            dx, dy = bx - ax, by - ay
            n = math.sqrt(dx * dx + dy * dy + dz * dz)
            out.append((ax + t * dx, ay + t * dy, facing, shape.half_width_m,
                        shape.half_depth_m, dx / n, dy / n))  # fmt: skip
    if shape.kind == "long_skirt" and out:
        cx = sum(e[0] for e in out) / len(out)
        cy = sum(e[1] for e in out) / len(out)
        ux, uy = -math.sin(facing), math.cos(facing)
        half = max(abs((e[0] - cx) * ux + (e[1] - cy) * uy) for e in out)
        half += shape.half_width_m + LONG_SKIRT_EXTRA_M
        return [(cx, cy, facing, half, half * LONG_SKIRT_FLATNESS, 0.0, 0.0)]
    return out


def _ellipse_outlines(ellipses: list[tuple[float, ...]]) -> np.ndarray:
    if not ellipses:
        return np.zeros((0, 4))
    e = np.array(ellipses)
    return ellipse_edges(e[:, :2], e[:, 2], e[:, 3], e[:, 4], e[:, 5:7])


def laser_scene(bodies: Sequence[Body], height_m: float) -> LaserScene:
    """Everything of all ``bodies`` the plane at ``height_m`` cuts, with owners. Standing
    people's legs are shaped outlines (:mod:`.leg_shape`), everything else circles."""
    circles: list[np.ndarray] = []
    segments: list[np.ndarray] = []
    ellipses: list[tuple[float, ...]] = []
    reflect: list[float] = []
    c_owner: list[str] = []
    s_owner: list[str] = []
    o_owner: list[str] = []
    for body in bodies:
        sk, cb = _body_sections(body, height_m, shaped_legs=True)
        if sk.posture is Posture.STANDING:
            ells = _leg_ellipses(sk, sk.j_map.tolist(), height_m)
            ellipses += ells
            o_owner += [body.id] * (len(ells) * OUTLINE_VERTICES)
            shape = sk.leg_shape if sk.leg_shape is not None else body_leg_shape(body)
            reflect += [shape.reflectivity] * (len(ells) * OUTLINE_VERTICES)
        parts = _aid_parts(sk)
        if parts is not None:
            ca, sa = _aid_cut(parts, body.state, height_m)
            cb = np.concatenate([cb, ca], axis=0)
            if sa.shape[0]:
                segments.append(sa)
                s_owner += [body.id] * sa.shape[0]
        if cb.shape[0]:
            circles.append(cb)
            c_owner += [body.id] * cb.shape[0]
    return LaserScene(
        circles=np.concatenate(circles, axis=0) if circles else np.zeros((0, 3)),
        segments=np.concatenate(segments, axis=0) if segments else np.zeros((0, 4)),
        circle_owner=tuple(c_owner),
        segment_owner=tuple(s_owner),
        outlines=_ellipse_outlines(ellipses),
        outline_owner=tuple(o_owner),
        outline_reflectivity=np.array(reflect, dtype=np.float64),
    )
