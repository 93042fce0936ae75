"""The laser as a second modality in the simulator: a named person walks out of the camera's
view (the robot and its head stay still) while the laser still sees them, waits there and
walks back. With the laser fused the camera finds the same track (id and name) when she is
back in view; without it the track is lost while she is out of view and she comes back under
another id. Only the robot's camera and laser are perceived; the truth is read by the test."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from people_sim import PeopleSim, people_sim
from py_trees.common import Status

from athome.testing.scenarios import derive, edit_people, load, write_scenario
from executive.port import Pose3D
from executive.skill import ExecutionResult
from skills.people.laser_feed import laser_people_map, near_polygons
from skills.people.laser_sightings import TrackPeopleByLaser, fuse_laser
from skills.people.sightings import PerceivingSkill
from world_model.places import Polygon, point_in_polygon

SCENES = {
    # arena: robot, Angel, Robin (beside her, dressed like her), a spot ~80 degrees to the
    # robot's left and one ~60-65 degrees to its right (outside the camera's 58 degrees)
    "apartment": ([5.5, 1.2, 0.0], [7.6, 0.8, math.pi], [7.6, 1.6, math.pi], [5.8, 3.1],
                  [5.9, 0.65]),
    "house_b": ([4.5, 6.5, 0.0], [6.6, 6.1, math.pi], [6.6, 6.9, math.pi], [5.0, 7.8],
                [5.6, 5.0]),
}  # fmt: skip


class Watch(PerceivingSkill):
    """Looks straight ahead for ``duration_s``; records every frame's sightings."""

    def __init__(self, s: PeopleSim, duration_s: float) -> None:
        super().__init__("watch", s.ctx, timeout_s=duration_s + 5.0)
        self.duration_s = duration_s
        self.log: list[tuple[float, list[tuple[int, str | None]]]] = []

    def step(self) -> ExecutionResult | None:
        seen = self.look()
        if seen is not None:
            frame, sightings = seen
            self.log.append((frame.stamp_s, [(x.track.id, x.track.name) for x in sightings]))
        return ExecutionResult.success() if self.elapsed_s >= self.duration_s else None


def _scenario(tmp_path: Path, arena: str = "apartment") -> Path:
    """Angel and Robin, in the same clothes, stand side by side in view. Robin walks out of
    the camera's view to the right and stays there; Angel walks out to the left, waits and
    comes back to where Robin stood (same light, same distance as Robin's views)."""
    robot, angel_at, robin_at, left, right = SCENES[arena]
    base = load(arena)
    first, second = base.people[1].id, base.people[2].id  # the two guests
    clothing = base.people[1].clothing.model_dump()

    def edit(p: dict[str, Any]) -> dict[str, Any] | None:
        if p["id"] == first:
            script = [
                {"do": "wait", "duration_s": 4.0},
                {"do": "go_to", "target": left},
                {"do": "wait", "duration_s": 4.0},
                {"do": "go_to", "target": robin_at[:2]},
            ]
            return {**p, "id": "guest_1", "start": angel_at, "script": script}
        if p["id"] == second:
            script = [{"do": "wait", "duration_s": 3.0}, {"do": "go_to", "target": right}]
            return {**p, "id": "guest_2", "start": robin_at, "script": script,
                    "clothing": clothing}  # fmt: skip
        return None

    name = f"{arena}_laser_walk"
    scn = derive(edit_people(base, edit, name=name), {"robot": {"start": robot}}, name=name)
    return write_scenario(scn, tmp_path / f"{name}.yaml")


def _walk(path: Path, with_laser: bool) -> tuple[PeopleSim, Watch, int, int]:
    """Both stand still for 3 s; the robot learns their names (the test tells it which track
    is which by where they stand), then watches for 19 s more."""
    s = people_sim(path, seed=3)
    if with_laser:
        fuse_laser(s.world.people)
    first = Watch(s, 2.5)
    assert s.run(first, 10) is Status.SUCCESS
    last = next(seen for _, seen in reversed(first.log) if len(seen) == 2)  # both in view
    people = s.world.people
    angel, robin = sorted((tid for tid, _ in last), key=lambda t: people.get(t).pose.y_m)
    people.identify(angel, name="Angel", t_s=s.now())
    people.identify(robin, name="Robin", t_s=s.now())
    rest = Watch(s, 19.0)
    assert s.run(rest, 25) is Status.SUCCESS
    return s, rest, angel, robin


def _longest_gap_s(log: list[tuple[float, list[tuple[int, str | None]]]], tid: int) -> float:
    """The longest time between two frames in which the camera saw track ``tid`` [s]."""
    times = [t for t, seen in log if any(i == tid for i, _ in seen)]
    return max(b - a for a, b in zip(times, times[1:], strict=False))


def _last_3_s(log: list[tuple[float, list[tuple[int, str | None]]]]) -> list[list[Any]]:
    return [seen for t, seen in log if t > log[-1][0] - 3.0]


def _placed(s: PeopleSim, tid: int, who: str) -> float:
    """How far track ``tid`` is from person ``who`` [m]."""
    track, truth = s.world.people.get(tid), s.truth_xy(who)
    return math.hypot(track.pose.x_m - truth[0], track.pose.y_m - truth[1])


@pytest.mark.parametrize("arena", ["apartment", "house_b"])
def test_the_laser_keeps_named_people_out_of_the_cameras_view(tmp_path: Path, arena: str) -> None:
    path = _scenario(tmp_path, arena)
    s, watch, angel, robin = _walk(path, with_laser=True)
    assert _longest_gap_s(watch.log, angel) > 5.0  # far longer than the tracker's 2 s coast
    back = _last_3_s(watch.log)
    assert back and all(seen == [(angel, "Angel")] for seen in back), back
    assert _placed(s, angel, "guest_1") < 0.5
    assert _placed(s, robin, "guest_2") < 0.5  # out of the camera's view since ~5 s
    people = s.world.people
    assert people.get(robin).last_seen_s > s.now() - 2.0  # kept active by the laser
    assert {t.id for t in people.all()} == {angel, robin}  # no laser-only people

    # without the laser both are lost out of view and appearance alone re-identifies them:
    # Angel, back where Robin stood, as Robin (apartment), or Robin's track moves onto
    # Angel, leaving Robin's name on the wrong person (house_b)
    s, watch, angel, robin = _walk(path, with_laser=False)
    back = _last_3_s(watch.log)
    angel_lost = not all(seen == [(angel, "Angel")] for seen in back)
    assert angel_lost or _placed(s, robin, "guest_2") > 1.0


def test_track_people_by_laser_feeds_scans_into_the_camera_tracks(tmp_path: Path) -> None:
    """The camera watches for 3.5 s, then only the laser skill runs for 3 s while both
    walk (Robin from 3 s, Angel from 4 s): the laser alone keeps both tracks up to date."""
    s = people_sim(_scenario(tmp_path), seed=3)
    first = Watch(s, 3.5)
    assert s.run(first, 10) is Status.SUCCESS
    tracks = {t for t, _ in first.log[-1][1]}
    assert len(tracks) == 2, first.log[-1]
    camera_end_s = s.now()
    by_laser = TrackPeopleByLaser(s.ctx, duration_s=3.0)
    assert s.run(by_laser, 5) is Status.SUCCESS, by_laser.feedback_message
    assert by_laser.scans >= 20, by_laser.feedback_message  # a 7.5 Hz scanner
    assert by_laser.associated >= 10, by_laser.feedback_message
    people = s.world.people
    for tid in tracks:
        assert people.get(tid).last_seen_s > camera_end_s + 1.0
    # Robin walked out of the camera's view (to the right) and stands there: her track is
    # where she is (Angel, walking, is missed in some scans: the detector's recall)
    truth = s.truth_xy("guest_2")
    near = people.nearest(*truth, max_distance_m=0.5)
    assert near is not None and near.id in tracks


def test_laser_people_are_placed_in_the_map_frame_by_the_scan_pose(tmp_path: Path) -> None:
    """A scan of the walking guests, then the same ranges with the scanner moved and turned
    by 90 degrees: the people move and turn with it, covariances as R C R^T."""
    s = people_sim(_scenario(tmp_path), seed=3)
    found = None
    for k in range(30):  # the scans of 3-6 s, while they walk: the first placing one of them
        s.session.robot.clock.sleep_until(3.0 + 0.1 * k)
        scan = s.session.robot.laser.latest_scan()
        assert scan is not None
        xy, cov = laser_people_map(scan)
        truths = [s.truth_xy("guest_1"), s.truth_xy("guest_2")]
        if any(math.hypot(x - tx, y - ty) < 0.3 for x, y in xy for tx, ty in truths):
            found = scan
            break
    assert found is not None, "the laser placed neither guest within 0.3 m in 3 s"
    scan = found
    turn = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    m = scan.sensor_pose.matrix()
    moved = dataclasses.replace(
        scan,
        sensor_pose=Pose3D((1.0, -2.0, 0.3), tuple(map(tuple, (turn @ m[:3, :3]).tolist()))),
    )
    xy2, cov2 = laser_people_map(moved)
    r = turn[:2, :2]
    np.testing.assert_allclose(xy2, (xy - m[:2, 3]) @ r.T + [1.0, -2.0], atol=1e-9)
    np.testing.assert_allclose(cov2, r @ cov @ r.T, atol=1e-12)


def near_polygon(x_m: float, y_m: float, polygon: Polygon, margin_m: float) -> bool:
    """The point-by-point reference for :func:`near_polygons`: inside ``polygon`` or within
    ``margin_m`` of one of its edges."""
    if point_in_polygon(x_m, y_m, polygon):
        return True
    p = np.asarray(polygon, dtype=np.float64)
    a, b = p, np.roll(p, -1, axis=0)
    ab = b - a
    t = np.clip(((x_m - a[:, 0]) * ab[:, 0] + (y_m - a[:, 1]) * ab[:, 1])
                / np.maximum((ab * ab).sum(1), 1e-12), 0.0, 1.0)  # fmt: skip
    d = np.hypot(a[:, 0] + t * ab[:, 0] - x_m, a[:, 1] + t * ab[:, 1] - y_m)
    return bool(d.min() <= margin_m)


def test_near_polygon_is_inside_or_within_the_margin_of_an_edge() -> None:
    square = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))
    assert near_polygon(0.5, 0.5, square, 0.1)  # inside
    assert near_polygon(1.08, 0.5, square, 0.1)  # 8 cm off the east edge
    assert not near_polygon(1.12, 0.5, square, 0.1)
    assert near_polygon(1.05, 1.05, square, 0.1)  # 7 cm off the corner
    assert not near_polygon(1.08, 1.08, square, 0.1)  # 11 cm off the corner
    pts = [[0.5, 0.5], [1.08, 0.5], [1.12, 0.5], [1.05, 1.05], [1.08, 1.08]]
    assert near_polygons(np.array(pts), [square], 0.1).tolist() == [True, True, False, True, False]


def test_near_polygons_agrees_with_near_polygon_point_by_point() -> None:
    rng = np.random.default_rng(4)
    polys = [
        ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)),
        ((2.0, 0.0), (3.0, 0.5), (2.0, 1.5)),  # a triangle
        ((0.5, 2.0), (2.5, 2.0), (2.5, 2.4), (1.0, 2.4), (1.0, 3.0), (0.5, 3.0)),  # an L
    ]
    pts = rng.uniform(-0.5, 3.5, (400, 2))
    want = [any(near_polygon(x, y, p, 0.1) for p in polys) for x, y in pts]
    assert near_polygons(pts, polys, 0.1).tolist() == want
    assert 50 < sum(want) < 350  # both answers are exercised
    assert near_polygons(np.zeros((0, 2)), polys, 0.1).shape == (0,)
