"""The CNN's cut-outs are distance-normalised, and a tiny network trains, saves and loads."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from skills.perception.laser.laser_boost import ModelError
from skills.perception.laser.laser_cnn import CHANNELS, POINTS, LegCnn, cutouts, fit_leg_cnn


def _scan_with_disc(range_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    a = np.linspace(-2.356, 2.35, 3000)  # fine beams: both ranges well sampled
    r = np.full(a.shape, 6.0)
    # a 0.12 m disc centred on the axis at range_m
    off = range_m * np.sin(a)
    hit = (np.abs(off) < 0.06) & (np.cos(a) > 0)
    r[hit] = range_m * np.cos(a[hit]) - np.sqrt(0.06**2 - off[hit] ** 2) + 0.06
    return r, a, np.ones(a.shape, dtype=bool)


def test_cutouts_look_the_same_at_two_ranges_and_read_far_for_no_return() -> None:
    c1 = cutouts(*_scan_with_disc(1.0), np.array([[1.0, 0.0]]))
    c3 = cutouts(*_scan_with_disc(3.0), np.array([[3.0, 0.0]]))
    assert c1.shape == (1, CHANNELS, POINTS)
    assert np.abs(c1 - c3).mean() < 0.05
    assert c1[0, 0, 0] == pytest.approx(1.0) and c1[0, 0, POINTS // 2] < 0.2
    assert np.all(c1[0, 1] == 0.0)  # every beam valid
    r, a, ok = _scan_with_disc(2.0)
    ok[:] = False
    cut = cutouts(r, a, ok, np.array([[2.0, 0.0]]))
    assert np.all(cut[0, 0] == 1.0) and np.all(cut[0, 1] == 1.0)


def test_cutout_bins_average_the_beams_close_up() -> None:
    # a leg at 0.5 m spans many beams per bin: half the beams of one bin invalid reads 0.5
    r, a, ok = _scan_with_disc(0.5)
    ok[::2] = False
    cut = cutouts(r, a, ok, np.array([[0.5, 0.0]]))
    assert 0.3 < cut[0, 1].mean() < 0.7


def test_tiny_cnn_learns_saves_and_loads(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    n = 400
    y = rng.random(n) < 0.3
    cut = rng.uniform(0.5, 1.0, (n, CHANNELS, POINTS)).astype(np.float32)
    cut[y, 0, 20:28] = -0.1  # positives have a notch (within the band kept by clearing)
    ctx = rng.standard_normal((n, 3))
    m = fit_leg_cnn(cut, ctx, y, epochs=10, seed=0)
    s = m.score(cut, ctx)
    assert s[y].mean() > s[~y].mean() + 0.3
    m.meta = {"command": "test"}
    m.save(tmp_path / "cnn.npz")
    back = LegCnn.load(tmp_path / "cnn.npz")
    np.testing.assert_allclose(back.score(cut, ctx), s, atol=1e-6)
    assert back.meta["command"] == "test"
    with pytest.raises(ModelError, match="no such model"):
        LegCnn.load(tmp_path / "none.npz")


def test_shipped_cnn_records_its_command_and_split() -> None:
    from skills.perception.laser.laser_legs import MODEL_DIR

    m = LegCnn.load(MODEL_DIR / "laser_leg_cnn.npz")
    assert m.meta["command"].startswith("athome laser-train") and m.meta["seed"] == 0
    assert not set(m.meta["train_files"]) & set(m.meta["test_files (never trained on)"])
    assert (MODEL_DIR / "laser_leg_cnn.npz").stat().st_size < 400_000
