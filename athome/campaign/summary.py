"""A campaign's figures from its trial records (the ``--json`` object of ``athome eval``).

- ``max_points``: the sheet's maximum; ``attainable_points``: what the simulated robot can earn
  (:func:`executive.scoring.attainable_points`: every positive item whose ``needs`` its
  capabilities cover, judged yet or not, except one no simulator can judge by its nature, a
  referees' survey); ``unattainable`` says why each other positive item is not.
- ``share`` of a trial: its score / ``attainable_points`` (penalties can make it negative; a
  crashed trial counts 0); ``mean_share``, ``p5_share`` (5th percentile, linear) and
  ``min_share`` over all trials.
- ``success_rate``: trials that ended ``SUCCESS``; ``crashes`` (raised), ``timeouts`` (hit the
  time limit), ``no_progress_stops`` (stopped by the 30 s no-progress rule).
- ``items``: per sheet item ``attempts`` (trials x ``times``; trials for an unlimited item:
  the chances to earn or incur it), ``count`` (times awarded or incurred over all trials) and
  ``success_rate``: for main and bonus items count / attempts (chances earned), for penalties
  and deus-ex-machina items 1 - count / attempts (chances on which the robot avoided it);
  penalties and deus items also carry ``incurred_rate`` = count / attempts.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from athome.campaign.trial import CRASH, NO_PROGRESS
from executive.scoring import ScoreSheet


def trial_share(record: Mapping[str, Any], attainable: int) -> float:
    if record["outcome"] == CRASH or attainable <= 0:
        return 0.0
    return float(record["score"]) / attainable


def summarise(
    records: Sequence[Mapping[str, Any]], sheet: ScoreSheet, **meta: Any
) -> dict[str, Any]:
    """The campaign's figures; ``meta`` (task, rules, scenario, wall_s...) is copied in."""
    from executive.scoring import attainable_points

    done = [r for r in records if r["outcome"] != CRASH]
    if done and done[0].get("attainable_points") is not None:
        attainable = int(done[0]["attainable_points"])
        unattainable = dict(done[0].get("unattainable") or {})
    else:  # every trial crashed: what a robot without declared capabilities could earn
        attainable, unattainable = attainable_points(sheet, ())
    shares = np.array([trial_share(r, attainable) for r in records], float)
    n = len(records)
    items: dict[str, Any] = {}
    for it in sheet.items:
        count = sum(int(r["items"].get(it.id, 0)) for r in done)
        attempts = n * (it.times if it.times > 0 else 1)
        rate = round(count / attempts, 4) if attempts else 0.0
        items[it.id] = {
            "kind": it.kind,
            "points": it.points,
            "times": it.times,
            "attainable": it.id not in unattainable and it.sign > 0,
            "attempts": attempts,
            "count": count,
            "success_rate": rate if it.sign > 0 else round(1.0 - rate, 4),
        }
        if it.sign < 0:
            items[it.id]["incurred_rate"] = rate
    worst = sorted(records, key=lambda r: (trial_share(r, attainable), r["seed"]))
    return {
        **meta,
        "trials": n,
        "seeds": [int(r["seed"]) for r in records],
        "max_points": sheet.max_score,
        "attainable_points": attainable,
        "unattainable": unattainable,
        "mean_share": _r(shares.mean()) if n else 0.0,
        "p5_share": _r(np.percentile(shares, 5)) if n else 0.0,
        "min_share": _r(shares.min()) if n else 0.0,
        "mean_score": _r(np.mean([r["score"] for r in records])) if n else 0.0,
        "success_rate": _r(sum(r["outcome"] == "SUCCESS" for r in records) / n) if n else 0.0,
        "crashes": sum(r["outcome"] == CRASH for r in records),
        "timeouts": sum(r["outcome"] == "TIMEOUT" for r in records),
        "no_progress_stops": sum(str(r.get("reason") or "").startswith(NO_PROGRESS) for r in done),
        "worst_seeds": [int(r["seed"]) for r in worst[:5]],
        "items": items,
    }


def _r(x: float) -> float:
    return round(float(x), 4)
