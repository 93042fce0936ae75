"""2025's beverage table: look at the drinks, then tell the guest whether and where their
favourite drink stands (left, centre, right of the table, as seen facing it)."""

from __future__ import annotations

from executive.port import ActionHandle
from executive.skill import ExecutionResult
from executive.task import TaskContext
from skills.objects import FindObjectsOnTable, drink_position_sentence
from skills.speech import Say, speak
from tasks.receptionist.state import Reception


class TellDrinkPosition(Say):
    """Say where guest ``index``'s drink stands, from what ``look`` saw on the table; succeeds
    without a word when the drink is not known (it was not understood) or the table was not
    looked at."""

    def __init__(self, ctx: TaskContext, st: Reception, index: int, look: FindObjectsOnTable):
        super().__init__(ctx, "...", name=f"Tell guest {index + 1} where the drink is",
                         timeout_s=20.0)  # fmt: skip
        self.st, self.index, self.look = st, index, look
        self._silent = False

    def start(self) -> None:
        me = self.parts.base.pose()
        text = drink_position_sentence(
            self.st.guest(self.index).drink, self.look.objects, self.look.table, (me.x_m, me.y_m)
        )
        self._silent = text is None
        if text is not None:
            self.text = text
            super().start()

    def send(self) -> ActionHandle[None]:
        return speak(self.ctx, self.text)

    def step(self) -> ExecutionResult | None:
        if self._silent:
            return ExecutionResult.success("no drink or table to tell about")
        return super().step()
