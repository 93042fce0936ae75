"""Scenario files: shipped scenarios load, views have the agreed shape, errors are one line."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from executive.adapter import ScenarioError
from executive.port import Capability
from sim_adapters.sim.scenario import (
    COLOURS,
    DEFAULT_CAPABILITIES,
    SCENARIO_DIR,
    OpenDoorStep,
    SayStep,
    Scenario,
    WaitForRobotStep,
    WaitForRobotToSayStep,
    WaitStep,
    available_scenarios,
    deep_merge,
    load_scenario,
    parse_scenario,
    resolve_scenario,
)
from sim_adapters.sim.scenario.shapes import box_polygon, cut_doors, polygon_area_m2
from world_model.geometry import Pose2D
from world_model.places import point_in_polygon

DATA = Path(__file__).parent / "data"
SHIPPED = ("apartment", "apartment_inspection", "apartment_inspection_door_closed")
MINIMAL = (DATA / "minimal.yaml").read_text(encoding="utf-8")


def _error(text: str, source: str = "scenarios/bad.yaml") -> str:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, source)
    message = str(info.value)
    assert "\n" not in message, message
    assert message.startswith(f"{source}: "), message
    return message


def _replaced(old: str, new: str) -> str:
    assert old in MINIMAL, old
    return MINIMAL.replace(old, new, 1)


# --------------------------------------------------------------------------- shipped


@pytest.fixture(scope="module")
def scenarios() -> dict[str, Scenario]:
    return {name: load_scenario(resolve_scenario(name)) for name in SHIPPED}


def test_shipped_scenarios_are_all_listed() -> None:
    assert set(SHIPPED) <= set(available_scenarios())


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_semantic_map_answers(scenarios: dict[str, Scenario], name: str) -> None:
    m = scenarios[name].semantic_map()
    expected_rooms = {
        "entrance": "outside",
        "exit": "outside",
        "hallway": "hallway",
        "inspection_point": "hallway",
        "living_room": "living_room",
        "beverage_table": "living_room",
        "kitchen": "kitchen",
    }
    for loc, room in expected_rooms.items():
        pose = m.location(loc).pose
        assert m.room_at(pose.x_m, pose.y_m).name == room, loc
        assert m.location(loc).room == room, loc
    assert [s.id for s in m.seats("living_room") if s.furniture == "sofa"] == [
        "sofa_left",
        "sofa_middle",
        "sofa_right",
    ]
    assert len([f for f in m.furniture_in("kitchen") if f.kind == "chair"]) == 4
    assert {d for d in m.doors} >= {"entrance", "exit"}
    assert set(m.door("entrance").rooms) == {"hallway", "outside"}
    assert set(m.door("exit").rooms) == {"living_room", "outside"}


def test_apartment_geometry_is_realistic(scenarios: dict[str, Scenario]) -> None:
    s = scenarios["apartment"]
    m = s.semantic_map()
    inside = [r for r in s.arena.rooms if r.name != "outside"]
    xs = [x for r in inside for x, _ in r.polygon]
    ys = [y for r in inside for _, y in r.polygon]
    assert 9.0 <= max(xs) - min(xs) <= 11.0 and 7.0 <= max(ys) - min(ys) <= 9.0
    for door in s.arena.doors:
        outer = "outside" in door.rooms
        lo, hi = (0.9, 1.0) if outer else (0.9, 0.9)
        assert lo - 1e-9 <= door.width_m <= hi + 1e-9, door.name
    assert all(w.thickness_m == pytest.approx(0.12) for w in s.arena.walls)
    sofa = m.piece("sofa")
    assert abs(polygon_area_m2(sofa.footprint_m)) == pytest.approx(2.0 * 0.9)
    entrance_door = m.door("entrance").centre_m
    entrance = m.location("entrance").pose
    assert math.dist(entrance_door, (entrance.x_m, entrance.y_m)) == pytest.approx(1.2)
    # facing the door: heading points at its centre
    bearing = math.atan2(entrance_door[1] - entrance.y_m, entrance_door[0] - entrance.x_m)
    assert bearing == pytest.approx(entrance.theta_rad, abs=1e-3)
    exit_pose = m.location("exit").pose
    assert math.dist(m.door("exit").centre_m, (exit_pose.x_m, exit_pose.y_m)) == pytest.approx(1.5)
    # the outside strip is >= 2.5 m deep in front of both outer doors
    for door, step in (("entrance", (0.0, -2.5)), ("exit", (2.5, 0.0))):
        cx, cy = m.door(door).centre_m
        assert m.room_at(cx + step[0], cy + step[1]).name == "outside"
    assert len(s.arena.drinks) in (3, 4)
    assert {d.on for d in s.arena.drinks} == {"beverage_table"}
    pictures = [d for d in s.arena.displays if d.kind == "picture"]
    assert [p.people_shown for p in pictures] == [2]
    host = s.person("host")
    assert host.role == "host" and host.start is not None
    guests = [p for p in s.people if p.role == "guest"]
    assert [(g.start, g.script[0].t_s) for g in guests] == [(None, 20.0), (None, 120.0)]
    assert all(g.script[1].do == "ring_bell" for g in guests)


def test_inspection_scenario_follows_the_procedure(scenarios: dict[str, Scenario]) -> None:
    s = scenarios["apartment_inspection"]
    doors = {d.name: d for d in s.arena.doors}
    assert doors["entrance"].open is False and doors["exit"].open is True
    entrance = s.location_pose("entrance")
    assert s.robot.start == (entrance.x_m, entrance.y_m, entrance.theta_rad)
    assert s.speech.error_rate == pytest.approx(0.1)
    (referee,) = s.people
    assert referee.role == "referee"
    m = s.semantic_map()
    assert m.room_at(*referee.start[:2]).name == "hallway"
    assert s.location_pose("inspection_point").distance_to(Pose2D(*referee.start)) < 2.0
    steps = referee.script
    assert [type(step) for step in steps] == [
        WaitStep,
        OpenDoorStep,
        WaitForRobotStep,
        WaitForRobotToSayStep,
        WaitStep,
        SayStep,
    ]
    assert steps[0].duration_s == 3 and steps[1].door == "entrance"
    assert (steps[2].near, steps[2].within_m, steps[2].still_for_s) == ("inspection_point", 0.6, 1)
    assert steps[3].any_of == ("name", "am", "hello")
    assert steps[4].duration_s == 5
    assert steps[5].text.startswith("Thank you, the inspection is done.")
    assert (steps[5].repeat_every_s, steps[5].max_times) == (8, 4)
    # the arena is the apartment's
    base = scenarios["apartment"]
    assert s.arena.rooms == base.arena.rooms and s.arena.furniture == base.arena.furniture


def test_door_closed_variant_never_opens_the_door(scenarios: dict[str, Scenario]) -> None:
    s = scenarios["apartment_inspection_door_closed"]
    assert {d.name: d.open for d in s.arena.doors}["entrance"] is False
    (referee,) = s.people
    assert referee.script and all(isinstance(step, WaitStep) for step in referee.script)
    assert s.robot.start == scenarios["apartment_inspection"].robot.start


# --------------------------------------------------------------------------- views


def test_describe_has_the_agreed_shape(scenarios: dict[str, Scenario]) -> None:
    d = scenarios["apartment_inspection"].describe()
    json.dumps(d)  # serialisable
    assert list(d) == [
        "name",
        "bounds_m",
        "walls",
        "rooms",
        "furniture",
        "doors",
        "locations",
        "people",
    ]
    assert d["name"] == "apartment_inspection"
    xmin, ymin, xmax, ymax = d["bounds_m"]
    assert xmin < xmax and ymin < ymax
    assert all(len(w) == 4 for w in d["walls"])
    assert all(set(r) == {"name", "polygon"} for r in d["rooms"])
    assert all(set(f) == {"name", "kind", "polygon"} for f in d["furniture"])
    assert all(set(x) == {"name", "a", "b", "open"} for x in d["doors"])
    assert all(set(x) == {"name", "x", "y", "theta"} for x in d["locations"])
    assert d["people"] == [{"id": "referee", "name": "Referee", "role": "referee"}]
    for poly in [r["polygon"] for r in d["rooms"]] + [f["polygon"] for f in d["furniture"]]:
        assert all(xmin <= x <= xmax and ymin <= y <= ymax for x, y in poly)
    assert {x["name"]: x["open"] for x in d["doors"]}["entrance"] is False


def test_describe_walls_have_door_gaps(scenarios: dict[str, Scenario]) -> None:
    d = scenarios["apartment"].describe()
    for door in d["doors"]:
        cx, cy = (door["a"][0] + door["b"][0]) / 2, (door["a"][1] + door["b"][1]) / 2
        for x1, y1, x2, y2 in d["walls"]:
            # the door's centre is on no remaining wall piece
            t = ((cx - x1) * (x2 - x1) + (cy - y1) * (y2 - y1)) / ((x2 - x1) ** 2 + (y2 - y1) ** 2)
            t = min(1.0, max(0.0, t))
            gap = math.hypot(cx - (x1 + t * (x2 - x1)), cy - (y1 + t * (y2 - y1)))
            assert gap > 0.3, door["name"]


def test_furniture_polygon_from_box_or_polygon() -> None:
    text = _replaced(
        "footprint: {centre: [3, 2], size: [0.45, 0.45]}",
        "footprint: {polygon: [[2.8, 1.8], [3.2, 1.8], [3.2, 2.2], [2.8, 2.2]]}",
    )
    given = parse_scenario(text, "x.yaml").arena.furniture[0]
    assert given.polygon() == ((2.8, 1.8), (3.2, 1.8), (3.2, 2.2), (2.8, 2.2))
    boxed = parse_scenario(MINIMAL, "x.yaml").arena.furniture[0]
    assert abs(polygon_area_m2(boxed.polygon())) == pytest.approx(0.45**2)
    assert point_in_polygon(3.0, 2.0, boxed.polygon())


def test_defaults() -> None:
    s = parse_scenario(MINIMAL, "minimal.yaml")
    assert s.robot.capabilities == DEFAULT_CAPABILITIES
    assert Capability.START_BUTTON not in s.robot.capabilities
    assert len(s.robot.capabilities) == len(Capability) - 1
    assert (s.robot.radius_m, s.robot.max_linear_mps, s.robot.voice_wps) == (0.25, 0.6, 2.5)
    assert (s.speech.earshot_m, s.speech.error_rate) == (4.0, 0.1)
    assert sum(s.speech.error_mix.normalised().values()) == pytest.approx(1.0)
    assert s.arena.walls[0].thickness_m == 0.12
    assert s.arena.rooms[1].lighting.colour_temperature_k == 4000
    assert {d.name: d.open for d in s.arena.doors} == {"entrance": False, "exit": True}


def test_yaml_booleans_are_only_true_and_false() -> None:
    # 'on' is a key (drinks), not the boolean True of YAML 1.1
    text = MINIMAL.replace(
        "  locations:", "  drinks:\n    - {name: tea, on: chair, at: [3, 2]}\n  locations:", 1
    )
    assert parse_scenario(text, "x.yaml").arena.drinks[0].on == "chair"


def test_trial_overrides() -> None:
    s = parse_scenario(MINIMAL + "trial: {rules: 2025, time_limit_s: 300}\n", "x.yaml")
    assert s.trial is not None and (s.trial.rules, s.trial.time_limit_s) == ("2025", 300.0)
    assert "trial.time_limit_s: input should be greater than 0" in _error(
        MINIMAL + "trial: {time_limit_s: 0}\n"
    )


def test_the_documented_minimal_example_loads() -> None:
    doc = (Path(__file__).parents[2] / "docs" / "scenarios.md").read_text(encoding="utf-8")
    section = doc.split("## A minimal scenario", 1)[1]
    example = section.split("```yaml\n", 1)[1].split("```", 1)[0]
    s = parse_scenario(example, "docs/scenarios.md")
    assert s.name == "one_room"
    m = s.semantic_map()
    assert m.location("entrance").room == "outside" and m.location("middle").room == "room"


# --------------------------------------------------------------------------- errors


def test_unknown_door_in_script() -> None:
    path = DATA / "bad_unknown_door.yaml"
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert str(info.value) == (
        f"{path}: people[0].script[2].door: unknown door 'frontdoor' (known: entrance, exit)"
    )


@pytest.mark.parametrize(
    ("file", "expected"),
    [
        ("bad_duplicate_id.yaml", "people[1].id: duplicate id 'anna'"),
        ("bad_nan.yaml", "robot.max_linear_mps: must be a finite number, got nan"),
        ("bad_location_outside.yaml", "arena.locations[1].pose: point (50, 50) lies outside"),
        ("bad_polygon.yaml", "arena.rooms[1].polygon: a polygon needs at least 3 vertices"),
        (
            "bad_unknown_field.yaml",
            "arena.rooms[1].lighting.colour_temp: unknown field "
            "(allowed: brightness, colour_temperature_k)",
        ),
        ("bad_yaml_syntax.yaml", "line 6, column 1: invalid YAML: expected ',' or ']'"),
        ("empty.yaml", "(top level): the file is empty"),
        ("top_level_list.yaml", "(top level): must be a mapping of fields, got a list"),
        ("cycle_a.yaml", "extends: 'cycle_a' is"),
    ],
)
def test_malformed_files(file: str, expected: str) -> None:
    with pytest.raises(ScenarioError) as info:
        load_scenario(DATA / file)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(str(DATA)), message
    assert expected in message, message


def test_bad_colour_lists_known_colours() -> None:
    message = _error(_replaced("colour: blue", "colour: blu"))
    assert "people[0].clothing.upper.colour: unknown colour 'blu' (known: black, white," in message
    assert all(name in message for name in COLOURS)


def test_bad_capability_lists_valid_ones() -> None:
    message = _error(_replaced("robot:\n", "robot:\n  capabilities: [base, lidar]\n"))
    valid = ", ".join(c.value for c in Capability)
    assert message.endswith(f"robot.capabilities[1]: unknown capability 'lidar' (valid: {valid})")


def test_nan_and_inf_in_points() -> None:
    assert "robot.start[1]: must be a finite number, got nan" in _error(
        _replaced("start: [0.95, -1.2, 1.5708]", "start: [0.95, .nan, 1.5708]")
    )
    assert "arena.walls[0].to[0]: must be a finite number, got inf" in _error(
        _replaced("to: [4, 0]", "to: [.inf, 0]")
    )


def test_missing_required_field() -> None:
    message = _error(_replaced("    height_m: 1.8\n", ""))
    assert message == "scenarios/bad.yaml: people[0].height_m: missing required field"


def test_unknown_field_in_a_step() -> None:
    message = _error(_replaced("{do: wait, duration_s: 3}", "{do: wait, duration_s: 3, x: 1}"))
    assert (
        message
        == "scenarios/bad.yaml: people[0].script[0].x: unknown field (allowed: do, duration_s)"
    )


def test_unknown_and_missing_step_kind() -> None:
    unknown = _error(_replaced("{do: wait, duration_s: 3}", "{do: wiat, duration_s: 3}"))
    assert "people[0].script[0].do: unknown step kind 'wiat' (known: wait, wait_until," in unknown
    missing = _error(_replaced("{do: wait, duration_s: 3}", "{duration_s: 3}"))
    assert "people[0].script[0].do: missing step kind 'do'" in missing


def test_duplicate_yaml_key_names_its_line() -> None:
    message = _error(_replaced("    height_m: 1.8\n", "    height_m: 1.8\n    height_m: 1.7\n"))
    line = MINIMAL.splitlines().index("    height_m: 1.8") + 2  # 1-based, the repeated key
    assert f"line {line}, column 5: invalid YAML: duplicate key 'height_m'" in message


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        (
            "- {name: middle, pose: [2, 1.5, 0]}",
            "- {name: start, pose: [2, 1.5, 0]}",
            "arena.locations[1].name: duplicate name 'start'",
        ),
        (
            "rooms: [room, outside], open: false}",
            "rooms: [room, garden], open: false}",
            "arena.doors[0].rooms[1]: unknown room 'garden' (known: outside, room)",
        ),
        (
            "      room: room\n",
            "      room: outside\n",
            "arena.furniture[0].footprint: centre (3, 2) of 'chair' is not in its room 'outside'",
        ),
        (
            "{do: open_door, door: entrance}",
            "{do: sit, seat: throne}",
            "people[0].script[1].seat: unknown seat 'throne' (known: chair)",
        ),
        (
            "{do: open_door, door: entrance}",
            "{do: go_to, target: kitchen}",
            "people[0].script[1].target: unknown location 'kitchen' (known: start, middle)",
        ),
        (
            "{do: open_door, door: entrance}",
            "{do: go_to, target: [3, 2]}",
            "people[0].script[1].target: point (3, 2) lies inside 'chair'",
        ),
        (
            "{do: open_door, door: entrance}",
            "{do: swap_seats, with: referee}",
            "people[0].script[1].with: unknown person 'referee' (known: none)",
        ),
        (
            "{do: open_door, door: entrance}",
            "{do: say, text: hello, max_times: 3}",
            "people[0].script[1]: max_times > 1 needs repeat_every_s",
        ),
        (
            "start: [1.5, 1, 3.14]",
            "start: null",
            "people[0].script[1].do: 'referee' is not in the arena at this step",
        ),
        (
            "{do: wait, duration_s: 3}",
            "{do: arrive, at: start}",
            "people[0].script[0].do: 'referee' is already in the arena",
        ),
        (
            "role: referee",
            "role: guest",
            "people[0].drink: a guest needs a favourite drink",
        ),
        (
            "role: referee",
            "role: boss",
            "people[0].role: input should be 'host', 'guest',",
        ),
        (
            "age_range: [30, 40]",
            "age_range: [40, 30]",
            "people[0].age_range: age_range [40, 30] is not [low, high]",
        ),
        (
            "hair_colour: brown",
            "hair_colour: purple",
            "people[0].hair_colour: unknown colour 'purple' (known: black, brown, blond",
        ),
        (
            "{name: room, polygon:",
            "{name: Living Room, polygon:",
            "arena.rooms[1].name: must be a lower-case name of letters, digits, '_' and '-'",
        ),
        (
            "polygon: [[0, 0], [4, 0], [4, 3], [0, 3]]}",
            "polygon: [[0, 0], [4, 0], [8, 0]]}",
            "arena.rooms[1].polygon: polygon has zero area",
        ),
        (
            "footprint: {centre: [3, 2], size: [0.45, 0.45]}",
            "footprint: {centre: [3, 2]}",
            "arena.furniture[0].footprint: needs 'polygon', or both 'centre' and 'size'",
        ),
        (
            "{name: exit, from: [2.5, 0], to: [3.4, 0]",
            "{name: exit, from: [2.5, 1], to: [3.4, 1]",
            "arena.doors[1]: door 'exit' from (2.5, 1) to (3.4, 1) does not lie on any wall",
        ),
        (
            "{name: exit, from: [2.5, 0], to: [3.4, 0], rooms: [room, outside]}",
            "{name: exit, from: [2.5, 0], to: [3.4, 0], rooms: [room, room]}",
            "arena.doors[1]: door joins room 'room' to itself",
        ),
        (
            "robot:\n  start: [0.95, -1.2, 1.5708]",
            "robot:\n  start: [3, 2, 0]",
            "robot.start: point (3, 2) lies inside 'chair'",
        ),
        (
            "robot:\n  start: [0.95, -1.2, 1.5708]",
            "robot: [1, 2]",
            "robot: must be a mapping, got a list",
        ),
        (
            "- {name: middle, pose: [2, 1.5, 0]}",
            "- {name: middle, pose: [2, 1.5, 0], room: outside}",
            "arena.locations[1].room: pose (2, 1.5) of 'middle' lies in room 'room', not 'outside'",
        ),
    ],
)
def test_cross_reference_and_field_errors(old: str, new: str, expected: str) -> None:
    message = _error(_replaced(old, new))
    assert expected in message, message


def test_several_problems_are_counted_on_one_line() -> None:
    text = _replaced("    height_m: 1.8\n", "").replace("hair_colour: brown", "hair_colour: x")
    message = _error(text)
    assert message.endswith("(and 1 more problem)"), message


def test_door_sides_must_match_its_rooms() -> None:
    text = _replaced(
        "    - {name: room, polygon: [[0, 0], [4, 0], [4, 3], [0, 3]]}\n",
        "    - {name: room, polygon: [[0, 0], [4, 0], [4, 3], [0, 3]]}\n"
        "    - {name: closet, polygon: [[5, 0], [6, 0], [6, 1], [5, 1]]}\n",
    ).replace("rooms: [room, outside]}", "rooms: [room, closet]}")
    assert _error(text).endswith(
        "arena.doors[1].rooms: door 'exit' is said to join 'room' and 'closet' "
        "but 0.3 m either side of it are 'room' and 'outside'"
    ) or _error(text).endswith(
        "arena.doors[1].rooms: door 'exit' is said to join 'room' and 'closet' "
        "but 0.3 m either side of it are 'outside' and 'room'"
    )


def test_missing_and_unreadable_files(tmp_path: Path) -> None:
    missing = tmp_path / "nope.yaml"
    with pytest.raises(ScenarioError, match=r"nope\.yaml: no such scenario file$"):
        load_scenario(missing)
    with pytest.raises(ScenarioError, match=r": cannot read: "):
        load_scenario(tmp_path)  # a directory
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"name: \xff\xfe\n")
    with pytest.raises(ScenarioError, match=r"binary\.yaml: not UTF-8 text"):
        load_scenario(binary)


# --------------------------------------------------------------------------- names, extends


def test_resolve_by_name_and_path(tmp_path: Path) -> None:
    assert resolve_scenario("apartment_inspection") == SCENARIO_DIR / "apartment_inspection.yaml"
    assert resolve_scenario(Path("apartment")) == SCENARIO_DIR / "apartment.yaml"
    own = tmp_path / "own.yaml"
    own.write_text(MINIMAL, encoding="utf-8")
    assert resolve_scenario(own) == own
    assert resolve_scenario(str(own)) == own


def test_resolve_unknown_name_lists_available() -> None:
    with pytest.raises(ScenarioError) as info:
        resolve_scenario("apartmnet")
    message = str(info.value)
    assert message.startswith("apartmnet: unknown scenario (available in ")
    assert all(name in message for name in SHIPPED)
    assert "\n" not in message
    with pytest.raises(ScenarioError, match=r"^missing/x\.yaml: no such scenario file$"):
        resolve_scenario("missing/x.yaml")


def test_extends_merges_mappings_and_replaces_lists(tmp_path: Path) -> None:
    (tmp_path / "base.yaml").write_text(MINIMAL, encoding="utf-8")
    child = tmp_path / "child.yaml"
    child.write_text(
        "extends: base\nname: child\nrobot:\n  max_linear_mps: 0.3\npeople: []\n",
        encoding="utf-8",
    )
    s = load_scenario(child)
    assert s.name == "child" and s.people == ()
    assert s.robot.max_linear_mps == 0.3 and s.robot.start == (0.95, -1.2, 1.5708)
    assert len(s.arena.rooms) == 2
    # a shipped scenario by bare name when nothing of that name lies beside the file
    other = tmp_path / "other.yaml"
    other.write_text("extends: apartment\nname: other\n", encoding="utf-8")
    assert load_scenario(other).arena == load_scenario(resolve_scenario("apartment")).arena
    bad = tmp_path / "bad.yaml"
    bad.write_text("extends: no_such_base\nname: bad\n", encoding="utf-8")
    with pytest.raises(ScenarioError, match=r"bad\.yaml: extends: no_such_base: unknown scenario"):
        load_scenario(bad)


def test_errors_in_a_parent_name_the_parent(tmp_path: Path) -> None:
    (tmp_path / "base.yaml").write_text(_replaced("colour: blue", "colour: blu"), encoding="utf-8")
    child = tmp_path / "child.yaml"
    child.write_text("extends: base\nname: child\n", encoding="utf-8")
    with pytest.raises(ScenarioError) as info:
        load_scenario(child)
    assert str(info.value).startswith(f"{tmp_path / 'base.yaml'}: people[0].clothing.upper.colour")


def test_deep_merge_leaves_inputs_alone() -> None:
    base = {"a": {"b": 1, "c": [1, 2]}, "d": 1}
    over = {"a": {"c": [3]}, "e": 2}
    assert deep_merge(base, over) == {"a": {"b": 1, "c": [3]}, "d": 1, "e": 2}
    assert base == {"a": {"b": 1, "c": [1, 2]}, "d": 1} and over == {"a": {"c": [3]}, "e": 2}


# --------------------------------------------------------------------------- shapes


def test_cut_doors_leaves_the_pieces_either_side() -> None:
    pieces = cut_doors((0.0, 0.0), (4.0, 0.0), 0.12, [((1.0, 0.0), (1.9, 0.0))])
    assert pieces == [((0.0, 0.0), (1.0, 0.0)), ((1.9, 0.0), (4.0, 0.0))]
    # a door on another wall cuts nothing; a door at the wall's end shortens it
    assert cut_doors((0.0, 0.0), (4.0, 0.0), 0.12, [((0.0, 1.0), (0.0, 2.0))]) == [
        ((0.0, 0.0), (4.0, 0.0))
    ]
    assert cut_doors((0.0, 0.0), (4.0, 0.0), 0.12, [((3.1, 0.0), (4.0, 0.0))]) == [
        ((0.0, 0.0), (3.1, 0.0))
    ]


def test_box_polygon_turns_with_yaw() -> None:
    corners = box_polygon((1.0, 1.0), (2.0, 1.0), math.pi / 2)
    xs = sorted(round(x, 9) for x, _ in corners)
    ys = sorted(round(y, 9) for _, y in corners)
    assert (xs[0], xs[-1], ys[0], ys[-1]) == (0.5, 1.5, 0.0, 2.0)
    assert polygon_area_m2(corners) == pytest.approx(2.0)


def test_shipped_scenarios_are_package_data() -> None:
    import tomllib

    import sim_adapters.sim

    assert SCENARIO_DIR == Path(sim_adapters.sim.__file__).parent / "scenarios"
    root = Path(__file__).resolve().parents[2]
    assert not (root / "scenarios").exists(), "shipped scenarios live in sim_adapters/sim/"
    config = tomllib.loads((root / "pyproject.toml").read_text(encoding="utf-8"))
    data = config["tool"]["setuptools"]["package-data"]["sim_adapters.sim"]
    assert "scenarios/*.yaml" in data
    assert all(SCENARIO_DIR.glob(pattern.removeprefix("scenarios/")) for pattern in data)
