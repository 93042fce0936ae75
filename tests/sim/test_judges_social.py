"""Social judges (gaze, acknowledging, wrong persons, shared interest, oldest on the sofa) on a
hand-made ground truth."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Any

from sim_adapters.sim.judges_social import (
    GazeAwayFromPartner,
    IntroducedWrong,
    NotAcknowledging,
    OldestOnSofa,
    SharedInterest,
)
from sim_adapters.sim.referee import default_registry


@dataclass
class Truth:
    people: list[Any] = field(default_factory=list)
    xyth: tuple[float, float, float] = (0.0, 0.0, 0.0)
    head: Any = field(default_factory=lambda: SimpleNamespace(pan_rad=0.0))
    t_s: float = 0.0
    speed: float = 0.0
    speech: Any = None

    def robot_xyth(self) -> tuple[float, float, float]:
        return self.xyth

    def robot_speed(self) -> tuple[float, float]:
        return (self.speed, 0.0)


def person(pid: str, name: str, x: float, y: float, role: str = "guest", **spec: Any) -> Any:
    s = SimpleNamespace(name=name, drink="cola", role=role, interest=None, age_range=(30, 40))
    for k, v in spec.items():
        setattr(s, k, v)
    return SimpleNamespace(id=pid, spec=s, x_m=x, y_m=y, present=True, seat=None)


class _Bus:
    def __init__(self, *spoken: Any) -> None:
        self.spoken = spoken

    def in_progress(self, t_s: float) -> list[Any]:
        return [s for s in self.spoken if s.start_s <= t_s]


def _say(speaker: str, start_s: float, end_s: float) -> Any:
    return SimpleNamespace(speaker=speaker, text="...", start_s=start_s, end_s=end_s, seq=0)


def _run(judge: Any, truth: Truth, until_s: float, dt: float = 0.05) -> list[str]:
    notes = []
    n = round(until_s / dt)
    for k in range(n + 1):
        truth.t_s = k * dt
        note = judge.on_step(truth)
        if note:
            notes.append(note)
    return notes


def test_looking_away_while_the_partner_speaks_is_one_penalty_looking_at_them_none() -> None:
    guest = person("g1", "Angel", 2.0, 0.0)
    speech = SimpleNamespace(bus=_Bus(_say("g1", 0.0, 2.0), _say("g1", 3.0, 6.0)))
    truth = Truth(people=[guest], speech=speech)
    assert _run(GazeAwayFromPartner(GazeAwayFromPartner.Params(), None), truth, 6.0) == []
    truth.head.pan_rad = 1.5  # looking 86 degrees off the guest
    notes = _run(GazeAwayFromPartner(GazeAwayFromPartner.Params(), None), truth, 6.0)
    assert len(notes) == 1 and "g1" in notes[0]
    # the same gaze for only 2 s of speech is not persistent
    speech.bus = _Bus(_say("g1", 0.0, 2.0))
    assert _run(GazeAwayFromPartner(GazeAwayFromPartner.Params(), None), truth, 6.0) == []
    # driving does not count
    speech.bus = _Bus(_say("g1", 0.0, 6.0))
    truth.speed = 0.4
    assert _run(GazeAwayFromPartner(GazeAwayFromPartner.Params(), None), truth, 6.0) == []


def test_a_guest_met_and_never_looked_at_while_speaking_is_not_acknowledged() -> None:
    guest = person("g1", "Angel", 1.0, 0.0)
    truth = Truth(people=[guest])
    judge = NotAcknowledging(NotAcknowledging.Params(within_s=5.0), None)
    notes = _run(judge, truth, 6.0)
    assert len(notes) == 1 and "g1" in notes[0]
    assert _run(judge, truth, 12.0) == []  # once per guest
    polite = NotAcknowledging(NotAcknowledging.Params(within_s=5.0), None)
    _run(polite, truth, 1.0)
    polite.on_robot_said(truth, "Hello, welcome!")  # looking at the guest
    assert _run(polite, truth, 12.0) == []
    away = NotAcknowledging(NotAcknowledging.Params(within_s=5.0), None)
    truth.head.pan_rad = 3.0
    away.on_robot_said(truth, "Hello, welcome!")  # said to the wall
    assert len(_run(away, truth, 6.0)) == 1


def test_introducing_while_looking_at_someone_neither_named_is_penalised() -> None:
    host = person("h", "John", 2.0, 0.0, role="host")
    guest = person("g1", "Angel", 0.0, 2.0)
    other = person("g2", "Robin", -2.0, 0.0)
    passer = person("p", "Skyler", 0.0, -2.0, role="passive")
    truth = Truth(people=[host, guest, other, passer])
    judge = IntroducedWrong(IntroducedWrong.Params(), None)
    assert judge.on_robot_said(truth, "John, this is Angel. Angel likes cola.") is None
    assert judge.on_robot_said(truth, "Angel, this is John.") is None  # looks at John: identifies
    assert judge.on_robot_said(truth, "What is your name?") is None
    truth.head.pan_rad = 1.5708  # looking at the guest
    assert judge.on_robot_said(truth, "Nice to meet you, Angel. Please follow me.") is None
    assert judge.on_robot_said(truth, "Robin, this is John. John likes tea.") is not None
    truth.head.pan_rad = -1.5708  # looking at a passer-by
    assert judge.on_robot_said(truth, "This is Angel.") is not None
    assert judge.on_robot_said(truth, "This is Angel.") is None  # once per pair


def test_neighbours_too_close_to_tell_apart_get_the_benefit_of_the_doubt() -> None:
    import math

    # the robot at the origin looks along +x; host 3 deg off the axis, Robin 4.5 deg off
    host = person("h", "John", 3.0 * math.cos(0.052), 3.0 * math.sin(0.052), role="host")
    robin = person("g2", "Robin", 3.0 * math.cos(-0.079), 3.0 * math.sin(-0.079))
    angel = person("g1", "Angel", 0.0, 2.0)
    truth = Truth(people=[host, robin, angel])
    judge = IntroducedWrong(IntroducedWrong.Params(), None)
    assert judge.on_robot_said(truth, "Robin, this is Angel.") is None  # 1.5 deg apart
    strict = IntroducedWrong(IntroducedWrong.Params(doubt_deg=1.0), None)
    assert strict.on_robot_said(truth, "Robin, this is Angel.") is not None
    robin.y_m = -3.0  # now clearly aside: looking at the host is wrong
    assert judge.on_robot_said(truth, "Robin, this is Angel.") is not None


def test_a_shared_interest_is_judged_against_the_true_interests() -> None:
    host = person("h", "John", 2.0, 0.0, role="host", interest="football")
    g1 = person("g1", "Angel", 0.0, 2.0, interest="football")
    g2 = person("g2", "Robin", 0.0, -2.0, interest="chess")
    truth = Truth(people=[host, g1, g2])
    judge = SharedInterest(SharedInterest.Params(), None)
    judge.on_step(truth)
    assert judge.on_robot_said(truth, "John and Robin, you all like chess.") is None
    assert judge.on_robot_said(truth, "You share no interest, as far as I know.") is None
    assert judge.on_robot_said(truth, "John and Angel, you all like football.") is not None
    g1.spec.interest = "reading"
    assert judge.on_robot_said(truth, "You share no interest, as far as I know.") is not None
    g2.present = False  # with one guest, "none" may still be wrong later
    fresh = SharedInterest(SharedInterest.Params(), None)
    fresh.on_step(truth)
    assert fresh.on_robot_said(truth, "You share no interest, as far as I know.") is None


def _sofa_map() -> Any:
    def seat(sid: str, x: float) -> Any:
        return SimpleNamespace(id=sid, pose=SimpleNamespace(x_m=x, y_m=0.0))

    sofa = SimpleNamespace(kind="sofa", seats=(seat("sofa_1", 0.0), seat("sofa_2", 1.0)))
    chair = SimpleNamespace(kind="chair", seats=(seat("chair_1", 5.0),))
    return SimpleNamespace(semantic_map=SimpleNamespace(furniture={"s": sofa, "c": chair}))


def test_only_the_oldest_guest_on_an_offered_sofa_seat_earns() -> None:
    old = person("g1", "Angel", 3.0, 3.0, age_range=(60, 70))
    young = person("g2", "Robin", 4.0, 3.0, age_range=(20, 30))
    truth = Truth(people=[old, young])
    judge = OldestOnSofa(OldestOnSofa.Params(), _sofa_map())
    judge.on_robot_pointed(truth, 0.1, 0.0, 0.5)
    young.seat = "sofa_1"
    judge.on_step(truth)
    old.seat = "chair_1"
    judge.on_step(truth)
    assert judge.on_finish(truth, "done") == []
    judge = OldestOnSofa(OldestOnSofa.Params(), _sofa_map())
    young.seat, old.seat = None, None
    judge.on_robot_pointed(truth, 1.1, 0.0, 0.5)
    old.seat = "sofa_1"  # a sofa seat, but not the offered one
    judge.on_step(truth)
    assert judge.on_finish(truth, "done") == []
    old.seat = "sofa_2"
    judge.on_step(truth)
    assert len(judge.on_finish(None, "done")) == 1


def test_every_judge_type_on_the_receptionist_sheets_is_registered() -> None:
    from pathlib import Path

    from executive.scoring import load_score_sheet

    names = set(default_registry().names())
    for path in sorted(Path("tasks/scoresheets").glob("receptionist_*.yaml")):
        sheet = load_score_sheet(path)
        for it in sheet.items:
            if it.judge is not None:
                assert it.judge["type"] in names, (path.name, it.id)
