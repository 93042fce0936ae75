"""Running a person's script: the runner for each step kind, one physics step at a time."""

from __future__ import annotations

from collections.abc import Sequence

from sim_adapters.sim.people.host import PeopleHost, StepRunner
from sim_adapters.sim.people.leading import LeadRobotRunner
from sim_adapters.sim.people.moving import (
    DoorRunner,
    FollowRobotRunner,
    GoToRunner,
    LeaveRunner,
    PaceRunner,
)
from sim_adapters.sim.people.person import Person, ScriptError
from sim_adapters.sim.people.resting import LieDownRunner, SitRunner, StandUpRunner, SwapSeatsRunner
from sim_adapters.sim.people.talk import (
    ArriveRunner,
    GestureRunner,
    KnockRunner,
    RingBellRunner,
    SayRunner,
    WaitForRobotRunner,
    WaitForRobotToSayRunner,
    WaitRunner,
    WaitUntilRunner,
)
from sim_adapters.sim.scenario.steps import (
    ArriveStep,
    CloseDoorStep,
    FollowRobotStep,
    GestureStep,
    GoToStep,
    KnockStep,
    LeadRobotStep,
    LeaveStep,
    LieDownStep,
    OpenDoorStep,
    PaceStep,
    RingBellStep,
    SayStep,
    SitStep,
    StandUpStep,
    StepModel,
    SwapSeatsStep,
    WaitForRobotStep,
    WaitForRobotToSayStep,
    WaitStep,
    WaitUntilStep,
)


def make_runner(step: StepModel, p: Person, host: PeopleHost, doors: Sequence[str]) -> StepRunner:
    """The runner for one script step (the schema guarantees the kind is one of these)."""
    match step:
        case WaitStep():
            return WaitRunner(step, host)
        case WaitUntilStep():
            return WaitUntilRunner(step, host)
        case ArriveStep():
            return ArriveRunner(step, host)
        case RingBellStep():
            return RingBellRunner(step, host)
        case KnockStep():
            return KnockRunner(step, host, doors)
        case GoToStep():
            return GoToRunner(step, host)
        case OpenDoorStep():
            return DoorRunner(step.door, True)
        case CloseDoorStep():
            return DoorRunner(step.door, False)
        case WaitForRobotStep():
            return WaitForRobotRunner(step, host)
        case WaitForRobotToSayStep():
            return WaitForRobotToSayRunner(step, p, host)
        case SayStep():
            return SayRunner(step, host)
        case FollowRobotStep():
            return FollowRobotRunner(step, host)
        case LeadRobotStep():
            return LeadRobotRunner(step, p, host)
        case SitStep():
            return SitRunner(step, host)
        case PaceStep():
            return PaceRunner(step, p, host)
        case SwapSeatsStep():
            return SwapSeatsRunner(step, host)
        case GestureStep():
            return GestureRunner(step, host)
        case LieDownStep():
            return LieDownRunner(step, p, host)
        case StandUpStep():
            return StandUpRunner(step, host)
        case LeaveStep():
            return LeaveRunner(step, p, host)
    raise ScriptError(f"person {p.id!r}: no runner for step kind {type(step).__name__}")


def run_script(p: Person, host: PeopleHost, dt_s: float, doors: Sequence[str]) -> None:
    """Advance one person's script by one physics step (several instant steps may finish)."""
    if p.held or p.finished:
        return
    script = p.spec.script
    for _ in range(len(script) + 1):  # instant steps chain within one physics step
        if p.runner is None:
            if p.step_index >= len(script):
                p.finished = True
                p.speed_mps = 0.0
                return
            step = script[p.step_index]
            p.runner = make_runner(step, p, host, doors)
        if not p.runner.update(p, host, dt_s):
            return
        p.runner = None
        p.step_index += 1
