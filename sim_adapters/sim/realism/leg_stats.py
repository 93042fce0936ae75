"""The one estimator of laser realism: clusters, legs and artefacts of labelled scans.

Applied unchanged to the real recordings and to the simulator's scans, so their figures can
be compared. A scan is cut into clusters the way the issue's measurements were taken: valid
beams in order (invalid ones skipped), a new cluster where neighbouring valid ranges differ
by more than :data:`JUMP_M` or their points lie more than :data:`GAP_M` apart. A labelled
leg position is matched to the cluster with the nearest point, within :data:`MATCH_M`.

Per scan: the share of beams reading ``0`` (no return), the share of error codes (readings
above 0 and below ``range_min``), and the share of neighbouring valid beams with identical
ranges. Per matched leg: its point count and range, width (first to last point), circle-fit
radius, invalid beams inside it, the run of invalid beams beyond each edge, and whether an
edge has a mixed point (one beam on its own between the leg and the background). Per
labelled person: whether all their legs fell in one cluster, and the distance between their
two leg clusters. Per pair of consecutive scans of a still scanner: range differences of
beams on still surfaces (wall noise; beams repeating their neighbour's range in either scan
are left out, as a repeat mixes in the neighbour's surface).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np

from executive.port import LaserScan

JUMP_M = 0.1
"""Neighbouring valid ranges differing by more than this start a new cluster [m]."""
GAP_M = 0.13
"""Neighbouring valid points farther apart than this start a new cluster [m]."""
MATCH_M = 0.15
"""A label matches the cluster whose nearest point is within this [m]."""
LABEL_CLEAR_M = 0.6
"""Beams within this of a label are not used for wall noise [m]."""
STILL_M = 0.03
"""Wall noise: a beam whose range changed by more than this between scans moved [m]."""
MIXED_MIN_M = 0.1
"""A mixed point lies more than this behind the leg's edge and before the background [m]."""
EDGE_GAP_BEAMS = 3
"""An edge 'has missing beams beside it' with at least this many invalid beams beyond it."""
CHUNK_SCANS = 20
"""Scans per chunk: the real data's spread is taken over chunks of this many scans."""


@dataclass(frozen=True, slots=True)
class LabelledScan:
    """A scan, the labelled leg positions of each person in it (``(K, 2)`` each, in the
    scanner's frame [m]), and the sequence it belongs to (consecutive scans of one scanner;
    ``still``: the scanner did not move)."""

    scan: LaserScan
    people: tuple[np.ndarray, ...]
    sequence: str
    still: bool = True


@dataclass(frozen=True, slots=True)
class Clusters:
    """Clusters of one scan: ``beams[k]`` the beam indices of cluster ``k`` (ascending),
    ``xy[k]`` their points ``(n, 2)`` in the scanner frame [m]."""

    beams: tuple[np.ndarray, ...]
    xy: tuple[np.ndarray, ...]


def points_xy(scan: LaserScan) -> np.ndarray:
    """Every beam's point ``(N, 2)`` in the scanner frame [m] (invalid beams included)."""
    a = scan.angles_rad()
    r = np.where(scan.valid_mask(), scan.ranges_m.astype(np.float64), np.nan)
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


def _cuts(scan: LaserScan) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Valid beam indices, their points ``(n, 2)`` and where (in those) a new cluster starts."""
    valid = np.flatnonzero(scan.valid_mask())
    xy = points_xy(scan)[valid]
    r = scan.ranges_m[valid].astype(np.float64)
    step = np.hypot(*(xy[1:] - xy[:-1]).T)
    brk = (np.abs(np.diff(r)) > JUMP_M) | (step > GAP_M)
    return valid, xy, np.flatnonzero(brk) + 1


def cluster_scan(scan: LaserScan) -> Clusters:
    """The scan's clusters (see the module docstring)."""
    valid, xy, cuts = _cuts(scan)
    if valid.shape[0] == 0:
        return Clusters((), ())
    return Clusters(tuple(np.split(valid, cuts)), tuple(np.split(xy, cuts)))


def circle_fit_radius_m(xy: np.ndarray) -> float:
    """Radius of the least-squares (Kasa) circle through points ``(n, 2)`` [m]; ``nan`` for
    fewer than 3 points or collinear ones."""
    if xy.shape[0] < 3:
        return math.nan
    c = xy.mean(axis=0)
    p = xy - c
    a = np.column_stack([2.0 * p, np.ones(p.shape[0])])
    b = (p * p).sum(axis=1)
    sol, *_ = np.linalg.lstsq(a, b, rcond=None)
    r2 = sol[2] + sol[0] ** 2 + sol[1] ** 2
    return math.sqrt(r2) if r2 > 0 else math.nan


@dataclass(slots=True)
class Measurements:
    """Everything measured on a set of labelled scans, each row tagged with its chunk."""

    scan_chunk: list[int] = field(default_factory=list)
    zero_share: list[float] = field(default_factory=list)
    error_share: list[float] = field(default_factory=list)
    identical_pairs: list[int] = field(default_factory=list)
    valid_pairs: list[int] = field(default_factory=list)
    leg_chunk: list[int] = field(default_factory=list)
    leg_range_m: list[float] = field(default_factory=list)
    leg_points: list[int] = field(default_factory=list)
    leg_width_m: list[float] = field(default_factory=list)
    leg_radius_m: list[float] = field(default_factory=list)
    leg_missing_inside: list[bool] = field(default_factory=list)
    edge_chunk: list[int] = field(default_factory=list)
    edge_gap_beams: list[int] = field(default_factory=list)
    edge_mixed: list[bool] = field(default_factory=list)
    person_chunk: list[int] = field(default_factory=list)
    person_one_cluster: list[bool] = field(default_factory=list)
    leg_distance_m: list[float] = field(default_factory=list)
    noise_chunk: list[int] = field(default_factory=list)
    noise_range_m: list[float] = field(default_factory=list)
    noise_diff_m: list[float] = field(default_factory=list)


def _edge(scan: LaserScan, valid: np.ndarray, beams: np.ndarray, side: int) -> tuple[int, bool]:
    """Invalid beams beyond one edge of a cluster (``side`` -1: before it, +1: after it) and
    whether the first valid beam beyond is a mixed point."""
    n = valid.shape[0]
    edge = int(beams[0] if side < 0 else beams[-1])
    i = edge + side
    gap = 0
    while 0 <= i < n and not valid[i]:
        gap += 1
        i += side
    if gap or not 0 <= i < n:
        return gap, False
    r = scan.ranges_m
    r_edge, r_next = float(r[edge]), float(r[i])
    j = i + side
    while 0 <= j < n and not valid[j]:
        j += side
    if not 0 <= j < n:
        return gap, False
    r_bg = float(r[j])
    mixed = r_edge + MIXED_MIN_M < r_next < r_bg - MIXED_MIN_M
    return gap, mixed


def matched_owners(points_xy: np.ndarray, owner: np.ndarray, legs_m: np.ndarray) -> list[int]:
    """For each labelled leg ``(K, 2)`` [m], in order, the cluster (``owner`` of each point
    ``(n, 2)``) holding its nearest point, if that point is within :data:`MATCH_M`."""
    out: list[int] = []
    if points_xy.shape[0] == 0:
        return out
    for lx, ly in legs_m:
        d = np.hypot(points_xy[:, 0] - lx, points_xy[:, 1] - ly)
        k = int(np.argmin(d))
        if d[k] <= MATCH_M:
            out.append(int(owner[k]))
    return out


def _measure_scan(m: Measurements, ls: LabelledScan, chunk: int) -> None:
    scan = ls.scan
    r = scan.ranges_m
    n = r.shape[0]
    valid = scan.valid_mask()
    m.scan_chunk.append(chunk)
    m.zero_share.append(float(np.count_nonzero(r == 0.0)) / n)
    with np.errstate(invalid="ignore"):
        err = (r > 0.0) & (r < scan.range_min_m)
    m.error_share.append(float(np.count_nonzero(err)) / n)
    both = valid[1:] & valid[:-1]
    m.valid_pairs.append(int(np.count_nonzero(both)))
    m.identical_pairs.append(int(np.count_nonzero(both & (r[1:] == r[:-1]))))
    if not ls.people:
        return
    valid_i, pts, cuts = _cuts(scan)
    if valid_i.shape[0] == 0:
        return
    bounds = np.concatenate([[0], cuts, [valid_i.shape[0]]])
    owner = np.repeat(np.arange(bounds.shape[0] - 1), np.diff(bounds))

    def cluster(k: int) -> tuple[np.ndarray, np.ndarray]:
        return valid_i[bounds[k] : bounds[k + 1]], pts[bounds[k] : bounds[k + 1]]

    for legs in ls.people:
        matched = matched_owners(pts, owner, np.asarray(legs, dtype=np.float64).reshape(-1, 2))
        if not matched:
            continue
        distinct = sorted(set(matched))
        m.person_chunk.append(chunk)
        m.person_one_cluster.append(len(distinct) == 1)
        if len(distinct) == 2:
            c0, c1 = (cluster(k)[1].mean(axis=0) for k in distinct)
            m.leg_distance_m.append(float(np.hypot(*(c0 - c1))))
        else:
            m.leg_distance_m.append(math.nan)
        for k in distinct:
            beams, xy = cluster(k)
            m.leg_chunk.append(chunk)
            m.leg_range_m.append(float(np.hypot(*xy.mean(axis=0))))
            m.leg_points.append(int(beams.shape[0]))
            m.leg_width_m.append(float(np.hypot(*(xy[-1] - xy[0]))))
            m.leg_radius_m.append(circle_fit_radius_m(xy) if beams.shape[0] >= 5 else math.nan)
            m.leg_missing_inside.append(bool(beams[-1] - beams[0] + 1 > beams.shape[0]))
            for side in (-1, 1):
                gap, mixed = _edge(scan, valid, beams, side)
                m.edge_chunk.append(chunk)
                m.edge_gap_beams.append(gap)
                m.edge_mixed.append(mixed)


def _measure_noise(m: Measurements, a: LabelledScan, b: LabelledScan, chunk: int) -> None:
    ra, rb = a.scan.ranges_m.astype(np.float64), b.scan.ranges_m.astype(np.float64)
    if ra.shape != rb.shape:
        return
    ok = a.scan.valid_mask() & b.scan.valid_mask()
    with np.errstate(invalid="ignore"):
        d = np.where(ok, rb - ra, np.inf)
    still = np.abs(d) <= STILL_M
    still[1:-1] &= still[:-2] & still[2:]  # on a surface, not at its edge
    still[[0, -1]] = False
    still[1:] &= (ra[1:] != ra[:-1]) & (rb[1:] != rb[:-1])  # not a repeated neighbour
    labels = [p for p in (*a.people, *b.people) if p.shape[0]]
    if labels:
        xy = points_xy(a.scan)
        lab = np.concatenate(labels)
        near = np.hypot(xy[:, None, 0] - lab[None, :, 0], xy[:, None, 1] - lab[None, :, 1]).min(
            axis=1
        )
        still &= ~(near < LABEL_CLEAR_M)
    i = np.flatnonzero(still)
    m.noise_chunk += [chunk] * i.shape[0]
    m.noise_range_m += ra[i].tolist()
    m.noise_diff_m += d[i].tolist()


def measure(scans: Iterable[LabelledScan]) -> Measurements:
    """Measure labelled scans (in order; sequences contiguous). Chunks are runs of
    :data:`CHUNK_SCANS` consecutive scans of one sequence."""
    m = Measurements()
    chunk, in_chunk = -1, CHUNK_SCANS
    prev: LabelledScan | None = None
    for ls in scans:
        if prev is None or ls.sequence != prev.sequence or in_chunk >= CHUNK_SCANS:
            chunk, in_chunk = chunk + 1, 0
        if prev is not None and prev.sequence == ls.sequence and ls.still and prev.still:
            _measure_noise(m, prev, ls, chunk)
        _measure_scan(m, ls, chunk)
        in_chunk += 1
        prev = ls
    return m


# --------------------------------------------------------------------------- statistics

POINT_BINS_M: tuple[float, ...] = (1.0, 2.0, 3.0, 5.0)
POINT_BIN_HALF_M = 0.4
NOISE_BINS_M: dict[str, tuple[float, float]] = {"1-5 m": (1.0, 5.0), "6-8 m": (6.0, 8.0)}
MIN_SAMPLES = 5
"""A chunk contributes to a rate's spread only with at least this many samples."""


@dataclass(frozen=True, slots=True)
class Statistic:
    """One figure of the table: its pooled ``value`` over the whole set, and for rates the
    per-chunk values that give its spread. ``kind`` is ``"median"`` (compared within 25 %
    of the real value) or ``"rate"`` (compared with the real chunks' 10th-90th
    percentiles)."""

    name: str
    unit: str
    kind: str
    value: float
    chunks: tuple[float, ...] = ()
    samples: int = 0


def _pct(values: Sequence[float], q: float) -> float:
    v = np.asarray(values, dtype=np.float64)
    v = v[np.isfinite(v)]
    return float(np.percentile(v, q)) if v.shape[0] else math.nan


def _rate(name: str, unit: str, chunk: Sequence[int], flag: Sequence[float],
          weight: Sequence[float] | None = None) -> Statistic:  # fmt: skip
    c = np.asarray(chunk, dtype=np.int64)
    f = np.asarray(flag, dtype=np.float64)
    w = np.ones_like(f) if weight is None else np.asarray(weight, dtype=np.float64)
    total = float(w.sum())
    value = float((f * w).sum() / total) if total > 0 else math.nan
    per: list[float] = []
    for k in np.unique(c):
        sel = c == k
        wk = float(w[sel].sum())
        if (weight is None and np.count_nonzero(sel) >= MIN_SAMPLES) or (weight and wk > 0):
            per.append(float((f[sel] * w[sel]).sum() / wk))
    return Statistic(name, unit, "rate", value, tuple(per), int(f.shape[0]))


def _median(name: str, unit: str, values: Sequence[float], q: float = 50.0) -> Statistic:
    v = np.asarray(values, dtype=np.float64)
    v = v[np.isfinite(v)]
    return Statistic(name, unit, "median", _pct(v, q), (), int(v.shape[0]))


def _noise(m: Measurements, lo: float, hi: float, label: str) -> Statistic:
    r = np.asarray(m.noise_range_m)
    d = np.asarray(m.noise_diff_m)
    c = np.asarray(m.noise_chunk, dtype=np.int64)
    sel = (r >= lo) & (r < hi)
    sigma = float(np.std(d[sel]) / math.sqrt(2.0)) if np.count_nonzero(sel) >= 50 else math.nan
    per = []
    for k in np.unique(c[sel]):
        s = sel & (c == k)
        if np.count_nonzero(s) >= 50:
            per.append(float(np.std(d[s]) / math.sqrt(2.0)))
    return Statistic(f"wall noise sigma at {label}", "mm", "rate", 1e3 * sigma,
                     tuple(1e3 * p for p in per), int(np.count_nonzero(sel)))  # fmt: skip


def statistics(m: Measurements) -> list[Statistic]:
    """The table's statistics of one measured set, in the table's order."""
    out = [
        _rate("no return (0) share of beams", "", m.scan_chunk, m.zero_share),
        _rate("error-code share of beams", "", m.scan_chunk, m.error_share),
    ]
    out += [_noise(m, lo, hi, label) for label, (lo, hi) in NOISE_BINS_M.items()]
    rng = np.asarray(m.leg_range_m)
    pts = np.asarray(m.leg_points, dtype=np.float64)
    for b in POINT_BINS_M:
        sel = np.abs(rng - b) <= POINT_BIN_HALF_M
        out.append(_median(f"points per leg at {b:g} m (median)", "points", pts[sel]))
    cm = [100.0 * w for w in m.leg_width_m]
    out += [
        _median("leg cluster width (median)", "cm", cm),
        _median("leg cluster width (90th pct)", "cm", cm, 90.0),
        _median("circle-fit radius of a leg (median)", "cm", [100.0 * r for r in m.leg_radius_m]),
        _median(
            "distance between a person's legs (median)", "cm", [100.0 * d for d in m.leg_distance_m]
        ),  # fmt: skip
        _median(
            "distance between a person's legs (10th pct)",
            "cm",
            [100.0 * d for d in m.leg_distance_m],
            10.0,
        ),  # fmt: skip
        _median(
            "distance between a person's legs (90th pct)",
            "cm",
            [100.0 * d for d in m.leg_distance_m],
            90.0,
        ),  # fmt: skip
        _rate("person seen as one cluster", "", m.person_chunk, m.person_one_cluster),
        _rate(
            f"leg edge with >= {EDGE_GAP_BEAMS} missing beams beside it",
            "",
            m.edge_chunk,
            [g >= EDGE_GAP_BEAMS for g in m.edge_gap_beams],
        ),  # fmt: skip
        _rate("leg with missing readings inside", "", m.leg_chunk, m.leg_missing_inside),
        _rate("mixed point at a leg edge", "", m.edge_chunk, m.edge_mixed),
        _rate(
            "identical neighbouring ranges",
            "",
            m.scan_chunk,
            [i / v if v else 0.0 for i, v in zip(m.identical_pairs, m.valid_pairs, strict=True)],
            m.valid_pairs,
        ),  # fmt: skip
    ]
    return out
