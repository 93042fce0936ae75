"""A simulated person as coloured capsules (what the camera renders), from one skeleton build."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from sim_adapters.sim.body.aids import _aid_parts, _wheel_ring
from sim_adapters.sim.body.model import Body, BodyParams, Capsule, _to_map
from sim_adapters.sim.body.proportions import (
    AID_RGB,
    FOREARM_RADIUS,
    HAND_RADIUS,
    HEAD_RADIUS,
    NECK_RADIUS,
    SHOE_RADIUS,
    THIGH_SCALE,
    TORSO_RADIUS,
    UPPER_ARM_RADIUS,
)
from sim_adapters.sim.body.skeleton import (
    HAIR_C,
    HEAD_C,
    L_ANK,
    L_EL,
    L_HAND,
    L_HEEL,
    L_HIP,
    L_KNEE,
    L_SH,
    L_TOE,
    L_WR,
    NECK,
    NECK_TOP,
    R_ANK,
    R_EL,
    R_HAND,
    R_HEEL,
    R_HIP,
    R_KNEE,
    R_SH,
    R_TOE,
    R_WR,
    TORSO_L_HI,
    TORSO_L_LO,
    TORSO_R_HI,
    TORSO_R_LO,
    _build,
    _Local,
)
from sim_adapters.sim.body.skirt import skirt_panels


def capsules_and_keypoints(body: Body) -> tuple[list[Capsule], np.ndarray]:
    """:func:`body_capsules` and :func:`keypoints_3d` of one body from a single skeleton
    build."""
    sk, j = _build(body)
    return _capsule_list(_capsule_arrays(sk, j)), j[:18].copy()


@dataclass(frozen=True, slots=True)
class CapsuleArrays:
    """:func:`body_capsules` as arrays (what the camera needs per body and frame, without a
    :class:`Capsule` per segment): ends ``a_m``/``b_m`` (N, 3) [m], ``radius_m`` (N,),
    albedo ``rgb`` (N, 3) 0..255 (float), each capsule's ``parts`` name and ``skin`` (N,)
    bool: drawn in the skin colour (bare forearms and shins too; None: by part name)."""

    a_m: np.ndarray
    b_m: np.ndarray
    radius_m: np.ndarray
    rgb: np.ndarray
    parts: tuple[str, ...]
    skin: np.ndarray | None = None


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


_BARE_ROWS = {
    "forearm": np.array([i for i, s in enumerate(_SEGMENTS) if s[0].startswith("forearm")]),
    "shin": np.array([i for i, s in enumerate(_SEGMENTS) if s[0].startswith("shin")]),
}


@lru_cache(maxsize=16)
def _segment_colour_keys(sleeves: str, cut: str) -> np.ndarray:
    """Colour key (index into :data:`_COLOUR_KEYS`) of each segment: short sleeves bare the
    forearms, shorts and knee-length skirts the shins."""
    keys = _SEG_COLOUR.copy()
    skin = _COLOUR_KEYS.index("skin")
    if sleeves == "short":
        keys[_BARE_ROWS["forearm"]] = skin
    if cut in ("shorts", "skirt"):
        keys[_BARE_ROWS["shin"]] = skin
    keys.flags.writeable = False
    return keys


@lru_cache(maxsize=1024)
def _segment_rgb(pr: BodyParams) -> tuple[np.ndarray, np.ndarray]:
    """Albedo (len(_SEGMENTS), 3) of each segment of a body with these params, and which
    segments are skin."""
    table = np.array([pr.skin_rgb, pr.hair_rgb, pr.upper_rgb, pr.lower_rgb, pr.shoes_rgb],
                     dtype=np.float64)  # fmt: skip
    keys = _segment_colour_keys(pr.sleeves, pr.cut)
    out = table[keys]
    out.flags.writeable = False
    skin = keys == _COLOUR_KEYS.index("skin")
    skin.flags.writeable = False
    return out, skin


def _capsule_arrays(sk: _Local, j: np.ndarray) -> CapsuleArrays:
    """:func:`body_capsules` of a built skeleton ``j``, as arrays."""
    body = sk.body
    pr = body.params
    a, b, r = _segment_arrays(sk, j)
    rgb, skin = _segment_rgb(pr)
    seg_parts = _SEG_PARTS
    if pr.cut in ("skirt", "long_skirt"):
        pa, pb, prad = skirt_panels(j, pr.height_m, sk.hip_half, THIGH_SCALE * pr.leg_radius_m,
                                    pr.cut == "long_skirt")  # fmt: skip
        a, b, r = np.concatenate([a, pa]), np.concatenate([b, pb]), np.concatenate([r, prad])
        rgb = np.concatenate([rgb, np.tile(np.asarray(pr.lower_rgb, dtype=np.float64),
                                           (pa.shape[0], 1))])  # fmt: skip
        skin = np.concatenate([skin, np.zeros(pa.shape[0], dtype=bool)])
        seg_parts = _SEG_PARTS + ("skirt",) * pa.shape[0]
    parts = _aid_parts(sk)
    if parts is None:
        return CapsuleArrays(a, b, r, rgb, seg_parts, skin)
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
                         np.concatenate(cols), seg_parts + ("aid",) * n_aid,
                         np.concatenate([skin, np.zeros(n_aid, dtype=bool)]))  # fmt: skip
