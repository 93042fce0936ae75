"""Navigation algorithms: layered social costmap, planner, approach goal, path checks.

Plain typed numpy modules (no py_trees, no robot I/O); the skills in :mod:`skills.navigate`,
:mod:`skills.approach` and :mod:`skills.gaze` wrap them. One concept per module:

- :mod:`~skills.navigation.grid`: the grid over the map frame and rasterisation;
- :mod:`~skills.navigation.costmap`: static, obstacle, inflation and master layers;
- :mod:`~skills.navigation.proxemics`: the proxemic Gaussian per person;
- :mod:`~skills.navigation.planner`: distance field and least-cost paths;
- :mod:`~skills.navigation.approach`: seed 001's approach goal (Psi under constraints);
- :mod:`~skills.navigation.path_checks`: time spent in other people's space along a path.
"""

from __future__ import annotations

from typing import Any

_SKILLS = {"NavigateTo": "skills.navigate"}


def __getattr__(name: str) -> Any:
    """``from skills.navigation import NavigateTo`` still works: the skill itself lives in
    :mod:`skills.navigate` (imported only when asked for, so the algorithms stay free of
    py_trees)."""
    if name in _SKILLS:
        import importlib

        return getattr(importlib.import_module(_SKILLS[name]), name)
    raise AttributeError(f"module 'skills.navigation' has no attribute {name!r}")
