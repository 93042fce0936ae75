"""Scripted people: each person runs its scenario script, one step after the other.

Every step kind is a small runner class with ``update(person, host, dt_s) -> bool`` (True when
the step is finished). Runners only talk to the world through :class:`PeopleHost`, so they
can be tested with a fake world. Poses are in the map frame [m, rad]; times in simulated
seconds.

Walking: people follow paths planned on the occupancy grid. While another standing or
walking person, or the robot, is within the social-force range, the walk is a social-force
model (:mod:`.social_force`: driven toward the next waypoint, repelled by the others and by
walls), so people step aside and pass each other; with nobody near, and on the last
:data:`FINAL_APPROACH_M` to the goal, they follow the path exactly at their speed. They never
step into the robot: while it blocks their way they wait, and plan around it after
:data:`DETOUR_AFTER_S`.

Simplifications (documented, deliberate): seated and lying people are not obstacles to
walkers (they are off the floor's walking area); opening or closing a door is instantaneous
once a person is within :data:`DOOR_REACH_M` of it.

Files: :mod:`.person` (the state), :mod:`.host` (what scripts may use of the world),
:mod:`.walk` (walking), :mod:`.talk`, :mod:`.moving`, :mod:`.resting` (the step runners by
kind), :mod:`.script` (dispatch and the per-step driver).
"""

from sim_adapters.sim.people.host import PeopleHost, StepRunner
from sim_adapters.sim.people.person import (
    PERSON_RADIUS_M,
    STILL_LINEAR_MPS,
    HeardSentence,
    LyingPlace,
    Person,
    ScriptError,
    new_person,
)
from sim_adapters.sim.people.resting import LIE_BESIDE_M
from sim_adapters.sim.people.script import make_runner, run_script
from sim_adapters.sim.people.walk import SOCIAL, Walk

__all__ = [
    "LIE_BESIDE_M",
    "PERSON_RADIUS_M",
    "SOCIAL",
    "STILL_LINEAR_MPS",
    "HeardSentence",
    "LyingPlace",
    "PeopleHost",
    "Person",
    "ScriptError",
    "StepRunner",
    "Walk",
    "make_runner",
    "new_person",
    "run_script",
]
