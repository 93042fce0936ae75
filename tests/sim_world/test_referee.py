"""The referee's judges on a hand-made arena and a scripted robot trajectory."""

from __future__ import annotations

from pathlib import Path

import pytest

from executive.adapter import AdapterError
from executive.events import SCORE, ListSink
from executive.scoring import ScoreSheet, load_score_sheet
from sim_adapters.sim.referee import (
    Judge,
    JudgeError,
    JudgeParams,
    JudgeRegistry,
    SimReferee,
    default_registry,
    referee_heard,
)
from world_model.geometry import Pose2D
from world_model.places import Door, NamedLocation, Room, SemanticMap

ROOT = Path(__file__).resolve().parents[2]


def arena() -> SemanticMap:
    """Hall [0, 5] x [0, 4] and living room [5, 10] x [0, 4]; doors on the outer walls."""
    return SemanticMap(
        rooms=[
            Room("hall", ((0, 0), (5, 0), (5, 4), (0, 4))),
            Room("living", ((5, 0), (10, 0), (10, 4), (5, 4))),
        ],
        doors=[
            Door("entrance", (0.0, 1.5), (0.0, 2.5), ("outside", "hall")),
            Door("inner", (5.0, 1.5), (5.0, 2.5), ("hall", "living")),
            Door("exit", (10.0, 2.5), (10.0, 1.5), ("living", "outside")),
        ],
        locations=[NamedLocation("inspection_point", Pose2D(3.0, 2.0, 0.0), "hall")],
    )


class Truth:
    """A minimal TruthView the tests drive by hand."""

    def __init__(self) -> None:
        self.t_s = 0.0
        self.pose = (0.0, 0.0, 0.0)
        self.speed = (0.0, 0.0)

    def robot_xyth(self) -> tuple[float, float, float]:
        return self.pose

    def robot_speed(self) -> tuple[float, float]:
        return self.speed


def drive(ref: SimReferee, truth: Truth, points: list[tuple[float, float]], dt: float = 0.05,
          still_s: float = 0.0) -> None:  # fmt: skip
    """Move in straight lines through ``points`` at 0.5 m/s, then stand still for ``still_s``."""
    x0, y0 = truth.pose[:2]
    for x1, y1 in points:
        dist = ((x1 - x0) ** 2 + (y1 - y0) ** 2) ** 0.5
        n = max(1, int(dist / (0.5 * dt)))
        for i in range(1, n + 1):
            f = i / n
            truth.t_s += dt
            truth.pose = (x0 + f * (x1 - x0), y0 + f * (y1 - y0), 0.0)
            truth.speed = (0.5, 0.0)
            ref.on_step(truth)
        x0, y0 = x1, y1
    truth.speed = (0.0, 0.0)
    for _ in range(int(round(still_s / dt))):
        truth.t_s += dt
        ref.on_step(truth)


def sheet(*items: dict) -> ScoreSheet:
    return ScoreSheet.model_validate(
        {"task": "t", "rules": "all", "time_limit_s": 60, "items": list(items)}
    )


def inspection_referee() -> tuple[SimReferee, ListSink]:
    sink = ListSink()
    ref = SimReferee(
        load_score_sheet(ROOT / "tasks/scoresheets/inspection.yaml"), arena(), sink=sink
    )
    return ref, sink


def test_full_inspection_run_scores_everything() -> None:
    ref, sink = inspection_referee()
    truth = Truth()
    truth.pose = (-1.0, 2.0, 0.0)
    drive(ref, truth, [(3.0, 2.0)], still_s=2.5)
    drive(ref, truth, [(5.5, 2.0), (10.5, 2.0)])
    counts = ref.counts
    assert counts["enter_arena"] == 1
    assert counts["stop_at_inspection_point"] == 1
    assert counts["leave_arena"] == 1
    final = ref.finish(truth.t_s, "SUCCESS")
    assert final.score == 300 == final.max_score
    scores = [e.data["item"] for e in sink.of_kind(SCORE)]
    assert scores == ["enter_arena", "stop_at_inspection_point", "leave_arena"]
    assert all(e.data["points"] == 100 for e in sink.of_kind(SCORE))


def test_door_direction_matters() -> None:
    ref, _ = inspection_referee()
    truth = Truth()
    truth.pose = (1.0, 2.0, 0.0)  # starts inside, drives out through the entrance
    drive(ref, truth, [(-1.0, 2.0)])
    assert ref.counts["enter_arena"] == 0
    drive(ref, truth, [(1.0, 2.0)])
    assert ref.counts["enter_arena"] == 1


def test_crossing_the_wall_line_beside_the_door_does_not_count() -> None:
    ref, _ = inspection_referee()
    truth = Truth()
    truth.pose = (-1.0, 3.5, 0.0)  # beside the door gap, y outside [1.5, 2.5]
    drive(ref, truth, [(1.0, 3.5)])
    assert ref.counts["enter_arena"] == 0


def test_stop_needs_the_full_still_time() -> None:
    ref, _ = inspection_referee()
    truth = Truth()
    truth.pose = (1.0, 2.0, 0.0)
    drive(ref, truth, [(3.2, 2.0)], still_s=1.5)
    assert ref.counts["stop_at_inspection_point"] == 0
    drive(ref, truth, [(3.1, 2.1)], still_s=2.1)
    assert ref.counts["stop_at_inspection_point"] == 1


def test_stop_too_far_away_does_not_count() -> None:
    ref, _ = inspection_referee()
    truth = Truth()
    truth.pose = (1.0, 2.0, 0.0)
    drive(ref, truth, [(3.0, 2.6)], still_s=3.0)
    assert ref.counts["stop_at_inspection_point"] == 0


def test_after_orders_items() -> None:
    ref, sink = inspection_referee()
    truth = Truth()
    truth.pose = (-1.0, 2.0, 0.0)
    # Straight through without stopping: leaving does not count ...
    drive(ref, truth, [(10.5, 2.0)])
    assert ref.counts["leave_arena"] == 0
    # ... until the robot has stopped at the inspection point.
    drive(ref, truth, [(9.0, 2.0), (3.0, 2.0)], still_s=2.5)
    drive(ref, truth, [(10.5, 2.0)])
    assert ref.counts["leave_arena"] == 1
    assert [e.data["item"] for e in sink.of_kind(SCORE)][-1] == "leave_arena"


def test_into_a_named_room() -> None:
    s = sheet(
        {"id": "to_living", "kind": "main", "points": 10, "what": "x",
         "judge": {"type": "robot_passed_door", "door": "inner", "into": "living"}},
    )  # fmt: skip
    ref = SimReferee(s, arena())
    truth = Truth()
    truth.pose = (6.0, 2.0, 0.0)
    drive(ref, truth, [(4.0, 2.0)])
    assert ref.counts["to_living"] == 0
    drive(ref, truth, [(6.0, 2.0)])
    assert ref.counts["to_living"] == 1


def test_collision_penalty_is_capped() -> None:
    ref, sink = inspection_referee()
    truth = Truth()
    for i in range(5):
        truth.t_s = float(i)
        ref.on_collision(truth, "wall")
    assert ref.counts["collision"] == 3
    events = sink.of_kind(SCORE)
    assert len(events) == 3 and all(e.data["points"] == -30 for e in events)
    assert ref.summary().score == -90


def test_said_contains() -> None:
    s = sheet(
        {"id": "greet", "kind": "main", "points": 5, "times": 2, "what": "greet",
         "judge": {"type": "said_contains", "any_of": ["hello", "good morning"]}},
    )  # fmt: skip
    ref = SimReferee(s, arena())
    truth = Truth()
    ref.on_robot_said(truth, "Well, Good Morning everyone!")
    ref.on_robot_said(truth, "othello")
    assert ref.counts["greet"] == 1
    ref.on_robot_said(truth, "Hello.")
    ref.on_robot_said(truth, "Hello again.")
    assert ref.summary().score == 10


def test_no_awards_after_finish_and_finish_is_idempotent() -> None:
    ref, _ = inspection_referee()
    truth = Truth()
    first = ref.finish(0.0, "FAILURE")
    ref.on_collision(truth, "wall")
    assert ref.finish(1.0, "FAILURE") == first
    assert ref.summary().score == 0


@pytest.mark.parametrize(
    ("judge", "message"),
    [
        ({"type": "teleport"}, "unknown judge type 'teleport'"),
        ({"door": "entrance"}, "judge has no 'type'"),
        ({"type": "robot_passed_door", "door": "garage", "into": "inside"}, "no door named"),
        ({"type": "robot_passed_door", "door": "inner", "into": "outside"}, "neither is"),
        ({"type": "robot_stopped_at", "location": "moon"}, "nothing named 'moon'"),
        ({"type": "robot_stopped_at", "location": "hall", "within": 1}, "field within"),
        ({"type": "collision", "after": "nope"}, "'after' names 'nope'"),
    ],
)
def test_bad_judges_fail_clearly(judge: dict, message: str) -> None:
    s = sheet({"id": "x", "kind": "main", "points": 1, "what": "x", "judge": judge})
    with pytest.raises(JudgeError, match=message) as info:
        SimReferee(s, arena())
    assert isinstance(info.value, AdapterError)
    assert "item 'x'" in str(info.value)


def test_registry_accepts_new_judge_types() -> None:
    class Always(Judge):
        class Params(JudgeParams):
            pass

        def __init__(self, params: object, ctx: object) -> None:
            pass

        def on_finish(self, truth: object, outcome: str) -> list[str]:
            return ["at the end"] if outcome == "SUCCESS" else []

    reg = default_registry()
    reg.register("always", Always)
    with pytest.raises(ValueError, match="already registered"):
        reg.register("always", Always)
    s = sheet({"id": "x", "kind": "bonus", "points": 7, "what": "x", "judge": {"type": "always"}})
    assert SimReferee(s, arena(), registry=reg).finish(1.0, "SUCCESS").score == 7
    assert "always" not in JudgeRegistry().names()


@pytest.mark.parametrize(
    ("text", "phrase", "heard"),
    [
        ("Well, Good Morning everyone!", "good morning", True),
        ("Hello.", "hello", True),
        ("I'm Tiago", "i'm tiago", True),
        ("othello", "hello", False),
        ("Good. Morning", "good morning", False),  # across a sentence break
        ("my, name is", "my name", False),
        ("hello", "", False),
        ("hello", "...", False),
    ],
)
def test_referee_heard_is_strict(text: str, phrase: str, heard: bool) -> None:
    assert referee_heard(text, phrase) is heard


def test_loosening_the_robots_matching_does_not_loosen_the_referee(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import sim_adapters.sim.referee as referee_module
    import skills.matching

    loose = {
        "contains_any": lambda text, keywords: True,
        "contains_phrase": lambda text, phrase: True,
        "words": lambda text: ["hello"],
    }
    for name, fn in loose.items():  # the robot's matcher, wherever it is bound
        original = getattr(skills.matching, name)
        monkeypatch.setattr(skills.matching, name, fn)
        for attr in dir(referee_module):
            if getattr(referee_module, attr) is original:
                monkeypatch.setattr(referee_module, attr, fn)
    assert skills.matching.contains_phrase("nothing", "hello")  # the robot now accepts anything
    s = sheet(
        {"id": "greet", "kind": "main", "points": 5, "times": 2, "what": "greet",
         "judge": {"type": "said_contains", "any_of": ["hello"]}},
    )  # fmt: skip
    ref = SimReferee(s, arena())
    ref.on_robot_said(Truth(), "nothing to see")
    ref.on_robot_said(Truth(), "othello, hell oh")
    assert ref.counts["greet"] == 0
    ref.on_robot_said(Truth(), "Hello!")
    assert ref.counts["greet"] == 1
