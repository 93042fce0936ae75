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
from sim_adapters.sim.localisation import ToldReading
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
        """The pose the robot believes it has (its localisation, not the truth)."""
        return Pose2D(*self._world.believed_xyth())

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
        x, y, th = self._world.believed_xyth()  # the robot aims from where it thinks it is
        pan, tilt = look_at_angles(x, y, th, target.x_m, target.y_m, target.z_m)
        return self._world.head.move_to(pan, tilt, kind="look_at")


class SimLaserPort:
    """The base laser: the scanner's newest scan (``None`` before its first, at one period),
    its ``sensor_pose`` where the robot believes the scanner is."""

    def __init__(self, world: SimWorld) -> None:
        self._told = ToldReading(world, world.laser, "sensor_pose")

    def latest_scan(self) -> LaserScan | None:
        return self._told.latest()


class SimCameraPort:
    """The head camera: its newest frame (``None`` before its first, at one period), its
    ``camera_pose`` where the robot believes the camera is."""

    def __init__(self, world: SimWorld) -> None:
        self._told = ToldReading(world, world.camera, "camera_pose")

    def latest_frame(self) -> CameraFrame | None:
        return self._told.latest()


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
        """The arm aims from the believed pose, so it really points at the target's true
        counterpart of where the robot thinks the target is."""
        w = self._world
        x, y = w.localisation.to_true(target.x_m, target.y_m, w.t_s)
        return w.gestures.point_at(x, y, target.z_m)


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
