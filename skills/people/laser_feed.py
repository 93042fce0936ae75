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

LEG_MODEL = "arras_ctx"
"""The shipped leg model used (the best single-scan detector on the real test files)."""


@lru_cache(maxsize=4)
def _model(kind: str) -> BoostedTrees:
    return load_leg_model(kind)


def laser_people_map(scan: LaserScan, kind: str = LEG_MODEL) -> tuple[np.ndarray, np.ndarray]:
    """The people of one scan in the map frame: positions (k, 2) [m] and covariances
    (k, 2, 2) [m^2] (``R C R^T`` of the scanner-frame covariance)."""
    model = _model(kind)
    ranges = np.asarray(scan.ranges_m, dtype=np.float64)
    centres, scores = detect_legs(
        ranges, scan.angles_rad(), scan.range_min_m, scan.range_max_m, model, kind
    )
    legs = scores >= model.threshold_score
    people = pair_legs(centres[legs], scores[legs])
    m = scan.sensor_pose.matrix()
    rot, shift = m[:2, :2], m[:2, 3]
    xy = people.xy_m @ rot.T + shift
    cov = rot[None] @ people.cov @ rot.T[None]
    return xy, cov


class LaserFeed:
    """Feeds each new scan of a laser once into a tracker (remembers the last stamp)."""

    def __init__(self) -> None:
        self.last_stamp_s = -math.inf
        self.scans = 0
        self.associated = 0
        """Laser positions that corrected a track."""

    def feed(self, tracker: PeopleTracker, scan: LaserScan | None) -> bool:
        """Feed ``scan`` if it is new; True if it was."""
        if scan is None or scan.stamp_s <= self.last_stamp_s:
            return False
        self.last_stamp_s = scan.stamp_s
        self.scans += 1
        xy, cov = laser_people_map(scan)
        self.associated += sum(r is not None for r in tracker.step_laser(xy, cov, scan.stamp_s))
        return True
