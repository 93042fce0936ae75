"""Single-scan leg detection: segmentation, then GDIF or Arras features (each optionally with
the context features of :mod:`.laser_context`), then boosted trees.

The shipped models (``skills/perception/data/laser_leg_{gdif,arras,gdif_ctx,arras_ctx}.npz``,
trained by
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
from skills.perception.laser.laser_context import context_features
from skills.perception.laser.laser_gdif import gdif_features
from skills.perception.laser.laser_segments import JUMP_M, Segments, segment, valid_beams

GAP_M = 0.13
"""Neighbouring valid points farther apart than this start a new segment [m]."""
MODEL_DIR = Path(__file__).resolve().parent.parent / "data"
FEATURE_KINDS = ("gdif", "arras", "gdif_ctx", "arras_ctx")
"""``gdif`` / ``arras``: the segment's own features (the seed's comparison); ``*_ctx``: with
the context features of :mod:`.laser_context` appended."""


def model_path(kind: str, model_dir: Path = MODEL_DIR) -> Path:
    return model_dir / f"laser_leg_{kind}.npz"


def load_leg_model(kind: str, model_dir: Path = MODEL_DIR) -> BoostedTrees:
    """The shipped (or ``model_dir``'s) model for ``kind`` in :data:`FEATURE_KINDS`."""
    if kind not in FEATURE_KINDS:
        raise ValueError(f"unknown feature kind {kind!r} (one of {', '.join(FEATURE_KINDS)})")
    return BoostedTrees.load(model_path(kind, model_dir))


def segment_features(
    kind: str, ranges_m: np.ndarray, angles_rad: np.ndarray, valid: np.ndarray, seg: Segments
) -> tuple[np.ndarray, np.ndarray]:
    """Features of ``kind`` for every segment of one scan ``(s, F)`` and the segments'
    centroids ``(s, 2)`` [m]. ``*_ctx`` kinds append :func:`.laser_context.context_features`."""
    if kind not in FEATURE_KINDS:
        raise ValueError(f"unknown feature kind {kind!r} (one of {', '.join(FEATURE_KINDS)})")
    base = kind.removesuffix("_ctx")
    if base == "gdif":  # the centroids only: the Arras features cost as much as GDIF
        feats, _ = gdif_features(ranges_m, angles_rad, valid, seg.origin_beams)
        centres = seg.centroids() if seg.count else np.zeros((0, 2))
    else:
        feats, centres = arras_features(seg)
    if kind.endswith("_ctx"):
        feats = np.hstack([feats, context_features(seg, ranges_m)])
    return feats, centres


def detect_legs(
    ranges_m: np.ndarray,
    angles_rad: np.ndarray,
    range_min_m: float,
    range_max_m: float,
    model: BoostedTrees,
    kind: str,
) -> tuple[np.ndarray, np.ndarray]:
    """Score every segment of one scan: centroids ``(s, 2)`` [m] and scores ``(s,)``; a leg
    scores at least ``model.threshold_score``."""
    ok = valid_beams(ranges_m, range_min_m, range_max_m)
    seg = segment(ranges_m, angles_rad, ok, JUMP_M, GAP_M)
    feats, where = segment_features(kind, ranges_m, angles_rad, ok, seg)
    if seg.count == 0:
        return where, np.zeros(0)
    return where, model.score(feats)
