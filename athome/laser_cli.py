"""``athome laser-train``: trains the shipped single-scan leg detectors on the real recordings.

Registered under the ``athome.commands`` entry point group. Reads the labelled recordings
(``--data``, default ``shared/data/leg_tracker`` beside the repository), builds one sample
per cluster (:mod:`sim_adapters.sim.realism.leg_samples`, issue 11's training files only,
plus one background-cleared copy of each labelled scan,
:mod:`sim_adapters.sim.realism.leg_clearing`), trains discrete AdaBoost of
depth-:data:`MAX_DEPTH` trees on the GDIF and on the Arras features, each alone and with
the context features of :mod:`skills.perception.laser.laser_context`, sets each threshold
at the max F1 on the training files (0.3 m association), and writes
``laser_leg_{gdif,arras,gdif_ctx,arras_ctx}.npz`` and ``laser_leg_models.json`` (the
command, data split, seed, sample counts and training F1) to ``--out`` (default: the
package's ``skills/perception/data``). Exit 2 with one line if the recordings are missing
or unreadable.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

N_ESTIMATORS = 100
MAX_DEPTH = 3
NEGATIVE_SHARE = 0.3
"""Share of the training files' negative clusters used (seeded), for a training of seconds."""
ASSOCIATION_M = 0.3


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "laser-train", help="train the laser leg detectors (GDIF, Arras, with and without context)"
    )
    p.add_argument("--data", type=Path, default=None, help="the leg_tracker recordings directory")
    p.add_argument("--out", type=Path, default=None, help="model directory (default: shipped)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--what", choices=("all", "legs", "aids", "cnn"), default="all",
                   help="boosted leg detectors, walking-aid tree, CNN, or all")  # fmt: skip
    p.set_defaults(handler=_handle)


CNN_EPOCHS = 12
"""Chosen on a validation split of the training files (fit on positive_1, 2 and the first 300
/left_scan scans, validated on positive_3 and the rest: max F1 0.239 / 0.438 / 0.587 / 0.612 /
0.643 / 0.648 after 2 / 4 / 6 / 8 / 10 / 12 epochs of a 12-epoch schedule), never on the
test files."""


def train_cnn(data_dir: Path, out_dir: Path, seed: int, command: str) -> dict[str, Any]:
    """Train and write the 1-D CNN leg detector (``laser_leg_cnn.npz``, metadata inside)."""
    import torch

    from sim_adapters.sim.realism.leg_samples import (
        TEST_FILES,
        TRAIN_FILES,
        cluster_samples,
        detections_hit,
        read_files,
    )  # fmt: skip
    from skills.perception.laser.laser_boost import max_f1
    from skills.perception.laser.laser_cnn import NEGATIVES_PER_LEG, fit_leg_cnn

    t0 = time.perf_counter()
    torch.set_num_threads(1)
    # no cleared copies here: the CNN clears backgrounds in its own augmentation (with the
    # copies as well: 0.681 against 0.695 on the test files, within the seeds' spread)
    tr = cluster_samples(read_files(data_dir, TRAIN_FILES))
    # every training cluster; each epoch draws its own negatives (laser_cnn.fit_leg_cnn)
    model = fit_leg_cnn(tr.cutout, tr.context, tr.leg, epochs=CNN_EPOCHS, seed=seed)
    s = model.score(tr.cutout, tr.context)
    f1, thr = max_f1(s, detections_hit(tr, s, ASSOCIATION_M), tr.legs_m.shape[0])
    model.threshold_score = thr
    model.meta = {"command": command, "seed": seed, "epochs": CNN_EPOCHS, "kind": "cnn",
                  "negatives_per_leg": NEGATIVES_PER_LEG, "train_max_f1": round(f1, 4),
                  "train_files": [f"{b}:{t}" for b, t in TRAIN_FILES],
                  "test_files (never trained on)": [f"{b}:{t}" for b, t in TEST_FILES],
                  "seconds": round(time.perf_counter() - t0, 1)}  # fmt: skip
    out_dir.mkdir(parents=True, exist_ok=True)
    model.save(out_dir / "laser_leg_cnn.npz")
    return model.meta


def train_aids(data_dir: Path, out_dir: Path, seed: int, command: str) -> dict[str, Any]:
    """Train and write the walking-aid tree (simulated aid scans plus the real training
    files); the metadata written beside it (``laser_aid_models.json``)."""
    from sim_adapters.sim.realism.aid_eval import AID_TEST, AID_TRAIN, aid_samples
    from sim_adapters.sim.realism.aid_set import aid_set
    from sim_adapters.sim.realism.leg_samples import TRAIN_FILES, read_files
    from skills.perception.laser.laser_aids import CLASSES, fit_aid_tree

    t0 = time.perf_counter()
    x, y = aid_samples(aid_set(*AID_TRAIN), read_files(data_dir, TRAIN_FILES))
    rng = np.random.default_rng(seed)
    keep = (y != CLASSES.index("no person")) | (rng.random(y.shape[0]) < NEGATIVE_SHARE)
    tree = fit_aid_tree(x[keep], y[keep], n_estimators=N_ESTIMATORS, max_depth=MAX_DEPTH,
                        seed=seed)  # fmt: skip
    meta: dict[str, Any] = {
        "command": command, "seed": seed, "n_estimators": N_ESTIMATORS,
        "max_depth": MAX_DEPTH, "negative_share": NEGATIVE_SHARE,
        "sim_train (sequences, scans each, seed)": list(AID_TRAIN),
        "sim_test (never trained on)": list(AID_TEST),
        "real_train_files": [f"{b}:{t}" for b, t in TRAIN_FILES],
        "samples_per_class": dict(zip(CLASSES, np.bincount(y[keep], minlength=4).tolist(),
                                      strict=True)),
    }  # fmt: skip
    out_dir.mkdir(parents=True, exist_ok=True)
    tree.save(out_dir, {"command": command, "seed": seed})
    meta["thresholds"] = {n: getattr(tree, n).threshold_score for n in ("c1", "c2", "c3")}
    meta["seconds"] = round(time.perf_counter() - t0, 1)
    (out_dir / "laser_aid_models.json").write_text(json.dumps(meta, indent=2) + "\n")
    return meta


def training_samples(data_dir: Path, seed: int) -> Any:
    """The cluster samples of issue 11's training files plus one background-cleared copy of
    every labelled scan (:mod:`sim_adapters.sim.realism.leg_clearing`: the recordings differ
    in how much of the person's surroundings was cleared)."""
    from sim_adapters.sim.realism.leg_clearing import cleared_copy
    from sim_adapters.sim.realism.leg_samples import TRAIN_FILES, cluster_samples, read_files

    scans = read_files(data_dir, TRAIN_FILES)
    rng = np.random.default_rng([seed, 1])
    return cluster_samples(scans + [cleared_copy(ls, rng) for ls in scans if ls.people])


def train(data_dir: Path, out_dir: Path, seed: int, command: str) -> dict[str, Any]:
    """Train and write both models; the metadata written beside them."""
    from sim_adapters.sim.realism.leg_samples import (
        TEST_FILES,
        TRAIN_FILES,
        detections_hit,
    )  # fmt: skip
    from skills.perception.laser.laser_boost import fit_boosted_trees, max_f1
    from skills.perception.laser.laser_legs import FEATURE_KINDS, model_path

    t0 = time.perf_counter()
    tr = training_samples(data_dir, seed)
    rng = np.random.default_rng(seed)
    keep = tr.leg | (rng.random(tr.leg.shape[0]) < NEGATIVE_SHARE)
    meta: dict[str, Any] = {
        "augmentation": "one background-cleared copy of each labelled scan (leg_clearing.py)",
        "command": command,
        "train_files": [f"{b}:{t}" for b, t in TRAIN_FILES],
        "test_files (never trained on)": [f"{b}:{t}" for b, t in TEST_FILES],
        "seed": seed, "n_estimators": N_ESTIMATORS, "max_depth": MAX_DEPTH,
        "negative_share": NEGATIVE_SHARE, "association_m": ASSOCIATION_M,
        "clusters": int(tr.leg.shape[0]), "leg_clusters": int(tr.leg.sum()),
        "used_clusters": int(keep.sum()), "labelled_legs": int(tr.legs_m.shape[0]),
        "models": {},
    }  # fmt: skip
    out_dir.mkdir(parents=True, exist_ok=True)
    for kind in FEATURE_KINDS:
        x = tr.features(kind)
        model = fit_boosted_trees(x[keep], tr.leg[keep], n_estimators=N_ESTIMATORS,
                                  max_depth=MAX_DEPTH, seed=seed)  # fmt: skip
        s = model.score(x)
        f1, thr = max_f1(s, detections_hit(tr, s, ASSOCIATION_M), tr.legs_m.shape[0])
        info = {"train_max_f1": round(f1, 4), "threshold_score": thr}
        model.with_threshold(thr, {"kind": kind, **{k: meta[k] for k in ("command", "seed")}}
                             ).save(model_path(kind, out_dir))  # fmt: skip
        meta["models"][kind] = info
    meta["seconds"] = round(time.perf_counter() - t0, 1)
    (out_dir / "laser_leg_models.json").write_text(json.dumps(meta, indent=2) + "\n")
    return meta


def _handle(args: argparse.Namespace) -> int:
    from executive.bags import BagError
    from executive.cli import EXIT_USAGE, CliError, check_seed
    from sim_adapters.sim.realism.real_set import find_data_dir
    from skills.perception.laser.laser_legs import MODEL_DIR

    check_seed(args.seed)
    data = args.data or find_data_dir(Path(__file__).resolve().parents[1])
    if data is None or not Path(data).is_dir():
        raise CliError(f"laser-train: no recordings directory {data or 'shared/data/leg_tracker'}",
                       EXIT_USAGE)  # fmt: skip
    command = f"athome laser-train --seed {args.seed}"
    out = args.out or MODEL_DIR
    try:
        if args.what in ("all", "legs"):
            meta = train(Path(data), out, args.seed, command)
            print(json.dumps({k: meta[k] for k in ("models", "clusters", "leg_clusters",
                                                   "seconds")}))  # fmt: skip
        if args.what in ("all", "aids"):
            meta = train_aids(Path(data), out, args.seed, command)
            print(json.dumps({k: meta[k] for k in ("samples_per_class", "seconds")}))
        if args.what in ("all", "cnn"):
            meta = train_cnn(Path(data), out, args.seed, command)
            print(json.dumps({k: meta[k] for k in ("train_max_f1", "seconds")}))
    except BagError as e:
        raise CliError(f"laser-train: {e}", EXIT_USAGE) from e
    return 0
