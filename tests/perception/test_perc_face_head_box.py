"""Giving faces to pose detections by their head box (skills/perception/faces/head_box.py),
and the frame's faces (frame_faces.py): the port's, an encoder's, or none."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from perception_helpers import IDENTITY, K

from executive.port import CameraFrame
from skills.perception.faces.encoder import Face
from skills.perception.faces.frame_faces import faces_for_detections, frame_faces
from skills.perception.faces.head_box import assign_faces, head_box


def _person(u: float, v: float, scale: float = 1.0, head: bool = True) -> np.ndarray:
    """A standing figure whose nose is at (u, v) [px], 40 px from nose to neck at scale 1."""
    kp = np.zeros((18, 3))
    s = scale
    parts = {0: (0, 0), 1: (0, 40), 2: (-25, 42), 5: (25, 42), 8: (-15, 120), 11: (15, 120),
             14: (-6, -6), 15: (6, -6), 16: (-14, -2), 17: (14, -2)}  # fmt: skip
    for i, (du, dv) in parts.items():
        if not head and i in (0, 14, 15, 16, 17):
            continue
        kp[i] = (u + s * du, v + s * dv, 0.8)
    return kp


def test_head_box_from_head_parts_or_neck_and_shoulders() -> None:
    x, y, w, h = head_box(_person(100, 50))
    assert x < 100 < x + w and y < 50 < y + h and 40 < w < 100
    x, y, w, h = head_box(_person(100, 50, head=False))  # only the neck and shoulders
    assert x < 100 < x + w and y + h < 90 and y < 50
    assert head_box(np.zeros((18, 3))) is None


def test_each_face_goes_to_the_head_that_holds_it() -> None:
    kps = np.stack([_person(60, 50), _person(200, 60, scale=0.7), _person(300, 60)])
    faces = [(190, 45, 22, 22), (45, 35, 30, 30), (150, 150, 20, 20)]  # bob, ann, a hand
    assert assign_faces(faces, kps) == [1, 0, None]
    assert assign_faces([], kps) == [None, None, None]
    assert assign_faces(faces, np.zeros((0, 18, 3))) == []


class _Encoder:
    dimension = 4
    match_distance = 0.6

    def __init__(self) -> None:
        self.calls = 0

    def faces(self, rgb, boxes=None):  # type: ignore[no-untyped-def]
        self.calls += 1
        return [Face((50, 40, 20, 20), np.ones(4))]


def test_port_faces_first_else_the_encoder_else_none() -> None:
    rgb = np.zeros((K.height_px, K.width_px, 3), np.uint8)
    depth = np.full((K.height_px, K.width_px), np.nan, np.float32)
    kps = np.stack([_person(60, 50)]).astype(np.float32)
    bare = CameraFrame(0.0, IDENTITY, K, rgb, depth, kps)
    assert frame_faces(bare) == [] and faces_for_detections(bare, kps) == [None]
    enc = _Encoder()
    got = faces_for_detections(bare, kps, enc)
    assert got[0] is not None and got[0].encoding.shape == (4,) and enc.calls == 1
    port = replace(bare, face_boxes_px=np.array([[48, 38, 24, 24]], np.float32),
                   face_encodings=np.full((1, 128), 0.1, np.float32))  # fmt: skip
    got = faces_for_detections(port, kps, enc)
    assert got[0] is not None and got[0].encoding.shape == (128,) and enc.calls == 1
    bad = replace(port, face_encodings=np.zeros((2, 128), np.float32))
    with pytest.raises(ValueError, match="1 face boxes but 2 face encodings"):
        frame_faces(bad)


def test_detection_encoder_gives_one_persons_face() -> None:
    from skills.perception.faces.frame_faces import DetectionFaceEncoder

    rgb = np.zeros((K.height_px, K.width_px, 3), np.uint8)
    depth = np.full((K.height_px, K.width_px), np.nan, np.float32)
    kps = np.stack([_person(60, 50), _person(200, 60)]).astype(np.float32)
    codes = np.stack([np.full(128, 0.1), np.full(128, 0.7)]).astype(np.float32)
    frame = CameraFrame(0.0, IDENTITY, K, rgb, depth, kps,
                        face_boxes_px=np.array([[190, 45, 22, 22], [48, 38, 24, 24]], np.float32),
                        face_encodings=codes)  # fmt: skip
    enc = DetectionFaceEncoder()
    assert enc.encode(frame, kps[0])[0] == pytest.approx(0.7)  # type: ignore[index]
    assert enc.encode(frame, kps[1])[0] == pytest.approx(0.1)  # type: ignore[index]
    assert enc.encode(frame, _person(300, 150)) is None
