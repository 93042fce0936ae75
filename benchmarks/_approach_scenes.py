"""Random approach scenes for the approach benchmarks (fixed before any tuning).

A scene is a walled rectangle ``width x height`` (6-12 m a side, or exactly 15 m x 15 m for
the timing figure) split by one or two interior walls, each with a 0.9 m doorway, into 2-3
rooms; 3-8 pieces of furniture (0.4-1.6 m boxes, never in a doorway's way); 1-6 people at free
spots (at least 0.35 m from furniture and 0.8 m from each other) with random headings; a
random target among them; the robot at a free spot at least 2 m from the target. Scene ``i``
comes from ``numpy.random.default_rng(SEED_BASE + i)``; the seeds used are recorded in each
figure's detail.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skills.navigation.proxemics import PersonState
from world_model.places import Door, Furniture, Room, SemanticMap, Wall

SEED_BASE = 9000
"""Scene i uses seed SEED_BASE + i (chosen once, before the weights were looked at)."""
DOOR_M = 0.9


@dataclass(frozen=True)
class Scene:
    seed: int
    places: SemanticMap
    people: list[PersonState]
    target: PersonState
    robot_xy: tuple[float, float]


def _box(x0: float, y0: float, x1: float, y1: float) -> tuple[tuple[float, float], ...]:
    return ((x0, y0), (x1, y0), (x1, y1), (x0, y1))


def random_scene(index: int, size_m: tuple[float, float] | None = None) -> Scene:
    """Scene ``index`` (see the module docstring)."""
    seed = SEED_BASE + index
    rng = np.random.default_rng(seed)
    w, h = size_m if size_m is not None else tuple(rng.uniform(6.0, 12.0, size=2))
    walls = [Wall((0, 0), (w, 0)), Wall((w, 0), (w, h)), Wall((w, h), (0, h)), Wall((0, h), (0, 0))]
    splits = sorted(rng.uniform(0.3, 0.7, size=int(rng.integers(1, 3))) * w)
    if len(splits) == 2 and splits[1] - splits[0] < 2.0:
        splits = splits[:1]
    xs = [0.0, *splits, w]
    rooms = [Room(f"room_{i}", _box(xs[i], 0, xs[i + 1], h)) for i in range(len(xs) - 1)]
    doors, gaps = [], []
    for i, x in enumerate(splits):
        y0 = float(rng.uniform(0.5, h - 0.5 - DOOR_M))
        walls += [Wall((x, 0), (x, y0)), Wall((x, y0 + DOOR_M), (x, h))]
        doors.append(Door(f"door_{i}", (x, y0), (x, y0 + DOOR_M), (f"room_{i}", f"room_{i + 1}")))
        gaps.append((x, y0 + DOOR_M / 2))
    pieces: list[Furniture] = []
    boxes: list[tuple[float, float, float, float]] = []
    for k in range(int(rng.integers(3, 9))):
        for _ in range(20):
            fw, fh = rng.uniform(0.4, 1.6, size=2)
            x0, y0 = rng.uniform(0.2, w - 0.2 - fw), rng.uniform(0.2, h - 0.2 - fh)
            b = (x0, y0, x0 + fw, y0 + fh)
            if any(b[0] - 0.3 < x < b[2] + 0.3 for x in splits):
                continue  # across or against an interior wall
            if any(math.hypot(gx - (b[0] + b[2]) / 2, gy - (b[1] + b[3]) / 2) < 1.5
                   for gx, gy in gaps):  # fmt: skip
                continue
            if any(b[0] < o[2] + 0.6 and o[0] < b[2] + 0.6 and b[1] < o[3] + 0.6
                   and o[1] < b[3] + 0.6 for o in boxes):  # fmt: skip
                continue
            boxes.append(b)
            room = next(r.name for r in rooms if r.contains((b[0] + b[2]) / 2, (b[1] + b[3]) / 2))
            pieces.append(Furniture(f"piece_{k}", "table", _box(*b), 0.75, room=room))
            break
    places = SemanticMap(rooms=rooms, furniture=pieces, doors=doors, walls=walls)

    def free(x: float, y: float, clear_m: float) -> bool:
        if not (0.5 <= x <= w - 0.5 and 0.5 <= y <= h - 0.5):
            return False
        if any(abs(x - s) < 0.5 for s in splits):
            return False
        return all(
            math.hypot(max(b[0] - x, 0, x - b[2]), max(b[1] - y, 0, y - b[3])) >= clear_m
            for b in boxes
        )

    people: list[PersonState] = []
    for pid in range(1, int(rng.integers(1, 7)) + 1):
        for _ in range(200):
            x, y = rng.uniform(0, w), rng.uniform(0, h)
            if free(x, y, 0.35) and all(math.hypot(x - p.x_m, y - p.y_m) >= 0.8 for p in people):
                people.append(PersonState(pid, x, y, float(rng.uniform(-math.pi, math.pi))))
                break
    target = people[int(rng.integers(0, len(people)))]
    robot = (0.8, 0.8)
    for _ in range(500):
        x, y = rng.uniform(0, w), rng.uniform(0, h)
        if (
            free(x, y, 0.5)
            and math.hypot(x - target.x_m, y - target.y_m) >= 2.0
            and all(math.hypot(x - p.x_m, y - p.y_m) >= 1.0 for p in people)
        ):
            robot = (x, y)
            break
    return Scene(seed, places, people, target, robot)
