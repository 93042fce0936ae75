"""The real recordings as labelled scans: ``shared/data/leg_tracker`` (see its PROVENANCE.md).

The positive bags hold a still scanner's scans (``/training_scan``) with the labelled leg
positions of the one person walking in front of it (``/leg_cluster_positions``, same
stamps); ``negative_2`` holds three scanners on a moving robot in rooms with nobody in them
(scan-level figures only). All are the labelled 768-beam scanner. The demo bag is the other,
512-beam scanner (no labels).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from executive.bags import BagError, read_laser_scans, read_pose_arrays
from sim_adapters.sim.realism.leg_stats import LabelledScan

POSITIVE_BAGS = tuple(f"positive_{k}_extracted.bag" for k in (1, 2, 3, 4, 6, 7))
NEGATIVE_BAG = "negative_2.bag"
NEGATIVE_TOPICS = ("/left_scan", "/rear_scan", "/right_scan")
DEMO_BAG = "demo_stationary_simple_environment.bag"
DEMO_TOPIC = "/scan"


DATA_SUBDIR = Path("shared") / "data" / "leg_tracker"


def find_data_dir(repo_root: Path) -> Path | None:
    """The recordings beside the repository: ``<repo>/../shared/data/leg_tracker`` (as in CI),
    else the nearest farther ancestor's ``shared/`` (a worktree nested deeper); ``None`` if
    there is none."""
    for d in repo_root.resolve().parents:
        if (d / DATA_SUBDIR).is_dir():
            return d / DATA_SUBDIR
    return None


def labelled_bag(path: Path) -> list[LabelledScan]:
    """One positive bag: each scan with its person's labelled legs (the label messages are
    unstamped, one per scan in the same order)."""
    scans = read_laser_scans(path, "/training_scan")
    labels = read_pose_arrays(path, "/leg_cluster_positions")
    if len(labels) != len(scans):
        raise BagError(f"{path}: {len(scans)} scans but {len(labels)} label messages")
    return [
        LabelledScan(s, (p.xy_m,) if p.xy_m.shape[0] else (), path.stem, still=True)
        for s, p in zip(scans, labels, strict=True)
    ]


def real_set(data_dir: Path, *, negatives: bool = True) -> list[LabelledScan]:
    """All labelled scans of the positive bags, then (``negatives``) the empty rooms'."""
    out: list[LabelledScan] = []
    for name in POSITIVE_BAGS:
        out += labelled_bag(data_dir / name)
    if negatives:
        for topic in NEGATIVE_TOPICS:
            for s in read_laser_scans(data_dir / NEGATIVE_BAG, topic):
                out.append(LabelledScan(s, (), f"negative_2{topic}", still=False))
    return out


def label_counts(scans: list[LabelledScan]) -> np.ndarray:
    """Labelled legs per person and scan (for the data's description)."""
    return np.array([p.shape[0] for s in scans for p in s.people], dtype=np.int64)
