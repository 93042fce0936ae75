"""A robot port :class:`LaserScan` as a ROS 2 (Jazzy) ``sensor_msgs/msg/LaserScan`` message.

Uses the pure-Python ``rosbags`` type store (a development dependency, imported on first
use), so scans can be written to bags or compared with recorded ones without a ROS
install. The simulated scan is instantaneous, so ``time_increment`` is 0; without
intensities the message's ``intensities`` is empty, as real drivers without them send it.
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any

import numpy as np

from executive.port import LaserScan

MSG_TYPE = "sensor_msgs/msg/LaserScan"


@cache
def jazzy_typestore() -> Any:
    """The ``rosbags`` type store for ROS 2 Jazzy."""
    try:
        from rosbags.typesys import Stores, get_typestore
    except ImportError as exc:  # pragma: no cover - rosbags is a dev dependency
        raise ImportError(
            "to_ros_laserscan needs the 'rosbags' package (pip install rosbags)"
        ) from exc
    return get_typestore(Stores.ROS2_JAZZY)


def to_ros_laserscan(scan: LaserScan) -> Any:
    """``scan`` as a ``sensor_msgs/msg/LaserScan`` (stamp split into sec/nanosec)."""
    if not (math.isfinite(scan.stamp_s) and scan.stamp_s >= 0.0):
        raise ValueError(f"scan stamp must be finite and >= 0 for a ROS time, got {scan.stamp_s}")
    types = jazzy_typestore().types
    sec = math.floor(scan.stamp_s)
    nanosec = round((scan.stamp_s - sec) * 1e9)
    if nanosec >= 1_000_000_000:
        sec, nanosec = sec + 1, nanosec - 1_000_000_000
    header = types["std_msgs/msg/Header"](
        stamp=types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec),
        frame_id=scan.frame_id,
    )
    intensities = (
        np.zeros(0, dtype=np.float32)
        if scan.intensities is None
        else np.asarray(scan.intensities, dtype=np.float32)
    )
    return types[MSG_TYPE](
        header=header,
        angle_min=float(scan.angle_min_rad),
        angle_max=float(scan.angle_max_rad),
        angle_increment=float(scan.angle_increment_rad),
        time_increment=0.0,
        scan_time=float(scan.scan_time_s),
        range_min=float(scan.range_min_m),
        range_max=float(scan.range_max_m),
        ranges=np.asarray(scan.ranges_m, dtype=np.float32),
        intensities=intensities,
    )


def to_cdr(scan: LaserScan) -> bytes:
    """``scan`` serialised as a CDR ``sensor_msgs/msg/LaserScan`` (what a ROS 2 bag stores)."""
    return bytes(jazzy_typestore().serialize_cdr(to_ros_laserscan(scan), MSG_TYPE))
