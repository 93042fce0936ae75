"""Cross-reference checks of a whole scenario (names resolve, places lie in rooms...).

Each failed check raises :class:`FieldProblem` naming the field path (YAML names, ``[i]``
indices) and the problem; the loader prefixes the file name.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import TYPE_CHECKING

from executive.adapter import ScenarioError
from sim_adapters.sim.scenario.shapes import (
    distance_to_segment_m,
    door_on_wall,
    point_near_polygon,
)
from sim_adapters.sim.scenario.steps import (
    ArriveStep,
    CloseDoorStep,
    FollowRobotStep,
    GoToStep,
    LeadRobotStep,
    LeaveStep,
    LieDownStep,
    OpenDoorStep,
    SitStep,
    StepModel,
    SwapSeatsStep,
    WaitForRobotStep,
    WaitStep,
    WaitUntilStep,
)
from world_model.places import point_in_polygon, polygon_centroid

if TYPE_CHECKING:
    from sim_adapters.sim.scenario.schema import ArenaSpec, PersonSpec, Scenario

DOOR_SIDE_PROBE_M = 0.3
"""How far either side of a door's centre the two rooms it joins are probed [m]."""
LIE_ON_KINDS = ("sofa", "bed")
"""Furniture a person may lie down on."""
ON_FURNITURE_MARGIN_M = 0.05
"""How far a drink may stand beyond the edge of the piece it is on [m]."""
PERSON_FOOTPRINT_RADIUS_M = 0.2
"""A standing person's footprint as a disc [m], for where people may start: not in a wall,
not in another person, not in the robot."""
MAX_ARENA_EXTENT_M = 100.0
"""Widest and deepest arena accepted [m] (rooms and walls, each axis): a home with its
garden and street fits; the simulator's grids at 5 cm then stay near 4 million cells."""


class FieldProblem(ScenarioError):
    """A problem at one field of a scenario; ``str()`` is ``"<path>: <problem>"``."""

    def __init__(self, path: str, problem: str) -> None:
        super().__init__(f"{path}: {problem}")
        self.path = path
        self.problem = problem


def _known(names: Iterable[str]) -> str:
    return ", ".join(names) or "none"


def _unique(path: str, names: Iterable[str], what: str = "name") -> None:
    seen: set[str] = set()
    for i, name in enumerate(names):
        if name in seen:
            raise FieldProblem(f"{path}[{i}].{what}", f"duplicate {what} {name!r}")
        seen.add(name)


def _ref(path: str, name: str, table: Iterable[str], what: str) -> None:
    names = list(table)
    if name not in names:
        raise FieldProblem(path, f"unknown {what} {name!r} (known: {_known(names)})")


def _fmt(x_m: float, y_m: float) -> str:
    return f"({x_m:g}, {y_m:g})"


def _in_some_room(path: str, arena: ArenaSpec, x_m: float, y_m: float) -> str:
    room = arena.room_at(x_m, y_m)
    if room is None:
        raise FieldProblem(
            path,
            f"point {_fmt(x_m, y_m)} lies outside every room "
            f"(rooms: {_known(r.name for r in arena.rooms)})",
        )
    return room


def _in_free_space(path: str, arena: ArenaSpec, x_m: float, y_m: float) -> None:
    """In some room and not inside a piece of furniture."""
    _in_some_room(path, arena, x_m, y_m)
    for piece in arena.furniture:
        if point_in_polygon(x_m, y_m, piece.polygon()):
            raise FieldProblem(path, f"point {_fmt(x_m, y_m)} lies inside {piece.name!r}")


def check_scenario(scenario: Scenario) -> None:
    """Raise :class:`FieldProblem` at the first broken cross-reference."""
    arena = scenario.arena
    _check_extent(arena)
    _check_tables(scenario)
    _check_doors(arena)
    _check_furniture(arena)
    _check_locations(arena)
    _in_free_space("robot.start", arena, *scenario.robot.start[:2])
    _clear_of_walls("robot.start", arena, scenario.robot.start[:2], scenario.robot.radius_m)
    for i, person in enumerate(scenario.people):
        _check_person(f"people[{i}]", person, scenario)
    _check_starts_apart(scenario)


def _clear_of_walls(path: str, arena: ArenaSpec, xy: tuple[float, float], radius_m: float) -> None:
    """A disc of ``radius_m`` at ``xy`` overlaps no wall (doorways cut out)."""
    for a, b, thickness_m in arena.wall_segments():
        if distance_to_segment_m(xy, a, b) < thickness_m / 2.0 + radius_m:
            raise FieldProblem(
                path,
                f"{_fmt(*xy)} is inside a wall (closer than {radius_m:g} m to the wall from "
                f"{_fmt(*a)} to {_fmt(*b)})",
            )


def _check_starts_apart(scenario: Scenario) -> None:
    """No person starts overlapping the robot or a person listed before them."""
    robot_xy, robot_r = scenario.robot.start[:2], scenario.robot.radius_m
    placed: list[tuple[str, tuple[float, float]]] = []
    for i, person in enumerate(scenario.people):
        if person.start is None:
            continue
        xy = person.start[:2]
        reach = robot_r + PERSON_FOOTPRINT_RADIUS_M
        if math.dist(xy, robot_xy) < reach:
            raise FieldProblem(
                f"people[{i}].start",
                f"{person.id!r} at {_fmt(*xy)} starts inside the robot at {_fmt(*robot_xy)} "
                f"(closer than {reach:g} m)",
            )
        for other, other_xy in placed:
            if math.dist(xy, other_xy) < 2.0 * PERSON_FOOTPRINT_RADIUS_M:
                raise FieldProblem(
                    f"people[{i}].start",
                    f"{person.id!r} at {_fmt(*xy)} starts inside {other!r} at "
                    f"{_fmt(*other_xy)} (closer than {2.0 * PERSON_FOOTPRINT_RADIUS_M:g} m)",
                )
        placed.append((person.id, xy))


def _check_extent(arena: ArenaSpec) -> None:
    points = [p for r in arena.rooms for p in r.polygon]
    points += [p for w in arena.walls for p in (w.from_, w.to)]
    for axis, name in ((0, "x"), (1, "y")):
        lo, hi = min(p[axis] for p in points), max(p[axis] for p in points)
        if hi - lo > MAX_ARENA_EXTENT_M:
            raise FieldProblem(
                "arena",
                f"rooms and walls span {hi - lo:.6g} m in {name} ({lo:.6g} to {hi:.6g}); "
                f"at most {MAX_ARENA_EXTENT_M:g} m is simulated",
            )


def _check_tables(scenario: Scenario) -> None:
    arena = scenario.arena
    _unique("arena.rooms", (r.name for r in arena.rooms))
    _unique("arena.doors", (d.name for d in arena.doors))
    _unique("arena.furniture", (f.name for f in arena.furniture))
    _unique("arena.drinks", (d.name for d in arena.drinks))
    _unique("arena.displays", (d.name for d in arena.displays))
    _unique("arena.locations", (loc.name for loc in arena.locations))
    _unique("people", (p.id for p in scenario.people), "id")
    seen: set[str] = set()
    for i, piece in enumerate(arena.furniture):
        for j, seat in enumerate(piece.seats):
            if seat.id in seen:
                raise FieldProblem(
                    f"arena.furniture[{i}].seats[{j}].id", f"duplicate seat id {seat.id!r}"
                )
            seen.add(seat.id)


def _check_doors(arena: ArenaSpec) -> None:
    rooms = {r.name: r for r in arena.rooms}
    for i, door in enumerate(arena.doors):
        path = f"arena.doors[{i}]"
        for k, room in enumerate(door.rooms):
            _ref(f"{path}.rooms[{k}]", room, rooms, "room")
        if not any(
            door_on_wall(w.from_, w.to, w.thickness_m, door.from_, door.to) for w in arena.walls
        ):
            raise FieldProblem(
                path,
                f"door {door.name!r} from {_fmt(*door.from_)} to {_fmt(*door.to)} "
                "does not lie on any wall",
            )
        (ax, ay), (bx, by) = door.from_, door.to
        cx, cy = (ax + bx) / 2.0, (ay + by) / 2.0
        nx, ny = -(by - ay) / door.width_m, (bx - ax) / door.width_m
        sides = [
            arena.room_at(cx + s * DOOR_SIDE_PROBE_M * nx, cy + s * DOOR_SIDE_PROBE_M * ny)
            for s in (1.0, -1.0)
        ]
        if sorted(s or "" for s in sides) != sorted(door.rooms):
            found = " and ".join(repr(s) if s else "no room" for s in sides)
            raise FieldProblem(
                f"{path}.rooms",
                f"door {door.name!r} is said to join {door.rooms[0]!r} and {door.rooms[1]!r} "
                f"but {DOOR_SIDE_PROBE_M:g} m either side of it are {found}",
            )


def _check_furniture(arena: ArenaSpec) -> None:
    rooms = {r.name: r for r in arena.rooms}
    pieces = {f.name: f for f in arena.furniture}
    for i, piece in enumerate(arena.furniture):
        path = f"arena.furniture[{i}]"
        _ref(f"{path}.room", piece.room, rooms, "room")
        room_poly = rooms[piece.room].polygon
        cx, cy = polygon_centroid(piece.polygon())
        if not point_in_polygon(cx, cy, room_poly):
            raise FieldProblem(
                f"{path}.footprint",
                f"centre {_fmt(cx, cy)} of {piece.name!r} is not in its room {piece.room!r}",
            )
        for j, seat in enumerate(piece.seats):
            if not point_in_polygon(*seat.at, room_poly):
                raise FieldProblem(
                    f"{path}.seats[{j}].at",
                    f"seat {seat.id!r} at {_fmt(*seat.at)} is not in room {piece.room!r}",
                )
    for i, drink in enumerate(arena.drinks):
        path = f"arena.drinks[{i}]"
        _ref(f"{path}.on", drink.on, pieces, "furniture")
        if not point_near_polygon(drink.at, pieces[drink.on].polygon(), ON_FURNITURE_MARGIN_M):
            raise FieldProblem(
                f"{path}.at", f"{drink.name!r} at {_fmt(*drink.at)} is not on {drink.on!r}"
            )


def _check_locations(arena: ArenaSpec) -> None:
    rooms = {r.name: r for r in arena.rooms}
    for i, loc in enumerate(arena.locations):
        path = f"arena.locations[{i}]"
        x, y = loc.pose[0], loc.pose[1]
        _in_free_space(f"{path}.pose", arena, x, y)
        found = arena.room_at(x, y)
        if loc.room is not None:
            _ref(f"{path}.room", loc.room, rooms, "room")
            if not point_in_polygon(x, y, rooms[loc.room].polygon):
                raise FieldProblem(
                    f"{path}.room",
                    f"pose {_fmt(x, y)} of {loc.name!r} lies in room {found!r}, not {loc.room!r}",
                )


_OFFSTAGE_STEPS = (WaitStep, WaitUntilStep, ArriveStep)


def _check_person(path: str, person: PersonSpec, scenario: Scenario) -> None:
    arena = scenario.arena
    if person.start is not None:
        _in_free_space(f"{path}.start", arena, *person.start[:2])
        _clear_of_walls(f"{path}.start", arena, person.start[:2], PERSON_FOOTPRINT_RADIUS_M)
    if person.role in ("host", "guest") and person.drink is None:
        raise FieldProblem(f"{path}.drink", f"a {person.role} needs a favourite drink")
    locations = [loc.name for loc in arena.locations]
    doors = [d.name for d in arena.doors]
    seats = [s.id for f in arena.furniture for s in f.seats]
    others = [p.id for p in scenario.people if p.id != person.id]
    present = person.start is not None
    for j, step in enumerate(person.script):
        at = f"{path}.script[{j}]"
        if not present and not isinstance(step, _OFFSTAGE_STEPS):
            raise FieldProblem(
                f"{at}.do",
                f"{person.id!r} is not in the arena at this step (start is null or it left); "
                "add an 'arrive' step first",
            )
        _check_step(at, step, arena, locations, doors, seats, others)
        if isinstance(step, ArriveStep):
            if present:
                raise FieldProblem(
                    f"{at}.do", f"{person.id!r} is already in the arena (it has a start pose)"
                )
            present = True
        elif isinstance(step, LeaveStep):
            present = False


def _check_step(
    at: str,
    step: StepModel,
    arena: ArenaSpec,
    locations: list[str],
    doors: list[str],
    seats: list[str],
    others: list[str],
) -> None:
    if isinstance(step, ArriveStep):
        _ref(f"{at}.at", step.at, locations, "location")
    elif isinstance(step, GoToStep):
        if isinstance(step.target, str):
            _ref(f"{at}.target", step.target, locations, "location")
        else:
            _in_free_space(f"{at}.target", arena, *step.target)
    elif isinstance(step, OpenDoorStep | CloseDoorStep):
        _ref(f"{at}.door", step.door, doors, "door")
    elif isinstance(step, LeaveStep):
        _ref(f"{at}.via", step.via, doors, "door")
    elif isinstance(step, WaitForRobotStep):
        if step.near != "me":
            _ref(f"{at}.near", step.near, ["me", *locations], "location")
    elif isinstance(step, LeadRobotStep):
        if isinstance(step.to, str):
            _ref(f"{at}.to", step.to, locations, "location")
        else:
            _in_free_space(f"{at}.to", arena, *step.to)
    elif isinstance(step, FollowRobotStep):
        if step.until is not None:
            _ref(f"{at}.until", step.until, locations, "location")
    elif isinstance(step, SitStep):
        if step.seat is not None:
            _ref(f"{at}.seat", step.seat, seats, "seat")
    elif isinstance(step, SwapSeatsStep):
        _ref(f"{at}.with", step.with_, others, "person")
    elif isinstance(step, LieDownStep) and step.on is not None:
        beds = [f.name for f in arena.furniture if f.kind in LIE_ON_KINDS]
        _ref(f"{at}.on", step.on, beds, "sofa or bed")


__all__ = ["MAX_ARENA_EXTENT_M", "FieldProblem", "check_scenario"]
