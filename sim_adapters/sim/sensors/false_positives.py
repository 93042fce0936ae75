"""Where a pose network sees people who are not there: chairs, coats, plants and pictures.

Bottom-up pose networks fire on things shaped like a person: a chair's backrest and seat
read as shoulders and hips, a coat on a stand as a torso with arms, a tall plant as a
standing figure, a picture or a TV as a frontal person. Each such object becomes an
:class:`Anchor`: a skeleton placed where the object is (a seated body of 1.5 m at every
seat, a standing one at a coat stand or a plant, a frontal figure on a display without
people), the keypoints the object can plausibly produce, and a rate. The detector
(:mod:`.keypoints`) switches every anchor on and off per frame as a two-state chain (on
with probability ``rate`` in the long run, staying on with probability
:data:`PERSISTENCE`, so a false person on a chair flickers over a few frames like a real
network's), and projects the skeletons that are on exactly like real people (occlusion,
size, light), with a lower confidence.

Coat stands are ``other`` furniture at least :data:`COAT_MIN_HEIGHT_M` tall with a
footprint no wider than :data:`COAT_MAX_SIDE_M` (schema kinds have no coat stand).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim_adapters.sim.body import (
    Aid,
    ArmPose,
    Body,
    BodyParams,
    BodyState,
    Posture,
    keypoints_3d,
)
from sim_adapters.sim.scenario.schema import ArenaSpec
from sim_adapters.sim.sensors.keypoint_errors import (
    L_EL,
    L_HIP,
    L_KNEE,
    L_SH,
    L_WR,
    NECK,
    NOSE,
    R_EL,
    R_HIP,
    R_KNEE,
    R_SH,
    R_WR,
)

PERSISTENCE = 0.6
"""Probability that an anchor firing in one frame fires in the next."""
RATES: dict[str, float] = {
    "chair": 0.03,
    "sofa": 0.02,
    "coat": 0.08,
    "plant": 0.015,
    "display": 0.03,
}
"""Long-run share of frames in which an anchor in view yields a false person (per seat for
chairs, armchairs and sofas)."""
KEYPOINTS: dict[str, tuple[int, ...]] = {
    "chair": (NECK, R_SH, L_SH, R_HIP, L_HIP, R_KNEE, L_KNEE),
    "sofa": (NECK, R_SH, L_SH, R_EL, L_EL, R_HIP, L_HIP, R_KNEE, L_KNEE),
    "coat": (NECK, R_SH, L_SH, R_EL, L_EL, R_WR, L_WR, R_HIP, L_HIP),
    "plant": (NECK, R_SH, L_SH, R_EL, L_EL, R_WR, L_WR),
    "display": (NOSE, NECK, R_SH, L_SH, R_EL, L_EL, R_HIP, L_HIP),
}
"""Keypoints each kind of object can produce (a random subset of at least 4 per frame)."""
CONFIDENCE_FACTOR = (0.3, 0.7)
"""A false person's confidence is a real one's times a factor drawn in this range (about
one in five reaches seed 001's certainty of 0.5)."""
COAT_MIN_HEIGHT_M = 1.4
COAT_MAX_SIDE_M = 0.6
SITTER_HEIGHT_M = 1.5
"""Height of the seated skeleton placed on every seat [m]."""
_GHOST_RGB = (0, 0, 0)


@dataclass(frozen=True, slots=True)
class Anchor:
    """A person-shaped object: skeleton ``keypoints_m`` (18, 3), its ``facing_rad``, its
    standing ``height_m``, the ``keypoints`` it can produce, its ``rate`` and its ``kind``."""

    keypoints_m: np.ndarray
    facing_rad: float
    height_m: float
    keypoints: np.ndarray
    rate: float
    kind: str


def _skeleton(x: float, y: float, facing: float, height: float, posture: Posture) -> np.ndarray:
    params = BodyParams(height, 0.25 * height, 0.06, Aid.NONE, _GHOST_RGB, _GHOST_RGB,
                        _GHOST_RGB, _GHOST_RGB, _GHOST_RGB, False)  # fmt: skip
    support = 0.45 if posture is Posture.SITTING else None
    state = BodyState(x, y, facing, posture, ArmPose.DOWN, 0.0, 0.0, (0.0, 0.0), 0.0,
                      support_m=support)  # fmt: skip
    return keypoints_3d(Body("anchor", params, state))


def anchors(arena: ArenaSpec, rates: dict[str, float] | None = None) -> list[Anchor]:
    """Every person-shaped object of the arena as an anchor (``rates`` override
    :data:`RATES` per kind; 0 removes a kind)."""
    rate = {**RATES, **(rates or {})}
    out: list[Anchor] = []

    def add(kind: str, kp: np.ndarray, facing: float, height: float) -> None:
        if rate[kind] > 0.0:
            idx = np.array(KEYPOINTS[kind])
            out.append(Anchor(kp, facing, height, idx, rate[kind], kind))

    for f in arena.furniture:
        poly = np.asarray(f.polygon(), dtype=np.float64)
        side = float(np.max(poly.max(axis=0) - poly.min(axis=0)))
        cx, cy = (float(v) for v in poly.mean(axis=0))
        if f.kind in ("chair", "armchair", "sofa"):
            kind = "chair" if f.kind == "chair" else "sofa"
            for s in f.seats:
                kp = _skeleton(s.at[0], s.at[1], s.facing_rad, SITTER_HEIGHT_M, Posture.SITTING)
                add(kind, kp, s.facing_rad, SITTER_HEIGHT_M)
        elif f.kind == "other" and f.height_m >= COAT_MIN_HEIGHT_M and side <= COAT_MAX_SIDE_M:
            h = min(f.height_m * 1.05, 2.0)
            add("coat", _skeleton(cx, cy, 0.0, h, Posture.STANDING), 0.0, h)
        elif f.kind == "plant" and f.height_m >= 0.9:
            h = min(f.height_m, 2.0)
            add("plant", _skeleton(cx, cy, 0.0, h, Posture.STANDING), 0.0, h)
    for d in arena.displays:
        if d.people_shown:
            continue  # its figures are detected as people already
        h = 0.9 * d.height_m
        c, s = math.cos(d.facing_rad), math.sin(d.facing_rad)
        x, y = d.at[0] + 0.01 * c, d.at[1] + 0.01 * s
        kp = _skeleton(x, y, d.facing_rad, h, Posture.STANDING)
        off = (kp[:, 0] - x) * c + (kp[:, 1] - y) * s  # flatten onto the display's plane
        kp[:, 0] -= off * c
        kp[:, 1] -= off * s
        kp[:, 2] += d.bottom_m + 0.05 * d.height_m
        add("display", kp, d.facing_rad, h)
    return out
