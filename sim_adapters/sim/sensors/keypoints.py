"""A stand-in for OpenPose: 2D body keypoints with confidences from the simulated scene.

Per frame and per person (real or in a picture) the 18 COCO keypoints are projected to pixels
and given a confidence, the product of

- a base confidence (with a little per-keypoint jitter);
- the *side* factor: every keypoint has an outward direction on the body (nose and eyes
  forward, the eyes and ears to their side, limbs to theirs). The angle between it and the
  direction to the camera decides how well the keypoint is seen: from behind there is no
  nose and no eyes, at best faint ears; from the side only the near eye and ear. Limbs are
  seen from most directions but a little better on the near side, so the left/right
  confidence balance follows the person's orientation;
- the *size* factor: small people in the image (far away) are detected worse;
- the *light* factor of the person's room;
- *occlusion*: a keypoint whose pixel in the depth buffer is nearer than the keypoint by
  more than :attr:`KeypointConfig.occlusion_tolerance_m` is hidden (its own body counts:
  the far shoulder seen from the side is behind the torso);

and keypoints outside the image or below :attr:`KeypointConfig.min_confidence` are reported
as ``(0, 0, 0)`` like OpenPose. Visible keypoints get pixel noise. A person with too few
keypoints is not detected at all. Pictures and TVs show people too: their keypoints come
from the flat figures drawn on them. Occasionally a spurious low-confidence detection
appears on clutter. Detections are ordered left to right and carry no identity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from executive.port import COCO18_KEYPOINTS, CameraIntrinsics

N_KEYPOINTS = len(COCO18_KEYPOINTS)
(NOSE, NECK, R_SH, R_EL, R_WR, L_SH, L_EL, L_WR, R_HIP, R_KNEE, R_ANK, L_HIP, L_KNEE, L_ANK,
 R_EYE, L_EYE, R_EAR, L_EAR) = range(N_KEYPOINTS)  # fmt: skip

# Outward direction of each keypoint in the body frame, as an angle from the facing
# direction [deg] (left positive; "right" is the person's right), and the visibility lobe:
# fully seen within ``full`` degrees of it, not at all beyond ``none``. The neck has no
# direction (always seen unless occluded).
_NORMAL_DEG = np.array(
    [0, np.nan, -90, -90, -90, 90, 90, 90, -90, -90, -90, 90, 90, 90, -30, 30, -90, 90],
    dtype=np.float64,
)
_FULL_DEG = np.array(
    [75, 0, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 50, 50, 40, 40],
    dtype=np.float64,
)
_NONE_DEG = np.array(
    [120, 1, 175, 175, 175, 175, 175, 175, 175, 175, 175, 175, 175, 175, 105, 105, 105, 105],
    dtype=np.float64,
)
_SIDED = ~np.isnan(_NORMAL_DEG) & (_NORMAL_DEG != 0)
_COS = np.where(np.isnan(_NORMAL_DEG), 0.0, np.cos(np.radians(np.nan_to_num(_NORMAL_DEG))))
_SIN = np.where(np.isnan(_NORMAL_DEG), 0.0, np.sin(np.radians(np.nan_to_num(_NORMAL_DEG))))
_NEAR_SIDE_GAIN = 0.3
"""Lateral keypoints lose up to this fraction of confidence as they turn away (graded cue)."""

#: A frontal standing figure as drawn in pictures: keypoints ``(s, z)`` in units of the
#: figure's height, ``s`` to the viewer's right of the figure's centre line (so the
#: figure's own right is at negative ``s``), ``z`` up from its soles.
FIGURE_KEYPOINTS = np.array(
    [
        (0.0, 0.925),  # nose
        (0.0, 0.840),  # neck
        (-0.115, 0.825),  # r shoulder
        (-0.140, 0.650),  # r elbow
        (-0.150, 0.490),  # r wrist
        (0.115, 0.825),
        (0.140, 0.650),
        (0.150, 0.490),
        (-0.055, 0.520),  # r hip
        (-0.060, 0.285),
        (-0.065, 0.045),
        (0.055, 0.520),
        (0.060, 0.285),
        (0.065, 0.045),
        (-0.022, 0.945),  # r eye
        (0.022, 0.945),
        (-0.058, 0.935),  # r ear
        (0.058, 0.935),
    ],
    dtype=np.float64,
)


@dataclass(frozen=True, slots=True)
class KeypointConfig:
    """Parameters of the detector model (confidences in [0, 1], pixels, metres)."""

    base_confidence: float = 0.85
    jitter: float = 0.08
    """Relative standard deviation of each keypoint's confidence."""
    min_confidence: float = 0.1
    """Keypoints below this are reported missing ``(0, 0, 0)``."""
    noise_px: float = 1.0
    """Pixel noise of a confident keypoint on a 100 px tall person [px]; grows with size and
    falls with confidence."""
    occlusion_tolerance_m: float = 0.22
    """A keypoint is hidden if the depth buffer is nearer than it by more than this [m]."""
    occluded_factor: float = 0.1
    """Confidence kept by a hidden keypoint (detectors still guess some)."""
    full_size_px: float = 100.0
    """Person height in the image at and above which size does not hurt [px]."""
    min_size_px: float = 20.0
    """Person height in the image below which nothing is detected [px]."""
    min_keypoints: int = 4
    min_total_confidence: float = 1.5
    """A person is detected only with this many keypoints and this summed confidence."""
    picture_factor: float = 0.9
    """Confidence factor of a person drawn in a picture or on a TV."""
    spurious_rate: float = 0.03
    """Probability per frame of one spurious detection on clutter."""
    spurious_confidence: tuple[float, float] = (0.1, 0.4)

    def __post_init__(self) -> None:
        if not 0.0 <= self.min_confidence < 1.0:
            raise ValueError(f"min_confidence must be in [0, 1), got {self.min_confidence}")
        if not 0.0 < self.base_confidence <= 1.0:
            raise ValueError(f"base_confidence must be in (0, 1], got {self.base_confidence}")
        if not self.full_size_px > self.min_size_px >= 0.0:
            raise ValueError("need full_size_px > min_size_px >= 0")


@dataclass(frozen=True, slots=True)
class Subject:
    """Something a detector may take for a person (ground truth, never output).

    ``keypoints_m`` ``(18, 3)`` map frame; ``normals`` ``(18, 3)`` unit outward direction of
    each keypoint (zero: no direction); ``height_m`` the person's standing height (for the
    image-size factor); ``light`` the room's brightness factor; ``factor`` an extra
    confidence factor (pictures)."""

    keypoints_m: np.ndarray
    normals: np.ndarray
    height_m: float
    light: float
    factor: float = 1.0


def body_normals(keypoints_m: np.ndarray, facing_rad: float) -> np.ndarray:
    """Outward unit directions ``(18, 3)`` of a body's keypoints in the map frame.

    The body frame is built from the keypoints themselves (shoulder line and neck over the
    hips), so sitting and lying bodies turn their normals with them; ``facing_rad`` only
    fixes the forward direction when those are degenerate.
    """
    rs, ls, nk, rh, lh = (keypoints_m[i].tolist() for i in (R_SH, L_SH, NECK, R_HIP, L_HIP))
    rx, ry, rz = rs[0] - ls[0], rs[1] - ls[1], rs[2] - ls[2]
    ux = nk[0] - 0.5 * (rh[0] + lh[0])
    uy = nk[1] - 0.5 * (rh[1] + lh[1])
    uz = nk[2] - 0.5 * (rh[2] + lh[2])
    # forward = up x right (a right-handed body frame: forward, left, up)
    fx, fy, fz = uy * rz - uz * ry, uz * rx - ux * rz, ux * ry - uy * rx
    nf, nr = math.sqrt(fx * fx + fy * fy + fz * fz), math.sqrt(rx * rx + ry * ry + rz * rz)
    if nf < 1e-9 or nr < 1e-6:
        c, s = math.cos(facing_rad), math.sin(facing_rad)
        forward, left = np.array([c, s, 0.0]), np.array([-s, c, 0.0])
    else:
        forward = np.array([fx / nf, fy / nf, fz / nf])
        left = np.array([-rx / nr, -ry / nr, -rz / nr])
    return _COS[:, None] * forward[None, :] + _SIN[:, None] * left[None, :]


def figure_subject(
    origin_m: np.ndarray,
    right: np.ndarray,
    normal: np.ndarray,
    height_m: float,
    light: float,
    factor: float,
) -> Subject:
    """A frontal figure drawn on a flat display: feet centre ``origin_m`` (3,) [m], the
    display's viewer-right unit vector and its outward normal (3,)."""
    up = np.array([0.0, 0.0, 1.0])
    s, z = FIGURE_KEYPOINTS[:, 0:1], FIGURE_KEYPOINTS[:, 1:2]
    kp = origin_m[None, :] + height_m * (s * right[None, :] + z * up[None, :])
    # A drawn face shows both eyes and (faintly) both ears, like a frontal person.
    return Subject(kp, _frontal_figure_normals(normal, right), height_m, light, factor)


def _frontal_figure_normals(normal: np.ndarray, right: np.ndarray) -> np.ndarray:
    """Normals of a frontal figure: as if a real person stood facing out of the display."""
    # The figure's own left is the viewer's right.
    return _COS[:, None] * normal[None, :] + _SIN[:, None] * right[None, :]


def _lobe(angle_deg: np.ndarray) -> np.ndarray:
    """Visibility in [0, 1] from the angle between a keypoint's normal and the view ray."""
    span = np.maximum(_NONE_DEG - _FULL_DEG, 1e-6)
    return np.clip((_NONE_DEG - angle_deg) / span, 0.0, 1.0)


class KeypointDetector:
    """Keypoints ``(P, 18, 3)`` ``(u_px, v_px, confidence)`` for the subjects in a frame."""

    def __init__(
        self, intrinsics: CameraIntrinsics, config: KeypointConfig, rng: np.random.Generator
    ) -> None:
        self.k = intrinsics
        self.config = config
        self._rng = rng

    def detect(
        self,
        subjects: list[Subject],
        camera_position_m: np.ndarray,
        rotation: np.ndarray,
        depth_m: np.ndarray,
        clutter: np.ndarray,
    ) -> np.ndarray:
        """Detections for ``subjects`` seen from the camera (position (3,), rotation
        optical->map (3, 3)) against the noise-free ``depth_m`` (H, W); ``clutter`` (H, W)
        bool marks pixels where a spurious detection may appear."""
        cfg = self.config
        found = self._subjects(subjects, camera_position_m, rotation, depth_m)
        out = [found] if found.shape[0] else []
        if cfg.spurious_rate > 0.0 and self._rng.random() < cfg.spurious_rate:
            fake = self._spurious(clutter)
            if fake is not None:
                out.append(fake[None])
        if not out:
            return np.zeros((0, N_KEYPOINTS, 3), dtype=np.float32)
        arr = np.concatenate(out, axis=0).astype(np.float32)
        seen = arr[:, :, 2] > 0
        mean_u = np.where(seen, arr[:, :, 0], 0.0).sum(axis=1) / np.maximum(seen.sum(axis=1), 1)
        return arr[np.argsort(mean_u, kind="stable")]

    def _subjects(
        self, subjects: list[Subject], cam: np.ndarray, rotation: np.ndarray, depth_m: np.ndarray
    ) -> np.ndarray:
        """Detections (D, 18, 3) of the subjects that are detected, all at once."""
        cfg, k = self.config, self.k
        n = len(subjects)
        if n == 0:
            return np.zeros((0, N_KEYPOINTS, 3))
        kp = np.stack([s.keypoints_m for s in subjects])
        rel = kp - cam[None, None, :]
        pc = rel @ rotation  # optical frame (S, 18, 3)
        z = pc[:, :, 2]
        zs = np.maximum(z, 1e-3)
        u = k.fx_px * pc[:, :, 0] / zs + k.cx_px
        v = k.fy_px * pc[:, :, 1] / zs + k.cy_px
        h, w = depth_m.shape
        front = z > 0.1
        in_view = (front & (u > -0.5) & (u < w - 0.5) & (v > -0.5) & (v < h - 0.5)).any(axis=1)
        if not in_view.all():
            if not in_view.any():
                return np.zeros((0, N_KEYPOINTS, 3))
            keep = np.flatnonzero(in_view)
            subjects = [subjects[i] for i in keep]
            n = len(subjects)
            rel, pc, z, zs, u, v = rel[keep], pc[keep], z[keep], zs[keep], u[keep], v[keep]
        normals = np.stack([s.normals for s in subjects])
        height = np.array([s.height_m for s in subjects])
        factor = np.array([s.factor * s.light for s in subjects])
        size_px = k.fy_px * height / np.maximum(np.median(zs, axis=1), 1e-3)
        span = cfg.full_size_px - cfg.min_size_px
        size = np.sqrt(np.clip((size_px - cfg.min_size_px) / span, 0.0, 1.0))
        # Side factor: angle between each keypoint's outward normal and the way to the camera.
        dist = np.maximum(np.linalg.norm(rel, axis=2), 1e-9)
        cosang = -np.einsum("sij,sij->si", normals, rel) / dist
        has_dir = np.einsum("sij,sij->si", normals, normals) > 0.5
        angle = np.degrees(np.arccos(np.clip(cosang, -1.0, 1.0)))
        side = np.where(has_dir, _lobe(angle), 1.0)
        graded = 1.0 - _NEAR_SIDE_GAIN * 0.5 * (1.0 - cosang)
        side *= np.where(_SIDED[None, :] & has_dir, graded, 1.0)
        # Occlusion against the depth buffer; outside the image: missing.
        ui, vi = np.rint(u).astype(np.int64), np.rint(v).astype(np.int64)
        inside = (z > 0.1) & (ui >= 0) & (ui < w) & (vi >= 0) & (vi < h)
        buf = np.take(depth_m.reshape(-1), np.where(inside, vi * w + ui, 0))
        hidden = inside & (buf < z - cfg.occlusion_tolerance_m)
        occ = np.where(hidden, cfg.occluded_factor, 1.0)
        jitter = 1.0 + cfg.jitter * self._rng.standard_normal((n, N_KEYPOINTS))
        conf = (cfg.base_confidence * factor * size)[:, None] * side * occ * jitter
        conf = np.where(inside, np.clip(conf, 0.0, 1.0), 0.0)
        seen = conf >= cfg.min_confidence
        total = np.where(seen, conf, 0.0).sum(axis=1)
        detected = (
            (seen.sum(axis=1) >= cfg.min_keypoints)
            & (total >= cfg.min_total_confidence)
            & (size_px >= cfg.min_size_px)
        )
        sigma = cfg.noise_px * (size_px / 100.0)[:, None] * (1.5 - conf)
        noise = self._rng.standard_normal((n, N_KEYPOINTS, 2)) * sigma[:, :, None]
        det = np.zeros((n, N_KEYPOINTS, 3))
        det[:, :, 0] = np.where(seen, np.clip(u + noise[:, :, 0], 0.0, w - 1.0), 0.0)
        det[:, :, 1] = np.where(seen, np.clip(v + noise[:, :, 1], 0.0, h - 1.0), 0.0)
        det[:, :, 2] = np.where(seen, conf, 0.0)
        return det[detected]

    def _spurious(self, clutter: np.ndarray) -> np.ndarray | None:
        """A few low-confidence keypoints on a random clutter pixel."""
        rng, cfg = self._rng, self.config
        h, w = clutter.shape
        for _ in range(4):  # a few tries to land on clutter
            u0, v0 = int(rng.integers(w)), int(rng.integers(h))
            if clutter[v0, u0]:
                break
        else:
            return None
        n = int(rng.integers(3, 7))
        idx = rng.choice(N_KEYPOINTS, size=n, replace=False)
        det = np.zeros((N_KEYPOINTS, 3))
        spread = float(rng.uniform(8.0, 25.0))
        det[idx, 0] = np.clip(u0 + spread * rng.standard_normal(n), 0.0, w - 1.0)
        det[idx, 1] = np.clip(v0 + spread * rng.standard_normal(n), 0.0, h - 1.0)
        lo, hi = cfg.spurious_confidence
        det[idx, 2] = rng.uniform(lo, hi, size=n)
        return det
