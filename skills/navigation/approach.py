"""The approach goal of seed 001: where to stop to start talking to a person.

Candidates are the costmap cells whose centre lies ``MIN_DISTANCE_M``..``MAX_DISTANCE_M``
(0.46-1.2 m, Hall's personal and social spaces) from the target, each with the heading
that faces the target. A candidate is **admissible** when (i) it is free of obstacles (its
master cost, the target's own proxemic layer left out, is below
:data:`~skills.navigation.costmap.INSCRIBED`), (ii) reachable (finite path cost from the
robot), (iii) inside the band. When no admissible candidate lies in the target's field of
view (``FOV_RAD`` = 120 deg about their heading) the band's inner edge rises to
``FALLBACK_MIN_DISTANCE_M`` (0.70 m). Among the admissible candidates the goal minimises

    Psi = w_d * d + w_alpha * alpha + w_path * c + w_fov * Phi

with ``d`` the distance to the target [m], ``alpha`` the angle [rad] between the robot's
final heading and the heading that meets the target's face to face (``pi - |theta_g -
theta_t|``: 0 straight in front of the person, pi behind them; the seed's "angle between the
robot final pose heading and the human heading, promoting goals in front of the user"),
``c`` the length [m] of the least-cost path on the social costmap (or, with
``path_cost``, its cost), and ``Phi`` 1 when the
goal is outside the field of view (the seed's penalty), else 0. A person whose heading is
unknown has every candidate "in view" and ``alpha = 0``.

Two optional constraints of ours (not the seed's): ``avoid_others_personal`` keeps the goal
out of other people's personal space when any admissible goal outside it exists (else out
of their intimate space if possible); ``line_of_sight`` requires no wall between the goal
and the target (the seed's scene 3-B shows why). Presets :data:`PRESET_A` (close),
:data:`PRESET_B` (in front), :data:`PRESET_C` (short path) are the seed's, with its
``w_fov = 0.4``; the weight values themselves are ours (the seed gives none).
:data:`DEFAULT` is what the skills use.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skills.navigation.costmap import (
    INFLATION_MAX,
    INFLATION_WEIGHT,
    INSCRIBED,
    SOCIAL_WEIGHT,
    LayeredCostmap,
)
from skills.navigation.grid import GridSpec
from skills.navigation.planner import (
    coarsen,
    field_in_window,
    nearest_traversable,
    polyline_length_m,
    window_around,
)
from skills.navigation.proxemics import INTIMATE_M, PERSONAL_M, PersonState, proxemic_layer

MIN_DISTANCE_M = 0.46
MAX_DISTANCE_M = 1.2
FALLBACK_MIN_DISTANCE_M = 0.70
FOV_RAD = math.radians(120.0)


@dataclass(frozen=True, slots=True)
class ApproachWeights:
    """The weights of Psi: per metre (d, c), per radian (alpha), for being out of view."""

    w_d: float
    w_alpha: float
    w_path: float
    w_fov: float
    avoid_others_personal: bool = True
    line_of_sight: bool = False
    path_cost: bool = False
    """``c`` is the path's cost on the social costmap (metres of free floor, so crossing
    someone's space counts extra) instead of its length (the seed's travelled distance)."""
    name: str = "custom"


PRESET_A = ApproachWeights(w_d=4.0, w_alpha=0.2, w_path=0.05, w_fov=0.4, name="A")
"""Seed preset A: get close (high w_d)."""
PRESET_B = ApproachWeights(w_d=0.3, w_alpha=2.0, w_path=0.02, w_fov=0.4, name="B")
"""Seed preset B: in front of the person (high w_alpha)."""
PRESET_C = ApproachWeights(w_d=0.3, w_alpha=0.2, w_path=1.0, w_fov=0.4, name="C")
"""Seed preset C: short path (high w_path)."""
DEFAULT = ApproachWeights(
    w_d=1.0,
    w_alpha=0.5,
    w_path=0.1,
    w_fov=3.0,
    line_of_sight=True,
    path_cost=True,
    name="default",
)
"""Ours: in view whenever possible (w_fov dominates), then close and in front, a wall never
between robot and person, and ``c`` the social path cost (goals reached without crossing
other people's space are preferred)."""
PRESETS = {p.name: p for p in (PRESET_A, PRESET_B, PRESET_C, DEFAULT)}


@dataclass(frozen=True, slots=True)
class ApproachGoal:
    """The chosen goal pose [m, rad] and why: its cost terms and Psi, the path to it, and
    how many candidates there were and were admissible."""

    x_m: float
    y_m: float
    theta_rad: float
    distance_m: float
    alpha_rad: float
    path_length_m: float
    path_cost_m: float
    out_of_view: bool
    psi: float
    path_m: np.ndarray
    candidates: int
    admissible: int
    min_distance_m: float
    weights: str

    def terms(self) -> dict[str, float | bool | int | str]:
        """The cost terms for a trace or a report."""
        return {
            "weights": self.weights,
            "d_m": round(self.distance_m, 3),
            "alpha_rad": round(self.alpha_rad, 3),
            "c_m": round(self.path_length_m, 3),
            "out_of_view": self.out_of_view,
            "psi": round(self.psi, 3),
            "candidates": self.candidates,
            "admissible": self.admissible,
            "min_distance_m": self.min_distance_m,
        }


@dataclass(frozen=True, slots=True)
class NoApproach:
    """No admissible goal; ``reason`` says which constraint emptied the set."""

    reason: str
    candidates: int


@dataclass(frozen=True, slots=True)
class Candidates:
    """Every candidate cell with its terms (for plots and tests); arrays of shape (N,)."""

    rows: np.ndarray
    cols: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    theta_rad: np.ndarray
    distance_m: np.ndarray
    alpha_rad: np.ndarray
    in_view: np.ndarray
    free: np.ndarray
    others_personal: np.ndarray
    others_intimate: np.ndarray
    sight: np.ndarray


def wrap(angle_rad: np.ndarray | float) -> np.ndarray:
    return (np.asarray(angle_rad) + math.pi) % (2.0 * math.pi) - math.pi


def candidates(
    spec: GridSpec,
    master: np.ndarray,
    target: PersonState,
    others: list[PersonState],
    walls: np.ndarray | None = None,
) -> Candidates:
    """The cells in the 0.46-1.2 m band around the target, with their geometric terms."""
    win = spec.window(np.array([target.x_m]), np.array([target.y_m]), MAX_DISTANCE_M)
    if win is None:
        empty = np.zeros(0)
        return Candidates(*(empty.astype(np.int64),) * 2, *(empty,) * 5,
                          *(empty.astype(bool),) * 5)  # fmt: skip
    rr, cc = np.mgrid[win[0], win[1]]
    x, y = spec.to_world(rr, cc)
    d = np.hypot(x - target.x_m, y - target.y_m)
    band = (d >= MIN_DISTANCE_M) & (d <= MAX_DISTANCE_M)
    rows, cols, x, y, d = rr[band], cc[band], x[band], y[band], d[band]
    theta = np.arctan2(target.y_m - y, target.x_m - x)
    if target.heading_rad is None:
        alpha = np.zeros(d.shape)
        in_view = np.ones(d.shape, dtype=bool)
    else:
        alpha = math.pi - np.abs(wrap(theta - target.heading_rad))
        bearing = np.arctan2(y - target.y_m, x - target.x_m)
        in_view = np.abs(wrap(bearing - target.heading_rad)) <= FOV_RAD / 2.0
    free = master[rows, cols] < INSCRIBED
    near_other = np.full(d.shape, np.inf)
    for o in others:
        near_other = np.minimum(near_other, np.hypot(x - o.x_m, y - o.y_m))
    sight = np.ones(d.shape, dtype=bool)
    if walls is not None:  # only where it can matter: free candidates
        sight[free] = _line_of_sight(spec, walls, target, x[free], y[free])
    return Candidates(rows, cols, x, y, theta, d, alpha, in_view, free,
                      near_other < PERSONAL_M, near_other < INTIMATE_M, sight)  # fmt: skip


def _line_of_sight(
    spec: GridSpec, walls: np.ndarray, target: PersonState, x: np.ndarray, y: np.ndarray
) -> np.ndarray:
    """No wall cell on the straight line from each candidate to the target."""
    n = int(math.ceil(MAX_DISTANCE_M / spec.resolution_m)) + 1  # a sample per cell
    t = np.linspace(0.0, 1.0, n)[None, :]
    px = x[:, None] + (target.x_m - x[:, None]) * t
    py = y[:, None] + (target.y_m - y[:, None]) * t
    r, c = spec.to_cell(px, py)
    ok = spec.contains(r, c)
    hit = np.zeros(r.shape, dtype=bool)
    hit[ok] = walls[r[ok], c[ok]]
    return ~hit.any(axis=1)


def _psi(w: ApproachWeights, cand: Candidates, length_m: np.ndarray) -> np.ndarray:
    return (
        w.w_d * cand.distance_m
        + w.w_alpha * cand.alpha_rad
        + w.w_path * length_m
        + w.w_fov * (~cand.in_view).astype(np.float64)
    )


@dataclass(frozen=True, slots=True)
class _Decision:
    index: int
    psi: float
    min_distance_m: float
    others_tier: int  # 0: outside others' personal space, 1: outside intimate, 2: anywhere
    admissible: int


def _decide(
    w: ApproachWeights, cand: Candidates, reachable: np.ndarray, length_m: np.ndarray
) -> _Decision | str:
    """The best admissible candidate given which are reachable and their path lengths, or
    why there is none."""
    base = cand.free & reachable
    if w.line_of_sight:
        base &= cand.sight
    if not base.any():
        if not cand.free.any():
            return "every candidate 0.46-1.2 m from the person is blocked"
        return "no free candidate 0.46-1.2 m from the person is reachable"
    tier = 2
    if w.avoid_others_personal:
        for t, outside in enumerate((~cand.others_personal, ~cand.others_intimate)):
            if (base & outside).any():
                base, tier = base & outside, t
                break
    min_d = MIN_DISTANCE_M
    if not (base & cand.in_view).any():
        min_d = FALLBACK_MIN_DISTANCE_M
        base = base & (cand.distance_m >= min_d)
        if not base.any():
            return "no admissible candidate in view, and none 0.70-1.2 m from the person"
    psi = np.where(base, _psi(w, cand, np.where(base, length_m, 0.0)), np.inf)
    i = int(np.argmin(psi))
    return _Decision(i, float(psi[i]), min_d, tier, int(base.sum()))


def choose_goal(
    costmap: LayeredCostmap,
    robot_xy_m: tuple[float, float],
    target: PersonState,
    weights: ApproachWeights = DEFAULT,
    social_weight: float = SOCIAL_WEIGHT,
    margin_m: float = 2.0,
    field_coarsening: int = 2,
) -> tuple[ApproachGoal | NoApproach, Candidates]:
    """The goal minimising Psi under the constraints, and every candidate considered.

    The distance field from the robot (its path costs ``c``) is computed on cells
    ``field_coarsening`` times the costmap's (2: 10 cm, four times fewer cells; see
    :func:`~skills.navigation.planner.coarsen`; others' proxemic cost taken at the coarse
    cells' centres, :func:`_coarse_factor`), on a window around robot and target that
    grows until the chosen goal is certain: every candidate whose path is not certified
    exact inside the window has a lower bound of Psi (from the cheapest path that could
    leave the window) above the best certified one. The goal's path runs through the
    coarse cells' centres from the robot to the exact goal.
    """
    spec = costmap.spec
    others = [p for p in costmap.people if p.id != target.id]
    # Proxemic costs (at most 252) never make a cell untraversable: the master that says what
    # is free needs no proxemic layer; the planner's factor adds others' (_coarse_factor).
    master = costmap.master(proxemic=np.zeros(spec.shape, dtype=np.uint8))
    walls = costmap.static.walls if weights.line_of_sight else None
    cand = candidates(spec, master, target, others, walls)
    n = len(cand.rows)
    if n == 0:
        return NoApproach("the person is outside the map", 0), cand
    factor, fspec = _coarse_factor(costmap, master, others, social_weight, field_coarsening)
    start = nearest_traversable(factor, fspec, *robot_xy_m)
    if start is None:
        return NoApproach("the robot is inside an obstacle on the costmap", n), cand
    crow, ccol = fspec.to_cell(cand.x_m, cand.y_m)
    # Far targets need a wider margin for the window's bound to certify anything.
    far_m = math.hypot(robot_xy_m[0] - target.x_m, robot_xy_m[1] - target.y_m)
    margin = max(1, int(round(max(margin_m, 0.5 * far_m) / fspec.resolution_m)))
    cells = np.vstack([np.stack([crow, ccol], axis=1), [start]])
    while True:
        rows, cols = window_around(fspec, cells, margin)
        field = field_in_window(factor, fspec, start, rows, cols)
        cost = field.cost_at(crow, ccol)
        bound = field.lower_bound_outside_m(crow, ccol)
        certain = field.full | (cost <= bound)
        term = cost if weights.path_cost else field.length_at(crow, ccol)
        chosen = _decide(weights, cand, np.isfinite(cost), term)
        if field.full:
            break
        # The other extreme: every uncertified candidate reachable at its lower bound. When
        # both extremes agree (same goal, same tiers), so does the truth between them.
        optimistic = np.where(certain, term, np.minimum(term, bound))
        best_opt = _decide(weights, cand, np.isfinite(cost) | ~certain, optimistic)
        if (
            isinstance(chosen, _Decision)
            and isinstance(best_opt, _Decision)
            and certain[chosen.index]
            and best_opt.index == chosen.index
            and best_opt.min_distance_m == chosen.min_distance_m
            and best_opt.others_tier == chosen.others_tier
        ):
            break
        margin *= 2
    if isinstance(chosen, str):
        return NoApproach(chosen, n), cand
    i = chosen.index
    path = field.path_to(int(crow[i]), int(ccol[i]))
    length_m = polyline_length_m(path)  # through the cells' centres: the field's length
    path[0] = robot_xy_m
    path[-1] = (cand.x_m[i], cand.y_m[i])
    goal = _goal(path, cand, chosen, length_m, float(cost[i]), weights.name)
    return goal, cand


def _coarse_factor(
    costmap: LayeredCostmap, master: np.ndarray, others: list[PersonState],
    social_weight: float, k: int,
) -> tuple[np.ndarray, GridSpec]:  # fmt: skip
    """The planner's factor on cells ``k`` times the costmap's: what the robot may cross and
    the inflation band coarsened optimistically (:func:`~skills.navigation.planner.coarsen`),
    plus the proxemic cost of ``others`` at each coarse cell's own centre. The coarse path
    runs through those centres: the cheapest of four fine cells would let it hug a person's
    1.2 m edge from just inside, where a fine cell beyond the edge costs nothing."""
    # The factor grows with the inflation cost of a traversable cell: coarsen that cost (inf
    # where the robot may not be), then turn the four times fewer cells into factors.
    band = np.where(master < INSCRIBED, costmap.inflation, np.inf)
    coarse, fspec = coarsen(band, costmap.spec, k)
    factor = 1.0 + (INFLATION_WEIGHT / INFLATION_MAX) * coarse
    if others:
        prox = proxemic_layer(fspec, others, costmap.proxemic_params)
        factor += (social_weight / INFLATION_MAX) * prox
    return factor, fspec


def _goal(
    path_m: np.ndarray, cand: Candidates, chosen: _Decision, length_m: float, cost_m: float,
    name: str,
) -> ApproachGoal:  # fmt: skip
    i = chosen.index
    return ApproachGoal(
        x_m=float(cand.x_m[i]),
        y_m=float(cand.y_m[i]),
        theta_rad=float(cand.theta_rad[i]),
        distance_m=float(cand.distance_m[i]),
        alpha_rad=float(cand.alpha_rad[i]),
        path_length_m=length_m,
        path_cost_m=cost_m,
        out_of_view=not bool(cand.in_view[i]),
        psi=chosen.psi,
        path_m=path_m,
        candidates=len(cand.rows),
        admissible=chosen.admissible,
        min_distance_m=chosen.min_distance_m,
        weights=name,
    )
