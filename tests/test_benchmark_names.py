"""Every figure an issue names can be run alone with ``python -m benchmarks --only NAME``."""

from __future__ import annotations

import pytest

from benchmarks import perception_flat, perception_orientation
from benchmarks.__main__ import collect
from benchmarks.common import Figure, figures_by_name

ISSUE_FIGURES = (
    # issue 8 (people perception)
    "perception_posture_accuracy", "perception_orientation_4way_accuracy",
    "perception_orientation_mae_deg", "perception_position_error_m",
    "perception_colour_accuracy", "perception_flat_filter_precision",
    "perception_flat_filter_recall", "people_tracking_idf1", "people_reid_rank1",
    "perception_frame_ms", "people_tracker_update_ms",
    # issue 11 (laser people detection)
    "laser_f1_leg_gdif", "laser_f1_leg_arras", "laser_f1_leg_cnn", "laser_f1_person_tracked",
    "laser_walking_aid_accuracy", "laser_gdif_ms_per_scan",
    # issue 9 (social navigation) and issue 7 (simulator realism)
    "approach_success_rate", "approach_personal_time_ratio", "approach_plan_ms",
    "sim_realtime_factor_sensors", "camera_frame", "laser_scan", "sim_realism",
)  # fmt: skip


def test_every_issue_figure_is_a_benchmark_name() -> None:
    missing = [n for n in ISSUE_FIGURES if n not in collect()]
    assert not missing, f"not runnable with --only: {missing}"


@pytest.mark.parametrize("module", [perception_flat, perception_orientation])
def test_each_figure_of_a_shared_measurement_is_a_benchmark(module: object) -> None:
    assert tuple(module.BENCHMARKS) == module.FIGURE_NAMES  # type: ignore[attr-defined]


def test_a_shared_measurement_runs_once_and_each_name_gets_its_figure() -> None:
    calls: list[int] = []
    names = ("a_figure", "b_figure")

    def fake_run(repeats: int) -> list[Figure]:
        calls.append(repeats)
        return [Figure(n, float(i), ">= 0", True, "fraction") for i, n in enumerate(names)]

    runners = figures_by_name(fake_run, names)
    got = [runners[n](1) for n in reversed(names)]
    assert [f.name for f in got] == list(reversed(names))
    assert [f.value for f in got] == [1.0, 0.0]
    assert calls == [1]
