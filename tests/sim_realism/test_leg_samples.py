"""The detectors' segmentation equals the realism clusters on real scans, and the per-cluster
samples label the legs the realism estimator matches."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sim_adapters.sim.realism.leg_samples import cluster_samples, detections_hit
from sim_adapters.sim.realism.leg_stats import cluster_scan
from sim_adapters.sim.realism.real_set import labelled_bag
from skills.perception.laser.laser_legs import GAP_M
from skills.perception.laser.laser_segments import JUMP_M, segment, valid_beams


def test_segments_equal_realism_clusters_and_legs_are_labelled(data_dir: Path) -> None:
    scans = labelled_bag(data_dir / "positive_2_extracted.bag")[::20]
    for ls in scans:
        s = ls.scan
        ok = valid_beams(s.ranges_m, s.range_min_m, s.range_max_m)
        seg = segment(s.ranges_m, s.angles_rad(), ok, JUMP_M, GAP_M)
        cl = cluster_scan(s)
        assert seg.count == len(cl.beams)
        assert all(np.array_equal(seg.segment_beams(k), b) for k, b in enumerate(cl.beams))
    smp = cluster_samples(scans)
    assert smp.gdif.shape == (smp.leg.shape[0], 45) and smp.arras.shape[1] == 13
    assert 0 < smp.leg.sum() <= smp.legs_m.shape[0]
    # an oracle scoring exactly the labelled clusters finds (nearly) every leg within 0.3 m
    hit = detections_hit(smp, smp.leg.astype(float), 0.3)
    assert hit[smp.leg].mean() > 0.9
    assert hit.sum() <= smp.legs_m.shape[0]  # each labelled leg claimed at most once
