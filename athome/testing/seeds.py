"""Seed sweeps: ``"1-20"``, ``"1,3,7-9"`` -> lists of seeds, and a parametrising helper.

The pytest plugin parametrises every test taking the ``athome_seed`` argument over
``--athome-seeds SPEC`` (or the test's ``@pytest.mark.athome_seeds(SPEC)``, else seed 1).
Without the plugin's fixture, :func:`seed_sweep` does the same for a ``seed`` argument.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

MAX_SEEDS = 10_000
"""A sweep over more seeds than this is refused (a typo such as ``1-100000``)."""


def seeds(spec: str | int | Iterable[int]) -> list[int]:
    """The seeds of ``spec``: ``"1-20"`` (both ends included), ``"1,3,7-9"``, an int or an
    iterable of ints. Seeds are >= 0, each once, in the order given; ValueError otherwise."""
    if isinstance(spec, int) and not isinstance(spec, bool):
        items: list[int] = [spec]
    elif isinstance(spec, str):
        items = []
        for part in spec.replace(" ", "").split(","):
            lo, dash, hi = part.partition("-")
            try:
                if not dash:
                    items.append(int(lo))
                    continue
                a, b = int(lo), int(hi)
            except ValueError:
                raise ValueError(f"seeds {spec!r}: {part!r} is not N or N-M") from None
            if b < a:
                raise ValueError(f"seeds {spec!r}: {part!r} runs backwards")
            if b - a >= MAX_SEEDS:
                raise ValueError(f"seeds {spec!r}: more than {MAX_SEEDS} seeds")
            items.extend(range(a, b + 1))
    else:
        items = [int(s) for s in spec]
    if not items:
        raise ValueError(f"seeds {spec!r}: no seeds")
    bad = [s for s in items if s < 0]
    if bad:
        raise ValueError(f"seeds {spec!r}: seeds must be >= 0, got {bad[0]}")
    if len(items) > MAX_SEEDS:
        raise ValueError(f"seeds {spec!r}: more than {MAX_SEEDS} seeds")
    return list(dict.fromkeys(items))


def seed_ids(values: Iterable[int]) -> list[str]:
    """Test ids for seeds: ``seed7``."""
    return [f"seed{s}" for s in values]


def seed_sweep(spec: str | int | Iterable[int], argname: str = "seed") -> Any:
    """``@seed_sweep("1-20")``: ``pytest.mark.parametrize`` over the seeds of ``spec``."""
    import pytest

    values = seeds(spec)
    return pytest.mark.parametrize(argname, values, ids=seed_ids(values))
