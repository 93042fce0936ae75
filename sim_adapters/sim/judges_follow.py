"""Referee judge of following the host (Receptionist 2026's ``follow_host``), from ground truth.

The host's walk is what they walked since they last got up (from a seat or from lying): the
referee counts the time they walked (above :data:`WALKING_MPS`) and how much of it the robot
was within ``follow_within_m`` of them. The item is earned once, when the host, having
walked at least ``min_walk_m``, stands still within ``area_within_m`` of the drop area for
``still_for_s``, with the robot then within ``end_within_m`` of the host and within
``reach_within_m`` of the drop area, and with the robot near for at least ``min_share`` of
the walk. A scenario without the drop area location (or without a host) never awards it.
"""

from __future__ import annotations

import math

from pydantic import Field

from sim_adapters.sim.referee import Judge, JudgeContext, JudgeParams, TruthView
from world_model.places import UnknownPlace

WALKING_MPS = 0.2
"""The host counts as walking above this speed [m/s]."""
STILL_MPS = 0.05
"""... and as standing still below it [m/s]."""


class FollowedHost(Judge):
    """The robot followed the host on their walk to the drop area and arrived with them."""

    class Params(JudgeParams):
        area: str = "bag_drop"
        area_within_m: float = Field(default=1.0, gt=0)
        follow_within_m: float = Field(default=3.0, gt=0)
        min_share: float = Field(default=0.7, ge=0, le=1)
        end_within_m: float = Field(default=2.0, gt=0)
        reach_within_m: float = Field(default=2.5, gt=0)
        still_for_s: float = Field(default=2.0, ge=0)
        min_walk_m: float = Field(default=2.0, ge=0)

    def __init__(self, params: Params, ctx: JudgeContext) -> None:
        self.p = params
        try:
            pose = ctx.semantic_map.pose_of(params.area)
            self.area: tuple[float, float] | None = (pose.x_m, pose.y_m)
        except UnknownPlace:
            self.area = None
        self.done = False
        self._reset()

    def _reset(self) -> None:
        self.walk_s = 0.0
        self.near_s = 0.0
        self.walk_m = 0.0
        self._last: tuple[float, float, float] | None = None  # t, x, y of the host
        self._still_since: float | None = None

    def on_step(self, truth: TruthView) -> str | None:
        if self.done or self.area is None:
            return None
        host = next(
            (h for h in getattr(truth, "people", ()) if h.spec.role == "host" and h.present),
            None,
        )
        if host is None:
            return None
        if not host.on_floor:  # seated or lying: a later walk starts afresh
            self._reset()
            return None
        t = truth.t_s
        rx, ry, _ = truth.robot_xyth()
        gap_m = math.hypot(host.x_m - rx, host.y_m - ry)
        last = self._last
        self._last = (t, host.x_m, host.y_m)
        if last is None:
            return None
        dt = t - last[0]
        step_m = math.hypot(host.x_m - last[1], host.y_m - last[2])
        speed = step_m / dt if dt > 0 else 0.0
        if speed > WALKING_MPS:
            self.walk_s += dt
            self.walk_m += step_m
            if gap_m <= self.p.follow_within_m:
                self.near_s += dt
        if speed > STILL_MPS:
            self._still_since = None
            return None
        ax, ay = self.area
        if math.hypot(host.x_m - ax, host.y_m - ay) > self.p.area_within_m:
            self._still_since = None
            return None
        if self._still_since is None:
            self._still_since = t
        if t - self._still_since < self.p.still_for_s - 1e-9 or self.walk_m < self.p.min_walk_m:
            return None
        share = self.near_s / self.walk_s if self.walk_s > 0 else 0.0
        robot_to_area = math.hypot(rx - ax, ry - ay)
        if (
            share >= self.p.min_share
            and gap_m <= self.p.end_within_m
            and robot_to_area <= self.p.reach_within_m
        ):
            self.done = True
            return (
                f"followed the host {self.walk_m:.1f} m to {self.p.area} (within "
                f"{self.p.follow_within_m:g} m {share:.0%} of the walk, ended {gap_m:.1f} m "
                "behind)"
            )
        return None
