"""``athome sim-view``: the pictures a person checks the simulator with."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "benchmarks" / "data" / "five_people.yaml"


def sim_view(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "executive.cli", "sim-view", *args],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )  # fmt: skip


def test_writes_camera_depth_and_top_view(tmp_path: Path) -> None:
    out = sim_view(str(SCENE), "--seed", "3", "--at", "2", "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    rgb = cv2.imread(str(tmp_path / "rgb_keypoints.png"))
    depth = cv2.imread(str(tmp_path / "depth.png"))
    top = cv2.imread(str(tmp_path / "topview.png"))
    assert rgb is not None and rgb.shape == (480, 640, 3)
    assert depth is not None and depth.shape == (480, 640, 3)
    assert top is not None and top.shape[0] > 400
    # The keypoint overlay draws yellow limbs: present when people are in view.
    yellow = (rgb[:, :, 0] < 60) & (rgb[:, :, 1] > 200) & (rgb[:, :, 2] > 200)
    assert yellow.sum() > 200
    # Laser returns are drawn in magenta on the top view.
    magenta = (top[:, :, 2] > 200) & (top[:, :, 1] < 80) & (top[:, :, 0] > 100)
    assert magenta.sum() > 50
    assert np.std(depth) > 10


def test_same_seed_same_pictures(tmp_path: Path) -> None:
    for d in ("a", "b"):
        out = sim_view(str(SCENE), "--seed", "5", "--at", "1", "--out", str(tmp_path / d))
        assert out.returncode == 0, out.stderr
    for name in ("rgb_keypoints.png", "depth.png"):
        a = cv2.imread(str(tmp_path / "a" / name))
        b = cv2.imread(str(tmp_path / "b" / name))
        assert np.array_equal(a, b), name


def test_bad_input_exits_2_with_one_line(tmp_path: Path) -> None:
    out = sim_view("no_such_scenario", "--out", str(tmp_path))
    assert out.returncode == 2 and "no_such_scenario" in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
    out = sim_view(str(SCENE), "--at", "-1", "--out", str(tmp_path))
    assert out.returncode == 2 and "--at" in out.stderr
