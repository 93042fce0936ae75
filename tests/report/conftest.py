"""Fixtures of the report tests."""

from __future__ import annotations

from pathlib import Path

import pytest
from report_trace_fixtures import trial_records, write_lines


@pytest.fixture
def trial_dir(tmp_path: Path) -> Path:
    """A record dir holding the synthetic trial's trace.jsonl."""
    d = tmp_path / "run"
    write_lines(d, trial_records())
    return d
