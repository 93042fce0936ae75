"""athome's pytest plugin, registered through the ``pytest11`` entry point.

- ``athome_trial``: a fixture that runs trials (:func:`athome.testing.run_trial`) recorded
  under the test's temporary directory (or ``--athome-record DIR``), with the test's seed;
  when the test fails, the report lists every trial it ran with the command that reruns it
  alone (``athome run ... --record DIR``) and the pytest command that reruns that seed.
- ``athome_seed``: a test taking this argument runs once per seed of ``--athome-seeds SPEC``
  (``1-20``, ``1,3,7-9``), else of its ``@pytest.mark.athome_seeds(SPEC)``, else seed 1.
- at the end of the run, one line per trial of each failed test, with its rerun command;
- ``--athome-update-golden``: ``athome_trial.golden(trial, path)`` records the golden trace
  instead of comparing against it.

Importing this module is cheap (pytest loads it in every run); the simulator is imported
only when a trial runs.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

if TYPE_CHECKING:
    from athome.testing.trial import Trial

_TRIALS = pytest.StashKey[list["Trial"]]()
_FAILED = pytest.StashKey[list[tuple[str, "Trial"]]]()


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("athome", "athome trial replays")
    group.addoption("--athome-seeds", metavar="SPEC", default=None,
                    help="seeds for tests taking athome_seed, e.g. 1-20 or 1,3,7-9")  # fmt: skip
    group.addoption("--athome-record", metavar="DIR", default=None,
                    help="keep trial record dirs under DIR (default: pytest tmp dirs)")  # fmt: skip
    group.addoption("--athome-update-golden", action="store_true", default=False,
                    help="record golden traces instead of comparing against them")  # fmt: skip


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers",
        "athome_seeds(spec): the seeds of a test taking athome_seed (--athome-seeds overrides)",
    )
    spec = config.getoption("athome_seeds", None)
    if spec is not None:
        from athome.testing.seeds import seeds

        try:
            seeds(spec)
        except ValueError as exc:
            raise pytest.UsageError(f"--athome-seeds: {exc}") from None


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    if "athome_seed" not in metafunc.fixturenames:
        return
    from athome.testing.seeds import seed_ids, seeds

    spec: Any = metafunc.config.getoption("athome_seeds", None)
    if spec is None:
        marker = metafunc.definition.get_closest_marker("athome_seeds")
        if marker is not None:
            spec = marker.args[0] if len(marker.args) == 1 else list(marker.args)
        else:
            spec = 1
    try:
        values = seeds(spec)
    except ValueError as exc:
        raise pytest.UsageError(f"{metafunc.definition.nodeid}: athome_seeds: {exc}") from None
    metafunc.parametrize("athome_seed", values, ids=seed_ids(values))


class TrialRunner:
    """What the ``athome_trial`` fixture gives: call it like :func:`run_trial`."""

    def __init__(self, request: pytest.FixtureRequest, base: Path) -> None:
        self._request = request
        self._base = base
        self.trials: list[Trial] = []

    def _seed(self) -> int:
        if "athome_seed" in self._request.fixturenames:
            return int(self._request.getfixturevalue("athome_seed"))
        return 1

    def __call__(self, task: Any, scenario: Any = None, *, seed: int | None = None,
                 **options: Any) -> Trial:  # fmt: skip
        """Run a trial (``seed`` defaults to the test's ``athome_seed``, else 1)."""
        from athome.testing.trial import run_trial

        seed = self._seed() if seed is None else seed
        name = task if isinstance(task, str) else task.name
        record = self._base / f"{name}-seed{seed}"
        n = 1
        while record.exists():
            n += 1
            record = self._base / f"{name}-seed{seed}-{n}"
        trial = run_trial(task, scenario, seed=seed, record=record, **options)
        self.trials.append(trial)
        self._request.node.stash.setdefault(_TRIALS, []).append(trial)
        return trial

    def golden(self, trial: Trial, path: Path | str, **tolerances: Any) -> None:
        """``trial.assert_same_decisions(path)``, or record it with ``--athome-update-golden``."""
        update = bool(self._request.config.getoption("athome_update_golden"))
        trial.assert_same_decisions(Path(path), update=update, **tolerances)


def _record_base(request: pytest.FixtureRequest, tmp_path: Path) -> Path:
    root = request.config.getoption("athome_record", None)
    if root is None:
        return tmp_path
    safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", request.node.nodeid).strip("_")
    base = Path(root) / safe
    base.mkdir(parents=True, exist_ok=True)
    return base


@pytest.fixture
def athome_trial(request: pytest.FixtureRequest, tmp_path: Path) -> TrialRunner:
    """Runs trials for this test; see :class:`TrialRunner`."""
    return TrialRunner(request, _record_base(request, tmp_path))


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo[None]) -> Any:
    report = yield
    if report.when == "call" and report.failed:
        trials = item.stash.get(_TRIALS, [])
        if trials:
            report.sections.append(("athome trials", _trial_lines(item, trials)))
            failed = item.config.stash.setdefault(_FAILED, [])
            failed.extend((item.nodeid, t) for t in trials)
    return report


def pytest_terminal_summary(terminalreporter: Any, exitstatus: int, config: pytest.Config) -> None:
    """One line per trial of a failed test: the test, the seed and the command rerunning it."""
    failed = config.stash.get(_FAILED, [])
    if not failed:
        return
    terminalreporter.write_sep("=", "athome: trials of failed tests (rerun one alone)")
    for nodeid, t in failed:
        terminalreporter.write_line(f"{nodeid}: {t.task} seed {t.seed}: {t.rerun_command}")


def _trial_lines(item: pytest.Item, trials: list[Trial]) -> str:
    lines = []
    for t in trials:
        try:
            result = f"{t.outcome} {t.score}/{t.max_score}"
        except AssertionError:
            result = "no end record"
        lines += [
            f"{t.task} seed {t.seed}: {result}",
            f"  rerun alone: {t.rerun_command}",
            f"  this trial: {t.trace.path}",
        ]
    seeds = sorted({t.seed for t in trials})
    rerun = ["pytest", item.nodeid]
    if "athome_seed" in getattr(item, "fixturenames", ()):
        rerun += ["--athome-seeds", ",".join(map(str, seeds))]
    lines.append(f"rerun this test: {shlex.join(rerun)}")
    return "\n".join(lines)
