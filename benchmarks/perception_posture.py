"""perception_posture_accuracy: standing / sitting / lying from one frame, 0.5-5 m, all headings.

Dataset (seed 8001): one still person per frame in generated rooms under the apartment's five
lights and five random ones, posture cycling standing / sitting / lying (on the floor or a
0.45 m bed), heading uniform, 0.5-5 m, the robot looking at them (tilting its head to their
upper body below 2.5 m). The figure is the full per-frame pipeline (seed 000's 2D scoring
under H1 plus the 3D criteria from depth); the baseline in the same run is the 2D scoring
alone (the seed's method, a 2D camera). A person the pipeline does not report counts as
wrong. Also reported: hand posture (none / raised / pointing / waving over ten frames at
10 Hz, 1-5 m, standing or sitting), which has no goal in the issue.
"""

from __future__ import annotations

import math
from collections import Counter

import numpy as np

from benchmarks._perception_data import look_and_shoot, person_samples, random_person, rooms
from benchmarks.common import Figure
from sim_adapters.sim.body import ArmPose, Posture
from skills.perception.camera.hand_posture import WaveDetector
from skills.perception.camera.percept import PersonPercept, perceive_frame
from skills.perception.camera.posture import horizon_row_px, posture_scores

GOAL = 0.95
SEED = 8001


def nearest(percepts: list[PersonPercept], x: float, y: float) -> PersonPercept | None:
    """The percept nearest the true position (within 1.5 m), for scoring."""
    best, best_d = None, 1.5
    for p in percepts:
        if p.position_xy_m is not None:
            d = math.hypot(p.position_xy_m[0] - x, p.position_xy_m[1] - y)
            if d < best_d:
                best, best_d = p, d
    return best


def run(repeats: int) -> list[Figure]:
    samples = person_samples(
        SEED,
        30,
        5,
        min_m=0.5,
        max_m=5.0,
        postures=(Posture.STANDING, Posture.SITTING, Posture.LYING),
    )
    full = two_d = 0
    per: Counter[str] = Counter()
    per_ok: Counter[str] = Counter()
    bins: dict[str, list[int]] = {}
    missed = 0
    for s in samples:
        truth = s.body.state.posture.value
        p = nearest(perceive_frame(s.frame), s.body.state.x_m, s.body.state.y_m)
        per[truth] += 1
        key = f"{int(s.distance_m)}-{int(s.distance_m) + 1}m" if s.distance_m >= 1 else "0.5-1m"
        b = bins.setdefault(key, [0, 0])
        b[1] += 1
        if p is None:
            missed += 1
            continue
        ok = p.posture.value == truth
        full += ok
        per_ok[truth] += ok
        b[0] += ok
        horizon = horizon_row_px(s.frame.intrinsics, s.frame.camera_pose)
        two_d += posture_scores(p.keypoints, horizon).posture.value == truth
    n = len(samples)
    acc = full / n
    hand = _hand_accuracy()
    return [
        Figure(
            "perception_posture_accuracy",
            acc,
            f">= {GOAL}",
            acc >= GOAL,
            "fraction",
            {
                "frames": n,
                "not_detected": missed,
                "baseline_2d_only_seed_000": round(two_d / n, 3),
                "per_posture": {k: round(per_ok[k] / per[k], 3) for k in sorted(per)},
                "per_range": {k: round(v[0] / v[1], 3) for k, v in sorted(bins.items())},
                "hand_posture": hand,
            },
        )
    ]


def _hand_accuracy() -> dict[str, object]:
    """Hand posture over ten frames per person (the last frame's answer of a WaveDetector)."""
    rng = np.random.default_rng(SEED + 1)
    arms = (ArmPose.DOWN, ArmPose.RAISED_HAND, ArmPose.POINTING, ArmPose.WAVING)
    ok: Counter[str] = Counter()
    total: Counter[str] = Counter()
    for room in rooms(rng, 3):
        for i in range(16):
            arm = arms[i % 4]
            posture = (Posture.STANDING, Posture.SITTING)[(i // 4) % 2]
            d = float(rng.uniform(1.0, 5.0))
            who = f"h{i}"
            facing = float(rng.uniform(-math.pi, math.pi))
            seed = int(rng.integers(1 << 30))
            det = WaveDetector()
            answer = None
            t0 = float(rng.uniform(0.0, 1.0))
            for f in range(10):
                t = t0 + 0.1 * f
                body = random_person(
                    np.random.default_rng(seed),
                    room,
                    d,
                    posture=posture,
                    arm=arm,
                    t_s=t,
                    facing_rad=facing,
                    name=who,
                )
                p = nearest(
                    perceive_frame(look_and_shoot(room, [body], body, t)),
                    body.state.x_m,
                    body.state.y_m,
                )
                if p is not None:
                    answer = det.update(p.keypoints).value
            truth = "none" if arm is ArmPose.DOWN else arm.value
            total[truth] += 1
            ok[truth] += answer == truth
    n = sum(total.values())
    return {
        "accuracy": round(sum(ok.values()) / n, 3),
        "people": n,
        "per_class": {k: round(ok[k] / total[k], 3) for k in sorted(total)},
    }


BENCHMARKS = {"perception_posture_accuracy": run}
