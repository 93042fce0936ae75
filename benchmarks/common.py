"""Shared helpers for the benchmarks: building a simulated Inspection trial."""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, TypeVar

from executive.adapter import AdapterOptions, AdapterSession
from executive.task import TaskDefinition
from sim_adapters.sim.adapter import create_session
from tasks.inspection import TASK

T = TypeVar("T")


@dataclass
class Figure:
    """One benchmark figure: ``value`` is a ratio against ``baseline`` measured in the same run."""

    name: str
    value: float
    goal: str
    ok: bool
    unit: str
    detail: dict[str, Any] = field(default_factory=dict)

    def as_json(self) -> dict[str, Any]:
        return {"value": round(self.value, 3), "goal": self.goal, "ok": self.ok,
                "unit": self.unit, **self.detail}  # fmt: skip


def inspection_session(seed: int, task: TaskDefinition = TASK) -> AdapterSession:
    rules = task.default_rules
    return create_session(
        AdapterOptions(
            task=task.name, rules=rules, score_sheet=task.score_sheet(rules),
            scenario=None, default_scenario=task.default_scenario, seed=seed,
        )
    )  # fmt: skip


def middle(values: Sequence[T], key: Callable[[T], float] | None = None) -> T:
    """The middle value of ``values`` once sorted (by ``key`` if given; the upper one of the
    two for an even count, so it is always a measured sample). Every benchmark's "median"."""
    return sorted(values, key=key)[len(values) // 2]  # type: ignore[type-var]


def median_of(repeats: int, measure: Callable[[int], float]) -> tuple[float, list[float]]:
    """Run ``measure(i)`` ``repeats`` times; the :func:`middle` sample and all samples."""
    samples = [measure(i) for i in range(repeats)]
    return middle(samples), samples


def figures_by_name(
    run: Callable[[int], list[Figure]], names: tuple[str, ...]
) -> dict[str, Callable[[int], Figure]]:
    """``BENCHMARKS`` entries for a ``run`` that measures several figures at once: one runner
    per figure name (so ``--only`` takes each), all sharing one measurement per process."""

    @functools.cache
    def measured(repeats: int) -> tuple[Figure, ...]:
        return tuple(run(repeats))

    def one(name: str) -> Callable[[int], Figure]:
        def runner(repeats: int) -> Figure:
            return next(f for f in measured(repeats) if f.name == name)

        return runner

    return {n: one(n) for n in names}
