"""Idioms: small functions returning py_trees subtrees that tasks compose.

Composites default to ``memory=True``: a task moves through its steps and a running step is
resumed, not re-entered from the first child, on the next tick. Times are measured on the
robot's clock (simulated time in a simulator), never on the wall clock.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import Status

from executive.skill import SkillBehaviour
from executive.task import TaskContext

SayFactory = Callable[[TaskContext, str], Behaviour]


def sequence(name: str, *children: Behaviour, memory: bool = True) -> py_trees.composites.Sequence:
    """Run ``children`` in order; fail at the first failure, succeed when all succeeded."""
    return py_trees.composites.Sequence(name, memory=memory, children=list(children))


def selector(name: str, *children: Behaviour, memory: bool = True) -> py_trees.composites.Selector:
    """Try ``children`` in priority order; succeed at the first success, fail if all fail.

    With ``memory=True`` a running child keeps running; with ``memory=False`` higher-priority
    children are re-checked every tick and pre-empt a running lower one.
    """
    return py_trees.composites.Selector(name, memory=memory, children=list(children))


def retry(child: Behaviour, attempts: int, name: str | None = None) -> Behaviour:
    """Run ``child`` up to ``attempts`` times in all until it succeeds.

    A failed attempt restarts ``child`` on the next tick; the decorator fails (with the
    child's failure) after the ``attempts``-th failure. ``attempts=1`` is a plain run.
    """
    if attempts < 1:
        raise ValueError(f"retry({child.name!r}): attempts must be >= 1, got {attempts}")
    return py_trees.decorators.Retry(name or f"Retry {child.name}", child, num_failures=attempts)


class RecoverAndRetry(py_trees.composites.Composite):
    """Children ``[primary, recovery]``: primary; if it fails, recovery, then primary again.

    - primary succeeds: SUCCESS (recovery never runs);
    - primary fails: recovery starts in the same tick;
    - recovery fails: FAILURE (primary is not tried again);
    - recovery succeeds: primary restarts in the same tick and its result is the result.

    So primary runs at most twice and recovery at most once per activation. Made with
    :func:`fallback_with_recovery`.
    """

    def __init__(self, name: str, primary: Behaviour, recovery: Behaviour) -> None:
        super().__init__(name, [primary, recovery])
        self._phase = 0  # 0: first primary, 1: recovery, 2: second primary

    def tick(self) -> Iterator[Behaviour]:
        primary, recovery = self.children
        if self.status is not Status.RUNNING:
            for child in self.children:
                if child.status is not Status.INVALID:
                    child.stop(Status.INVALID)
            self._phase = 0
            self.initialise()
        while True:
            child = recovery if self._phase == 1 else primary
            self.current_child = child
            yield from child.tick()
            st = child.status
            if st is Status.RUNNING:
                self.status = Status.RUNNING
                yield self
                return
            if self._phase == 0 and st is Status.FAILURE:
                self._phase = 1
                continue
            if self._phase == 1 and st is Status.SUCCESS:
                self._phase = 2
                continue
            self.feedback_message = child.feedback_message
            self.stop(st)
            yield self
            return


def fallback_with_recovery(
    primary: Behaviour, recovery: Behaviour, name: str | None = None
) -> Behaviour:
    """Try ``primary``; on failure run ``recovery`` and, if that succeeds, ``primary`` once more.

    The result is primary's first success, recovery's failure, or the second primary's
    result (see :class:`RecoverAndRetry` for the exact tick semantics).
    """
    return RecoverAndRetry(name or f"{primary.name} (with recovery)", primary, recovery)


def say_then(ctx: TaskContext, text: str, child: Behaviour, say_factory: SayFactory) -> Behaviour:
    """Say ``text`` (a behaviour from ``say_factory(ctx, text)``), then run ``child``.

    Fails if saying fails, without running ``child``.
    """
    return sequence(f"Say, then {child.name}", say_factory(ctx, text), child)


class ClockTimeout(py_trees.decorators.Decorator):
    """Fail when the child has been running for more than ``duration_s`` on the robot's clock.

    py_trees' own Timeout uses the wall clock, which is wrong in a simulator. The clock comes
    from ``ctx``, or (if ``ctx`` is None) from the context of the first skill in the subtree,
    found in ``setup()``. On timeout the child is stopped (INVALID: a skill cancels its
    handles) and the decorator fails with "timed out after N s".
    """

    def __init__(
        self, name: str, child: Behaviour, duration_s: float, ctx: TaskContext | None = None
    ) -> None:
        super().__init__(name=name, child=child)
        if not duration_s > 0:
            raise ValueError(f"timeout({child.name!r}): seconds must be > 0, got {duration_s!r}")
        self.duration_s = float(duration_s)
        self.ctx = ctx
        self._deadline_s = 0.0

    def setup(self, **kwargs: object) -> None:
        if self.ctx is None:
            self.ctx = next(
                (n.ctx for n in self.decorated.iterate() if isinstance(n, SkillBehaviour)), None
            )
            if self.ctx is None:
                raise ValueError(
                    f"timeout {self.name!r}: no skill below it to take the clock from; pass ctx"
                )

    def _context(self) -> TaskContext:
        if self.ctx is None:
            raise ValueError(f"timeout {self.name!r}: ticked before setup(); pass ctx")
        return self.ctx

    def initialise(self) -> None:
        self._deadline_s = self._context().now_s() + self.duration_s
        self.feedback_message = ""

    def update(self) -> Status:
        st = self.decorated.status
        if st is Status.RUNNING and self._context().now_s() > self._deadline_s:
            self.feedback_message = f"timed out after {self.duration_s:g} s"
            self.decorated.stop(Status.INVALID)
            return Status.FAILURE
        if st is Status.FAILURE:
            self.feedback_message = self.decorated.feedback_message
        return st


def timeout(
    child: Behaviour, seconds: float, ctx: TaskContext | None = None, name: str | None = None
) -> Behaviour:
    """Fail ``child`` if it runs longer than ``seconds`` [s] on the robot's clock.

    See :class:`ClockTimeout` for where the clock comes from.
    """
    return ClockTimeout(name or f"Timeout {child.name}", child, seconds, ctx)


__all__ = [
    "ClockTimeout",
    "RecoverAndRetry",
    "SayFactory",
    "fallback_with_recovery",
    "retry",
    "say_then",
    "selector",
    "sequence",
    "timeout",
]
