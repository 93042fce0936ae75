"""Per-trial randomisation: the seed draws people, seats, arrivals, lighting and noise."""

from __future__ import annotations

import pytest

from executive.adapter import adapter_options
from executive.registry import load_task
from sim_adapters.sim.adapter import create_session
from sim_adapters.sim.randomise import CLOTHING_COLOURS, randomise_scenario, randomises
from sim_adapters.sim.scenario import load_scenario, parse_scenario, resolve_scenario
from tasks.receptionist import trial_vocabulary

SMALL = """
name: small_flat
arena:
  walls:
    - {from: [0, 0], to: [6, 0]}
    - {from: [6, 0], to: [6, 5]}
    - {from: [6, 5], to: [0, 5]}
    - {from: [0, 5], to: [0, 0]}
  rooms:
    - name: outside
      polygon: [[-3, -3], [9, -3], [9, 8], [-3, 8], [-3, -3],
                [0, 0], [0, 5], [6, 5], [6, 0], [0, 0]]
    - {name: living_room, polygon: [[0, 0], [6, 0], [6, 5], [0, 5]]}
  doors:
    - {name: entrance, from: [0.5, 0], to: [1.5, 0], rooms: [living_room, outside]}
  furniture:
    - name: sofa
      kind: sofa
      room: living_room
      footprint: {centre: [3.0, 4.5], size: [2.0, 0.8]}
      height_m: 0.85
      seats:
        - {id: sofa_a, at: [2.4, 4.4], facing_rad: -1.570796}
        - {id: sofa_b, at: [3.0, 4.4], facing_rad: -1.570796}
        - {id: sofa_c, at: [3.6, 4.4], facing_rad: -1.570796}
    - name: chair
      kind: chair
      room: living_room
      footprint: {centre: [5.3, 2.5], size: [0.5, 0.5]}
      height_m: 0.9
      seats: [{id: chair, at: [5.3, 2.5], facing_rad: 3.141593}]
  locations:
    - {name: entrance, pose: [1.0, -1.2, 1.570796]}
    - {name: hallway, pose: [1.0, 1.0, -1.570796]}
    - {name: living_room, pose: [3.0, 2.0, 1.570796]}
robot:
  start: [1.0, 1.0, -1.570796]
people:
  - id: host
    name: Charlie
    role: host
    drink: milk
    interest: football
    clothing: {upper: {colour: navy, type: sweater}, lower: {colour: grey, type: trousers},
               shoes_colour: brown}
    height_m: 1.78
    age_range: [40, 50]
    hair_colour: grey
    start: [3.0, 3.9, -1.570796]
    answers: {name: "I am Charlie, the host"}
    script:
      - {do: sit, seat: sofa_b}
  - id: guest_1
    name: Angel
    role: guest
    drink: cola
    clothing: {upper: {colour: red, type: t-shirt}, lower: {colour: blue, type: jeans},
               shoes_colour: white}
    height_m: 1.65
    age_range: [20, 30]
    hair_colour: black
    start: null
    script:
      - {do: arrive, at: entrance, t_s: 20}
      - {do: say, text: "Hello, Angel here"}
      - {do: wait_for_robot, near: me, within_m: 1.5}
      - {do: follow_robot, until: living_room}
      - {do: sit}
  - id: guest_2
    name: Robin
    role: guest
    drink: water
    clothing: {upper: {colour: red, type: jacket}, lower: {colour: black, type: trousers},
               shoes_colour: black}
    height_m: 1.85
    age_range: [30, 40]
    hair_colour: blond
    start: null
    script:
      - {do: arrive, at: entrance, t_s: 60}
      - {do: wait_for_robot, near: me, within_m: 1.5}
      - {do: follow_robot, until: living_room}
      - {do: sit}
"""

VOCAB = trial_vocabulary("2025")


@pytest.fixture(scope="module")
def small():  # noqa: ANN201
    return parse_scenario(SMALL, "small_flat.yaml")


def _seat(person) -> str | None:  # noqa: ANN001
    return next((s.seat for s in person.script if s.do == "sit"), None)


def _arrive(person) -> float:  # noqa: ANN001
    return next(s.t_s for s in person.script if s.do == "arrive")


def test_draws_from_the_vocabulary_and_keeps_the_scenario_valid(small) -> None:  # noqa: ANN001
    seats_seen, passive_seen, names_seen = set(), set(), set()
    for seed in range(30):
        s, draw = randomise_scenario(small, seed, VOCAB)
        host, g1, g2 = (s.person(i) for i in ("host", "guest_1", "guest_2"))
        names = [host.name, g1.name, g2.name]
        assert len(set(names)) == 3 and set(names) <= set(VOCAB.names)
        assert len({host.drink, g1.drink, g2.drink}) == 3
        assert {host.interest, g1.interest, g2.interest} <= set(VOCAB.interests)
        assert g1.clothing.upper.colour != g2.clothing.upper.colour  # written both red
        assert {g1.clothing.upper.colour, g2.clothing.upper.colour} <= set(CLOTHING_COLOURS)
        assert 1.5 <= g1.height_m <= 1.95
        assert 15 - 1e-9 <= _arrive(g1) <= 25 + 1e-9 and _arrive(g2) >= _arrive(g1) + 10
        passive = [p for p in s.people if p.role == "passive"]
        assert len(passive) <= 1  # 4 seats: the host's, one per guest, at most one more
        taken = {_seat(host)} | {_seat(p) for p in passive}
        assert len(taken) == 1 + len(passive) and taken <= {"sofa_a", "sofa_b", "sofa_c", "chair"}
        assert s.trial is not None
        assert s.trial.params == {
            "host_name": host.name, "host_drink": host.drink, "host_interest": host.interest
        }  # fmt: skip
        assert host.answers["name"] == f"I am {host.name}, the host"  # texts follow the names
        assert next(st.text for st in g1.script if st.do == "say") == f"Hello, {g1.name} here"
        assert draw["people"][1]["name"] == g1.name
        seats_seen.add(_seat(host))
        passive_seen.add(len(passive))
        names_seen.add(g1.name)
    assert len(seats_seen) >= 3 and passive_seen == {0, 1} and len(names_seen) >= 5


def test_same_seed_same_trial_other_seed_other_trial(small) -> None:  # noqa: ANN001
    a, da = randomise_scenario(small, 7, VOCAB)
    b, db = randomise_scenario(small, 7, VOCAB)
    c, _ = randomise_scenario(small, 8, VOCAB)
    assert a == b and da == db
    assert a != c


@pytest.mark.parametrize("name", ["apartment", "house_b"])
def test_shipped_houses_randomise_for_many_seeds(name: str) -> None:
    scenario = load_scenario(resolve_scenario(name))
    assert randomises(scenario)
    rates = set()
    for seed in range(25):
        s, draw = randomise_scenario(scenario, seed, trial_vocabulary("2024"))
        assert 0.1 <= s.speech.error_rate <= 0.3
        rates.add(s.speech.error_rate)
        assert {p.id for p in scenario.people} <= {p.id for p in s.people}
    assert len(rates) > 20


def test_the_adapter_randomises_unless_asked_to_run_as_written(tmp_path) -> None:  # noqa: ANN001
    task = load_task("receptionist")
    file = tmp_path / "small.yaml"
    file.write_text(SMALL)
    drawn = create_session(adapter_options(task, "2025", file, seed=3))
    again = create_session(adapter_options(task, "2025", file, seed=3))
    written = create_session(adapter_options(task, "2025", file, seed=3, as_written=True))
    assert drawn.scenario == again.scenario and drawn.describe()["randomised"] is not None
    assert written.scenario == parse_scenario(SMALL, str(file))
    assert "randomised" not in written.describe()
    assert drawn.task_params()["host_name"] == drawn.scenario.person("host").name
    off = tmp_path / "off.yaml"
    off.write_text(SMALL + "trial: {randomise: false}\n")
    assert create_session(adapter_options(task, "2025", off, seed=3)).draw is None


def test_a_task_without_vocabulary_runs_as_written() -> None:
    task = load_task("inspection")
    assert task.vocabulary is None
    session = create_session(adapter_options(task, "2025", None, seed=5))
    assert session.draw is None


def test_garment_kinds_are_drawn_per_person_on_their_own_stream(small) -> None:  # noqa: ANN001
    from collections import Counter

    from sim_adapters.sim import randomise
    from sim_adapters.sim.randomise import BOTTOMS, TOPS

    kinds: Counter[tuple[str, str]] = Counter()
    for seed in range(40):
        s, draw = randomise_scenario(small, seed, VOCAB)
        for p in s.people:
            up, lo = p.clothing.upper, p.clothing.lower
            assert up.type in TOPS[up.sleeve_length] and lo.type in BOTTOMS[lo.drawn_cut]
            assert draw["garments"][p.id] == [up.sleeves, lo.cut]
            kinds[(up.sleeve_length, lo.drawn_cut)] += 1
    assert {k for k, _ in kinds} == {"long", "short"}
    assert {c for _, c in kinds} == {"trousers", "shorts", "skirt"}
    assert randomise_scenario(small, 7, VOCAB)[1] == randomise_scenario(small, 7, VOCAB)[1]
    # The other draws are those of a draw without garment kinds (their own stream).
    flat = randomise.Ranges(short_sleeves=0.0, bottoms=(1.0, 0.0, 0.0))
    a, da = randomise_scenario(small, 3, VOCAB)
    b, db = randomise_scenario(small, 3, VOCAB, flat)
    assert da["people"] == db["people"] and da["seats_taken"] == db["seats_taken"]
    assert all(p.clothing.lower.drawn_cut == "trousers" for p in b.people)
