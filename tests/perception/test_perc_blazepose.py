"""BlazePose (mediapipe, the optional ``make pose`` install) in ``athome describe``: the
COCO-18 mapping with known answers and the fallback without mediapipe run everywhere; the
real model runs only where mediapipe is installed."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
from matplotlib import cbook

from executive.cli import main
from skills.perception.photo import blazepose
from skills.perception.photo.blazepose import BLAZEPOSE_OF_COCO18, blazepose_to_coco18
from skills.perception.photo.describe_image import describe_image

HAS_MEDIAPIPE = importlib.util.find_spec("mediapipe") is not None


def _hopper() -> np.ndarray:
    path = cbook.get_sample_data("grace_hopper.jpg", asfileobj=False)
    return cv2.cvtColor(cv2.imread(str(path)), cv2.COLOR_BGR2RGB)


def test_mapping_to_coco18_with_known_answers() -> None:
    lm = np.zeros((33, 3))
    lm[:, 0] = np.linspace(0.1, 0.9, 33)  # landmark j at x = 0.1 + 0.025 j
    lm[:, 1] = 0.5
    lm[:, 2] = 0.9
    lm[11] = (0.6, 0.4, 0.8)  # left shoulder
    lm[12] = (0.4, 0.4, 0.7)  # right shoulder
    lm[27] = (1.2, 0.5, 0.9)  # left ankle outside the image
    kp = blazepose_to_coco18(lm, 200, 100)
    assert kp.shape == (18, 3)
    assert kp[0] == pytest.approx((0.1 * 200, 50.0, 0.9))  # nose
    assert kp[1] == pytest.approx((100.0, 40.0, 0.7))  # neck: mid-shoulders, lower confidence
    assert kp[2] == pytest.approx((80.0, 40.0, 0.7)) and kp[5] == pytest.approx((120.0, 40.0, 0.8))
    assert kp[13].tolist() == [0.0, 0.0, 0.0]  # l_ankle outside the image: missing
    assert kp[14, 0] == pytest.approx(200 * (0.1 + 0.025 * 5))  # r_eye is BlazePose's 5
    assert sorted(j for j in BLAZEPOSE_OF_COCO18 if j >= 0) == sorted(
        [0, 12, 14, 16, 11, 13, 15, 24, 26, 28, 23, 25, 27, 5, 2, 8, 7]
    )
    with pytest.raises(ValueError, match="33, 3"):
        blazepose_to_coco18(np.zeros((17, 3)), 10, 10)


def test_without_mediapipe_describe_falls_back_to_hog_and_faces(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    monkeypatch.setitem(sys.modules, "mediapipe", None)  # import fails as if not installed
    monkeypatch.setitem(sys.modules, "mediapipe.python.solutions", None)
    assert blazepose.load_blazepose() is None
    path = tmp_path / "hopper.png"
    cv2.imwrite(str(path), cv2.cvtColor(_hopper(), cv2.COLOR_RGB2BGR))
    assert main(["describe", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["pose_model"] is None
    assert len(out["people"]) == 1 and out["people"][0]["keypoints"] is None


class _FakePose:
    """A pose model answering one known skeleton (the keypoint path without mediapipe)."""

    name = "fake"

    def __init__(self, kp: np.ndarray) -> None:
        self.kp = kp

    def keypoints(self, rgb: np.ndarray) -> np.ndarray:
        return self.kp[None]


def test_pose_keypoints_go_to_the_person_and_give_the_clothing_regions() -> None:
    rgb = np.full((400, 300, 3), 200, np.uint8)
    rgb[150:300, 100:200] = (200, 30, 30)  # a red shirt between shoulders and hips
    kp = np.zeros((18, 3))
    kp[[0, 1, 2, 5, 8, 11]] = [(150, 100, 0.9), (150, 150, 0.9), (110, 150, 0.9),
                               (190, 150, 0.9), (120, 290, 0.9), (180, 290, 0.9)]  # fmt: skip
    people = describe_image(rgb, pose=_FakePose(kp))
    assert len(people) == 1 and people[0].source == "pose"  # no face or HOG body: from pose
    p = people[0]
    assert p.keypoints is not None and p.keypoints[0, 0] == 150
    assert p.shirt is not None and p.shirt.basic in {"red", "brown"}  # a red hue (brown: dark red)
    assert (p.shirt.hsv[0] < 15 or p.shirt.hsv[0] > 345) and p.shirt.hsv[1] > 0.5
    x, y, w, h = p.shirt_region  # type: ignore[misc]
    assert 100 <= x and x + w <= 200 and 150 <= y and y + h <= 300


@pytest.mark.skipif(
    not HAS_MEDIAPIPE,
    reason="mediapipe is not installed: it is the optional `make pose` install (make test runs it)",
)
def test_blazepose_on_the_portrait() -> None:
    model = blazepose.load_blazepose()
    assert model is not None
    rgb = _hopper()
    kps = model.keypoints(rgb)
    assert kps.shape == (1, 18, 3)
    kp = kps[0]
    people = describe_image(rgb, pose=model)
    assert len(people) == 1 and people[0].keypoints is not None
    fx, fy, fw, fh = people[0].face  # type: ignore[misc]
    assert fx <= kp[0, 0] <= fx + fw and fy <= kp[0, 1] <= fy + fh  # the nose in her face
    assert kp[2, 2] > 0.5 and kp[5, 2] > 0.5  # both shoulders, below the face
    assert min(kp[2, 1], kp[5, 1]) > fy + fh
    assert kp[2, 0] < kp[5, 0]  # her right shoulder on the image's left: she faces us
    assert people[0].shirt is not None and people[0].shirt.basic in {"black", "blue", "grey"}
