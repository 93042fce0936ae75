"""NavigateTo on a way blocked by something the map does not know: it waits and asks."""

from __future__ import annotations

from nav_sim import sim
from py_trees.common import Status

from executive import events
from skills.navigate import ASK_WAY_TEXT, NavigateTo

DOOR = "hallway_living_room"
OTHER_WAY = "entrance"  # closed too, the hallway's only other way out (round the outside)


def test_the_robot_waits_for_a_blocked_doorway_asks_for_the_way_and_goes_on() -> None:
    s = sim("apartment")
    w = s.sim_world
    w.set_door(DOOR, False)  # blocked: the robot's map has every doorway free
    w.set_door(OTHER_WAY, False)
    reopen_at = s.now() + 20.0

    def unblock() -> None:
        if s.now() >= reopen_at:
            w.set_door(DOOR, True)

    status = s.run(NavigateTo(s.ctx, "living_room"), max_s=80, each_tick=unblock)
    assert status is Status.SUCCESS
    waiting = [e for e in s.sink.of_kind(events.NAV_FEEDBACK) if e.data["state"] == "waiting"]
    asked = [e for e in s.sink.of_kind(events.SAID) if e.data["text"] == ASK_WAY_TEXT]
    assert waiting and waiting[0].t_s < reopen_at
    assert len(asked) >= 2 and all(
        b.t_s - a.t_s < 30.0 for a, b in zip(asked, asked[1:], strict=False)
    )


def test_a_way_that_stays_blocked_fails_after_the_wait_with_a_reason() -> None:
    s = sim("apartment")
    s.sim_world.set_door(DOOR, False)
    s.sim_world.set_door(OTHER_WAY, False)
    status = s.run(NavigateTo(s.ctx, "living_room"), max_s=80)
    assert status is Status.FAILURE
    assert "stayed blocked for 45 s" in s.sink.of_kind(events.NAV_RESULT)[-1].data["message"]
