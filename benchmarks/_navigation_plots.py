"""Top views of seed 001's scenes for docs/navigation.md.

``python -m benchmarks._navigation_plots docs/`` writes ``navigation_scene*.png``: per scene
the map, the proxemic layer of everyone but the target, the candidates (admissible ones
darker), and for presets A, B, C (and the default) the chosen goal with its heading and the
planned path.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from sim_adapters.sim.scenario import SCENARIO_DIR, load_scenario
from skills.navigation.approach import (
    DEFAULT,
    PRESET_A,
    PRESET_B,
    PRESET_C,
    ApproachGoal,
    choose_goal,
)
from skills.navigation.costmap import INSCRIBED, LayeredCostmap
from skills.navigation.proxemics import PersonState

ROOT = Path(__file__).resolve().parents[1]
SCENES = {
    "approach_scene1": "Scene 1: target behind a table",
    "approach_scene2": "Scene 2: behind an L-shaped table",
    "approach_scene3": "Scene 3: facing the wall, next room beyond",
    "approach_scene4a": "Scene 4: two people talking (start 1)",
    "approach_scene4b": "Scene 4: two people talking (start 2)",
}
COLOURS = {"A": "#d62728", "B": "#1f77b4", "C": "#2ca02c", "default": "#9467bd"}


def plot_scene(name: str, title: str, out: Path) -> list[str]:
    sc = load_scenario(SCENARIO_DIR / f"{name}.yaml")
    places = sc.semantic_map()
    cm = LayeredCostmap.from_map(places)
    people = [PersonState(i + 1, *p.start) for i, p in enumerate(sc.people) if p.start]
    cm.update(people=people)
    target, start = people[0], (sc.robot.start[0], sc.robot.start[1])
    fig = Figure(figsize=(7.0, 5.4), dpi=110, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    x0, y0, x1, y1 = cm.spec.bounds_m
    static = np.where(cm.static.cost >= INSCRIBED, 1.0, np.nan)
    ax.imshow(static, origin="lower", extent=(x0, x1, y0, y1), cmap="Greys", vmin=0, vmax=1.3)
    prox = cm.proxemic(exclude_ids=(target.id,)).astype(float)
    ax.imshow(np.where(prox > 0, prox, np.nan), origin="lower", extent=(x0, x1, y0, y1),
              cmap="Oranges", alpha=0.55, vmin=0, vmax=252)  # fmt: skip
    lines = []
    cand = None
    for w in (PRESET_A, PRESET_B, PRESET_C, DEFAULT):
        goal, c = choose_goal(cm, start, target, w)
        cand = cand or c
        colour = COLOURS[w.name]
        if not isinstance(goal, ApproachGoal):
            lines.append(f"| {w.name} | none: {goal.reason} |")
            continue
        ax.plot(goal.path_m[:, 0], goal.path_m[:, 1], color=colour, linewidth=1.4,
                label=f"{w.name}: d {goal.distance_m:.2f} m, c {goal.path_length_m:.1f} m"
                + (", out of view" if goal.out_of_view else ""))  # fmt: skip
        ax.quiver(goal.x_m, goal.y_m, np.cos(goal.theta_rad), np.sin(goal.theta_rad),
                  color=colour, scale=18, width=0.006, zorder=6)  # fmt: skip
        ax.plot(goal.x_m, goal.y_m, "o", color=colour, markersize=5, zorder=6)
        room = places.room_at(goal.x_m, goal.y_m)
        lines.append(
            f"| {w.name} | ({goal.x_m:.2f}, {goal.y_m:.2f}) in {room.name if room else '?'} | "
            f"{goal.distance_m:.2f} | {goal.alpha_rad:.2f} | {goal.path_length_m:.1f} | "
            f"{'out' if goal.out_of_view else 'in'} | {goal.psi:.2f} |"
        )
    assert cand is not None
    ok = cand.free
    ax.scatter(cand.x_m[~ok], cand.y_m[~ok], s=1, color="#cccccc", zorder=2)
    ax.scatter(cand.x_m[ok], cand.y_m[ok], s=1, color="#7fbf7f", zorder=2,
               label="candidates (free)")  # fmt: skip
    for p in people:
        ax.plot(p.x_m, p.y_m, "o", color="black" if p is target else "#555555", markersize=7)
        if p.heading_rad is not None:
            ax.quiver(p.x_m, p.y_m, np.cos(p.heading_rad), np.sin(p.heading_rad),
                      color="black", scale=14, width=0.007)  # fmt: skip
    ax.plot(*start, "s", color="black", markersize=7, label="robot start")
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="lower right", framealpha=0.85)
    fig.savefig(out)
    return lines


def main(argv: list[str]) -> int:
    out_dir = Path(argv[0]) if argv else ROOT / "docs"
    for name, title in SCENES.items():
        lines = plot_scene(name, title, out_dir / f"navigation_{name}.png")
        print(f"### {title}\n")
        print("| preset | goal | d [m] | alpha [rad] | c [m] | view | Psi |")
        print("|---|---|---|---|---|---|---|")
        print("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
