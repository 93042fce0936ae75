"""Single-scan leg detection: segmentation, then GDIF or Arras features, then boosted trees.

The shipped models (``skills/perception/data/laser_leg_{gdif,arras}.npz``, trained by
``athome laser-train``; command, split and seed in ``laser_leg_models.json`` beside them)
score each segment of a scan; a segment scoring at least the model's threshold is a leg. The
segmentation matches the one the models were trained on: :data:`.laser_segments.JUMP_M` on
ranges and :data:`GAP_M` between neighbouring points.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from skills.perception.laser.laser_arras import arras_features
from skills.perception.laser.laser_boost import BoostedTrees
from skills.perception.laser.laser_gdif import gdif_features
from skills.perception.laser.laser_segments import JUMP_M, segment, valid_beams

GAP_M = 0.13
"""Neighbouring valid points farther apart than this start a new segment [m]."""
MODEL_DIR = Path(__file__).resolve().parent.parent / "data"
FEATURE_KINDS = ("gdif", "arras")


def model_path(kind: str, model_dir: Path = MODEL_DIR) -> Path:
    return model_dir / f"laser_leg_{kind}.npz"


def load_leg_model(kind: str, model_dir: Path = MODEL_DIR) -> BoostedTrees:
    """The shipped (or ``model_dir``'s) model for ``kind`` in :data:`FEATURE_KINDS`."""
    if kind not in FEATURE_KINDS:
        raise ValueError(f"unknown feature kind {kind!r} (one of {', '.join(FEATURE_KINDS)})")
    return BoostedTrees.load(model_path(kind, model_dir))


def detect_legs(
    ranges_m: np.ndarray,
    angles_rad: np.ndarray,
    range_min_m: float,
    range_max_m: float,
    model: BoostedTrees,
    kind: str,
) -> tuple[np.ndarray, np.ndarray]:
    """Score every segment of one scan: positions ``(s, 2)`` [m] (GDIF: the baseline centre;
    Arras: the segment's centroid) and scores ``(s,)``; a leg scores at least
    ``model.threshold_score``."""
    ok = valid_beams(ranges_m, range_min_m, range_max_m)
    seg = segment(ranges_m, angles_rad, ok, JUMP_M, GAP_M)
    if kind == "gdif":
        feats, where = gdif_features(ranges_m, angles_rad, ok, seg.origin_beams)
    elif kind == "arras":
        feats, where = arras_features(seg)
    else:
        raise ValueError(f"unknown feature kind {kind!r} (one of {', '.join(FEATURE_KINDS)})")
    if seg.count == 0:
        return where, np.zeros(0)
    return where, model.score(feats)
