"""``athome eval`` through its command line: a scenario lacking what the task needs is one error
line naming the file and what is missing (exit 2, no trial run); ``--json`` prints the JSON
object last."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from athome.testing import derive, load, write_scenario
from executive.cli import main

ROOT = Path(__file__).resolve().parents[2]
MINIMAL = ROOT / "tests" / "sim" / "data" / "minimal.yaml"


def _athome(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "executive", *args],
        capture_output=True, text=True, cwd=ROOT, timeout=600, check=False,
    )  # fmt: skip


def test_a_valid_scenario_without_host_guests_or_places_is_refused_before_any_trial() -> None:
    got = _athome("eval", "receptionist", "--scenario", str(MINIMAL), "--trials", "2", "--json")
    assert got.returncode == 2, got.stderr
    err = got.stderr.strip().splitlines()
    assert len(err) == 1, err
    for what in ("minimal.yaml", "1 host (has 0)", "2 guests (has 0)", "location 'entrance'"):
        assert what in err[0], err[0]
    assert got.stdout.strip() == ""  # no trial ran, no JSON


def test_a_location_named_by_a_parameter_must_be_on_the_map(capsys) -> None:  # noqa: ANN001
    code = main(["eval", "receptionist", "--rules", "2025", "--trials", "1",
                 "--param", "beverage_spot=cellar"])  # fmt: skip
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "apartment" in err[0] and "location 'cellar'" in err[0], err


def test_the_json_object_is_printed_last_for_a_tiny_campaign(tmp_path: Path) -> None:
    short = derive(load("apartment"), {"trial": {"time_limit_s": 20.0}})
    path = write_scenario(short, tmp_path / "tiny.yaml")
    got = _athome("eval", "receptionist", "--rules", "2025", "--scenario", str(path),
                  "--trials", "1", "--json")  # fmt: skip
    assert got.returncode == 0, got.stderr
    last = got.stdout.strip().splitlines()[-1]
    summary = json.loads(last)
    assert summary["task"] == "receptionist" and summary["rules"] == "2025"
    assert summary["trials"] == 1 and summary["crashes"] == 0
    assert set(summary["items"]) >= {"offer_seat", "shared_interest", "wrong_info"}
