"""athome's public testing API: run a task on a scenario and seed, query and assert.

::

    from athome.testing import run_trial, said, heard, event

    def test_inspection():
        trial = run_trial("inspection", "apartment_inspection", seed=1)
        trial.assert_succeeded()
        trial.assert_in_order(event("door", door="entrance", open=True), said("my name is"),
                              heard("continue"))
        trial.assert_never_entered("kitchen")

The pytest plugin (:mod:`athome.pytest_plugin`, registered through ``pytest11``) adds the
``athome_trial`` fixture, seed sweeps (``--athome-seeds``) and golden traces. See
``docs/testing.md``.
"""

from athome.testing.assertions import (
    Expect,
    Occurrence,
    TrialAssertionError,
    event,
    heard,
    reached,
    said,
    scored,
    status,
    step,
)
from athome.testing.golden import (
    LOCATION_FIELDS,
    WALL_CLOCK_FIELDS,
    Divergence,
    first_divergence,
    save_golden,
)
from athome.testing.scenarios import (
    Scenario,
    ScenarioError,
    derive,
    door_stays_closed,
    load,
    never_answers,
    never_speaks,
    scenario_data,
    without_person,
    write_scenario,
)
from athome.testing.seeds import seed_sweep, seeds
from athome.testing.trial import Line, NodeStatus, Trial, rerun_command, run_trial

__all__ = [
    "LOCATION_FIELDS",
    "WALL_CLOCK_FIELDS",
    "Divergence",
    "Expect",
    "Line",
    "NodeStatus",
    "Occurrence",
    "Scenario",
    "ScenarioError",
    "Trial",
    "TrialAssertionError",
    "derive",
    "door_stays_closed",
    "event",
    "first_divergence",
    "heard",
    "load",
    "never_answers",
    "never_speaks",
    "reached",
    "rerun_command",
    "run_trial",
    "said",
    "save_golden",
    "scenario_data",
    "scored",
    "seed_sweep",
    "seeds",
    "status",
    "step",
    "without_person",
    "write_scenario",
]
