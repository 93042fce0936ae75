"""Person script steps: one model per step kind, told apart by the ``do`` key.

Times are simulated seconds [s] since the trial start; distances [m]; speeds [m/s].
A step finishes before the next one starts (a script is a sequence).
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, PlainValidator, model_validator

from sim_adapters.sim.scenario.strict import Float, Int, short

Point = tuple[Float, Float]


class StepModel(BaseModel):
    model_config = ConfigDict(
        extra="forbid", frozen=True, allow_inf_nan=False, validate_by_name=True
    )


def _target(value: Any) -> str | Point:
    """A location name, or an ``[x, y]`` point [m]."""
    if isinstance(value, str) and value:
        return value
    if (
        isinstance(value, list | tuple)
        and len(value) == 2
        and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
        and all(math.isfinite(v) for v in value)
    ):
        return (float(value[0]), float(value[1]))
    raise ValueError(
        f"must be a location name or an [x, y] point of finite numbers, got {short(value)}"
    )


Target = Annotated[str | Point, PlainValidator(_target)]
"""A location name or a point [m]."""

Name = Annotated[str, Field(min_length=1)]


class WaitStep(StepModel):
    """Do nothing for ``duration_s`` [s]."""

    do: Literal["wait"]
    duration_s: Float = Field(ge=0)


class WaitUntilStep(StepModel):
    """Do nothing until the trial clock reads ``t_s`` [s] (no-op if already past)."""

    do: Literal["wait_until"]
    t_s: Float = Field(ge=0)


class ArriveStep(StepModel):
    """Appear in the arena at location ``at``: at time ``t_s`` [s] if given (now if
    already past), else at once. Only for a person not in the arena (``start: null``,
    or after ``leave``)."""

    do: Literal["arrive"]
    at: Name
    t_s: Float | None = Field(default=None, ge=0)


class RingBellStep(StepModel):
    """Ring the doorbell (a sound the robot hears anywhere in the apartment)."""

    do: Literal["ring_bell"]


class KnockStep(StepModel):
    """Knock on the nearest door (heard within earshot)."""

    do: Literal["knock"]


class GoToStep(StepModel):
    """Walk to a location or point at ``speed_mps`` [m/s], around walls and furniture."""

    do: Literal["go_to"]
    target: Target
    speed_mps: Float = Field(default=1.0, gt=0, le=3.0)


class OpenDoorStep(StepModel):
    """Open a door, first walking within reach of it if needed."""

    do: Literal["open_door"]
    door: Name


class CloseDoorStep(StepModel):
    """Close a door, first walking within reach of it if needed."""

    do: Literal["close_door"]
    door: Name


class WaitForRobotStep(StepModel):
    """Wait until the robot is within ``within_m`` of ``near`` (a location or ``me``, the
    person) and has stayed there, nearly still, for ``still_for_s``. With ``me``, a robot
    attending to another standing person nearer to it does not count (a guest arriving
    while the robot talks with the previous one waits their turn)."""

    do: Literal["wait_for_robot"]
    near: Name
    within_m: Float = Field(default=1.0, gt=0)
    still_for_s: Float = Field(default=0.0, ge=0)


class WaitForRobotToSayStep(StepModel):
    """Wait until this person hears the robot say a sentence containing any of ``any_of``
    as whole words (case and punctuation ignored; an entry may be a phrase). Heard means
    within earshot, or within ``within_m`` [m] if given."""

    do: Literal["wait_for_robot_to_say"]
    any_of: tuple[Name, ...] = Field(min_length=1)
    within_m: Float | None = Field(default=None, gt=0)


class SayStep(StepModel):
    """Say ``text`` (heard by the robot within earshot); with ``repeat_every_s`` [s] say it
    again that long after each start, ``max_times`` in all. The step ends after the last."""

    do: Literal["say"]
    text: Name
    repeat_every_s: Float | None = Field(default=None, gt=0)
    max_times: Int = Field(default=1, ge=1)

    @model_validator(mode="after")
    def _repeat_needs_period(self) -> SayStep:
        if self.max_times > 1 and self.repeat_every_s is None:
            raise ValueError("max_times > 1 needs repeat_every_s")
        return self


class FollowRobotStep(StepModel):
    """Follow the robot (keeping about 1 m behind) until the robot reaches location
    ``until``, or for ever."""

    do: Literal["follow_robot"]
    until: Name | None = None


class LeadRobotStep(StepModel):
    """Show the robot the way to ``to`` (a location or an ``[x, y]`` point), as a host leads a
    visitor: once this person hears the robot say a sentence containing any of ``when_asked``
    (whole words, case and punctuation ignored; within earshot, or within ``within_m`` [m]),
    they stand up, walk there at ``speed_mps`` [m/s] and stop. Like a host glancing back,
    they stop and turn to the robot while it is more than ``wait_beyond_m`` [m] away, and
    walk on once it is within ``resume_within_m`` [m]. Until asked nothing changes (a seated
    person stays seated and still). Without ``when_asked`` they set off at once."""

    do: Literal["lead_robot"]
    to: Target
    when_asked: tuple[Name, ...] | None = Field(default=None, min_length=1)
    within_m: Float | None = Field(default=None, gt=0)
    speed_mps: Float = Field(default=0.8, gt=0, le=2.0)
    wait_beyond_m: Float = Field(default=3.5, gt=0)
    resume_within_m: Float = Field(default=2.0, gt=0)

    @model_validator(mode="after")
    def _resume_inside_wait(self) -> LeadRobotStep:
        if self.resume_within_m >= self.wait_beyond_m:
            raise ValueError("resume_within_m must be less than wait_beyond_m")
        return self


class SitStep(StepModel):
    """Walk in front of a seat and sit down: ``seat`` by id, or (no ``seat``) the seat
    nearest to where the robot points."""

    do: Literal["sit"]
    seat: Name | None = None


class PaceStep(StepModel):
    """Step left and right (sideways to the facing direction) by ``amplitude_m`` [m] with
    period ``period_s`` [s], for ``duration_s`` [s]."""

    do: Literal["pace"]
    amplitude_m: Float = Field(default=0.5, gt=0)
    period_s: Float = Field(default=6.0, gt=0)
    duration_s: Float = Field(gt=0)


class SwapSeatsStep(StepModel):
    """Swap seats with another (seated) person."""

    do: Literal["swap_seats"]
    with_: Name = Field(alias="with")


class GestureStep(StepModel):
    """Start an arm gesture with the right arm and go straight on to the next step (the
    gesture goes with it): ``raised_hand``, ``waving`` (forearm waving at about 2 Hz),
    ``pointing`` (arm straight ahead) or ``down`` (end a gesture). It lasts ``duration_s`` [s],
    or, without it, until the next gesture step."""

    do: Literal["gesture"]
    arm: Literal["down", "raised_hand", "waving", "pointing"]
    duration_s: Float | None = Field(default=None, gt=0)


class LieDownStep(StepModel):
    """Lie down on a sofa or bed (``on``, walking beside it first), or on the floor where the
    person stands (no ``on``), head toward the way they face. Walking stands them up again."""

    do: Literal["lie_down"]
    on: Name | None = None


class StandUpStep(StepModel):
    """Get up from a seat (stepping in front of it) or from lying (beside where the person
    lay) and stand; no-op for a standing person."""

    do: Literal["stand_up"]


class LeaveStep(StepModel):
    """Walk through a door (opening it if closed) and disappear from the arena."""

    do: Literal["leave"]
    via: Name


Step = Annotated[
    WaitStep
    | WaitUntilStep
    | ArriveStep
    | RingBellStep
    | KnockStep
    | GoToStep
    | OpenDoorStep
    | CloseDoorStep
    | WaitForRobotStep
    | WaitForRobotToSayStep
    | SayStep
    | FollowRobotStep
    | LeadRobotStep
    | SitStep
    | PaceStep
    | SwapSeatsStep
    | GestureStep
    | LieDownStep
    | StandUpStep
    | LeaveStep,
    Field(discriminator="do"),
]
"""One script step; the ``do`` key selects the kind."""

STEP_KINDS: dict[str, type[StepModel]] = {
    cls.model_fields["do"].annotation.__args__[0]: cls  # type: ignore[union-attr]
    for cls in (
        WaitStep,
        WaitUntilStep,
        ArriveStep,
        RingBellStep,
        KnockStep,
        GoToStep,
        OpenDoorStep,
        CloseDoorStep,
        WaitForRobotStep,
        WaitForRobotToSayStep,
        SayStep,
        FollowRobotStep,
        LeadRobotStep,
        SitStep,
        PaceStep,
        SwapSeatsStep,
        GestureStep,
        LieDownStep,
        StandUpStep,
        LeaveStep,
    )
}
"""Step kind (the ``do`` value) -> its model."""
