"""``athome sim-view``: the pictures a person checks the simulator with."""

from __future__ import annotations

import os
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
    for name in ("rgb_keypoints.png", "rgb.png", "depth.png"):
        a = cv2.imread(str(tmp_path / "a" / name))
        b = cv2.imread(str(tmp_path / "b" / name))
        assert np.array_equal(a, b), name


def test_bad_input_exits_2_with_one_line(tmp_path: Path) -> None:
    out = sim_view("no_such_scenario", "--out", str(tmp_path))
    assert out.returncode == 2 and "no_such_scenario" in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
    out = sim_view(str(SCENE), "--at", "-1", "--out", str(tmp_path))
    assert out.returncode == 2 and "--at" in out.stderr


def _one_line_exit_2(out: subprocess.CompletedProcess[str], *needles: str) -> None:
    assert out.returncode == 2, (out.returncode, out.stderr)
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1, lines
    assert all(n in lines[0] for n in needles), lines[0]


def test_at_is_bounded(tmp_path: Path) -> None:
    for at in ("nan", "inf", "-inf", "3000", "600.5"):
        out = sim_view(str(SCENE), f"--at={at}", "--out", str(tmp_path))
        _one_line_exit_2(out, "--at must be a time from 0 to 600 s")
    assert not list(tmp_path.iterdir()), "nothing is written for a refused --at"


def test_out_that_cannot_be_written_is_one_line(tmp_path: Path) -> None:
    file = tmp_path / "file"
    file.write_text("x", encoding="utf-8")
    _one_line_exit_2(sim_view(str(SCENE), "--out", str(file)), "not a directory")
    _one_line_exit_2(sim_view(str(SCENE), "--out", str(file / "sub")), "cannot write there")
    assert file.read_text(encoding="utf-8") == "x"
    read_only = tmp_path / "ro"
    read_only.mkdir()
    read_only.chmod(0o555)
    if os.access(read_only, os.W_OK):  # root ignores the mode; sysfs refuses even root
        read_only = Path("/sys")
    _one_line_exit_2(sim_view(str(SCENE), "--out", str(read_only)), "cannot write there")


def test_names_the_font_lacks_draw_quietly(tmp_path: Path) -> None:
    """Emoji in the scenario's or a person's name: "?" in the top view, not one multi-line
    matplotlib glyph warning per character on stderr (issue 6)."""
    text = SCENE.read_text(encoding="utf-8").replace("name: Ada", 'name: "Ada 🤖"')
    text = text.replace("name: bench_five_people", 'name: "five 🏠 people"')
    scene = tmp_path / "five_people.yaml"
    scene.write_text(text, encoding="utf-8")  # extends the shipped apartment by name
    out = sim_view(str(scene), "--seed", "3", "--at", "0", "--out", str(tmp_path / "out"))
    assert out.returncode == 0, out.stderr
    assert "Glyph" not in out.stderr and out.stderr == "", out.stderr
    assert (tmp_path / "out" / "topview.png").stat().st_size > 10_000


def test_an_earlier_runs_pictures_are_kept_unless_forced(tmp_path: Path) -> None:
    (tmp_path / "depth.png").write_bytes(b"mine")
    out = sim_view(str(SCENE), "--seed", "3", "--at", "0", "--out", str(tmp_path))
    _one_line_exit_2(out, "holds the pictures of an earlier sim-view (depth.png)", "--force")
    assert (tmp_path / "depth.png").read_bytes() == b"mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["depth.png"], "nothing else written"
    out = sim_view(str(SCENE), "--seed", "3", "--at", "0", "--out", str(tmp_path), "--force")
    assert out.returncode == 0, out.stderr
    assert cv2.imread(str(tmp_path / "depth.png")) is not None
