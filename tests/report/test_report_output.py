"""report: markdown, HTML and top-view PNG rebuilt from a synthetic trace."""

from __future__ import annotations

import base64
import re
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest
from report_trace_fixtures import ARENA, END, SAID_SCRIPT, SHEET, trial_records, write_lines

from executive.report import md_escape, report_html, report_text, topview_png, write_report
from executive.trace_reader import load_trace

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_write_report_writes_all_files(trial_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    paths = write_report(load_trace(trial_dir), out)
    assert paths == [out / "report.md", out / "report.html", out / "topview.png"]
    assert all(p.is_file() and p.stat().st_size > 0 for p in paths)


def test_formats_select_files(trial_dir: Path, tmp_path: Path) -> None:
    paths = write_report(load_trace(trial_dir), tmp_path, formats=("md",))
    assert paths == [tmp_path / "report.md"]
    assert not (tmp_path / "topview.png").exists()
    assert "![top view]" not in (tmp_path / "report.md").read_text(encoding="utf-8")
    with pytest.raises(ValueError, match="unknown report format"):
        write_report(load_trace(trial_dir), tmp_path, formats=("pdf",))


def test_markdown_content(trial_dir: Path) -> None:
    md = report_text(load_trace(trial_dir))
    assert md.startswith("# inspection (all) — scenario flat_small, seed 7\n")
    assert "**Outcome:** FAILURE — NavigateTo failed: exit blocked" in md
    assert "**Score:** 170 / 300" in md
    for item in END["items"]:
        row = re.search(rf"^\| {item['id']} \| {item['kind']} \| (\d+) \| (\S+) \| (.*) \|$", md,
                        re.MULTILINE)  # fmt: skip
        assert row is not None, item["id"]
        assert int(row.group(1)) == item["count"]
        assert int(row.group(2).replace("+", "")) == item["points"]
        assert row.group(3) == md_escape(item["what"])
    assert "| total |  |  | 170 |  |" in md
    # the timeline: steps with their times, failures with reasons, in time order
    assert "| 0:04.0 | go to the inspection point | step “go to the inspection point” begins" in md
    assert "NavigateTo failed: exit blocked" in md
    assert "Recover failed: no recovery left" in md
    assert md.index("0:15.5") < md.index("0:22.0") < md.index("0:38.0")
    # counts and timing
    assert "| Said | 2 |" in md
    assert "| Heard | 2 (1 with nothing heard) |" in md
    assert "| Collisions | 1 |" in md
    assert "| Navigation goals | 2 |" in md
    assert "| Sim time | 40.0 s |" in md
    assert "| Wall time | 10.0 s |" in md
    assert "| Real-time factor | 4.00× |" in md


def test_markdown_escapes_said_text(trial_dir: Path) -> None:
    md = report_text(load_trace(trial_dir))
    assert "<script>" not in md
    assert "\\<script\\>" in md
    # a "|" in a said text must not split the table row
    row = next(line for line in md.splitlines() if "welcome" in line)
    assert row.count(" | ") == 2  # three cells: time, step, what happened


def test_html_escapes_and_embeds_png(trial_dir: Path, tmp_path: Path) -> None:
    write_report(load_trace(trial_dir), tmp_path)
    page = (tmp_path / "report.html").read_text(encoding="utf-8")
    assert "<script>" not in page
    assert "&lt;script&gt;alert(&#x27;x&#x27;)&lt;/script&gt; &amp; welcome | friends" in page
    assert SAID_SCRIPT not in page
    assert "<style>" in page and "<link" not in page  # inline CSS, nothing external
    m = re.search(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', page)
    assert m is not None
    embedded = base64.b64decode(m.group(1))
    assert embedded.startswith(PNG_MAGIC)
    assert embedded == (tmp_path / "topview.png").read_bytes()
    assert '<span class="outcome FAILURE">FAILURE</span>' in page
    for item in END["items"]:
        assert f"<td>{item['id']}</td>" in page


def test_html_escapes_names_everywhere(tmp_path: Path) -> None:
    recs = trial_records()
    recs[0] = {**recs[0], "task": "<b>task</b>", "scenario": "a&b"}
    page = report_html(load_trace(write_lines(tmp_path, recs)))
    assert "<b>task</b>" not in page
    assert "&lt;b&gt;task&lt;/b&gt;" in page and "a&amp;b" in page


def test_png_is_valid_and_plausible(trial_dir: Path, tmp_path: Path) -> None:
    write_report(load_trace(trial_dir), tmp_path, formats=("png",))
    data = (tmp_path / "topview.png").read_bytes()
    assert data.startswith(PNG_MAGIC)
    img = mpimg.imread(tmp_path / "topview.png")
    assert img.shape[2] in (3, 4)
    assert abs(img.shape[1] - 880) <= 2 and abs(img.shape[0] - 660) <= 2  # 8 x 6 in at 110 dpi
    # something was drawn: many distinct colours, not a blank canvas
    assert len({tuple(px) for px in img[::7, ::7, :3].reshape(-1, 3).round(2)}) > 50


def test_png_draws_door_state_at_end(tmp_path: Path) -> None:
    """The entrance ends closed (red) and the kitchen door stays open (green)."""
    recs = [r for r in trial_records() if r.get("e") not in ("truth", "robot_pose")]
    door = {"name": "d", "a": [0.0, 0.0], "b": [10.0, 0.0], "open": False}
    empty = {key: [] for key in ("people", "rooms", "furniture", "locations", "walls")}
    recs[1] = {**ARENA, **empty, "doors": [door]}
    recs = [r for r in recs if r.get("e") != "door"]
    recs.insert(-1, {"k": "event", "t": 39.0, "e": "door", "d": {"door": "d", "open": True}})
    img_open = _rgb(topview_png(load_trace(write_lines(tmp_path / "a", recs))), tmp_path / "a.png")
    recs[-2] = {"k": "event", "t": 39.0, "e": "door", "d": {"door": "d", "open": False}}
    img_closed = _rgb(
        topview_png(load_trace(write_lines(tmp_path / "b", recs))), tmp_path / "b.png"
    )
    green, red = (0x2C, 0xA0, 0x2C), (0xD6, 0x27, 0x28)
    assert _count(img_open, green) > 200 and _count(img_closed, green) < _count(img_open, green)
    assert _count(img_closed, red) > _count(img_open, red) + 200


def _rgb(png: bytes, path: Path) -> np.ndarray:
    """The PNG as an (H, W, 3) int array of 0..255."""
    path.write_bytes(png)
    return (mpimg.imread(path)[:, :, :3] * 255).round().astype(int)


def _count(img: np.ndarray, colour: tuple[int, int, int]) -> int:
    """Pixels within 6 levels of ``colour``."""
    return int(((abs(img - colour) <= 6).all(axis=2)).sum())


def test_incomplete_trace_is_reported(tmp_path: Path) -> None:
    trace = load_trace(write_lines(tmp_path, trial_records(with_end=False)))
    paths = write_report(trace, tmp_path)
    md = (tmp_path / "report.md").read_text(encoding="utf-8")
    assert "incomplete trace (no end record)" in md
    assert "**Score:** unknown / 300" in md
    assert "add up to +170" in md  # the score events that did make it into the trace
    for item in SHEET["items"]:  # zeros from the meta score sheet
        assert f"| {item['id']} | {item['kind']} | 0 | 0 |" in md
    assert "| Wall time | — (incomplete trace (no end record)) |" in md
    html_page = (tmp_path / "report.html").read_text(encoding="utf-8")
    assert "INCOMPLETE" in html_page and "incomplete trace (no end record)" in html_page
    assert (tmp_path / "topview.png") in paths
    assert mpimg.imread(tmp_path / "topview.png").shape[0] > 600


def test_truncated_trace_report_lists_warning(tmp_path: Path) -> None:
    file = write_lines(tmp_path, trial_records(with_end=False), tail='{"k":"end","t":40.0,"outc')
    md = report_text(load_trace(file))
    assert "## Warnings" in md
    assert "truncated last line ignored" in md
    assert "incomplete trace (no end record)" in md


def test_arena_less_trace_still_draws(tmp_path: Path) -> None:
    """A real robot: no arena record, no ground truth, only the robot's belief."""
    recs = [r for r in trial_records() if r["k"] != "arena" and r.get("e") != "truth"]
    recs.insert(3, {"k": "event", "t": 0.5, "e": "robot_pose",
                    "d": {"x_m": 0.0, "y_m": 0.0, "theta_rad": 0.0}})  # fmt: skip
    trace = load_trace(write_lines(tmp_path, recs))
    assert trace.arena is None
    paths = write_report(trace, tmp_path)
    assert len(paths) == 3
    assert mpimg.imread(tmp_path / "topview.png").shape[1] > 800


def test_no_timeline_entries(tmp_path: Path) -> None:
    recs = [r for r in trial_records() if r["k"] in ("meta", "arena", "end")]
    md = report_text(load_trace(write_lines(tmp_path, recs)))
    assert "Nothing happened" in md
    assert "| Said | 0 |" in md
