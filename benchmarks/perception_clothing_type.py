"""perception_clothing_type_accuracy: telling sleeve length and trousers / shorts / skirt
from the pixels.

Dataset (seed 9201; the thresholds were chosen on seed 9101, which is reported beside it):
one still person per frame, standing or sitting, heading uniform, 0.5-5 m, in rooms under the
shipped apartment's five lights and five random ones (as ``perception_colour_accuracy``), each
dressed (own stream of the seed, :data:`~benchmarks._perception_data.GARMENT_STREAM`) in long
or short sleeves (even odds) and trousers, shorts or a skirt (2:1:1). The robot looks at the
person as a skill would (closer than 2.5 m it tilts to the upper body, so the legs are often
out of the image). Each person counts twice, top and bottom. The value is the accuracy over
the garments the pipeline decided (not ``unknown``); the coverage is the share decided of all
garments (people not detected count as undecided). The same-run baseline is the majority
class of each garment on this very set (its best constant guess), scored on the same decided
garments.
"""

from __future__ import annotations

from collections import Counter

from benchmarks._perception_data import Sample, person_samples
from benchmarks.common import Figure
from benchmarks.perception_posture import nearest
from sim_adapters.sim.body import Posture
from skills.perception.camera.percept import PerceptionConfig, perceive_frame

SEED = 9201
TUNE_SEED = 9101
GOAL = 0.90
_CONFIG = PerceptionConfig(garments=True)
_BANDS = ((0.5, 1.5), (1.5, 2.5), (2.5, 3.5), (3.5, 5.01))


def _truth(s: Sample) -> tuple[str, str]:
    return s.body.params.sleeves, s.body.params.cut


def samples(seed: int) -> list[Sample]:
    return person_samples(seed, 24, 5, min_m=0.5, max_m=5.0,
                          postures=(Posture.STANDING, Posture.SITTING), garments=True)  # fmt: skip


def score(seed: int) -> dict[str, object]:
    """The figures of one seed's set (see the module)."""
    got: list[tuple[str, str, str, float, str]] = []  # (garment, truth, guess, distance, room)
    for s in samples(seed):
        p = nearest(perceive_frame(s.frame, _CONFIG), s.body.state.x_m, s.body.state.y_m)
        top, bottom = _truth(s)
        guess = ("unknown", "unknown") if p is None else (p.garments.sleeves.kind,
                                                          p.garments.bottom.kind)  # fmt: skip
        got.append(("top", top, guess[0], s.distance_m, s.room.name))
        got.append(("bottom", bottom, guess[1], s.distance_m, s.room.name))
    decided = [g for g in got if g[2] != "unknown"]
    right = sum(g[1] == g[2] for g in decided)
    majority = {
        part: Counter(g[1] for g in got if g[0] == part).most_common(1)[0][0]
        for part in ("top", "bottom")
    }
    base = sum(g[1] == majority[g[0]] for g in decided)
    per_part = {}
    for part in ("top", "bottom"):
        d = [g for g in decided if g[0] == part]
        n_all = sum(1 for g in got if g[0] == part)
        per_part[part] = {
            "accuracy": round(sum(g[1] == g[2] for g in d) / max(len(d), 1), 3),
            "coverage": round(len(d) / n_all, 3),
            "baseline_majority": round(sum(g[1] == majority[part] for g in d) / max(len(d), 1), 3),
        }
    bands = {}
    for lo, hi in _BANDS:
        b = [g for g in got if lo <= g[3] < hi]
        bd = [g for g in b if g[2] != "unknown"]
        bands[f"{lo:g}-{min(hi, 5.0):g} m"] = {
            "coverage": round(len(bd) / max(len(b), 1), 3),
            "accuracy": round(sum(g[1] == g[2] for g in bd) / max(len(bd), 1), 3),
        }
    rooms = {}
    for room in sorted({g[4] for g in got}):
        rd = [g for g in decided if g[4] == room]
        rooms[room] = round(sum(g[1] == g[2] for g in rd) / max(len(rd), 1), 3)
    confusions = Counter(f"{g[1]}->{g[2]}" for g in decided if g[1] != g[2])
    return {
        "accuracy": round(right / max(len(decided), 1), 3),
        "garments": len(got),
        "decided": len(decided),
        "coverage": round(len(decided) / len(got), 3),
        "baseline_majority": round(base / max(len(decided), 1), 3),
        "majority_classes": majority,
        "per_garment": per_part,
        "by_distance": bands,
        "per_room": rooms,
        "confusions": dict(confusions.most_common(8)),
    }


def run(repeats: int) -> list[Figure]:
    report = score(SEED)
    tune = score(TUNE_SEED)
    value = float(report.pop("accuracy"))  # type: ignore[arg-type]
    return [
        Figure(
            "perception_clothing_type_accuracy",
            value,
            f">= {GOAL} of the garments decided",
            value >= GOAL,
            "fraction",
            {
                **report,
                "tune_seed": {
                    "seed": TUNE_SEED,
                    "accuracy": tune["accuracy"],
                    "coverage": tune["coverage"],
                    "baseline_majority": tune["baseline_majority"],
                },
            },
        )
    ]


BENCHMARKS = {"perception_clothing_type_accuracy": run}
