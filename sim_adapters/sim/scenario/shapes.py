"""Plane geometry for scenario arenas: polygon area, boxes, door gaps in walls. Units: m, rad."""

from __future__ import annotations

import math
from collections.abc import Sequence

from world_model.places import point_in_polygon

Point = tuple[float, float]

DOOR_ON_WALL_TOL_M = 0.05
"""How far a door's ends may lie off a wall's centre line (beyond half its thickness) [m]."""


def polygon_area_m2(polygon: Sequence[Point]) -> float:
    """Signed shoelace area [m^2]: positive for counter-clockwise vertices."""
    n = len(polygon)
    twice = 0.0
    for i in range(n):
        x1, y1 = polygon[i]
        x2, y2 = polygon[(i + 1) % n]
        twice += x1 * y2 - x2 * y1
    return twice / 2.0


def box_polygon(centre: Point, size: Point, yaw_rad: float) -> tuple[Point, ...]:
    """Corners (counter-clockwise) of a ``size = (width, depth)`` box turned by ``yaw_rad``."""
    cx, cy = centre
    hw, hd = size[0] / 2.0, size[1] / 2.0
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return tuple(
        (cx + c * dx - s * dy, cy + s * dx + c * dy)
        for dx, dy in ((-hw, -hd), (hw, -hd), (hw, hd), (-hw, hd))
    )


def _door_interval_on_wall(
    wall_a: Point, wall_b: Point, thickness_m: float, door_a: Point, door_b: Point
) -> tuple[float, float] | None:
    """The door's span along the wall ``(s0, s1)`` [m from wall_a], or None if not on it.

    A door is on a wall when both its ends lie within half the wall's thickness (plus
    :data:`DOOR_ON_WALL_TOL_M`) of the wall's centre line and its span touches the wall.
    """
    length = math.hypot(wall_b[0] - wall_a[0], wall_b[1] - wall_a[1])
    if length < 1e-9:
        return None
    ux, uy = (wall_b[0] - wall_a[0]) / length, (wall_b[1] - wall_a[1]) / length
    reach = thickness_m / 2.0 + DOOR_ON_WALL_TOL_M
    spans = []
    for px, py in (door_a, door_b):
        rx, ry = px - wall_a[0], py - wall_a[1]
        if abs(ux * ry - uy * rx) > reach:
            return None
        spans.append(ux * rx + uy * ry)
    s0, s1 = sorted(spans)
    if s1 < -DOOR_ON_WALL_TOL_M or s0 > length + DOOR_ON_WALL_TOL_M:
        return None
    return s0, s1


def door_on_wall(
    wall_a: Point, wall_b: Point, thickness_m: float, door_a: Point, door_b: Point
) -> bool:
    """Whether the doorway ``door_a``-``door_b`` lies along (or at the end of) the wall."""
    return _door_interval_on_wall(wall_a, wall_b, thickness_m, door_a, door_b) is not None


def cut_doors(
    wall_a: Point, wall_b: Point, thickness_m: float, doors: Sequence[tuple[Point, Point]]
) -> list[tuple[Point, Point]]:
    """The pieces of a wall left after cutting out every doorway lying on it."""
    length = math.hypot(wall_b[0] - wall_a[0], wall_b[1] - wall_a[1])
    if length < 1e-9:
        return []
    pieces = [(0.0, length)]
    for door_a, door_b in doors:
        span = _door_interval_on_wall(wall_a, wall_b, thickness_m, door_a, door_b)
        if span is None:
            continue
        s0, s1 = span
        pieces = [
            part
            for lo, hi in pieces
            for part in ((lo, min(hi, s0)), (max(lo, s1), hi))
            if part[1] - part[0] > 1e-6
        ]
    ux, uy = (wall_b[0] - wall_a[0]) / length, (wall_b[1] - wall_a[1]) / length
    return [
        (
            (wall_a[0] + ux * lo, wall_a[1] + uy * lo),
            (wall_a[0] + ux * hi, wall_a[1] + uy * hi),
        )
        for lo, hi in pieces
    ]


def point_near_polygon(point: Point, polygon: Sequence[Point], margin_m: float) -> bool:
    """Whether ``point`` is inside ``polygon`` or within ``margin_m`` of its boundary."""
    if point_in_polygon(point[0], point[1], tuple(polygon)):
        return True
    return distance_to_boundary_m(point, polygon) <= margin_m


def distance_to_segment_m(point: Point, a: Point, b: Point) -> float:
    """Distance from ``point`` to the segment ``a``-``b`` [m]."""
    (px, py), (ax, ay), (bx, by) = point, a, b
    dx, dy = bx - ax, by - ay
    seg2 = dx * dx + dy * dy
    t = 0.0 if seg2 < 1e-18 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / seg2))
    return math.hypot(px - (ax + t * dx), py - (ay + t * dy))


def distance_to_boundary_m(point: Point, polygon: Sequence[Point]) -> float:
    """Distance from ``point`` to the nearest edge of ``polygon`` [m]."""
    n = len(polygon)
    return min(distance_to_segment_m(point, polygon[i], polygon[(i + 1) % n]) for i in range(n))
