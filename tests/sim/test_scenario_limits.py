"""Scenario files are untrusted input: size, nesting, alias and type limits (issue 6)."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from test_scenario import MINIMAL, _error, _replaced  # the same helpers, beside this file

from executive.adapter import ScenarioError
from sim_adapters.sim.scenario import load_scenario, parse_scenario
from sim_adapters.sim.scenario.loader import (
    ALIAS_BUDGET_NODES,
    MAX_FILE_BYTES,
    MAX_NESTING,
    _short,
)

ROOT = Path(__file__).resolve().parents[2]


def _bomb(levels: int) -> str:
    """A "billion laughs" file: 9**levels strings from a few hundred bytes."""
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]")
    lines.append(f"name: *a{levels - 1}")
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- size


def test_a_file_over_the_size_cap_is_refused_unparsed(tmp_path: Path) -> None:
    path = tmp_path / "big.yaml"
    path.write_text(MINIMAL + "#" * MAX_FILE_BYTES + "\n", encoding="utf-8")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert str(info.value).startswith(f"{path}: file too large (over 1,000,000 bytes")


def test_text_over_the_size_cap_is_refused() -> None:
    assert "file too large" in _error(MINIMAL + "#" * MAX_FILE_BYTES)


# --------------------------------------------------------------------------- nesting


def test_deep_nesting_names_the_file_not_a_recursion_error() -> None:
    deep = "[" * 300 + "]" * 300
    message = _error(_replaced("name: minimal", f"name: {deep}"))
    assert f"nested deeper than {MAX_NESTING} levels" in message, message
    assert "line 2, column" in message, message


def test_deep_nesting_exits_2_on_the_command_line(tmp_path: Path) -> None:
    path = tmp_path / "deep.yaml"
    path.write_text("name: x\narena: " + "{a: " * 400 + "1" + "}" * 400 + "\n", encoding="utf-8")
    out = subprocess.run(
        [sys.executable, "-m", "executive.cli", "run", "inspection", "--quiet",
         "--scenario", str(path)],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0] and "nested deeper" in lines[0], lines


def test_nesting_at_the_limit_is_only_a_schema_error() -> None:
    nested = "[" * (MAX_NESTING - 1) + "]" * (MAX_NESTING - 1)  # + the top-level mapping
    message = _error(_replaced("name: minimal", f"name: {nested}"))
    assert "name: must be text, got a list" in message, message


# --------------------------------------------------------------------------- aliases


def test_alias_bomb_is_refused_fast() -> None:
    started = time.perf_counter()
    message = _error(_bomb(6))  # 9**6 = 531,441 strings if expanded
    assert time.perf_counter() - started < 1.0
    assert f"aliases expand to more than {ALIAS_BUDGET_NODES:,} nodes" in message, message


def test_a_self_referring_alias_is_refused() -> None:
    message = _error(_replaced("name: minimal", "name: &n [a, *n]"))
    assert "alias *n refers to itself" in message, message


def test_modest_aliases_still_work() -> None:
    text = _replaced(
        "    clothing:\n      upper: {colour: blue, type: shirt}",
        "    clothing:\n      upper: &shirt {colour: blue, type: shirt}",
    )
    text += "  - id: twin\n    name: Twin\n    role: passive\n    clothing:\n"
    text += "      upper: *shirt\n      lower: {colour: black, type: trousers}\n"
    text += "      shoes_colour: black\n    height_m: 1.7\n    age_range: [30, 40]\n"
    text += "    hair_colour: brown\n    start: [3, 1, 0]\n"
    scenario = parse_scenario(text, "ok.yaml")
    assert scenario.person("twin").clothing.upper == scenario.person("referee").clothing.upper


def test_short_is_bounded_however_large_the_value() -> None:
    layer: list[object] = ["lol"] * 9
    for _ in range(9):
        layer = [layer] * 9  # 9**10 strings if walked
    started = time.perf_counter()
    text = _short({"a": layer, "b": "x" * 10_000_000})
    assert time.perf_counter() - started < 0.1
    assert len(text) <= 60


# --------------------------------------------------------------------------- strict types


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        ("height_m: 1.8", "height_m: true", "people[0].height_m: must be a number, got a boolean"),
        ("height_m: 1.8", 'height_m: "1.8"', "people[0].height_m: must be a number, got a string"),
        (
            "rooms: [room, outside], open: false}",
            "rooms: [room, outside], open: yes}",
            "arena.doors[0].open: must be true or false, got a string 'yes'",
        ),
        (
            "rooms: [room, outside], open: false}",
            "rooms: [room, outside], open: 0}",
            "arena.doors[0].open: must be true or false, got a number 0",
        ),
        (
            "age_range: [30, 40]",
            "age_range: [30.5, 40]",
            "people[0].age_range[0]: must be a whole number, got a number 30.5",
        ),
        (
            "age_range: [30, 40]",
            'age_range: ["30", 40]',
            "people[0].age_range[0]: must be a whole number, got a string '30'",
        ),
        (
            "start: [0.95, -1.2, 1.5708]",
            "start: [0.95, false, 1.5708]",
            "robot.start[1]: must be a number, got a boolean false",
        ),
        (
            "legs: true",
            "legs: on",
            "arena.furniture[0].legs: must be true or false, got a string 'on'",
        ),
    ],
)
def test_strict_types(old: str, new: str, expected: str) -> None:
    message = _error(_replaced(old, new))
    assert expected in message, message


def test_integers_are_still_fine_where_numbers_are_expected() -> None:
    scenario = parse_scenario(_replaced("height_m: 1.8", "height_m: 2"), "ok.yaml")
    assert scenario.person("referee").height_m == 2.0


# --------------------------------------------------------------------------- arena size

OUTSIDE = "[[-3, -3], [7, -3], [7, 6], [-3, 6], [-3, -3],"


def _outside(lo: float, hi: float) -> str:
    return _replaced(
        OUTSIDE, f"[[{lo}, {lo}], [{hi}, {lo}], [{hi}, {hi}], [{lo}, {hi}], [{lo}, {lo}],"
    )


def test_an_arena_over_the_extent_cap_is_refused_before_any_grid() -> None:
    started = time.perf_counter()
    message = _error(_outside(-500, 500))  # 23 GB of grids before the cap
    assert time.perf_counter() - started < 1.0
    assert "arena: rooms and walls span 1000 m in x (-500 to 500); at most 100 m" in message
    assert "span 4e+07 m" in _error(_outside(-2e7, 2e7))  # +-20,000 km: MemoryError before


def test_an_arena_at_the_extent_cap_loads() -> None:
    scenario = parse_scenario(_outside(-45, 55), "ok.yaml")
    assert scenario.arena.room_at(50.0, 50.0) == "outside"


def test_the_grid_size_is_capped_before_allocating() -> None:
    from sim_adapters.sim.arena import MAX_GRID_CELLS
    from sim_adapters.sim.world import SimWorld, WorldConfig

    scenario = parse_scenario(_outside(-45, 55), "ok.yaml")  # 102 m with the pad
    with pytest.raises(ScenarioError) as info:
        SimWorld(scenario, 0, config=WorldConfig(grid_resolution_m=0.02))
    assert str(info.value) == (
        f"arena: its grid at 0.02 m would be 5,100 x 5,100 cells, over {MAX_GRID_CELLS:,}; "
        "use a smaller arena or a coarser grid"
    )


# --------------------------------------------------------------------------- starts


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        (
            "start: [1.5, 1, 3.14]",
            "start: [1.5, 0.1, 3.14]",
            "people[0].start: (1.5, 0.1) is inside a wall (closer than 0.2 m to the wall "
            "from (1.4, 0) to (2.5, 0))",
        ),
        (
            "start: [1.5, 1, 3.14]",
            "start: [3.1, 2.1, 3.14]",
            "people[0].start: point (3.1, 2.1) lies inside 'chair'",
        ),
        (
            "robot:\n  start: [0.95, -1.2, 1.5708]",
            "robot:\n  start: [1.5, 1.2, 1.5708]",
            "people[0].start: 'referee' at (1.5, 1) starts inside the robot at (1.5, 1.2)",
        ),
        (
            "robot:\n  start: [0.95, -1.2, 1.5708]",
            "robot:\n  start: [2.0, -0.2, 1.5708]",
            "robot.start: (2, -0.2) is inside a wall (closer than 0.25 m to the wall",
        ),
    ],
)
def test_nobody_starts_inside_something(old: str, new: str, expected: str) -> None:
    message = _error(_replaced(old, new))
    assert expected in message, message


def test_two_people_may_not_start_in_one_place() -> None:
    text = MINIMAL + (
        "  - id: twin\n    name: Twin\n    role: passive\n    clothing:\n"
        "      upper: {colour: red, type: shirt}\n      lower: {colour: black, type: jeans}\n"
        "      shoes_colour: black\n    height_m: 1.7\n    age_range: [30, 40]\n"
        "    hair_colour: brown\n    start: [1.8, 1.1, 0]\n"
    )
    message = _error(text)
    assert "people[1].start: 'twin' at (1.8, 1.1) starts inside 'referee' at (1.5, 1)" in message
    assert parse_scenario(text.replace("[1.8, 1.1, 0]", "[2.0, 1.0, 0]"), "ok.yaml")


def test_a_start_beside_a_doorway_is_fine() -> None:
    # in the entrance gap (0.5..1.4 on y = 0): no wall there, only the (closed) door
    scenario = parse_scenario(_replaced("start: [1.5, 1, 3.14]", "start: [0.95, 0.3, 3.14]"), "a")
    assert scenario.person("referee").start == (0.95, 0.3, 3.14)


def test_a_long_value_is_never_echoed_whole() -> None:
    huge = "x" * 500_000
    for old, new in (
        ("{do: open_door, door: entrance}", f"{{do: open_door, door: {huge}}}"),
        ("colour: blue", f"colour: {huge}"),
        ("{do: open_door, door: entrance}", f"{{do: go_to, target: [{', '.join(['1'] * 5000)}]}}"),
    ):
        message = _error(_replaced(old, new))
        assert len(message) <= 1000, (new[:40], len(message))


def test_a_very_deep_line_is_refused_fast() -> None:
    started = time.perf_counter()
    message = _error(_replaced("name: minimal", "name: " + "[" * 100_000 + "]" * 100_000))
    assert time.perf_counter() - started < 1.0
    assert "nested deeper than 64 levels" in message, message


# --------------------------------------------------------------------------- not a file


def test_a_named_pipe_is_refused_without_waiting_for_a_writer(tmp_path: Path) -> None:
    """Reading a FIFO blocked until someone wrote to it: ``--scenario`` on one hung forever.
    A child process, so that a hang fails the test instead of stopping the suite."""
    fifo = tmp_path / "s.yaml"
    os.mkfifo(fifo)
    code = "import sys; from sim_adapters.sim.scenario import load_scenario as f; f(sys.argv[1])"
    try:
        out = subprocess.run([sys.executable, "-c", code, str(fifo)], cwd=ROOT,
                             capture_output=True, text=True, timeout=60)  # fmt: skip
    except subprocess.TimeoutExpired:
        pytest.fail("load_scenario blocked on a named pipe")
    assert out.returncode == 1
    assert out.stderr.strip().splitlines()[-1] == (
        f"executive.adapter.ScenarioError: {fifo}: is a named pipe (FIFO), not a scenario file"
    )


def test_a_device_is_refused() -> None:
    with pytest.raises(ScenarioError, match=r"^/dev/zero: is a character device, not a scen"):
        load_scenario(Path("/dev/zero"))
