"""The robot's beliefs about the world: the semantic map of places and the people model.

``world_model`` is the bottom layer: it imports nothing else of ours.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from world_model.geometry import Point3D, Pose2D
from world_model.people import (
    Clothing,
    PeopleEvent,
    PeopleModel,
    PersonObservation,
    PersonTrack,
    Posture,
    Role,
    WalkingAid,
)
from world_model.people_tracker import PeopleTracker, TrackerConfig
from world_model.places import SemanticMap

__all__ = [
    "Clothing",
    "PeopleEvent",
    "PeopleModel",
    "PeopleTracker",
    "PersonObservation",
    "PersonTrack",
    "Point3D",
    "Pose2D",
    "Posture",
    "Role",
    "SemanticMap",
    "TrackerConfig",
    "WalkingAid",
    "WorldModel",
]


@dataclass
class WorldModel:
    """Everything the skills share: where things are (``places``) and who is around
    (``people``)."""

    places: SemanticMap = field(default_factory=SemanticMap)
    people: PeopleModel = field(default_factory=PeopleModel)

    @classmethod
    def create(cls, places: SemanticMap | None = None) -> WorldModel:
        """A world model with the given map (an empty one if ``None``) and no people."""
        return cls(places=SemanticMap() if places is None else places, people=PeopleModel())
