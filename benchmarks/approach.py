"""Seed 001's approach against two baselines over random scenes (:mod:`._approach_scenes`).

Methods, on the same scenes and the same costmap (static map, people's bodies as obstacles,
inflation; 5 cm):

- **seed**: :func:`skills.navigation.approach.choose_goal` with the default weights, path on
  the social costmap (proxemic layers of everyone but the target);
- **front_1m**: the goal 1 m in front of the person along their line of sight, facing them,
  reached by the shortest path on the costmap without proxemic layers (a people-unaware
  planner; a blocked goal snaps to the nearest free cell within 0.5 m, like a goal tolerance);
- **nearest_1m**: the reachable free cell 1 m (+-2.5 cm) from the person with the shortest
  such path.

A method succeeds in a scene when its final position is 0.46-1.2 m from the target and, if
any admissible goal (free, reachable, in the band, no wall between it and the person) lies
in the target's 120 deg field of view, inside it. The success rate is over the scenes where
some admissible goal exists at all (the others are counted in the detail: a person wedged
between furniture cannot be approached by any method). Time in other people's space is measured
along the planned path driven at 0.5 m/s past people standing still (not a simulated drive).
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass

import numpy as np

from benchmarks._approach_scenes import SEED_BASE, Scene, random_scene
from benchmarks.common import Figure, middle
from skills.navigation.approach import (
    DEFAULT,
    FOV_RAD,
    MAX_DISTANCE_M,
    MIN_DISTANCE_M,
    ApproachGoal,
    candidates,
    choose_goal,
    wrap,
)
from skills.navigation.costmap import INSCRIBED, LayeredCostmap
from skills.navigation.path_checks import planned_space_time
from skills.navigation.planner import (
    field_in_window,
    nearest_traversable,
    plan_path,
    reference_dijkstra,
    traversal_factor,
)

N_SCENES = 200
SPEED_MPS = 0.5
METHODS = ("seed", "front_1m", "nearest_1m")


@dataclass
class Outcome:
    feasible: bool  # some admissible goal exists in the scene (else nobody can succeed)
    success: bool
    intimate_s: float
    personal_s: float
    length_m: float
    plan_ms: float


def _in_view(scene: Scene, x: float, y: float) -> bool:
    t = scene.target
    assert t.heading_rad is not None
    return bool(abs(wrap(math.atan2(y - t.y_m, x - t.x_m) - t.heading_rad)) <= FOV_RAD / 2)


def _possible(scene: Scene, cm: LayeredCostmap) -> tuple[bool, bool]:
    """Whether any admissible goal (free, reachable, in the band) exists, and whether one with
    a line of sight lies in the target's field of view."""
    master = cm.master(exclude_ids=(scene.target.id,))
    others = [p for p in scene.people if p.id != scene.target.id]
    cand = candidates(cm.spec, master, scene.target, others, cm.static.walls)
    factor = traversal_factor(master)
    start = nearest_traversable(factor, cm.spec, *scene.robot_xy)
    if start is None:
        return False, False
    full = field_in_window(factor, cm.spec, start, slice(0, cm.spec.shape[0]),
                           slice(0, cm.spec.shape[1]))  # fmt: skip
    reach = np.isfinite(full.cost_at(cand.rows, cand.cols))
    admissible = cand.free & reach
    return bool(admissible.any()), bool((admissible & cand.in_view & cand.sight).any())


def _outcome(scene: Scene, path: np.ndarray, possible: tuple[bool, bool], ms: float) -> Outcome:
    feasible, view_possible = possible
    if len(path) == 0:
        return Outcome(feasible, False, 0.0, 0.0, 0.0, ms)
    x, y = path[-1]
    t = scene.target
    d = math.hypot(x - t.x_m, y - t.y_m)
    ok = MIN_DISTANCE_M <= d <= MAX_DISTANCE_M and (not view_possible or _in_view(scene, x, y))
    others = [p for p in scene.people if p.id != t.id]
    st = planned_space_time(path, others, SPEED_MPS)
    length = float(np.hypot(*np.diff(path, axis=0).T).sum()) if len(path) > 1 else 0.0
    return Outcome(feasible, ok, st.intimate_s, st.personal_s, length, ms)


def evaluate(scene: Scene) -> dict[str, Outcome]:
    cm = LayeredCostmap.from_map(scene.places)
    cm.update(people=scene.people)
    possible = _possible(scene, cm)
    out: dict[str, Outcome] = {}
    t0 = time.perf_counter()
    goal, _ = choose_goal(cm, scene.robot_xy, scene.target, DEFAULT)
    ms = (time.perf_counter() - t0) * 1e3
    path = goal.path_m if isinstance(goal, ApproachGoal) else np.zeros((0, 2))
    out["seed"] = _outcome(scene, path, possible, ms)

    plain = np.maximum(np.maximum(cm.static.cost, cm.obstacle), cm.inflation)
    factor = cm.traversal(social_weight=0.0)  # people-unaware: only their bodies block
    t = scene.target
    assert t.heading_rad is not None
    front = (t.x_m + math.cos(t.heading_rad), t.y_m + math.sin(t.heading_rad))
    t0 = time.perf_counter()
    plan = plan_path(factor, cm.spec, scene.robot_xy, front)
    out["front_1m"] = _outcome(scene, plan.path_m, possible, (time.perf_counter() - t0) * 1e3)

    t0 = time.perf_counter()
    start = nearest_traversable(factor, cm.spec, *scene.robot_xy)
    path = np.zeros((0, 2))
    if start is not None:
        full = field_in_window(factor, cm.spec, start, slice(0, cm.spec.shape[0]),
                               slice(0, cm.spec.shape[1]))  # fmt: skip
        xs, ys = cm.spec.centres_x_m(), cm.spec.centres_y_m()
        X, Y = np.meshgrid(xs, ys)
        ring = (np.abs(np.hypot(X - t.x_m, Y - t.y_m) - 1.0) <= 0.5 * cm.spec.resolution_m) & (
            plain < INSCRIBED
        )
        rows, cols = np.nonzero(ring)
        if len(rows):
            lengths = full.length_at(rows, cols)
            i = int(np.argmin(lengths))
            if np.isfinite(lengths[i]):
                path = full.path_to(int(rows[i]), int(cols[i]))
                path[0] = scene.robot_xy
    out["nearest_1m"] = _outcome(scene, path, possible, (time.perf_counter() - t0) * 1e3)
    return out


def _all(n: int = N_SCENES) -> dict[str, list[Outcome]]:
    results: dict[str, list[Outcome]] = {m: [] for m in METHODS}
    for i in range(n):
        for m, o in evaluate(random_scene(i)).items():
            results[m].append(o)
    return results


_CACHE: dict[int, dict[str, list[Outcome]]] = {}


def _results() -> dict[str, list[Outcome]]:
    """The 200 scenes, evaluated once per process (three figures share them)."""
    if N_SCENES not in _CACHE:
        _CACHE[N_SCENES] = _all()
    return _CACHE[N_SCENES]


def _seeds() -> str:
    return f"{SEED_BASE}..{SEED_BASE + N_SCENES - 1}"


def success_rate(repeats: int) -> Figure:
    """Share of the feasible scenes (some admissible goal exists) each method succeeds in."""
    r = _results()
    feasible = [o.feasible for o in r["seed"]]
    n = max(1, sum(feasible))
    rates = {m: sum(o.success for o, f in zip(r[m], feasible, strict=True) if f) / n
             for m in METHODS}  # fmt: skip
    return Figure(
        "approach_success_rate", rates["seed"], ">= 0.98", rates["seed"] >= 0.98, "share",
        {"baselines": {m: round(rates[m], 3) for m in METHODS[1:]}, "scenes": N_SCENES,
         "feasible_scenes": sum(feasible), "seeds": _seeds()},
    )  # fmt: skip


def intimate_intrusions(repeats: int) -> Figure:
    r = _results()
    counts = {m: sum(o.intimate_s > 0 for o in r[m]) for m in METHODS}
    return Figure(
        "approach_intimate_intrusions", counts["seed"], "0", counts["seed"] == 0, "scenes",
        {"baselines": {m: counts[m] for m in METHODS[1:]}, "scenes": N_SCENES,
         "intimate_s": {m: round(sum(o.intimate_s for o in r[m]), 2) for m in METHODS}},
    )  # fmt: skip


def personal_time_ratio(repeats: int) -> Figure:
    r = _results()
    total = {m: sum(o.personal_s for o in r[m]) for m in METHODS}
    better = min(METHODS[1:], key=lambda m: total[m])
    ratio = total["seed"] / total[better] if total[better] > 0 else math.inf
    lengths = {m: round(sum(o.length_m for o in r[m]) / len(r[m]), 2) for m in METHODS}
    return Figure(
        "approach_personal_time_ratio", ratio, "<= 0.5", ratio <= 0.5, "ratio",
        {"personal_s": {m: round(total[m], 1) for m in METHODS}, "better_baseline": better,
         "mean_path_m": lengths, "speed_mps": SPEED_MPS, "scenes": N_SCENES},
    )  # fmt: skip


PLAN_SCENES = 30


def plan_ms(repeats: int) -> Figure:
    """One approach query (choose_goal: candidates, distance field, Psi) on 15 m x 15 m maps
    at 5 cm (300 x 300 cells), people and costmap already updated; median over scenes of the
    per-scene median of ``repeats`` runs. The detail adds the costmap update and the planner
    libraries: one whole-map field with scikit-image's MCP and with our heapq Dijkstra."""
    per_scene, updates = [], []
    for i in range(PLAN_SCENES):
        scene = random_scene(1000 + i, size_m=(15.0, 15.0))
        cm = LayeredCostmap.from_map(scene.places, bounds_m=(-0.25, -0.25, 14.75 + 0.5, 15.25))
        t0 = time.perf_counter()
        cm.update(people=scene.people)
        updates.append((time.perf_counter() - t0) * 1e3)
        samples = []
        for _ in range(max(1, repeats)):
            t0 = time.perf_counter()
            choose_goal(cm, scene.robot_xy, scene.target, DEFAULT)
            samples.append((time.perf_counter() - t0) * 1e3)
        per_scene.append(middle(samples))
    value = middle(per_scene)
    factor = traversal_factor(cm.master())
    start = nearest_traversable(factor, cm.spec, *scene.robot_xy)
    assert start is not None
    t0 = time.perf_counter()
    whole = slice(0, cm.spec.shape[0]), slice(0, cm.spec.shape[1])
    field_in_window(factor, cm.spec, start, *whole)
    mcp_ms = (time.perf_counter() - t0) * 1e3
    t0 = time.perf_counter()
    reference_dijkstra(factor, start)
    own_ms = (time.perf_counter() - t0) * 1e3
    return Figure(
        "approach_plan_ms", value, "<= 20", value <= 20.0, "ms",
        {"p90_ms": round(sorted(per_scene)[int(0.9 * len(per_scene))], 1),
         "max_ms": round(max(per_scene), 1), "grid": list(cm.spec.shape),
         "costmap_update_ms": round(middle(updates), 1), "scenes": PLAN_SCENES,
         "seeds": f"{SEED_BASE + 1000}..{SEED_BASE + 1000 + PLAN_SCENES - 1}",
         "whole_map_field_ms": {"skimage_mcp": round(mcp_ms, 1), "own_heapq": round(own_ms, 1)},
         "load_average_1min": round(os.getloadavg()[0], 2)},
    )  # fmt: skip


BENCHMARKS = {
    "approach_success_rate": success_rate,
    "approach_intimate_intrusions": intimate_intrusions,
    "approach_personal_time_ratio": personal_time_ratio,
    "approach_plan_ms": plan_ms,
}
