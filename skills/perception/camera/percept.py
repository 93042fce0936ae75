"""The per-frame people pipeline: one :class:`PersonPercept` per person in a camera frame.

For each detection of a :class:`~executive.port.CameraFrame`: seed 001's certainty filter
(keeping the ``max_people`` best), 3D body parts and centre from depth, the flat-"person"
test, position (RGB-D centre, else seed 000's 2D-only estimate), orientation (the 3D shoulder
line with depth, else seed 000's continuous estimate; and seed 001's four-way class, all in
the map frame), body and
hand posture, the shirt and trouser colours under a per-frame colour-constancy
correction, and (``PerceptionConfig.garments``) the clothing type (sleeve length, trousers /
shorts / skirt: :mod:`skills.perception.clothing`; the colour of shorts or a skirt is then
named from the thighs).
Nothing here is tracked over time: re-identification, waving
(:class:`~skills.perception.camera.hand_posture.WaveDetector`) and fusion belong to whoever keeps
people across frames.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import cv2
import numpy as np

from executive.port import CameraFrame
from skills.perception.camera.body3d import Body3D, body_parts_3d, keypoint_depths
from skills.perception.camera.candidates import MIN_CERTAINTY, certainty, select_candidates
from skills.perception.camera.flat_filter import FlatFilter
from skills.perception.camera.hand_posture import HandPosture, hand_posture
from skills.perception.camera.orientation import (
    FourWay,
    continuous_relative_rad,
    four_way,
    heading_in_map,
    line_of_sight_rad,
    shoulder_heading_rad,
)
from skills.perception.camera.position2d import (
    LimbCalibration,
    Position2D,
    position_2d,
    shipped_calibration,
)
from skills.perception.camera.posture import BodyPosture, body_posture
from skills.perception.clothing.clothing_type import NOT_SEEN, ClothingType, clothing_type
from skills.perception.colour.clothing_colour import region_colour
from skills.perception.colour.clothing_regions import clothing_regions
from skills.perception.colour.colour_constancy import corrected, correction_gain, unsaturated
from skills.perception.colour.colour_names import ColourName
from skills.perception.faces.encoder import Face, FaceEncoder
from skills.perception.faces.frame_faces import faces_for_detections
from world_model.geometry import Pose2D
from world_model.people import Clothing, PersonObservation, Posture


@dataclass(frozen=True, slots=True)
class PerceptionConfig:
    """What the per-frame pipeline keeps and how (see each module for the algorithms)."""

    min_certainty: float = MIN_CERTAINTY
    max_people: int | None = 8
    flat_filter: FlatFilter = field(default_factory=FlatFilter)
    keep_flat: bool = False
    """Return flat candidates (pictures, TVs) too, marked ``flat`` (default: drop them)."""
    colours: bool = True
    face_encoder: FaceEncoder | None = None
    """Run on the image when the camera port delivers no faces (None: no faces then)."""
    garments: bool = False
    """Tell sleeve length and bottom type (about 1 CPU ms per person: off for the every-frame
    tracking, on where a description is gathered, as :class:`DescribeGuest` does)."""


@dataclass(frozen=True, slots=True, eq=False)
class PersonPercept:
    """Everything one frame says about one detected person (map frame, SI units).

    ``position_xy_m`` is the RGB-D body centre on the floor when depth gave one, else the
    2D-only estimate (``position_source`` says which); ``heading_rad`` is the heading from
    the 3D shoulder line when depth gives both shoulders (``heading_source`` "rgbd"), else
    seed 000's continuous orientation ("seed_000"); ``four_way`` is seed 001's class
    (``four_way_heading_rad`` its heading), all in the map frame; colours are ``None`` when
    the region was not seen.
    """

    keypoints: np.ndarray
    certainty: float
    box_px: tuple[float, float, float, float]
    body: Body3D | None
    flat: bool
    position_xy_m: tuple[float, float] | None
    position_source: str
    position_2d: Position2D | None
    range_m: float
    heading_rad: float | None
    heading_source: str
    four_way: FourWay
    four_way_heading_rad: float | None
    posture: BodyPosture
    hand: HandPosture
    upper_colour: ColourName | None
    lower_colour: ColourName | None
    face: Face | None = None
    """The face found in this detection's head box, with its encoding (None: none)."""
    garments: ClothingType = NOT_SEEN
    """Sleeve length and bottom type (:mod:`skills.perception.clothing`; unknown without
    colours). One frame's guess: not put into :meth:`observation` (the tracker would keep
    any one frame's mistake); :class:`~skills.people.describe_guest.DescribeGuest` fuses
    several frames' and writes the result into the people model."""

    def observation(self, source: str = "camera") -> PersonObservation | None:
        """This percept as a world-model observation (``None`` without a position)."""
        if self.position_xy_m is None:
            return None
        theta = self.heading_rad if self.heading_rad is not None else 0.0
        posture = None if self.posture is BodyPosture.UNKNOWN else Posture(self.posture.value)
        clothing = None
        if self.upper_colour is not None or self.lower_colour is not None:
            clothing = Clothing(
                upper_colour=self.upper_colour.name if self.upper_colour else None,
                lower_colour=self.lower_colour.name if self.lower_colour else None,
            )
        return PersonObservation(
            pose=Pose2D(*self.position_xy_m, theta), posture=posture, clothing=clothing,
            source=source, upper_lab=_lab(self.upper_colour), lower_lab=_lab(self.lower_colour),
            face_embedding=None if self.face is None else self.face.encoding,
        )  # fmt: skip


def _lab(colour: ColourName | None) -> tuple[float, float, float] | None:
    """The CIELAB colour (L* in [0, 100]) of a named colour's HSV, for the tracker."""
    if colour is None:
        return None
    hsv = np.array([[colour.hsv]], dtype=np.float32)
    rgb = np.clip(cv2.cvtColor(hsv, cv2.COLOR_HSV2RGB), 0.0, 1.0)
    lab = cv2.cvtColor(rgb, cv2.COLOR_RGB2Lab)[0, 0]
    return float(lab[0]), float(lab[1]), float(lab[2])


def _box(kp: np.ndarray) -> tuple[float, float, float, float]:
    seen = kp[:, 2] > 0
    u, v = kp[seen, 0], kp[seen, 1]
    return float(u.min()), float(v.min()), float(u.max()), float(v.max())


def perceive_frame(
    frame: CameraFrame,
    config: PerceptionConfig | None = None,
    table: LimbCalibration | None = None,
) -> list[PersonPercept]:
    """The people in one frame, most certain first (flat ones dropped unless ``keep_flat``).

    ``table`` is the 2D-only distance calibration (default: the shipped one). A frame whose
    images are empty or mis-shaped is a ValueError naming the problem.
    """
    cfg = config or PerceptionConfig()
    kps = np.asarray(frame.keypoints, dtype=np.float64)
    h, w = frame.intrinsics.height_px, frame.intrinsics.width_px
    if frame.rgb.shape != (h, w, 3) or frame.depth_m.shape != (h, w):
        raise ValueError(
            f"camera frame: rgb {frame.rgb.shape} and depth {frame.depth_m.shape} do not match "
            f"the intrinsics' {w}x{h} image"
        )
    if kps.ndim != 3 or kps.shape[1:] != (18, 3):
        raise ValueError(f"camera frame: keypoints must be (P, 18, 3), got {kps.shape}")
    if not np.all(np.isfinite(kps)):
        raise ValueError("camera frame: keypoints contain NaN or inf")
    keep = select_candidates(kps, cfg.min_certainty, cfg.max_people)
    if keep.size == 0:
        return []
    table = table if table is not None else shipped_calibration()
    gain = correction_gain(frame.rgb) if cfg.colours else None
    flat_rgb = frame.rgb.reshape(-1, 3)
    cam_xy = (frame.camera_pose.position_m[0], frame.camera_pose.position_m[1])
    faces = faces_for_detections(frame, kps[keep], cfg.face_encoder)
    depths = keypoint_depths(kps[keep], frame.depth_m)  # (P, 18): one read for all
    out = []
    for j, (i, face) in enumerate(zip(keep, faces, strict=True)):
        kp = kps[i]
        body = body_parts_3d(
            kp, frame.depth_m, frame.intrinsics, frame.camera_pose, part_depths_m=depths[j]
        )
        if body.centre_m is None:
            body_or_none = None
            flat = False
        else:
            body_or_none = body
            flat = cfg.flat_filter.is_flat_in(body, kp, frame.depth_m, frame.intrinsics.fx_px)
        if flat and not cfg.keep_flat:
            continue
        pos2d = position_2d(kp, frame.intrinsics, frame.camera_pose, table)
        if body_or_none is not None:
            c = body_or_none.centre_m
            assert c is not None
            xy: tuple[float, float] | None = (float(c[0]), float(c[1]))
            source = "rgbd"
        elif pos2d is not None:
            xy, source = pos2d.xy_m, "2d"
        else:
            xy, source = None, "none"
        if xy is not None:
            los = line_of_sight_rad(cam_xy, xy)
            rng_m = math.hypot(xy[0] - cam_xy[0], xy[1] - cam_xy[1])
        else:
            los, rng_m = None, math.nan
        fw = four_way(kp)
        heading, heading_source = None, "none"
        if body_or_none is not None:
            heading = shoulder_heading_rad(kp, body_or_none.parts_m, cam_xy)
            heading_source = "rgbd" if heading is not None else "none"
        if heading is None and los is not None:
            heading = heading_in_map(continuous_relative_rad(kp), los)
            heading_source = "seed_000"
        upper = lower = None
        garments = NOT_SEEN
        if gain is not None:
            shirt, trousers = clothing_regions(
                kp, (h, w), frame.depth_m, part_depths_m=body.optical_m[:, 2]
            )
            if shirt.size:
                upper = region_colour(corrected(unsaturated(flat_rgb[shirt]), gain))
            if cfg.garments:
                garments = clothing_type(kp, frame.rgb, frame.depth_m, shirt_px=shirt,
                                         part_depths_m=body.optical_m[:, 2], gain=gain)  # fmt: skip
            if garments.lower_type in ("shorts", "skirt") and garments.thighs.size:
                trousers = garments.thighs  # the shins are skin: name the cloth over the thighs
            if trousers.size:
                lower = region_colour(
                    corrected(unsaturated(flat_rgb[trousers]), gain), unlike=upper
                )
        out.append(
            PersonPercept(
                keypoints=kp,
                certainty=float(certainty(kp)),
                box_px=_box(kp),
                body=body_or_none,
                flat=flat,
                position_xy_m=xy,
                position_source=source,
                position_2d=pos2d,
                range_m=rng_m,
                heading_rad=heading,
                heading_source=heading_source,
                four_way=fw,
                four_way_heading_rad=None if los is None else heading_in_map(fw.relative_rad, los),
                posture=body_posture(
                    kp,
                    frame.intrinsics,
                    frame.camera_pose,
                    parts_m=None if body_or_none is None else body_or_none.parts_m,
                ),  # fmt: skip
                hand=hand_posture(kp),
                upper_colour=upper,
                lower_colour=lower,
                face=face,
                garments=garments,
            )
        )
    return out
