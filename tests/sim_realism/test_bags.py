"""executive.bags: LaserScan and PoseArray from ROS 1 and ROS 2 bags; one clear error each."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from bag_writers import write_bag

from executive.bags import BagError, bag_topics, read_laser_scans, read_pose_arrays

RANGES = [np.array([0.0, 0.007, 1.5, 2.25, 11.0], dtype=np.float32),
          np.array([3.0, 0.0, 0.0, 0.015, 4.5], dtype=np.float32)]  # fmt: skip
LEGS = [np.array([[1.0, 0.2], [1.1, -0.1]]), np.zeros((0, 2))]


@pytest.fixture(params=[False, True], ids=["ros1", "ros2"])
def bag(request: pytest.FixtureRequest, tmp_path: Path) -> Path:
    name = "b" if request.param else "b.bag"
    return write_bag(tmp_path / name, RANGES, LEGS, ros2=request.param)


def test_scans_as_recorded(bag: Path) -> None:
    scans = read_laser_scans(bag, "/scan")
    assert len(scans) == 2
    s = scans[0]
    assert s.frame_id == "right_laser" and s.stamp_s == pytest.approx(100.25)
    assert s.angle_min_rad == pytest.approx(-2.356194) and s.range_min_m == pytest.approx(0.03)
    assert s.scan_time_s == pytest.approx(0.1333) and s.intensities is None
    assert s.ranges_m.dtype == np.float32
    # Zeros and error codes are kept; valid_mask() picks the measured readings.
    assert np.array_equal(s.ranges_m, RANGES[0])
    assert s.valid_mask().tolist() == [False, False, True, True, True]
    assert np.array_equal(scans[1].ranges_m, RANGES[1])
    assert s.sensor_pose.position_m == (0.0, 0.0, 0.0)


def test_pose_arrays(bag: Path) -> None:
    legs = read_pose_arrays(bag, "/legs")
    assert [p.xy_m.shape for p in legs] == [(2, 2), (0, 2)]
    assert np.allclose(legs[0].xy_m, LEGS[0]) and legs[0].frame_id == "right_laser"
    assert bag_topics(bag) == {"/scan": "sensor_msgs/msg/LaserScan",
                               "/legs": "geometry_msgs/msg/PoseArray"}  # fmt: skip


def test_missing_topic_names_the_ones_there(bag: Path) -> None:
    with pytest.raises(BagError, match=r"no topic /front_scan \(topics: /legs, /scan\)"):
        read_laser_scans(bag, "/front_scan")


def test_topic_of_another_type(bag: Path) -> None:
    with pytest.raises(BagError, match="holds geometry_msgs/msg/PoseArray, not .*LaserScan"):
        read_laser_scans(bag, "/legs")


def test_missing_and_corrupt_bags(tmp_path: Path) -> None:
    with pytest.raises(BagError, match="no such bag"):
        read_laser_scans(tmp_path / "nope.bag", "/scan")
    junk = tmp_path / "junk.bag"
    junk.write_bytes(b"#ROSBAG V2.0\n" + bytes(range(256)) * 4)
    with pytest.raises(BagError) as e:
        read_laser_scans(junk, "/scan")
    assert "junk.bag" in str(e.value) and "\n" not in str(e.value)
    empty_dir = tmp_path / "not_a_bag"
    empty_dir.mkdir()
    with pytest.raises(BagError, match="not a readable"):
        bag_topics(empty_dir)


def test_truncated_bag(tmp_path: Path) -> None:
    good = write_bag(tmp_path / "g.bag", RANGES, LEGS, ros2=False)
    cut = tmp_path / "cut.bag"
    cut.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    with pytest.raises(BagError) as e:
        read_laser_scans(cut, "/scan")
    assert "cut.bag" in str(e.value) and "\n" not in str(e.value)
