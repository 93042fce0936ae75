"""Tests of the people model: adding/updating/identifying/forgetting tracks, queries, events."""

from __future__ import annotations

import numpy as np
import pytest

from world_model import (
    Clothing,
    PeopleEvent,
    PeopleModel,
    PersonObservation,
    Pose2D,
    Posture,
    Role,
    SemanticMap,
    WalkingAid,
    WorldModel,
)
from world_model.people import QUERYABLE_FIELDS, UnknownTrack
from world_model.places import Furniture, Room, Seat


def obs_at(x_m: float, y_m: float, **extra: object) -> PersonObservation:
    return PersonObservation(pose=Pose2D(x_m, y_m), source="camera", **extra)  # type: ignore[arg-type]


def recorder(model: PeopleModel) -> list[PeopleEvent]:
    events: list[PeopleEvent] = []
    model.subscribe(events.append)
    return events


# add / update ----------------------------------------------------------------------------------
def test_add_assigns_increasing_ids_and_copies_observation() -> None:
    m = PeopleModel(default_ttl_s=12.0)
    emb = np.arange(4, dtype=np.float64)
    a = m.add(obs_at(1.0, 2.0, posture=Posture.SITTING, face_embedding=emb), t_s=5.0)
    b = m.add(obs_at(3.0, 4.0), t_s=6.0, ttl_s=2.0)
    assert (a.id, b.id) == (1, 2)
    assert a.pose == Pose2D(1.0, 2.0) and a.posture is Posture.SITTING
    assert a.first_seen_s == a.last_seen_s == 5.0
    assert a.ttl_s == 12.0 and b.ttl_s == 2.0
    assert a.role is Role.UNKNOWN and a.walking_aid is WalkingAid.UNKNOWN and not a.greeted
    assert a.pose_cov.shape == (3, 3) and np.all(np.isfinite(a.pose_cov))
    assert len(a.face_embeddings) == 1 and a.face_embeddings[0].dtype == np.float32
    emb[0] = 99.0  # the track holds its own copy
    assert a.face_embeddings[0][0] == 0.0
    assert len(m) == 2 and [t.id for t in m] == [1, 2] and m.all() == [a, b]


def test_ids_are_not_reused_after_removal() -> None:
    m = PeopleModel()
    m.add(obs_at(0, 0), t_s=0.0)
    m.remove(1, t_s=1.0)
    assert m.add(obs_at(0, 0), t_s=2.0).id == 2


def test_add_without_pose_is_a_clear_error() -> None:
    m = PeopleModel()
    with pytest.raises(ValueError, match="without a pose.*laser"):
        m.add(PersonObservation(posture=Posture.STANDING, source="laser"), t_s=0.0)
    assert len(m) == 0


def test_update_merges_only_observed_fields() -> None:
    m = PeopleModel()
    cov = np.diag([0.1, 0.1, 0.2])
    t = m.add(
        obs_at(
            1.0,
            1.0,
            pose_cov=cov,
            posture=Posture.STANDING,
            clothing=Clothing(upper_colour="red", upper_type="shirt"),
            age_range=(20, 30),
        ),
        t_s=0.0,
    )
    m.update(
        t.id,
        PersonObservation(
            velocity_mps=(0.5, 0.0),
            clothing=Clothing(upper_colour="blue", glasses=True),
            walking_aid=WalkingAid.CRUTCH,
        ),
        t_s=2.0,
    )
    assert t.pose == Pose2D(1.0, 1.0)  # not observed: kept
    np.testing.assert_array_equal(t.pose_cov, cov)
    assert t.posture is Posture.STANDING and t.age_range == (20, 30)
    assert t.velocity_mps == (0.5, 0.0) and t.walking_aid is WalkingAid.CRUTCH
    assert t.clothing == Clothing(upper_colour="blue", upper_type="shirt", glasses=True)
    assert t.last_seen_s == 2.0 and t.first_seen_s == 0.0
    m.update(t.id, obs_at(2.0, 3.0), t_s=1.0)  # late observation: last_seen does not go back
    assert t.pose == Pose2D(2.0, 3.0) and t.last_seen_s == 2.0


def test_face_embeddings_are_bounded_to_the_most_recent() -> None:
    m = PeopleModel(max_face_embeddings=3)
    t = m.add(obs_at(0, 0, face_embedding=np.full(8, 0.0)), t_s=0.0)
    for i in range(1, 6):
        m.update(t.id, PersonObservation(face_embedding=np.full(8, float(i))), t_s=float(i))
    assert [float(e[0]) for e in t.face_embeddings] == [3.0, 4.0, 5.0]


def test_face_embedding_of_another_dimension_is_rejected_without_change() -> None:
    m = PeopleModel()
    t = m.add(obs_at(0, 0, face_embedding=np.zeros(128)), t_s=0.0)
    events = recorder(m)
    with pytest.raises(ValueError, match="dimension 64.*128"):
        m.update(t.id, obs_at(5.0, 5.0, face_embedding=np.zeros(64)), t_s=1.0)
    assert t.pose == Pose2D(0, 0) and t.last_seen_s == 0.0 and len(t.face_embeddings) == 1
    assert events == []


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"pose_cov": np.eye(2)}, "pose_cov must be a 3x3"),
        ({"pose_cov": np.full((3, 3), np.nan)}, "pose_cov contains NaN"),
        ({"face_embedding": np.zeros((2, 4))}, "face_embedding must be a non-empty 1-D"),
        ({"face_embedding": np.array([1.0, np.inf])}, "face_embedding contains NaN or inf"),
        ({"velocity_mps": (1.0, 2.0, 3.0)}, "velocity_mps must be"),
        ({"age_range": (40, 20)}, "age_range must be"),
    ],
)
def test_bad_observations_are_rejected(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        PersonObservation(**kwargs)  # type: ignore[arg-type]


def test_unknown_track_id_is_a_key_error_naming_the_id() -> None:
    m = PeopleModel()
    m.add(obs_at(0, 0), t_s=0.0)
    for call in (
        lambda: m.update(7, obs_at(0, 0), t_s=1.0),
        lambda: m.get(7),
        lambda: m.identify(7, name="Anna", t_s=1.0),
        lambda: m.mark_greeted(7, t_s=1.0),
        lambda: m.remove(7, t_s=1.0),
    ):
        with pytest.raises(KeyError) as err:
            call()
        assert isinstance(err.value, UnknownTrack)
        assert str(err.value) == "no person track with id 7 (known: 1)"


def test_constructor_validates_arguments() -> None:
    with pytest.raises(ValueError, match="default_ttl_s"):
        PeopleModel(default_ttl_s=0.0)
    with pytest.raises(ValueError, match="max_face_embeddings"):
        PeopleModel(max_face_embeddings=0)
    with pytest.raises(ValueError, match="ttl_s must be > 0"):
        PeopleModel().add(obs_at(0, 0), t_s=0.0, ttl_s=-1.0)


# identify / greet / seat -------------------------------------------------------------------
def test_identify_sets_fields_and_names_are_unique() -> None:
    m = PeopleModel()
    a = m.add(obs_at(0, 0), t_s=0.0)
    b = m.add(obs_at(1, 0), t_s=0.0)
    m.identify(a.id, name="  Anna ", favourite_drink="milk", role=Role.GUEST, t_s=1.0)
    assert (a.name, a.favourite_drink, a.interest, a.role) == ("Anna", "milk", None, Role.GUEST)
    m.identify(a.id, interest="chess", t_s=2.0)
    assert a.favourite_drink == "milk" and a.interest == "chess"  # None leaves fields as they are
    assert m.by_name("anna") is a and m.by_name(" ANNA") is a and m.by_name("Bob") is None
    with pytest.raises(ValueError, match="'ANNA' already belongs to track 1"):
        m.identify(b.id, name="ANNA", t_s=3.0)
    assert b.name is None
    with pytest.raises(ValueError, match="name must not be empty"):
        m.identify(b.id, name="  ", t_s=3.0)
    with pytest.raises(ValueError, match="nothing given"):
        m.identify(b.id, t_s=3.0)
    with pytest.raises(TypeError):
        m.identify(b.id, "Bob", t_s=3.0)  # type: ignore[misc]  # keyword-only


def test_greeting_and_seats() -> None:
    m = PeopleModel()
    a = m.add(obs_at(0, 0), t_s=0.0)
    b = m.add(obs_at(1, 0), t_s=0.0)
    assert m.not_greeted() == [a, b]
    m.mark_greeted(a.id, t_s=1.0)
    assert a.greeted and m.not_greeted() == [b]
    m.assign_seat(a.id, "sofa_left", t_s=2.0)
    assert a.seat_id == "sofa_left"
    with pytest.raises(ValueError, match="'sofa_left' is already assigned to track 1"):
        m.assign_seat(b.id, "sofa_left", t_s=3.0)
    m.assign_seat(a.id, None, t_s=4.0)
    m.assign_seat(b.id, "sofa_left", t_s=5.0)
    assert a.seat_id is None and b.seat_id == "sofa_left"


# forgetting --------------------------------------------------------------------------------
def test_forget_expired_drops_unnamed_tracks_after_their_ttl() -> None:
    m = PeopleModel(default_ttl_s=10.0)
    a = m.add(obs_at(0, 0), t_s=0.0)
    b = m.add(obs_at(1, 0), t_s=0.0, ttl_s=3.0)
    c = m.add(obs_at(2, 0), t_s=0.0, ttl_s=3.0)
    m.update(c.id, obs_at(2, 1), t_s=5.0)  # seen again: its TTL restarts
    assert not b.expired(3.0) and b.expired(3.5)
    assert m.forget_expired(3.0) == []  # exactly at the limit: kept
    assert m.forget_expired(4.0) == [b.id]
    assert b.id not in m and a.id in m and c.id in m
    assert m.forget_expired(9.0) == [c.id]
    assert m.forget_expired(11.0) == [a.id]
    assert len(m) == 0


def test_named_people_are_never_forgotten_only_removed() -> None:
    m = PeopleModel(default_ttl_s=1.0)
    a = m.add(obs_at(0, 0), t_s=0.0)
    m.identify(a.id, name="Charlie", t_s=0.5)
    assert a.expired(100.0)
    assert m.forget_expired(100.0) == []
    assert m.by_name("charlie") is a
    assert m.remove(a.id, t_s=101.0) is a
    assert len(m) == 0 and m.by_name("charlie") is None


# queries -----------------------------------------------------------------------------------
def small_map() -> SemanticMap:
    kitchen = Room("kitchen", ((0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)))
    living = Room("living_room", ((4.0, 0.0), (10.0, 0.0), (10.0, 4.0), (4.0, 4.0)))
    sofa = Furniture(
        "sofa",
        "sofa",
        ((6.0, 3.0), (8.0, 3.0), (8.0, 4.0), (6.0, 4.0)),
        0.45,
        seats=(Seat("sofa_l", "sofa", Pose2D(6.5, 3.4)), Seat("sofa_r", "sofa", Pose2D(7.5, 3.4))),
        room="living_room",
    )
    return SemanticMap(rooms=[kitchen, living], furniture=[sofa])


def test_in_room_uses_the_semantic_map() -> None:
    places = small_map()
    m = PeopleModel()
    k = m.add(obs_at(1.0, 1.0), t_s=0.0)
    l1 = m.add(obs_at(5.0, 2.0), t_s=0.0)
    l2 = m.add(obs_at(9.5, 3.5), t_s=0.0)
    m.add(obs_at(20.0, 20.0), t_s=0.0)  # outside every room
    assert m.in_room("kitchen", places) == [k]
    assert m.in_room("living_room", places) == [l1, l2]
    with pytest.raises(KeyError, match="no room named 'garage'.*kitchen, living_room"):
        m.in_room("garage", places)


def test_nearest_with_predicate_and_max_distance() -> None:
    m = PeopleModel()
    a = m.add(obs_at(1.0, 0.0), t_s=0.0)
    b = m.add(obs_at(3.0, 0.0, posture=Posture.SITTING), t_s=0.0)
    c = m.add(obs_at(-1.0, 0.0), t_s=0.0)  # same distance from the origin as a
    assert m.nearest(0.0, 0.0) is a  # tie: lower id
    assert m.nearest(2.9, 0.1) is b
    assert m.nearest(0.0, 0.0, predicate=lambda t: t.posture is Posture.SITTING) is b
    assert m.nearest(0.0, 0.0, max_distance_m=0.5) is None
    assert m.nearest(0.0, 0.0, max_distance_m=1.0) is a  # inclusive
    assert m.nearest(-5.0, 0.0, max_distance_m=4.0) is c
    assert m.nearest(0.0, 0.0, max_distance_m=2.0, predicate=lambda t: t.id == b.id) is None
    assert PeopleModel().nearest(0.0, 0.0) is None


def test_by_role_where_and_with_attribute() -> None:
    m = PeopleModel()
    host = m.add(obs_at(0, 0, posture=Posture.SITTING), t_s=0.0)
    guest = m.add(obs_at(1, 0, posture=Posture.STANDING), t_s=0.0)
    m.identify(host.id, role=Role.HOST, name="Host", t_s=1.0)
    m.identify(guest.id, role=Role.GUEST, favourite_drink="cola", t_s=1.0)
    assert m.by_role(Role.HOST) == [host] and m.by_role("guest") == [guest]  # type: ignore[arg-type]
    assert m.by_role(Role.REFEREE) == []
    assert m.where(lambda t: t.pose.x_m > 0.5) == [guest]
    assert m.with_attribute("favourite_drink", "cola") == [guest]
    assert m.with_attribute("posture", Posture.SITTING) == [host]
    assert m.with_attribute("posture", "standing") == [guest]
    assert m.with_attribute("name", None) == [guest]
    with pytest.raises(ValueError, match="'colour' is not a queryable.*favourite_drink"):
        m.with_attribute("colour", "red")
    with pytest.raises(ValueError, match="'face_embeddings' is not a queryable"):
        m.with_attribute("face_embeddings", [])
    assert "pose_cov" not in QUERYABLE_FIELDS and "seat_id" in QUERYABLE_FIELDS


# events ------------------------------------------------------------------------------------
def test_events_are_emitted_synchronously_with_changed_fields() -> None:
    m = PeopleModel(default_ttl_s=1.0)
    seen_len: list[int] = []
    m.subscribe(lambda e: seen_len.append(len(m)))  # state is already changed when called
    events = recorder(m)
    a = m.add(obs_at(0, 0, posture=Posture.SITTING), t_s=0.0)
    assert seen_len == [1]
    m.update(a.id, obs_at(0, 0, posture=Posture.STANDING), t_s=0.5)
    m.update(a.id, obs_at(0, 0, posture=Posture.STANDING), t_s=0.5)  # no change: no event
    m.identify(a.id, name="Dana", t_s=0.6)
    m.mark_greeted(a.id, t_s=0.7)
    m.mark_greeted(a.id, t_s=0.8)  # already greeted: no event
    m.assign_seat(a.id, "chair", t_s=0.9)
    b = m.add(obs_at(5, 5), t_s=1.0)
    m.forget_expired(3.0)
    m.remove(a.id, t_s=4.0)
    assert [(e.kind, e.track_id, e.t_s) for e in events] == [
        ("added", a.id, 0.0),
        ("updated", a.id, 0.5),
        ("identified", a.id, 0.6),
        ("greeted", a.id, 0.7),
        ("updated", a.id, 0.9),
        ("added", b.id, 1.0),
        ("forgotten", b.id, 3.0),
        ("removed", a.id, 4.0),
    ]
    assert {"pose", "posture", "first_seen_s", "last_seen_s"} <= set(events[0].fields)
    assert set(events[1].fields) == {"posture", "last_seen_s"}
    assert events[2].fields == ("name",)
    assert events[3].fields == ("greeted",)
    assert events[4].fields == ("seat_id",)


def test_unsubscribe_stops_delivery_and_is_idempotent() -> None:
    m = PeopleModel()
    first: list[PeopleEvent] = []
    second: list[PeopleEvent] = []
    unsubscribe = m.subscribe(first.append)
    m.subscribe(second.append)
    m.add(obs_at(0, 0), t_s=0.0)
    unsubscribe()
    unsubscribe()
    m.add(obs_at(1, 1), t_s=1.0)
    assert [e.track_id for e in first] == [1]
    assert [e.track_id for e in second] == [1, 2]


def test_a_failing_listener_does_not_starve_the_others() -> None:
    m = PeopleModel()
    delivered: list[PeopleEvent] = []

    def broken(event: PeopleEvent) -> None:
        raise RuntimeError("listener bug")

    m.subscribe(broken)
    m.subscribe(delivered.append)
    with pytest.raises(RuntimeError, match="listener bug"):
        m.add(obs_at(0, 0), t_s=0.0)
    assert len(m) == 1 and [e.kind for e in delivered] == ["added"]


# the container -----------------------------------------------------------------------------
def test_world_model_create() -> None:
    empty = WorldModel.create()
    assert empty.places.rooms == {} and len(empty.people) == 0
    places = small_map()
    world = WorldModel.create(places)
    assert world.places is places
    world.people.add(obs_at(5.0, 1.0), t_s=0.0)
    assert len(world.people.in_room("living_room", world.places)) == 1
    assert WorldModel.create().people is not WorldModel.create().people
