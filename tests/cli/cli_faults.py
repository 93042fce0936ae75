"""Faults injected into a child ``athome`` process (see test_cli_record.py).

``python tests/cli/cli_faults.py FAULT MARKER -- ATHOME_ARGS...`` installs FAULT, writes
``closed`` into the file MARKER when the adapter session is closed, and runs the CLI's main:

- ``full-disk:DIR:BYTES``: writes into DIR fail with ENOSPC after BYTES bytes;
- ``crash-in-task``: the task's tree raises RuntimeError on its 20th tick;
- ``hang-in-task``: the tree prints ``hanging`` on its 20th tick and sleeps (to be killed);
- ``runner-raises``: constructing the Runner raises RuntimeError;
- ``read-only:DIR``: creating a file in DIR fails with EACCES (a read-only mount; root
  ignores a directory's mode bits).
"""

from __future__ import annotations

import dataclasses
import errno
import os
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import py_trees  # noqa: E402

from executive import cli, runner  # noqa: E402
from executive.task import TaskContext, TaskDefinition  # noqa: E402
from tests.executive.disk_full import FullDisk  # noqa: E402


class Crash(py_trees.behaviour.Behaviour):
    """Raises (or, with ``hang``, prints ``hanging`` and sleeps for good) on tick 20."""

    def __init__(self, hang: bool = False) -> None:
        super().__init__("Crash on tick 20")
        self.ticks = 0
        self.hang = hang

    def update(self) -> py_trees.common.Status:
        self.ticks += 1
        if self.ticks >= 20:
            if self.hang:
                print("hanging", flush=True)
                time.sleep(3600)
            raise RuntimeError("boom in the task")
        return py_trees.common.Status.RUNNING


def crashing(task: TaskDefinition, hang: bool = False) -> TaskDefinition:
    def build(ctx: TaskContext) -> py_trees.behaviour.Behaviour:
        return py_trees.composites.Parallel(
            "Crashing task",
            policy=py_trees.common.ParallelPolicy.SuccessOnAll(),
            children=[task.build_tree(ctx), Crash(hang)],
        )

    return dataclasses.replace(task, build_tree=build)


def watch_close(marker: Path) -> None:
    real = cli.load_adapter

    def load(name: str) -> Any:
        factory = real(name)

        def make(options: Any) -> Any:
            session = factory(options)
            close = session.close

            def closing() -> None:
                marker.write_text("closed")
                close()

            session.close = closing
            return session

        return make

    cli.load_adapter = load  # type: ignore[assignment]


def install(fault: str) -> None:
    if fault.startswith("full-disk:"):
        _, directory, free = fault.split(":")
        FullDisk(Path(directory), int(free)).install()
    elif fault in ("crash-in-task", "hang-in-task"):
        real = cli.load_task
        hang = fault == "hang-in-task"
        cli.load_task = lambda name: crashing(real(name), hang)  # type: ignore[assignment]
    elif fault == "runner-raises":

        def broken(*args: object, **kwargs: object) -> None:
            raise RuntimeError("the runner broke")

        runner.Runner = broken  # type: ignore[assignment,misc]
    elif fault.startswith("read-only:"):
        directory = os.path.realpath(fault.split(":", 1)[1]) + os.sep
        real_open = os.open

        def open_(path: Any, flags: int, *args: Any, **kwargs: Any) -> int:
            dir_fd = kwargs.get("dir_fd")
            full = os.path.join(f"/proc/self/fd/{dir_fd}", path) if dir_fd else path
            creates = flags & os.O_CREAT or flags & os.O_TMPFILE == os.O_TMPFILE
            if creates and (os.path.realpath(full) + os.sep).startswith(directory):
                raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(path))
            return real_open(path, flags, *args, **kwargs)

        os.open = open_  # type: ignore[assignment]
    else:
        raise SystemExit(f"unknown fault {fault!r}")


if __name__ == "__main__":
    fault, marker, sep, *argv = sys.argv[1:]
    assert sep == "--"
    watch_close(Path(marker))
    install(fault)
    sys.exit(cli.main(argv))
