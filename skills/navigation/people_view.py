"""The people model as the navigation algorithms see it.

A track's heading counts as known when its standard deviation is below
:data:`HEADING_KNOWN_SD_RAD`; a new track without a covariance has an unknown heading
(``world_model.people.DEFAULT_POSE_COV``), so the approach then ignores the field of view.
"""

from __future__ import annotations

import math

from skills.navigation.proxemics import PersonState
from world_model.people import PeopleModel, PersonTrack

HEADING_KNOWN_SD_RAD = 1.0


def person_state(track: PersonTrack) -> PersonState:
    var = float(track.pose_cov[2, 2])
    heading = track.pose.theta_rad if math.isfinite(var) and var < HEADING_KNOWN_SD_RAD**2 else None
    vx, vy = track.velocity_mps or (0.0, 0.0)
    return PersonState(track.id, track.pose.x_m, track.pose.y_m, heading, vx, vy)


def people_states(people: PeopleModel, now_s: float) -> list[PersonState]:
    """Every track not expired at ``now_s``."""
    return [person_state(t) for t in people if not t.expired(now_s)]
