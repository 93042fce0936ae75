"""The ``followed_host`` judge on a hand-made ground truth: a host walking 6 m east at
0.7 m/s to the drop area at (6, 0), and a robot that follows, lags or stays behind."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Any

from sim_adapters.sim.judges_follow import FollowedHost
from world_model.places import UnknownPlace

DT = 0.1


class _Map:
    def __init__(self, has_area: bool) -> None:
        self.has_area = has_area

    def pose_of(self, name: str) -> Any:
        if not self.has_area or name != "bag_drop":
            raise UnknownPlace(name)
        return SimpleNamespace(x_m=6.0, y_m=0.0, theta_rad=0.0)


@dataclass
class Truth:
    people: list[Any] = field(default_factory=list)
    xyth: tuple[float, float, float] = (0.0, 0.0, 0.0)
    t_s: float = 0.0

    def robot_xyth(self) -> tuple[float, float, float]:
        return self.xyth

    def robot_speed(self) -> tuple[float, float]:
        return (0.0, 0.0)


def _run(robot_x: Any, has_area: bool = True, **params: Any) -> list[tuple[float, str]]:
    """Host seated for 2 s, then walking 0.7 m/s from x = 0 to 6, then still for 10 s; the
    robot at ``robot_x(t, host_x)`` on the same line. Awards as (t, note)."""
    judge = FollowedHost(
        FollowedHost.Params(**params), SimpleNamespace(semantic_map=_Map(has_area))
    )
    host = SimpleNamespace(
        id="host", spec=SimpleNamespace(role="host"), x_m=0.0, y_m=0.0, present=True,
        on_floor=False,
    )  # fmt: skip
    truth = Truth(people=[host])
    notes = []
    for k in range(int(22.0 / DT)):
        t = k * DT
        truth.t_s = t
        host.on_floor = t >= 2.0
        host.x_m = min(6.0, max(0.0, 0.7 * (t - 2.0)))
        truth.xyth = (robot_x(t, host.x_m), 0.0, 0.0)
        note = judge.on_step(truth)
        if note is not None:
            notes.append((t, note))
    return notes


def test_a_robot_1_2_m_behind_all_the_way_earns_it_once_after_the_host_stood_2_s() -> None:
    notes = _run(lambda t, hx: hx - 1.2)
    assert len(notes) == 1
    t, note = notes[0]
    arrive_s = 2.0 + 6.0 / 0.7
    assert arrive_s + 2.0 <= t <= arrive_s + 2.0 + 2 * DT
    assert "followed the host 6.0 m to bag_drop" in note and "100%" in note


def test_a_robot_that_stays_where_it_was_does_not() -> None:
    assert _run(lambda t, hx: -1.2) == []


def test_a_robot_that_lags_most_of_the_walk_does_not_even_if_it_catches_up() -> None:
    # 4 m behind until the host arrives, then 1.2 m behind: near for 0 % of the walk
    assert _run(lambda t, hx: hx - 4.0 if hx < 6.0 else 4.8) == []


def test_a_robot_that_ends_too_far_from_the_host_does_not() -> None:
    assert _run(lambda t, hx: hx - 2.5, follow_within_m=3.0) == []


def test_without_the_drop_area_nothing_is_earned_and_nothing_fails() -> None:
    assert _run(lambda t, hx: hx - 1.2, has_area=False) == []
