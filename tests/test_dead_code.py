"""Dead code found reading the foundation (issue 6) stays removed."""

from __future__ import annotations

import importlib

import pytest


@pytest.mark.parametrize(
    ("module", "name"),
    [
        ("executive.registry", "adapter_names"),
        ("sim_adapters.sim.body", "_NO_TUBES"),
        ("sim_adapters.sim.world", "NOT_SIMULATED"),
    ],
)
def test_removed_names_stay_removed(module: str, name: str) -> None:
    assert not hasattr(importlib.import_module(module), name)


def test_pose_has_no_unused_array_view() -> None:
    from world_model.geometry import Pose2D

    assert not hasattr(Pose2D(0.0, 0.0), "as_array")


def test_sim_session_keeps_no_closed_flag() -> None:
    from sim_adapters.sim.adapter import SimSession

    assert "_closed" not in SimSession.__init__.__code__.co_names
