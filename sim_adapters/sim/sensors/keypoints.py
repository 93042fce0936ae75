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
from the flat figures drawn on them. Detections are ordered left to right and carry no
identity.

Then the network's mistakes (:mod:`.keypoint_errors`): left/right swaps (more from behind
and from the side), losses at the image border, weak guesses of hidden joints, limbs merged
between overlapping people and people split in two, confidence lost to motion blur, false
people on chairs, coats, plants and pictures (:mod:`.false_positives`) and partial
skeletons on clutter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from executive.port import COCO18_KEYPOINTS, CameraIntrinsics
from sim_adapters.sim.sensors.false_positives import CONFIDENCE_FACTOR, PERSISTENCE, Anchor
from sim_adapters.sim.sensors.false_positives import RATES as FP_RATES
from sim_adapters.sim.sensors.keypoint_errors import (
    blur_factor,
    border_factor,
    exposure_s,
    merge_and_split,
    swap_left_right,
    swap_probability,
)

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
    """Probability per frame of one spurious partial skeleton on clutter (walls, floor)."""
    spurious_confidence: tuple[float, float] = (0.1, 0.4)
    # ---- the network's mistakes (:mod:`.keypoint_errors`, :mod:`.false_positives`)
    swap_front: float = 0.02
    swap_side: float = 0.10
    swap_back: float = 0.30
    """Probability per frame of a left/right swap, facing the camera (up to 30 deg), in
    profile (90 deg) and from behind (180 deg); linear between."""
    swap_legs_only: float = 0.4
    """Share of the swaps that exchange only the legs."""
    border_margin_frac: float = 0.03
    """Keypoints closer to the image border than this fraction of the image width lose
    confidence, down to ``border_floor`` on the border itself."""
    border_floor: float = 0.35
    occluded_guess: float = 0.3
    """Probability that a hidden keypoint is still reported (a guess) ..."""
    occluded_guess_confidence: tuple[float, float] = (0.1, 0.35)
    """... with a confidence in this range and ``occluded_guess_noise`` times the noise."""
    occluded_guess_noise: float = 3.0
    merge_rate: float = 0.3
    """Probability per frame, at full overlap (times the overlap), that a limb of the person
    behind is grouped into the person in front."""
    merge_min_overlap: float = 0.15
    """Boxes overlapping less than this (of the smaller box) are never merged."""
    split_base: float = 0.01
    split_overlap: float = 0.15
    """Probability per frame that a person is split into upper body and legs:
    ``split_base + split_overlap * overlap`` (largest overlap with another detection)."""
    false_positive_rates: tuple[tuple[str, float], ...] = ()
    """Overrides of :data:`.false_positives.RATES` per object kind (0 removes a kind)."""
    exposure_s: float = 0.01
    """Exposure in normal light [s]; inversely longer in the dark, at most ``max_exposure_s``."""
    max_exposure_s: float = 0.04
    blur_reference_px: float = 5.0
    """Motion blur (image speed x exposure) that halves a keypoint's confidence [px]."""

    def without_mistakes(self) -> KeypointConfig:
        """This detector without the network's mistakes (no swaps, border losses, guesses,
        merges, splits, false people or motion blur): the geometry alone, for tests."""
        return replace(
            self, swap_front=0.0, swap_side=0.0, swap_back=0.0, border_floor=1.0,
            occluded_guess=0.0, merge_rate=0.0, split_base=0.0, split_overlap=0.0,
            false_positive_rates=tuple((k, 0.0) for k in FP_RATES), blur_reference_px=0.0,
            spurious_rate=0.0,
        )  # fmt: skip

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
    key: str = ""
    """Ground truth for the motion-blur memory only (which subject moved how far since the
    last frame); empty: static."""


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
        self,
        intrinsics: CameraIntrinsics,
        config: KeypointConfig,
        rng: np.random.Generator,
        anchors: list[Anchor] | None = None,
    ) -> None:
        self.k = intrinsics
        self.config = config
        self._rng = rng
        self.anchors = anchors or []
        self._anchor_on = np.zeros(len(self.anchors), dtype=bool)
        self._start_cache: tuple[KeypointConfig, np.ndarray] | None = None
        self._anchor_subjects = [
            Subject(a.keypoints_m, body_normals(a.keypoints_m, a.facing_rad), a.height_m, 1.0)
            for a in self.anchors
        ]
        self._last: dict[str, tuple[float, np.ndarray, np.ndarray]] = {}
        """Per moving subject: the time and pixels u, v (18,) of its last frame (blur)."""
        self.last_errors: dict[str, int] = {}
        """What went wrong in the last frame (for tests): swaps, merges, splits, false."""

    def detect(
        self,
        subjects: list[Subject],
        camera_position_m: np.ndarray,
        rotation: np.ndarray,
        depth_m: np.ndarray,
        clutter: np.ndarray,
        t_s: float = 0.0,
        brightness: float = 1.0,
    ) -> np.ndarray:
        """Detections for ``subjects`` seen from the camera (position (3,), rotation
        optical->map (3, 3)) against the noise-free ``depth_m`` (H, W) at time ``t_s`` in a
        room of ``brightness`` (the exposure, for motion blur); ``clutter`` (H, W) bool marks
        pixels where a spurious detection may appear."""
        cfg, rng = self.config, self._rng
        exposure = exposure_s(brightness, cfg.exposure_s, cfg.max_exposure_s)
        found, z, view = self._subjects(subjects, camera_position_m, rotation, depth_m, t_s,
                                        exposure)  # fmt: skip
        p_swap = swap_probability(view, cfg.swap_front, cfg.swap_side, cfg.swap_back)
        found, swapped = swap_left_right(found, p_swap, cfg.swap_legs_only, rng)
        found, merges, splits = merge_and_split(
            found, z, merge_rate=cfg.merge_rate, split_base=cfg.split_base,
            split_overlap=cfg.split_overlap, min_overlap=cfg.merge_min_overlap,
            keeps=(cfg.min_keypoints, cfg.min_total_confidence), rng=rng,
        )  # fmt: skip
        ghosts = self._ghosts(camera_position_m, rotation, depth_m, exposure)
        out = [d for d in (found, ghosts) if d.shape[0]]
        spurious = 0
        if cfg.spurious_rate > 0.0 and rng.random() < cfg.spurious_rate:
            fake = self._spurious(clutter, depth_m)
            if fake is not None:
                out.append(fake[None])
                spurious = 1
        self.last_errors = {
            "swaps": int((swapped > 0).sum()),
            "merges": merges,
            "splits": splits,
            "false": ghosts.shape[0],
            "spurious": spurious,
        }
        if not out:
            return np.zeros((0, N_KEYPOINTS, 3), dtype=np.float32)
        arr = np.concatenate(out, axis=0).astype(np.float32)
        seen = arr[:, :, 2] > 0
        mean_u = np.where(seen, arr[:, :, 0], 0.0).sum(axis=1) / np.maximum(seen.sum(axis=1), 1)
        return arr[np.argsort(mean_u, kind="stable")]

    def _ghosts(
        self, cam: np.ndarray, rotation: np.ndarray, depth_m: np.ndarray, exposure: float
    ) -> np.ndarray:
        """False people on the anchors that fire this frame (a two-state chain each)."""
        n = len(self.anchors)
        if n == 0:
            return np.zeros((0, N_KEYPOINTS, 3))
        rng = self._rng
        start = self._anchor_start()
        self._anchor_on = rng.random(n) < np.where(self._anchor_on, PERSISTENCE, start)
        on = np.flatnonzero(self._anchor_on)
        if on.size == 0:
            return np.zeros((0, N_KEYPOINTS, 3))
        lo, hi = CONFIDENCE_FACTOR
        subs = [replace(self._anchor_subjects[i], factor=float(rng.uniform(lo, hi))) for i in on]
        allowed = np.zeros((on.size, N_KEYPOINTS), dtype=bool)
        for row, i in enumerate(on.tolist()):
            idx = self.anchors[i].keypoints
            size = int(rng.integers(min(4, idx.size), idx.size + 1))
            allowed[row, rng.choice(idx, size=size, replace=False)] = True
        det, _, _ = self._subjects(subs, cam, rotation, depth_m, 0.0, exposure, allowed)
        return det

    def _anchor_start(self) -> np.ndarray:
        """Per anchor, the chance that an idle one fires (cached per configuration)."""
        cfg = self.config
        cached = self._start_cache
        if cached is not None and cached[0] is cfg and cached[1].shape[0] == len(self.anchors):
            return cached[1]
        override = dict(cfg.false_positive_rates)
        rate = np.array([override.get(a.kind, a.rate) for a in self.anchors])
        start = rate * (1.0 - PERSISTENCE) / np.maximum(1.0 - rate, 1e-9)
        self._start_cache = (cfg, start)
        return start

    def _subjects(
        self,
        subjects: list[Subject],
        cam: np.ndarray,
        rotation: np.ndarray,
        depth_m: np.ndarray,
        t_s: float,
        exposure: float,
        allowed: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Detections (D, 18, 3) of the subjects that are detected, all at once, with their
        median optical depth (D,) and how far their face turns from the camera (D,) [deg].
        ``allowed`` (S, 18) bool: only these keypoints may be reported."""
        cfg, k, rng = self.config, self.k, self._rng
        empty = (np.zeros((0, N_KEYPOINTS, 3)), np.zeros(0), np.zeros(0))
        n = len(subjects)
        if n == 0:
            return empty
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
                return empty
            keep = np.flatnonzero(in_view)
            subjects = [subjects[i] for i in keep]
            n = len(subjects)
            rel, pc, z, zs, u, v = rel[keep], pc[keep], z[keep], zs[keep], u[keep], v[keep]
            if allowed is not None:
                allowed = allowed[keep]
        normals = np.stack([s.normals for s in subjects])
        height = np.array([s.height_m for s in subjects])
        factor = np.array([s.factor * s.light for s in subjects])
        z_med = np.maximum(np.sort(zs, axis=1)[:, N_KEYPOINTS // 2], 1e-3)  # (upper) median
        size_px = k.fy_px * height / z_med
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
        guess = hidden & (rng.random(hidden.shape) < cfg.occluded_guess) if hidden.any() else hidden
        occ = np.where(hidden, cfg.occluded_factor, 1.0)
        border = border_factor(u, v, w, h, cfg.border_margin_frac * w, cfg.border_floor)
        blur_px = self._motion_blur_px(subjects, u, v, t_s, exposure)
        jitter = 1.0 + cfg.jitter * rng.standard_normal((n, N_KEYPOINTS))
        conf = (cfg.base_confidence * factor * size)[:, None] * side * occ * jitter
        conf *= border * blur_factor(blur_px, cfg.blur_reference_px)
        if guess.any():
            lo, hi = cfg.occluded_guess_confidence
            guessed = rng.uniform(lo, hi, size=guess.shape) * np.minimum(factor, 1.0)[:, None]
            conf = np.where(guess, np.maximum(conf, guessed), conf)
        if allowed is not None:
            conf = np.where(allowed, conf, 0.0)
        conf = np.where(inside, np.clip(conf, 0.0, 1.0), 0.0)
        seen = conf >= cfg.min_confidence
        total = np.where(seen, conf, 0.0).sum(axis=1)
        detected = (
            (seen.sum(axis=1) >= cfg.min_keypoints)
            & (total >= cfg.min_total_confidence)
            & (size_px >= cfg.min_size_px)
        )
        sigma = cfg.noise_px * (size_px / 100.0)[:, None] * (1.5 - conf)
        sigma = np.where(guess, sigma * cfg.occluded_guess_noise, sigma) + 0.3 * blur_px
        noise = rng.standard_normal((n, N_KEYPOINTS, 2)) * sigma[:, :, None]
        det = np.zeros((n, N_KEYPOINTS, 3))
        det[:, :, 0] = np.where(seen, np.clip(u + noise[:, :, 0], 0.0, w - 1.0), 0.0)
        det[:, :, 1] = np.where(seen, np.clip(v + noise[:, :, 1], 0.0, h - 1.0), 0.0)
        det[:, :, 2] = np.where(seen, conf, 0.0)
        view_deg = np.degrees(np.arccos(np.clip(cosang[:, NOSE], -1.0, 1.0)))
        return det[detected], z_med[detected], view_deg[detected]

    def _motion_blur_px(
        self, subjects: list[Subject], u: np.ndarray, v: np.ndarray, t_s: float, exposure: float
    ) -> np.ndarray:
        """Motion blur [px] of every keypoint (S, 18): its image speed since the subject's
        last frame (camera and person motion alike) times the exposure."""
        out = np.zeros_like(u)
        rows, prev_u, prev_v, scale = [], [], [], []
        for i, s in enumerate(subjects):
            if not s.key:
                continue
            last = self._last.get(s.key)
            self._last[s.key] = (t_s, u[i], v[i])
            if last is not None and 0.0 < t_s - last[0] <= 0.25:
                rows.append(i)
                prev_u.append(last[1])
                prev_v.append(last[2])
                scale.append(exposure / (t_s - last[0]))
        if rows:
            r = np.array(rows)
            du, dv = u[r] - np.array(prev_u), v[r] - np.array(prev_v)
            out[r] = np.sqrt(du * du + dv * dv) * np.array(scale)[:, None]
        return out

    def _spurious(self, clutter: np.ndarray, depth_m: np.ndarray) -> np.ndarray | None:
        """A partial skeleton (a limb chain or a head and shoulders) on a random clutter pixel,
        as large as a person at that depth would be."""
        rng, cfg, k = self._rng, self.config, self.k
        h, w = clutter.shape
        for _ in range(4):  # a few tries to land on clutter
            u0, v0 = int(rng.integers(w)), int(rng.integers(h))
            if clutter[v0, u0]:
                break
        else:
            return None
        chain = _SPURIOUS_CHAINS[int(rng.integers(len(_SPURIOUS_CHAINS)))]
        z = float(min(max(depth_m[v0, u0], 0.5), 8.0))
        scale = k.fy_px * float(rng.uniform(0.8, 1.8)) / z  # px per unit figure height
        fig = FIGURE_KEYPOINTS[list(chain)]
        ang = float(rng.normal(0.0, 0.4))
        ca, sa = math.cos(ang), math.sin(ang)
        ds, dz = fig[:, 0] - fig[:, 0].mean(), fig[:, 1] - fig[:, 1].mean()
        det = np.zeros((N_KEYPOINTS, 3))
        idx = np.array(chain)
        det[idx, 0] = np.clip(u0 + scale * (ca * ds + sa * dz), 0.0, w - 1.0)
        det[idx, 1] = np.clip(v0 - scale * (-sa * ds + ca * dz), 0.0, h - 1.0)
        lo, hi = cfg.spurious_confidence
        det[idx, 2] = rng.uniform(lo, hi, size=idx.size)
        return det


_SPURIOUS_CHAINS: tuple[tuple[int, ...], ...] = (
    (NECK, R_SH, R_EL, R_WR),
    (NECK, L_SH, L_EL, L_WR),
    (R_HIP, R_KNEE, R_ANK),
    (L_HIP, L_KNEE, L_ANK),
    (NOSE, NECK, R_SH, L_SH),
    (NECK, R_SH, L_SH, R_HIP, L_HIP),
    (NOSE, R_EYE, L_EYE, R_EAR, L_EAR, NECK),
)
"""Partial skeletons a network finds in clutter: a limb, head and shoulders, a torso."""
