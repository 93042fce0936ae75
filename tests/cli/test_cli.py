"""The athome command line, run as a user would (a subprocess per call)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pydot
import pytest

from sim_adapters.sim.scenario import SCENARIO_DIR

ROOT = Path(__file__).resolve().parents[2]


def athome(*args: str, timeout_s: float = 120.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "executive.cli", *args],
        cwd=ROOT, capture_output=True, text=True, timeout=timeout_s,
    )  # fmt: skip


def test_tasks_lists_inspection_with_its_rule_years() -> None:
    out = athome("tasks")
    assert out.returncode == 0, out.stderr
    assert "inspection" in out.stdout
    assert "2019" in out.stdout and "2026" in out.stdout


def test_run_json_last_line() -> None:
    out = athome("run", "inspection", "--seed", "1", "--json", "--quiet")
    assert out.returncode == 0, out.stderr
    last = out.stdout.strip().splitlines()[-1]
    result = json.loads(last)
    for key in ("task", "rules", "seed", "outcome", "score", "max_score", "items",
                "sim_time_s", "wall_time_s"):  # fmt: skip
        assert key in result, key
    assert result["task"] == "inspection" and result["seed"] == 1
    assert result["outcome"] == "SUCCESS", result
    assert result["score"] == result["max_score"] == 300
    assert {i["id"] for i in result["items"]} >= {"enter_arena", "leave_arena"}
    assert 10.0 < result["sim_time_s"] < 300.0


def test_run_is_deterministic_per_seed() -> None:
    a = json.loads(athome("run", "inspection", "--seed", "3", "--json", "--quiet").stdout
                   .strip().splitlines()[-1])  # fmt: skip
    b = json.loads(athome("run", "inspection", "--seed", "3", "--json", "--quiet").stdout
                   .strip().splitlines()[-1])  # fmt: skip
    for key in ("outcome", "score", "items", "sim_time_s"):
        assert a[key] == b[key], key


def test_tree_dot_is_a_valid_graph() -> None:
    out = athome("tree", "inspection", "--format", "dot")
    assert out.returncode == 0, out.stderr
    graphs = pydot.graph_from_dot_data(out.stdout)
    assert graphs, "pydot could not parse the output"
    names = {n.get_label() or n.get_name() for n in graphs[0].get_nodes()}
    assert any("Wait for the door to open" in str(n) for n in names), names


def test_tree_unicode() -> None:
    out = athome("tree", "inspection")
    assert out.returncode == 0, out.stderr
    assert "Robot Inspection" in out.stdout and "Introduce myself" in out.stdout


def test_record_and_replay_rebuild_the_report(tmp_path: Path) -> None:
    rec = tmp_path / "trial"
    out = athome("run", "inspection", "--seed", "2", "--record", str(rec), "--quiet")
    assert out.returncode == 0, out.stderr
    for name in ("trace.jsonl", "report.md", "report.html", "topview.png"):
        assert (rec / name).is_file(), name
    first = (rec / "report.md").read_text()
    for name in ("report.md", "report.html", "topview.png"):
        (rec / name).unlink()
    out = athome("replay", str(rec))
    assert out.returncode == 0, out.stderr
    assert (rec / "report.md").read_text() == first
    assert (rec / "topview.png").stat().st_size > 10_000


def test_record_refuses_to_overwrite_a_trace(tmp_path: Path) -> None:
    rec = tmp_path / "trial"
    rec.mkdir()
    (rec / "trace.jsonl").write_text("precious\n")
    out = athome("run", "inspection", "--record", str(rec), "--quiet")
    assert out.returncode == 2
    assert (rec / "trace.jsonl").read_text() == "precious\n"


def test_malformed_scenario_exits_2_with_one_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    text = (SCENARIO_DIR / "apartment_inspection.yaml").read_text()
    bad.write_text(text + "\nnot_a_field: 1\n")
    out = athome("run", "inspection", "--scenario", str(bad), "--quiet")
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1, out.stderr
    assert str(bad) in lines[0] and "not_a_field" in lines[0]
    assert "Traceback" not in out.stderr


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("run", "nosuchtask"), "unknown task"),
        (("run", "inspection", "--rules", "1999"), "does not support rules"),
        (("run", "inspection", "--scenario", "no/such/file.yaml"), "file.yaml"),
        (("run", "inspection", "--seed", "x"), "invalid int"),
        (("run", "inspection", "--tick-hz", "0"), "--tick-hz must be between 1 and 1000 (Hz)"),
        (("run", "inspection", "--tick-hz", "nan"), "--tick-hz must be between 1 and 1000"),
    ],
)
def test_bad_arguments_exit_2(args: tuple[str, ...], needle: str) -> None:
    out = athome(*args, "--quiet") if args[0] == "run" and "--seed" not in args else athome(*args)
    assert out.returncode == 2, out
    assert needle in out.stderr
    assert "Traceback" not in out.stderr


@pytest.mark.parametrize(
    ("args", "line"),
    [
        (("--tick-hz", "inf"), "--tick-hz must be between 1 and 1000 (Hz), got inf"),
        (("--tick-hz", "1e-9"), "--tick-hz must be between 1 and 1000 (Hz), got 1e-09"),
        (("--tick-hz", "5000"), "--tick-hz must be between 1 and 1000 (Hz), got 5000"),
        (("--seed", "-1"), f"--seed must be between 0 and {2**63 - 1}, got -1"),
        (("--seed", str(2**64)), f"--seed must be between 0 and {2**63 - 1}, got {2**64}"),
        (
            ("--faults", "nav_failures,gremlins"),
            "--faults: unknown fault(s) 'gremlins' (known: "
            "speech_errors, silent_guest, guest_walks_away, blocked_doorway, nav_failures, "
            "camera_dropout, laser_bursts, seat_taken, swapped_seats, all)",
        ),  # fmt: skip
    ],
)
def test_out_of_range_numbers_are_one_line_and_exit_2(args: tuple[str, ...], line: str) -> None:
    """inf was a ZeroDivisionError, 1e-9 Hz hung, a negative seed exited 1."""
    out = athome("run", "inspection", "--quiet", *args, timeout_s=30)
    assert out.returncode == 2, out
    assert out.stderr.splitlines() == [f"athome: error: {line}"]


@pytest.mark.parametrize("command", ["describe", "run"])
def test_a_named_pipe_as_input_is_refused_not_waited_on(tmp_path: Path, command: str) -> None:
    """``athome describe FIFO`` and ``--scenario FIFO`` blocked forever waiting for a writer."""
    import os

    fifo = tmp_path / "input"
    os.mkfifo(fifo)
    run = ["run", "inspection", "--scenario", str(fifo)]
    args = ["describe", str(fifo)] if command == "describe" else run
    try:
        out = athome(*args, timeout_s=60.0)
    except subprocess.TimeoutExpired:
        pytest.fail(f"athome {command} blocked on a named pipe")
    assert out.returncode == 2
    assert out.stderr.strip() == f"athome: error: {fifo}: is a named pipe (FIFO), not " + (
        "an image" if command == "describe" else "a scenario file"
    )


@pytest.mark.parametrize(
    "args",
    [
        ("sim-view", "apartment_inspection", "--out", "{tmp}/views", "--seed", "-1"),
        ("laser-train", "--data", "{tmp}", "--out", "{tmp}/models", "--seed", "-1"),
        ("sim-view", "apartment_inspection", "--out", "{tmp}/views", "--seed", str(2**63)),
    ],
    ids=["sim-view", "laser-train", "sim-view-huge"],
)
def test_a_seed_out_of_range_is_one_line_and_exit_2(tmp_path: Path, args: tuple[str, ...]) -> None:
    """As ``athome run --seed -1``: sim-view said so with exit 1, laser-train printed
    "ValueError: expected non-negative integer" (exit 1) without naming --seed."""
    out = athome(*(a.format(tmp=tmp_path) for a in args), timeout_s=60.0)
    assert out.returncode == 2, out.stderr
    assert out.stderr.strip().startswith("athome: error: --seed must be between 0 and ")
    assert len(out.stderr.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == []
