"""The skill behaviour base: the py_trees lifecycle with a timeout and a typed result.

Every skill is a :class:`SkillBehaviour`. Its lifecycle is py_trees':

- ``__init__``: configuration only, so trees can be built and rendered without a robot;
- ``setup()``: checks the robot has the parts in :attr:`SkillBehaviour.requires`
  (:class:`~executive.port.CapabilityMissing` names what is missing), then ``on_setup()``;
- ``initialise()``: each time the skill starts, records the start time on the robot's clock
  and calls ``start()``;
- ``update()``: fails once ``timeout_s`` has passed, otherwise calls ``step()``, which returns
  ``None`` (still running) or an :class:`ExecutionResult`; it never blocks;
- ``terminate()``: cancels the skill's tracked :class:`~executive.port.ActionHandle` s that are
  still active; when the skill was pre-empted while running, also calls ``on_preempt()``.

Skills reach the robot's parts through ``self.parts`` (typed, never ``None``).
Subclasses implement the hooks ``on_setup()``, ``start()``, ``step()``, ``on_preempt()`` and
``timeout_reason()``; :class:`HandleSkill` covers the common case of one port command.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar, Literal

import py_trees
from py_trees.common import Status

from executive.port import ActionHandle, Capability, GoalStatus, Parts, require
from executive.task import TaskContext

_RUNNING = Status.RUNNING
_SUCCESS = Status.SUCCESS
_FAILURE = Status.FAILURE
_INVALID = Status.INVALID
_ACTIVE = GoalStatus.ACTIVE


@dataclass(frozen=True, slots=True)
class ExecutionResult:
    """How a skill ended: ``SUCCESS`` or ``FAILURE`` with a message (the reason on failure)."""

    status: Literal["SUCCESS", "FAILURE"]
    message: str = ""

    @classmethod
    def success(cls, msg: str = "") -> ExecutionResult:
        return cls("SUCCESS", msg)

    @classmethod
    def failure(cls, reason: str) -> ExecutionResult:
        return cls("FAILURE", reason)

    @property
    def ok(self) -> bool:
        return self.status == "SUCCESS"


class SkillBehaviour(py_trees.behaviour.Behaviour):
    """Base class of every skill (see the module docstring for the lifecycle).

    Class attributes:
        requires: the robot parts the skill needs, checked in ``setup()``.
        waits_for_people: True for skills that wait on a person or the referee (the door to
            open, a spoken command); the runner's no-progress rule does not count that time.

    Attributes:
        ctx: the task context (robot, world model, event sink once bound).
        timeout_s: the skill fails when it has run longer than this [s] (may be ``inf``).
        result: the :class:`ExecutionResult` of the last run, ``None`` while running.
        feedback_message: py_trees' feedback; what the skill is doing while running, the
            reason after a failure.
    """

    requires: ClassVar[tuple[Capability, ...]] = ()
    waits_for_people: ClassVar[bool] = False

    def __init__(self, name: str, ctx: TaskContext, timeout_s: float) -> None:
        super().__init__(name)
        if not timeout_s > 0:  # also rejects NaN
            raise ValueError(f"skill {name!r}: timeout_s must be > 0, got {timeout_s!r}")
        self.ctx = ctx
        self.timeout_s = float(timeout_s)
        self.result: ExecutionResult | None = None
        self._handles: list[ActionHandle[Any]] = []
        self._started_s = 0.0

    # ------------------------------------------------------------------ py_trees lifecycle
    def setup(self, **kwargs: Any) -> None:
        """Check the robot's parts (raises CapabilityMissing), then ``on_setup()``."""
        require(self.ctx.robot, *self.requires)
        self.on_setup()

    def initialise(self) -> None:
        self.result = None
        self._handles.clear()
        self.feedback_message = ""
        self._started_s = self.ctx.now_s()
        self.start()

    def update(self) -> Status:
        if self.ctx.now_s() - self._started_s > self.timeout_s:
            self.cancel_handles()
            r = ExecutionResult.failure(self.timeout_reason())
        else:
            r = self.step()
            if r is None:
                return _RUNNING
        self.result = r
        self.feedback_message = r.message
        return _SUCCESS if r.status == "SUCCESS" else _FAILURE

    def terminate(self, new_status: Status) -> None:
        """Cancel tracked handles still active; call ``on_preempt()`` if stopped while running.

        py_trees calls this when the skill finishes (SUCCESS, FAILURE) and when it is reset or
        pre-empted (INVALID: a higher-priority branch took over, a decorator timed out, the
        runner stopped the tree). Only the last counts as a pre-emption.
        """
        if self._handles:
            self.cancel_handles()
        if new_status is _INVALID and self.status is _RUNNING:
            self.on_preempt()

    # ------------------------------------------------------------------ helpers
    def track(self, handle: ActionHandle[Any]) -> ActionHandle[Any]:
        """Own ``handle``: it is cancelled if still active when the skill ends or is stopped."""
        self._handles.append(handle)
        return handle

    def cancel_handles(self) -> None:
        """Cancel every tracked handle that is still active."""
        for h in self._handles:
            if h.status is _ACTIVE:
                h.cancel()

    def feedback(self, msg: str) -> None:
        """Say what the skill is doing (shown while running, used in the timeout reason)."""
        self.feedback_message = msg

    @property
    def parts(self) -> Parts:
        """The robot's parts, typed: ``self.parts.base`` is a Base, never None (a part the robot
        lacks raises CapabilityMissing; declare what the skill needs in ``requires``)."""
        return Parts(self.ctx.robot)

    @property
    def elapsed_s(self) -> float:
        """Time since the skill started [s] on the robot's clock."""
        return self.ctx.now_s() - self._started_s

    # ------------------------------------------------------------------ hooks
    def on_setup(self) -> None:
        """One-off checks after the capability check (the context is bound)."""

    def start(self) -> None:
        """Begin a run: send commands (``track`` their handles), reset state."""

    def step(self) -> ExecutionResult | None:
        """Advance without blocking: ``None`` while running, else the result."""
        return None

    def on_preempt(self) -> None:
        """Clean up after being stopped while running (tracked handles are already cancelled)."""

    def timeout_reason(self) -> str:
        """The failure reason when ``timeout_s`` passes; includes the last feedback."""
        text = f"timed out after {self.timeout_s:g} s"
        if self.feedback_message:
            text += f" ({self.feedback_message})"
        return text


class HandleSkill(SkillBehaviour):
    """A skill that sends ONE port command when it starts and follows its handle.

    Subclasses implement :meth:`send`. The handle maps to the skill's status: ACTIVE is
    running (the handle's message is the feedback), SUCCEEDED is success, FAILED and
    CANCELLED are failures with the handle's message; override :meth:`on_result` to change
    the mapping of a finished handle.
    """

    def __init__(self, name: str, ctx: TaskContext, timeout_s: float) -> None:
        super().__init__(name, ctx, timeout_s)
        self.handle: ActionHandle[Any] | None = None

    def send(self) -> ActionHandle[Any]:
        """Send the command and return its handle."""
        raise NotImplementedError(f"{type(self).__name__} must implement send()")

    def start(self) -> None:
        self.handle = self.track(self.send())

    def step(self) -> ExecutionResult | None:
        h = self.handle
        assert h is not None  # set in start()
        if h.status is _ACTIVE:
            msg = h.message
            if msg and msg != self.feedback_message:
                self.feedback_message = msg
            return None
        return self.on_result(h)

    def on_result(self, handle: ActionHandle[Any]) -> ExecutionResult:
        """Map a finished handle to the skill's result."""
        if handle.status is GoalStatus.SUCCEEDED:
            return ExecutionResult.success(handle.message)
        return ExecutionResult.failure(
            handle.message or f"{handle.kind} {handle.status.value.lower()}"
        )
