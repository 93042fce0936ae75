"""Robot contacts with walls, doors, furniture polygons and people."""

import numpy as np
import pytest

from sim_adapters.sim.nav.collision import CollisionWorld, Contact, robot_contacts
from sim_adapters.sim.nav.geometry import point_segment_distance, signed_distance_to_polygon

SEGMENTS = np.array(
    [
        [0.0, 0.0, 4.0, 0.0],  # south wall
        [4.0, 0.0, 4.0, 3.0],  # east wall
        [2.0, 3.0, 3.0, 3.0],  # door in the north wall
    ]
)
SEG_NAMES = ["south", "east", "front_door"]
SEG_KINDS = ["wall", "wall", "door"]
TABLE = np.array([[1.0, 1.0], [2.0, 1.0], [2.0, 1.5], [1.0, 1.5]])
SOFA = np.array([[3.0, 1.0], [3.5, 1.0], [3.5, 2.0], [3.0, 2.0]])
R = 0.25


@pytest.fixture
def world() -> CollisionWorld:
    return CollisionWorld(
        SEGMENTS, SEG_NAMES, SEG_KINDS, [TABLE, SOFA], ["table", "sofa"], ["furniture"] * 2
    )


def test_no_contacts_in_free_space(world):
    assert world.contacts(0.8, 2.2, R) == []
    # Just touching (penetration under 1 cm) is not a contact.
    assert world.contacts(1.5, R - 0.005, R) == []


def test_wall_contact(world):
    contacts = world.contacts(1.5, R - 0.02, R)
    assert contacts == [Contact("wall", "south", 1.5, 0.0)]
    corner = world.contacts(3.9, 0.1, R)
    assert {c.name for c in corner} == {"south", "east"}


def test_polygon_contact_outside_and_inside(world):
    near = world.contacts(1.5, 1.5 + R - 0.05, R)  # overlapping the table's top edge
    assert near == [Contact("furniture", "table", 1.5, 1.5)]
    inside = world.contacts(3.2, 1.5, R)  # centre inside the sofa, nearest its west side
    assert inside == [Contact("furniture", "sofa", 3.0, 1.5)]


def test_person_contact(world):
    people = np.array([[0.8, 2.2], [3.0, 2.6]])
    radii = np.array([0.2, 0.2])
    hit = world.contacts(0.8, 2.6, R, people, radii, ["alice", "bob"])
    assert len(hit) == 1 and hit[0].kind == "person" and hit[0].name == "alice"
    assert (hit[0].x_m, hit[0].y_m) == pytest.approx((0.8, 2.4))  # alice's surface
    assert world.contacts(0.8, 2.66, R, people, radii, ["alice", "bob"]) == []


def test_disabled_door_gives_no_contact(world):
    at_door = (2.5, 3.0 - R + 0.05)
    assert [c.kind for c in world.contacts(*at_door, R)] == ["door"]
    world.set_segment_enabled("front_door", False)
    assert not world.segment_enabled("front_door")
    assert world.contacts(*at_door, R) == []
    world.set_segment_enabled("front_door", True)
    assert [c.name for c in world.contacts(*at_door, R)] == ["front_door"]
    with pytest.raises(KeyError, match="back_door"):
        world.set_segment_enabled("back_door", False)


def test_thick_segments():
    thick = CollisionWorld(SEGMENTS[:1], ["south"], ["wall"], [], [], [], seg_thickness_m=[0.2])
    assert thick.contacts(1.0, R + 0.05, R) != []  # 5 cm into the 10 cm half-thickness
    assert thick.contacts(1.0, R + 0.1, R) == []


def test_one_off_helper_and_bad_input():
    hits = robot_contacts(
        1.5, 0.1, R, SEGMENTS, SEG_NAMES, SEG_KINDS, [TABLE], ["table"], ["furniture"]
    )
    assert [c.name for c in hits] == ["south"]
    with pytest.raises(ValueError, match="unknown kinds"):
        CollisionWorld(SEGMENTS, SEG_NAMES, ["wall", "wall", "window"], [], [], [])
    with pytest.raises(ValueError, match="3 segments but 2 names"):
        CollisionWorld(SEGMENTS, SEG_NAMES[:2], SEG_KINDS, [], [], [])


def test_fast_path_agrees_with_brute_force_everywhere():
    """The free-space shortcut must never hide a contact: compare with a direct check."""
    rng = np.random.default_rng(3)
    starts = rng.uniform(0.0, 6.0, (30, 2))
    segs = np.hstack([starts, starts + rng.uniform(-1.5, 1.5, (30, 2))])
    thick = rng.uniform(0.0, 0.15, 30)
    names = [f"s{i}" for i in range(30)]
    kinds = ["door" if i % 5 == 0 else "wall" for i in range(30)]
    polys = [TABLE + 2.0, SOFA + (1.0, 3.0)]
    world = CollisionWorld(
        segs, names, kinds, polys, ["table", "sofa"], ["furniture"] * 2, seg_thickness_m=thick
    )
    world.set_segment_enabled("s0", False)
    enabled = np.array([i != 0 for i in range(30)])
    pts = rng.uniform(-1.0, 7.0, (3000, 2))
    d_seg = point_segment_distance(pts, segs) - 0.5 * thick
    d_poly = np.column_stack([signed_distance_to_polygon(pts, p) for p in polys])
    n_contacts = 0
    for k, (x, y) in enumerate(pts):
        got = sorted(c.name for c in world.contacts(x, y, R))
        want = [names[i] for i in np.flatnonzero((d_seg[k] < R - 0.01) & enabled)]
        want += [n for n, d in zip(["table", "sofa"], d_poly[k], strict=True) if d < R - 0.01]
        assert got == sorted(want), (x, y)
        n_contacts += len(got)
    assert n_contacts > 300  # the scene is dense enough to exercise both paths
