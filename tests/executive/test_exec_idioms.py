"""Idioms: retry counts, fallback_with_recovery semantics, composites' memory, timeout."""

from __future__ import annotations

import py_trees
import pytest
from py_trees.behaviour import Behaviour
from py_trees.common import Status

from executive.idioms import (
    fallback_with_recovery,
    retry,
    say_then,
    selector,
    sequence,
    timeout,
)
from executive.task import TaskContext
from tests.executive.fakes import FakeRobot, Idle, Scripted, bound_ctx, tick_until


def run(root: Behaviour, robot: FakeRobot, dt_s: float = 0.1) -> int:
    tree = py_trees.trees.BehaviourTree(root)
    tree.setup()
    return tick_until(tree, robot.clock, lambda: root.status is not Status.RUNNING, dt_s)


@pytest.mark.parametrize(("results", "attempts", "status", "starts"), [
    ("FFFF", 3, Status.FAILURE, 3),
    ("FS", 3, Status.SUCCESS, 2),
    ("S", 3, Status.SUCCESS, 1),
    ("FS", 1, Status.FAILURE, 1),
])  # fmt: skip
def test_retry_counts_attempts(results: str, attempts: int, status: Status, starts: int) -> None:
    robot = FakeRobot()
    child = Scripted(bound_ctx(robot), list(results), after_s=0.2)
    root = retry(child, attempts)
    run(root, robot)
    assert root.status is status
    assert child.starts == starts


def test_retry_rejects_zero_attempts() -> None:
    with pytest.raises(ValueError, match="attempts must be >= 1"):
        retry(Idle(TaskContext("t", "r")), 0)


@pytest.mark.parametrize(("primary", "recovery", "status", "p_starts", "r_starts"), [
    ("S", "S", Status.SUCCESS, 1, 0),   # primary works: recovery never runs
    ("FS", "S", Status.SUCCESS, 2, 1),  # recovery, then primary once more
    ("FF", "S", Status.FAILURE, 2, 1),  # primary fails again: no second recovery
    ("FS", "F", Status.FAILURE, 1, 1),  # recovery fails: primary is not retried
])  # fmt: skip
def test_fallback_with_recovery_semantics(
    primary: str, recovery: str, status: Status, p_starts: int, r_starts: int
) -> None:
    robot = FakeRobot()
    ctx = bound_ctx(robot)
    p = Scripted(ctx, list(primary), name="Primary", after_s=0.3)
    r = Scripted(ctx, list(recovery), name="Recovery", after_s=0.3)
    root = fallback_with_recovery(p, r)
    run(root, robot)
    assert root.status is status
    assert (p.starts, r.starts) == (p_starts, r_starts)
    if status is Status.FAILURE:
        last = r if recovery == "F" else p
        assert root.feedback_message == last.feedback_message
        assert root.tip() is last


def test_fallback_with_recovery_restarts_when_entered_again() -> None:
    robot = FakeRobot()
    ctx = bound_ctx(robot)
    p = Scripted(ctx, ["F", "F", "S"], name="Primary")
    r = Scripted(ctx, ["S", "S"], name="Recovery")
    root = fallback_with_recovery(p, r, name="Try hard")
    assert root.name == "Try hard"
    root.tick_once()  # same tick: primary fails, recovery succeeds, primary fails
    assert root.status is Status.FAILURE and (p.starts, r.starts) == (2, 1)
    root.tick_once()  # a new activation starts from the primary again
    assert root.status is Status.SUCCESS and (p.starts, r.starts) == (3, 1)


def test_fallback_preemption_stops_the_running_child() -> None:
    robot = FakeRobot()
    ctx = bound_ctx(robot)
    p = Scripted(ctx, ["F"], name="Primary")
    r = Idle(ctx, name="Recovery")
    root = fallback_with_recovery(p, r)
    root.tick_once()
    assert root.status is Status.RUNNING and r.status is Status.RUNNING
    root.stop(Status.INVALID)
    assert r.preempts == 1 and p.status is Status.INVALID


def test_sequence_and_selector_have_memory_by_default() -> None:
    ctx = TaskContext("t", "r")
    seq = sequence("Seq", Idle(ctx, "a"), Idle(ctx, "b"))
    sel = selector("Sel", Idle(ctx, "c"))
    assert isinstance(seq, py_trees.composites.Sequence) and seq.memory
    assert isinstance(sel, py_trees.composites.Selector) and sel.memory
    assert [c.name for c in seq.children] == ["a", "b"]
    assert not sequence("S", memory=False).memory


def test_say_then_says_first() -> None:
    robot = FakeRobot()
    ctx = bound_ctx(robot)
    made: list[tuple[TaskContext, str]] = []

    def say_factory(c: TaskContext, text: str) -> Behaviour:
        made.append((c, text))
        return Scripted(c, ["S"], name=f"Say {text}", after_s=0.5)

    child = Scripted(ctx, ["S"], name="Child")
    root = say_then(ctx, "hello", child, say_factory)
    assert made == [(ctx, "hello")]
    root.tick_once()
    assert root.children[0].status is Status.RUNNING and child.starts == 0
    robot.clock.advance(0.5)
    root.tick_once()
    assert root.status is Status.SUCCESS and child.starts == 1


def test_say_then_skips_the_child_when_saying_fails() -> None:
    ctx = bound_ctx(FakeRobot())
    child = Idle(ctx, "Child")
    root = say_then(ctx, "hi", child, lambda c, t: Scripted(c, ["F"], name="Say"))
    root.tick_once()
    assert root.status is Status.FAILURE and child.starts == 0


def test_timeout_uses_the_robot_clock() -> None:
    robot = FakeRobot()
    child = Idle(bound_ctx(robot), "Forever")
    root = timeout(child, 1.0)  # the clock is found on the skill below
    run(root, robot)
    assert root.status is Status.FAILURE
    assert root.feedback_message == "timed out after 1 s"
    assert 1.0 < robot.clock.now_s() <= 1.1 + 1e-9
    assert child.preempts == 1 and child.status is Status.INVALID


def test_timeout_passes_the_child_result_through() -> None:
    robot = FakeRobot()
    ctx = bound_ctx(robot)
    child = Scripted(ctx, ["F"], name="Quick", after_s=0.2)
    root = timeout(child, 5.0, ctx=ctx)
    run(root, robot)
    assert root.status is Status.FAILURE
    assert root.feedback_message == child.feedback_message == "Quick run 1 failed"


def test_timeout_needs_a_clock() -> None:
    root = timeout(py_trees.behaviours.Running("plain"), 1.0)
    with pytest.raises(ValueError, match="no skill below it"):
        py_trees.trees.BehaviourTree(root).setup()
    with pytest.raises(ValueError, match="seconds must be > 0"):
        timeout(py_trees.behaviours.Running("plain"), 0.0)
