"""The simulated RGB-D camera on the pan/tilt head, with an OpenPose-like keypoint detector.

Each capture renders the world (:mod:`.render`), adds the sensor's faults and runs the pose
detector model (:mod:`.keypoints`) against the noise-free depth buffer:

- **Pose**: optical centre ``height_m`` above the floor at zero tilt, on the head's tilt axis
  (:data:`~sim_adapters.sim.head.HEAD_HEIGHT_M`) offset upward, so it moves as the head
  tilts; pan turns about the robot's centre. ``camera_pose`` maps the optical frame
  (x right, y down, z forward) to the map.
- **Depth** [m]: optical z with Gaussian noise of standard deviation
  ``depth_noise_per_m * z^2`` (structured light; 6 mm at 2 m, 24 mm at 4 m), times
  ``1 + (brightness - 1)`` in rooms brighter than normal (sunlight washes out the pattern);
  ``nan`` outside ``[depth_min_m, depth_max_m]``, for ``depth_edge_holes_px`` around depth
  discontinuities (wider on the right side, the projector's shadow) and at random
  (``depth_hole_fraction``).
- **RGB**: lit render plus Gaussian noise (``rgb_noise`` levels, more in the dark).

Noise comes from pools drawn once from the camera's seed and read at a random offset each
frame, which costs nothing per frame and is as random as a perception algorithm can tell.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import cv2
import numpy as np

from executive.port import CameraFrame, CameraIntrinsics, Pose3D
from sim_adapters.sim.body import Body, BodyParams, CapsuleArrays, capsule_arrays_and_keypoints
from sim_adapters.sim.doors import DoorState
from sim_adapters.sim.head import HEAD_HEIGHT_M
from sim_adapters.sim.scenario.schema import ArenaSpec, CameraSpec
from sim_adapters.sim.sensors.face_codes import FaceCoder
from sim_adapters.sim.sensors.faces import (
    LONG_HAIR_CAPSULES,
    FacePainter,
    FaceStyle,
    Head,
    face_style,
    head_frame,
    long_hair_capsules,
)
from sim_adapters.sim.sensors.false_positives import anchors
from sim_adapters.sim.sensors.keypoint_errors import exposure_s
from sim_adapters.sim.sensors.keypoints import (
    NECK,
    NOSE,
    KeypointConfig,
    KeypointDetector,
    Subject,
    body_normals,
)
from sim_adapters.sim.sensors.lighting import rgb_noise_scale
from sim_adapters.sim.sensors.objects import ObjectDetector
from sim_adapters.sim.sensors.optics import angular_rate, blob_pool, lens_blur, motion_blur
from sim_adapters.sim.sensors.render import Capsules, Rendered, Renderer, View, optical_rotation
from sim_adapters.sim.sensors.scene import DARK_ALBEDO

if TYPE_CHECKING:
    from sim_adapters.sim.world import SimWorld

_POOL_FRAMES = 2
"""Noise pools hold this many frames' worth of samples."""
EDGE_JUMP_M = 0.05
EDGE_JUMP_PER_M = 0.04
"""A depth step larger than EDGE_JUMP_M + EDGE_JUMP_PER_M * z between neighbours is an edge."""
_RGB_POOL_MEAN = 128.0
_RGB_POOL_SIGMA = 32.0
"""Colour noise is pooled as uint8 around this mean with this standard deviation."""
_KERNEL_3 = np.ones((3, 3), dtype=np.uint8)
FOLD_DEPTH = {"torso": 0.3, "pelvis": 0.3, "upper": 0.3, "forearm": 0.3, "thigh": 0.3,
              "shin": 0.3, "skirt": 0.3, "shoe": 0.08}  # fmt: skip
"""Depth of the creases per body part (the first word of ``Capsule.part``); others: none."""
SKIN_PARTS = ("head", "neck", "hand_r", "hand_l")
"""Parts in skin colour (skin returns the IR pattern even when dark)."""
BODY_REACH_M = 1.2
"""Bodies whose centre is this far outside the field of view may still show [m]."""


def intrinsics_of(spec: CameraSpec) -> CameraIntrinsics:
    """The camera's intrinsics: given in the spec, or square pixels from its field of view."""
    if spec.fx_px is not None:
        assert spec.fy_px is not None and spec.cx_px is not None and spec.cy_px is not None
        return CameraIntrinsics(
            spec.width_px, spec.height_px, spec.fx_px, spec.fy_px, spec.cx_px, spec.cy_px
        )
    return CameraIntrinsics.from_fov(spec.width_px, spec.height_px, math.radians(spec.hfov_deg))


def camera_view(
    x_m: float,
    y_m: float,
    theta_rad: float,
    pan_rad: float,
    tilt_rad: float,
    height_m: float,
    pivot_m: float = HEAD_HEIGHT_M,
) -> View:
    """Where the camera is for a robot pose and head angles (pan left, tilt up positive)."""
    yaw = theta_rad + pan_rad
    offset = height_m - pivot_m  # optical centre above the tilt axis at zero tilt
    ct, st = math.cos(tilt_rad), math.sin(tilt_rad)
    cy, sy = math.cos(yaw), math.sin(yaw)
    back = -offset * st
    pos = np.array([x_m + back * cy, y_m + back * sy, pivot_m + offset * ct])
    return View(pos, optical_rotation(yaw, tilt_rad), yaw, tilt_rad)


def pose_of(view: View) -> Pose3D:
    rot = tuple(tuple(float(v) for v in row) for row in view.rotation)
    pos = view.position_m
    return Pose3D((float(pos[0]), float(pos[1]), float(pos[2])), rot)


class CameraSensor:
    """An RGB-D camera with a pose detector, captured by the world's sensor schedule."""

    def __init__(
        self,
        spec: CameraSpec,
        arena: ArenaSpec,
        doors: Mapping[str, DoorState],
        seed: np.random.SeedSequence,
    ) -> None:
        self.spec = spec
        self.period_s = 1.0 / spec.rate_hz
        self.intrinsics = k = intrinsics_of(spec)
        self.renderer = Renderer(
            arena,
            {name: d.segment() for name, d in doors.items()},
            k,
            white_balance=spec.white_balance,
            auto_exposure=spec.auto_exposure,
        )
        self._rng = rng = np.random.default_rng(seed)
        n = k.width_px * k.height_px
        self._n = n
        self._depth_pool = rng.standard_normal(n * _POOL_FRAMES, dtype=np.float32)
        rgb = _RGB_POOL_MEAN + _RGB_POOL_SIGMA * rng.standard_normal(3 * n * _POOL_FRAMES)
        self._rgb_pool = np.clip(rgb, 0.0, 255.0).astype(np.uint8)
        holes = rng.random(n * _POOL_FRAMES) < spec.depth_hole_fraction
        self._hole_pool = holes.astype(np.uint8) * np.uint8(255)
        self._blob_pool = blob_pool(rng, k.height_px, k.width_px, _POOL_FRAMES)
        self._last_turn: tuple[float, float, float] | None = None
        self.detector = KeypointDetector(
            k,
            KeypointConfig(
                base_confidence=spec.keypoint_confidence,
                min_confidence=spec.keypoint_min_confidence,
                noise_px=spec.keypoint_noise_px,
                spurious_rate=spec.spurious_rate,
            ),
            rng,
            anchors(arena),
        )
        # Holes around depth edges: the 3x3 gradient marks one pixel each side; wider ones
        # grow, more to the right (the IR projector sits beside the camera: its shadow).
        e = spec.depth_edge_holes_px - 1
        self._edge_kernel = np.ones((2 * e + 1, 3 * e + 1), dtype=np.uint8) if e > 0 else None
        self._edge_anchor = (2 * e, e)
        self._picture_subjects = self.renderer.display_subjects(self.detector.config.picture_factor)
        self.faces = FacePainter(k)
        self.face_coder = FaceCoder(k, np.random.default_rng(seed.spawn(1)[0]))
        self.object_detector = ObjectDetector(arena, k, np.random.default_rng(seed.spawn(1)[0]))
        self._looks: dict[str, _Look] = {}

    # ------------------------------------------------------------------ capture
    def capture(self, world: SimWorld, t_s: float) -> CameraFrame:
        """A frame of the world as it is now (the sensor-schedule entry point)."""
        x, y, th = world.robot_xyth()
        head = world.head
        view = camera_view(x, y, th, head.pan_rad, head.tilt_rad, self.spec.height_m)
        return self.frame(view, world.bodies(), world.closed_doors(), t_s)

    def frame(
        self, view: View, bodies: Sequence[Body], closed_doors: Sequence[str], t_s: float
    ) -> CameraFrame:
        """A frame from ``view`` of ``bodies`` with the named doors closed, stamped ``t_s``."""
        seen = self._maybe_in_view(view, bodies)
        capsules, subjects, heads = self._people(seen)
        rendered = self.renderer.render(view, closed_doors, capsules)
        self.faces.paint(rendered.rgb, rendered.depth_m, heads, view.position_m, view.rotation)
        face_boxes, face_codes = self.face_coder.observe(
            [b.id for b in seen], heads, view.position_m, view.rotation, rendered.depth_m
        )
        subjects += self._picture_subjects
        clutter = ~rendered.person & np.isfinite(rendered.depth_m)
        brightness = self.renderer.brightness_at(
            float(view.position_m[0]), float(view.position_m[1])
        )
        keypoints = self.detector.detect(
            subjects, view.position_m, view.rotation, rendered.depth_m, clutter, t_s, brightness
        )
        rgb = self._rgb(rendered, brightness, view, t_s)
        depth = self._depth(rendered, brightness)
        objects = self.object_detector.detect(view, rendered.depth_m)
        return CameraFrame(t_s, pose_of(view), self.intrinsics, rgb, depth, keypoints,
                           face_boxes_px=face_boxes, face_encodings=face_codes,
                           objects=objects)  # fmt: skip

    def _maybe_in_view(self, view: View, bodies: Sequence[Body]) -> list[Body]:
        """The bodies that may show in ``view``: within the horizontal field of view (widened
        with the tilt) plus :data:`BODY_REACH_M`."""
        half = math.atan2(self.intrinsics.width_px / 2.0, self.intrinsics.fx_px) / math.cos(
            min(abs(view.tilt_rad), 1.2)
        )
        slope = math.tan(min(half, 1.5))
        cx, cy = float(view.position_m[0]), float(view.position_m[1])
        c, s = math.cos(view.yaw_rad), math.sin(view.yaw_rad)
        out = []
        for body in bodies:
            dx, dy = body.state.x_m - cx, body.state.y_m - cy
            fwd = dx * c + dy * s
            lat = -dx * s + dy * c
            if fwd >= -BODY_REACH_M and abs(lat) <= fwd * slope + BODY_REACH_M:
                out.append(body)
        return out

    def _people(self, bodies: Sequence[Body]) -> tuple[Capsules, list[Subject], list[Head]]:
        """Bodies as lit capsules for the renderer, as subjects for the pose detector and
        their heads for the face painter."""
        if not bodies:
            return Capsules.empty(), [], []
        a_rows: list[np.ndarray] = []
        b_rows: list[np.ndarray] = []
        r_rows: list[np.ndarray] = []
        rgb_rows: list[np.ndarray] = []
        subjects: list[Subject] = []
        heads: list[Head] = []
        folds: list[np.ndarray] = []
        phases: list[np.ndarray] = []
        absorbs: list[np.ndarray] = []
        for body in bodies:
            st, pr = body.state, body.params
            gain, light = self.renderer.light_at(st.x_m, st.y_m)
            caps, kp = capsule_arrays_and_keypoints(body)
            normals = body_normals(kp, st.theta_rad)
            look = self._looks.get(body.id)
            n_caps = caps.radius_m.shape[0]
            stale = look is None or look.n_caps != n_caps
            if stale or not (look.params is pr or look.params == pr):  # type: ignore[union-attr]
                look = self._looks[body.id] = _look(body, caps)
            centre = caps.a_m[look.head]
            radius = float(caps.radius_m[look.head])
            forward, up = head_frame(centre, kp[NECK], normals[NOSE])
            a_rows.append(caps.a_m)
            b_rows.append(caps.b_m)
            r_rows.append(caps.radius_m)
            rgb_rows.append(caps.rgb * gain)
            if look.style.hair_style == "long":
                hair = long_hair_capsules(centre, radius, forward, up)
                a_rows.append(hair[:, 0:3])
                b_rows.append(hair[:, 3:6])
                r_rows.append(hair[:, 6])
                rgb_rows.append(np.tile(np.asarray(pr.hair_rgb, dtype=np.float64) * gain,
                                        (len(hair), 1)))  # fmt: skip
            folds.append(look.folds)
            phases.append(look.phases)
            absorbs.append(look.absorbs)
            heads.append(
                Head(centre, radius, forward, up, pr.skin_rgb, pr.hair_rgb, look.style, gain)
            )
            subjects.append(Subject(kp, normals, pr.height_m, light, key=body.id))
        rgb = np.concatenate(rgb_rows).astype(np.float32)
        caps_out = Capsules(np.concatenate(a_rows), np.concatenate(b_rows),
                            np.concatenate(r_rows), rgb, np.concatenate(folds),
                            np.concatenate(phases), np.concatenate(absorbs))  # fmt: skip
        return caps_out, subjects, heads

    # ------------------------------------------------------------------ sensor faults
    def _pool(self, pool: np.ndarray, size: int) -> np.ndarray:
        start = int(self._rng.integers(0, pool.shape[0] - size + 1))
        return pool[start : start + size]

    def _rgb(self, rendered: Rendered, brightness: float, view: View, t_s: float) -> np.ndarray:
        """Lens blur, motion blur while the camera turns, then sensor noise."""
        rgb = lens_blur(rendered.rgb)
        yaw_rate, tilt_rate = angular_rate(self._last_turn, view.yaw_rad, view.tilt_rad, t_s)
        self._last_turn = (t_s, view.yaw_rad, view.tilt_rad)
        if yaw_rate or tilt_rate:
            cfg = self.detector.config
            exposure = exposure_s(brightness, cfg.exposure_s, cfg.max_exposure_s)
            k = self.intrinsics
            rgb = motion_blur(rgb, abs(yaw_rate) * k.fx_px * exposure,
                              abs(tilt_rate) * k.fy_px * exposure)  # fmt: skip
        sigma = self.spec.rgb_noise * rgb_noise_scale(brightness)
        if sigma <= 0.0:
            return rgb
        h, w = rendered.depth_m.shape
        noise = self._pool(self._rgb_pool, 3 * self._n).reshape(h, w, 3)
        gain = sigma / _RGB_POOL_SIGMA
        return cv2.addWeighted(rgb, 1.0, noise, gain, -_RGB_POOL_MEAN * gain)

    def _depth(self, rendered: Rendered, brightness: float) -> np.ndarray:
        spec = self.spec
        true = rendered.depth_m
        h, w = true.shape
        k_noise = spec.depth_noise_per_m * (1.0 + max(0.0, brightness - 1.0))
        out = true * true
        out *= self._pool(self._depth_pool, self._n).reshape(h, w)
        out *= k_noise
        out += true
        valid = cv2.inRange(true, spec.depth_min_m, spec.depth_max_m)  # 255: a reading
        if spec.depth_edge_holes_px > 0:
            grad = cv2.morphologyEx(true, cv2.MORPH_GRADIENT, _KERNEL_3)
            cv2.scaleAdd(true, -EDGE_JUMP_PER_M, grad, dst=grad)  # jump - k z > c: an edge
            edge = cv2.compare(grad, EDGE_JUMP_M, cv2.CMP_GT)
            if self._edge_kernel is not None:
                edge = cv2.dilate(edge, self._edge_kernel, anchor=self._edge_anchor)
            cv2.subtract(valid, edge, dst=valid)
        if spec.depth_hole_fraction > 0:
            cv2.subtract(valid, self._pool(self._hole_pool, self._n).reshape(h, w), dst=valid)
        # Black and shiny surfaces: blobs without a reading.
        blobs = cv2.bitwise_and(
            rendered.absorbs, self._pool(self._blob_pool, self._n).reshape(h, w)
        )
        cv2.subtract(valid, blobs, dst=valid)
        np.copyto(out, np.float32(np.nan), where=valid == 0)
        return out


@dataclass(frozen=True, slots=True)
class _Look:
    """What stays the same about how a person looks (cached per person): the face, the
    head's row in the capsule list, and per capsule row (long hair last) the cloth's crease
    depth, the creases' phase and whether the material is black to the depth sensor."""

    params: BodyParams
    n_caps: int
    style: FaceStyle
    head: int
    folds: np.ndarray
    phases: np.ndarray
    absorbs: np.ndarray


def _look(body: Body, caps: CapsuleArrays) -> _Look:
    pr = body.params
    style = face_style(body.id, pr.glasses)
    if pr.hair_rgb == pr.skin_rgb and style.hair_style != "short":  # bald
        style = replace(style, hair_style="short")
    skin = ([p in SKIN_PARTS for p in caps.parts] if caps.skin is None
            else (caps.skin | np.isin(caps.parts, SKIN_PARTS)).tolist())  # fmt: skip
    folds = [0.0 if bare else FOLD_DEPTH.get(part.split("_")[0], 0.0)
             for part, bare in zip(caps.parts, skin, strict=True)]  # fmt: skip
    brightest = caps.rgb.max(axis=1).tolist()
    absorbs = [not bare and m < DARK_ALBEDO for bare, m in zip(skin, brightest, strict=True)]
    if style.hair_style == "long":
        folds += [0.0] * LONG_HAIR_CAPSULES
        absorbs += [max(pr.hair_rgb) < DARK_ALBEDO] * LONG_HAIR_CAPSULES
    phases = [(zlib.crc32(f"{body.id}/{j}".encode()) % 6283) / 1000.0 for j in range(len(folds))]
    head = caps.parts.index("head")
    return _Look(pr, len(caps.parts), style, head, np.array(folds), np.array(phases),
                 np.array(absorbs, dtype=bool))  # fmt: skip
