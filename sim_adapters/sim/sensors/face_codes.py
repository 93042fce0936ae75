"""What a face detector and encoder would report on the simulated camera: a box and a 128-D
encoding per face it can see.

The simulator paints faces (:mod:`.faces`), but no real encoder has been trained on painted
faces, so a robot running dlib on them would get encodings with no known relation to
identity. Instead the camera port delivers, with each frame, the output a real face node
(detector plus dlib's ResNet encoder) would give: for every head it could find, the face box
and an encoding drawn around a per-person mean. The robot side treats them exactly like
encodings from a real encoder (:class:`skills.perception.faces.frame_faces.FrameFaces`):
assigned to pose detections by their head box, matched by distance under the same 0.6
threshold. The simulator never says whose face it is.

**The encoding model.** Person ``p`` has a mean ``μ_p = m_p u_p`` (``u_p`` a random unit
vector in 128-D, ``m_p ~ |N(0.475, 0.08)|``), drawn from the person's identity (never from the
trial's seed: the same person has the same face in every trial, as with :func:`.faces.
face_style`). One observation is ``μ_p + q n / √128`` with ``n ~ N(0, I)`` and a per-
observation quality radius ``q = 0.29 · exp(0.185 ξ)`` (``ξ ~ N(0, 1)``) for a frontal, well
resolved face. These four numbers were set (by simulation, :func:`pair_distances`) so that
on frontal faces same-person distances have a median of about 0.4 and, at the 0.6 threshold,
about 0.6 % of same-person pairs are rejected and 0.6 % of stranger pairs accepted: dlib's
published 99.38 % on the LFW pairs benchmark, whose errors are split between the two kinds.
Worse views add noise (assumed, not calibrated on data): ``q`` is multiplied by
``1 + 0.35 (40 / w - 1)`` for a face narrower than ``w`` = 40 px and by
``1 + 0.6 (yaw / 60°)²`` for a face turned ``yaw`` from the camera.

**What is found.** A face turned up to 30° from the camera is found, between 30° and 60° with
a probability falling linearly to 0 (a frontal face detector); faces narrower than
``MIN_FACE_PX`` (16 px), whose centre is outside the image or hidden behind something nearer
than the head (the depth buffer) are not. The box is the dlib-style square on the face
(1.7 head radii wide, a tenth of a radius below the head's centre) with 5 % jitter. No false
faces.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Sequence

import numpy as np

from executive.port import CameraIntrinsics
from sim_adapters.sim.sensors.faces import Head

DIMENSION = 128
MEAN_NORM = 0.475
MEAN_NORM_SIGMA = 0.08
QUALITY = 0.29
QUALITY_LOG_SIGMA = 0.185
WELL_RESOLVED_PX = 40.0
SMALL_FACE_GAIN = 0.35
YAW_GAIN = 0.6
FRONTAL_DEG = 30.0
MAX_YAW_DEG = 60.0
MIN_FACE_PX = 16.0
BOX_PER_RADIUS = 1.7


def face_mean(key: str) -> np.ndarray:
    """The mean encoding (128,) of the person identified by ``key`` (deterministic)."""
    rng = np.random.default_rng(zlib.crc32(("face-code/" + key).encode()))
    u = rng.standard_normal(DIMENSION)
    u /= np.linalg.norm(u)
    return abs(rng.normal(MEAN_NORM, MEAN_NORM_SIGMA)) * u


def noisy_code(mean: np.ndarray, quality_gain: float, rng: np.random.Generator) -> np.ndarray:
    """One observation of a face with mean ``mean``; ``quality_gain`` >= 1 for worse views."""
    q = QUALITY * math.exp(QUALITY_LOG_SIGMA * float(rng.standard_normal())) * quality_gain
    return mean + (q / math.sqrt(DIMENSION)) * rng.standard_normal(DIMENSION)


def view_gain(face_px: float, yaw_deg: float) -> float:
    """How much noisier than a frontal, well resolved face a view is."""
    small = 1.0 + SMALL_FACE_GAIN * max(0.0, WELL_RESOLVED_PX / max(face_px, 1e-6) - 1.0)
    return small * (1.0 + YAW_GAIN * (yaw_deg / MAX_YAW_DEG) ** 2)


def pair_distances(
    n_people: int, rng: np.random.Generator, quality_gain: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """Same-person and stranger encoding distances (n_people each) of frontal faces."""
    keys = [f"calibration-{i}" for i in range(n_people)]
    means = [face_mean(k) for k in keys]
    a = [noisy_code(m, quality_gain, rng) for m in means]
    b = [noisy_code(m, quality_gain, rng) for m in means]
    same = np.array([np.linalg.norm(x - y) for x, y in zip(a, b, strict=True)])
    other = np.roll(np.arange(n_people), 1)
    diff = np.array([np.linalg.norm(a[i] - b[j]) for i, j in enumerate(other)])
    return same, diff


class FaceCoder:
    """Face boxes and encodings for one camera (its own random stream)."""

    def __init__(self, k: CameraIntrinsics, rng: np.random.Generator) -> None:
        self.k = k
        self._rng = rng
        self._means: dict[str, np.ndarray] = {}

    def observe(
        self,
        keys: Sequence[str],
        heads: Sequence[Head],
        cam_m: np.ndarray,
        rotation: np.ndarray,
        depth_m: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Boxes (F, 4) (x, y, w, h) [px] and encodings (F, 128), float32, of the faces found
        among ``heads`` (one per person ``keys``) seen from the camera against the noise-free
        ``depth_m``."""
        k, rng = self.k, self._rng
        h_px, w_px = depth_m.shape
        boxes, codes = [], []
        for key, head in zip(keys, heads, strict=True):
            to_cam = cam_m - head.centre_m
            dist = float(np.linalg.norm(to_cam))
            if dist < 1e-6:
                continue
            cos_yaw = float(np.dot(head.forward, to_cam)) / dist
            yaw = math.degrees(math.acos(max(-1.0, min(1.0, cos_yaw))))
            if yaw >= MAX_YAW_DEG:
                continue
            if yaw > FRONTAL_DEG and rng.random() > (MAX_YAW_DEG - yaw) / (
                MAX_YAW_DEG - FRONTAL_DEG
            ):
                continue
            pc = rotation.T @ (head.centre_m - cam_m)
            if pc[2] < 0.2:
                continue
            r_px = k.fx_px * head.radius_m / pc[2]
            side = BOX_PER_RADIUS * r_px
            if side < MIN_FACE_PX:
                continue
            uc = k.fx_px * pc[0] / pc[2] + k.cx_px
            vc = k.fy_px * (pc[1] + 0.1 * head.radius_m) / pc[2] + k.cy_px
            ui, vi = int(round(uc)), int(round(vc))
            if not (0 <= ui < w_px and 0 <= vi < h_px):
                continue
            if depth_m[vi, ui] < pc[2] - 1.5 * head.radius_m:
                continue  # something nearer hides the face
            mean = self._means.get(key)
            if mean is None:
                mean = self._means[key] = face_mean(key)
            jit = 0.05 * rng.standard_normal(3)
            s = side * (1.0 + jit[0])
            x = uc + side * jit[1] - s / 2
            y = vc + side * jit[2] - s / 2
            boxes.append((x, y, s, s))
            codes.append(noisy_code(mean, view_gain(side, yaw), rng))
        if not boxes:
            return np.zeros((0, 4), np.float32), np.zeros((0, DIMENSION), np.float32)
        return np.array(boxes, np.float32), np.array(codes, np.float32)
