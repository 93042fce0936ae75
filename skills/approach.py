"""ApproachSocially: drive to where a person can comfortably be talked to (seed 001).

The goal comes from :func:`skills.navigation.approach.choose_goal` on the robot's social
costmap (the target's own proxemic layer left out, everyone else's kept), the person from
the people model. While the robot drives, the goal is recomputed whenever the person has
moved more than ``replan_moved_m`` or turned more than ``replan_turned_rad`` since it was
chosen (checked every ``check_period_s``). The skill ends facing the person, or fails with
the reason no goal is admissible, or the driving fails, or the robot has made no progress
for ``stall_s`` (:class:`~skills.driving.StallWatch`).
"""

from __future__ import annotations

import math
from typing import ClassVar

from executive import events
from executive.port import Capability, Pose2D
from executive.skill import ExecutionResult, SkillBehaviour
from executive.task import TaskContext
from skills.driving import NAV_STALL_S, SocialDriver, StallWatch
from skills.navigate import PersonRef, describe, find_person
from skills.navigation.approach import DEFAULT, ApproachGoal, ApproachWeights, choose_goal
from skills.navigation.people_view import person_state
from skills.navigation.planner import Plan
from skills.navigation.proxemics import PersonState


class ApproachSocially(SkillBehaviour):
    """Approach ``person`` (a track id or a name) and stop facing them (see the module)."""

    requires: ClassVar[tuple[Capability, ...]] = (Capability.BASE,)

    def __init__(
        self,
        ctx: TaskContext,
        person: PersonRef,
        *,
        weights: ApproachWeights = DEFAULT,
        name: str | None = None,
        timeout_s: float = 90.0,
        check_period_s: float = 1.0,
        replan_moved_m: float = 0.3,
        replan_turned_rad: float = 0.5,
        stall_s: float = NAV_STALL_S,
    ) -> None:
        super().__init__(name or f"Approach {describe(person)}", ctx, timeout_s)
        self.watch = StallWatch(stall_s)
        self.person = person
        self.weights = weights
        self.check_period_s = check_period_s
        self.replan_moved_m = replan_moved_m
        self.replan_turned_rad = replan_turned_rad
        self.driver: SocialDriver | None = None
        self.goal: ApproachGoal | None = None
        self.goals_chosen = 0
        self._basis: PersonState | None = None
        self._last_check_s = -math.inf
        self._failed: str | None = None

    def start(self) -> None:
        if self.driver is None:
            self.driver = SocialDriver(self.ctx, self.track)
        self.driver.replans = 0
        self.goal, self._basis, self.goals_chosen = None, None, 0
        self._last_check_s = self.ctx.now_s()
        self.watch.restart(self.parts.base.pose(), self._last_check_s)
        self._failed = self._choose_and_drive("start")

    def _target(self) -> PersonState | str:
        track = find_person(self.ctx, self.person)
        if track is None:
            return f"{describe(self.person)} is not in the people model"
        if track.expired(self.ctx.now_s()):
            return f"{describe(self.person)} has not been seen for {track.ttl_s:.0f} s"
        return person_state(track)

    def _choose_and_drive(self, why: str) -> str | None:
        assert self.driver is not None
        target = self._target()
        if isinstance(target, str):
            return target
        cm = self.driver.refresh()
        pose = self.parts.base.pose()
        goal, _ = choose_goal(cm, (pose.x_m, pose.y_m), target, self.weights)
        if not isinstance(goal, ApproachGoal):
            return f"no approach goal: {goal.reason}"
        self.goal, self._basis = goal, target
        self.goals_chosen += 1
        self.ctx.emit(
            events.APPROACH,
            {"person": target.id, "goal": [goal.x_m, goal.y_m, goal.theta_rad],
             "terms": goal.terms(), "why": why},
        )  # fmt: skip
        self.ctx.emit(
            events.NAV_GOAL,
            {"x_m": goal.x_m, "y_m": goal.y_m, "theta_rad": goal.theta_rad, "kind": "approach",
             "target": None},
        )  # fmt: skip
        path = goal.path_m.copy()
        if len(path):
            path[0] = (pose.x_m, pose.y_m)
        plan = Plan(path, goal.path_length_m, goal.path_cost_m)
        pose_goal = Pose2D(goal.x_m, goal.y_m, goal.theta_rad)
        return self.driver.drive(pose_goal, why, plan, exclude_ids=(target.id,))

    def _moved(self) -> str | None:
        target, basis = self._target(), self._basis
        if isinstance(target, str) or basis is None:
            return None
        moved = math.hypot(target.x_m - basis.x_m, target.y_m - basis.y_m)
        if moved > self.replan_moved_m:
            return f"the person moved {moved:.2f} m"
        if target.heading_rad is not None and basis.heading_rad is not None:
            turned = abs(
                (target.heading_rad - basis.heading_rad + math.pi) % (2 * math.pi) - math.pi
            )
            if turned > self.replan_turned_rad:
                return f"the person turned {math.degrees(turned):.0f} deg"
        return None

    def step(self) -> ExecutionResult | None:
        if self._failed is not None:
            return ExecutionResult.failure(self._failed)
        assert self.driver is not None
        now = self.ctx.now_s()
        self.watch.note_pose(self.parts.base.pose(), now)
        if now - self._last_check_s >= self.check_period_s:
            self._last_check_s = now
            why = self._moved()
            if why is not None:
                self.ctx.emit(events.NAV_FEEDBACK, {"state": "replanned", "message": why})
                failed = self._choose_and_drive(why)
                if failed is not None:
                    return ExecutionResult.failure(failed)
        state = self.driver.poll()
        if state == "running":
            self.feedback(f"approaching {describe(self.person)}")
            stalled = self.watch.stalled(now)
            if stalled is None:
                return None
            self.driver.cancel()
            state = stalled
        if state != "arrived":
            self.ctx.emit(events.NAV_RESULT, {"status": "FAILED", "message": state})
            return ExecutionResult.failure(f"approach failed: {state}")
        self.ctx.emit(events.NAV_RESULT, {"status": "SUCCEEDED", "message": "goal reached"})
        return self._check_arrival()

    def _check_arrival(self) -> ExecutionResult:
        target = self._target()
        if isinstance(target, str):
            return ExecutionResult.failure(f"arrived, but {target}")
        pose = self.parts.base.pose()
        d = math.hypot(target.x_m - pose.x_m, target.y_m - pose.y_m)
        facing = math.atan2(target.y_m - pose.y_m, target.x_m - pose.x_m)
        off = abs((facing - pose.theta_rad + math.pi) % (2 * math.pi) - math.pi)
        g = self.goal
        assert g is not None
        return ExecutionResult.success(
            f"stopped {d:.2f} m from {describe(self.person)}, {math.degrees(off):.0f} deg off "
            f"facing them (psi {g.psi:.2f}: d {g.distance_m:.2f} m, alpha "
            f"{g.alpha_rad:.2f} rad, path {g.path_length_m:.1f} m, "
            f"{'out of' if g.out_of_view else 'in'} view)"
        )

    def on_preempt(self) -> None:
        if self.driver is not None:
            self.driver.cancel()
