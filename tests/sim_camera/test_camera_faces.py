"""Faces: OpenCV's Haar frontal-face cascade finds them at 1-2 m, not from behind; they
differ per person and stay the same for one person."""

from __future__ import annotations

import math
from dataclasses import replace

import cv2
import numpy as np
from sim_camera_helpers import body, camera_of, project, room, shoot

from sim_adapters.sim.body import Body
from sim_adapters.sim.scenario.colours import HAIR_COLOURS, SKIN_COLOURS
from sim_adapters.sim.sensors.faces import face_style, face_texture

SKINS = list(SKIN_COLOURS.values())
HAIRS = [HAIR_COLOURS[k] for k in ("black", "brown", "blond", "grey")]
CASCADE = cv2.CascadeClassifier(cv2.data.haarcascades + "haarcascade_frontalface_default.xml")


def person(i: int, x_m: float, facing_rad: float = math.pi) -> Body:
    p = body(x_m, 3.0, facing_rad, name=f"guest{i}", height_m=1.6 + 0.03 * (i % 8))
    return replace(p, params=replace(p.params, skin_rgb=SKINS[i % 6], hair_rgb=HAIRS[i % 4]))


def looking_at_face(cam, p: Body, d_m: float, t_s: float):  # type: ignore[no-untyped-def]
    """A frame with the head tilted to the person's face (as a robot does to greet)."""
    tilt = math.atan2(0.94 * p.params.height_m - cam.spec.height_m, d_m)
    return shoot(cam, [p], tilt_rad=tilt, t_s=t_s)


def faces_found(frame, upscale: int = 2, top: int = 0) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Face boxes ``(N, 4)`` (x, y, w, h) [px] in the image (rows from ``top`` down searched),
    found on the image enlarged ``upscale`` times (a 320 x 240 face at 2 m is 25 px)."""
    grey = cv2.cvtColor(frame.rgb[top : top + 140], cv2.COLOR_RGB2GRAY)
    big = cv2.resize(grey, None, fx=upscale, fy=upscale, interpolation=cv2.INTER_LINEAR)
    found = CASCADE.detectMultiScale(big, 1.1, 3, minSize=(36, 36), maxSize=(150, 150))
    found = np.asarray(found, dtype=float).reshape(-1, 4)
    return found / upscale + np.array([0.0, top, 0.0, 0.0])


def test_haar_cascade_finds_frontal_faces_at_one_to_two_metres() -> None:
    cam = camera_of(room(8.0, 6.0))
    for d in (1.0, 1.5, 2.0):
        hits = 0
        for i in range(12):
            p = person(i, 1.0 + d)
            frame = looking_at_face(cam, p, d, t_s=0.1 * (i + 1))
            head = np.array(project(frame, np.array([1.0 + d, 3.0, 0.9 * p.params.height_m]))[:2])
            boxes = faces_found(frame, top=max(0, int(head[1]) - 70))
            on_head = [b for b in boxes if b[0] <= head[0] <= b[0] + b[2] and
                       b[1] - 0.3 * b[3] <= head[1] <= b[1] + b[3]]  # fmt: skip
            assert len(boxes) <= len(on_head) + 1, (d, i, boxes)  # no faces elsewhere
            hits += bool(on_head)
        assert hits >= 8, (d, hits)  # measured on 24 people: 20, 20 and 18 of 24


def test_no_face_from_behind() -> None:
    cam = camera_of(room(8.0, 6.0))
    for i in range(8):
        for facing, painted in ((0.0, 0), (math.pi, 1)):  # facing away, facing the camera
            p = person(i, 2.5, facing_rad=facing)
            frame = looking_at_face(cam, p, 1.5, t_s=0.1 * (i + 1))
            _, _, heads = cam._people([p])
            m = frame.camera_pose.matrix()
            assert (
                cam.faces.paint(frame.rgb.copy(), frame.depth_m, heads, m[:3, 3], m[:3, :3])
                == painted
            )
            if not painted:
                assert len(faces_found(frame)) == 0


def head_patch(cam, p: Body, t_s: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    frame = looking_at_face(cam, p, 1.0, t_s)
    u, v, _ = project(frame, np.array([2.0, 3.0, p.params.height_m - 0.09]))
    ui, vi = round(u), round(v)
    return frame.rgb[vi - 10 : vi + 12, ui - 10 : ui + 11].astype(float)


def test_faces_differ_per_person_and_stay_the_same_for_one() -> None:
    cam = camera_of(room(8.0, 6.0))
    same_colours = [replace(person(0, 2.0), id=f"twin{k}") for k in range(4)]
    patches = [[head_patch(cam, p, 0.1 * (j + 1) + 10 * k) for j in range(3)]
               for k, p in enumerate(same_colours)]  # fmt: skip
    within = np.mean([np.abs(a[0] - a[1]).mean() for a in patches])  # sensor noise only
    between = np.mean(
        [np.abs(patches[a][0] - patches[b][0]).mean() for a in range(4) for b in range(a + 1, 4)]
    )
    assert between > 2.5 * within, (between, within)
    # Deterministic per identity, independent of the trial seed.
    assert face_style("guest3", False) == face_style("guest3", False)
    assert face_style("guest3", False) != face_style("guest4", False)


def test_glasses_darken_the_eyes() -> None:
    plain = face_style("guest1", False)
    skin, hair = np.array(SKINS[1]), np.array(HAIRS[0])
    a = face_texture(plain, skin, hair)
    b = face_texture(replace(plain, glasses=True), skin, hair)
    eyes = slice(int(32 * (1 - plain.eye_y) - 8), int(32 * (1 - plain.eye_y) + 8))
    assert b[eyes].mean() < a[eyes].mean() - 5
    assert np.allclose(a[-10:], b[-10:])  # the mouth and chin are not touched
