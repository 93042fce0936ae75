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
from people_sim import PeopleSim, people_sim
from py_trees.common import Status

from athome.testing.scenarios import derive, edit_people, load, write_scenario
from executive.port import Pose3D
from executive.skill import ExecutionResult
from skills.people.laser_feed import laser_people_map
from skills.people.laser_sightings import TrackPeopleByLaser, fuse_laser
from skills.people.sightings import PerceivingSkill

ROBOT = [5.5, 1.2, 0.0]  # in the living room, facing east
ANGEL = [7.6, 0.8, math.pi]  # 2.1 m ahead, facing the robot
ROBIN = [7.6, 1.6, math.pi]  # beside her, dressed like her
LEFT = [5.8, 3.1]  # ~80 degrees to the robot's left: outside the camera's 58 degrees
RIGHT = [5.9, 0.65]  # ~65 degrees to its right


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


def _scenario(tmp_path: Path) -> Path:
    """Angel and Robin, in the same clothes, stand side by side in view. Robin walks out of
    the camera's view to the right and stays there; Angel walks out to the left, waits and
    comes back to where Robin stood (same light, same distance as Robin's views)."""

    def edit(p: dict[str, Any]) -> dict[str, Any] | None:
        if p["id"] == "guest_1":
            script = [
                {"do": "wait", "duration_s": 4.0},
                {"do": "go_to", "target": LEFT},
                {"do": "wait", "duration_s": 4.0},
                {"do": "go_to", "target": ROBIN[:2]},
            ]
            return {**p, "start": ANGEL, "script": script}
        if p["id"] == "guest_2":
            script = [{"do": "wait", "duration_s": 3.0}, {"do": "go_to", "target": RIGHT}]
            angel = next(q for q in load("apartment").people if q.id == "guest_1")
            return {**p, "start": ROBIN, "script": script, "clothing": angel.clothing.model_dump()}
        return None

    base = edit_people(load("apartment"), edit, name="apartment_laser_walk")
    scn = derive(base, {"robot": {"start": ROBOT}}, name="apartment_laser_walk")
    return write_scenario(scn, tmp_path / "apartment_laser_walk.yaml")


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


def test_the_laser_keeps_named_people_out_of_the_cameras_view(tmp_path: Path) -> None:
    path = _scenario(tmp_path)
    s, watch, angel, robin = _walk(path, with_laser=True)
    assert _longest_gap_s(watch.log, angel) > 6.0  # far longer than the tracker's 2 s coast
    back = _last_3_s(watch.log)
    assert back and all(seen == [(angel, "Angel")] for seen in back), back
    people = s.world.people
    for tid, who in ((angel, "guest_1"), (robin, "guest_2")):
        track, truth = people.get(tid), s.truth_xy(who)
        assert math.hypot(track.pose.x_m - truth[0], track.pose.y_m - truth[1]) < 0.5, who
    # out of the camera's view since ~4.5 s, kept active (seen within the 2 s coast) by laser
    assert people.get(robin).last_seen_s > s.now() - 2.0
    assert {t.id for t in people.all()} == {angel, robin}  # no laser-only people

    # without the laser both are lost out of view, and Angel, back where Robin stood, is
    # re-identified by appearance alone: as Robin
    s, watch, angel, robin = _walk(path, with_laser=False)
    back = _last_3_s(watch.log)
    assert back and all(seen and seen[0][0] != angel for seen in back), back
    assert s.world.people.get(angel).last_seen_s < s.now() - 10.0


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
