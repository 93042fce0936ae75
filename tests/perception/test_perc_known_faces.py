"""Naming faces in real photographs with dlib (the faces extra, in the dev extra so CI has
it): ``athome describe IMAGE --known DIR`` on matplotlib's Grace Hopper portrait and
scikit-image's astronaut photo (Eileen Collins), the known folders built from other crops and
mirror images of the same photos (the only face photos available offline)."""

from __future__ import annotations

import json
import re
from functools import cache
from pathlib import Path

import cv2
import numpy as np
import pytest
import skimage.data
from matplotlib import cbook

from executive.cli import main
from skills.perception.faces import dlib_encoder
from skills.perception.faces.dlib_encoder import DlibFaceEncoder, FaceModelMissing
from skills.perception.faces.encoder import FaceEncoder
from skills.perception.photo.image_people import detect_faces


@cache
def _encoder() -> DlibFaceEncoder:
    return DlibFaceEncoder()


def _hopper_bgr() -> np.ndarray:
    return cv2.imread(str(cbook.get_sample_data("grace_hopper.jpg", asfileobj=False)))


def _astronaut_bgr() -> np.ndarray:
    return cv2.cvtColor(skimage.data.astronaut(), cv2.COLOR_RGB2BGR)


def _known(tmp: Path, with_eileen: bool = True) -> Path:
    gh, ast = _hopper_bgr(), _astronaut_bgr()
    (tmp / "known" / "grace").mkdir(parents=True)
    cv2.imwrite(str(tmp / "known" / "grace" / "mirror.jpg"), gh[:, ::-1])
    crop = cv2.resize(gh[60:500, 60:460], None, fx=0.8, fy=0.8)
    cv2.imwrite(str(tmp / "known" / "grace" / "crop.jpg"), crop)
    (tmp / "known" / "grace" / "notes.txt").write_text("not a photo")
    if with_eileen:
        (tmp / "known" / "eileen").mkdir()
        cv2.imwrite(str(tmp / "known" / "eileen" / "mirror.png"), ast[:, ::-1])
    (tmp / "known" / "nobody").mkdir()
    cv2.imwrite(str(tmp / "known" / "nobody" / "wall.png"), np.full((200, 200, 3), 128, np.uint8))
    return tmp / "known"


def _both(tmp: Path) -> Path:
    gh = cv2.resize(_hopper_bgr(), (437, 512))
    path = tmp / "both.png"
    cv2.imwrite(str(path), np.hstack([gh, _astronaut_bgr()]))  # Grace left, Eileen right
    return path


def test_dlib_encoder_is_a_face_encoder_and_tells_the_two_apart() -> None:
    enc = _encoder()
    assert isinstance(enc, FaceEncoder) and enc.dimension == 128
    gh = cv2.cvtColor(_hopper_bgr(), cv2.COLOR_BGR2RGB)
    ast = skimage.data.astronaut()
    # dlib's own HOG detector finds Grace's face where the Haar cascade does
    found = enc.faces(gh)
    assert len(found) == 1 and found[0].score is not None and found[0].score > 0.5
    (x, y, w, h) = found[0].box_xywh_px
    assert 200 < x + w / 2 < 330 and 150 < y + h / 2 < 290
    # On the astronaut it finds her face; the helmet on her lap scores below 0.3
    faces = enc.faces(ast)
    assert len(faces) == 1 and faces[0].box_xywh_px[1] < 200
    e_gh = found[0].encoding
    e_gh_mirror = enc.faces(np.ascontiguousarray(gh[:, ::-1]))[0].encoding
    e_ast = faces[0].encoding
    assert e_gh.shape == (128,)
    assert np.linalg.norm(e_gh - e_gh_mirror) < 0.35  # same person (measured 0.20)
    assert np.linalg.norm(e_gh - e_ast) > 0.6  # strangers (measured 0.70)
    # Encoding at the Haar cascade's box instead gives nearly the same vector (0.09)
    haar = detect_faces(cv2.cvtColor(gh, cv2.COLOR_RGB2GRAY))[0]
    assert np.linalg.norm(enc.faces(gh, [haar])[0].encoding - e_gh) < 0.2


def test_describe_known_names_each_person_in_one_photo(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["describe", str(_both(tmp_path)), "--known", str(_known(tmp_path)), "--json"])
    captured = capsys.readouterr()
    assert code == 0
    out = json.loads(captured.out)
    people = sorted(out["people"], key=lambda p: p["box_xywh_px"][0])
    assert [p["face_name"] for p in people] == ["grace", "eileen"]
    assert all(p["face_distance"] < 0.6 for p in people)
    assert out["face_encoder"].startswith("dlib")
    assert "wall.png: no face found" in captured.err  # skipped, said so


def test_a_face_nobody_enrolled_is_unknown_with_its_distance(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    known = _known(tmp_path, with_eileen=False)
    code = main(["describe", str(_both(tmp_path)), "--known", str(known)])
    text = capsys.readouterr().out
    assert code == 0
    lines = [ln for ln in text.splitlines() if "person " in ln]
    assert len(lines) == 2
    named = [re.search(r"face found \((\S+), distance ([0-9.]+)\)", ln) for ln in lines]
    assert named[0] and named[0][1] == "grace" and float(named[0][2]) < 0.6
    assert named[1] and named[1][1] == "unknown" and float(named[1][2]) >= 0.6


def test_without_known_no_names_and_bad_known_folders_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    photo = _both(tmp_path)
    assert main(["describe", str(photo), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert all(p["face_name"] is None for p in out["people"]) and out["face_encoder"] is None
    assert main(["describe", str(photo), "--known", str(tmp_path / "missing")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not a folder of known people" in err[0]
    (tmp_path / "empty").mkdir()
    assert main(["describe", str(photo), "--known", str(tmp_path / "empty")]) == 2
    assert "no person sub-folders" in capsys.readouterr().err
    (tmp_path / "faceless" / "x").mkdir(parents=True)
    cv2.imwrite(str(tmp_path / "faceless" / "x" / "a.png"), np.zeros((64, 64, 3), np.uint8))
    assert main(["describe", str(photo), "--known", str(tmp_path / "faceless")]) == 2
    assert "no face found in any photo" in capsys.readouterr().err
    (tmp_path / "faceless" / "x" / "b.jpg").write_bytes(b"not a jpeg")
    assert main(["describe", str(photo), "--known", str(tmp_path / "faceless")]) == 2
    assert "b.jpg: not an image" in capsys.readouterr().err


def test_a_missing_model_file_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    with pytest.raises(FaceModelMissing, match="face model file missing"):
        DlibFaceEncoder(model_dir=tmp_path)
    corrupt = tmp_path / "corrupt"
    corrupt.mkdir()
    for name in (dlib_encoder.SHAPE_MODEL, dlib_encoder.RESNET_MODEL):
        (corrupt / name).write_bytes(b"\0" * 64)
    with pytest.raises(FaceModelMissing, match="unreadable"):
        DlibFaceEncoder(model_dir=corrupt)
    monkeypatch.setattr(dlib_encoder, "models_dir", lambda: tmp_path)
    photo = _both(tmp_path)
    assert main(["describe", str(photo), "--known", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "face model file missing" in err[0]
    assert dlib_encoder.RESNET_MODEL in err[0] or dlib_encoder.SHAPE_MODEL in err[0]
