"""perception_colour_accuracy: naming shirt and trouser colours in the basic set under every
room's lighting.

Dataset (seed 8301): one still person per frame (standing or sitting, heading uniform,
1-4.5 m), shirt and trousers drawn from the eleven basic colours (the simulator's CSS
definitions of those names), in rooms under each of the shipped apartment's five lights and
five random ones (brightness 0.6-1.6, 2700-6500 K). A garment counts as right when the
basic name (without "dark" / "light") is the one it was dressed in, among the garments the
pipeline could place a region on (those out of view or hidden are counted as coverage). The
value is the worst accuracy over the apartment's five rooms (the goal: under every room's
lighting); the random lights, which no threshold was chosen on, are reported beside it. The
same-run baseline names the same regions without colour constancy.
"""

from __future__ import annotations

from collections import Counter

from benchmarks._perception_data import person_samples
from benchmarks.common import Figure
from benchmarks.perception_posture import nearest
from sim_adapters.sim.body import Posture
from sim_adapters.sim.scenario.colours import COLOURS
from skills.perception.camera.percept import perceive_frame
from skills.perception.colour.clothing_colour import region_colour
from skills.perception.colour.clothing_regions import clothing_regions

SEED = 8301
GOAL = 0.95
_NAME_OF = {rgb: name for name, rgb in reversed(list(COLOURS.items()))}


def run(repeats: int) -> list[Figure]:
    samples = person_samples(
        SEED, 30, 5, min_m=1.0, max_m=4.5, postures=(Posture.STANDING, Posture.SITTING)
    )
    garments = 0
    ok: Counter[str] = Counter()
    raw_ok: Counter[str] = Counter()
    total: Counter[str] = Counter()
    confusions: Counter[str] = Counter()
    for s in samples:
        truth = (_NAME_OF[s.body.params.upper_rgb], _NAME_OF[s.body.params.lower_rgb])
        room = f"{s.room.name} ({s.room.brightness:.2f}, {s.room.temperature_k:.0f} K)"
        p = nearest(perceive_frame(s.frame), s.body.state.x_m, s.body.state.y_m)
        garments += 2
        if p is None:
            continue
        shirt, trousers = clothing_regions(p.keypoints, s.frame.depth_m.shape, s.frame.depth_m)
        flat_rgb = s.frame.rgb.reshape(-1, 3)
        for got, idx, want in (
            (p.upper_colour, shirt, truth[0]),
            (p.lower_colour, trousers, truth[1]),
        ):
            if got is None:
                continue
            total[room] += 1
            if got.basic == want:
                ok[room] += 1
            else:
                confusions[f"{want}->{got.basic}"] += 1
            if idx.size and region_colour(flat_rgb[idx]).basic == want:
                raw_ok[room] += 1
    per_room = {r: round(ok[r] / total[r], 3) for r in total}
    worst = min(v for r, v in per_room.items() if r.startswith("apartment"))
    worst_random = min(v for r, v in per_room.items() if r.startswith("random"))
    n = sum(total.values())
    return [
        Figure(
            "perception_colour_accuracy",
            worst,
            f">= {GOAL} in every apartment room",
            worst >= GOAL,
            "fraction",
            {
                "garments": garments,
                "named": n,
                "coverage": round(n / garments, 3),
                "worst_random_light": worst_random,
                "overall": round(sum(ok.values()) / n, 3),
                "per_room": per_room,
                "baseline_no_colour_constancy": {
                    "overall": round(sum(raw_ok.values()) / n, 3),
                    "worst_room": round(min(raw_ok[r] / total[r] for r in total), 3),
                },
                "confusions": dict(confusions.most_common(8)),
            },
        )
    ]


BENCHMARKS = {"perception_colour_accuracy": run}
