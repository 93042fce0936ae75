"""Social-force walking: the model's terms, and people passing each other in the world."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

from sim_adapters.sim.social_force import (
    Agent,
    SocialForceParams,
    agent_force,
    step_velocity,
    wall_force,
)
from sim_adapters.sim.world import SimWorld

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "sim_world"))
from sim_world_helpers import person, run_until, scenario  # noqa: E402

P = SocialForceParams()


# --------------------------------------------------------------------------- the model's terms


def test_repulsion_decays_with_distance_and_vanishes_beyond_range() -> None:
    def push(d: float) -> float:
        fx, fy = agent_force(0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.25, [Agent(d, 0.0, 0, 0, 0.25)], P)
        return math.hypot(fx, fy)

    assert push(0.5) > push(1.0) > push(2.0) > 0.0
    assert push(0.5) == pytest.approx(P.agent_a_mps2 * math.hypot(1.0, P.keep_right), rel=1e-6)
    assert push(P.range_m + 0.1) == 0.0


def test_agents_behind_count_less_than_agents_ahead() -> None:
    ahead = agent_force(0, 0, 0, 0, 1, 0, 0.25, [Agent(1.0, 0, 0, 0, 0.25)], P)
    behind = agent_force(0, 0, 0, 0, 1, 0, 0.25, [Agent(-1.0, 0, 0, 0, 0.25)], P)
    assert ahead[0] < 0 < behind[0], "pushed away from each"
    assert abs(behind[0]) == pytest.approx(P.anisotropy * abs(ahead[0]))


def test_someone_straight_ahead_is_passed_on_the_right() -> None:
    # Walking +x: the right is -y.
    fx, fy = agent_force(0, 0, 1.0, 0, 1, 0, 0.25, [Agent(1.5, 0, -1.0, 0, 0.25)], P)
    assert fx < 0 and fy < 0


def test_closing_agents_push_harder_than_still_ones() -> None:
    still = agent_force(0, 0, 0, 0, 1, 0, 0.25, [Agent(1.5, 0, 0, 0, 0.25)], P)
    closing = agent_force(0, 0, 1.0, 0, 1, 0, 0.25, [Agent(1.5, 0, -1.0, 0, 0.25)], P)
    assert math.hypot(*closing) > 2.0 * math.hypot(*still)


def test_walls_push_away_within_a_few_centimetres() -> None:
    near = wall_force(0.30, 0.0, 1.0, 0.25, P)
    far = wall_force(0.60, 0.0, 1.0, 0.25, P)
    assert near[0] == 0.0 and near[1] > 1.0
    assert far[1] < 0.05


def test_velocity_relaxes_to_the_desired_one_and_is_capped() -> None:
    vx, vy = 0.0, 0.0
    for _ in range(int(P.relaxation_s / 0.01)):
        vx, vy = step_velocity(vx, vy, 1.0, 0.0, 0.0, 0.0, 0.01, 1.3, P)
    assert vx == pytest.approx(1.0 - math.exp(-1.0), abs=0.01)
    vx, vy = step_velocity(0.0, 0.0, 1.0, 0.0, 100.0, 0.0, 0.1, 1.3, P)
    assert math.hypot(vx, vy) == pytest.approx(1.3)


def test_bad_parameters_are_refused() -> None:
    with pytest.raises(ValueError, match="relaxation_s"):
        SocialForceParams(relaxation_s=0.0)


# --------------------------------------------------------------------------- in the world

ROBOT_AWAY = {"start": [1.55, 1.4, -1.570796]}


def two_walkers(a: list[float], b: list[float], speed: float = 1.0, seed: int = 0) -> SimWorld:
    people = [
        person("ann", "Ann", [*a, 0.0], [{"do": "go_to", "target": b, "speed_mps": speed}]),
        person("bob", "Bob", [*b, math.pi], [{"do": "go_to", "target": a, "speed_mps": speed}]),
    ]
    return SimWorld(scenario({"people": people, "robot": ROBOT_AWAY}), seed=seed)


def closest_approach(world: SimWorld, timeout_s: float) -> tuple[float, bool]:
    ann, bob = world.person("ann"), world.person("bob")
    closest = math.inf
    end = world.t_s + timeout_s
    while world.t_s < end and not (ann.finished and bob.finished):
        world.step()
        closest = min(closest, math.hypot(ann.x_m - bob.x_m, ann.y_m - bob.y_m))
    return closest, ann.finished and bob.finished


@pytest.mark.parametrize("speed", [0.6, 1.0, 1.4])
def test_two_people_walking_head_on_pass_each_other(speed: float) -> None:
    # Outside, south of the apartment: open ground.
    world = two_walkers([3.0, -1.5], [9.0, -1.5], speed)
    closest, done = closest_approach(world, 30.0)
    assert done, "both reach their goals"
    assert closest > 0.45
    for pid, goal in (("ann", (9.0, -1.5)), ("bob", (3.0, -1.5))):
        p = world.person(pid)
        assert math.hypot(p.x_m - goal[0], p.y_m - goal[1]) < 0.06
    # Passing costs a little time, not much: 6 m at the walking speed plus a detour.
    assert world.t_s < 6.0 / speed + 3.0


def test_a_walker_steps_around_someone_standing_in_the_way() -> None:
    people = [
        person("ann", "Ann", [3.0, -1.5, 0.0], [{"do": "go_to", "target": [9.0, -1.5]}]),
        person("bob", "Bob", [6.0, -1.5, math.pi], [{"do": "wait", "duration_s": 60}]),
    ]
    world = SimWorld(scenario({"people": people, "robot": ROBOT_AWAY}), seed=0)
    ann, bob = world.person("ann"), world.person("bob")
    closest = math.inf
    while not ann.finished and world.t_s < 20.0:
        world.step()
        closest = min(closest, math.hypot(ann.x_m - bob.x_m, ann.y_m - bob.y_m))
    assert ann.finished
    assert closest > 0.5
    assert (bob.x_m, bob.y_m) == (6.0, -1.5), "the standing person is not pushed"


def test_someone_standing_in_a_doorway_does_not_stop_a_walker_for_ever() -> None:
    # Bob stands in the hallway - living room doorway (x = 3, y 1.3..2.2); there is no way
    # around him, so after a while Ann squeezes past.
    people = [
        person("ann", "Ann", [1.5, 1.75, 0.0], [{"do": "go_to", "target": [4.2, 1.6]}]),
        person("bob", "Bob", [3.0, 1.75, 0.0], [{"do": "wait", "duration_s": 600}]),
    ]
    world = SimWorld(scenario({"people": people, "robot": {"start": [1.55, 0.6, 0.0]}}), seed=0)
    ann = world.person("ann")
    assert run_until(world, lambda: ann.finished, 30.0)
    assert math.hypot(ann.x_m - 4.2, ann.y_m - 1.6) < 0.06


def test_social_walking_is_deterministic() -> None:
    runs = []
    for _ in range(2):
        world = two_walkers([3.0, -1.5], [9.0, -1.45])
        track = []
        for _ in range(160):
            world.step()
            track.append((world.person("ann").x_m, world.person("ann").y_m))
        runs.append(track)
    assert runs[0] == runs[1]
