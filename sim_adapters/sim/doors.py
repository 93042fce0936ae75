"""Doors of the simulated arena: geometry and open/closed state."""

from __future__ import annotations

import math
from dataclasses import dataclass

DOOR_LEAF_THICKNESS_M = 0.04
"""Thickness of a closed door leaf for collisions and the occupancy grid [m]."""


@dataclass(slots=True)
class DoorState:
    """One doorway from ``a`` to ``b`` [m]; ``is_open`` is the only thing that changes."""

    name: str
    ax: float
    ay: float
    bx: float
    by: float
    is_open: bool
    rooms: tuple[str, str] = ("", "")

    @property
    def centre(self) -> tuple[float, float]:
        return (0.5 * (self.ax + self.bx), 0.5 * (self.ay + self.by))

    @property
    def width_m(self) -> float:
        return math.hypot(self.bx - self.ax, self.by - self.ay)

    @property
    def normal(self) -> tuple[float, float]:
        """Unit normal to the left of a->b."""
        w = self.width_m
        return (-(self.by - self.ay) / w, (self.bx - self.ax) / w)

    def side_of(self, x_m: float, y_m: float) -> float:
        """+1 on the normal's side of the door line, -1 on the other (0 on it)."""
        nx, ny = self.normal
        d = (x_m - self.ax) * nx + (y_m - self.ay) * ny
        return 1.0 if d > 0 else (-1.0 if d < 0 else 0.0)

    def distance_m(self, x_m: float, y_m: float) -> float:
        """Distance from a point to the door segment [m]."""
        dx, dy = self.bx - self.ax, self.by - self.ay
        t = ((x_m - self.ax) * dx + (y_m - self.ay) * dy) / (dx * dx + dy * dy)
        t = min(1.0, max(0.0, t))
        return math.hypot(x_m - (self.ax + t * dx), y_m - (self.ay + t * dy))

    def approach_point(self, side: float, offset_m: float) -> tuple[float, float]:
        """The point ``offset_m`` from the door's centre on ``side`` (+1/-1)."""
        cx, cy = self.centre
        nx, ny = self.normal
        return (cx + side * offset_m * nx, cy + side * offset_m * ny)

    def segment(self) -> tuple[float, float, float, float]:
        return (self.ax, self.ay, self.bx, self.by)
