"""Where chunks run: this process, local processes, or a Dask cluster.

An executor maps :func:`~analysis.studies._chunks.run_chunk` over chunk
indices and yields ``(index, table)`` as each finishes, in any order; the
study writes each table as it arrives. A chunk's table depends only on the
configuration and its index, so every executor gives the same tables.

* :class:`LocalExecutor` (default): ``workers`` forked processes (or this
  process, with one worker). The workers ignore Ctrl-C: the parent stops
  them (the chunks in flight are lost, the stored ones kept). With the
  compiled backend the parent runs one member first, so the workers inherit
  the compiled kernels instead of each compiling or loading them.
* :class:`DaskExecutor`: a ``distributed`` scheduler at ``tcp://HOST:PORT``,
  or ``"local"`` for a ``LocalCluster`` of ``workers`` processes started for
  the run. Dask is an optional dependency (``pip install "hybridkit[dask]"``),
  imported only here, only when asked for.
"""

from __future__ import annotations

import dataclasses
import logging
import multiprocessing
import signal
from collections.abc import Iterator, Mapping, Sequence
from concurrent.futures import CancelledError
from typing import Any

import pandas as pd

from analysis.output import signals_deferred
from analysis.studies import _scheduler
from analysis.studies._chunks import run_chunk
from analysis.studies._config import StudyConfig
from analysis.studies._models import BasinModel
from analysis.studies._scheduler import (
    SchedulerError,
    SchedulerLost,
    parse_scheduler,
    probe_scheduler,
)

__all__ = ["DaskExecutor", "LocalExecutor", "SchedulerError", "SchedulerLost", "executor_for"]

#: Why distributed cancels a future when its client loses the scheduler.
CONNECTION_LOST = "scheduler-connection-lost"

Results = Iterator[tuple[int, pd.DataFrame]]

_JOB: tuple | None = None  # what forked workers run, set just before the fork


def _compile_before_forking(config: StudyConfig, models) -> None:
    """Run one member for a few samples here, so that numba compiles the kernels (or loads
    them from its cache on disk) once, in the process the workers are forked from."""
    one = dataclasses.replace(
        config, sampling="grid", grid=(1, 1), headings=1, repeats=1, noise=config.noise[:1],
        sweep=tuple((name, values[:1]) for name, values in config.sweep),
        t_final=min(config.t_final, 0.1), chunk_size=1,
    )  # fmt: skip
    run_chunk(one, 0, models)


def _worker_signals() -> None:
    """In a worker: leave Ctrl-C (SIGINT, sent to the whole process group) to the parent,
    which stops the workers (SIGTERM) and keeps the chunks stored so far; SIGTERM ends
    the worker at once (not the parent's handler, inherited by the fork); both unblocked
    (the parent forks with them held back)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})


def _run_forked(index: int) -> tuple[int, pd.DataFrame]:
    config, models = _JOB
    return index, run_chunk(config, index, models)


class LocalExecutor:
    """Chunks on ``workers`` local processes (forked: the models need no pickling).

    Parameters
    ----------
    workers : int
        Processes, >= 1; with 1 the chunks run in this process, in order.

    Examples
    --------
    >>> LocalExecutor(2).workers
    2
    """

    def __init__(self, workers: int = 1) -> None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"--workers must be an integer >= 1, got {workers!r}")
        self.workers = workers

    def __enter__(self) -> LocalExecutor:
        return self

    def __exit__(self, *exc_info: Any) -> None:
        pass

    def map(
        self,
        config: StudyConfig,
        indices: Sequence[int],
        models: Mapping[str, BasinModel] | None = None,
    ) -> Results:
        """Run the chunks; yield ``(index, table)`` as each finishes."""
        global _JOB
        if self.workers == 1 or len(indices) <= 1:
            for index in indices:
                yield index, run_chunk(config, index, models)
            return
        if config.backend == "numba":
            _compile_before_forking(config, models)
        _JOB = (config, models)
        try:
            context = multiprocessing.get_context("fork")
            # a signal handled while forking would run inside the fork hooks, which swallow
            # its exception (the SIGTERM lost): hold signals back until the workers exist
            with signals_deferred():
                pool = context.Pool(min(self.workers, len(indices)), _worker_signals)
            with pool:
                yield from pool.imap_unordered(_run_forked, indices)
        finally:
            _JOB = None


class DaskExecutor:
    """Chunks on a Dask ``distributed`` cluster.

    Parameters
    ----------
    address : str
        ``tcp://HOST:PORT`` of a running scheduler, or ``"local"``: a
        ``LocalCluster`` of ``workers`` single-threaded processes, started
        when the executor is entered and stopped when it is left.
    workers : int
        Workers of a ``"local"`` cluster, >= 1.

    Raises
    ------
    ValueError
        If Dask is not installed (the message names the extra to install),
        or the address is not ``local`` or ``tcp://HOST:PORT`` with a port in 1..65535;
        :class:`SchedulerError` when it is entered and no Dask scheduler answers there
        within :data:`~analysis.studies._scheduler.SCHEDULER_TIMEOUT` seconds
        (:func:`~analysis.studies._scheduler.probe_scheduler`).
    """

    def __init__(self, address: str, workers: int = 1) -> None:
        if address != "local":
            parse_scheduler(address)
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"--workers must be an integer >= 1, got {workers!r}")
        try:
            import distributed
        except ImportError:
            raise ValueError(
                f"--scheduler {address} needs Dask's distributed scheduler, which is not "
                'installed: pip install "hybridkit[dask]"'
            ) from None
        self._distributed = distributed
        self.address, self.workers = address, workers
        self._client = self._cluster = None
        self._client_log: logging.Logger | None = None
        self._client_level = logging.NOTSET

    def __enter__(self) -> DaskExecutor:
        distributed = self._distributed
        try:
            if self.address == "local":
                self._cluster = distributed.LocalCluster(
                    n_workers=self.workers,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                    # a chunk's error reaches the study as an exception; what the workers
                    # log as they are stopped (Ctrl-C, SIGTERM: cancelled tasks, closed
                    # streams, with tracebacks) is noise on the user's terminal
                    silence_logs=logging.CRITICAL,
                )
                self._client = distributed.Client(self._cluster)
            else:
                probe_scheduler(self.address)  # bounded: the client's handshake is not
                # a lost scheduler is said in one line (SchedulerLost), not also in the
                # client's log ("Failed to reconnect to scheduler ...")
                self._client_log = logging.getLogger("distributed.client")
                self._client_level = self._client_log.level
                self._client_log.setLevel(logging.CRITICAL)
                self._client = distributed.Client(
                    self.address, timeout=_scheduler.SCHEDULER_TIMEOUT
                )
        except SchedulerError:
            self.__exit__()
            raise
        except (OSError, TimeoutError) as error:
            self.__exit__()
            raise SchedulerError(
                f"--scheduler {self.address}: could not connect ({error})"
            ) from None
        return self

    def __exit__(self, *exc_info: Any) -> None:
        if self._client is not None:
            self._client.close()
        if self._client_log is not None:
            self._client_log.setLevel(self._client_level)
            self._client_log = None
        if self._cluster is not None:
            self._cluster.close()
        self._client = self._cluster = None

    def map(
        self,
        config: StudyConfig,
        indices: Sequence[int],
        models: Mapping[str, BasinModel] | None = None,
    ) -> Results:
        """Submit the chunks; yield ``(index, table)`` as each finishes.

        Raises
        ------
        SchedulerLost
            When the connection to the scheduler is lost on the way (the client no longer
            running, or the futures cancelled for :data:`CONNECTION_LOST`); a chunk's own
            error is raised as it is.
        """
        if self._client is None:
            raise RuntimeError("DaskExecutor.map needs the cluster: use the executor in `with`")
        futures = {
            self._client.submit(run_chunk, config, index, models, pure=False): index
            for index in indices
        }
        try:
            for future, table in self._distributed.as_completed(futures, with_results=True):
                if isinstance(table, CancelledError):  # a cancelled future's result is its error
                    raise table
                yield futures[future], table
        except (OSError, CancelledError) as error:
            if self._client.status == "running" and getattr(error, "reason", "") != CONNECTION_LOST:
                raise  # a chunk's own error, or a future cancelled by someone
            raise SchedulerLost(
                f"lost the Dask scheduler {self.address} after the study had started "
                f"({type(error).__name__})"
            ) from None
        finally:
            for future in futures:
                future.cancel()


def executor_for(scheduler: str | None, workers: int) -> LocalExecutor | DaskExecutor:
    """The executor of ``--scheduler`` (None: local processes) and ``--workers``.

    Examples
    --------
    >>> type(executor_for(None, 2)).__name__
    'LocalExecutor'
    """
    if scheduler is None:
        return LocalExecutor(workers)
    return DaskExecutor(scheduler, workers)
