"""Naming the faces in a photograph from a folder of known people (``athome describe
--known DIR``), with the robot's own enrolment and matching
(:class:`world_model.face_gallery.FaceGallery`).

``DIR`` holds one sub-folder per person, named after them, with photos of that person (as a
team enrols its operators). Each photo is read, its largest face found (OpenCV's Haar
cascade as in :mod:`.image_people`, else dlib's HOG detector) and encoded by the
:class:`~skills.perception.faces.encoder.FaceEncoder`; the person's encodings are enrolled
under the folder's name. A photo without a face is skipped and reported. In the photograph
described, every face found is encoded the same way and named by
:meth:`FaceGallery.match_many` (the nearest identity within the encoder's threshold, one face
per identity), else ``unknown``, with its distance.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from skills.perception.faces.encoder import Box, FaceEncoder
from skills.perception.photo.image_people import detect_faces
from world_model.face_gallery import FaceGallery, FaceMatch

IMAGE_SUFFIXES = frozenset({".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff", ".webp", ".ppm"})


class KnownFacesError(ValueError):
    """The known-people folder cannot be used (the message names the problem)."""


@dataclass(slots=True)
class KnownFaces:
    """The enrolled gallery and what was skipped while building it."""

    gallery: FaceGallery
    photos: dict[str, int] = field(default_factory=dict)
    """Photos enrolled per name."""
    skipped: list[str] = field(default_factory=list)
    """One line per photo not enrolled (no face found)."""


def largest_face(rgb: np.ndarray, encoder: FaceEncoder) -> Box | None:
    """The largest face in ``rgb``: Haar cascade first, dlib's detector if it has one."""
    faces = detect_faces(cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY))
    if faces:
        return faces[0]
    found = encoder.faces(rgb)
    if not found:
        return None
    return max(found, key=lambda f: f.box_xywh_px[2] * f.box_xywh_px[3]).box_xywh_px


def load_known(
    folder: Path, encoder: FaceEncoder, read_rgb: Callable[[Path], np.ndarray]
) -> KnownFaces:
    """Enrol every person sub-folder of ``folder``; ``read_rgb`` reads one photo (raising on
    a bad file). KnownFacesError when the folder is missing or yields no face at all."""
    if not folder.is_dir():
        raise KnownFacesError(f"{folder}: not a folder of known people")
    people = sorted(p for p in folder.iterdir() if p.is_dir() and not p.name.startswith("."))
    if not people:
        raise KnownFacesError(f"{folder}: no person sub-folders (one folder of photos each)")
    known = KnownFaces(FaceGallery(encoder.match_distance))
    for person in people:
        photos = sorted(
            p for p in person.iterdir() if p.is_file() and p.suffix.lower() in IMAGE_SUFFIXES
        )
        for photo in photos:
            rgb = read_rgb(photo)
            box = largest_face(rgb, encoder)
            if box is None:
                known.skipped.append(f"{photo}: no face found, not enrolled")
                continue
            known.gallery.enrol(person.name, encoder.faces(rgb, [box])[0].encoding)
            known.photos[person.name] = known.photos.get(person.name, 0) + 1
    if not len(known.gallery):
        raise KnownFacesError(f"{folder}: no face found in any photo")
    return known


def name_faces(
    rgb: np.ndarray, faces: list[Box | None], encoder: FaceEncoder, gallery: FaceGallery
) -> list[FaceMatch | None]:
    """The name of each face box in ``faces`` (None where a person has no face)."""
    idx = [i for i, f in enumerate(faces) if f is not None]
    out: list[FaceMatch | None] = [None] * len(faces)
    if not idx:
        return out
    encoded = encoder.faces(rgb, [faces[i] for i in idx])  # type: ignore[misc]
    for i, m in zip(idx, gallery.match_many([f.encoding for f in encoded]), strict=True):
        out[i] = m
    return out
