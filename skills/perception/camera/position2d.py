"""A person's position from the 2D image alone (seed 000, "People Pose", eqs. 4-5).

Calibration (recorded once per camera, :func:`load_calibration`): an average-size person,
standing straight and facing the camera, is recorded at every metre; the table holds each
limb's image length [px] at each distance. At run time:

- every limb whose two keypoints are detected is *normalised* by the same limb of the table
  (its length times the distance, which is constant for a pinhole camera), and the
  reference limb is the longest normalised one, ``limb_ref = max(limbs_normalized)``: the limb
  least foreshortened, which the seed assumes lies mostly in the image plane;
- the forward distance ``p_x ~ d(limb_ref)`` is read from that limb's column of the table
  (linear in the inverse length between recorded metres, and beyond them);
- the lateral offset is eq. 5, ``p_y = p_x * sin(H_FOV * (p_neck_x - i_w / 2) / i_w)`` with
  the neck's image column (negated: the map's y points left, image columns grow rightwards).

A table recorded with another focal length is rescaled by the ratio of the focal lengths.
The estimate inherits the seed's stated dependence on people's height: a person taller than
the calibration person is placed nearer than they are.
"""

from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from executive.port import CameraIntrinsics, Pose3D
from skills.perception.camera.coco import L_SHOULDER, LIMBS, NECK, R_SHOULDER

LIMB_MIN_CONFIDENCE = 0.2
"""Both keypoints of a limb must be above this confidence for the limb to count."""
CALIBRATION_RESOURCE = "limb_calibration.json"
"""The shipped table (package data of :mod:`skills.perception.data`)."""


@dataclass(frozen=True, slots=True)
class LimbCalibration:
    """The calibration table: ``limb_px[name][i]`` is the image length [px] of limb ``name``
    at ``distances_m[i]`` (``nan`` where it was not seen), recorded with focal length
    ``focal_px`` of a person ``person_height_m`` tall."""

    focal_px: float
    person_height_m: float
    distances_m: tuple[float, ...]
    limb_px: dict[str, tuple[float, ...]]
    source: str = ""
    _columns: dict[str, tuple[float, np.ndarray, np.ndarray]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )
    """Per limb: mean length x distance, and the (1 / length, distance) rows sorted by
    1 / length; derived once from the table."""

    def __post_init__(self) -> None:
        if not (self.focal_px > 0 and self.person_height_m > 0):
            raise ValueError("calibration: focal_px and person_height_m must be > 0")
        d = np.asarray(self.distances_m, dtype=float)
        if d.size < 2 or not np.all(np.diff(d) > 0) or d[0] <= 0:
            raise ValueError("calibration: distances_m must be >= 2 increasing positive values")
        for name, col in self.limb_px.items():
            if name not in LIMBS:
                raise ValueError(f"calibration: unknown limb {name!r}")
            if len(col) != d.size:
                raise ValueError(
                    f"calibration: limb {name!r} has {len(col)} values, expected {d.size}"
                )
            arr = np.asarray(col, dtype=float)
            ok = np.isfinite(arr) & (arr > 0)
            inv, dist = 1.0 / arr[ok], d[ok]
            order = np.argsort(inv)
            prod = arr[ok] * dist
            ref = float(prod.mean()) if prod.size else float("nan")
            self._columns[name] = (ref, inv[order], dist[order])

    def length_times_distance(self, limb: str) -> float:
        """The limb's mean ``length * distance`` [px m] over the table (``nan`` if unseen)."""
        col = self._columns.get(limb)
        return col[0] if col is not None else float("nan")

    def distance_m(self, limb: str, length_px: float) -> float:
        """Forward distance [m] at which the calibration person's ``limb`` is ``length_px``
        long: linear in ``1 / length`` between the recorded metres and beyond them."""
        _, inv, d = self._columns[limb]
        if d.size == 0 or not length_px > 0:
            return float("nan")
        x = 1.0 / length_px
        if d.size == 1:
            return float(d[0] * x / inv[0])
        if x <= inv[0]:
            i = 0
        elif x >= inv[-1]:
            i = inv.size - 2
        else:
            return float(np.interp(x, inv, d))
        slope = (d[i + 1] - d[i]) / (inv[i + 1] - inv[i])
        return float(d[i] + slope * (x - inv[i]))

    def to_dict(self) -> dict[str, object]:
        return {
            "focal_px": self.focal_px,
            "person_height_m": self.person_height_m,
            "distances_m": list(self.distances_m),
            "limb_px": {
                k: [None if math.isnan(v) else round(v, 2) for v in col]
                for k, col in self.limb_px.items()
            },  # fmt: skip
            "source": self.source,
        }

    @staticmethod
    def from_dict(data: dict[str, object], what: str = "calibration") -> LimbCalibration:
        try:
            limbs = data["limb_px"]
            assert isinstance(limbs, dict)
            return LimbCalibration(
                focal_px=float(data["focal_px"]),  # type: ignore[arg-type]
                person_height_m=float(data["person_height_m"]),  # type: ignore[arg-type]
                distances_m=tuple(float(v) for v in data["distances_m"]),  # type: ignore[attr-defined]
                limb_px={
                    str(k): tuple(math.nan if v is None else float(v) for v in col)
                    for k, col in limbs.items()
                },  # fmt: skip
                source=str(data.get("source", "")),
            )
        except (KeyError, TypeError, ValueError, AssertionError, AttributeError) as exc:
            raise ValueError(f"{what}: not a limb calibration table ({exc})") from None


def load_calibration(path: Path | None = None) -> LimbCalibration:
    """The table at ``path``, or the shipped one (recorded by ``athome calibrate-distance``).
    A missing or malformed file is a ValueError naming it."""
    if path is None:
        text = resources.files("skills.perception.data").joinpath(CALIBRATION_RESOURCE).read_text()
        return LimbCalibration.from_dict(json.loads(text), CALIBRATION_RESOURCE)
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: cannot read the calibration table ({exc})") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: not a limb calibration table (not a JSON object)")
    return LimbCalibration.from_dict(data, str(path))


@functools.cache
def shipped_calibration() -> LimbCalibration:
    """The shipped table (read once; the table is immutable)."""
    return load_calibration()


def limb_lengths_px(
    keypoints: np.ndarray, min_confidence: float = LIMB_MIN_CONFIDENCE
) -> dict[str, float]:
    """Image length [px] of every limb of one detection ``(18, 3)`` whose two keypoints are
    detected above ``min_confidence``."""
    out = {}
    for name, (a, b) in LIMBS.items():
        if keypoints[a, 2] > min_confidence and keypoints[b, 2] > min_confidence:
            out[name] = float(math.hypot(*(keypoints[a, :2] - keypoints[b, :2])))
    return out


@dataclass(frozen=True, slots=True)
class Position2D:
    """The 2D-only estimate: forward distance and lateral offset in the camera's heading
    frame [m] (y left), the map position [m] and the reference limb used."""

    forward_m: float
    lateral_m: float
    xy_m: tuple[float, float]
    reference_limb: str


def neck_column_px(keypoints: np.ndarray) -> float | None:
    """The neck's image column, else the shoulders' mean, else ``None``."""
    if keypoints[NECK, 2] > 0:
        return float(keypoints[NECK, 0])
    sh = [i for i in (R_SHOULDER, L_SHOULDER) if keypoints[i, 2] > 0]
    return float(np.mean(keypoints[sh, 0])) if sh else None


def camera_yaw_rad(camera_pose: Pose3D) -> float:
    """The map heading of the camera's optical axis (its horizontal part) [rad]."""
    axis = np.asarray(camera_pose.rotation, dtype=float)[:, 2]
    return math.atan2(float(axis[1]), float(axis[0]))


def position_2d(
    keypoints: np.ndarray,
    intrinsics: CameraIntrinsics,
    camera_pose: Pose3D,
    table: LimbCalibration,
) -> Position2D | None:
    """Seed 000's 2D-only position of one detection, ``None`` without a limb or neck."""
    lengths = limb_lengths_px(keypoints)
    column = neck_column_px(keypoints)
    scale = table.focal_px / intrinsics.fx_px  # to the table's focal length
    best, best_norm = None, -1.0
    for name, length in lengths.items():
        ref = table.length_times_distance(name)
        if math.isfinite(ref) and length * scale / ref > best_norm:
            best, best_norm = name, length * scale / ref
    if best is None or column is None:
        return None
    forward = table.distance_m(best, lengths[best] * scale)
    w = intrinsics.width_px
    hfov = 2.0 * math.atan2(w / 2.0, intrinsics.fx_px)
    lateral = -forward * math.sin(hfov * (column - w / 2.0) / w)
    yaw = camera_yaw_rad(camera_pose)
    c, s = math.cos(yaw), math.sin(yaw)
    x0, y0 = camera_pose.position_m[0], camera_pose.position_m[1]
    xy = (x0 + c * forward - s * lateral, y0 + s * forward + c * lateral)
    return Position2D(forward, lateral, xy, best)
