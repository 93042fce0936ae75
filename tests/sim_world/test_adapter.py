"""The session factory and the robot port's parts: capabilities, head, signals, description."""

from __future__ import annotations

import importlib
import json
import math
import tomllib
from pathlib import Path

import pytest
from sim_world_helpers import ROOT, scenario, wait

from executive.adapter import AdapterError, AdapterOptions, ScenarioError
from executive.events import SCORE, TRUTH, ListSink
from executive.port import Capability, CapabilityMissing, GoalStatus, Point3D, RobotPort
from executive.scoring import ScoreSheet
from sim_adapters.sim.adapter import SimSession, create_session
from sim_adapters.sim.scenario import SCENARIO_DIR
from tasks.inspection import TASK
from world_model.places import SemanticMap


def options(scenario_path: Path | None = None, sheet: ScoreSheet | None = None) -> AdapterOptions:
    return AdapterOptions(
        task="inspection",
        rules="2025",
        score_sheet=sheet if sheet is not None else TASK.score_sheet("2025"),
        scenario=scenario_path,
        default_scenario="apartment_inspection",
        seed=4,
    )


def test_entry_point_names_the_factory() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    target = project["project"]["entry-points"]["athome.adapters"]["sim"]
    module, attr = target.split(":")
    assert getattr(importlib.import_module(module), attr) is create_session


def test_default_session() -> None:
    session = create_session(options())
    robot = session.robot
    assert isinstance(robot, RobotPort)
    assert robot.name == "sim"
    assert Capability.LASER in robot.capabilities and robot.laser is not None
    assert Capability.CAMERA in robot.capabilities and robot.camera is not None
    for part in ("base", "head", "speech_out", "speech_in", "gestures", "signals"):
        assert getattr(robot, part) is not None, part
    assert isinstance(session.semantic_map(), SemanticMap)
    assert "inspection_point" in session.semantic_map().locations
    assert session.referee.summary().max_score == 300
    assert session.world.scenario.name == "apartment_inspection"
    session.close()


def test_scenario_by_bare_name_or_path() -> None:
    by_name = create_session(options(Path("apartment_inspection_door_closed")))
    assert by_name.world.scenario.name == "apartment_inspection_door_closed"
    by_path = create_session(options(SCENARIO_DIR / "apartment.yaml"))
    assert by_path.world.scenario.name == "apartment"


def test_bad_scenario_is_a_scenario_error() -> None:
    with pytest.raises(ScenarioError, match="unknown scenario"):
        create_session(options(Path("no_such_scenario")))


def test_negative_seed_is_refused() -> None:
    opts = options()
    with pytest.raises(AdapterError, match="seed must be >= 0"):
        create_session(AdapterOptions(**{**opts.__dict__, "seed": -1}))


def test_unknown_judge_fails_when_the_session_starts() -> None:
    sheet = TASK.score_sheet("2025")
    broken = sheet.model_copy(
        update={
            "items": (
                *sheet.items[:-1],
                sheet.items[-1].model_copy(update={"judge": {"type": "vibes"}}),
            )
        }
    )
    with pytest.raises(AdapterError, match="unknown judge type 'vibes'"):
        create_session(options(sheet=broken))


def test_attach_receives_truth_and_score_events() -> None:
    session = create_session(options())
    sink = ListSink()
    session.attach(sink)
    session.robot.clock.sleep_until(1.0)
    assert session.robot.clock.now_s() == pytest.approx(1.0)
    truth = sink.of_kind(TRUTH)
    assert [e.t_s for e in truth] == [0.0, 0.5, 1.0]
    assert truth[0].data == {
        "robot": [1.55, -1.2, 1.571],
        "people": {"referee": [2.45, 0.55, 2.19]},
    }
    session.world.referee.on_collision(session.world, "wall:wall_0")  # type: ignore[union-attr]
    assert sink.of_kind(SCORE)[0].data["item"] == "collision"


def test_describe_is_json_and_names_the_arena() -> None:
    session = create_session(options())
    desc = json.loads(json.dumps(session.describe()))
    assert desc["name"] == "apartment_inspection"
    assert {d["name"] for d in desc["doors"]} >= {"entrance", "exit"}
    assert desc["simulator"]["dt_s"] == 0.05
    assert "laser" in desc["simulator"]["capabilities"]
    assert desc["scenario_file"].endswith("apartment_inspection.yaml")


def session_with(capabilities: list[str]) -> SimSession:
    sc = scenario({"robot": {"capabilities": capabilities}}, base="apartment_inspection")
    return SimSession(sc, options())


def test_undeclared_parts_are_none() -> None:
    robot = session_with(["base", "speech_out", "laser"]).robot
    assert robot.capabilities == frozenset(
        {Capability.BASE, Capability.SPEECH_OUT, Capability.LASER}
    )
    assert robot.head is None and robot.speech_in is None and robot.gestures is None
    assert robot.signals is None and robot.laser is not None and robot.camera is None


def test_start_button_only_when_declared() -> None:
    session = session_with(["base", "start_button"])
    signals = session.robot.signals
    assert signals is not None
    assert not signals.start_button_pressed()
    session.robot.clock.sleep_until(2.5)
    assert signals.start_button_pressed()
    with pytest.raises(CapabilityMissing, match="door_sensor"):
        signals.door_clearance_m()
    door_only = session_with(["base", "door_sensor"]).robot.signals
    assert door_only is not None
    with pytest.raises(CapabilityMissing, match="start_button"):
        door_only.start_button_pressed()


def test_head_look_at_reaches_the_target_at_its_speed() -> None:
    session = create_session(options())
    world, head = session.world, session.robot.head
    assert head is not None
    # The robot faces +y; a point to its left (west) at head height means pan +pi/2, less the
    # heading error of its localisation (it aims from the pose it believes it has).
    assert session.robot.base is not None
    believed = session.robot.base.pose()
    x, y = believed.x_m, believed.y_m
    handle = head.look_at(Point3D(x - 2.0, y, 1.2))
    wait(world, handle, 5.0)
    assert handle.status is GoalStatus.SUCCEEDED
    pan = math.pi - believed.theta_rad
    assert 0.0 < abs(pan - math.pi / 2) < math.radians(3.0)
    assert head.pan_tilt_rad() == pytest.approx((pan, 0.0), abs=1e-6)
    assert world.t_s == pytest.approx(pan / 1.5, abs=world.dt_s)
    behind = head.look_at(Point3D(x, y - 2.0, 1.2))
    assert behind.status is GoalStatus.FAILED and "limit" in behind.message
    down = wait(world, head.set_pan_tilt(0.0, -0.5), 5.0)
    assert down.status is GoalStatus.SUCCEEDED and head.pan_tilt_rad() == (0.0, -0.5)


def test_pointing_takes_time_and_is_recorded() -> None:
    session = create_session(options())
    world, gestures = session.world, session.robot.gestures
    assert gestures is not None
    handle = gestures.point_at(Point3D(2.0, 2.0, 0.5))
    world.run_for(1.0)
    assert handle.status is GoalStatus.ACTIVE
    world.run_for(0.55)
    assert handle.status is GoalStatus.SUCCEEDED
    # The arm aims from the believed pose: it points at the true counterpart of (2, 2).
    ((t_s, x, y, z),) = world.gestures.pointed
    assert (t_s, z) == (1.5, 0.5) and (x, y) == world.localisation.to_true(2.0, 2.0, 1.5)
    assert 0.0 < math.hypot(x - 2.0, y - 2.0) < 0.15
    cancelled = gestures.point_at(Point3D(3.0, 2.0, 0.5))
    cancelled.cancel()
    world.run_for(2.0)
    assert len(world.gestures.pointed) == 1
