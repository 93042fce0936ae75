"""perception_position_error_m: RGB-D versus 2D-only position, median error by range bin.

Dataset (seed 8201): one still standing person per frame, heading uniform, 1-5 m, a level
camera (the 2D-only method's table is recorded with one), in generated rooms under the
apartment's lights and random ones. RGB-D: seed 001's body centre from the depth of the body
parts, in the map frame with the camera pose; 2D-only: seed 000's reference limb, calibration
table and neck column. Errors are planar distances to the person's true position [m]. The
value is the RGB-D median over all ranges; it passes when RGB-D beats 2D-only in every bin.
"""

from __future__ import annotations

import math

from benchmarks._perception_data import person_samples
from benchmarks.common import Figure, middle
from benchmarks.perception_posture import nearest
from skills.perception.camera.percept import perceive_frame

SEED = 8201
BINS = ((1, 2), (2, 3), (3, 4), (4, 5))


def run(repeats: int) -> list[Figure]:
    samples = person_samples(SEED, 40, 5, min_m=1.0, max_m=5.0, level=True)
    errs: dict[str, dict[str, list[float]]] = {"rgbd": {}, "2d_only": {}}
    missed = {"rgbd": 0, "2d_only": 0}
    for s in samples:
        st = s.body.state
        key = next(f"{a}-{b}m" for a, b in BINS if a <= s.distance_m < b or s.distance_m == b)
        p = nearest(perceive_frame(s.frame), st.x_m, st.y_m)
        ests = {
            "rgbd": p.position_xy_m if p is not None and p.position_source == "rgbd" else None,
            "2d_only": p.position_2d.xy_m if p is not None and p.position_2d else None,
        }
        for m, xy in ests.items():
            if xy is None:
                missed[m] += 1
                continue
            errs[m].setdefault(key, []).append(math.hypot(xy[0] - st.x_m, xy[1] - st.y_m))
    table = {m: {k: round(middle(v), 3) for k, v in sorted(b.items())} for m, b in errs.items()}
    overall = {m: middle([e for v in b.values() for e in v]) for m, b in errs.items()}
    better = all(
        table["rgbd"].get(k, math.inf) < table["2d_only"].get(k, math.inf) for k in table["2d_only"]
    )
    return Figure(
        "perception_position_error_m",
        overall["rgbd"],
        "RGB-D median below 2D-only in every bin",
        better,
        "m",
        {
            "median_by_range": table,
            "median_overall": {m: round(v, 3) for m, v in overall.items()},
            "frames": len(samples),
            "not_estimated": missed,
        },
    )


BENCHMARKS = {"perception_position_error_m": run}
