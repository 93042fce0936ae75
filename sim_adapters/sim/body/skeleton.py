"""The skeleton of a simulated person: joints from height, posture, arm pose, gait and sway
(Drillis & Contini's proportions, two-link inverse kinematics), in the map frame."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from sim_adapters.sim.body.aids import _aid_hands
from sim_adapters.sim.body.model import (
    Aid,
    ArmPose,
    Body,
    BodyParams,
    BodyState,
    Posture,
    _to_map,
    effective_posture,
)
from sim_adapters.sim.body.proportions import (
    ANKLE_Z,
    ELBOW_Z,
    EYE_Z,
    FOOT_LEN,
    HAND_LEN,
    HAND_RADIUS,
    HEAD_RADIUS,
    HIP_HALF,
    HIP_Z,
    KNEE_Z,
    LYING_LIFT_M,
    SEAT_HEIGHT_M,
    SHOE_RADIUS,
    SHOULDER_Z,
    STEP_LENGTH,
    SWING_LIFT_M,
    TORSO_RADIUS,
    WALK_FOOT_HALF_M,
    WAVE_AMPLITUDE_RAD,
    WAVE_HZ,
    WHEELCHAIR_KNEE_RISE_M,
    WHEELCHAIR_SEAT_M,
    WHEELCHAIR_SHIN_FORWARD_M,
    WRIST_Z,
)
from sim_adapters.sim.leg_shape import LegShape, leg_shape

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
        "upper_arm", "forearm", "head_r", "hand_target", "hip_z", "j_map", "j_rows",
        "leg_shape",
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
        self.j_rows: list[list[float]] | None = None  # j_map as plain rows, where built so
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


def _build_leg_rows(body: Body) -> tuple[_Local, list[list[float]]] | None:
    """:func:`_build` with ``legs_only`` as plain rows (no array), or None for a lying body."""
    sk = _Local(body)
    pivot_z = _legs(sk)
    if sk.posture is Posture.LYING:
        return None
    return sk, _legs_to_map_rows(sk, pivot_z)


def _legs_to_map(sk: _Local, pivot_z: float) -> np.ndarray:
    return np.array(_legs_to_map_rows(sk, pivot_z))


def _legs_to_map_rows(sk: _Local, pivot_z: float) -> list[list[float]]:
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
    return out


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


def keypoints_3d(body: Body) -> np.ndarray:
    """``(18, 3)`` map-frame keypoints [m] in OpenPose COCO-18 order
    (:data:`executive.port.COCO18_KEYPOINTS`)."""
    _, j = _build(body)
    return j[:18].copy()


def body_leg_shape(body: Body) -> LegShape:
    """The person's legs as a laser sees them (:mod:`.leg_shape`). The per-person factors
    are keyed by what the person looks like, never their id (renaming changes no scan)."""
    return _params_leg_shape(body.params)


@lru_cache(maxsize=1024)
def _params_leg_shape(p: BodyParams) -> LegShape:
    key = f"{p.height_m:.3f}/{p.shoulder_width_m:.3f}/{p.upper_rgb}/{p.lower_rgb}/{p.hair_rgb}"
    return leg_shape(key, p.lower_type, p.lower_rgb, p.skin_rgb, p.leg_radius_m, p.height_m)
