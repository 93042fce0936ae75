"""A small synthetic trace (every record kind and every event kind), written as JSON lines.

Imported by the tests of tests/report (a unique module name, so it cannot clash with other
test folders' helpers).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

SHEET = {
    "task": "inspection",
    "rules": "all",
    "time_limit_s": 300,
    "items": [
        {"id": "enter_arena", "kind": "main", "points": 100, "times": 1,
         "what": "enter the arena", "judge": {"type": "robot_passed_door"}},
        {"id": "stop_at_inspection_point", "kind": "main", "points": 100, "times": 1,
         "what": "stop at the inspection point", "judge": None},
        {"id": "leave_arena", "kind": "main", "points": 100, "times": 1,
         "what": "leave the arena", "judge": None},
        {"id": "collision", "kind": "penalty", "points": 30, "times": 3,
         "what": "touch a wall, furniture, a door or a person", "judge": {"type": "collision"}},
    ],
}  # fmt: skip

ARENA = {
    "k": "arena",
    "t": 0.0,
    "name": "small flat",
    "bounds_m": [-2.0, 0.0, 10.0, 8.0],
    "walls": [
        [0, 0, 10, 0], [10, 0, 10, 8], [10, 8, 0, 8], [0, 8, 0, 5.0], [0, 4.0, 0, 0],
        [6, 0, 6, 3.2], [6, 4.2, 6, 8], [6, 5, 10, 5],
    ],
    "rooms": [
        {"name": "living room", "polygon": [[0, 0], [6, 0], [6, 8], [0, 8]]},
        {"name": "kitchen", "polygon": [[6, 0], [10, 0], [10, 5], [6, 5]]},
        {"name": "bedroom", "polygon": [[6, 5], [10, 5], [10, 8], [6, 8]]},
    ],
    "furniture": [
        {"name": "couch", "kind": "couch", "polygon": [[0.5, 6], [3, 6], [3, 7], [0.5, 7]]},
        {"name": "table", "kind": "table", "polygon": [[7, 1], [9, 1], [9, 2], [7, 2]]},
    ],
    "doors": [
        {"name": "entrance", "a": [0, 4.0], "b": [0, 5.0], "open": False},
        {"name": "kitchen door", "a": [6, 3.2], "b": [6, 4.2], "open": True},
    ],
    "locations": [
        {"name": "inspection_point", "x": 3.0, "y": 4.5, "theta": 0.0},
        {"name": "exit", "x": -1.0, "y": 4.5, "theta": math.pi},
    ],
    "people": [
        {"id": "p1", "name": "Alice", "role": "referee"},
        {"id": "p2", "name": "Bob", "role": "operator"},
    ],
}  # fmt: skip

TREE_NODES = [
    {"id": 0, "name": "Inspection", "type": "Sequence", "parent": None},
    {"id": 1, "name": "WaitForDoor", "type": "Behaviour", "parent": 0},
    {"id": 2, "name": "GoToInspection", "type": "Sequence", "parent": 0},
    {"id": 3, "name": "NavigateTo", "type": "Behaviour", "parent": 2},
]

END = {
    "k": "end",
    "t": 40.0,
    "outcome": "FAILURE",
    "reason": "NavigateTo failed: exit blocked",
    "score": 170,
    "max_score": 300,
    "items": [
        {"id": "enter_arena", "kind": "main", "count": 1, "points": 100, "what": "enter the arena"},
        {"id": "stop_at_inspection_point", "kind": "main", "count": 1, "points": 100,
         "what": "stop at the inspection point"},
        {"id": "leave_arena", "kind": "main", "count": 0, "points": 0, "what": "leave the arena"},
        {"id": "collision", "kind": "penalty", "count": 1, "points": -30,
         "what": "touch a wall, furniture, a door or a person"},
    ],
    "sim_time_s": 40.0,
    "wall_time_s": 10.0,
    "ticks": 400,
}  # fmt: skip

SAID_SCRIPT = "Hello <script>alert('x')</script> & welcome | friends"


def robot_at(t: float) -> list[float]:
    """Ground-truth robot pose of the synthetic trial [m, m, rad]."""
    if t < 5:
        return [-1.0, 4.5, 0.0]
    if t < 15:  # through the entrance to the inspection point
        f = (t - 5) / 10
        return [-1.0 + 4.0 * f, 4.5, 0.0]
    if t < 30:  # a loop into the kitchen
        a = (t - 15) / 15 * 2 * math.pi
        return [3.0 + 2.0 * math.sin(a), 4.5 - 1.5 * (1 - math.cos(a)), a]
    f = (t - 30) / 10
    return [3.0 - 3.5 * f, 4.5, math.pi]


def event(t: float, event_kind: str, **data: Any) -> dict[str, Any]:
    return {"k": "event", "t": t, "e": event_kind, "d": data}


def trial_records(with_end: bool = True) -> list[dict[str, Any]]:
    """The synthetic trial: 40 s, truth at 2 Hz, every record and event kind."""
    recs: list[dict[str, Any]] = [
        {"k": "meta", "t": 0.0, "version": 1, "task": "inspection", "rules": "all", "seed": 7,
         "scenario": "flat_small", "adapter": "sim", "tick_hz": 10.0, "time_limit_s": 300,
         "no_progress_s": 60, "score_sheet": SHEET, "started_at": "2026-01-02T03:04:05+00:00"},
        ARENA,
        {"k": "tree", "t": 0.0, "tick": 0, "nodes": TREE_NODES},
        {"k": "status", "t": 0.0, "tick": 0, "c": [[0, "R"], [1, "R"]]},
    ]  # fmt: skip
    timed = [
        event(0.0, "step", step="wait for the door"),
        event(1.0, "said", text="I am waiting for the door to open"),
        event(3.0, "door", door="entrance", open=True),
        event(3.5, "perception", what="door", name="entrance", open=True),
        {"k": "status", "t": 4.0, "tick": 40, "c": [[1, "S"], [2, "R"], [3, "R"]]},
        event(4.0, "step", step="go to the inspection point"),
        event(4.1, "nav_goal", x_m=3.0, y_m=4.5, theta_rad=0.0, kind="navigate"),
        event(8.0, "score", item="enter_arena", points=100, note="passed the entrance"),
        event(12.0, "look_at", x_m=4.0, y_m=5.0, z_m=1.6),
        event(14.9, "nav_result", status="SUCCEEDED", message=""),
        event(15.0, "step", step="inspection"),
        event(15.5, "said", text=SAID_SCRIPT),
        event(16.0, "heard", text="continue", confidence=0.91),
        event(17.0, "heard", text=None, confidence=None),
        event(17.5, "score", item="stop_at_inspection_point", points=100, note=None),
        event(19.0, "point_at", x_m=9.0, y_m=7.0, z_m=0.8),
        event(22.0, "collision", **{"with": "chair", "x_m": 3.45, "y_m": 1.4}),
        event(22.0, "score", item="collision", points=-30, note="touched a chair"),
        event(30.0, "step", step="leave the arena"),
        event(30.1, "nav_goal", x_m=-1.0, y_m=4.5, theta_rad=math.pi, kind="path"),
        event(31.0, "robot_pose", x_m=2.6, y_m=4.6, theta_rad=3.1),
        event(35.0, "door", door="entrance", open=False),
        event(38.0, "nav_result", status="FAILED", message="exit blocked"),
        {"k": "status", "t": 38.0, "tick": 380,
         "c": [[3, "F", "exit blocked"], [2, "F", "exit blocked"], [0, "F", "exit blocked"]]},
        {"k": "tree", "t": 38.5, "tick": 385,
         "nodes": [*TREE_NODES, {"id": 4, "name": "Recover", "type": "Behaviour", "parent": 0}]},
        {"k": "status", "t": 39.0, "tick": 390, "c": [[4, "F", "no recovery left"], [0, "I"]]},
    ]  # fmt: skip
    for i in range(81):  # truth at 2 Hz; Bob leaves the arena at t = 20 s
        t = i * 0.5
        people = {
            "p1": [-1.5, 3.0 + 0.02 * t, 0.0],
            "p2": None if t >= 20 else [8.0 - 0.1 * t, 6.5, 0.0],
        }
        timed.append(event(t, "truth", robot=robot_at(t), people=people))
    timed.sort(key=lambda r: r["t"])
    recs += timed
    if with_end:
        recs.append(END)
    return recs


def write_lines(path: Path, records: list[dict[str, Any]], tail: str = "") -> Path:
    """Write ``records`` as JSON lines into ``path/trace.jsonl``; ``tail`` is appended raw."""
    path.mkdir(parents=True, exist_ok=True)
    file = path / "trace.jsonl"
    text = "".join(json.dumps(r, ensure_ascii=False) + "\n" for r in records)
    file.write_text(text + tail, encoding="utf-8")
    return file
