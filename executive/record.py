"""The record dir of a trial: which files athome writes there, the rules for choosing one, and
writing a file so that it is either complete or absent (see docs/trace.md, "Record dirs").
"""

from __future__ import annotations

import os
import secrets
import tempfile
from pathlib import Path

from executive.trace import TRACE_FILE, WriteError, write_all

__all__ = ["RECORD_FILES", "REPORT_FILES", "RecordDirError", "WriteError", "prepare_record_dir",
           "remove_record_files", "write_atomically"]  # fmt: skip

REPORT_FILES = ("report.md", "report.html", "topview.png")
RECORD_FILES = (TRACE_FILE, *REPORT_FILES)
"""Every file of ours in a record dir; a dir holding any of them is not reused unless forced."""


class RecordDirError(ValueError):
    """A record dir that cannot be used; the message names it and says what to do."""


def _exists(path: Path) -> bool:
    return path.exists() or path.is_symlink()


def prepare_record_dir(path: str | Path, *, force: bool = False) -> Path:
    """Check (and create) the record dir ``path`` before a trial records into it.

    Refused with :class:`RecordDirError`: an empty path, a path that is not a directory (or
    cannot be made one), a directory that cannot be written, and a directory holding any of
    :data:`RECORD_FILES` unless ``force`` (then call :func:`remove_record_files` before the
    trial starts, so no old report ever sits beside a new trace).
    """
    text = str(path)
    if not text.strip():
        raise RecordDirError("record dir: the path is empty; give a directory")
    rec = Path(text)
    if _exists(rec):
        if not rec.is_dir():
            raise RecordDirError(f"{rec}: is not a directory; give a directory to record into")
    else:
        try:
            rec.mkdir(parents=True)
        except OSError as exc:
            raise RecordDirError(
                f"{rec}: cannot create the record dir ({exc.strerror or exc})"
            ) from exc
    ours = [name for name in RECORD_FILES if _exists(rec / name)]
    if ours and not force:
        trace = rec / TRACE_FILE
        if ours == [TRACE_FILE] and trace.is_file() and trace.stat().st_size == 0:
            raise RecordDirError(
                f"{rec}: holds an empty {TRACE_FILE} (a run killed before it recorded "
                "anything); delete it, or pass --force to record over it"
            )
        raise RecordDirError(
            f"{rec}: already holds {', '.join(ours)} of a recorded run; use another "
            "directory, or --force to replace them"
        )
    try:
        with tempfile.TemporaryFile(dir=rec):
            pass
    except OSError as exc:
        raise RecordDirError(f"{rec}: cannot write there ({exc.strerror or exc})") from exc
    return rec


def remove_record_files(rec: Path) -> None:
    """Remove every file of :data:`RECORD_FILES` from ``rec`` (``--force``)."""
    for name in RECORD_FILES:
        try:
            (rec / name).unlink(missing_ok=True)
        except OSError as exc:
            raise RecordDirError(f"{rec / name}: cannot remove it ({exc.strerror or exc})") from exc


def write_atomically(path: Path, data: bytes) -> None:
    """Write ``data`` to a temporary file beside ``path``, sync it and rename it over
    ``path``: a reader sees the old file or the whole new one, never a half-written one.
    An error (a full disk) leaves no temporary file and raises :class:`WriteError`."""
    tmp = path.with_name(f".{path.name}.{secrets.token_hex(4)}.tmp")
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC, 0o666)
        try:
            write_all(fd, data)
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise WriteError(f"{path}: cannot write it ({exc.strerror or exc})") from exc
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
