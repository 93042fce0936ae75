"""The ``sim`` adapter: an embedded, deterministic 2D home simulator.

Registered as the ``athome.adapters`` entry point ``sim``. :func:`create_session` resolves and
loads the scenario, builds the world with the trial's seed, and a referee that scores the
task's score sheet from ground truth.
"""

from __future__ import annotations

from typing import Any

from executive.adapter import AdapterError, AdapterOptions, ScenarioError, TrialOverrides
from executive.events import EventSink
from sim_adapters.sim.faults import FaultInjector, draw_plan, edit_scenario, guests
from sim_adapters.sim.randomise import randomise_scenario, randomises
from sim_adapters.sim.referee import SimReferee
from sim_adapters.sim.robot import SimRobot
from sim_adapters.sim.scenario.loader import load_scenario, resolve_scenario
from sim_adapters.sim.scenario.schema import Scenario
from sim_adapters.sim.world import SimWorld, WorldConfig
from world_model.places import SemanticMap


class SimSession:
    """One trial in the simulator: the robot port, the referee and the world behind them."""

    def __init__(
        self,
        scenario: Scenario,
        options: AdapterOptions,
        *,
        source: str = "",
        config: WorldConfig | None = None,
    ) -> None:
        self.draw: dict[str, Any] | None = None
        """What :mod:`sim_adapters.sim.randomise` drew for this trial (None: as written)."""
        if options.vocabulary is not None and not options.as_written and randomises(scenario):
            scenario, self.draw = randomise_scenario(scenario, options.seed, options.vocabulary)
        self.scenario = scenario
        self.source = source
        self.fault_plan = (
            draw_plan(options.faults, options.seed, len(guests(scenario)))
            if options.faults
            else None
        )
        # Faults build the world from an edited scenario; the prior map stays the original's.
        world_scenario = (
            scenario if self.fault_plan is None else edit_scenario(scenario, self.fault_plan)
        )
        self.world = SimWorld(world_scenario, options.seed, config=config)
        self.referee = SimReferee(options.score_sheet, scenario.semantic_map())
        self.world.referee = self.referee
        self.robot = SimRobot(self.world)
        self.faults: FaultInjector | None = None
        if self.fault_plan is not None:
            self.faults = FaultInjector(self.world, self.fault_plan)
            self.faults.wrap(self.robot)

    def semantic_map(self) -> SemanticMap:
        """A fresh copy of the arena as prior knowledge (the robot may add learned places)."""
        return self.scenario.semantic_map()

    def attach(self, sink: EventSink) -> None:
        self.world.attach(sink)
        self.referee.attach(sink)

    def describe(self) -> dict[str, Any]:
        out = self.world.describe()
        out["scenario_file"] = self.source
        if self.fault_plan is not None:
            out["faults"] = self.fault_plan.describe()
        if self.scenario.trial is not None:
            out["trial"] = self.scenario.trial.model_dump(exclude_none=True)
        if self.draw is not None:
            out["randomised"] = self.draw
        return out

    def trial_overrides(self) -> TrialOverrides:
        """The scenario's ``trial.rules`` and ``trial.time_limit_s`` (see executive.adapter)."""
        trial = self.scenario.trial
        if trial is None:
            return TrialOverrides(source=self.source)
        return TrialOverrides(trial.rules, trial.time_limit_s, self.source)

    def task_params(self) -> dict[str, Any]:
        """The scenario's ``trial.params`` (the runner validates them with the task's model)."""
        return {} if self.scenario.trial is None else dict(self.scenario.trial.params)

    def close(self) -> None:
        """Nothing to release: the simulated world holds no files, threads or devices."""


def create_session(options: AdapterOptions) -> SimSession:
    """Build a simulator session (ScenarioError for a bad scenario, JudgeError for a bad sheet)."""
    if options.seed < 0:
        raise AdapterError(f"sim: seed must be >= 0, got {options.seed}")
    name = options.scenario if options.scenario is not None else options.default_scenario
    path = resolve_scenario(str(name))
    scenario = load_scenario(path)
    try:
        return SimSession(scenario, options, source=str(path), config=TRIAL_CONFIG)
    except ScenarioError as exc:  # e.g. a grid too large: name the file like the loader does
        raise ScenarioError(f"{path}: {exc}") from None


TRIAL_CONFIG = WorldConfig(lazy_sensor_idle_s=1.0)
"""Trials run lazy sensors: the laser and the camera only work while a skill reads them."""
