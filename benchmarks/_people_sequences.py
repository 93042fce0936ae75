"""Seeded synthetic people-tracking sequences: what a camera's per-frame pipeline reports.

Not simulator frames (rendering and perceiving 4 x 900 frames would take minutes on this
shared machine): observations are drawn from ground-truth walkers with noise of the size the
per-frame pipeline shows on simulator frames, so every term of the tracker is exercised.

- A 8 x 6 m room; the camera at (0, 3) looking along +x, 90° field of view, 0.5-7 m range.
- 5 people walking between random waypoints (0.5-1.2 m/s, pauses of 0-4 s), so paths cross.
- Similar clothes: person 1 wears person 0's shirt and trousers shifted by ΔE* ~ 6 (the
  colour noise below is of that size), so only position and faces tell them apart.
- Leaving and returning: people 2 and 3 walk out of view at 15-20 s and come back 30-34 s
  later through the other side of the room.
- Occlusion: a person behind another (angular gap below the nearer one's half-width of
  0.25 m) is not seen; 5 % of the rest are missed; 0.05 spurious detections per frame.
- Noise: position sigma 0.05 m + 2 % of the range; CIELAB colour noise sigma 3 per channel
  plus the lighting: L* + 6 sin(x / 2 m) (rooms lit unevenly).
- Faces (``face_model``); everything else is the same under both models:
  - ``"camera"`` (the default): the simulated camera's face node
    (:mod:`sim_adapters.sim.sensors.face_codes`, calibrated to dlib's 99.38 % LFW accuracy
    at 0.6 on frontal faces): a face turned up to 30° from the camera is found, to 60° with a
    falling probability, at least 16 px wide on a 640 px image of this 90° camera (within
    3.4 m), its encoding noisier when small or turned;
  - ``"legacy"``: the previous model: faces when facing the camera within 60° closer than
    4 m, identity + noise whose scale varies per frame (lognormal sigma 0.35), so that about
    20 % of same-person pairs are over the 0.6 threshold and no stranger pair under it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim_adapters.sim.sensors import face_codes
from world_model import PersonObservation, Pose2D

ROOM_X_M = (0.5, 8.0)
ROOM_Y_M = (0.0, 6.0)
CAMERA_XY_M = (0.0, 3.0)
HALF_FOV_RAD = math.radians(45.0)
RANGE_M = (0.5, 7.0)
RATE_HZ = 10.0
DURATION_S = 90.0
PEOPLE = 5
AWAY_S = (30.0, 34.0)
FACE_DIM = 128
IDENTITY_SIGMA = 0.053  # legacy: distinct people ~0.85 apart
FACE_NOISE_SIGMA = 0.028  # legacy: two views of one person ~0.45 apart (median)
FOCAL_PX = 320.0
"""The face model's camera: 640 px wide over the 90° field of view."""
HEAD_RADIUS_M = 0.1


@dataclass(frozen=True, slots=True)
class Frame:
    t_s: float
    observations: list[PersonObservation]
    truth: list[tuple[int, float, float]]
    """(person, x, y) of every person in view and not occluded (the MOT ground truth)."""
    observed: list[int]
    """For each observation, the person it came from (-1: spurious)."""


@dataclass(frozen=True, slots=True)
class Sequence:
    seed: int
    frames: list[Frame]
    returns: list[tuple[int, float, float]]
    """(person, left_at_s, back_at_s) of every leave-and-return."""


def _lab_palette(rng: np.random.Generator) -> list[tuple[np.ndarray, np.ndarray]]:
    base = [
        (45, 60, 40), (35, 20, -60), (85, -5, 80), (50, -45, 35), (25, 5, 5),
        (92, 0, 2), (55, 0, 0), (40, 55, -40), (60, 30, 60), (30, -10, -30),
    ]  # fmt: skip
    idx = rng.permutation(len(base))
    return [
        (np.array(base[idx[2 * k % 10]], float), np.array(base[idx[(2 * k + 1) % 10]], float))
        for k in range(PEOPLE)
    ]


def _in_view(x: float, y: float) -> bool:
    dx, dy = x - CAMERA_XY_M[0], y - CAMERA_XY_M[1]
    r = math.hypot(dx, dy)
    return RANGE_M[0] <= r <= RANGE_M[1] and abs(math.atan2(dy, dx)) <= HALF_FOV_RAD


def _walk(rng: np.random.Generator, away: tuple[float, float] | None) -> np.ndarray:
    """(frames, 3) x, y, heading of one walker; NaN while away."""
    n = int(DURATION_S * RATE_HZ)
    out = np.full((n, 3), np.nan)
    pos = np.array([rng.uniform(2.0, 7.0), rng.uniform(0.8, 5.2)])
    goal, speed, pause, heading = pos.copy(), 0.0, 0.0, 0.0
    dt = 1.0 / RATE_HZ
    for k in range(n):
        t = k * dt
        if away is not None and away[0] <= t < away[1]:
            continue
        if away is not None and abs(t - away[1]) < dt / 2:  # back through the far side
            pos = np.array([7.5, rng.choice([0.6, 5.4])])
            goal = pos.copy()
        if pause > 0:
            pause -= dt
        else:
            d = goal - pos
            dist = float(np.hypot(*d))
            if dist < 0.1:
                goal = np.array([rng.uniform(1.5, 7.5), rng.uniform(0.5, 5.5)])
                speed = rng.uniform(0.5, 1.2)
                pause = rng.choice([0.0, rng.uniform(0.5, 4.0)])
            else:
                step = min(dist, speed * dt)
                pos = pos + d / dist * step
                heading = math.atan2(d[1], d[0])
        out[k] = (pos[0], pos[1], heading)
    if away is not None:  # walk out of view (behind the camera's left) before leaving
        k0 = int(away[0] * RATE_HZ)
        for j in range(20):
            a = (j + 1) / 20
            out[k0 - 20 + j, :2] = (1 - a) * out[k0 - 21, :2] + a * np.array([0.6, -0.5])
    return out


def _face(
    model: str, seed: int, p: int, identity: np.ndarray, range_m: float, yaw_deg: float,
    rng: np.random.Generator, face_rng: np.random.Generator,
) -> np.ndarray | None:  # fmt: skip
    """One observation's face encoding, or None when no face is found. The legacy draws are
    taken from the sequence's stream under both models, so that everything but the faces is
    the same under both (and as in the figures measured before the camera model)."""
    legacy = None
    if yaw_deg < 60.0 and range_m < 4.0:
        scale = FACE_NOISE_SIGMA * math.exp(rng.normal(0, 0.35))
        legacy = identity[p] + rng.normal(0, scale, FACE_DIM)
    if model == "legacy":
        return legacy
    fc = face_codes
    rng = face_rng
    if yaw_deg >= fc.MAX_YAW_DEG:
        return None
    if yaw_deg > fc.FRONTAL_DEG and rng.random() > (fc.MAX_YAW_DEG - yaw_deg) / (
        fc.MAX_YAW_DEG - fc.FRONTAL_DEG
    ):
        return None
    face_px = fc.BOX_PER_RADIUS * HEAD_RADIUS_M * FOCAL_PX / range_m
    if face_px < fc.MIN_FACE_PX:
        return None
    mean = fc.face_mean(f"sequence-{seed}/person-{p}")
    return fc.noisy_code(mean, fc.view_gain(face_px, yaw_deg), rng)


def make_sequence(seed: int, face_model: str = "camera") -> Sequence:
    if face_model not in ("camera", "legacy"):
        raise ValueError(f"face_model must be 'camera' or 'legacy', got {face_model!r}")
    rng = np.random.default_rng(seed)
    face_rng = np.random.default_rng([seed, 1])
    clothes = _lab_palette(rng)
    clothes[1] = (clothes[0][0] + rng.normal(0, 3.5, 3), clothes[0][1] + rng.normal(0, 3.5, 3))
    identity = rng.normal(0, IDENTITY_SIGMA, (PEOPLE, FACE_DIM))
    returns = []
    walks = []
    for p in range(PEOPLE):
        away = None
        if p in (2, 3):
            left = float(rng.uniform(15.0, 20.0))
            away = (left, left + float(rng.uniform(*AWAY_S)))
            returns.append((p, away[0], away[1]))
        walks.append(_walk(rng, away))
    frames = []
    for k in range(int(DURATION_S * RATE_HZ)):
        t = k / RATE_HZ
        visible = []
        for p in range(PEOPLE):
            x, y, h = walks[p][k]
            if not math.isnan(x) and _in_view(x, y):
                visible.append((p, x, y, h))
        bearing = {p: math.atan2(y - CAMERA_XY_M[1], x - CAMERA_XY_M[0]) for p, x, y, _ in visible}
        rng_m = {p: math.hypot(x - CAMERA_XY_M[0], y - CAMERA_XY_M[1]) for p, x, y, _ in visible}
        truth, obs, src = [], [], []
        for p, x, y, h in visible:
            hidden = any(
                rng_m[q] < rng_m[p] and abs(bearing[q] - bearing[p]) < 0.25 / rng_m[q]
                for q, *_ in visible
                if q != p
            )
            if hidden:
                continue
            truth.append((p, x, y))
            if rng.random() < 0.05:
                continue
            sigma = 0.05 + 0.02 * rng_m[p]
            ox, oy = x + rng.normal(0, sigma), y + rng.normal(0, sigma)
            light = np.array([6.0 * math.sin(x / 2.0), 0.0, 0.0])
            up = clothes[p][0] + light + rng.normal(0, 3.0, 3)
            lo = clothes[p][1] + light + rng.normal(0, 3.0, 3)
            toward = math.atan2(CAMERA_XY_M[1] - y, CAMERA_XY_M[0] - x)
            yaw = math.degrees(abs((h - toward + math.pi) % (2 * math.pi) - math.pi))
            face = _face(face_model, seed, p, identity, rng_m[p], yaw, rng, face_rng)
            obs.append(_obs(ox, oy, sigma, up, lo, face))
            src.append(p)
        if rng.random() < 0.05:
            fx, fy = rng.uniform(1.0, 7.0), rng.uniform(1.0, 5.0)
            obs.append(_obs(fx, fy, 0.2, rng.uniform(20, 80, 3), rng.uniform(20, 80, 3), None))
            src.append(-1)
        frames.append(Frame(t, obs, truth, src))
    return Sequence(seed, frames, returns)


def _obs(x, y, sigma, up, lo, face) -> PersonObservation:  # type: ignore[no-untyped-def]
    cov = np.diag([sigma**2, sigma**2, math.pi**2])
    return PersonObservation(
        pose=Pose2D(float(x), float(y)), pose_cov=cov, face_embedding=face, source="synthetic",
        upper_lab=tuple(up), lower_lab=tuple(lo),
    )  # fmt: skip
