"""Appearance terms of seed 000's similarity score: clothing colour and faces.

- colour: CIE 1976 ΔE*ab between an observation's shirt / trouser CIELAB colour and the
  track's running average of each (seed 000: "the distance d() (Hue or CIELAB ΔE*) between the
  observed shirt colour and the average colour of a tracked person");
- face: the share of the track's face set that the observation's face matches (seed 000:
  "the percentage of the observed p face in T_i face information"), a match being an encoding
  distance below a threshold (0.6 for dlib's 128-D ResNet encoder, its documented value).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

Lab = tuple[float, float, float]

FACE_MATCH_DISTANCE = 0.6
"""Euclidean encoding distance under which two faces are the same person (dlib ResNet)."""


def delta_e76(a: Lab, b: Lab) -> float:
    """CIE 1976 colour difference ΔE*ab (about 2.3 is a just-noticeable difference)."""
    return math.sqrt((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 + (a[2] - b[2]) ** 2)


class RunningLab:
    """The running mean of a colour in CIELAB (exponential once ``window`` samples are in, so a
    jacket put on later wins over time)."""

    __slots__ = ("mean", "n", "window")

    def __init__(self, window: int = 20) -> None:
        self.mean: Lab | None = None
        self.n = 0
        self.window = window

    def add(self, lab: Lab) -> None:
        self.n += 1
        if self.mean is None:
            self.mean = lab
            return
        k = 1.0 / min(self.n, self.window)
        m = self.mean
        self.mean = (
            m[0] + k * (lab[0] - m[0]),
            m[1] + k * (lab[1] - m[1]),
            m[2] + k * (lab[2] - m[2]),
        )


def colour_distance(
    upper: Lab | None, lower: Lab | None, track_upper: RunningLab, track_lower: RunningLab
) -> float | None:
    """Mean ΔE over the garments seen in both the observation and the track; ``None`` if none."""
    total, n = 0.0, 0
    for obs, avg in ((upper, track_upper), (lower, track_lower)):
        if obs is not None and avg.mean is not None:
            total += delta_e76(obs, avg.mean)
            n += 1
    return total / n if n else None


def face_share(
    face: np.ndarray | None,
    track_faces: Sequence[np.ndarray],
    match_distance: float = FACE_MATCH_DISTANCE,
) -> float | None:
    """Share of ``track_faces`` within ``match_distance`` of ``face``; ``None`` when either
    side has no face (the term is then left out of the score)."""
    if face is None or not track_faces:
        return None
    d = np.linalg.norm(np.asarray(track_faces) - face, axis=1)
    return float(np.count_nonzero(d < match_distance)) / len(track_faces)
