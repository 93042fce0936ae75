"""The face encoder interface: faces in an image, each a box and a fixed-length encoding.

A :class:`FaceEncoder` is optional everywhere: a robot without one (or without the ``faces``
extra) perceives people without face encodings, and the tracker leaves the face term out.
Implementations: :class:`~.dlib_encoder.DlibFaceEncoder` (real images: dlib's HOG frontal
face detector or given boxes, dlib's ResNet encoder) and :class:`~.frame_faces.FrameFaces`
(the faces a camera port delivers with its frame, as the simulator does).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

Box = tuple[int, int, int, int]
"""(x, y, w, h) in pixels."""


@dataclass(frozen=True, slots=True, eq=False)
class Face:
    """One face found in an image: its box (x, y, w, h) [px], its encoding (D,) float64, and
    the detector's score when it has one."""

    box_xywh_px: Box
    encoding: np.ndarray
    score: float | None = None


@runtime_checkable
class FaceEncoder(Protocol):
    """Finds and encodes faces. ``boxes``: encode these face boxes instead of detecting
    (a box from another detector, or one guided by the pose keypoints' head)."""

    dimension: int
    match_distance: float
    """The encoding distance under which two faces are the same person, for this encoder."""

    def faces(self, rgb: np.ndarray, boxes: Sequence[Box] | None = None) -> list[Face]: ...
