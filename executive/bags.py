"""Reading recorded ROS 1 and ROS 2 bags into the port's sensor types.

:func:`read_laser_scans` turns ``sensor_msgs/LaserScan`` messages into
:class:`executive.port.LaserScan`; :func:`read_pose_arrays` reads ``geometry_msgs/PoseArray``
(labelled positions, e.g. the leg positions of a labelled laser data set) as ``(K, 2)`` arrays.
Both use ``rosbags`` (no ROS install needed; it is an optional dependency, extras ``ros`` and
``dev``). A ROS 1 bag is a ``.bag`` file, a ROS 2 bag a directory with ``metadata.yaml``.

Ranges are kept exactly as recorded: an old driver's "no return" ``0`` and its error codes
(readings below ``range_min``) stay as they are, so what a detector is trained or tested on is
what the real driver gave (:meth:`~executive.port.LaserScan.valid_mask` picks the readings
to use). The scan's ``sensor_pose`` is the identity: ranges are in the scanner's own frame
(``frame_id`` from the message header), which is also the frame of the label topics.

Every problem (a missing or unreadable bag, a missing topic, a topic of another type) raises
:class:`BagError` with one line naming the bag and the problem.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from executive.port import LaserScan, Pose3D

LASER_SCAN_TYPE = "sensor_msgs/msg/LaserScan"
POSE_ARRAY_TYPE = "geometry_msgs/msg/PoseArray"
_IDENTITY = Pose3D((0.0, 0.0, 0.0), ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)))


class BagError(ValueError):
    """A bag cannot be read as asked (the message is one line naming the bag)."""


@dataclass(frozen=True, slots=True)
class PoseArrayMsg:
    """One ``geometry_msgs/PoseArray``: its stamp [s], frame and positions ``(K, 2)`` [m]
    (x, y of each pose; K may be 0)."""

    stamp_s: float
    frame_id: str
    xy_m: np.ndarray


def _stamp_s(header: Any) -> float:
    return float(header.stamp.sec) + 1e-9 * float(header.stamp.nanosec)


@contextmanager
def _reader(path: Path) -> Iterator[Any]:
    try:
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore
    except ImportError as e:  # pragma: no cover - rosbags is a dev/ros extra
        raise BagError(f"{path}: reading bags needs rosbags (pip install athome[ros])") from e
    if not path.exists():
        raise BagError(f"{path}: no such bag")
    try:
        reader = AnyReader([path], default_typestore=get_typestore(Stores.ROS1_NOETIC))
        reader.open()
    except Exception as e:  # rosbags raises its own error types per format
        raise BagError(f"{path}: not a readable ROS 1 or ROS 2 bag ({_one_line(e)})") from e
    try:
        yield reader
    finally:
        reader.close()


def _one_line(e: BaseException) -> str:
    text = " ".join(str(e).split())
    return text or type(e).__name__


def bag_topics(path: str | Path) -> dict[str, str]:
    """``{topic: message type}`` of a bag (types as ``sensor_msgs/msg/LaserScan``)."""
    p = Path(path)
    with _reader(p) as r:
        return {c.topic: c.msgtype for c in r.connections}


def _read(path: str | Path, topic: str, msgtype: str, convert: Callable[[Any], Any]) -> list[Any]:
    p = Path(path)
    with _reader(p) as r:
        cons = [c for c in r.connections if c.topic == topic]
        if not cons:
            have = ", ".join(sorted({c.topic for c in r.connections})) or "none"
            raise BagError(f"{p}: no topic {topic} (topics: {have})")
        wrong = sorted({c.msgtype for c in cons if c.msgtype != msgtype})
        if wrong:
            raise BagError(f"{p}: topic {topic} holds {wrong[0]}, not {msgtype}")
        out = []
        try:
            for con, _, raw in r.messages(connections=cons):
                out.append(convert(r.deserialize(raw, con.msgtype)))
        except BagError:
            raise
        except Exception as e:
            raise BagError(f"{p}: corrupt message on {topic} ({_one_line(e)})") from e
        return out


def _scan(msg: Any, bag: Path) -> LaserScan:
    ranges = np.asarray(msg.ranges, dtype=np.float32)
    intensities = np.asarray(msg.intensities, dtype=np.float32)
    n = ranges.shape[0]
    if n == 0:
        raise BagError(f"{bag}: a LaserScan with no ranges")
    return LaserScan(
        stamp_s=_stamp_s(msg.header),
        sensor_pose=_IDENTITY,
        angle_min_rad=float(msg.angle_min),
        angle_max_rad=float(msg.angle_max),
        angle_increment_rad=float(msg.angle_increment),
        range_min_m=float(msg.range_min),
        range_max_m=float(msg.range_max),
        ranges_m=ranges,
        intensities=intensities if intensities.shape[0] == n else None,
        scan_time_s=float(msg.scan_time),
        frame_id=str(msg.header.frame_id),
    )


def read_laser_scans(path: str | Path, topic: str) -> list[LaserScan]:
    """Every ``sensor_msgs/LaserScan`` on ``topic``, in the bag's order (ranges as recorded)."""
    p = Path(path)
    return _read(p, topic, LASER_SCAN_TYPE, lambda m: _scan(m, p))


def _poses(msg: Any) -> PoseArrayMsg:
    xy = np.array([(p.position.x, p.position.y) for p in msg.poses], dtype=np.float64)
    return PoseArrayMsg(_stamp_s(msg.header), str(msg.header.frame_id), xy.reshape(-1, 2))


def read_pose_arrays(path: str | Path, topic: str) -> list[PoseArrayMsg]:
    """Every ``geometry_msgs/PoseArray`` on ``topic``, in the bag's order."""
    return _read(path, topic, POSE_ARRAY_TYPE, _poses)
