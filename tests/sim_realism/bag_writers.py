"""Small ROS 1 and ROS 2 bags written with rosbags, for the bag reader's tests."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from rosbags.typesys import Stores, get_typestore

SCAN_TYPE = "sensor_msgs/msg/LaserScan"
POSES_TYPE = "geometry_msgs/msg/PoseArray"


def _msgs(ts, k: int, ranges: np.ndarray, legs: np.ndarray):  # type: ignore[no-untyped-def]
    builtin = ts.types["builtin_interfaces/msg/Time"]
    header_t = ts.types["std_msgs/msg/Header"]
    extra = {"seq": k} if "seq" in header_t.__dataclass_fields__ else {}
    header = header_t(stamp=builtin(sec=100 + k, nanosec=250_000_000), frame_id="right_laser",
                      **extra)  # fmt: skip
    scan = ts.types[SCAN_TYPE](
        header=header, angle_min=-2.356194, angle_max=2.350059, angle_increment=0.0061359,
        time_increment=0.0, scan_time=0.1333, range_min=0.03, range_max=11.0,
        ranges=ranges.astype(np.float32), intensities=np.zeros(0, dtype=np.float32),
    )  # fmt: skip
    point, quat, pose = (
        ts.types[f"geometry_msgs/msg/{n}"] for n in ("Point", "Quaternion", "Pose")
    )
    poses = [pose(position=point(x=float(x), y=float(y), z=0.0),
                  orientation=quat(x=0.0, y=0.0, z=0.0, w=1.0)) for x, y in legs]  # fmt: skip
    return scan, ts.types[POSES_TYPE](header=header, poses=poses)


def write_bag(path: Path, ranges: list[np.ndarray], legs: list[np.ndarray], *, ros2: bool) -> Path:
    """A bag with ``/scan`` (LaserScan) and ``/legs`` (PoseArray), one message each per scan."""
    from rosbags.rosbag1 import Writer as Writer1
    from rosbags.rosbag2 import Writer as Writer2

    ts = get_typestore(Stores.ROS2_JAZZY if ros2 else Stores.ROS1_NOETIC)
    writer = Writer2(path, version=9) if ros2 else Writer1(path)
    serialize = ts.serialize_cdr if ros2 else ts.serialize_ros1
    with writer as w:
        cs = w.add_connection("/scan", SCAN_TYPE, typestore=ts)
        cl = w.add_connection("/legs", POSES_TYPE, typestore=ts)
        for k, (r, lg) in enumerate(zip(ranges, legs, strict=True)):
            scan, poses = _msgs(ts, k, r, lg)
            w.write(cs, (100 + k) * 10**9, serialize(scan, SCAN_TYPE))
            w.write(cl, (100 + k) * 10**9, serialize(poses, POSES_TYPE))
    return path
