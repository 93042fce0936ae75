"""Where an active search looks: head pans from where the robot stands, a half turn, then the
same from each viewpoint of a room.

A plan is a list of :class:`Look` s: drive to ``goal`` first if it has one (a viewpoint, or
the same spot turned round), then aim the head ``pan_rad`` off the robot's heading at a
point ``look_distance_m`` ahead and ``look_height_m`` high (between a seated and a standing
person's chest, so both are in the image at 1.5-5 m).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from world_model.geometry import Pose2D
from world_model.places import SemanticMap

PANS_RAD = (0.0, 0.6, -0.6, 1.2, -1.2)
"""Head pans at each stand [rad]: 0.6 rad steps overlap with the 58° (1.01 rad) camera."""


@dataclass(frozen=True, slots=True)
class Look:
    """One view: drive to ``goal`` (``None``: stay), then pan the head to ``pan_rad``."""

    goal: Pose2D | None
    pan_rad: float
    where: str
    """What the view is, for feedback ("living_room viewpoint 1, turned")."""


def room_viewpoints(places: SemanticMap, room: str) -> list[Pose2D]:
    """The named locations inside ``room`` (the map's viewpoints), else its centre facing
    east; UnknownPlace if there is no such room."""
    r = places.room(room)
    poses = [
        loc.pose
        for loc in places.locations.values()
        if loc.room == room or (loc.room is None and r.contains(loc.pose.x_m, loc.pose.y_m))
    ]
    if not poses:
        x, y = r.centre_m
        poses = [Pose2D(x, y, 0.0)]
    return poses


def _stand(goal: Pose2D | None, pose: Pose2D, label: str, pans: Sequence[float],
           turn: bool) -> list[Look]:  # fmt: skip
    looks = [Look(goal if i == 0 else None, p, label) for i, p in enumerate(pans)]
    if turn:
        back = Pose2D(pose.x_m, pose.y_m, math.remainder(pose.theta_rad + math.pi, math.tau))
        looks += [Look(back if i == 0 else None, p, f"{label}, turned")
                  for i, p in enumerate(pans)]  # fmt: skip
    return looks


def search_looks(
    robot: Pose2D,
    viewpoints: Sequence[Pose2D] = (),
    *,
    pans_rad: Sequence[float] = PANS_RAD,
    turn: bool = True,
    here: bool = True,
) -> list[Look]:
    """The views of a search: from ``robot``'s pose when ``here``, then from each viewpoint
    (nearest to the robot first); at each stand every pan, then (``turn``) turned round."""
    looks = _stand(None, robot, "here", pans_rad, turn) if here else []
    order = sorted(viewpoints,
                   key=lambda v: math.hypot(v.x_m - robot.x_m, v.y_m - robot.y_m))  # fmt: skip
    for i, vp in enumerate(order, 1):
        looks += _stand(vp, vp, f"viewpoint {i}", pans_rad, turn)
    return looks


def aim_point(robot: Pose2D, pan_rad: float, look_distance_m: float) -> tuple[float, float]:
    """The floor point ``look_distance_m`` ahead of ``robot`` turned by ``pan_rad`` [m]."""
    a = robot.theta_rad + pan_rad
    return robot.x_m + look_distance_m * math.cos(a), robot.y_m + look_distance_m * math.sin(a)
