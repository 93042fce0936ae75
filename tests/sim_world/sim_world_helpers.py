"""Helpers for the simulator tests: scenarios built from the shipped apartment, waiting loops."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from executive.port import ActionHandle
from sim_adapters.sim.scenario.loader import SCENARIO_DIR, load_scenario, parse_scenario
from sim_adapters.sim.scenario.schema import Scenario
from sim_adapters.sim.world import SimWorld

ROOT = Path(__file__).resolve().parents[2]


def scenario(overrides: dict[str, Any] | None = None, base: str = "apartment") -> Scenario:
    """A shipped scenario with ``overrides`` deep-merged onto it (lists replace)."""
    if overrides is None:
        return load_scenario(SCENARIO_DIR / f"{base}.yaml")
    text = yaml.safe_dump({"extends": base, **overrides}, sort_keys=False)
    return parse_scenario(text, str(SCENARIO_DIR / "_test_override.yaml"))


def person(
    pid: str, name: str, start: list[float] | None, script: list[dict], **extra: Any
) -> dict:
    """A person entry with plausible looks."""
    out: dict[str, Any] = {
        "id": pid,
        "name": name,
        "role": "passive",
        "clothing": {
            "upper": {"colour": "red", "type": "t-shirt"},
            "lower": {"colour": "blue", "type": "jeans"},
            "shoes_colour": "white",
        },
        "height_m": 1.7,
        "age_range": [20, 30],
        "hair_colour": "brown",
        "start": start,
        "script": script,
    }
    out.update(extra)
    return out


def run_until(world: SimWorld, done: Callable[[], bool], timeout_s: float) -> bool:
    """Step the world until ``done()`` or ``timeout_s`` of simulated time passed."""
    end = world.t_s + timeout_s
    while world.t_s < end - 1e-9:
        if done():
            return True
        world.step()
    return done()


def wait(world: SimWorld, handle: ActionHandle[Any], timeout_s: float) -> ActionHandle[Any]:
    assert run_until(world, lambda: handle.status.done, timeout_s), f"{handle} still active"
    return handle
