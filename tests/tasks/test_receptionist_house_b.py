"""The Receptionist on house_b, a second house unlike the apartment it was built on."""

from __future__ import annotations

from athome.testing import run_trial


def test_2024_on_house_b_finishes_without_crashing_and_scores() -> None:
    t = run_trial("receptionist", "house_b", seed=1, rules="2024")
    if t.outcome not in ("SUCCESS", "FAILURE"):  # a crash or an error is not a finished trial
        raise t.fail(f"the trial did not finish: {t.outcome}")
    t.assert_score(at_least=1)
    t.assert_scored("offer_seat")  # at least one guest was offered a seat in the new layout
    t.assert_scored("look_nav_direction", times=2)  # the head follows the planned path
    # the sofa is 4 m from the living-room spot: the robot moves closer to introduce
    t.assert_scored("introduce", times=2)
