"""Small semantic maps for the navigation tests (walls, rooms, a door, furniture)."""

from __future__ import annotations

from world_model.places import Door, Furniture, Room, SemanticMap, Wall

Box = tuple[float, float, float, float]


def box(x0: float, y0: float, x1: float, y1: float) -> tuple[tuple[float, float], ...]:
    return ((x0, y0), (x1, y0), (x1, y1), (x0, y1))


def walled_rooms(
    width_m: float = 8.0,
    height_m: float = 6.0,
    split_x_m: float | None = 4.0,
    door_y_m: tuple[float, float] = (2.5, 3.5),
    furniture: tuple[tuple[str, Box], ...] = (),
) -> SemanticMap:
    """A walled rectangle, split in two rooms at ``split_x_m`` by a wall with one doorway."""
    w, h = width_m, height_m
    walls = [
        Wall((0, 0), (w, 0)), Wall((w, 0), (w, h)), Wall((w, h), (0, h)), Wall((0, h), (0, 0)),
    ]  # fmt: skip
    rooms = [Room("left", box(0, 0, w, h))]
    doors = []
    if split_x_m is not None:
        s = split_x_m
        walls += [Wall((s, 0), (s, door_y_m[0])), Wall((s, door_y_m[1]), (s, h))]
        rooms = [Room("left", box(0, 0, s, h)), Room("right", box(s, 0, w, h))]
        doors = [Door("middle", (s, door_y_m[0]), (s, door_y_m[1]), ("left", "right"))]
    pieces = [Furniture(name, "table", box(*b), 0.75) for name, b in furniture]
    return SemanticMap(rooms=rooms, furniture=pieces, doors=doors, walls=walls)
