"""The robot port: the typed interface every adapter implements.

Everything is in SI units and in the map frame unless a name says otherwise
(``_m`` metres, ``_rad`` radians, ``_s`` seconds, ``_mps`` metres per second,
``_radps`` radians per second, ``_px`` pixels).

A robot is a :class:`RobotPort`: a clock plus optional parts (base, head,
laser, camera, speech, gestures, signals). A part the robot lacks is ``None``
and its :class:`Capability` is absent from :attr:`RobotPort.capabilities`;
adapters never fake a part. Skills call :func:`require` in ``setup()`` to fail
early with a clear reason, and reach a part they require through :class:`Parts`
(typed, never ``None``).

Long-running commands (navigation, speech, gaze, pointing, listening) are
non-blocking: they return an :class:`ActionHandle` that the caller polls from
a behaviour's ``update()`` and cancels from its ``terminate()``.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Generic, Protocol, TypeVar, runtime_checkable

import numpy as np

from world_model.geometry import Point3D, Pose2D

T = TypeVar("T")


# --------------------------------------------------------------------------- geometry


@dataclass(frozen=True, slots=True)
class Twist2D:
    """A planar velocity: forward speed [m/s] and turn rate [rad/s]."""

    linear_mps: float = 0.0
    angular_radps: float = 0.0


@dataclass(frozen=True, slots=True)
class Pose3D:
    """A rigid pose in the map frame: position [m] and rotation as a 3x3 matrix.

    ``rotation`` maps vectors from the sensor frame to the map frame. Sensor
    frames follow ROS REP 103: x forward, y left, z up for the laser; the
    camera optical frame is x right, y down, z forward.
    """

    position_m: tuple[float, float, float]
    rotation: tuple[tuple[float, float, float], ...] = ((1, 0, 0), (0, 1, 0), (0, 0, 1))

    def matrix(self) -> np.ndarray:
        """Homogeneous 4x4 transform sensor->map."""
        out = np.eye(4)
        out[:3, :3] = np.asarray(self.rotation, dtype=np.float64)
        out[:3, 3] = self.position_m
        return out


# --------------------------------------------------------------------------- handles


class GoalStatus(enum.Enum):
    """Lifecycle of a non-blocking command."""

    ACTIVE = "ACTIVE"
    SUCCEEDED = "SUCCEEDED"
    FAILED = "FAILED"
    CANCELLED = "CANCELLED"

    @property
    def done(self) -> bool:
        return self is not GoalStatus.ACTIVE


class ActionHandle(Generic[T]):
    """A pollable, cancellable command, filled in by the adapter.

    Callers read :attr:`status`, :attr:`message` (feedback while active, the
    reason when failed) and :attr:`result` (set on success). Adapters call
    :meth:`succeed`, :meth:`fail` and :meth:`feedback`; cancellation calls the
    adapter's ``on_cancel`` hook once, then the handle is CANCELLED.
    """

    __slots__ = ("_status", "_message", "_result", "_on_cancel", "kind")

    def __init__(self, kind: str, on_cancel: _CancelHook | None = None) -> None:
        self.kind = kind
        self._status = GoalStatus.ACTIVE
        self._message = ""
        self._result: T | None = None
        self._on_cancel = on_cancel

    @property
    def status(self) -> GoalStatus:
        return self._status

    @property
    def message(self) -> str:
        return self._message

    @property
    def result(self) -> T | None:
        return self._result

    def cancel(self) -> None:
        """Cancel if still active; a finished handle is left as it is."""
        if self._status is not GoalStatus.ACTIVE:
            return
        self._status = GoalStatus.CANCELLED
        self._message = "cancelled"
        hook, self._on_cancel = self._on_cancel, None
        if hook is not None:
            hook()

    # adapter side -----------------------------------------------------------
    def feedback(self, message: str) -> None:
        if self._status is GoalStatus.ACTIVE:
            self._message = message

    def succeed(self, result: T | None = None, message: str = "") -> None:
        if self._status is GoalStatus.ACTIVE:
            self._status, self._result, self._message = GoalStatus.SUCCEEDED, result, message

    def fail(self, reason: str) -> None:
        if self._status is GoalStatus.ACTIVE:
            self._status, self._message = GoalStatus.FAILED, reason

    def __repr__(self) -> str:
        return f"ActionHandle({self.kind!r}, {self._status.value}, {self._message!r})"


class _CancelHook(Protocol):
    def __call__(self) -> None: ...


# --------------------------------------------------------------------------- sensor data


@dataclass(frozen=True, slots=True)
class LaserScan:
    """One planar laser scan, shaped like ``sensor_msgs/LaserScan``.

    ``ranges_m[i]`` is the range of the beam at ``angle_min_rad + i *
    angle_increment_rad`` in the sensor frame. Following REP 117, a beam with
    no return within ``range_max_m`` is ``+inf``, one closer than
    ``range_min_m`` is ``-inf`` and an invalid reading is ``nan``; drivers of older
    scanners (Hokuyo's, and the simulator's profiles of them) report no return as ``0`` and
    errors as codes below ``range_min_m``. Use only :meth:`valid_mask` readings.
    """

    stamp_s: float
    sensor_pose: Pose3D
    angle_min_rad: float
    angle_max_rad: float
    angle_increment_rad: float
    range_min_m: float
    range_max_m: float
    ranges_m: np.ndarray  # (N,) float32
    intensities: np.ndarray | None = None  # (N,) float32, optional
    scan_time_s: float = 0.1
    frame_id: str = "base_laser"

    def angles_rad(self) -> np.ndarray:
        """Beam angles in the sensor frame [rad], shape (N,)."""
        return self.angle_min_rad + self.angle_increment_rad * np.arange(self.ranges_m.shape[0])

    def valid_mask(self) -> np.ndarray:
        """Beams with a measured range, ``range_min_m <= r <= range_max_m`` (N,) bool."""
        r = self.ranges_m
        with np.errstate(invalid="ignore"):
            return (r >= self.range_min_m) & (r <= self.range_max_m)


@dataclass(frozen=True, slots=True)
class CameraIntrinsics:
    """Pinhole intrinsics [px] of an image of ``width_px`` x ``height_px``."""

    width_px: int
    height_px: int
    fx_px: float
    fy_px: float
    cx_px: float
    cy_px: float

    def matrix(self) -> np.ndarray:
        """The 3x3 camera matrix K."""
        return np.array(
            [[self.fx_px, 0.0, self.cx_px], [0.0, self.fy_px, self.cy_px], [0.0, 0.0, 1.0]]
        )

    @staticmethod
    def from_fov(width_px: int, height_px: int, hfov_rad: float) -> CameraIntrinsics:
        """Square-pixel intrinsics from a horizontal field of view [rad]."""
        f = (width_px / 2.0) / math.tan(hfov_rad / 2.0)
        return CameraIntrinsics(
            width_px, height_px, f, f, (width_px - 1) / 2.0, (height_px - 1) / 2.0
        )


#: OpenPose COCO-18 keypoint order used by :attr:`CameraFrame.keypoints`.
COCO18_KEYPOINTS: tuple[str, ...] = (
    "nose", "neck", "r_shoulder", "r_elbow", "r_wrist", "l_shoulder", "l_elbow", "l_wrist",
    "r_hip", "r_knee", "r_ankle", "l_hip", "l_knee", "l_ankle", "r_eye", "l_eye", "r_ear", "l_ear",
)  # fmt: skip


@dataclass(frozen=True, slots=True)
class ObjectDetection:
    """One object an object-detector node found in a camera frame: its class ``label`` (one
    of the classes the detector was trained on, e.g. the competition's drinks), ``score`` in
    [0, 1] and ``box_px`` ``(x, y, w, h)`` in the frame's image. Detectors miss small and
    occluded objects, confuse similar classes and sometimes fire on nothing."""

    label: str
    score: float
    box_px: tuple[float, float, float, float]


@dataclass(frozen=True, slots=True)
class CameraFrame:
    """One RGB-D frame with 2D pose keypoints, as an OpenPose node would give.

    ``rgb`` is (H, W, 3) uint8 in RGB order; ``depth_m`` is (H, W) float32
    aligned with it, ``nan`` where the sensor has no reading. ``keypoints`` is
    (P, 18, 3) float32: per detected person, :data:`COCO18_KEYPOINTS` as
    ``(u_px, v_px, confidence)``; a missing keypoint has confidence 0.
    ``camera_pose`` maps the optical frame to the map frame.

    ``face_boxes_px`` (F, 4) float32 ``(x, y, w, h)`` and ``face_encodings`` (F, D) float32
    are the faces a face node (detector plus encoder, e.g. dlib's 128-D ResNet) found in this
    frame, in no particular order and not tied to the keypoint rows (the robot assigns them by
    the head box); empty when the camera has no face node.

    ``objects`` are what an object-detector node (a YOLO-style network trained on the
    competition's objects) found in this frame; empty when the robot has none.
    """

    stamp_s: float
    camera_pose: Pose3D
    intrinsics: CameraIntrinsics
    rgb: np.ndarray
    depth_m: np.ndarray
    keypoints: np.ndarray = field(
        default_factory=lambda: np.zeros((0, len(COCO18_KEYPOINTS), 3), dtype=np.float32)
    )
    frame_id: str = "head_camera_optical"
    face_boxes_px: np.ndarray = field(default_factory=lambda: np.zeros((0, 4), dtype=np.float32))
    face_encodings: np.ndarray = field(default_factory=lambda: np.zeros((0, 128), dtype=np.float32))
    objects: tuple[ObjectDetection, ...] = ()


@dataclass(frozen=True, slots=True)
class Utterance:
    """What the speech recogniser heard: text, confidence in [0, 1], time [s]."""

    text: str
    confidence: float
    stamp_s: float


# --------------------------------------------------------------------------- parts


class Capability(enum.Enum):
    """The parts a robot may have."""

    BASE = "base"
    HEAD = "head"
    LASER = "laser"
    CAMERA = "camera"
    SPEECH_OUT = "speech_out"
    SPEECH_IN = "speech_in"
    POINTING = "pointing"
    DOOR_SENSOR = "door_sensor"
    START_BUTTON = "start_button"


class CapabilityMissing(RuntimeError):
    """Raised when a skill needs a part the robot does not have."""


class Clock(Protocol):
    """The adapter's time: simulated seconds in a simulator, wall time on a robot."""

    def now_s(self) -> float: ...

    def sleep_until(self, t_s: float) -> None:
        """Block until the clock reads ``t_s`` (a simulator advances its world)."""
        ...


class Base(Protocol):
    """A mobile base in the map frame."""

    def pose(self) -> Pose2D: ...

    def velocity(self) -> Twist2D: ...

    def navigate_to(
        self, goal: Pose2D, tolerance_m: float = 0.15, tolerance_rad: float = 0.3
    ) -> ActionHandle[None]:
        """Plan and drive to ``goal`` (like Nav2's NavigateToPose)."""
        ...

    def follow_path(self, path: Sequence[Pose2D]) -> ActionHandle[None]:
        """Drive along the given waypoints (like Nav2's FollowPath)."""
        ...

    def set_velocity(self, cmd: Twist2D) -> None:
        """Command a velocity; it holds until changed, cancelled or :meth:`stop`."""
        ...

    def stop(self) -> None:
        """Cancel any navigation goal and command zero velocity."""
        ...


class Head(Protocol):
    """A pan/tilt head carrying the camera."""

    def pan_tilt_rad(self) -> tuple[float, float]: ...

    def set_pan_tilt(self, pan_rad: float, tilt_rad: float) -> ActionHandle[None]: ...

    def look_at(self, target: Point3D) -> ActionHandle[None]: ...


class Laser(Protocol):
    def latest_scan(self) -> LaserScan | None: ...


class Camera(Protocol):
    def latest_frame(self) -> CameraFrame | None: ...


class SpeechOut(Protocol):
    def say(self, text: str) -> ActionHandle[None]:
        """Speak ``text``; the handle succeeds when the sentence has been spoken."""
        ...


class SpeechIn(Protocol):
    def listen(self, timeout_s: float) -> ActionHandle[Utterance]:
        """Listen for one utterance; on timeout the handle succeeds with result ``None``."""
        ...


class Gestures(Protocol):
    def point_at(self, target: Point3D) -> ActionHandle[None]: ...


class Signals(Protocol):
    """Start signals a task waits for."""

    def door_clearance_m(self) -> float:
        """Free range straight ahead of the base [m] (``inf`` if beyond sensor range).

        A closed door in front of the robot reads as its distance; the door
        opening makes the reading jump, which is how @Home robots detect the
        start signal.
        """
        ...

    def start_button_pressed(self) -> bool: ...


@runtime_checkable
class RobotPort(Protocol):
    """A robot as the executive sees it."""

    name: str
    capabilities: frozenset[Capability]
    clock: Clock
    base: Base | None
    head: Head | None
    laser: Laser | None
    camera: Camera | None
    speech_out: SpeechOut | None
    speech_in: SpeechIn | None
    gestures: Gestures | None
    signals: Signals | None


_PART_OF: dict[Capability, str] = {
    Capability.BASE: "base",
    Capability.HEAD: "head",
    Capability.LASER: "laser",
    Capability.CAMERA: "camera",
    Capability.SPEECH_OUT: "speech_out",
    Capability.SPEECH_IN: "speech_in",
    Capability.POINTING: "gestures",
    Capability.DOOR_SENSOR: "signals",
    Capability.START_BUTTON: "signals",
}


def require(robot: RobotPort, *needed: Capability) -> None:
    """Raise :class:`CapabilityMissing` naming every part ``robot`` lacks."""
    missing = [
        c.value
        for c in needed
        if c not in robot.capabilities or getattr(robot, _PART_OF[c]) is None
    ]
    if missing:
        raise CapabilityMissing(f"robot {robot.name!r} lacks: {', '.join(missing)}")


def _present(robot: RobotPort, part: T | None, attr: str) -> T:
    if part is None:
        caps = [c.value for c, a in _PART_OF.items() if a == attr]
        raise CapabilityMissing(f"robot {robot.name!r} lacks: {' or '.join(caps)}")
    return part


class Parts:
    """Typed access to a robot's parts for code that requires them.

    ``Parts(robot).base`` is a :class:`Base`, never ``None``: a part the robot lacks raises
    :class:`CapabilityMissing` naming it. Skills reach it as ``self.parts`` (see
    :class:`executive.skill.SkillBehaviour`), having declared the part in ``requires``.
    """

    __slots__ = ("robot",)

    def __init__(self, robot: RobotPort) -> None:
        self.robot = robot

    @property
    def base(self) -> Base:
        return _present(self.robot, self.robot.base, "base")

    @property
    def head(self) -> Head:
        return _present(self.robot, self.robot.head, "head")

    @property
    def laser(self) -> Laser:
        return _present(self.robot, self.robot.laser, "laser")

    @property
    def camera(self) -> Camera:
        return _present(self.robot, self.robot.camera, "camera")

    @property
    def speech_out(self) -> SpeechOut:
        return _present(self.robot, self.robot.speech_out, "speech_out")

    @property
    def speech_in(self) -> SpeechIn:
        return _present(self.robot, self.robot.speech_in, "speech_in")

    @property
    def gestures(self) -> Gestures:
        return _present(self.robot, self.robot.gestures, "gestures")

    @property
    def signals(self) -> Signals:
        return _present(self.robot, self.robot.signals, "signals")
