"""report: markdown, HTML and top-view PNG rebuilt from a synthetic trace."""

from __future__ import annotations

import base64
import re
from pathlib import Path

import matplotlib.image as mpimg
import pytest
from matplotlib.colors import to_rgba
from report_trace_fixtures import ARENA, END, SAID_SCRIPT, SHEET, trial_records, write_lines

from executive.report import (
    md_escape,
    report_html,
    report_text,
    topview_figure,
    write_report,
)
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
    assert '<span class="outcome FAILURE">FAILURE</span> NavigateTo failed: exit blocked' in page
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


def test_topview_door_colours_follow_door_events(trial_dir: Path) -> None:
    """The entrance opens at 3 s and closes at 35 s: red at the end; the kitchen door stays
    open: green."""
    fig = topview_figure(load_trace(trial_dir))
    ax = fig.axes[0]
    (doors,) = [c for c in ax.collections if c.get_gid() == "doors"]
    colours = [tuple(c) for c in doors.get_colors()]
    assert colours == [to_rgba("#d62728"), to_rgba("#2ca02c")]  # arena order: entrance, kitchen


def test_topview_door_open_at_end_is_green(tmp_path: Path) -> None:
    recs = [r for r in trial_records() if not (r.get("e") == "door" and r["t"] == 35.0)]
    fig = topview_figure(load_trace(write_lines(tmp_path, recs)))
    (doors,) = [c for c in fig.axes[0].collections if c.get_gid() == "doors"]
    assert [tuple(c) for c in doors.get_colors()] == [to_rgba("#2ca02c")] * 2


def test_topview_legend_and_labels(trial_dir: Path) -> None:
    fig = topview_figure(load_trace(trial_dir))
    (legend,) = fig.legends
    labels = [t.get_text() for t in legend.get_texts()]
    for expected in ("wall", "furniture", "named location", "person: Alice", "person: Bob",
                     "robot path", "robot start", "robot end", "navigation goal", "said",
                     "pointed at", "collision", "score (points)"):  # fmt: skip
        assert expected in labels
    ax = fig.axes[0]
    texts = {t.get_text() for t in ax.texts}
    assert {"living room", "kitchen", "bedroom", "couch", "table", "+100", "-30"} <= texts
    assert ax.get_aspect() == 1.0
    assert "FAILURE — score 170 / 300" in fig.get_suptitle()


def test_topview_declutters_names(tmp_path: Path) -> None:
    """A long name on a small chair is dropped; score labels never overlap each other."""
    recs = trial_records()
    chair = {"name": "kitchen_chair_number_4", "kind": "chair",
             "polygon": [[8.0, 3.0], [8.3, 3.0], [8.3, 3.3], [8.0, 3.3]]}  # fmt: skip
    recs[1] = {**ARENA, "furniture": [*ARENA["furniture"], chair]}
    for t in (39.9, 40.0):  # two more scores at the same spot
        recs.insert(-1, {"k": "event", "t": t, "e": "score",
                         "d": {"item": "enter_arena", "points": 100, "note": None}})  # fmt: skip
    fig = topview_figure(load_trace(write_lines(tmp_path, recs)))
    ax = fig.axes[0]
    texts = [t.get_text() for t in ax.texts]
    assert "kitchen_chair_number_4" not in texts
    assert "table" in texts
    renderer = fig.canvas.get_renderer()
    scores = [t.get_window_extent(renderer) for t in ax.texts if t.get_gid() == "label:score"]
    assert len(scores) == 5
    for i, a in enumerate(scores):
        assert not any(a.overlaps(b) for b in scores[i + 1 :])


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


def test_reports_are_replaced_whole_or_not_at_all(
    trial_dir: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Written to a temporary name and renamed: a full disk while writing report.html left
    half a page; now the old file stays, no temporary file is left, and the error names it."""
    import os

    from executive.trace import WriteError
    from tests.executive.disk_full import FullDisk

    out = tmp_path / "out"
    out.mkdir()
    (out / "report.html").write_text("<p>the previous report</p>")
    trace = load_trace(trial_dir)
    monkeypatch.setattr(os, "write", FullDisk(out, 6000).write)
    with pytest.raises(WriteError) as err:
        write_report(trace, out)
    assert str(err.value) == f"{out / 'report.html'}: cannot write it (No space left on device)"
    monkeypatch.undo()
    assert (out / "report.html").read_text() == "<p>the previous report</p>"
    assert sorted(p.name for p in out.iterdir()) == ["report.html", "report.md"]
    assert (out / "report.md").read_text(encoding="utf-8") == report_text(
        trace, image="topview.png"
    )


def test_names_the_font_lacks_fall_back_quietly(tmp_path: Path) -> None:
    """Emoji in a person's, a room's or the scenario's name printed a multi-line matplotlib
    warning per glyph on stderr; a "$" pair in a name was parsed as mathtext (and a bad
    one failed the whole report). Now: "?" for what the font lacks, "$" kept literal."""
    import warnings

    recs = trial_records()
    people = [{"id": "p1", "name": "Anna 🎉🤖", "role": "guest"},
              {"id": "p2", "name": r"Bob $\frac$ 5$", "role": "guest"}]  # fmt: skip
    rooms = [{**ARENA["rooms"][0], "name": "kitchen 🍳"}, *ARENA["rooms"][1:]]
    recs[1] = {**ARENA, "people": people, "rooms": rooms}
    recs[0] = {**recs[0], "scenario": "party 🥳"}
    trace = load_trace(write_lines(tmp_path, recs))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any glyph warning fails the test
        write_report(trace, tmp_path / "out")
        fig = topview_figure(trace)
        fig.canvas.draw()
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "person: Anna ??" in labels and r"person: Bob \$\frac\$ 5\$" in labels
    assert "kitchen ?" in {t.get_text() for t in fig.axes[0].texts}
    assert "party ?" in fig.get_suptitle()
    assert "scenario party 🥳" in (tmp_path / "out" / "report.md").read_text(encoding="utf-8")
