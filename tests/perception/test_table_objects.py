"""Objects on a table from detector boxes: known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from executive.port import CameraIntrinsics, ObjectDetection, Pose3D
from skills.perception.objects.table_objects import (
    TableSighting,
    foot_on_plane,
    merge_sightings,
    on_table,
    side_on_table,
)

K = CameraIntrinsics(320, 240, 250.0, 250.0, 160.0, 120.0)


def looking_down(x: float, y: float, z: float) -> Pose3D:
    """A camera at (x, y, z) looking straight down, image x along map +x, image y along -y."""
    return Pose3D((x, y, z), ((1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, -1.0)))


def test_the_box_foot_meets_the_table_top_under_its_pixel() -> None:
    cam = looking_down(1.0, 2.0, 1.75)
    # a box whose bottom centre is the principal point: straight below the camera
    assert foot_on_plane((150.0, 100.0, 20.0, 20.0), K, cam, 0.75) == pytest.approx((1.0, 2.0))
    # 50 px right of it, 1 m below the camera: 0.2 m along +x
    assert foot_on_plane((200.0, 100.0, 20.0, 20.0), K, cam, 0.75) == pytest.approx((1.2, 2.0))
    # a ray that goes up never meets a plane below the camera
    up = Pose3D((0.0, 0.0, 1.0), ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, -1.0, 0.0)))
    assert foot_on_plane((150.0, 0.0, 20.0, 10.0), K, up, 0.75) is None


def test_only_boxes_standing_on_the_table_are_kept() -> None:
    cam = looking_down(1.0, 2.0, 1.75)
    table = np.array([(0.8, 1.8), (1.2, 1.8), (1.2, 2.2), (0.8, 2.2)])
    on = ObjectDetection("cola", 0.9, (150.0, 100.0, 20.0, 20.0))
    off = ObjectDetection("milk", 0.9, (300.0, 100.0, 20.0, 20.0))  # foot at x = 1.56 m
    got = on_table([on, off], K, cam, table, 0.75)
    assert [s.label for s in got] == ["cola"]


def test_sightings_merge_by_place_and_one_frame_flukes_drop() -> None:
    cola = [TableSighting("cola", 0.8, 1.0 + 0.01 * i, 2.0) for i in range(5)]
    wrong = TableSighting("beer", 0.4, 1.02, 2.0)  # the detector's one wrong label
    fluke = TableSighting("wine", 0.9, 1.5, 2.0)  # one frame only
    frames = [[cola[0], fluke], [cola[1], wrong], [cola[2]], [cola[3]], [cola[4]]]
    got = merge_sightings(frames)
    assert [(o.label, o.frames) for o in got] == [("cola", 5)]
    assert got[0].x_m == pytest.approx(1.0 + 0.01 * (0 + 1 + 2 + 3 + 4 + 2) / 6)


def test_sides_are_thirds_across_the_line_of_sight() -> None:
    table = np.array([(3.5, 0.2), (4.5, 0.2), (4.5, 0.7), (3.5, 0.7)])
    viewer = (4.0, 1.35)  # facing -y: +x is on the left
    assert side_on_table(4.35, 0.45, table, viewer) == "left"
    assert side_on_table(3.6, 0.45, table, viewer) == "right"
    assert side_on_table(4.1, 0.45, table, viewer) == "centre"
    beside = (4.0 + 2.0 * math.cos(0.0), 0.45)  # from the +x end the long axis is depth
    assert side_on_table(4.35, 0.45, table, beside) == "centre"
