"""Geometric primitives shared by every layer, in the map frame and SI units."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Pose2D:
    """A planar pose in the map frame: position [m] and heading [rad], CCW from +x."""

    x_m: float
    y_m: float
    theta_rad: float = 0.0

    def distance_to(self, other: Pose2D | Point3D) -> float:
        """Planar distance to another pose or point [m]."""
        return math.hypot(other.x_m - self.x_m, other.y_m - self.y_m)


@dataclass(frozen=True, slots=True)
class Point3D:
    """A point in the map frame [m]; z is height above the floor."""

    x_m: float
    y_m: float
    z_m: float = 0.0
