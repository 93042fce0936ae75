"""athome's public API for task authors: everything a new task needs, from one place.

::

    from athome import TaskDefinition, TaskContext, TaskParams, Say, NavigateTo, sequence

The names below (``__all__``) are the stable surface: they keep their meaning and signature
within a major version, and what they do is documented in ``docs/composing.md``. Every other
module (``executive.*``, ``skills.*``, ``tasks.*``, ``sim_adapters.*``) is internal and may
change without notice; tests use :mod:`athome.testing`.

This package sits above every layer (it re-exports skills, and :mod:`athome.testing` drives
the simulator adapter); nothing inside athome's own layers imports it.
"""

from executive import events
from executive.idioms import fallback_with_recovery, retry, say_then, selector, sequence, timeout
from executive.params import ParamsError, TaskParams
from executive.port import (
    ActionHandle,
    Capability,
    CapabilityMissing,
    GoalStatus,
    Point3D,
    Pose2D,
    Utterance,
)
from executive.scoring import ScoreItem, ScoreSheet, ScoreSheetError, load_score_sheet, sheet_loader
from executive.skill import ExecutionResult, HandleSkill, SkillBehaviour
from executive.task import ContextNotBound, TaskContext, TaskDefinition
from skills.approach import ApproachSocially
from skills.door import WaitForDoorOpen
from skills.gaze import LookAt, LookWhereGoing, PointAt
from skills.matching import contains_any, contains_phrase, words
from skills.navigate import Guide, NavigateTo
from skills.speech import Say, WaitForCommand, speaking_time_s

__all__ = [
    # defining a task
    "TaskDefinition",
    "TaskContext",
    "TaskParams",
    "ParamsError",
    "ContextNotBound",
    # score sheets
    "ScoreSheet",
    "ScoreItem",
    "ScoreSheetError",
    "load_score_sheet",
    "sheet_loader",
    # idioms (subtrees)
    "sequence",
    "selector",
    "retry",
    "timeout",
    "fallback_with_recovery",
    "say_then",
    # skills
    "Say",
    "WaitForCommand",
    "NavigateTo",
    "Guide",
    "ApproachSocially",
    "WaitForDoorOpen",
    "LookAt",
    "LookWhereGoing",
    "PointAt",
    "speaking_time_s",
    # writing a skill
    "SkillBehaviour",
    "HandleSkill",
    "ExecutionResult",
    "ActionHandle",
    "GoalStatus",
    "Capability",
    "CapabilityMissing",
    "Utterance",
    "Pose2D",
    "Point3D",
    "events",
    # the robot's phrase matcher (what "said"/"heard" matching means everywhere)
    "words",
    "contains_any",
    "contains_phrase",
]
