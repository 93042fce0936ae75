"""Boosted trees as numpy arrays: equal to scikit-learn's scores, saved without pickle, and the
shipped leg models on the real recordings."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from skills.perception.laser.laser_boost import BoostedTrees, ModelError, fit_boosted_trees, max_f1
from skills.perception.laser.laser_context import CONTEXT_FEATURES
from skills.perception.laser.laser_legs import (
    FEATURE_KINDS,
    MODEL_DIR,
    detect_legs,
    load_leg_model,
)

REPO = Path(__file__).resolve().parents[2]


def _toy(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    x = rng.standard_normal((n, 5))
    y = ((x[:, 0] > 0.3) ^ (x[:, 1] * x[:, 2] > 0.5)).astype(np.int64)
    return x, y


def test_scores_equal_sklearn_decision_function() -> None:
    from sklearn.ensemble import AdaBoostClassifier
    from sklearn.tree import DecisionTreeClassifier

    from skills.perception.laser.laser_boost import from_sklearn

    x, y = _toy(600, 1)
    sk = AdaBoostClassifier(DecisionTreeClassifier(max_depth=3, random_state=0), n_estimators=20,
                            random_state=0).fit(x, y)  # fmt: skip
    ours = from_sklearn(sk)
    xt, _ = _toy(300, 2)
    # scikit-learn's two-class score is twice the normalised weighted vote
    assert np.allclose(2.0 * ours.score(xt), sk.decision_function(xt), atol=1e-12)


def test_save_load_round_trip_and_bad_files(tmp_path: Path) -> None:
    x, y = _toy(400, 3)
    m = fit_boosted_trees(x, y, n_estimators=10, max_depth=2, seed=0).with_threshold(
        0.1, {"command": "test"}
    )
    p = tmp_path / "m.npz"
    m.save(p)
    back = BoostedTrees.load(p)
    assert np.array_equal(back.score(x), m.score(x))
    assert back.threshold_score == 0.1 and back.meta["command"] == "test"
    with pytest.raises(ModelError, match="no such model"):
        BoostedTrees.load(tmp_path / "missing.npz")
    (tmp_path / "bad.npz").write_bytes(b"not a zip")
    with pytest.raises(ModelError, match="not a boosted-trees model"):
        BoostedTrees.load(tmp_path / "bad.npz")
    with pytest.raises(ValueError, match="features"):
        m.score(np.zeros((2, 3)))


def test_max_f1_known_answer() -> None:
    # 4 detections, 3 ground-truth objects: best is the top two (tp 2): F1 = 4 / (2 + 3)
    f1, thr = max_f1(np.array([0.9, 0.8, 0.7, 0.1]), np.array([1, 1, 0, 0], bool), 3)
    assert f1 == pytest.approx(0.8) and thr == pytest.approx(0.8)
    assert max_f1(np.zeros(0), np.zeros(0, bool), 3)[0] == 0.0


def test_shipped_models_record_their_command_and_split() -> None:
    meta = json.loads((MODEL_DIR / "laser_leg_models.json").read_text())
    assert meta["command"].startswith("athome laser-train")
    assert "negative_2.bag:/left_scan" in meta["train_files"]
    assert not set(meta["train_files"]) & set(meta["test_files (never trained on)"])
    for kind in FEATURE_KINDS:
        m = load_leg_model(kind)
        assert m.meta["seed"] == meta["seed"] and m.meta["kind"] == kind
        own = 45 if kind.startswith("gdif") else 13
        assert m.n_features == own + (len(CONTEXT_FEATURES) if kind.endswith("_ctx") else 0)


def test_detect_legs_on_a_synthetic_scan_and_on_invalid_only() -> None:
    a = np.linspace(-2.356, 2.35, 768)
    r = np.full(768, 4.0)
    r[380:390] = 1.5
    for kind in FEATURE_KINDS:
        model = load_leg_model(kind)
        where, s = detect_legs(r, a, 0.02, 11.0, model, kind)
        assert where.shape == (s.shape[0], 2) and s.shape[0] >= 2
        assert np.all(np.abs(s) <= 1.0)
        where, s = detect_legs(np.full(768, np.nan), a, 0.02, 11.0, model, kind)
        assert s.shape == (0,)


def test_laser_train_without_recordings_is_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from executive.cli import main

    assert main(["laser-train", "--data", str(tmp_path / "none"), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "no recordings directory" in err and "\n" not in err
    assert not list(tmp_path.glob("*.npz"))
