"""Per-cluster samples of the labelled recordings for the laser leg detectors (issue 11's split).

Every scan is cut into clusters by :func:`.leg_stats.cluster_scan` and each labelled leg is
matched to a cluster the way the realism estimator matches them (the cluster holding the
nearest point, within :data:`.leg_stats.MATCH_M`); matched clusters are positives, all others
(chair and table legs, walls, every cluster of the empty rooms) negatives. Each cluster gives
one GDIF vector (from its first beam, the origin point) and one Arras vector, and its
centroid is where it is detected.

The split (issue 11): train on positive_1, 2, 3 and negative_2's ``/left_scan``; test on
positive_4, 6, 7 and negative_2's ``/rear_scan`` and ``/right_scan``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from executive.bags import read_laser_scans
from sim_adapters.sim.realism.leg_stats import LabelledScan, cluster_scan, matched_owners
from sim_adapters.sim.realism.real_set import NEGATIVE_BAG, labelled_bag
from skills.perception.laser.laser_arras import arras_features
from skills.perception.laser.laser_cnn import cutouts
from skills.perception.laser.laser_context import context_features
from skills.perception.laser.laser_gdif import gdif_features
from skills.perception.laser.laser_segments import Segments, valid_beams

TRAIN_FILES: tuple[tuple[str, str], ...] = (
    ("positive_1_extracted.bag", "/training_scan"),
    ("positive_2_extracted.bag", "/training_scan"),
    ("positive_3_extracted.bag", "/training_scan"),
    (NEGATIVE_BAG, "/left_scan"),
)
TEST_FILES: tuple[tuple[str, str], ...] = (
    ("positive_4_extracted.bag", "/training_scan"),
    ("positive_6_extracted.bag", "/training_scan"),
    ("positive_7_extracted.bag", "/training_scan"),
    (NEGATIVE_BAG, "/rear_scan"),
    (NEGATIVE_BAG, "/right_scan"),
)


@dataclass(frozen=True, slots=True)
class ClusterSamples:
    """One row per cluster: ``gdif`` ``(N, 45)``, ``arras`` ``(N, 13)``, ``context``
    ``(N, 10)`` (:mod:`skills.perception.laser.laser_context`), ``cutout`` ``(N, 2, 48)``
    (:func:`skills.perception.laser.laser_cnn.cutouts`), ``leg`` (matched to a
    labelled leg), ``centre_m`` ``(N, 2)``, ``scan`` (index of its scan); ``legs_m``: every
    labelled leg ``(L, 2)`` with ``leg_scan`` its scan index."""

    gdif: np.ndarray
    arras: np.ndarray
    context: np.ndarray
    cutout: np.ndarray
    leg: np.ndarray
    centre_m: np.ndarray
    scan: np.ndarray
    legs_m: np.ndarray
    leg_scan: np.ndarray

    def features(self, kind: str) -> np.ndarray:
        """The feature rows of ``kind`` (``gdif``, ``arras``, ``gdif_ctx``, ``arras_ctx``, or
        ``arras_gdif_ctx``: Arras, GDIF and context columns, for cross-validation only)."""
        name = kind.removesuffix("_ctx")
        base = np.hstack([self.arras, self.gdif]) if name == "arras_gdif" else getattr(self, name)
        return np.hstack([base, self.context]) if kind.endswith("_ctx") else base


def read_files(data_dir: Path, files: tuple[tuple[str, str], ...]) -> list[LabelledScan]:
    """The labelled scans of ``(bag, topic)`` files (negatives: scans with no people)."""
    out: list[LabelledScan] = []
    for name, topic in files:
        if topic == "/training_scan":
            out += labelled_bag(data_dir / name)
        else:
            out += [LabelledScan(s, (), f"{name}{topic}", still=False)
                    for s in read_laser_scans(data_dir / name, topic)]  # fmt: skip
    return out


def matched_clusters(beam_owner_xy: np.ndarray, owner: np.ndarray, legs_m: np.ndarray) -> set[int]:
    """Clusters matched by labelled legs ``(K, 2)``: the owner of each leg's nearest point
    (points ``(n, 2)``, ``owner`` their cluster), if within :data:`.leg_stats.MATCH_M`."""
    return set(matched_owners(beam_owner_xy, owner, legs_m))


def cluster_samples(scans: list[LabelledScan]) -> ClusterSamples:
    """Samples of every cluster of ``scans`` (see the module docstring)."""
    g, ar, cx, cut, lab, cen, sc, legs, leg_sc = [], [], [], [], [], [], [], [], []
    for si, ls in enumerate(scans):
        scan = ls.scan
        cl = cluster_scan(scan)
        labelled = (np.concatenate(ls.people) if ls.people else np.zeros((0, 2))).reshape(-1, 2)
        legs.append(labelled)
        leg_sc.append(np.full(labelled.shape[0], si))
        if not cl.beams:
            continue
        sizes = np.array([b.shape[0] for b in cl.beams])
        beams = np.concatenate(cl.beams)
        xy = np.concatenate(cl.xy)
        start = np.r_[0, np.cumsum(sizes)[:-1]].astype(np.int64)
        ranges = scan.ranges_m.astype(np.float64)
        seg = Segments(beams, start, xy, ranges[beams])
        owner = seg.owner
        pos = matched_clusters(xy, owner, labelled)
        ok = scan.valid_mask() & valid_beams(ranges, scan.range_min_m, scan.range_max_m)
        fg, _ = gdif_features(ranges, scan.angles_rad(), ok, seg.origin_beams)
        fa, centres = arras_features(seg)
        g.append(fg)
        ar.append(fa)
        cx.append(context_features(seg, ranges))
        cut.append(cutouts(ranges, scan.angles_rad(), ok, centres))
        lab.append(np.isin(np.arange(seg.count), sorted(pos)))
        cen.append(centres)
        sc.append(np.full(seg.count, si))
    return ClusterSamples(
        np.concatenate(g), np.concatenate(ar), np.concatenate(cx), np.concatenate(cut),
        np.concatenate(lab),
        np.concatenate(cen),
        np.concatenate(sc), np.concatenate(legs), np.concatenate(leg_sc),
    )  # fmt: skip


def detections_hit(samples: ClusterSamples, scores: np.ndarray, radius_m: float
                   ) -> np.ndarray:  # fmt: skip
    """Whether each cluster, taken as a detection at its centroid, is a true positive
    (:func:`greedy_hits` against the labelled legs)."""
    return greedy_hits(samples.scan, samples.centre_m, scores, samples.leg_scan,
                       samples.legs_m, radius_m)  # fmt: skip


def greedy_hits(det_scan: np.ndarray, det_xy: np.ndarray, scores: np.ndarray,
                gt_scan: np.ndarray, gt_xy: np.ndarray, radius_m: float) -> np.ndarray:  # fmt: skip
    """Whether each detection (scan index, position ``(N, 2)``, score) is a true positive:
    per scan, detections in descending score take the nearest unclaimed ground-truth object
    (scan index, position ``(G, 2)``) within ``radius_m`` (each object counts once)."""
    hit = np.zeros(scores.shape[0], dtype=bool)
    for s in np.unique(gt_scan):
        gt = gt_xy[gt_scan == s]
        idx = np.flatnonzero(det_scan == s)
        if idx.shape[0] == 0:
            continue
        idx = idx[np.argsort(-scores[idx], kind="stable")]
        free = np.ones(gt.shape[0], dtype=bool)
        for i in idx:
            d = np.hypot(*(gt - det_xy[i]).T)
            d[~free] = np.inf
            k = int(np.argmin(d))
            if d[k] <= radius_m:
                free[k] = False
                hit[i] = True
            if not free.any():
                break
    return hit
