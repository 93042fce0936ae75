"""Naming faces: enrolment and matching of face encodings by distance.

A :class:`FaceGallery` holds up to ``max_per_identity`` encodings per identity (a name, or an
automatic label such as ``"unknown-1"`` for a face enrolled without a name). A query is matched
to the identity whose nearest encoding is closest (nearest-neighbour, as dlib's face
recognition example and the ``face_recognition`` library do), and named only when that
distance is below ``match_distance``: 0.6 for dlib's 128-D ResNet encoder, the threshold with
which dlib reports 99.38 % accuracy on the LFW pairs benchmark. Above it the face is
``unknown``; :meth:`FaceGallery.identify` with ``enrol_unknown=True`` then enrols it under a
new automatic label, so the next sighting of the same stranger matches it.

The same matching is used by ``athome describe --known DIR`` (one sub-folder of photos per
person) and by the robot (:func:`known_faces` builds a gallery from the people model's named
tracks' face sets; the tracker's own face score is the seed's share of a track's face set,
:func:`world_model.appearance.face_share`, and every face a track is updated with joins its
set: the automatic enrolment of the people it tracks). Encodings are plain vectors: any
encoder of fixed dimension works, with its own threshold.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from world_model.appearance import FACE_MATCH_DISTANCE
from world_model.people import PeopleModel

UNKNOWN = "unknown"
"""The name reported for a face that matches nobody."""


@dataclass(frozen=True, slots=True)
class FaceMatch:
    """The answer for one query face: the best identity's label, or :data:`UNKNOWN`;
    ``distance`` to that identity's nearest encoding (``inf`` with an empty gallery), and
    ``nearest`` the identity at that distance even when it is too far to be named."""

    name: str
    distance: float
    nearest: str | None
    enrolled: bool = False
    """True when :meth:`FaceGallery.identify` enrolled the face under a new label."""

    @property
    def known(self) -> bool:
        return self.name != UNKNOWN and not self.enrolled


class FaceGallery:
    """Face encodings per identity, matched by Euclidean distance."""

    def __init__(
        self, match_distance: float = FACE_MATCH_DISTANCE, max_per_identity: int = 20
    ) -> None:
        if not match_distance > 0.0:
            raise ValueError(f"match_distance must be > 0, got {match_distance!r}")
        if max_per_identity < 1:
            raise ValueError(f"max_per_identity must be >= 1, got {max_per_identity!r}")
        self.match_distance = float(match_distance)
        self.max_per_identity = int(max_per_identity)
        self._faces: dict[str, list[np.ndarray]] = {}
        self._dim: int | None = None
        self._auto = 0

    # enrolment -------------------------------------------------------------------------
    def enrol(self, name: str, encoding: np.ndarray) -> None:
        """Add one encoding to ``name`` (kept: the latest ``max_per_identity``)."""
        if not name or name == UNKNOWN:
            raise ValueError(f"cannot enrol a face under the name {name!r}")
        vec = self._checked(encoding)
        faces = self._faces.setdefault(name, [])
        faces.append(vec)
        if len(faces) > self.max_per_identity:
            del faces[: len(faces) - self.max_per_identity]

    def enrol_all(self, name: str, encodings: Iterable[np.ndarray]) -> None:
        for e in encodings:
            self.enrol(name, e)

    def rename(self, old: str, new: str) -> None:
        """Give an automatically enrolled identity its real name (merging if ``new`` exists)."""
        faces = self._faces.pop(old)
        for f in faces:
            self.enrol(new, f)

    # queries ---------------------------------------------------------------------------
    @property
    def names(self) -> list[str]:
        return list(self._faces)

    def __len__(self) -> int:
        return len(self._faces)

    def distances(self, encoding: np.ndarray) -> dict[str, float]:
        """Distance from ``encoding`` to each identity's nearest encoding."""
        vec = self._checked(encoding)
        return {
            name: float(np.min(np.linalg.norm(np.asarray(faces) - vec, axis=1)))
            for name, faces in self._faces.items()
        }

    def match(self, encoding: np.ndarray) -> FaceMatch:
        """The identity nearest ``encoding``, named if within ``match_distance``."""
        dist = self.distances(encoding)
        if not dist:
            return FaceMatch(UNKNOWN, float("inf"), None)
        nearest = min(dist, key=dist.__getitem__)
        d = dist[nearest]
        return FaceMatch(nearest if d < self.match_distance else UNKNOWN, d, nearest)

    def match_many(self, encodings: list[np.ndarray]) -> list[FaceMatch]:
        """Names for several faces seen together (one photograph, one frame): each face gets
        its nearest identity, but one identity names at most one face (the closest; the
        others are matched to their next identity or left unknown), since a person is not
        twice in one picture."""
        rows = [self.distances(e) for e in encodings]
        out: list[FaceMatch | None] = [None] * len(rows)
        taken: set[str] = set()
        pairs = sorted((d, i, name) for i, row in enumerate(rows) for name, d in row.items())
        for d, i, name in pairs:
            if out[i] is not None or name in taken or d >= self.match_distance:
                continue
            out[i] = FaceMatch(name, d, name)
            taken.add(name)
        for i, row in enumerate(rows):
            if out[i] is None:
                if row:
                    nearest = min(row, key=row.__getitem__)
                    out[i] = FaceMatch(UNKNOWN, row[nearest], nearest)
                else:
                    out[i] = FaceMatch(UNKNOWN, float("inf"), None)
        return [m for m in out if m is not None]

    def identify(self, encoding: np.ndarray, enrol_unknown: bool = True) -> FaceMatch:
        """Match ``encoding``; a known face's encoding is added to its identity (appearance
        drifts), an unknown one is enrolled under a new label ``unknown-N`` when
        ``enrol_unknown`` (automatic enrolment)."""
        m = self.match(encoding)
        if m.name != UNKNOWN:
            self.enrol(m.name, encoding)
            return m
        if not enrol_unknown:
            return m
        self._auto += 1
        label = f"{UNKNOWN}-{self._auto}"
        while label in self._faces:
            self._auto += 1
            label = f"{UNKNOWN}-{self._auto}"
        self.enrol(label, encoding)
        return FaceMatch(label, m.distance, m.nearest, enrolled=True)

    def _checked(self, encoding: np.ndarray) -> np.ndarray:
        vec = np.asarray(encoding, dtype=np.float64).reshape(-1)
        if vec.size == 0 or not np.all(np.isfinite(vec)):
            raise ValueError("a face encoding must be a non-empty vector of finite numbers")
        if self._dim is None:
            self._dim = vec.size
        elif vec.size != self._dim:
            raise ValueError(
                f"face encoding of dimension {vec.size}; this gallery holds dimension {self._dim}"
            )
        return vec


def known_faces(model: PeopleModel, match_distance: float = FACE_MATCH_DISTANCE) -> FaceGallery:
    """A gallery of the named people in ``model``, each with their track's face set."""
    gallery = FaceGallery(match_distance, max_per_identity=max(1, model.max_face_embeddings))
    for track in model.all():
        if track.name is not None and track.name != UNKNOWN:
            gallery.enrol_all(track.name, track.face_embeddings)
    return gallery
