"""``athome describe`` on real photographs: HOG people, Haar faces, clothing colours from the
box and face geometry (skills/perception/photo/image_people.py, describe_image.py and
skills/perception/colour/box_clothing.py)."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path

import cv2
import numpy as np
import pytest
from matplotlib import cbook

from executive.cli import main
from skills.perception.colour.box_clothing import box_clothing_regions
from skills.perception.photo.describe_image import describe_image
from skills.perception.photo.image_people import face_body_box

DARK_FAMILY = {"black", "blue", "purple", "grey"}


def _hopper_path() -> Path:
    return Path(cbook.get_sample_data("grace_hopper.jpg", asfileobj=False))


@cache
def _hopper() -> tuple[np.ndarray, list]:
    rgb = cv2.cvtColor(cv2.imread(str(_hopper_path())), cv2.COLOR_BGR2RGB)
    return rgb, describe_image(rgb)


def test_portrait_has_one_person_with_a_face_where_the_face_is() -> None:
    rgb, people = _hopper()
    assert rgb.shape == (600, 512, 3)
    assert len(people) == 1
    p = people[0]
    assert p.face is not None and p.keypoints is None
    fx, fy, fw, fh = p.face
    # Her face fills the upper middle of the portrait: centre near (265, 215), ~220 px wide.
    assert 200 < fx + fw / 2 < 330 and 150 < fy + fh / 2 < 290
    assert 150 < fw < 300
    # The person box contains the face and reaches the bottom of the image.
    bx, by, bw, bh = p.box
    assert bx <= fx and by <= fy and bx + bw >= fx + fw and by + bh == rgb.shape[0]


def test_portrait_shirt_is_dark_navy_family_and_no_trousers() -> None:
    _, people = _hopper()
    p = people[0]
    assert p.shirt is not None
    assert p.shirt.basic in DARK_FAMILY and p.shirt.basic not in {"white", "pink", "yellow"}
    assert p.shirt.hsv[2] < 0.45, p.shirt  # dark
    assert p.shirt_region is not None and p.shirt_region[1] > p.face[1] + p.face[3]  # below chin
    assert p.trousers is None  # a head-and-shoulders portrait shows no legs
    d = p.to_dict()
    assert d["keypoints"] is None and d["face_found"] is True and d["trousers"] is None


def test_no_person_in_a_synthetic_image() -> None:
    rng = np.random.default_rng(0)
    img = np.zeros((240, 320, 3), dtype=np.uint8)
    img[:] = (200, 190, 170)
    cv2.rectangle(img, (40, 30), (120, 200), (60, 90, 150), -1)
    cv2.circle(img, (230, 120), 50, (20, 140, 60), -1)
    img = np.clip(img + rng.normal(0, 6, img.shape), 0, 255).astype(np.uint8)
    assert describe_image(img) == []


def test_face_derived_box_and_regions_follow_the_face() -> None:
    shape = (1000, 800)
    face = (350, 100, 100, 100)
    box = face_body_box(face, shape)
    assert box == (250, 75, 300, 750)
    shirt, trousers = box_clothing_regions(box, face, shape)
    assert shirt is not None and trousers is not None
    assert shirt[1] > face[1] + face[3] and trousers[1] > shirt[1] + shirt[3]
    assert abs(shirt[0] + shirt[2] / 2 - 400) <= 1  # centred under the face
    # The same face near the bottom of the image: no room for trousers.
    low = (350, 700, 100, 100)
    assert box_clothing_regions(face_body_box(low, shape), low, shape)[1] is None


def test_hog_box_regions_without_a_face() -> None:
    shirt, trousers = box_clothing_regions((100, 50, 64, 128), None, (480, 640))
    assert shirt is not None and trousers is not None
    assert 100 < shirt[0] < shirt[0] + shirt[2] < 164 and shirt[1] + shirt[3] <= trousers[1]


def test_a_coloured_shirt_under_a_synthetic_face_box_is_named() -> None:
    # A mid-grey image with a red band where the shirt region of a face at (150, 50) falls.
    img = np.full((600, 400, 3), 128, dtype=np.uint8)
    face = (150, 50, 100, 100)
    shirt, _ = box_clothing_regions(face_body_box(face, img.shape[:2]), face, img.shape[:2])
    assert shirt is not None
    x, y, w, h = shirt
    img[y : y + h, x : x + w] = (200, 30, 30)
    from skills.perception.colour.clothing_colour import region_colour
    from skills.perception.colour.colour_constancy import corrected, correction_gain

    px = img[y : y + h, x : x + w].reshape(-1, 3)
    assert region_colour(corrected(px, correction_gain(img))).basic == "red"


def test_cli_json_on_the_portrait(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["describe", str(_hopper_path()), "--json", "--no-pose"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert len(out) == 1
    result = json.loads(out[0])
    assert result["pose_model"] is None and (result["width_px"], result["height_px"]) == (512, 600)
    assert len(result["people"]) == 1 and result["people"][0]["face_found"] is True
    assert result["people"][0]["shirt"]["basic"] in DARK_FAMILY


def test_cli_summary_on_a_synthetic_image(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "empty_room.png"
    cv2.imwrite(str(path), np.full((200, 300, 3), 90, dtype=np.uint8))
    assert main(["describe", str(path), "--no-pose"]) == 0
    out = capsys.readouterr().out
    assert "0 people" in out and "no keypoints" in out


@pytest.mark.parametrize("kind", ["missing", "directory", "empty", "text", "truncated"])
def test_cli_bad_files_exit_2_with_one_line(tmp_path: Path, kind: str, capsys) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "photo.jpg"
    if kind == "directory":
        path.mkdir()
    elif kind == "empty":
        path.write_bytes(b"")
    elif kind == "text":
        path.write_text("this is not a photograph\n")
    elif kind == "truncated":
        path.write_bytes(_hopper_path().read_bytes()[:40])
    assert main(["describe", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(path) in err[0] and "Traceback" not in err[0], err


def test_faces_are_given_to_bodies_and_parts_of_face_people_dropped(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from skills.perception.photo import image_people

    bodies = [((100, 100, 100, 300), 1.2), ((400, 330, 60, 120), 0.9), ((550, 50, 80, 160), 0.7)]
    faces = [(420, 60, 60, 60), (130, 120, 40, 40)]  # largest first, as detect_faces gives
    monkeypatch.setattr(image_people, "detect_bodies", lambda grey, p: bodies)
    monkeypatch.setattr(image_people, "detect_faces", lambda grey, p: faces)
    people = image_people.detect_people(np.zeros((480, 640, 3), dtype=np.uint8))
    # Body 1 claims the face in its head span; body 2 lies inside the box the unclaimed face
    # (420, 60) implies and is dropped; body 3 stays, faceless; the face becomes a person.
    assert [(p.source, p.box, p.face) for p in people] == [
        ("hog", (100, 100, 100, 300), (130, 120, 40, 40)),
        ("hog", (550, 50, 80, 160), None),
        ("face", image_people.face_body_box((420, 60, 60, 60), (480, 640)), (420, 60, 60, 60)),
    ]


def test_astronaut_photo_one_person_in_an_orange_suit() -> None:
    from skimage import data

    people = describe_image(data.astronaut())
    assert len(people) == 1 and people[0].face is not None
    fx, fy, fw, _ = people[0].face
    assert 180 < fx + fw / 2 < 270 and fy < 150  # her face, upper left of centre
    assert people[0].shirt is not None and people[0].shirt.basic in {"orange", "red", "brown"}
