"""Where campaign trials run: an :class:`Executor` takes jobs and yields their records as
they finish, in any order.

- :class:`LocalExecutor` (``--backend local``, the default): a pool of ``workers`` processes
  on this machine (``concurrent.futures`` with the ``spawn`` start method, each worker with
  one BLAS/OpenMP thread so ``workers`` trials use ``workers`` cores).
- :class:`RayExecutor` (``--backend ray``, ``pip install athome[ray]``): Ray tasks of one CPU
  each, on the cluster named by ``RAY_ADDRESS`` if set, else on a local Ray instance of
  ``workers`` CPUs started for the campaign (about 10 s to start on this machine).

A job that raises inside the trial comes back as a ``CRASH`` record from
:func:`athome.campaign.trial.run_job`; a worker that dies (killed, out of memory) is turned
into a ``CRASH`` record here. Either way the campaign goes on.
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterator, Sequence
from typing import Any, Protocol

from athome.campaign.trial import CRASH, TrialJob, run_job

BACKENDS = ("local", "ray")
ONE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


class ExecutorError(RuntimeError):
    """A backend cannot start (Ray not installed, no cluster at RAY_ADDRESS...)."""


class Executor(Protocol):
    name: str

    def run(self, jobs: Sequence[TrialJob]) -> Iterator[tuple[int, dict[str, Any]]]:
        """Run every job; yield ``(index in jobs, record)`` as each finishes."""
        ...

    def close(self) -> None: ...


def _lost(job: TrialJob, why: str) -> dict[str, Any]:
    return {
        "seed": job.seed, "outcome": CRASH, "reason": f"worker lost: {why}", "score": 0,
        "max_score": None, "attainable_points": None, "items": {}, "sim_time_s": None,
        "wall_s": None,
    }  # fmt: skip


def _one_thread() -> None:
    os.environ.update(ONE_THREAD)


class LocalExecutor:
    """Trials in ``workers`` local processes."""

    name = "local"

    def __init__(self, workers: int) -> None:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        self.workers = workers
        self._pool = ProcessPoolExecutor(
            max_workers=workers,
            mp_context=multiprocessing.get_context("spawn"),
            initializer=_one_thread,
        )

    def run(self, jobs: Sequence[TrialJob]) -> Iterator[tuple[int, dict[str, Any]]]:
        from concurrent.futures import as_completed

        futures = {self._pool.submit(run_job, job): i for i, job in enumerate(jobs)}
        for fut in as_completed(futures):
            i = futures[fut]
            try:
                yield i, fut.result()
            except Exception as exc:  # BrokenProcessPool: the worker died
                yield i, _lost(jobs[i], f"{type(exc).__name__}: {exc}")

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


class RayExecutor:
    """Trials as Ray tasks (one CPU each)."""

    name = "ray"

    def __init__(self, workers: int, *, address: str | None = None) -> None:
        try:
            import ray
        except ImportError as exc:
            raise ExecutorError(
                "--backend ray needs Ray: pip install 'athome[ray]' (or pip install ray)"
            ) from exc
        self._ray = ray
        self.workers = workers
        address = address if address is not None else os.environ.get("RAY_ADDRESS")
        self._started_here = not ray.is_initialized()
        t0 = time.perf_counter()
        if self._started_here:
            try:
                if address:
                    ray.init(address=address, log_to_driver=False)
                else:
                    ray.init(
                        num_cpus=workers, include_dashboard=False, log_to_driver=False,
                        runtime_env={"env_vars": ONE_THREAD},
                    )  # fmt: skip
            except Exception as exc:
                raise ExecutorError(f"--backend ray: cannot start Ray: {exc}") from exc
        self.start_s = time.perf_counter() - t0
        self._remote = ray.remote(num_cpus=1, max_retries=0)(run_job)

    def run(self, jobs: Sequence[TrialJob]) -> Iterator[tuple[int, dict[str, Any]]]:
        ray = self._ray
        refs = {self._remote.remote(job): i for i, job in enumerate(jobs)}
        pending = list(refs)
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                i = refs[ref]
                try:
                    yield i, ray.get(ref)
                except Exception as exc:  # the worker died (RayTaskError, WorkerCrashedError)
                    yield i, _lost(jobs[i], f"{type(exc).__name__}: {exc}".splitlines()[0])

    def close(self) -> None:
        if self._started_here and self._ray.is_initialized():
            self._ray.shutdown()


def executor(backend: str, workers: int) -> Executor:
    """The executor of ``backend`` (one of :data:`BACKENDS`) with ``workers`` workers."""
    if backend == "local":
        return LocalExecutor(workers)
    if backend == "ray":
        return RayExecutor(workers)
    raise ExecutorError(f"unknown backend {backend!r} (known: {', '.join(BACKENDS)})")
