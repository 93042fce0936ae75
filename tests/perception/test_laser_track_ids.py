"""``athome laser-track``: a bag whose stamps go backwards restarts the tracker, never the ids."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np

import skills.perception.laser.laser_legs as legs_mod
import skills.perception.laser.laser_people as people_mod
import skills.perception.laser.laser_tracker as tracker_mod
from athome.laser_track_cli import track_rows


class _OneTrack:
    """Reports one track, id 1, at every step (what a fresh LaserTracker does first)."""

    def step(self, t_s: float, xy_m: Any, scores: Any) -> Any:
        return SimpleNamespace(ids=np.array([1]), xy_m=np.array([[1.0, t_s]]))


def test_track_ids_stay_unique_when_the_stamps_go_backwards(monkeypatch) -> None:  # noqa: ANN001
    monkeypatch.setattr(legs_mod, "load_leg_model", lambda kind: SimpleNamespace(threshold_score=0))
    monkeypatch.setattr(legs_mod, "detect_legs", lambda *a: (np.zeros((1, 2)), np.ones(1)))
    monkeypatch.setattr(people_mod, "pair_legs", lambda xy, s: SimpleNamespace(xy_m=xy, scores=s))
    monkeypatch.setattr(tracker_mod, "LaserTracker", _OneTrack)

    def scan(t: float) -> Any:
        return SimpleNamespace(stamp_s=t, ranges_m=np.ones(3), angles_rad=lambda: np.zeros(3),
                               range_min_m=0.1, range_max_m=10.0)  # fmt: skip

    rows = track_rows([scan(1.0), scan(2.0), scan(1.5), scan(2.5), scan(0.5)])
    assert [r[1] for r in rows] == [1, 1, 2, 2, 3]  # each restart: ids after the last one
    assert [r[0] for r in rows] == [1_000_000_000, 2_000_000_000, 1_500_000_000,
                                    2_500_000_000, 500_000_000]  # fmt: skip
