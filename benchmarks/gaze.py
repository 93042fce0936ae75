"""gaze_on_speaker_share: how much of a conversation the camera looks at a pacing speaker.

The robot stands still; :class:`skills.gaze.LookAt` keeps its head on the speaker's track in
the world model, which the robot's own perception feeds: every new camera frame goes
through :func:`skills.perception.camera.percept.perceive_frame`, the most certain person updates
the one track (velocity from successive positions, smoothed). The figure is the share of
0.1 s samples during the 30 s of pacing (after the first 0.5 s) in which the camera's
optical axis is within 10 deg of the speaker's head (simulator ground truth, head at 0.94 of
the body height). The detail adds the share a head left looking at the speaker's start
would get.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from py_trees.common import Status

from benchmarks.common import Figure
from executive.adapter import AdapterOptions
from executive.events import NullSink
from executive.scoring import ScoreSheet
from executive.task import TaskContext
from sim_adapters.sim.adapter import create_session
from skills.gaze import LookAt
from skills.perception.camera.percept import PerceptionConfig, perceive_frame
from world_model import PersonObservation, WorldModel

SCENARIO = Path(__file__).with_name("data") / "gaze_pacing.yaml"
WITHIN_RAD = math.radians(10.0)
DURATION_S = 30.0
SETTLE_S = 0.5
DT_S = 0.1


CAMERA_HEIGHT_M = 1.25
"""The scenario's camera height (the default): the optical centre at zero tilt [m]."""


def _axis_error(world, head_xyz: np.ndarray, pan: float, tilt: float) -> float:  # type: ignore[no-untyped-def]
    """Angle [rad] between the camera's optical axis (true robot pose, head joints) and the
    line from the camera to the speaker's head."""
    r = world.robot
    cam = np.array([r.x_m, r.y_m, CAMERA_HEIGHT_M])
    yaw = r.theta_rad + pan
    axis = np.array(
        [math.cos(tilt) * math.cos(yaw), math.cos(tilt) * math.sin(yaw), math.sin(tilt)]
    )
    to = head_xyz - cam
    c = float(axis @ to / np.linalg.norm(to))
    return math.acos(max(-1.0, min(1.0, c)))


def run_trial(seed: int = 1) -> tuple[float, float, int]:
    """(share looking at the speaker, share of a fixed gaze, samples)."""
    sheet = ScoreSheet(task="gaze", rules="2026", time_limit_s=120.0, items=())
    session = create_session(
        AdapterOptions(task="gaze", rules="2026", score_sheet=sheet, scenario=SCENARIO,
                       default_scenario="apartment", seed=seed)
    )  # fmt: skip
    try:
        robot = session.robot
        sim = session.world  # type: ignore[attr-defined]
        wm = WorldModel.create(session.semantic_map())
        ctx = TaskContext("gaze", "2026")
        ctx.bind(robot, wm, NullSink())
        config = PerceptionConfig(colours=False)
        speaker = sim.person("speaker")
        head_z = 0.94 * speaker.spec.height_m
        track_id: int | None = None
        last_stamp, last_xy, vel = -1.0, None, (0.0, 0.0)
        skill: LookAt | None = None
        hits = fixed_hits = samples = 0
        fixed_axis = None
        t_end = DURATION_S
        while robot.clock.now_s() < t_end:
            t = robot.clock.now_s()
            frame = robot.camera.latest_frame() if robot.camera is not None else None
            if frame is not None and frame.stamp_s != last_stamp:
                last_stamp = frame.stamp_s
                percepts = [p for p in perceive_frame(frame, config) if p.position_xy_m]
                if percepts:
                    obs = percepts[0].observation()
                    assert obs is not None and obs.pose is not None
                    xy = (obs.pose.x_m, obs.pose.y_m)
                    if last_xy is not None and t > last_xy[2]:
                        dt = t - last_xy[2]
                        raw = ((xy[0] - last_xy[0]) / dt, (xy[1] - last_xy[1]) / dt)
                        vel = (0.5 * vel[0] + 0.5 * raw[0], 0.5 * vel[1] + 0.5 * raw[1])
                    last_xy = (xy[0], xy[1], t)
                    o = PersonObservation(pose=obs.pose, velocity_mps=vel, source="camera")
                    if track_id is None:
                        track_id = wm.people.add(o, t).id
                        skill = LookAt(ctx, track_id, duration_s=DURATION_S + 5.0)
                        skill.setup()
                    else:
                        wm.people.update(track_id, o, t)
            if skill is not None and skill.status is not Status.FAILURE:
                skill.tick_once()
            robot.clock.sleep_until(t + DT_S)
            if robot.clock.now_s() >= SETTLE_S:
                pan, tilt = sim.head.pan_rad, sim.head.tilt_rad
                head = np.array([speaker.x_m, speaker.y_m, head_z])
                samples += 1
                hits += _axis_error(sim, head, pan, tilt) <= WITHIN_RAD
                if fixed_axis is None:
                    fixed_axis = (0.0, math.atan2(head_z - CAMERA_HEIGHT_M, 2.5))
                fixed_hits += _axis_error(sim, head, *fixed_axis) <= WITHIN_RAD
        return hits / max(1, samples), fixed_hits / max(1, samples), samples
    finally:
        session.close()


def gaze_share(repeats: int) -> Figure:
    share, fixed, n = run_trial()
    return Figure(
        "gaze_on_speaker_share", share, ">= 0.95", share >= 0.95, "share",
        {"fixed_gaze_share": round(fixed, 3), "samples": n, "within_deg": 10,
         "pacing": "1 m each way, 5 s period, 2.5 m away", "perception": "perceive_frame"},
    )  # fmt: skip


BENCHMARKS = {"gaze_on_speaker_share": gaze_share}
