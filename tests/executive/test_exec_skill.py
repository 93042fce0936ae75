"""The skill behaviour base: timeout, pre-emption, handle mapping, capability checks."""

from __future__ import annotations

import math

import py_trees
import pytest
from py_trees.common import Status

from executive.port import ActionHandle, CapabilityMissing, GoalStatus
from executive.skill import ExecutionResult, HandleSkill
from executive.task import ContextNotBound, TaskContext
from tests.executive.fakes import Drive, FakeRobot, Idle, bound_ctx, tick_until
from world_model.geometry import Pose2D


def test_execution_result() -> None:
    assert ExecutionResult.success().ok and ExecutionResult.success("x").message == "x"
    r = ExecutionResult.failure("no way")
    assert not r.ok and r.status == "FAILURE" and r.message == "no way"


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan])
def test_timeout_must_be_positive(bad: float) -> None:
    with pytest.raises(ValueError, match="timeout_s must be > 0"):
        Idle(TaskContext("t", "r"), timeout_s=bad)


def test_constructible_without_a_robot_but_setup_needs_one() -> None:
    skill = Drive(TaskContext("t", "r"), Pose2D(1.0, 0.0))
    assert skill.name == "Drive" and skill.status is Status.INVALID
    with pytest.raises(ContextNotBound):
        skill.setup()


def test_timeout_fails_with_reason_and_cancels_handles() -> None:
    robot = FakeRobot(nav_time_s=10.0)
    ctx = bound_ctx(robot)
    skill = Drive(ctx, Pose2D(5.0, 0.0), timeout_s=2.0)
    tree = py_trees.trees.BehaviourTree(skill)
    tree.setup()
    tick_until(tree, robot.clock, lambda: skill.status is not Status.RUNNING)
    assert skill.status is Status.FAILURE
    assert 2.0 < robot.clock.now_s() <= 2.1 + 1e-9
    assert skill.feedback_message.startswith("timed out after 2 s (")
    assert "s to go" in skill.feedback_message  # the last feedback is in the reason
    assert skill.result is not None and not skill.result.ok
    assert skill.result.message == skill.feedback_message
    assert robot.base is not None and robot.base.cancels == 1
    assert robot.base.handles[0].status is GoalStatus.CANCELLED
    assert skill.preempts == 0  # a timeout is a failure, not a pre-emption


class Toggle(py_trees.behaviour.Behaviour):
    """FAILURE until ``on`` is set, then SUCCESS."""

    def __init__(self) -> None:
        super().__init__("Toggle")
        self.on = False

    def update(self) -> Status:
        return Status.SUCCESS if self.on else Status.FAILURE


def test_preemption_by_higher_priority_cancels_navigation() -> None:
    robot = FakeRobot(nav_time_s=10.0)
    ctx = bound_ctx(robot)
    guard = Toggle()
    drive = Drive(ctx, Pose2D(5.0, 0.0))
    root = py_trees.composites.Selector("Root", memory=False, children=[guard, drive])
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup()
    for _ in range(3):
        tree.tick()
        robot.clock.advance(0.1)
    assert drive.status is Status.RUNNING
    handle = robot.base.handles[0]  # type: ignore[union-attr]
    assert handle.status is GoalStatus.ACTIVE
    guard.on = True
    tree.tick()
    assert root.status is Status.SUCCESS
    assert drive.status is Status.INVALID
    assert drive.preempts == 1
    assert handle.status is GoalStatus.CANCELLED
    assert robot.base.cancels == 1  # type: ignore[union-attr]


def test_stopping_the_tree_cancels_and_calls_on_preempt_once() -> None:
    robot = FakeRobot(nav_time_s=10.0)
    drive = Drive(bound_ctx(robot), Pose2D(5.0, 0.0))
    root = py_trees.decorators.PassThrough("Pass", drive)
    root.setup_with_descendants()
    root.tick_once()
    assert drive.status is Status.RUNNING
    root.stop(Status.INVALID)  # the decorator stops its child: terminate(INVALID)
    assert drive.preempts == 1
    assert robot.base.cancels == 1  # type: ignore[union-attr]
    root.stop(Status.INVALID)  # stopping an already stopped skill again is harmless
    assert drive.preempts == 1 and robot.base.cancels == 1  # type: ignore[union-attr]


def test_reset_of_a_finished_skill_is_not_a_preemption() -> None:
    robot = FakeRobot(nav_time_s=0.5)
    drive = Drive(bound_ctx(robot), Pose2D(1.0, 0.0))
    tree = py_trees.trees.BehaviourTree(drive)
    tree.setup()
    tick_until(tree, robot.clock, lambda: drive.status is Status.SUCCESS)
    drive.stop(Status.INVALID)
    assert drive.preempts == 0 and robot.base.cancels == 0  # type: ignore[union-attr]


class Manual(HandleSkill):
    """Follows a handle the test controls; can customise the result."""

    def __init__(self, ctx: TaskContext, custom: bool = False) -> None:
        super().__init__("Manual", ctx, 100.0)
        self.custom = custom
        self.sent: list[ActionHandle[None]] = []

    def send(self) -> ActionHandle[None]:
        h: ActionHandle[None] = ActionHandle("manual")
        self.sent.append(h)
        return h

    def on_result(self, handle: ActionHandle[None]) -> ExecutionResult:
        if self.custom and handle.status is GoalStatus.FAILED:
            return ExecutionResult.success("failure is fine here")
        return super().on_result(handle)


@pytest.mark.parametrize(
    ("finish", "status", "message"),
    [
        (lambda h: h.succeed(message="done"), Status.SUCCESS, "done"),
        (lambda h: h.fail("blocked by a chair"), Status.FAILURE, "blocked by a chair"),
        (lambda h: h.cancel(), Status.FAILURE, "cancelled"),
    ],
)
def test_handle_skill_maps_statuses(finish, status: Status, message: str) -> None:  # type: ignore[no-untyped-def]
    skill = Manual(bound_ctx(FakeRobot()))
    skill.tick_once()
    assert skill.status is Status.RUNNING and len(skill.sent) == 1
    skill.sent[0].feedback("half way")
    skill.tick_once()
    assert skill.status is Status.RUNNING and skill.feedback_message == "half way"
    finish(skill.sent[0])
    skill.tick_once()
    assert skill.status is status
    assert skill.feedback_message == message
    assert skill.result is not None and skill.result.ok == (status is Status.SUCCESS)
    assert len(skill.sent) == 1  # one command per run


def test_handle_skill_on_result_hook_and_restart() -> None:
    skill = Manual(bound_ctx(FakeRobot()), custom=True)
    skill.tick_once()
    skill.sent[0].fail("nobody there")
    skill.tick_once()
    assert skill.status is Status.SUCCESS and skill.feedback_message == "failure is fine here"
    skill.tick_once()  # a new run sends a new command
    assert len(skill.sent) == 2 and skill.status is Status.RUNNING and skill.result is None


def test_handle_skill_without_send_says_so() -> None:
    skill = HandleSkill("Nothing", bound_ctx(FakeRobot()), 1.0)
    with pytest.raises(NotImplementedError, match="HandleSkill must implement send"):
        skill.tick_once()


def test_missing_capability_fails_setup_naming_the_part() -> None:
    robot = FakeRobot(parts=("speech_out",))
    drive = Drive(bound_ctx(robot), Pose2D(1.0, 0.0))
    with pytest.raises(CapabilityMissing, match="lacks: base"):
        drive.setup()
    tree = py_trees.trees.BehaviourTree(py_trees.composites.Sequence("S", True, [drive]))
    with pytest.raises(CapabilityMissing, match="fakebot"):
        tree.setup()


def test_active_tracked_handles_are_cancelled_when_the_skill_ends() -> None:
    robot = FakeRobot()

    class Two(Idle):
        def start(self) -> None:
            super().start()
            self.a: ActionHandle[None] = self.track(ActionHandle("a"))
            self.b: ActionHandle[None] = self.track(ActionHandle("b"))

        def step(self) -> ExecutionResult | None:
            return ExecutionResult.success("a is enough") if self.a.status.done else None

    skill = Two(bound_ctx(robot), "Two")
    skill.tick_once()
    skill.a.succeed()
    skill.tick_once()
    assert skill.status is Status.SUCCESS
    assert skill.a.status is GoalStatus.SUCCEEDED and skill.b.status is GoalStatus.CANCELLED


def test_elapsed_and_feedback_helpers() -> None:
    robot = FakeRobot()
    skill = Idle(bound_ctx(robot))
    skill.tick_once()
    robot.clock.advance(1.25)
    assert skill.elapsed_s == pytest.approx(1.25)
    skill.feedback("thinking")
    assert skill.feedback_message == "thinking"
    skill.stop(Status.INVALID)
    skill.tick_once()  # a new run clears the old feedback
    assert skill.feedback_message == "" and skill.starts == 2 and skill.elapsed_s == 0.0
