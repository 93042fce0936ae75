"""The approach benchmark's scene generator and per-scene evaluation (small and fast)."""

from __future__ import annotations

import math

from benchmarks._approach_scenes import random_scene
from benchmarks.approach import METHODS, evaluate


def test_scenes_are_fixed_by_their_seed_and_valid() -> None:
    a, b = random_scene(3), random_scene(3)
    assert [(p.x_m, p.y_m) for p in a.people] == [(p.x_m, p.y_m) for p in b.people]
    assert a.seed == 9003 and a.robot_xy == b.robot_xy
    for i in range(10):
        s = random_scene(i)
        assert 1 <= len(s.people) <= 6 and s.target in s.people
        assert math.hypot(s.robot_xy[0] - s.target.x_m, s.robot_xy[1] - s.target.y_m) >= 2.0
        for p in s.people:
            assert s.places.room_at(p.x_m, p.y_m) is not None
            for f in s.places.furniture.values():
                (x0, y0), _, (x1, y1), _ = f.footprint_m
                assert not (x0 <= p.x_m <= x1 and y0 <= p.y_m <= y1)
    big = random_scene(1000, size_m=(15.0, 15.0))
    assert max(x for r in big.places.rooms.values() for x, _ in r.polygon_m) == 15.0


def test_evaluate_gives_every_method_an_outcome() -> None:
    out = evaluate(random_scene(1))
    assert set(out) == set(METHODS)
    assert out["seed"].feasible and out["seed"].success
    assert all(o.plan_ms > 0 and o.intimate_s >= 0 and o.personal_s >= 0 for o in out.values())
