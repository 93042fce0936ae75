"""2026's last part: the bag the robot cannot take (it has no arm), and following the host to
the bag drop area.

The robot goes within talking distance of the host (from the host's people-model track),
looks at them, says why it does not take the bag and asks to be shown the way to the bag drop
area, then follows the host's track (:class:`skills.follow.FollowPerson`) until the host
stops there. Only perception: the host's track id is what the robot identified during the
introductions (:class:`tasks.receptionist.host.IdentifyHost`), never the scenario.
"""

from __future__ import annotations

import math

from executive.port import Pose2D
from executive.task import TaskContext
from skills.follow import FollowPerson
from skills.navigate import NavigateTo
from tasks.receptionist.state import Person, Reception, head_of

ASK_DISTANCE_M = 1.8
"""How near the host the robot goes before asking (well within earshot, and out of the
host's way when they stand up) [m]."""


def ask_for_the_way(st: Reception) -> str:
    """The request: why the robot does not take the bag, and to be shown the drop area."""
    name = st.host.name
    who = f"{name}, " if name else ""
    return (
        f"{who}I cannot take the bag myself, because I have no arm. "
        "Please show me the way to the bag drop area, I will follow you."
    )


class GoNearPerson(NavigateTo):
    """Drive to :data:`ASK_DISTANCE_M` from ``person``'s track, facing them (stays put when
    already nearer, or when the robot has no track of them)."""

    def __init__(self, ctx: TaskContext, person: Person, name: str) -> None:
        super().__init__(ctx, Pose2D(0.0, 0.0, 0.0), name=name, tolerance_m=0.3)
        self.person = person

    def start(self) -> None:
        head = head_of(self.ctx, self.person)
        pose = self.parts.base.pose()
        self.target = pose
        if head is not None:
            dx, dy = pose.x_m - head.x_m, pose.y_m - head.y_m
            d = max(math.hypot(dx, dy), 1e-6)
            stand = min(ASK_DISTANCE_M, d)
            x, y = head.x_m + dx / d * stand, head.y_m + dy / d * stand
            self.target = Pose2D(x, y, math.atan2(-dy, -dx))
        super().start()


class FollowHost(FollowPerson):
    """Follow the host's track (the one the robot identified)."""

    def __init__(self, ctx: TaskContext, st: Reception) -> None:
        def retarget(track_id: int) -> None:
            st.host.track_id = track_id

        super().__init__(
            ctx, lambda: st.host.track_id, name="Follow the host", on_retarget=retarget
        )
