"""Fault injection in the simulator: the plan's draws, the sensor wrappers, the injector."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from executive.adapter import FAULT_NAMES, AdapterOptions
from executive.port import GoalStatus, Pose2D
from sim_adapters.sim.adapter import create_session
from sim_adapters.sim.faults.plan import LaserBurst, draw_plan
from sim_adapters.sim.faults.scenario_edits import BLOCKER_SUFFIX, VISITOR_ID
from sim_adapters.sim.faults.sensors import FrozenFrames, spoil
from tasks.receptionist_sheets import score_sheet


def session(faults: tuple[str, ...], seed: int = 3, scenario: str = "apartment"):  # noqa: ANN201
    sheet = score_sheet("2025")
    return create_session(
        AdapterOptions("receptionist", "2025", sheet, None, scenario, seed, faults=faults)
    )


def test_the_plan_is_drawn_from_the_seed_and_faults_do_not_change_each_others_draws() -> None:
    a = draw_plan(FAULT_NAMES, 7, 2)
    assert a == draw_plan(FAULT_NAMES, 7, 2)
    assert a != draw_plan(FAULT_NAMES, 8, 2)
    alone = draw_plan(("camera_dropout",), 7, 2)
    assert alone.camera_dropouts == a.camera_dropouts and alone.speech_error_rate is None
    assert 0.3 <= a.speech_error_rate <= 0.4
    gaps = np.diff([w[0] for w in a.camera_dropouts])
    assert all(w[1] - w[0] == 5.0 for w in a.camera_dropouts) and gaps.min() >= 25.0


def test_a_burst_spoils_one_arc_of_the_scan_with_nan_and_zero() -> None:
    s = session(())
    s.world.run_for(0.2)
    scan = s.robot.laser.latest_scan()
    assert scan is not None
    scan = dataclasses.replace(scan, ranges_m=np.full_like(scan.ranges_m, 2.0))
    bad = spoil(scan, LaserBurst(0.0, 1.0, 0.5, "mixed", 42), 0.3)
    spoilt = np.isnan(bad.ranges_m) | (bad.ranges_m == 0.0)
    assert abs(spoilt.mean() - 0.5) < 0.01
    assert np.isnan(bad.ranges_m).any() and (bad.ranges_m == 0.0).any()
    assert np.count_nonzero(np.diff(spoilt.astype(int)) != 0) <= 2  # one (wrapping) arc
    assert not bad.valid_mask()[spoilt].any()  # a robot using valid_mask ignores them


def test_camera_frames_stop_inside_a_dropout() -> None:
    class Counter:
        period_s = 0.1
        n = 0

        def capture(self, world: object, t_s: float) -> int:
            self.n += 1
            return self.n

    frozen = FrozenFrames(Counter(), ((1.0, 6.0),))
    got = [frozen.capture(None, t) for t in (0.5, 0.9, 1.0, 3.0, 5.9, 6.0)]  # type: ignore[arg-type]
    assert got == [1, 2, 2, 2, 2, 3]


def test_navigation_goals_are_aborted_with_a_controllers_message_and_at_most_three_in_a_row() -> (
    None
):
    s = session(("nav_failures",), seed=1)
    results = []
    for _ in range(12):
        h = s.robot.base.navigate_to(Pose2D(1.55, 2.4, 1.57))
        s.world.run_for(5.0)
        results.append((h.status, h.message))
        h.cancel()
    failed = [m for st, m in results if st is GoalStatus.FAILED]
    assert failed and all("fault" not in m and "inject" not in m for m in failed)
    streak = best = 0
    for st, _ in results:
        streak = streak + 1 if st is GoalStatus.FAILED else 0
        best = max(best, streak)
    assert best <= 3


def test_the_robots_map_has_no_blocker_and_no_visitor() -> None:
    s = session(("blocked_doorway", "seat_taken"))
    assert any(n.endswith(BLOCKER_SUFFIX) for n in s.world.doors)
    assert VISITOR_ID in {p.id for p in s.world.people}
    prior = s.semantic_map()
    assert not any(n.endswith(BLOCKER_SUFFIX) for n in prior.doors)
    assert s.describe()["faults"]["faults"] == ["blocked_doorway", "seat_taken"]


def test_the_seat_the_robot_points_at_is_taken_at_once() -> None:
    s = session(("seat_taken",), seed=1)
    plan = s.fault_plan
    guest = s.world.person(["guest_1", "guest_2"][plan.seat_taken_guest])
    guest.present, guest.x_m, guest.y_m = True, 4.0, 2.0  # standing, not seated yet
    sx, sy, _ = s.world.house.seat_xyth("armchair_east")
    s.robot.gestures.point_at(_pt(sx + 0.1, sy))
    s.world.run_for(2.0)
    visitor = s.world.person(VISITOR_ID)
    assert visitor.present and visitor.seat == "armchair_east"
    assert math.dist((visitor.x_m, visitor.y_m), (sx, sy)) < 1e-9
    assert [e["fault"] for e in s.faults.log] == ["seat_taken"]


def _pt(x: float, y: float):  # noqa: ANN202
    from executive.port import Point3D

    return Point3D(x, y, 0.5)
