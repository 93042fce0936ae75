"""perception_flat_filter_precision / _recall: rejecting people on pictures and TVs.

Dataset (seed 8401): rooms (the apartment's five lights and fifteen random ones) each with a
picture and a TV on the far wall (random place, size, one or two people shown) and one or two
real people (any heading, standing or sitting, 1-5 m); the robot looks along the room from
a few places. Every detection that passes seed 001's certainty (Gamma >= 0.5) is a
candidate; its truth is whether it lies on the far wall (the median of its parts within 0.25 m
of it: the mean, the body centre, of a picture partly hidden by someone in front is pulled off
the wall by the parts that read that person; ``truth_by_centre_differs`` counts where the two
rules disagree). "Positive" is "flat" (rejected).
Precision: the share of rejected candidates that were pictures; recall: the share of the
pictures that were rejected. The same-run baseline is seed 001's plain test, the standard
deviation of the parts' depths, with its threshold set to keep every real person of the
same data (the best it can do for recall at that precision).
"""

from __future__ import annotations

import math

import numpy as np

from benchmarks._perception_data import BASIC, Room, rooms
from benchmarks.common import Figure, figures_by_name
from sim_adapters.sim.body import Posture
from sim_adapters.sim.perception_scenes import shoot, still_body
from skills.perception.camera.flat_filter import depth_relief_m, depth_spread_m
from skills.perception.camera.percept import PerceptionConfig, perceive_frame

FIGURE_NAMES = ("perception_flat_filter_precision", "perception_flat_filter_recall")
"""The figures ``run`` measures together; ``--only`` takes either name."""

SEED = 8401
GOAL = 0.99


def room_displays(room: Room) -> list[tuple[float, float]]:
    """Where the room's displays hang (from its scenario, as the benchmark built it)."""
    return [(d.at[0], d.at[1]) for d in room.displays]


def run(repeats: int) -> list[Figure]:
    rng = np.random.default_rng(SEED)
    cfg = PerceptionConfig(keep_flat=True, colours=False)
    tp = fp = fn = tn = 0
    spreads: dict[bool, list[float]] = {True: [], False: []}
    mistakes: list[dict[str, object]] = []
    by_centre_differs = 0
    for room in rooms(rng, 15, displays=True):
        walls = [d for d in room_displays(room)]
        for j in range(8):
            # From 1.5-4.5 m before the far wall, looking at one of its displays.
            wx, wy = walls[j % len(walls)]
            rx = room.width_m - float(rng.uniform(1.5, 4.5))
            ry = float(np.clip(wy + rng.uniform(-1.0, 1.0), 0.5, room.depth_m - 0.5))
            yaw = math.atan2(wy - ry, wx - rx) + float(rng.uniform(-0.2, 0.2))
            people = []
            for _ in range(int(rng.integers(1, 3))):  # real people in front, not on the wall
                dd = float(rng.uniform(1.0, max(1.2, room.width_m - rx - 0.5)))
                b = yaw + float(rng.uniform(-0.4, 0.4))
                people.append(
                    still_body(
                        rx + dd * math.cos(b),
                        ry + dd * math.sin(b),
                        float(rng.uniform(-3.14, 3.14)),
                        height_m=float(rng.uniform(1.5, 1.95)),
                        upper=str(rng.choice(BASIC)),
                        posture=(Posture.STANDING, Posture.SITTING)[int(rng.integers(2))],
                        name=f"p{rng.integers(1 << 40)}",
                    )
                )
            frame = shoot(room.sensor, people, (rx, ry, yaw), t_s=0.1 * (j + 1))
            for p in perceive_frame(frame, cfg):
                if p.position_xy_m is None or p.body is None:
                    continue
                # On the wall: by the median of its parts (the mean, the body centre, is
                # pulled off the wall when someone in front hides some of a picture's parts).
                wall_x = room.width_m - 0.06
                x_m = float(np.median(p.body.parts_m[p.body.inliers, 0]))
                picture = abs(x_m - wall_x) < 0.25
                by_centre_differs += picture != (abs(p.position_xy_m[0] - wall_x) < 0.25)
                if p.flat != picture and len(mistakes) < 12:
                    thr = cfg.flat_filter.threshold_m(p.body.range_m)
                    mistakes.append(
                        {
                            "picture": picture,
                            "parts": p.body.n_parts,
                            "range_m": round(p.body.range_m, 2),
                            "relief_over_threshold": round(depth_relief_m(p.body) / thr, 2),
                        }
                    )
                tp += p.flat and picture
                fp += p.flat and not picture
                fn += (not p.flat) and picture
                tn += (not p.flat) and not picture
                s = depth_spread_m(p.body)
                if not math.isnan(s):
                    spreads[picture].append(s)
    precision = tp / (tp + fp) if tp + fp else 0.0
    recall = tp / (tp + fn) if tp + fn else 0.0
    # Seed 001's plain depth spread, thresholded just below the flattest real person.
    cut = min(spreads[False]) if spreads[False] else 0.0
    base_recall = sum(s < cut for s in spreads[True]) / max(1, len(spreads[True]))
    detail = {
        "pictures": tp + fn,
        "real": fp + tn,
        "rejected_pictures": tp,
        "rejected_real": fp,
        "truth_by_centre_differs": by_centre_differs,
        "mistakes": mistakes,
        "baseline_seed_001_depth_std": {
            "threshold_m": round(cut, 4),
            "precision": 1.0,
            "recall": round(base_recall, 3),
        },
    }
    return [
        Figure(
            "perception_flat_filter_precision",
            precision,
            f">= {GOAL}",
            precision >= GOAL,
            "fraction",
            detail,
        ),
        Figure(
            "perception_flat_filter_recall",
            recall,
            f">= {GOAL}",
            recall >= GOAL,
            "fraction",
            detail,
        ),
    ]


BENCHMARKS = figures_by_name(run, FIGURE_NAMES)
