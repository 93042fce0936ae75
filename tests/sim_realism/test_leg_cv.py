"""The leave-one-file-out folds over issue 11's training files partition them, and the
cross-validation trains and scores on real scans."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sim_adapters.sim.realism.leg_cv import FOLDS, cross_validate, held_out
from sim_adapters.sim.realism.leg_stats import LabelledScan


def _fake(sequence: str) -> LabelledScan:
    return LabelledScan(None, (), sequence)  # type: ignore[arg-type]


def test_folds_hold_out_one_positive_file_and_a_third_of_the_negatives() -> None:
    scans = [_fake(f"positive_{k}_extracted") for k in (1, 2, 3) for _ in range(4)]
    scans += [_fake("negative_2.bag/left_scan") for _ in range(9)]
    masks = np.array([held_out(scans, k) for k in range(FOLDS)])
    assert np.all(masks.sum(axis=0) == 1)  # every scan held out exactly once
    for k in range(FOLDS):
        seq = {scans[i].sequence for i in np.flatnonzero(masks[k])}
        assert seq == {f"positive_{k + 1}_extracted", "negative_2.bag/left_scan"}
        assert masks[k, 12:].sum() == 3
    with pytest.raises(ValueError, match="fold"):
        held_out(scans, FOLDS)


def test_cross_validation_on_a_thinned_training_set(data_dir: Path) -> None:
    from sim_adapters.sim.realism.leg_samples import TRAIN_FILES, read_files

    scans = read_files(data_dir, TRAIN_FILES)[::8]
    res = cross_validate(scans, "arras_ctx", 10)
    assert len(res["recorded"]) == len(res["cleared"]) == FOLDS
    assert 0.3 < res["mean"] <= 1.0  # well above chance even with 10 rounds on 1/8 of the scans
