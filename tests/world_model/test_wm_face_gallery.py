"""Face enrolment and matching (world_model/face_gallery.py) with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from world_model.face_gallery import UNKNOWN, FaceGallery


def _vec(*head: float) -> np.ndarray:
    v = np.zeros(8)
    v[: len(head)] = head
    return v


def test_nearest_identity_within_the_threshold_is_named() -> None:
    g = FaceGallery(match_distance=0.6)
    g.enrol("ann", _vec(1.0))
    g.enrol("ann", _vec(1.0, 0.2))
    g.enrol("bob", _vec(0.0, 1.0))
    m = g.match(_vec(0.9, 0.1))
    assert m.name == "ann" and m.distance == pytest.approx(np.hypot(0.1, 0.1))
    far = g.match(_vec(-1.0))
    assert far.name == UNKNOWN and far.nearest == "bob" and far.distance == pytest.approx(2**0.5)
    assert not far.known and m.known
    assert g.distances(_vec(0.0, 1.0))["bob"] == 0.0


def test_empty_gallery_and_bad_encodings() -> None:
    g = FaceGallery()
    m = g.match(_vec(1.0))
    assert m.name == UNKNOWN and m.distance == float("inf") and m.nearest is None
    g.enrol("ann", _vec(1.0))
    with pytest.raises(ValueError, match="dimension 3"):
        g.match(np.zeros(3))
    with pytest.raises(ValueError, match="finite"):
        g.enrol("ann", np.full(8, np.nan))
    with pytest.raises(ValueError, match="name"):
        g.enrol(UNKNOWN, _vec(1.0))


def test_unknown_faces_are_enrolled_automatically_and_matched_next_time() -> None:
    g = FaceGallery()
    first = g.identify(_vec(0.0, 0.0, 3.0))
    assert first.enrolled and first.name == "unknown-1" and not first.known
    again = g.identify(_vec(0.0, 0.1, 3.0))
    assert again.name == "unknown-1" and not again.enrolled
    other = g.identify(_vec(3.0))
    assert other.name == "unknown-2"
    assert g.identify(_vec(-3.0), enrol_unknown=False).name == UNKNOWN
    g.rename("unknown-1", "carla")
    assert g.match(_vec(0.0, 0.0, 3.0)).name == "carla" and "unknown-1" not in g.names


def test_several_faces_in_one_picture_are_not_given_one_name_twice() -> None:
    g = FaceGallery(match_distance=0.6)
    g.enrol("ann", _vec(1.0))
    g.enrol("bob", _vec(0.5, 0.7))
    # Both faces are nearest to ann; the closer one gets her, the other falls to bob (0.45
    # away, within the threshold) rather than being named ann too.
    assert g.match(_vec(0.7, 0.3)).name == "ann"
    a, b = g.match_many([_vec(0.95), _vec(0.7, 0.3)])
    assert a.name == "ann"
    assert b.name == "bob" and b.distance == pytest.approx(np.hypot(0.2, 0.4))
    # A third face near nobody stays unknown.
    assert g.match_many([_vec(1.0), _vec(-2.0)])[1].name == UNKNOWN


def test_gallery_keeps_the_latest_encodings() -> None:
    g = FaceGallery(max_per_identity=2)
    for x in (5.0, 1.0, 1.1):
        g.enrol("ann", _vec(x))
    assert g.match(_vec(5.0)).name == UNKNOWN  # the first encoding was dropped


def test_known_faces_of_the_people_model_are_its_named_tracks() -> None:
    from world_model import PeopleModel, PersonObservation, Pose2D
    from world_model.face_gallery import known_faces

    model = PeopleModel()
    ann = model.add(PersonObservation(pose=Pose2D(0, 0), face_embedding=_vec(1.0)), 0.0)
    model.add(PersonObservation(pose=Pose2D(2, 0), face_embedding=_vec(0.0, 1.0)), 0.0)
    model.identify(ann.id, name="Ann", t_s=0.1)
    g = known_faces(model)
    assert g.names == ["Ann"]  # the unnamed track is not in the gallery
    assert g.match(_vec(0.9)).name == "Ann" and g.match(_vec(0.0, 1.0)).name == UNKNOWN
