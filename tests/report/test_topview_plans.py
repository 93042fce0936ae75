"""Issue 6: the report's top view draws the planned paths (``nav_plan`` events)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from report_trace_fixtures import trial_records, write_lines

from executive import events
from executive.topview import topview_figure
from executive.trace_reader import load_trace


def test_topview_draws_every_planned_path(tmp_path: Path) -> None:
    recs = trial_records()
    plans = [
        {"k": "event", "t": 4.1, "e": events.NAV_PLAN,
         "d": {"why": "start", "length_m": 3.0, "cost_m": 3.5, "goal": [3.0, 4.5, 0.0],
               "path": [[1.0, 4.5], [2.0, 4.6], [3.0, 4.5]]}},
        {"k": "event", "t": 6.0, "e": events.NAV_PLAN,
         "d": {"why": "replan: a person on the path ahead", "length_m": 2.0, "cost_m": 2.4,
               "goal": [3.0, 4.5, 0.0], "path": [[2.0, 4.0], [2.5, 3.5], [3.0, 4.5]]}},
    ]  # fmt: skip
    for p in plans:
        recs.insert(-1, p)
    fig = topview_figure(load_trace(write_lines(tmp_path, recs)))
    (legend,) = fig.legends
    assert "planned path" in [t.get_text() for t in legend.get_texts()]
    drawn = [ln.get_xydata() for ln in fig.axes[0].get_lines()]
    for p in plans:
        want = np.array(p["d"]["path"])
        assert any(d.shape == want.shape and np.allclose(d, want) for d in drawn)
    plain = topview_figure(load_trace(write_lines(tmp_path / "plain", trial_records())))
    assert "planned path" not in [t.get_text() for t in plain.legends[0].get_texts()]
