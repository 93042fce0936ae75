"""Objects standing on a table, from an object detector's boxes over several frames.

A detector box's bottom centre is where the object touches the table: its pixel ray meets
the table's top (a horizontal plane at the piece's height in the prior map), which puts it in
the map frame without depth (a drink is thin, and depth at its edge reads the wall behind).
Boxes whose foot falls outside the table's footprint (widened by :data:`TABLE_MARGIN_M`) are
not on it. Sightings from several frames are merged by position (:data:`MERGE_M`); a merged
object's label is the one with the highest summed score, and it is kept when seen in at
least :data:`MIN_SHARE` of the frames with a mean score of at least :data:`MIN_SCORE`, which
drops most of a detector's one-frame false positives and wrong labels.

:func:`side_on_table` says where an object stands as seen by someone facing the table from
``viewer_xy``: the table's extent across that line of sight in thirds, left, centre, right.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import cv2
import numpy as np

from executive.port import CameraIntrinsics, ObjectDetection, Pose3D

TABLE_MARGIN_M = 0.05
MERGE_M = 0.08
MIN_SHARE = 0.4
MIN_SCORE = 0.5

Side = Literal["left", "centre", "right"]


@dataclass(frozen=True, slots=True)
class TableSighting:
    """One detection placed on the table top: ``label``, ``score``, map position [m]."""

    label: str
    score: float
    x_m: float
    y_m: float


@dataclass(frozen=True, slots=True)
class TableObject:
    """A merged object on the table: ``label``, mean ``score`` of that label, map position
    [m] (mean of its sightings) and the number of ``frames`` it was seen in."""

    label: str
    score: float
    x_m: float
    y_m: float
    frames: int


def foot_on_plane(
    box_px: tuple[float, float, float, float],
    intrinsics: CameraIntrinsics,
    camera_pose: Pose3D,
    top_z_m: float,
) -> tuple[float, float] | None:
    """Where the bottom centre of ``box_px`` meets the plane ``z = top_z_m`` (map frame) [m];
    ``None`` when the ray does not go down to it."""
    x, y, w, h = box_px
    k = intrinsics
    ray = np.array([(x + w / 2.0 - k.cx_px) / k.fx_px, (y + h - k.cy_px) / k.fy_px, 1.0])
    rot = np.asarray(camera_pose.rotation, dtype=np.float64)
    d = rot @ ray
    o = np.asarray(camera_pose.position_m, dtype=np.float64)
    if d[2] >= -1e-6 or o[2] <= top_z_m:
        return None
    t = (top_z_m - o[2]) / d[2]
    return float(o[0] + t * d[0]), float(o[1] + t * d[1])


def _inside(x: float, y: float, polygon: np.ndarray, margin_m: float) -> bool:
    """Point in the convex-or-not ``polygon`` (K, 2), or within ``margin_m`` of its edges."""

    poly = polygon.astype(np.float32).reshape(-1, 1, 2)
    return cv2.pointPolygonTest(poly, (float(x), float(y)), True) >= -margin_m


def on_table(
    detections: Sequence[ObjectDetection],
    intrinsics: CameraIntrinsics,
    camera_pose: Pose3D,
    footprint_m: np.ndarray,
    top_z_m: float,
) -> list[TableSighting]:
    """The frame's detections that stand on the table, placed on its top."""
    out = []
    for det in detections:
        foot = foot_on_plane(det.box_px, intrinsics, camera_pose, top_z_m)
        if foot is not None and _inside(foot[0], foot[1], footprint_m, TABLE_MARGIN_M):
            out.append(TableSighting(det.label, float(det.score), foot[0], foot[1]))
    return out


def merge_sightings(frames: Sequence[Sequence[TableSighting]]) -> list[TableObject]:
    """Objects from the sightings of ``len(frames)`` frames (see the module docstring)."""
    groups: list[list[tuple[int, TableSighting]]] = []
    for f, sightings in enumerate(frames):
        for s in sightings:
            best, best_d = None, MERGE_M
            for g in groups:
                gx = float(np.mean([t.x_m for _, t in g]))
                gy = float(np.mean([t.y_m for _, t in g]))
                d = math.hypot(s.x_m - gx, s.y_m - gy)
                if d < best_d:
                    best, best_d = g, d
            if best is None:
                groups.append([(f, s)])
            else:
                best.append((f, s))
    n = max(1, len(frames))
    out = []
    for g in groups:
        seen = {f for f, _ in g}
        if len(seen) < MIN_SHARE * n:
            continue
        by_label: dict[str, list[float]] = defaultdict(list)
        for _, s in g:
            by_label[s.label].append(s.score)
        label = max(by_label, key=lambda k: sum(by_label[k]))
        score = float(np.mean(by_label[label]))
        if score < MIN_SCORE:
            continue
        out.append(TableObject(label, score, float(np.mean([s.x_m for _, s in g])),
                               float(np.mean([s.y_m for _, s in g])), len(seen)))  # fmt: skip
    return out


def side_on_table(
    x_m: float, y_m: float, footprint_m: np.ndarray, viewer_xy: tuple[float, float]
) -> Side:
    """Left, centre or right third of the table, for someone at ``viewer_xy`` facing it."""
    poly = np.asarray(footprint_m, dtype=np.float64)
    centre = poly.mean(axis=0)
    fwd = centre - np.asarray(viewer_xy, dtype=np.float64)
    norm = float(np.hypot(*fwd))
    if norm < 1e-6:
        return "centre"
    left = np.array([-fwd[1], fwd[0]]) / norm
    extent = float(np.max((poly - centre) @ left))
    s = float((np.array([x_m, y_m]) - centre) @ left)
    if s > extent / 3.0:
        return "left"
    if s < -extent / 3.0:
        return "right"
    return "centre"
