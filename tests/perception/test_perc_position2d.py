"""Seed 000's 2D-only position: reference limb, calibration table, lateral offset; and the
``athome calibrate-distance`` command that records the table in the simulator."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from perception_helpers import K, level_camera

from executive.cli import main
from skills.perception.camera.coco import L_HIP, L_KNEE, L_SHOULDER, NECK, R_HIP, R_KNEE, R_SHOULDER
from skills.perception.camera.position2d import (
    LimbCalibration,
    limb_lengths_px,
    load_calibration,
    position_2d,
)


def pinhole_table(focal_px: float = K.fx_px) -> LimbCalibration:
    """Limbs of a pinhole camera: length = focal * size / d (torso 0.5 m, thighs 0.42 m)."""
    d = (1.0, 2.0, 3.0, 4.0, 5.0)
    torso = tuple(focal_px * 0.5 / x for x in d)
    thigh = tuple(math.nan if x < 2 else focal_px * 0.42 / x for x in d)  # unseen at 1 m
    return LimbCalibration(focal_px, 1.7, d, {"r_torso": torso, "r_thigh": thigh})


def person(neck_u: float, torso_px: float, thigh_px: float) -> np.ndarray:
    det = np.zeros((18, 3))
    det[[NECK, R_HIP, R_KNEE], 2] = 0.8
    det[NECK, :2] = (neck_u, 60.0)
    det[R_HIP, :2] = (neck_u, 60.0 + torso_px)
    det[R_KNEE, :2] = (neck_u, 60.0 + torso_px + thigh_px)
    return det


def test_distance_is_linear_in_the_inverse_length_and_extrapolates() -> None:
    t = pinhole_table()
    f = K.fx_px
    assert t.distance_m("r_torso", f * 0.5 / 2.5) == pytest.approx(2.5)
    assert t.distance_m("r_torso", f * 0.5 / 8.0) == pytest.approx(8.0)  # beyond the table
    assert t.distance_m("r_torso", f * 0.5 / 0.7) == pytest.approx(0.7)
    assert t.distance_m("r_thigh", f * 0.42 / 1.5) == pytest.approx(1.5)  # below its first row
    assert t.length_times_distance("r_torso") == pytest.approx(f * 0.5)


def test_the_reference_limb_is_the_longest_normalised_one() -> None:
    t = pinhole_table()
    f = K.fx_px
    # Sitting facing the camera at 3 m: the thigh is foreshortened to a third.
    sitting = person(K.cx_px, f * 0.5 / 3.0, f * 0.42 / 3.0 / 3.0)
    est = position_2d(sitting, K, level_camera(), t)
    assert est is not None and est.reference_limb == "r_torso"
    assert est.forward_m == pytest.approx(3.0, rel=1e-6)
    # Bent forward instead: the torso is short, the thigh gives the distance.
    bent = person(K.cx_px, f * 0.5 / 3.0 * 0.6, f * 0.42 / 3.0)
    est = position_2d(bent, K, level_camera(), t)
    assert est is not None and est.reference_limb == "r_thigh"
    assert est.forward_m == pytest.approx(3.0, rel=1e-6)


def test_lateral_offset_is_eq_5_from_the_neck_column() -> None:
    t = pinhole_table()
    f = K.fx_px
    hfov = 2 * math.atan(K.width_px / 2 / f)
    centred = position_2d(person(K.width_px / 2, f * 0.5 / 2, f * 0.42 / 2), K, level_camera(), t)
    assert centred is not None and centred.lateral_m == pytest.approx(0.0, abs=1e-9)
    right = position_2d(person(K.width_px * 0.75, f * 0.5 / 2, f * 0.42 / 2), K, level_camera(), t)
    assert right is not None
    assert right.lateral_m == pytest.approx(-2.0 * math.sin(hfov / 4))  # right: negative y


def test_map_position_uses_the_camera_pose_and_a_table_of_another_focal_length() -> None:
    t = pinhole_table(focal_px=2 * K.fx_px)  # recorded with twice the focal length
    f = K.fx_px
    cam = level_camera(1.0, 2.0, math.pi / 2)  # looking along +y from (1, 2)
    est = position_2d(person(K.width_px / 2, f * 0.5 / 4, f * 0.42 / 4), K, cam, t)
    assert est is not None and est.xy_m == pytest.approx((1.0, 6.0))


def test_no_limb_no_estimate() -> None:
    det = np.zeros((18, 3))
    det[NECK] = (100, 100, 0.9)
    assert position_2d(det, K, level_camera(), pinhole_table()) is None
    assert limb_lengths_px(det) == {}


def test_limb_lengths_need_both_keypoints() -> None:
    det = np.zeros((18, 3))
    det[R_SHOULDER] = (100, 100, 0.8)
    det[L_SHOULDER] = (130, 140, 0.8)
    det[L_HIP] = (130, 200, 0.8)
    det[L_KNEE] = (130, 250, 0.15)  # too weak
    assert limb_lengths_px(det) == {"shoulders": pytest.approx(50.0)}


def test_malformed_tables_are_refused(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="increasing"):
        LimbCalibration(280.0, 1.7, (2.0, 1.0), {})
    with pytest.raises(ValueError, match="unknown limb"):
        LimbCalibration(280.0, 1.7, (1.0, 2.0), {"tail": (1.0, 2.0)})
    bad = tmp_path / "table.json"
    bad.write_text("{not json")
    with pytest.raises(ValueError, match="table.json: cannot read"):
        load_calibration(bad)
    bad.write_text(json.dumps({"focal_px": 280.0}))
    with pytest.raises(ValueError, match="not a limb calibration table"):
        load_calibration(bad)
    with pytest.raises(ValueError, match="cannot read"):
        load_calibration(tmp_path / "missing.json")


def test_the_shipped_table_is_a_pinhole_recording_of_the_default_camera() -> None:
    t = load_calibration()
    assert t.focal_px == pytest.approx(K.fx_px)
    assert "calibrate-distance" in t.source
    col = np.asarray(t.limb_px["shoulders"]) * np.asarray(t.distances_m)
    assert np.isfinite(col).all()
    # Shoulders 0.25 x 1.70 m wide: length x distance = f x 0.425 m, within the keypoint noise.
    assert col == pytest.approx(K.fx_px * 0.425, rel=0.06)


def test_calibrate_distance_command_records_a_table(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "t.json"
    rc = main(["calibrate-distance", "--out", str(out), "--max-distance-m", "3", "--frames", "3"])
    assert rc == 0 and capsys.readouterr().out.strip() == str(out)
    t = load_calibration(out)
    assert t.distances_m == (1.0, 2.0, 3.0)
    torso = np.asarray(t.limb_px["r_torso"])
    assert torso[0] > 1.8 * torso[1] > 2.5 * torso[2]  # about f x 0.49 m / d
    assert math.isnan(t.limb_px["r_shin"][0])  # the shins are below the image at 1 m


def test_calibrate_distance_bad_arguments_exit_2(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "t.json"
    assert main(["calibrate-distance", "--out", str(out), "--max-distance-m", "1"]) == 2
    assert main(["calibrate-distance", "--out", str(out), "--frames", "0"]) == 2
    assert main(["calibrate-distance", "--out", str(out), "--scenario", "nowhere"]) == 2
    assert main(["calibrate-distance", "--out", str(tmp_path)]) == 2  # a directory
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["calibrate-distance", "--out", str(blocker / "t.json")]) == 2
    err = capsys.readouterr().err
    assert "max-distance-m" in err and "frames" in err and "nowhere" in err
    assert err.count("not a file path") == 2 and "Traceback" not in err
    assert not out.exists() and blocker.read_text() == "x"
