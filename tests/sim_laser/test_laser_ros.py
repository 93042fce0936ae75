"""A simulated scan as a ROS 2 Jazzy sensor_msgs/msg/LaserScan, through CDR and back."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from sim_laser_helpers import NO_PEOPLE, laser_for, room

from sim_adapters.sim.sensors.laser_ros import MSG_TYPE, jazzy_typestore, to_cdr, to_ros_laserscan


def test_round_trip_through_cdr() -> None:
    box = {"name": "box", "kind": "cabinet", "room": "room", "height_m": 1.0,
           "footprint": {"centre": [1.17, 4.0], "size": [0.02, 0.4]}}  # fmt: skip
    las, _ = laser_for(room(30.0, 8.0, furniture=[box]))
    scan = las.scan((1.0, 4.0, 0.0), NO_PEOPLE, 12.3)
    assert np.isposinf(scan.ranges_m).any() and np.isneginf(scan.ranges_m).any()
    back = jazzy_typestore().deserialize_cdr(to_cdr(scan), MSG_TYPE)
    assert back.header.stamp.sec == 12
    assert back.header.stamp.nanosec == pytest.approx(300_000_000, abs=1)
    assert back.header.frame_id == "base_laser"
    assert back.angle_min == pytest.approx(scan.angle_min_rad)
    assert back.angle_max == pytest.approx(scan.angle_max_rad)
    assert back.angle_increment == pytest.approx(scan.angle_increment_rad)
    assert back.scan_time == pytest.approx(0.1) and back.time_increment == 0.0
    assert (back.range_min, back.range_max) == pytest.approx((0.05, 11.0))
    assert np.array_equal(back.ranges, scan.ranges_m)  # +inf / -inf survive (REP 117)
    assert back.intensities.shape == (0,)
    # Nothing beyond the standard message's fields is carried.
    fields = {f.name for f in dataclasses.fields(back)} - {"__msgtype__"}
    assert fields == {"header", "angle_min", "angle_max", "angle_increment", "time_increment",
                      "scan_time", "range_min", "range_max", "ranges", "intensities"}  # fmt: skip


def test_stamp_must_be_a_ros_time() -> None:
    las, _ = laser_for(room())
    with pytest.raises(ValueError, match="stamp"):
        to_ros_laserscan(las.scan((1.0, 4.0, 0.0), NO_PEOPLE, -1.0))
    with pytest.raises(ValueError, match="stamp"):
        to_ros_laserscan(las.scan((1.0, 4.0, 0.0), NO_PEOPLE, math.nan))
    msg = to_ros_laserscan(las.scan((1.0, 4.0, 0.0), NO_PEOPLE, 0.9999999999))
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (1, 0)
