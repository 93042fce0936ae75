"""Who :class:`~skills.people.find_person.FindPerson` looks for.

A :class:`PersonCriteria` is a conjunction of optional conditions on a people-model track
and on what the camera sees of it now; with none set it matches anyone. Colours match a
perceived colour name by word: "blue" matches "dark blue" and "blue", "dark blue" only
"dark blue".
"""

from __future__ import annotations

from dataclasses import dataclass

from skills.perception.camera.hand_posture import HandPosture
from world_model.people import PersonTrack
from world_model.places import SemanticMap


def colour_matches(wanted: str, seen: str | None) -> bool:
    """True when every word of ``wanted`` is a word of the perceived name ``seen``."""
    if seen is None:
        return False
    have = seen.casefold().split()
    return all(w in have for w in wanted.casefold().split())


@dataclass(frozen=True, slots=True)
class PersonCriteria:
    """Conditions a person must meet (``None`` / False: no condition).

    Attributes:
        name: the track's name (case-insensitive); only named tracks can match.
        upper_colour, lower_colour: a colour word or name for the top / the trousers.
        posture: "standing", "sitting" or "lying".
        waving: waving now (the wave detector over the last frames).
        not_greeted: the robot has not greeted them yet.
        room: their position is in this room of the semantic map; also where the search
            goes.
    """

    name: str | None = None
    upper_colour: str | None = None
    lower_colour: str | None = None
    posture: str | None = None
    waving: bool = False
    not_greeted: bool = False
    room: str | None = None

    def matches(self, track: PersonTrack, hand: HandPosture | None, places: SemanticMap) -> bool:
        """Whether ``track`` (seen now with ``hand`` posture) meets every condition."""
        if self.name is not None and (
            track.name is None or track.name.casefold() != self.name.strip().casefold()
        ):
            return False
        clothing = track.clothing
        if self.upper_colour is not None and not colour_matches(
            self.upper_colour, clothing.upper_colour if clothing else None
        ):
            return False
        if self.lower_colour is not None and not colour_matches(
            self.lower_colour, clothing.lower_colour if clothing else None
        ):
            return False
        if self.posture is not None and track.posture.value != self.posture:
            return False
        if self.waving and hand is not HandPosture.WAVING:
            return False
        if self.not_greeted and track.greeted:
            return False
        if self.room is not None and not places.room(self.room).contains(
            track.pose.x_m, track.pose.y_m
        ):
            return False
        return True

    def label(self) -> str:
        """The criteria in words ("someone waving in the kitchen"), for names and reasons."""
        who = self.name or "someone"
        extra = []
        if self.upper_colour:
            extra.append(f"in a {self.upper_colour} top")
        if self.lower_colour:
            extra.append(f"with {self.lower_colour} trousers")
        if self.posture:
            extra.append(self.posture)
        if self.waving:
            extra.append("waving")
        if self.not_greeted:
            extra.append("not yet greeted")
        if self.room:
            extra.append(f"in the {self.room.replace('_', ' ')}")
        return " ".join([who, *extra])
