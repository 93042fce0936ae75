"""Leave-one-file-out cross-validation of the boosted leg detectors over issue 11's training
files, the ground for choices that the test files must not make (docs/laser.md's rule).

Fold ``k`` (``k`` = 0, 1, 2) holds out ``positive_{k+1}`` and the ``k``-th third (in time
order) of negative_2's ``/left_scan``; it trains on the rest the way ``athome laser-train``
does (plus one background-cleared copy of every labelled training scan,
:mod:`.leg_clearing`; the same share of negatives) and scores the held-out scans twice: as
recorded, and with the held-out person's surroundings cleared (:func:`.leg_clearing.cleared_copy`
of its positives, the same negatives), since the test files are cleared much more than the
training files (valid beams 55 % in positive_6 and 7 against 84 %). The figure is the max F1
per leg cluster at 0.3 m, per fold and held-out version, and their mean.

``python -m sim_adapters.sim.realism.leg_cv --kind arras_gdif_ctx --rounds 200``
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from sim_adapters.sim.realism.leg_clearing import cleared_copy
from sim_adapters.sim.realism.leg_samples import (
    TRAIN_FILES,
    cluster_samples,
    detections_hit,
    read_files,
)
from sim_adapters.sim.realism.leg_stats import LabelledScan

FOLDS = 3
ASSOCIATION_M = 0.3


def held_out(scans: list[LabelledScan], fold: int) -> np.ndarray:
    """Which of the training ``scans`` fold ``fold`` holds out (module docstring)."""
    if not 0 <= fold < FOLDS:
        raise ValueError(f"fold {fold} not in 0..{FOLDS - 1}")
    seq = [ls.sequence for ls in scans]
    out = np.array([f"positive_{fold + 1}_" in s for s in seq], dtype=bool)
    neg = np.flatnonzero([s.endswith("/left_scan") for s in seq])
    out[np.array_split(neg, FOLDS)[fold]] = True
    return out


def cross_validate(scans: list[LabelledScan], kind: str, rounds: int, *, max_depth: int = 3,
                   negative_share: float = 0.3, seed: int = 0) -> dict[str, Any]:  # fmt: skip
    """Per-fold max F1 (held out as recorded, and cleared) of boosted trees on ``kind``."""
    from skills.perception.laser.laser_boost import fit_boosted_trees, max_f1

    def f1(samples: Any, model: Any) -> float:
        s = model.score(samples.features(kind))
        hit = detections_hit(samples, s, ASSOCIATION_M)
        return round(max_f1(s, hit, samples.legs_m.shape[0])[0], 4)

    recorded, cleared = [], []
    for k in range(FOLDS):
        out = held_out(scans, k)
        train = [ls for ls, o in zip(scans, out, strict=True) if not o]
        test = [ls for ls, o in zip(scans, out, strict=True) if o]
        rng = np.random.default_rng([seed, 1])
        tr = cluster_samples(train + [cleared_copy(ls, rng) for ls in train if ls.people])
        keep = tr.leg | (np.random.default_rng(seed).random(tr.leg.shape[0]) < negative_share)
        model = fit_boosted_trees(tr.features(kind)[keep], tr.leg[keep], n_estimators=rounds,
                                  max_depth=max_depth, seed=seed)  # fmt: skip
        rng = np.random.default_rng([seed, 2])
        recorded.append(f1(cluster_samples(test), model))
        cleared.append(f1(cluster_samples([cleared_copy(ls, rng) for ls in test]), model))
    return {"kind": kind, "rounds": rounds, "max_depth": max_depth, "recorded": recorded,
            "cleared": cleared, "mean": round(float(np.mean(recorded + cleared)), 4)}  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    from sim_adapters.sim.realism.real_set import find_data_dir
    from skills.perception.laser.laser_legs import FEATURE_KINDS

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--kind", choices=(*FEATURE_KINDS, "arras_gdif_ctx"), default="arras_ctx")
    p.add_argument("--rounds", type=int, default=100)
    p.add_argument("--depth", type=int, default=3)
    p.add_argument("--data", type=Path, default=None)
    a = p.parse_args(argv)
    data = a.data or find_data_dir(Path(__file__).resolve().parents[3])
    if data is None or not Path(data).is_dir():
        print(f"leg_cv: no recordings directory {data or 'shared/data/leg_tracker'}",
              file=sys.stderr)  # fmt: skip
        return 2
    res = cross_validate(read_files(Path(data), TRAIN_FILES), a.kind, a.rounds, max_depth=a.depth)
    print(json.dumps(res))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
