"""``athome run --record`` and ``athome replay``: which record dirs are used, refused or
replaced, and what a full disk, a crash in the task or a broken runner leave behind.

Most cases call the CLI's ``main`` in this process (faults by monkeypatching); the two
that check a whole process's stderr (no traceback from logging either) run it as a child
with the faults of cli_faults.py."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from executive import cli
from executive.trace_reader import MAX_NESTING, load_trace
from tests.cli import cli_faults
from tests.executive.disk_full import FullDisk

ROOT = Path(__file__).resolve().parents[2]
FAULTS = Path(__file__).with_name("cli_faults.py")
OURS = ("trace.jsonl", "report.md", "report.html", "topview.png")


@dataclass
class Out:
    returncode: int
    stdout: str
    stderr: str


def athome(*args: str) -> Out:
    """The CLI in this process, as ``athome ARGS`` (stdout and stderr captured)."""
    import contextlib
    import io

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(list(args))
    return Out(code, out.getvalue(), err.getvalue())


def athome_child(fault: str, marker: Path, *args: str) -> subprocess.CompletedProcess[str]:
    cmd = [sys.executable, str(FAULTS), fault, str(marker), "--", *args]
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=120)


def one_line(out: Out | subprocess.CompletedProcess[str]) -> str:
    lines = out.stderr.splitlines()
    assert len(lines) == 1, out.stderr
    assert lines[0].startswith("athome: error: ")
    return lines[0].removeprefix("athome: error: ")


def digest(directory: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in directory.iterdir()}


RUN = ("run", "inspection", "--seed", "1", "--quiet", "--json", "--record")


def run(rec: Path | str, *extra: str) -> Out:
    return athome(*RUN, str(rec), *extra)


@pytest.fixture
def closed(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> Path:
    """A file that says ``closed`` once the adapter session was closed."""
    marker = tmp_path / "closed"
    monkeypatch.setattr(cli, "load_adapter", cli.load_adapter)
    cli_faults.watch_close(marker)
    return marker


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One recorded seed-1 trial (trials are deterministic per seed); copy before changing."""
    rec = tmp_path_factory.mktemp("recorded") / "run"
    out = run(rec)
    assert out.returncode == 0, out.stderr
    return rec


def copy_run(recorded: Path, to: Path) -> Path:
    to.mkdir(parents=True)
    for p in recorded.iterdir():
        (to / p.name).write_bytes(p.read_bytes())
    return to


# which record dirs are refused ---------------------------------------------------------------
def test_unusable_record_paths_are_one_line_and_exit_2(tmp_path: Path) -> None:
    afile = tmp_path / "notes.txt"
    afile.write_text("mine")
    cases = {
        "": "--record: empty path; give a directory",
        str(afile): f"--record: {afile}: is not a directory; give a directory to record into",
        str(
            afile / "sub"
        ): f"--record: {afile}/sub: cannot create the record dir (Not a directory)",
    }
    for path, message in cases.items():
        out = run(path)
        assert out.returncode == 2, out
        assert one_line(out) == message
        assert out.stdout == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]
    assert afile.read_text() == "mine"


@pytest.mark.parametrize("name", OURS)
def test_a_dir_holding_anything_of_ours_is_refused_untouched(tmp_path: Path, name: str) -> None:
    """An old report.md / report.html / topview.png was silently overwritten."""
    rec = tmp_path / "run"
    rec.mkdir()
    (rec / name).write_text("from an earlier run\n")
    (rec / "notes.txt").write_text("mine")
    before = digest(rec)
    out = run(rec)
    assert out.returncode == 2, out
    assert one_line(out) == (
        f"--record: {rec}: already holds {name} of a recorded run; use another directory, "
        "or --force to replace them"
    )
    assert digest(rec) == before


def test_force_replaces_our_files_and_keeps_the_others(tmp_path: Path) -> None:
    rec = tmp_path / "run"
    rec.mkdir()
    for name in OURS:
        (rec / name).write_text("old\n")
    (rec / "notes.txt").write_text("mine")
    out = run(rec, "--force")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout.splitlines()[-1])["error"] is None
    assert (rec / "notes.txt").read_text() == "mine"
    assert load_trace(rec).complete
    assert all((rec / name).read_bytes() != b"old\n" for name in OURS)
    assert sorted(p.name for p in rec.iterdir()) == sorted([*OURS, "notes.txt"])


def test_an_empty_trace_says_how_to_recover(tmp_path: Path) -> None:
    """A SIGKILL before the first flush left a 0-byte trace that blocked the dir for good."""
    rec = tmp_path / "run"
    rec.mkdir()
    (rec / "trace.jsonl").touch()
    out = run(rec)
    assert out.returncode == 2
    assert one_line(out) == (
        f"--record: {rec}: holds an empty trace.jsonl (a run killed before it recorded "
        "anything); delete it, or pass --force to record over it"
    )
    replay = athome("replay", str(rec))
    assert replay.returncode == 2
    assert "empty trace (the run was killed before it recorded anything)" in one_line(replay)
    assert run(rec, "--force").returncode == 0
    assert load_trace(rec).complete


def test_a_read_only_record_dir_is_one_line_and_exit_2(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """chmod makes the dir read-only for a normal user; as root (who may write anyway) the
    fault makes creating a file in it fail with EACCES, as on a read-only mount."""
    rec = tmp_path / "ro"
    rec.mkdir()
    rec.chmod(0o555)
    monkeypatch.setattr(os, "open", os.open)
    cli_faults.install(f"read-only:{rec}")
    try:
        out = run(rec)
    finally:
        rec.chmod(0o755)
    assert out.returncode == 2, out
    assert one_line(out) == f"--record: {rec}: cannot write there (Permission denied)"
    assert list(rec.iterdir()) == []


# replay ------------------------------------------------------------------------------------
def test_replay_takes_the_run_directory_only(tmp_path: Path, recorded: Path) -> None:
    """``athome replay FILE`` wrote report.md/html and topview.png beside any file."""
    rec = copy_run(recorded, tmp_path / "run")
    moved = tmp_path / "elsewhere" / "t.jsonl"
    moved.parent.mkdir()
    moved.write_bytes((rec / "trace.jsonl").read_bytes())
    for target in (moved, rec / "trace.jsonl"):
        out = athome("replay", str(target))
        assert out.returncode == 2
        assert one_line(out) == (
            f"{target}: is a file; athome replay takes the directory a run recorded into "
            "(the one holding trace.jsonl)"
        )
    assert sorted(p.name for p in moved.parent.iterdir()) == ["t.jsonl"]
    out = athome("replay", str(tmp_path / "nowhere"))
    assert out.returncode == 2 and "nowhere: does not exist; athome replay takes" in one_line(out)
    assert athome("replay", "").returncode == 2


def test_replay_of_a_deeply_nested_line_is_one_line_and_exit_2(
    tmp_path: Path, recorded: Path
) -> None:
    rec = copy_run(recorded, tmp_path / "run")
    lines = (rec / "trace.jsonl").read_text().splitlines()
    deep = '{"k":"event","t":1.0,"e":"x","d":{"v":' + "[" * 100_000 + "]" * 100_000 + "}}"
    (rec / "trace.jsonl").write_text("\n".join([*lines[:3], deep, *lines[3:]]) + "\n")
    out = athome("replay", str(rec))
    assert out.returncode == 2, out
    assert one_line(out) == (
        f"{rec / 'trace.jsonl'}:4: JSON nested deeper than {MAX_NESTING} levels "
        "(not a trace athome wrote)"
    )


# a full disk -------------------------------------------------------------------------------
def check_json_line(out: subprocess.CompletedProcess[str], error_names: str) -> dict:  # type: ignore[type-arg]
    line = json.loads(out.stdout.splitlines()[-1])
    assert line["outcome"] == "SUCCESS" and line["score"] == 300  # the trial itself went on
    assert error_names in line["error"] and "No space left on device" in line["error"]
    return line


def test_full_disk_while_recording(tmp_path: Path) -> None:
    """Was exit 1 with two tracebacks; now one line naming the trace, a readable trace and
    the --json line with the outcome and an error field (a child process: its whole stderr)."""
    rec = tmp_path / "run"
    marker = tmp_path / "closed"
    out = athome_child(f"full-disk:{rec}:6000", marker, *RUN, str(rec))
    assert out.returncode == 1
    assert one_line(out) == (
        f"{rec / 'trace.jsonl'}: No space left on device; recording stopped there, the trace "
        f"before it is readable; no report written (free some space, then athome replay {rec})"
    )
    check_json_line(out, str(rec / "trace.jsonl"))
    assert (rec / "trace.jsonl").stat().st_size == 6000
    trace = load_trace(rec)  # everything before the failure, the cut last line dropped
    assert trace.meta["seed"] == 1 and trace.arena is not None and not trace.complete
    assert [w for w in trace.warnings if "truncated last line" in w]
    assert sorted(p.name for p in rec.iterdir()) == ["trace.jsonl"]
    assert marker.read_text() == "closed"


@pytest.mark.parametrize("failing", ["report.md", "report.html"])
def test_full_disk_while_writing_reports(
    tmp_path: Path, recorded: Path, failing: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Was: no file named, a half-written report.html and no --json line."""
    trace_bytes = (recorded / "trace.jsonl").stat().st_size
    md_bytes = (recorded / "report.md").stat().st_size
    free = trace_bytes + (100 if failing == "report.md" else md_bytes + 5000)
    rec = tmp_path / "run"
    monkeypatch.setattr(os, "write", FullDisk(rec, free).write)
    out = run(rec)
    monkeypatch.undo()
    assert out.returncode == 1
    assert one_line(out) == f"{rec / failing}: cannot write it (No space left on device)"
    line = check_json_line(out, str(rec / failing))
    assert str(rec / "trace.jsonl") not in line["error"]
    assert load_trace(rec).complete  # the trace is whole
    written = sorted(p.name for p in rec.iterdir())
    assert written == (["trace.jsonl"] if failing == "report.md" else ["report.md", "trace.jsonl"])


# crashes -----------------------------------------------------------------------------------
def test_a_crash_in_the_task_still_writes_the_report_and_closes_the_session(
    tmp_path: Path,
) -> None:
    """A child process: its whole stderr is the one line."""
    rec = tmp_path / "run"
    marker = tmp_path / "closed"
    out = athome_child("crash-in-task", marker, *RUN, str(rec))
    assert out.returncode == 1
    assert one_line(out) == "the trial crashed: RuntimeError: boom in the task"
    line = json.loads(out.stdout.splitlines()[-1])
    assert line["outcome"] == "FAILURE"
    assert line["reason"] == "aborted: RuntimeError: boom in the task"
    assert line["error"] == "the trial crashed: RuntimeError: boom in the task"
    assert marker.read_text() == "closed"
    report = (rec / "report.md").read_text()
    assert "FAILURE" in report and "aborted: RuntimeError: boom in the task" in report
    assert (rec / "topview.png").stat().st_size > 10_000


def test_a_run_killed_mid_trial_leaves_a_trace_that_replays(tmp_path: Path) -> None:
    """SIGKILL after the start: the meta and arena records are flushed at once, so the trace
    replays (incomplete) and the dir is refused as holding a recorded run, not as empty."""
    import signal

    rec = tmp_path / "run"
    cmd = [sys.executable, str(FAULTS), "hang-in-task", str(tmp_path / "closed"), "--",
           *RUN, str(rec)]  # fmt: skip
    child = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, text=True)
    assert child.stdout is not None
    assert child.stdout.readline().strip() == "hanging"
    child.send_signal(signal.SIGKILL)
    child.wait(timeout=30)
    trace = load_trace(rec)
    assert trace.arena is not None and not trace.complete
    out = athome("replay", str(rec))
    assert out.returncode == 0, out.stderr
    assert "incomplete trace (no end record)" in (rec / "report.md").read_text()
    again = run(rec)
    assert again.returncode == 2 and "already holds trace.jsonl, report.md" in one_line(again)


def test_a_runner_that_raises_still_closes_the_session(
    tmp_path: Path, closed: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from executive import runner

    monkeypatch.setattr(runner, "Runner", runner.Runner)
    cli_faults.install("runner-raises")
    rec = tmp_path / "run"
    out = run(rec)
    assert out.returncode == 1
    assert one_line(out) == "the trial crashed: RuntimeError: the runner broke"
    line = json.loads(out.stdout.splitlines()[-1])
    assert (line["outcome"], line["reason"], line["error"]) == (
        "FAILURE",
        "aborted: RuntimeError: the runner broke",
        "the trial crashed: RuntimeError: the runner broke",
    )
    assert closed.read_text() == "closed"
    assert list(rec.iterdir()) == []  # nothing was recorded, so there is no report


def test_fault_helper_sees_every_write(tmp_path: Path) -> None:
    """The full-disk fault must reach the writers (else the tests above prove nothing)."""
    from tests.executive.disk_full import FullDisk

    disk = FullDisk(tmp_path, 10)
    fd = os.open(tmp_path / "f", os.O_WRONLY | os.O_CREAT)
    try:
        assert disk.write(fd, b"0123456789abc") == 10
        with pytest.raises(OSError, match="No space left on device"):
            disk.write(fd, b"x")
    finally:
        os.close(fd)
    assert (tmp_path / "f").read_bytes() == b"0123456789"


def test_log_records_are_one_line_without_a_traceback() -> None:
    """The runner logs a failed tree setup with log.exception; the CLI's handler prints it
    as one line (a traceback went to stderr before)."""
    import logging

    try:
        raise ValueError("bad\nparameter")
    except ValueError:
        record = logging.LogRecord("executive.runner", logging.ERROR, __file__, 1,
                                   "setting up the %s tree failed", ("inspection",),
                                   sys.exc_info())  # fmt: skip
    assert cli._OneLine().format(record) == (
        "athome: error: setting up the inspection tree failed (ValueError: bad parameter)"
    )


def test_replay_on_a_full_disk_names_the_report(
    tmp_path: Path, recorded: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    rec = copy_run(recorded, tmp_path / "run")
    (rec / "report.md").write_text("old report\n")
    before = digest(rec)
    monkeypatch.setattr(os, "write", FullDisk(rec, 0).write)
    out = athome("replay", str(rec))
    monkeypatch.undo()
    assert out.returncode == 1
    assert one_line(out) == f"{rec / 'report.md'}: cannot write it (No space left on device)"
    assert digest(rec) == before  # the old reports are whole, no temporary file is left
