"""The pytest plugin (pytest11 entry point): seed sweeps whose failures name the seed and the
rerun commands. Runs pytest on a small test file in a subprocess, as a team's CI would."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from athome.testing.seeds import seeds

INNER = """
import pytest


def test_sweep(athome_trial, athome_seed):
    trial = athome_trial("inspection")
    assert trial.seed == athome_seed
    if athome_seed == 2:
        trial.assert_said("i am a toaster")


@pytest.mark.athome_seeds("5,6")
def test_marker_seeds(athome_seed):
    assert athome_seed in (5, 6)


def test_plain_assert_gets_the_trial_section(athome_trial):
    trial = athome_trial("inspection", seed=3)
    assert trial.score == 299
"""


def _pytest(tmp_path: Path, *args: str) -> subprocess.CompletedProcess[str]:
    (tmp_path / "test_inner.py").write_text(INNER)
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "test_inner.py", *args],
        cwd=tmp_path, capture_output=True, text=True, timeout=300,
    )  # fmt: skip


def test_a_failing_sweep_names_the_seed_and_the_rerun_commands(tmp_path: Path) -> None:
    out = _pytest(
        tmp_path,
        "-k",
        "not marker",
        "--athome-seeds",
        "1-2",
        "--athome-record",
        str(tmp_path / "rec"),
    )
    text = out.stdout + out.stderr
    assert out.returncode == 1, text
    assert "2 failed, 1 passed" in text, text
    assert "test_inner.py::test_sweep[seed2]" in text and "test_sweep[seed1] FAILED" not in text
    assert "inspection seed 2: expected the robot to say 'i am a toaster'" in text
    rerun = "athome run inspection --scenario apartment_inspection --seed 2 --rules 2026"
    assert f"rerun alone: {rerun} --record runs/inspection-seed2" in text
    assert "rerun this test: pytest 'test_inner.py::test_sweep[seed2]' --athome-seeds 2" in text
    assert "athome: trials of failed tests (rerun one alone)" in text
    summary = text[text.index("athome: trials of failed tests") :]
    assert f"test_inner.py::test_sweep[seed2]: inspection seed 2: {rerun}" in summary
    assert "test_sweep[seed1]" not in summary
    # a plain assert still gets the trial's section
    assert "inspection seed 3: SUCCESS 300/300" in text
    assert (tmp_path / "rec" / "test_inner.py_test_sweep_seed2" / "inspection-seed2").is_dir()


def test_the_marker_gives_the_default_seeds(tmp_path: Path) -> None:
    out = _pytest(tmp_path, "-k", "marker", "-vv")
    assert out.returncode == 0, out.stdout
    assert "test_marker_seeds[seed5] PASSED" in out.stdout
    assert "test_marker_seeds[seed6] PASSED" in out.stdout


def test_a_bad_seed_spec_is_a_usage_error(tmp_path: Path) -> None:
    out = _pytest(tmp_path, "--athome-seeds", "5-1")
    assert out.returncode == 4
    assert "--athome-seeds: seeds '5-1': '5-1' runs backwards" in out.stderr


def test_seed_specs() -> None:
    assert seeds("1-3,7, 9-10") == [1, 2, 3, 7, 9, 10]
    assert seeds("3,1,3") == [3, 1]
    assert seeds(4) == [4] and seeds(range(2)) == [0, 1]
    for bad, msg in (("", "is not N"), ("a-b", "is not N"), ("-1", "is not N"),
                     ("1-200000", "more than"), ([-2], ">= 0")):  # fmt: skip
        with pytest.raises(ValueError, match=msg):
            seeds(bad)
