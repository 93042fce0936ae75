"""The rulebook's general rules as skills: ask a person for help when a skill gives up (deus
ex machina), ask once for extra time saying how long, notice the time running out.

A help request is said loudly (``loud`` in the SAID event; a robot's speech adapter may raise
the volume) and names what is needed: "Excuse me! I need help to understand your name. ...".
Referees count each request with its penalty (the sheets' ``deus`` items).
"""

from __future__ import annotations

from typing import ClassVar

from executive import events
from executive.port import ActionHandle, Capability, GoalStatus
from executive.skill import ExecutionResult, HandleSkill, SkillBehaviour
from executive.task import TaskContext
from skills.speech import conversing, speak, speaking_time_s


class AskForHelp(HandleSkill):
    """Say loudly what help is needed (``need``: "understand your name", "find the guest"),
    with how to give it (``how``); succeeds once said."""

    requires: ClassVar[tuple[Capability, ...]] = (Capability.SPEECH_OUT,)

    def __init__(self, ctx: TaskContext, need: str, how: str = "", name: str | None = None) -> None:
        self.text = f"Excuse me! I need help to {need}. {how}".strip()
        super().__init__(name or f"Ask for help to {need}", ctx, 2.0 * speaking_time_s(self.text))
        self.need = need

    def send(self) -> ActionHandle[None]:
        self.ctx.emit(events.DEUS_EX_MACHINA, {"need": self.need, "text": self.text})
        return speak(self.ctx, self.text, loud=True)


class AskForExtraTime(SkillBehaviour):
    """Ask once for ``seconds`` of extra time, saying how long; fails if already asked.

    It waits for a pause in the conversation (no sentence being said, no answer being
    listened for; at most ``pause_within_s``) so as not to cut off the task's own sentence
    or talk over a guest's answer."""

    requires: ClassVar[tuple[Capability, ...]] = (Capability.SPEECH_OUT,)

    def __init__(
        self,
        ctx: TaskContext,
        seconds: float,
        name: str = "Ask for extra time",
        pause_within_s: float = 15.0,
    ) -> None:
        super().__init__(name, ctx, pause_within_s + 20.0)
        self.seconds = seconds
        self.pause_within_s = pause_within_s
        self._saying: ActionHandle[None] | None = None

    def start(self) -> None:
        self._saying = None

    def step(self) -> ExecutionResult | None:
        if self._saying is None:
            if conversing(self.ctx) and self.elapsed_s < self.pause_within_s:
                return None
            if not self.ctx.ask_extra_time(self.seconds):
                return ExecutionResult.failure("extra time was already asked for")
            minutes = self.seconds / 60.0
            text = f"I need more time. May I have {minutes:g} more minutes, please?"
            self._saying = self.track(speak(self.ctx, text))
            return None
        if not self._saying.status.done:
            return None
        if self._saying.status is not GoalStatus.SUCCEEDED:
            return ExecutionResult.failure(f"saying failed: {self._saying.message}")
        return ExecutionResult.success(f"asked for {self.seconds:g} s more")


class TimeRunningOut(SkillBehaviour):
    """Runs until at most ``margin_s`` of the task's time is left, then succeeds (put it in
    parallel with the task to stop it and leave the arena in time)."""

    def __init__(self, ctx: TaskContext, margin_s: float, name: str | None = None) -> None:
        super().__init__(name or f"Until {margin_s:g} s are left", ctx, float("inf"))
        self.margin_s = margin_s

    def step(self) -> ExecutionResult | None:
        left = self.ctx.time_left_s()
        if left <= self.margin_s:
            return ExecutionResult.success(f"{left:.0f} s left")
        return None
