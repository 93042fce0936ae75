"""A few tests of the semantic map (world_model/places.py)."""

from __future__ import annotations

import numpy as np
import pytest

from world_model.geometry import Pose2D
from world_model.places import (
    Door,
    Furniture,
    NamedLocation,
    Room,
    Seat,
    SemanticMap,
    UnknownPlace,
    point_in_polygon,
)

L_SHAPE = ((0.0, 0.0), (4.0, 0.0), (4.0, 1.0), (1.0, 1.0), (1.0, 3.0), (0.0, 3.0))


def arena() -> SemanticMap:
    kitchen = Room("kitchen", ((0.0, 0.0), (4.0, 0.0), (4.0, 3.0), (0.0, 3.0)))
    living = Room("living_room", ((4.0, 0.0), (9.0, 0.0), (9.0, 3.0), (4.0, 3.0)))
    sofa = Furniture(
        "sofa",
        "sofa",
        ((5.0, 2.0), (7.0, 2.0), (7.0, 3.0), (5.0, 3.0)),
        0.45,
        seats=(Seat("sofa_1", "sofa", Pose2D(5.5, 2.4)), Seat("sofa_2", "sofa", Pose2D(6.5, 2.4))),
        room="living_room",
    )
    stool = Furniture(
        "stool",
        "chair",
        ((1.0, 1.0), (1.4, 1.0), (1.4, 1.4), (1.0, 1.4)),
        0.6,
        seats=(Seat("stool", "stool", Pose2D(1.2, 1.2)),),
        room="kitchen",
    )
    table = Furniture("table", "table", ((2.0, 2.0), (3.0, 2.0), (3.0, 2.5), (2.0, 2.5)), 0.75)
    door = Door("kitchen_door", (4.0, 1.0), (4.0, 2.0), ("kitchen", "living_room"))
    entrance = NamedLocation("entrance", Pose2D(8.5, 0.5, 1.57), room="living_room")
    return SemanticMap([kitchen, living], [sofa, stool, table], [door], [entrance])


def test_room_at_finds_the_containing_room_or_none() -> None:
    m = arena()
    assert m.room_at(1.0, 1.0).name == "kitchen"  # type: ignore[union-attr]
    assert m.room_at(6.0, 0.5).name == "living_room"  # type: ignore[union-attr]
    assert m.room_at(20.0, 1.0) is None
    assert m.room_at(-0.1, 1.0) is None


def test_point_in_non_convex_polygon() -> None:
    assert point_in_polygon(0.5, 2.5, L_SHAPE)
    assert point_in_polygon(3.5, 0.5, L_SHAPE)
    assert not point_in_polygon(3.0, 2.0, L_SHAPE)  # in the notch


def test_pose_of_locations_and_centres() -> None:
    m = arena()
    assert m.pose_of("entrance") == Pose2D(8.5, 0.5, 1.57)
    assert m.pose_of("kitchen") == Pose2D(2.0, 1.5, 0.0)
    assert m.pose_of("sofa") == Pose2D(6.0, 2.5, 0.0)
    assert m.pose_of("kitchen_door") == Pose2D(4.0, 1.5, 0.0)
    assert m.door("kitchen_door").width_m == pytest.approx(1.0)


def test_unknown_place_message_lists_known_names() -> None:
    m = arena()
    with pytest.raises(UnknownPlace) as err:
        m.pose_of("garage")
    assert str(err.value) == (
        "nothing named 'garage' in the map "
        "(known: entrance, kitchen, kitchen_door, living_room, sofa, stool, table)"
    )
    with pytest.raises(KeyError, match=r"no room named 'attic' \(known: kitchen, living_room\)"):
        m.room("attic")
    with pytest.raises(UnknownPlace, match=r"no location named 'x' \(known: entrance\)"):
        SemanticMap(locations=[NamedLocation("entrance", Pose2D(0, 0))]).location("x")
    with pytest.raises(UnknownPlace, match=r"\(known: none\)"):
        SemanticMap().door("front")


def test_seats_by_room_and_nearest_furniture() -> None:
    m = arena()
    assert [s.id for s in m.seats("living_room")] == ["sofa_1", "sofa_2"]
    assert [s.id for s in m.seats("kitchen")] == ["stool"]
    assert [s.id for s in m.seats()] == ["sofa_1", "sofa_2", "stool"]
    assert m.seats("bathroom") == []
    assert [f.name for f in m.furniture_in("kitchen")] == ["stool"]
    assert m.nearest_furniture(2.4, 2.4).name == "table"  # type: ignore[union-attr]
    assert SemanticMap().nearest_furniture(0.0, 0.0) is None


def test_duplicate_names_are_rejected() -> None:
    with pytest.raises(ValueError, match="duplicate name in semantic map: 'kitchen'"):
        SemanticMap(rooms=[Room("kitchen", L_SHAPE), Room("kitchen", L_SHAPE)])


def test_learned_places() -> None:
    m = arena()
    assert len(m.learned) == 0
    a = m.learned.add(Pose2D(1.0, 2.0), name="charger", descriptor=np.zeros(4), t_s=3.0)
    b = m.learned.add(Pose2D(5.0, 1.0), t_s=4.0)
    assert (a.id, b.id) == (1, 2) and len(m.learned) == 2
    assert m.learned.get(2) is b and m.learned.named("charger") is a
    assert m.learned.named("nothing") is None
    assert [p.id for p in m.learned] == [1, 2]
    assert m.pose_of("charger") == Pose2D(1.0, 2.0)  # pose_of falls back to learned places
    assert m.pose_of("entrance") == Pose2D(8.5, 0.5, 1.57)  # the map's own names come first


def test_unknown_name_lists_learned_places_too() -> None:
    from world_model.geometry import Pose2D
    from world_model.places import SemanticMap, UnknownPlace

    m = SemanticMap()
    m.learned.add(Pose2D(1.0, 2.0), name="charging_spot")
    assert m.pose_of("charging_spot") == Pose2D(1.0, 2.0)
    with pytest.raises(UnknownPlace, match="charging_spot"):
        m.pose_of("nowhere")
