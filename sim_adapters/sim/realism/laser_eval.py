"""Detection and tracking figures of the laser leg detectors on labelled scans (issue 11).

Per leg cluster: every cluster is a detection at its centroid with the model's score; max F1
over the score threshold and average precision, each at 0.3 m and 0.5 m association
(:func:`.leg_samples.greedy_hits`), and the max F1 per range bin of the labelled legs.
Per person: the ground truth is the mean of each person's labelled legs; the detections are
the leg pairs of :func:`skills.perception.laser.laser_people.pair_legs` over the clusters
scoring at least the model's threshold (single scans), or the tracks that
:class:`skills.perception.laser.laser_tracker.LaserTracker` reports from those pairs, run over
each recorded sequence in time order (with tracking; a track's score is its running score).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sim_adapters.sim.realism.leg_samples import ClusterSamples, greedy_hits
from sim_adapters.sim.realism.leg_stats import LabelledScan
from skills.perception.laser.laser_boost import average_precision, max_f1
from skills.perception.laser.laser_people import pair_legs
from skills.perception.laser.laser_tracker import LaserTracker

RADII_M = (0.3, 0.5)
RANGE_BINS_M = ((0.5, 2.0), (2.0, 4.0), (4.0, 8.0))


def _pr(det_scan: np.ndarray, det_xy: np.ndarray, scores: np.ndarray, gt_scan: np.ndarray,
        gt_xy: np.ndarray, radius_m: float) -> dict[str, float]:  # fmt: skip
    hit = greedy_hits(det_scan, det_xy, scores, gt_scan, gt_xy, radius_m)
    n = int(gt_xy.shape[0])
    f1, thr = max_f1(scores, hit, n)
    sel = scores >= thr
    tp = int(np.count_nonzero(hit & sel))
    return {"max_f1": round(f1, 4), "ap": round(average_precision(scores, hit, n), 4),
            "precision": round(tp / max(int(sel.sum()), 1), 4),
            "recall": round(tp / max(n, 1), 4), "threshold": round(thr, 4),
            "detections": int(scores.shape[0]), "objects": n}  # fmt: skip


def leg_figures(te: ClusterSamples, scores: np.ndarray) -> dict[str, Any]:
    """Per leg cluster: ``{"0.3": {...}, "0.5": {...}, "range_bins_0.3": {...}}``."""
    out: dict[str, Any] = {}
    for r in RADII_M:
        out[f"{r:g}"] = _pr(te.scan, te.centre_m, scores, te.leg_scan, te.legs_m, r)
    det_r = np.hypot(*te.centre_m.T)
    gt_r = np.hypot(*te.legs_m.T)
    bins: dict[str, float] = {}
    for lo, hi in RANGE_BINS_M:
        d = (det_r >= lo) & (det_r < hi)
        g = (gt_r >= lo) & (gt_r < hi)
        f = _pr(te.scan[d], te.centre_m[d], scores[d], te.leg_scan[g], te.legs_m[g], RADII_M[0])
        bins[f"{lo:g}-{hi:g} m"] = f["max_f1"]
    out[f"range_bins_{RADII_M[0]:g}"] = bins
    return out


def person_detections(scans: list[LabelledScan], te: ClusterSamples, scores: np.ndarray,
                      threshold: float, *, tracked: bool) -> tuple[np.ndarray, ...]:  # fmt: skip
    """Person detections ``(scan, xy (n, 2), score)`` of every scan: leg pairs (single scans)
    or reported tracks (``tracked``: one tracker per recorded sequence)."""
    order = np.argsort(te.scan, kind="stable")
    bounds = np.searchsorted(te.scan[order], np.arange(len(scans) + 1))
    d_scan: list[np.ndarray] = []
    d_xy: list[np.ndarray] = []
    d_sc: list[np.ndarray] = []
    tracker: LaserTracker | None = None
    sequence = None
    for si, ls in enumerate(scans):
        idx = order[bounds[si] : bounds[si + 1]]
        legs = idx[scores[idx] >= threshold]
        people = pair_legs(te.centre_m[legs], scores[legs])
        xy, sc = people.xy_m, people.scores
        if tracked:
            if ls.sequence != sequence:
                tracker, sequence = LaserTracker(), ls.sequence
            assert tracker is not None
            rep = tracker.step(ls.scan.stamp_s, xy, sc)
            xy, sc = rep.xy_m, rep.scores
        d_scan.append(np.full(sc.shape[0], si))
        d_xy.append(xy.reshape(-1, 2))
        d_sc.append(sc)
    return np.concatenate(d_scan), np.concatenate(d_xy), np.concatenate(d_sc)


def person_truth(scans: list[LabelledScan]) -> tuple[np.ndarray, np.ndarray]:
    """Each labelled person's position (the mean of its legs) ``(P, 2)`` and scan index."""
    xy = [p.mean(axis=0) for ls in scans for p in ls.people if p.shape[0]]
    si = [i for i, ls in enumerate(scans) for p in ls.people if p.shape[0]]
    return np.array(xy).reshape(-1, 2), np.array(si, dtype=np.int64)


def person_figures(scans: list[LabelledScan], te: ClusterSamples, scores: np.ndarray,
                   threshold: float) -> dict[str, Any]:  # fmt: skip
    """Per person, single scans and tracked: ``{"single": {r: ...}, "tracked": {r: ...}}``."""
    gt_xy, gt_scan = person_truth(scans)
    out: dict[str, Any] = {}
    for name, tracked in (("single", False), ("tracked", True)):
        ds, dxy, dsc = person_detections(scans, te, scores, threshold, tracked=tracked)
        out[name] = {f"{r:g}": _pr(ds, dxy, dsc, gt_scan, gt_xy, r) for r in RADII_M}
    return out


GOAL_LEG_F1 = 0.8
GOAL_PERSON_F1 = 0.9
GOAL_MS = 1.0
PERSON_KIND = "arras_ctx"
"""The leg detector the person figures use (the better of the two on the training files)."""
PERSON_RADIUS_M = 0.5
TIMED_SCANS = 300


def _figure(value: float, goal: str, ok: bool, unit: str, **detail: Any) -> dict[str, Any]:
    return {"value": round(float(value), 4), "goal": goal, "ok": bool(ok), "unit": unit, **detail}


def per_scan_ms(scans: list[LabelledScan], kind: str) -> tuple[float, float]:
    """CPU and wall time per scan [ms] of segmentation, ``kind`` features and the shipped
    model. CPU time (``time.process_time``, one thread) is what one core spends; wall time
    also counts waiting for a core on a loaded machine."""
    import time

    from skills.perception.laser.laser_legs import detect_legs, load_leg_model

    model = load_leg_model(kind)
    prepared = [(ls.scan, ls.scan.angles_rad()) for ls in scans]
    for sc, a in prepared[:10]:  # warm-up
        detect_legs(sc.ranges_m, a, sc.range_min_m, sc.range_max_m, model, kind)
    c0, t0 = time.process_time(), time.perf_counter()
    for sc, a in prepared:
        detect_legs(sc.ranges_m, a, sc.range_min_m, sc.range_max_m, model, kind)
    n = max(len(prepared), 1)
    return 1e3 * (time.process_time() - c0) / n, 1e3 * (time.perf_counter() - t0) / n


def evaluate(scans: list[LabelledScan], te: ClusterSamples, *, speed: bool = True,
             aids: bool = True) -> dict[str, dict[str, Any]]:  # fmt: skip
    """Issue 11's figures of the shipped models on the test scans ``scans`` (samples ``te``)."""
    from skills.perception.laser.laser_legs import load_leg_model

    out: dict[str, dict[str, Any]] = {}
    scores: dict[str, np.ndarray] = {}
    models = {}
    for kind in ("gdif", "arras", "gdif_ctx", "arras_ctx"):
        models[kind] = load_leg_model(kind)
        scores[kind] = models[kind].score(te.features(kind))
    for base in ("gdif", "arras"):
        ctx = leg_figures(te, scores[f"{base}_ctx"])
        alone = leg_figures(te, scores[base])
        f1 = ctx["0.3"]["max_f1"]
        out[f"laser_f1_leg_{base}"] = _figure(
            f1, f">= {GOAL_LEG_F1:g}", f1 >= GOAL_LEG_F1, "max F1 per leg cluster (0.3 m)",
            with_context=ctx, features_alone=alone, model=f"laser_leg_{base}_ctx.npz",
        )  # fmt: skip
    from skills.perception.laser.laser_cnn import LegCnn
    from skills.perception.laser.laser_legs import MODEL_DIR

    cnn_model = LegCnn.load(MODEL_DIR / "laser_leg_cnn.npz")
    cnn_scores = cnn_model.score(te.cutout, te.context)
    cnn = leg_figures(te, cnn_scores)
    f1 = cnn["0.3"]["max_f1"]
    out["laser_f1_leg_cnn"] = _figure(
        f1, f">= {GOAL_LEG_F1:g}", f1 >= GOAL_LEG_F1, "max F1 per leg cluster (0.3 m)",
        **cnn, model="laser_leg_cnn.npz",
    )  # fmt: skip
    kind = PERSON_KIND
    people = person_figures(scans, te, scores[kind], models[kind].threshold_score)
    f1 = people["tracked"][f"{PERSON_RADIUS_M:g}"]["max_f1"]
    out["laser_f1_person_tracked"] = _figure(
        f1, f">= {GOAL_PERSON_F1:g}", f1 >= GOAL_PERSON_F1,
        f"max F1 per person with tracking ({PERSON_RADIUS_M:g} m)", leg_model=kind, **people,
        with_cnn_legs=person_figures(scans, te, cnn_scores, cnn_model.threshold_score),
    )  # fmt: skip
    if speed:
        out["laser_gdif_ms_per_scan"] = speed_figure(scans)
    out["laser_f1_leg_gdif"]["seed_tree_per_person"] = tree_person_figures(scans)
    if aids:
        out["laser_walking_aid_accuracy"] = aid_figure()
    return out


def tree_person_figures(scans: list[LabelledScan]) -> dict[str, Any]:
    """The seed's own person detector on the real test scans: the shipped walking-aid tree's
    fused GDIF hypotheses (any person class) against each labelled person, max F1 and AP at
    0.5 m and at the seed's 0.7 m."""
    from skills.perception.laser.laser_aids import AidTree, detect_people
    from skills.perception.laser.laser_legs import MODEL_DIR

    tree = AidTree.load(MODEL_DIR)
    ds, dxy, dsc = [], [], []
    for si, ls in enumerate(scans):
        sc = ls.scan
        h = detect_people(sc.ranges_m, sc.angles_rad(), sc.range_min_m, sc.range_max_m, tree)
        ds.append(np.full(h.score.shape[0], si))
        dxy.append(h.xy_m)
        dsc.append(h.score)
    gt_xy, gt_scan = person_truth(scans)
    d_scan, d_xy, d_sc = np.concatenate(ds), np.concatenate(dxy), np.concatenate(dsc)
    return {f"{r:g}": _pr(d_scan, d_xy, d_sc, gt_scan, gt_xy, r) for r in (0.5, 0.7)}


def aid_figure() -> dict[str, Any]:
    """``laser_walking_aid_accuracy`` of the shipped walking-aid tree on the simulated test
    set (:data:`.aid_eval.AID_TEST`)."""
    from sim_adapters.sim.realism.aid_eval import AID_TEST, walking_aid_figure
    from sim_adapters.sim.realism.aid_set import aid_set
    from skills.perception.laser.laser_aids import AidTree
    from skills.perception.laser.laser_legs import MODEL_DIR

    return walking_aid_figure(AidTree.load(MODEL_DIR), aid_set(*AID_TEST))


def speed_figure(scans: list[LabelledScan]) -> dict[str, Any]:
    """``laser_gdif_ms_per_scan``: GDIF against Arras (and GDIF with context) in one run."""
    step = max(1, len(scans) // TIMED_SCANS)
    timed = scans[::step][:TIMED_SCANS]
    t = {k: per_scan_ms(timed, k) for k in ("arras", "gdif", "gdif_ctx")}
    ms = {k: round(v[0], 4) for k, v in t.items()}
    return _figure(
        ms["gdif"], f"<= {GOAL_MS:g}", ms["gdif"] <= GOAL_MS, "CPU ms per scan",
        arras_ms_per_scan=ms["arras"], gdif_ctx_ms_per_scan=ms["gdif_ctx"],
        wall_ms_per_scan={k: round(v[1], 4) for k, v in t.items()},
        ratio_vs_arras=round(ms["gdif"] / max(ms["arras"], 1e-9), 2), scans=len(timed),
        beams=int(timed[0].scan.ranges_m.shape[0]) if timed else 0,
        what="segmentation + features + boosted trees, CPU time of one thread",
    )  # fmt: skip


def pr_curves(scans: list[LabelledScan], te: ClusterSamples, radius_m: float = RADII_M[0]
              ) -> dict[str, tuple[np.ndarray, np.ndarray]]:  # fmt: skip
    """Precision-recall curves ``{name: (recall, precision)}`` per leg cluster of the four
    shipped boosted leg models and the CNN, and per person (single scans and tracked,
    :data:`PERSON_KIND`)."""
    from skills.perception.laser.laser_legs import FEATURE_KINDS, load_leg_model

    def curve(det_scan, det_xy, sc, gt_scan, gt_xy, r):  # noqa: ANN001, ANN202
        hit = greedy_hits(det_scan, det_xy, sc, gt_scan, gt_xy, r)
        order = np.argsort(-sc, kind="stable")
        tp = np.cumsum(hit[order])
        return tp / max(gt_xy.shape[0], 1), tp / np.arange(1, sc.shape[0] + 1)

    out: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for kind in FEATURE_KINDS:
        m = load_leg_model(kind)
        s = m.score(te.features(kind))
        out[f"leg {kind}"] = curve(te.scan, te.centre_m, s, te.leg_scan, te.legs_m, radius_m)
        if kind == PERSON_KIND:
            gt_xy, gt_scan = person_truth(scans)
            for name, tracked in (("single", False), ("tracked", True)):
                ds, dxy, dsc = person_detections(scans, te, s, m.threshold_score, tracked=tracked)
                out[f"person {name} ({kind})"] = curve(ds, dxy, dsc, gt_scan, gt_xy,
                                                       PERSON_RADIUS_M)  # fmt: skip
    from skills.perception.laser.laser_cnn import LegCnn
    from skills.perception.laser.laser_legs import MODEL_DIR

    s = LegCnn.load(MODEL_DIR / "laser_leg_cnn.npz").score(te.cutout, te.context)
    out["leg cnn"] = curve(te.scan, te.centre_m, s, te.leg_scan, te.legs_m, radius_m)
    return out


def plot_pr(curves: dict[str, tuple[np.ndarray, np.ndarray]], path: str) -> None:
    """Write the curves as one PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for name, (rec, prec) in curves.items():
        ax.plot(rec, prec, label=name, ls="--" if name.startswith("person") else "-")
    ax.set_xlabel("recall")
    ax.set_ylabel("precision")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    ax.set_title("issue 11 test files (legs 0.3 m, people 0.5 m)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
