"""The simulated robot as a :class:`executive.port.RobotPort`: thin parts over a SimWorld.

A part is present only if the scenario's ``robot.capabilities`` declares it.
"""

from __future__ import annotations

from collections.abc import Sequence

from executive.port import (
    ActionHandle,
    Camera,
    CameraFrame,
    Capability,
    CapabilityMissing,
    Laser,
    LaserScan,
    Point3D,
    Twist2D,
    Utterance,
)
from sim_adapters.sim.head import look_at_angles
from sim_adapters.sim.world import SimWorld
from world_model.geometry import Pose2D


class SimClock:
    """Simulated time: ``sleep_until`` steps the world."""

    def __init__(self, world: SimWorld) -> None:
        self._world = world

    def now_s(self) -> float:
        return self._world.t_s

    def sleep_until(self, t_s: float) -> None:
        self._world.advance_to(t_s)


class SimBase:
    """A differential-drive base with a planner (Nav2-like goals) and velocity commands."""

    def __init__(self, world: SimWorld) -> None:
        self._world = world

    def pose(self) -> Pose2D:
        r = self._world.robot
        return Pose2D(r.x_m, r.y_m, r.theta_rad)

    def velocity(self) -> Twist2D:
        r = self._world.robot
        return Twist2D(r.v_mps, r.w_radps)

    def navigate_to(
        self, goal: Pose2D, tolerance_m: float = 0.15, tolerance_rad: float = 0.3
    ) -> ActionHandle[None]:
        return self._world.base.navigate(self._world.nav, goal, tolerance_m, tolerance_rad)

    def follow_path(self, path: Sequence[Pose2D]) -> ActionHandle[None]:
        return self._world.base.follow(self._world.nav, path)

    def set_velocity(self, cmd: Twist2D) -> None:
        self._world.base.set_velocity(cmd.linear_mps, cmd.angular_radps)

    def stop(self) -> None:
        self._world.base.stop()


class SimHead:
    """Pan/tilt with the scenario's limits and speed; goals succeed when reached."""

    def __init__(self, world: SimWorld) -> None:
        self._world = world

    def pan_tilt_rad(self) -> tuple[float, float]:
        h = self._world.head
        return (h.pan_rad, h.tilt_rad)

    def set_pan_tilt(self, pan_rad: float, tilt_rad: float) -> ActionHandle[None]:
        return self._world.head.move_to(pan_rad, tilt_rad)

    def look_at(self, target: Point3D) -> ActionHandle[None]:
        r = self._world.robot
        pan, tilt = look_at_angles(r.x_m, r.y_m, r.theta_rad, target.x_m, target.y_m, target.z_m)
        return self._world.head.move_to(pan, tilt, kind="look_at")


class SimLaserPort:
    """The base laser: the scanner's newest scan (``None`` before its first, at one period)."""

    def __init__(self, world: SimWorld) -> None:
        self._world = world

    def latest_scan(self) -> LaserScan | None:
        entry = self._world.laser
        return entry.read(self._world, self._world.t_s) if entry is not None else None


class SimCameraPort:
    """The head camera: its newest frame (``None`` before its first, at one period)."""

    def __init__(self, world: SimWorld) -> None:
        self._world = world

    def latest_frame(self) -> CameraFrame | None:
        entry = self._world.camera
        return entry.read(self._world, self._world.t_s) if entry is not None else None


class SimSpeechOut:
    def __init__(self, world: SimWorld) -> None:
        self._world = world

    def say(self, text: str) -> ActionHandle[None]:
        return self._world.speech.say(text)


class SimSpeechIn:
    def __init__(self, world: SimWorld) -> None:
        self._world = world

    def listen(self, timeout_s: float) -> ActionHandle[Utterance]:
        return self._world.speech.listen(timeout_s)


class SimGestures:
    def __init__(self, world: SimWorld) -> None:
        self._world = world

    def point_at(self, target: Point3D) -> ActionHandle[None]:
        return self._world.gestures.point_at(target.x_m, target.y_m, target.z_m)


class SimSignals:
    """Door sensor (one laser ray straight ahead) and, if declared, a start button."""

    def __init__(self, world: SimWorld) -> None:
        self._world = world

    def door_clearance_m(self) -> float:
        if Capability.DOOR_SENSOR not in self._world.capabilities:
            raise CapabilityMissing("robot 'sim' lacks: door_sensor")
        return self._world.door_clearance_m()

    def start_button_pressed(self) -> bool:
        if Capability.START_BUTTON not in self._world.capabilities:
            raise CapabilityMissing("robot 'sim' lacks: start_button")
        return self._world.start_button_pressed()


class SimRobot:
    """The robot port of the embedded simulator."""

    def __init__(self, world: SimWorld) -> None:
        caps = world.capabilities
        self.name = "sim"
        self.capabilities: frozenset[Capability] = caps
        self.clock = SimClock(world)
        self.base = SimBase(world) if Capability.BASE in caps else None
        self.head = SimHead(world) if Capability.HEAD in caps else None
        self.laser: Laser | None = SimLaserPort(world) if Capability.LASER in caps else None
        self.camera: Camera | None = SimCameraPort(world) if Capability.CAMERA in caps else None
        self.speech_out = SimSpeechOut(world) if Capability.SPEECH_OUT in caps else None
        self.speech_in = SimSpeechIn(world) if Capability.SPEECH_IN in caps else None
        self.gestures = SimGestures(world) if Capability.POINTING in caps else None
        has_signals = Capability.DOOR_SENSOR in caps or Capability.START_BUTTON in caps
        self.signals = SimSignals(world) if has_signals else None
