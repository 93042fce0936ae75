"""``FindObjectsOnTable``: look at a table and say what stands on it, and where.

The skill picks the piece of furniture (by name, or the one nearest to a named location such
as ``beverage_table``), turns the head to the middle of its top, and once the head is still
takes ``frames`` new camera frames; each frame's object detections are put on the table's
top and merged over the frames (:mod:`skills.perception.objects.table_objects`). Results:
:attr:`objects` (label, map position, frames seen) and :attr:`table` (the piece). A robot
without an object detector sees no objects: the skill then succeeds with none, and
:func:`drink_position_sentence` says the drink is not seen.
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from executive.port import ActionHandle, Capability, GoalStatus, Point3D
from executive.skill import ExecutionResult, SkillBehaviour
from executive.task import TaskContext
from skills.perception.objects.table_objects import (
    TableObject,
    TableSighting,
    merge_sightings,
    on_table,
    side_on_table,
)
from world_model.places import Furniture

SIDE_WORDS = {"left": "on the left", "centre": "in the centre", "right": "on the right"}


class FindObjectsOnTable(SkillBehaviour):
    """See the module docstring. Fails (with the reason) when the map has no such table, or
    at the timeout with how many frames it got."""

    requires: ClassVar[tuple[Capability, ...]] = (Capability.CAMERA, Capability.HEAD)

    def __init__(
        self,
        ctx: TaskContext,
        table: str,
        *,
        frames: int = 6,
        name: str = "Look at the table",
        timeout_s: float = 10.0,
    ) -> None:
        super().__init__(name, ctx, timeout_s)
        if frames < 1:
            raise ValueError(f"FindObjectsOnTable: frames must be >= 1, got {frames}")
        self.table_name = table
        self.frames = frames
        self.table: Furniture | None = None
        self.objects: list[TableObject] = []
        self._seen: list[list[TableSighting]] = []
        self._head: ActionHandle[None] | None = None
        self._last_stamp = -math.inf

    def _find_table(self) -> Furniture | None:
        places = self.ctx.world.places
        if self.table_name in places.furniture:
            return places.furniture[self.table_name]
        if self.table_name in places.locations:
            pose = places.locations[self.table_name].pose
            return places.nearest_furniture(pose.x_m, pose.y_m)
        return None

    def start(self) -> None:
        self.objects, self._seen, self._last_stamp = [], [], -math.inf
        self.table = self._find_table()
        if self.table is None:
            return
        cx, cy = self.table.centre_m
        self._head = self.track(self.parts.head.look_at(Point3D(cx, cy, self.table.height_m)))
        self.feedback(f"looking at the {self.table.kind.replace('_', ' ')}")

    def step(self) -> ExecutionResult | None:
        table = self.table
        if table is None:
            return ExecutionResult.failure(f"no table {self.table_name!r} in the map")
        frame = self.parts.camera.latest_frame()
        if frame is None or frame.stamp_s <= self._last_stamp:
            return None
        self._last_stamp = frame.stamp_s
        if self._head is not None and self._head.status is GoalStatus.ACTIVE:
            return None
        footprint = np.asarray(table.footprint_m, dtype=np.float64)
        self._seen.append(
            on_table(frame.objects, frame.intrinsics, frame.camera_pose, footprint, table.height_m)
        )
        self.feedback(f"{len(self._seen)} of {self.frames} frames of the table")
        if len(self._seen) < self.frames:
            return None
        self.objects = merge_sightings(self._seen)
        names = ", ".join(o.label for o in self.objects) or "nothing"
        return ExecutionResult.success(f"on the table: {names}")


def drink_position_sentence(
    drink: str | None,
    objects: list[TableObject],
    table: Furniture | None,
    viewer_xy: tuple[float, float],
) -> str | None:
    """What the robot tells a guest about their favourite drink on the table ("Your cola is
    on the left of the table."), or ``None`` when it does not know the drink or the table."""
    if not drink or table is None:
        return None
    mine = [o for o in objects if o.label.lower() == drink.lower()]
    if not mine:
        return f"Sorry, I do not see {drink} on the table."
    best = max(mine, key=lambda o: o.frames * o.score)
    footprint = np.asarray(table.footprint_m, dtype=np.float64)
    side = side_on_table(best.x_m, best.y_m, footprint, viewer_xy)
    return f"Your {drink} is {SIDE_WORDS[side]} of the table."
