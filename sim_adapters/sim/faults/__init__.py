"""Fault injection for trials (``athome run/eval --faults LIST``).

A fault enters through the simulator and the adapter only: the task and the skills get what
a real robot's sensors and middleware would give under that fault and never learn that a
fault is on. Each trial's faults are drawn from its seed (:mod:`.plan`), so a faulty trial
reruns alone. :mod:`.scenario_edits` changes the scenario the world is built from (the
robot's prior map stays the original), :mod:`.injector` acts during the trial and
:mod:`.sensors` spoils sensor readings. docs/simulator.md lists every fault and its
parameters.
"""

from sim_adapters.sim.faults.injector import FaultInjector
from sim_adapters.sim.faults.plan import FaultPlan, draw_plan
from sim_adapters.sim.faults.scenario_edits import edit_scenario, guests

__all__ = ["FaultInjector", "FaultPlan", "draw_plan", "edit_scenario", "guests"]
