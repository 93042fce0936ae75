"""What the simulated laser sees: walls, range limits, furniture, doors, legs, occlusion."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sim_laser_helpers import (
    NO_PEOPLE,
    body,
    clusters,
    clusters_near,
    laser_for,
    points_map,
    room,
    scene,
)

from sim_adapters.sim.body import Aid
from sim_adapters.sim.leg_shape import OUTLINE_VERTICES
from sim_adapters.sim.sensors.laser import (
    LEG_INSET_M,
    LEG_RADIUS_M,
    BeamFan,
    LaserTargets,
    cast_fan,
)

ROBOT = (1.0, 4.0, 0.0)
"""Base pose in the test room: the scanner (0.15 m ahead) is at (1.15, 4) facing +x."""
SCANNER_X = 1.15
NOISELESS = {"range_sigma_m": 0.0, "range_sigma_fraction": 0.0, "dropout_prob": 0.0,
             "mixed_pixel_prob": 0.0, "range_resolution_m": 0.0}  # fmt: skip


def table(name: str, centre: list[float], size: list[float], height: float, legs: bool) -> dict:
    return {"name": name, "kind": "table", "room": "room", "height_m": height, "legs": legs,
            "footprint": {"centre": centre, "size": size}}  # fmt: skip


def test_fan_geometry_matches_the_spec() -> None:
    las, _ = laser_for(room())
    scan = las.scan(ROBOT, NO_PEOPLE, 0.1)
    assert scan.ranges_m.shape == (round(270 / 0.35) + 1,) == (772,)
    assert scan.ranges_m.dtype == np.float32
    assert scan.angle_increment_rad == pytest.approx(math.radians(0.35))
    assert scan.angle_min_rad == pytest.approx(-scan.angle_max_rad)
    assert scan.angle_max_rad - scan.angle_min_rad == pytest.approx(math.radians(771 * 0.35))
    assert scan.range_min_m == 0.05 and scan.range_max_m == 11.0
    assert scan.intensities is None
    # The sensor pose: mount offset ahead of the base, at the scan height, facing forward.
    m = scan.sensor_pose.matrix()
    assert m[:3, 3] == pytest.approx([SCANNER_X, 4.0, 0.30])
    assert m[:3, 0] == pytest.approx([1.0, 0.0, 0.0])


def test_cast_matches_brute_force_intersection() -> None:
    """The sector-limited caster agrees with intersecting every beam with every target."""
    las, _ = laser_for(room(furniture=[table("t", [3, 5], [1.0, 0.6], 0.75, True),
                                       table("box", [4, 2], [0.8, 0.5], 0.9, False)]))  # fmt: skip
    targets = las.static_targets()
    fan = BeamFan(
        9, -1.0, 0.25, np.cos(-1.0 + 0.25 * np.arange(9)), np.sin(-1.0 + 0.25 * np.arange(9)),
        np.array([0.0, -2 * math.pi]),
    )  # fmt: skip
    for ox, oy, th in [(1.15, 4.0, 0.0), (2.0, 2.0, 2.5), (5.0, 7.0, -2.0)]:
        hits = cast_fan(fan, (ox, oy), th, targets, 20.0)
        for i in range(fan.count):
            a = th - 1.0 + 0.25 * i
            d = np.array([math.cos(a), math.sin(a)])
            best = math.inf
            for x1, y1, x2, y2 in targets.segments:
                e = np.array([x2 - x1, y2 - y1])
                w = np.array([x1 - ox, y1 - oy])
                den = d[0] * e[1] - d[1] * e[0]
                if abs(den) < 1e-12:
                    continue
                u = (w[0] * e[1] - w[1] * e[0]) / den
                t = (w[0] * d[1] - w[1] * d[0]) / den
                if u >= 0 and 0 <= t <= 1:
                    best = min(best, u)
            for cx, cy, r in targets.circles:
                f = np.array([cx - ox, cy - oy])
                along = float(f @ d)
                disc = r * r - (float(f @ f) - along * along)
                if disc >= 0 and along > 0:
                    best = min(best, along - math.sqrt(disc))
            assert hits.range_m[i] == pytest.approx(best, abs=1e-9)


def test_wall_straight_ahead_at_its_distance() -> None:
    las, _ = laser_for(room(), **NOISELESS)
    scan = las.scan(ROBOT, NO_PEOPLE, 0.1)
    a = scan.angles_rad()
    ahead = np.abs(a) < math.radians(25)
    face_m = 6.0 - 0.06 - SCANNER_X  # inner face of the 0.12 m east wall
    assert scan.ranges_m[ahead] == pytest.approx(face_m / np.cos(a[ahead]), abs=1e-5)


def test_full_circle_field_of_view_sees_behind() -> None:
    las, _ = laser_for(room(), fov_deg=360.0, **NOISELESS)
    scan = las.scan(ROBOT, NO_PEOPLE, 0.1)
    assert scan.ranges_m.shape == (round(360 / 0.35) + 1,)
    behind_m = SCANNER_X - 0.06  # the west wall's inner face
    ends = np.r_[0:3, -3:0]
    expected = behind_m / np.abs(np.cos(scan.angles_rad()[ends]))
    assert scan.ranges_m[ends] == pytest.approx(expected, abs=1e-5)
    assert np.all(np.isfinite(scan.ranges_m))


def test_beyond_range_is_plus_inf_and_too_close_minus_inf() -> None:
    # A 30 m long hall: the far wall (28.8 m) is out of range, the side walls are not.
    las, _ = laser_for(room(30.0, 8.0), **NOISELESS)
    scan = las.scan(ROBOT, NO_PEOPLE, 0.1)
    a = scan.angles_rad()
    ahead = np.abs(a) < math.radians(5)
    assert np.all(np.isposinf(scan.ranges_m[ahead]))
    side = np.abs(np.abs(a) - math.pi / 2) < math.radians(5)
    assert np.all(np.isfinite(scan.ranges_m[side]))
    # Beams whose hit would be 11.5 m are +inf; 10.5 m are finite.
    r_ideal = 3.94 / np.abs(np.sin(a))  # side walls' inner faces 3.94 m to either side
    assert np.all(np.isposinf(scan.ranges_m[(r_ideal > 11.5) & (r_ideal < 25)]))
    assert np.all(np.isfinite(scan.ranges_m[(r_ideal > 9.5) & (r_ideal < 10.5)]))
    # A box whose face is 3 cm in front of the scanner: too close.
    box = table("box", [SCANNER_X + 0.03 + 0.1, 4.0], [0.2, 0.4], 1.0, False)
    las, _ = laser_for(room(furniture=[box]), **NOISELESS)
    scan = las.scan(ROBOT, NO_PEOPLE, 0.1)
    assert np.all(np.isneginf(scan.ranges_m[np.abs(scan.angles_rad()) < math.radians(20)]))


def test_furniture_on_legs_shows_small_clusters_solid_furniture_a_segment() -> None:
    centre = [3.5, 4.0]
    size = [0.6, 1.0]  # 0.6 deep along the beam, 1.0 wide across it
    legged, _ = laser_for(room(furniture=[table("t", centre, size, 0.75, True)]), **NOISELESS)
    scan = legged.scan(ROBOT, NO_PEOPLE, 0.1)
    near = clusters_near(scan, tuple(centre), 0.7)
    assert len(near) >= 2
    legs = np.array([[centre[0] + sx * (size[0] / 2 - LEG_INSET_M),
                      centre[1] + sy * (size[1] / 2 - LEG_INSET_M)]
                     for sx in (-1, 1) for sy in (-1, 1)])  # fmt: skip
    for pts in near:
        extent = np.linalg.norm(pts.max(axis=0) - pts.min(axis=0))
        assert extent < 2 * LEG_RADIUS_M + 0.01  # one leg each
        d = np.hypot(pts[:, None, 0] - legs[None, :, 0], pts[:, None, 1] - legs[None, :, 1])
        assert np.all(np.abs(d.min(axis=1) - LEG_RADIUS_M) < 1e-6)  # on a leg's surface
    # The two front legs are seen; the wall behind is seen between them.
    seen = {int(np.argmin(np.hypot(*(legs - p.mean(axis=0)).T))) for p in near}
    assert {0, 1} <= seen
    pts, _ = points_map(scan)
    between = np.abs(pts[:, 1] - 4.0) < 0.3
    assert np.any(pts[between, 0] > 5.9)

    solid, _ = laser_for(room(furniture=[table("t", centre, size, 0.75, False)]), **NOISELESS)
    scan = solid.scan(ROBOT, NO_PEOPLE, 0.1)
    near = clusters_near(scan, tuple(centre), 0.7)
    assert len(near) == 1
    face = near[0]
    assert face[:, 0] == pytest.approx(centre[0] - size[0] / 2, abs=1e-6)
    assert face[:, 1].max() - face[:, 1].min() > size[1] - 0.05


def test_furniture_below_the_scan_plane_is_not_seen() -> None:
    low = [table("low_legs", [3.5, 4.0], [0.6, 1.0], 0.25, True),
           table("low_box", [3.5, 6.0], [0.6, 1.0], 0.2, False)]  # fmt: skip
    las, _ = laser_for(room(furniture=low), **NOISELESS)
    assert las.static_targets().circles.shape[0] == 0
    scan = las.scan(ROBOT, NO_PEOPLE, 0.1)
    pts, _ = points_map(scan)
    inside = (np.abs(pts[:, 0] - 3.5) < 0.5) & (np.abs(pts[:, 1] - 5.0) < 1.6)
    assert not np.any(inside)


def test_closed_door_is_seen_open_door_is_not() -> None:
    door = {"name": "d", "from": [6, 3.5], "to": [6, 4.5], "rooms": ["room", "outside"],
            "open": False}  # fmt: skip
    las, doors = laser_for(room(doors=[door]), **NOISELESS)
    ahead = slice(384, 388)  # the 4 beams nearest straight ahead
    closed = las.scan(ROBOT, NO_PEOPLE, 0.1).ranges_m[ahead]
    assert closed == pytest.approx(6.0 - 0.02 - SCANNER_X, abs=0.002)  # the 4 cm leaf
    doors["d"].is_open = True
    opened = las.scan(ROBOT, NO_PEOPLE, 0.2).ranges_m[ahead]
    assert np.all(np.isposinf(opened))  # through the doorway: nothing within range outside
    doors["d"].is_open = False
    again = las.scan(ROBOT, NO_PEOPLE, 0.3).ranges_m[ahead]
    assert np.array_equal(again, closed)


def test_legs_apart_two_clusters_crossing_one() -> None:
    """A person walking across the beam 2 m ahead: two legs at full stride, one blob when the
    legs pass each other at mid-stance (jump-distance segmentation, 0.1 m)."""
    las, _ = laser_for(room(8.0, 8.0))
    x, y = SCANNER_X + 2.0, 4.0
    apart = scene(body(x, y, math.pi / 2, gait_phase_rad=math.pi / 2, stride_m=0.35))
    scan = las.scan(ROBOT, apart, 0.1)
    found = clusters_near(scan, (x, y), 0.6)
    assert len(found) == 2
    assert apart.outlines.shape[0] == 2 * OUTLINE_VERTICES  # one shaped outline per leg
    for pts in found:  # each cluster lies on a leg's outline (within the range noise)
        assert np.all(_distance_to_targets(pts, np.zeros((0, 3)), apart.outlines) < 0.06)
    centres = sorted(pts[:, 1].mean() for pts in found)
    assert centres[1] - centres[0] > 0.2
    crossing = scene(body(x, y, math.pi / 2, gait_phase_rad=0.0, stride_m=0.35))
    found = clusters_near(las.scan(ROBOT, crossing, 0.2), (x, y), 0.6)
    assert len(found) == 1
    assert found[0].mean(axis=0) == pytest.approx([x - 0.05, y], abs=0.08)


def _distance_to_targets(pts: np.ndarray, circles: np.ndarray, segs: np.ndarray) -> np.ndarray:
    """Distance of each point to the nearest circle outline or segment [m]."""
    best = np.full(pts.shape[0], np.inf)
    for cx, cy, r in circles:
        best = np.minimum(best, np.abs(np.hypot(pts[:, 0] - cx, pts[:, 1] - cy) - r))
    for x1, y1, x2, y2 in segs:
        e = np.array([x2 - x1, y2 - y1])
        t = np.clip(((pts - [x1, y1]) @ e) / (e @ e), 0.0, 1.0)
        best = np.minimum(best, np.hypot(*(pts - ([x1, y1] + t[:, None] * e)).T))
    return best


@pytest.mark.parametrize("aid", [Aid.WALKER, Aid.WHEELCHAIR, Aid.CRUTCH])
def test_walking_aids_are_seen_on_their_outline(aid: Aid) -> None:
    las, _ = laser_for(room(8.0, 8.0), **NOISELESS)
    x, y = SCANNER_X + 2.5, 4.0
    legs = scene(body(x, y, math.pi)).outlines  # the same person without the aid
    people = scene(body(x, y, math.pi, aid=aid))  # facing the robot
    pts, _ = points_map(las.scan(ROBOT, people, 0.1))
    pts = pts[np.hypot(pts[:, 0] - x, pts[:, 1] - y) < 1.0]
    # Every return near the person lies on what the plane cuts of them ...
    segs = np.vstack([people.segments, people.outlines])
    assert np.all(_distance_to_targets(pts, people.circles, segs) < 1e-6)
    # ... and some are on the aid, not on the legs.
    off_legs = _distance_to_targets(pts, np.zeros((0, 3)), legs) > 0.01
    assert off_legs.sum() >= 3, aid


def test_person_behind_another_is_occluded() -> None:
    las, _ = laser_for(room(10.0, 8.0))
    near_xy, far_xy = (SCANNER_X + 2.0, 4.0), (SCANNER_X + 4.0, 4.0)
    # Both stand side-on, so each one's legs line up along the beams.
    front = body(*near_xy, math.pi / 2, pid="front")
    back = body(*far_xy, math.pi / 2, pid="back")
    alone = las.scan(ROBOT, scene(back), 0.1)
    pts, _ = points_map(alone)
    assert np.sum(np.hypot(pts[:, 0] - far_xy[0], pts[:, 1] - far_xy[1]) < 0.3) >= 3
    both = las.scan(ROBOT, scene(front, back), 0.2)
    pts, _ = points_map(both)
    assert np.sum(np.hypot(pts[:, 0] - far_xy[0], pts[:, 1] - far_xy[1]) < 0.3) == 0
    assert np.sum(np.hypot(pts[:, 0] - near_xy[0], pts[:, 1] - near_xy[1]) < 0.3) >= 5


def test_robot_body_is_not_seen_and_clusters_are_wall_only() -> None:
    las, _ = laser_for(room(), **NOISELESS)
    scan = las.scan(ROBOT, NO_PEOPLE, 0.1)
    assert np.all(scan.ranges_m > 0.5)  # nothing near the scanner, though 270 deg look back
    # An empty convex room is one continuous outline: every jump is at a corner at most.
    assert len(clusters(scan)) <= 3


def test_targets_reject_bad_input() -> None:
    with pytest.raises(ValueError, match="non-finite"):
        LaserTargets.of(np.array([[0, 0, np.nan, 1]]), np.zeros((0, 3)), one_sided=False)
    with pytest.raises(ValueError, match="positive radii"):
        LaserTargets.of(np.zeros((0, 4)), np.array([[1.0, 1.0, 0.0]]), one_sided=False)
