"""Running the people skills in the embedded simulator on the shipped apartment (or a
variant of it derived in the test): the skills see only the robot's camera."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import py_trees
from py_trees.common import Status

from athome.testing.scenarios import edit_people, load, write_scenario
from executive.adapter import AdapterOptions, AdapterSession
from executive.events import ListSink
from executive.scoring import ScoreSheet
from executive.task import TaskContext
from sim_adapters.sim.adapter import create_session
from sim_adapters.sim.scenario import SCENARIO_DIR
from world_model import WorldModel


@dataclass
class PeopleSim:
    session: AdapterSession
    ctx: TaskContext
    world: WorldModel
    sink: ListSink

    def now(self) -> float:
        return self.ctx.now_s()

    def run(self, behaviour: py_trees.behaviour.Behaviour, max_s: float,
            dt_s: float = 0.1) -> Status:  # fmt: skip
        behaviour.setup()
        end = self.now() + max_s
        while self.now() < end:
            behaviour.tick_once()
            if behaviour.status in (Status.SUCCESS, Status.FAILURE):
                return behaviour.status
            self.session.robot.clock.sleep_until(self.now() + dt_s)
        return behaviour.status

    def truth_xy(self, person_id: str) -> tuple[float, float]:
        """Where the simulator has person ``person_id`` (the test's ground truth)."""
        p = next(p for p in self.session.world.people if p.id == person_id)  # type: ignore[attr-defined]
        return p.x_m, p.y_m

    def events(self, what: str) -> list[dict[str, Any]]:
        return [e.data for e in self.sink.events
                if e.kind == "perception" and e.data.get("what") == what]  # fmt: skip


def people_sim(scenario: str | Path = "apartment", seed: int = 1) -> PeopleSim:
    path = scenario if isinstance(scenario, Path) else SCENARIO_DIR / f"{scenario}.yaml"
    sheet = ScoreSheet(task="people", rules="2026", time_limit_s=600.0, items=())
    session = create_session(
        AdapterOptions(task="people", rules="2026", score_sheet=sheet, scenario=path,
                       default_scenario="apartment", seed=seed)
    )  # fmt: skip
    world = WorldModel.create(session.semantic_map())
    sink = ListSink()
    ctx = TaskContext("people", "2026")
    ctx.bind(session.robot, world, sink)
    return PeopleSim(session, ctx, world, sink)


def apartment_variant(
    tmp_path: Path,
    name: str,
    edit: Callable[[dict[str, Any]], dict[str, Any] | None],
    extra: list[dict[str, Any]] = (),  # type: ignore[assignment]
) -> Path:
    """The shipped apartment with each person edited (None drops them) and ``extra`` people
    added, written to ``tmp_path``."""
    base = load("apartment")
    keep = edit_people(base, edit, name=name)
    if extra:
        from athome.testing.scenarios import derive, scenario_data

        people = scenario_data(keep)["people"] + list(extra)
        keep = derive(keep, {"people": people}, name=name)
    return write_scenario(keep, tmp_path / f"{name}.yaml")
