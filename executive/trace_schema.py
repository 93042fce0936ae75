"""What each trace record must hold: the field checks :mod:`executive.trace_reader` applies.

One table per record kind (events by name, the arena's lists, the end record and its items);
a check is ``(field, required, predicate, what was expected)``, the last part quoted in the
reader's error message. JSON numbers are exact ``int``/``float`` (``bool`` is not a number).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from executive import events as ev
from executive.trace import OUTCOMES

NUMBER_TYPES = (int, float)  # exact types: JSON gives no subclasses, and bool is excluded


def is_num(v: Any) -> bool:
    return type(v) in NUMBER_TYPES


def is_int(v: Any) -> bool:
    return type(v) is int


def is_str(v: Any) -> bool:
    return isinstance(v, str)


def is_bool(v: Any) -> bool:
    return isinstance(v, bool)


def is_pose(v: Any) -> bool:
    """``[x, y, theta]``; theta may be null (the trace writer turns NaN into null)."""
    return (
        isinstance(v, list)
        and len(v) == 3
        and is_num(v[0])
        and is_num(v[1])
        and (v[2] is None or is_num(v[2]))
    )


def is_point(v: Any) -> bool:
    return isinstance(v, list) and len(v) == 2 and all(is_num(x) for x in v)


def is_polygon(v: Any) -> bool:
    return isinstance(v, list) and len(v) >= 3 and all(is_point(p) for p in v)


def or_none(check: Callable[[Any], bool]) -> Callable[[Any], bool]:
    return lambda v: v is None or check(v)


Check = tuple[str, bool, Callable[[Any], bool], str]  # field, required, check, expected

NUM = (is_num, "a number")
XY = [("x_m", True, *NUM), ("y_m", True, *NUM)]
XYZ = [*XY, ("z_m", True, *NUM)]

EVENT_FIELDS: dict[str, list[Check]] = {
    ev.SAID: [("text", True, is_str, "a string")],
    ev.HEARD: [
        ("text", True, or_none(is_str), "a string or null"),
        ("confidence", False, or_none(is_num), "a number or null"),
    ],
    ev.NAV_GOAL: [
        *XY,
        ("theta_rad", True, or_none(is_num), "a number or null"),
        ("kind", False, or_none(is_str), "a string"),
    ],
    ev.NAV_RESULT: [
        ("status", True, is_str, "a string"),
        ("message", False, or_none(is_str), "a string or null"),
    ],
    ev.LOOK_AT: XYZ,
    ev.POINT_AT: XYZ,
    ev.STEP: [("step", True, is_str, "a string")],
    ev.SCORE: [
        ("item", True, is_str, "a string"),
        ("points", True, is_int, "an integer"),
        ("note", False, or_none(is_str), "a string or null"),
    ],
    ev.COLLISION: [("with", False, or_none(is_str), "a string or null"), *XY],
    ev.DOOR: [("door", True, is_str, "a string"), ("open", True, is_bool, "true or false")],
    ev.ROBOT_POSE: [*XY, ("theta_rad", True, or_none(is_num), "a number or null")],
    ev.TRUTH: [
        ("robot", True, is_pose, "[x, y, theta]"),
        ("people", False, lambda v: isinstance(v, dict), "an object"),
    ],
}


def is_named(v: Any) -> bool:
    return isinstance(v, dict) and is_str(v.get("name"))


def is_wall(v: Any) -> bool:
    return isinstance(v, list) and len(v) == 4 and all(is_num(x) for x in v)


def is_area(v: Any) -> bool:
    return is_named(v) and is_polygon(v.get("polygon"))


def is_door(v: Any) -> bool:
    if not is_named(v):
        return False
    return is_point(v.get("a")) and is_point(v.get("b")) and is_bool(v.get("open"))


def is_location(v: Any) -> bool:
    return is_named(v) and is_num(v.get("x")) and is_num(v.get("y"))


def is_person(v: Any) -> bool:
    return isinstance(v, dict) and is_str(v.get("id"))


ARENA_LISTS: dict[str, tuple[Callable[[Any], bool], str]] = {
    "walls": (is_wall, "[x1, y1, x2, y2]"),
    "rooms": (is_area, "{name, polygon: [[x, y], ...]}"),
    "furniture": (is_area, "{name, kind, polygon: [[x, y], ...]}"),
    "doors": (is_door, "{name, a: [x, y], b: [x, y], open: bool}"),
    "locations": (is_location, "{name, x, y, theta}"),
    "people": (is_person, "{id, name, role}"),
}

END_FIELDS: list[Check] = [
    ("outcome", True, lambda v: v in OUTCOMES, " or ".join(OUTCOMES)),
    ("reason", True, or_none(is_str), "a string or null"),
    ("score", True, is_int, "an integer"),
    ("max_score", True, is_int, "an integer"),
    ("items", True, lambda v: isinstance(v, list), "a list"),
    ("sim_time_s", True, *NUM),
    ("wall_time_s", True, *NUM),
    ("ticks", True, is_int, "an integer"),
]

END_ITEM_FIELDS: list[Check] = [
    ("id", True, is_str, "a string"),
    ("kind", True, is_str, "a string"),
    ("count", True, is_int, "an integer"),
    ("points", True, is_int, "an integer"),
    ("what", True, is_str, "a string"),
]
