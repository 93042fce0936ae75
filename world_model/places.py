"""The semantic map of the arena: rooms, furniture with seats, doors, named locations, walls.

All coordinates are in the map frame [m]. Polygons are tuples of ``(x_m, y_m)``
vertices in order (either winding). The map is prior knowledge a team builds
before a trial; learned places (filled by the place-learning skills) live in
:attr:`SemanticMap.learned`.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from typing import TypeVar

import numpy as np

from world_model.geometry import Pose2D

Polygon = tuple[tuple[float, float], ...]
_T = TypeVar("_T")


def point_in_polygon(x_m: float, y_m: float, polygon: Polygon) -> bool:
    """Even-odd rule point-in-polygon test; points on an edge may go either way."""
    inside = False
    n = len(polygon)
    for i in range(n):
        x1, y1 = polygon[i]
        x2, y2 = polygon[(i + 1) % n]
        if (y1 > y_m) != (y2 > y_m):
            x_cross = x1 + (y_m - y1) * (x2 - x1) / (y2 - y1)
            if x_cross > x_m:
                inside = not inside
    return inside


def polygon_centroid(polygon: Polygon) -> tuple[float, float]:
    """Area centroid of a simple polygon [m] (vertex mean if degenerate)."""
    pts = np.asarray(polygon, dtype=np.float64)
    x, y = pts[:, 0], pts[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = cross.sum() / 2.0
    if abs(area) < 1e-12:
        return float(x.mean()), float(y.mean())
    return float(((x + xn) * cross).sum() / (6 * area)), float(
        ((y + yn) * cross).sum() / (6 * area)
    )


@dataclass(frozen=True, slots=True)
class Room:
    name: str
    polygon_m: Polygon

    def contains(self, x_m: float, y_m: float) -> bool:
        return point_in_polygon(x_m, y_m, self.polygon_m)

    @property
    def centre_m(self) -> tuple[float, float]:
        return polygon_centroid(self.polygon_m)


@dataclass(frozen=True, slots=True)
class Seat:
    """A place to sit; ``pose`` is where a seated person's hips are, facing out."""

    id: str
    furniture: str
    pose: Pose2D


@dataclass(frozen=True, slots=True)
class Furniture:
    name: str
    kind: str  # sofa, chair, table, shelf, tv, ...
    footprint_m: Polygon
    height_m: float
    seats: tuple[Seat, ...] = ()
    room: str | None = None

    @property
    def centre_m(self) -> tuple[float, float]:
        return polygon_centroid(self.footprint_m)


@dataclass(frozen=True, slots=True)
class Door:
    """A doorway between two rooms (or a room and ``outside``), from ``a_m`` to ``b_m``."""

    name: str
    a_m: tuple[float, float]
    b_m: tuple[float, float]
    rooms: tuple[str, str] = ("", "")

    @property
    def centre_m(self) -> tuple[float, float]:
        return ((self.a_m[0] + self.b_m[0]) / 2.0, (self.a_m[1] + self.b_m[1]) / 2.0)

    @property
    def width_m(self) -> float:
        return float(np.hypot(self.b_m[0] - self.a_m[0], self.b_m[1] - self.a_m[1]))


@dataclass(frozen=True, slots=True)
class Wall:
    """A straight piece of wall from ``a_m`` to ``b_m`` (its centre line) ``thickness_m`` thick.

    Doorways are gaps between pieces: the map says where a door is, never whether it is open.
    """

    a_m: tuple[float, float]
    b_m: tuple[float, float]
    thickness_m: float = 0.12


@dataclass(frozen=True, slots=True)
class NamedLocation:
    """A named pose such as ``entrance``, ``beverage_table`` or ``inspection_point``."""

    name: str
    pose: Pose2D
    room: str | None = None


@dataclass(slots=True)
class LearnedPlace:
    """A place the robot learned itself (filled by the place-learning issue)."""

    id: int
    pose: Pose2D
    name: str | None = None
    descriptor: np.ndarray | None = None
    learned_at_s: float = 0.0


class UnknownPlace(KeyError):
    """A name that the semantic map does not know; the message lists the known ones."""

    def __str__(self) -> str:  # KeyError quotes its argument; we want plain text
        return str(self.args[0])


@dataclass
class LearnedPlaces:
    """The slot for learned places: insertion-ordered, looked up by id or name."""

    _places: dict[int, LearnedPlace] = field(default_factory=dict)

    def add(
        self,
        pose: Pose2D,
        name: str | None = None,
        descriptor: np.ndarray | None = None,
        t_s: float = 0.0,
    ) -> LearnedPlace:
        place = LearnedPlace(len(self._places) + 1, pose, name, descriptor, t_s)
        self._places[place.id] = place
        return place

    def get(self, place_id: int) -> LearnedPlace:
        return self._places[place_id]

    def named(self, name: str) -> LearnedPlace | None:
        return next((p for p in self._places.values() if p.name == name), None)

    def __iter__(self) -> Iterator[LearnedPlace]:
        return iter(self._places.values())

    def __len__(self) -> int:
        return len(self._places)


class SemanticMap:
    """Rooms, furniture, doors, named locations and the walls, queried by name and by point."""

    def __init__(
        self,
        rooms: Iterable[Room] = (),
        furniture: Iterable[Furniture] = (),
        doors: Iterable[Door] = (),
        locations: Iterable[NamedLocation] = (),
        walls: Iterable[Wall] = (),
    ) -> None:
        self.rooms: dict[str, Room] = {}
        self.furniture: dict[str, Furniture] = {}
        self.doors: dict[str, Door] = {}
        self.locations: dict[str, NamedLocation] = {}
        for table, items in (
            (self.rooms, rooms),
            (self.furniture, furniture),
            (self.doors, doors),
            (self.locations, locations),
        ):
            for item in items:
                if item.name in table:
                    raise ValueError(f"duplicate name in semantic map: {item.name!r}")
                table[item.name] = item  # type: ignore[index]
        self.walls: tuple[Wall, ...] = tuple(walls)
        self.learned = LearnedPlaces()

    # by name ------------------------------------------------------------------
    @staticmethod
    def _lookup(table: dict[str, _T], name: str, what: str) -> _T:
        """``table[name]``, else :class:`UnknownPlace` listing the known names."""
        try:
            return table[name]
        except KeyError:
            known = ", ".join(sorted(table)) or "none"
            raise UnknownPlace(f"no {what} named {name!r} (known: {known})") from None

    def room(self, name: str) -> Room:
        """The room called ``name`` (:class:`UnknownPlace` if none)."""
        return self._lookup(self.rooms, name, "room")

    def location(self, name: str) -> NamedLocation:
        """The named location ``name`` (:class:`UnknownPlace` if none)."""
        return self._lookup(self.locations, name, "location")

    def piece(self, name: str) -> Furniture:
        """The piece of furniture called ``name`` (:class:`UnknownPlace` if none)."""
        return self._lookup(self.furniture, name, "furniture")

    def door(self, name: str) -> Door:
        """The door called ``name`` (:class:`UnknownPlace` if none)."""
        return self._lookup(self.doors, name, "door")

    def pose_of(self, name: str) -> Pose2D:
        """A pose for any named thing: a location's pose, else a room's, furniture's or
        door's centre (heading 0), else a learned place's pose."""
        if name in self.locations:
            return self.locations[name].pose
        for table in (self.rooms, self.furniture, self.doors):
            if name in table:
                x, y = table[name].centre_m
                return Pose2D(x, y, 0.0)
        learned = self.learned.named(name)
        if learned is not None:
            return learned.pose
        learned_names = (p.name for p in self.learned if p.name is not None)
        known = sorted({*self.locations, *self.rooms, *self.furniture, *self.doors, *learned_names})
        raise UnknownPlace(f"nothing named {name!r} in the map (known: {', '.join(known)})")

    # by point -----------------------------------------------------------------
    def room_at(self, x_m: float, y_m: float) -> Room | None:
        """The room containing the point, or ``None`` (outside / in a wall)."""
        return next((r for r in self.rooms.values() if r.contains(x_m, y_m)), None)

    def furniture_in(self, room: str) -> list[Furniture]:
        """The pieces whose ``room`` is ``room`` (not checked against the rooms)."""
        return [f for f in self.furniture.values() if f.room == room]

    def seats(self, room: str | None = None) -> list[Seat]:
        """The seats of the furniture in ``room``, or of all furniture if ``None``."""
        pieces = self.furniture.values() if room is None else self.furniture_in(room)
        return [s for f in pieces for s in f.seats]

    def nearest_furniture(self, x_m: float, y_m: float) -> Furniture | None:
        """The piece whose centre is nearest to the point (for 'beside the sofa')."""
        best, best_d = None, float("inf")
        for f in self.furniture.values():
            cx, cy = f.centre_m
            d = (cx - x_m) ** 2 + (cy - y_m) ** 2
            if d < best_d:
                best, best_d = f, d
        return best
