"""The simulated camera's face node (sim_adapters/sim/sensors/face_codes.py): boxes and
128-D encodings of the faces a detector could find, as noisy as dlib's encoder (calibrated
to its 99.38 % LFW accuracy at 0.6), never labelled with who they are."""

from __future__ import annotations

import math

import numpy as np
from sim_camera_helpers import body, camera_of, room, shoot

from sim_adapters.sim.sensors.face_codes import pair_distances, view_gain
from skills.perception.camera.percept import PerceptionConfig, perceive_frame
from world_model.appearance import FACE_MATCH_DISTANCE


def test_frontal_pairs_match_at_dlibs_lfw_error_rates() -> None:
    same, diff = pair_distances(20000, np.random.default_rng(7))
    frr = float(np.mean(same >= FACE_MATCH_DISTANCE))
    far = float(np.mean(diff < FACE_MATCH_DISTANCE))
    accuracy = 1.0 - (frr + far) / 2.0
    assert 0.990 < accuracy < 0.997, (frr, far)  # dlib: 0.9938
    assert frr > 0.002 and far > 0.002  # both kinds of error happen, as in LFW
    assert 0.35 < float(np.median(same)) < 0.47 and 0.7 < float(np.median(diff)) < 0.9


def test_worse_views_are_noisier() -> None:
    assert view_gain(80.0, 0.0) == 1.0
    assert view_gain(20.0, 0.0) > view_gain(40.0, 0.0) == 1.0
    assert view_gain(40.0, 50.0) > view_gain(40.0, 20.0) > 1.0
    same, _ = pair_distances(2000, np.random.default_rng(1), quality_gain=view_gain(20.0, 45.0))
    assert np.mean(same >= FACE_MATCH_DISTANCE) > 0.2  # small turned faces often fail


def test_frames_carry_faces_of_people_facing_the_camera_only() -> None:
    cam = camera_of(room(), seed=3)
    ann = body(3.0, 3.4, math.pi, name="ann", upper="red")
    bob = body(3.2, 2.4, math.pi, name="bob", upper="green")
    away = body(4.0, 3.0, 0.0, name="cleo", upper="blue")  # her back to the camera
    frames = [shoot(cam, [ann, bob, away], t_s=0.1 * i) for i in range(1, 9)]
    for f in frames:
        assert f.face_boxes_px.shape[1] == 4 and f.face_encodings.shape[1] == 128
        assert f.face_boxes_px.shape[0] == f.face_encodings.shape[0] <= 2
    per = [perceive_frame(f, PerceptionConfig(min_certainty=0.3)) for f in frames]
    codes: dict[str, list[np.ndarray]] = {"ann": [], "bob": [], "cleo": []}
    for people in per:
        for p in people:
            assert p.position_xy_m is not None
            who = min(
                (("ann", (3.0, 3.4)), ("bob", (3.2, 2.4)), ("cleo", (4.0, 3.0))),
                key=lambda nw: math.dist(nw[1], p.position_xy_m),
            )[0]
            if p.face is not None:
                codes[who].append(p.face.encoding)
                obs = p.observation()
                assert obs is not None and obs.face_embedding is not None
    assert not codes["cleo"]  # seen from behind: no face
    assert len(codes["ann"]) >= 6 and len(codes["bob"]) >= 6
    a, b = np.array(codes["ann"]), np.array(codes["bob"])
    same = np.linalg.norm(a[:, None] - a[None], axis=2)[np.triu_indices(len(a), 1)]
    cross = np.linalg.norm(a[:, None] - b[None], axis=2)
    assert np.median(same) < FACE_MATCH_DISTANCE < np.median(cross)
    # a second camera (another trial seed) sees the same person with the same face
    other = shoot(camera_of(room(), seed=9), [ann], t_s=0.1)
    assert other.face_encodings.shape[0] == 1
    d_same = np.linalg.norm(a - other.face_encodings[0], axis=1)
    assert np.median(d_same) < FACE_MATCH_DISTANCE
