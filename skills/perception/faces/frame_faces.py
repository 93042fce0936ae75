"""The faces of one camera frame, for the people the pose network found in it.

A frame's faces come from the camera port when it delivers them (a face node beside the
pose node, as on the simulator: :attr:`executive.port.CameraFrame.face_encodings`), else
from a :class:`~.encoder.FaceEncoder` run on the frame's image when the robot has one, else
there are none. Each face goes to the pose detection whose head box holds it
(:func:`.head_box.assign_faces`).
"""

from __future__ import annotations

import numpy as np

from executive.port import CameraFrame
from skills.perception.faces.encoder import Face, FaceEncoder
from skills.perception.faces.head_box import assign_faces


def port_faces(frame: CameraFrame) -> list[Face]:
    """The faces the camera port delivered with ``frame``."""
    boxes = np.asarray(frame.face_boxes_px, dtype=np.float64).reshape(-1, 4)
    codes = np.asarray(frame.face_encodings, dtype=np.float64)
    if codes.shape[0] != boxes.shape[0]:
        raise ValueError(
            f"camera frame: {boxes.shape[0]} face boxes but {codes.shape[0]} face encodings"
        )
    if not (np.all(np.isfinite(boxes)) and np.all(np.isfinite(codes))):
        raise ValueError("camera frame: face boxes or encodings contain NaN or inf")
    return [
        Face((round(b[0]), round(b[1]), round(b[2]), round(b[3])), codes[i])
        for i, b in enumerate(boxes.tolist())
    ]


def frame_faces(frame: CameraFrame, encoder: FaceEncoder | None = None) -> list[Face]:
    """The port's faces if it sent any, else ``encoder``'s on the image, else none."""
    faces = port_faces(frame)
    if faces or encoder is None:
        return faces
    return encoder.faces(frame.rgb)


def faces_for_detections(
    frame: CameraFrame, keypoints: np.ndarray, encoder: FaceEncoder | None = None
) -> list[Face | None]:
    """For each detection in ``keypoints`` (P, 18, 3), its face or None."""
    faces = frame_faces(frame, encoder)
    idx = assign_faces([f.box_xywh_px for f in faces], keypoints)
    return [None if i is None else faces[i] for i in idx]


class DetectionFaceEncoder:
    """One detection's face encoding in a frame (``encode(frame, keypoints)``, the interface
    :class:`skills.people.describe_guest.DescribeGuest` takes): the port's faces, else
    ``encoder``'s, the one whose centre lies in that detection's head box."""

    def __init__(self, encoder: FaceEncoder | None = None) -> None:
        self.encoder = encoder

    def encode(self, frame: CameraFrame, keypoints: np.ndarray) -> np.ndarray | None:
        face = faces_for_detections(frame, np.asarray(keypoints)[None], self.encoder)[0]
        return None if face is None else face.encoding
