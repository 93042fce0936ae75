"""One laser scan's people in the map frame, and feeding new scans to the people tracker.

Per new scan (:func:`laser_people_map`): leg detection with the shipped Arras + context model
(:func:`~skills.perception.laser.laser_legs.detect_legs`, legs at or above the model's
threshold), legs paired into people (:func:`~skills.perception.laser.laser_people.pair_legs`),
positions and covariances turned from the scanner frame into the map frame by the scan's
``sensor_pose`` (where the robot *believes* its scanner is: the localisation, never the
truth); :class:`LaserFeed` hands them to
:meth:`~world_model.people_tracker.PeopleTracker.step_laser`.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from executive.port import LaserScan
from skills.perception.laser.laser_boost import BoostedTrees
from skills.perception.laser.laser_legs import detect_legs, load_leg_model
from skills.perception.laser.laser_people import pair_legs
from world_model.people_tracker import PeopleTracker
from world_model.places import Polygon, SemanticMap

LEG_MODEL = "arras_ctx"
"""The shipped leg model used (the best single-scan detector on the real test files)."""
FUSION_MIN_SCORE = -0.2
"""Legs for the fusion score at least this (the model's own threshold is 0.051). The fusion
only corrects tracks the camera started, within a gate of about 0.4 m, so it can take
weaker legs than a detector that starts tracks: in the simulator a guest standing in
trousers out of the camera's view scored >= -0.2 in 60 of 60 scans in both arenas, >= the
model's threshold in 8 % (house_b) and 32 % (apartment), while the scans' background
(> 0.6 m from either guest) held 2.0 / 3.7 segments per scan >= -0.2 (0.0 / 0.2 at the
threshold)."""


@lru_cache(maxsize=4)
def _model(kind: str) -> BoostedTrees:
    return load_leg_model(kind)


FURNITURE_MARGIN_M = 0.1
"""Legs within this of a piece of furniture's footprint are the furniture's own legs."""


def near_polygons(xy_m: np.ndarray, polygons: list[Polygon], margin_m: float) -> np.ndarray:
    """Whether each point ``xy_m`` (k, 2) [m] is inside any of ``polygons`` (even-odd rule) or
    within ``margin_m`` of one of their edges, as array operations over all points and edges
    at once: (k,) bool."""
    pts = np.asarray(xy_m, dtype=np.float64).reshape(-1, 2)
    if not polygons or pts.shape[0] == 0:
        return np.zeros(pts.shape[0], dtype=bool)
    a = np.concatenate([np.asarray(p, dtype=np.float64) for p in polygons])
    b = np.concatenate([np.roll(np.asarray(p, dtype=np.float64), -1, axis=0) for p in polygons])
    owner = np.repeat(np.arange(len(polygons)), [len(p) for p in polygons])
    px, py = pts[:, 0:1], pts[:, 1:2]  # (k, 1) against (E,) edges
    ab = b - a
    t = ((px - a[:, 0]) * ab[:, 0] + (py - a[:, 1]) * ab[:, 1]) / np.maximum(
        (ab * ab).sum(1), 1e-12
    )
    t = np.clip(t, 0.0, 1.0)
    close = np.hypot(a[:, 0] + t * ab[:, 0] - px, a[:, 1] + t * ab[:, 1] - py) <= margin_m
    spans = (a[:, 1] > py) != (b[:, 1] > py)
    dy = np.where(ab[:, 1] == 0.0, 1.0, ab[:, 1])
    crosses = spans & (a[:, 0] + (py - a[:, 1]) * ab[:, 0] / dy > px)  # (k, E)
    onehot = np.zeros((a.shape[0], len(polygons)))
    onehot[np.arange(a.shape[0]), owner] = 1.0
    inside = (crosses.astype(np.float64) @ onehot) % 2 == 1  # even-odd rule per polygon
    return close.any(axis=1) | inside.any(axis=1)


def laser_people_map(
    scan: LaserScan,
    kind: str = LEG_MODEL,
    min_score: float | None = None,
    places: SemanticMap | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The people of one scan in the map frame: positions (k, 2) [m] and covariances
    (k, 2, 2) [m^2], from the legs scoring at least ``min_score`` (``None``: the model's
    threshold), without those within :data:`FURNITURE_MARGIN_M` of a footprint of
    ``places``' furniture; legs are placed with the scan's ``sensor_pose`` and paired there
    (distances do not change, so the covariances are ``R C R^T`` of the scanner frame's)."""
    model = _model(kind)
    ranges = np.asarray(scan.ranges_m, dtype=np.float64)
    centres, scores = detect_legs(
        ranges, scan.angles_rad(), scan.range_min_m, scan.range_max_m, model, kind
    )
    legs = scores >= (model.threshold_score if min_score is None else min_score)
    m = scan.sensor_pose.matrix()
    xy = centres[legs] @ m[:2, :2].T + m[:2, 3]
    sc = scores[legs]
    if places is not None and places.furniture and xy.shape[0]:
        feet = [f.footprint_m for f in places.furniture.values()]
        keep = ~near_polygons(xy, feet, FURNITURE_MARGIN_M)
        xy, sc = xy[keep], sc[keep]
    people = pair_legs(xy, sc)
    return people.xy_m, people.cov


class LaserFeed:
    """Feeds each new scan of a laser once into a tracker (remembers the last stamp)."""

    def __init__(self, min_score: float | None = FUSION_MIN_SCORE) -> None:
        self.min_score = min_score
        self.last_stamp_s = -math.inf
        self.scans = 0
        self.associated = 0
        """Laser positions that corrected a track."""

    def feed(
        self, tracker: PeopleTracker, scan: LaserScan | None, places: SemanticMap | None = None
    ) -> bool:
        """Feed ``scan`` if it is new (without legs on ``places``' furniture); True if it
        was."""
        if scan is None or scan.stamp_s <= self.last_stamp_s:
            return False
        self.last_stamp_s = scan.stamp_s
        self.scans += 1
        xy, cov = laser_people_map(scan, min_score=self.min_score, places=places)
        self.associated += sum(r is not None for r in tracker.step_laser(xy, cov, scan.stamp_s))
        return True
