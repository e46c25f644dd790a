"""Executors for the uncertainty study: a process pool, or a Dask cluster's executor.

Both start on the first sample submitted (:class:`LazyExecutor`), so a build without an
Uncertainty sheet starts no process and opens no connection.
"""

from __future__ import annotations

import concurrent.futures
import os
import re
from collections.abc import Callable
from typing import Any

from bopreport.errors import InputError, SimulationError
from bopreport.studies.uncertainty import worker_init


class LazyExecutor(concurrent.futures.Executor):
    """Starts the real executor (processes, a cluster connection) on the first submit, so
    a workbook without an Uncertainty sheet costs nothing."""

    def __init__(self, factory: Callable[[], tuple[concurrent.futures.Executor, Any]]):
        self.factory = factory
        self.inner: concurrent.futures.Executor | None = None
        self.client: Any = None
        self.name = ""  # what ran the samples, for the report

    def submit(self, fn: Any, /, *args: Any, **kwargs: Any) -> concurrent.futures.Future:
        if self.inner is None:
            self.inner, self.client = self.factory()
            self.name = getattr(self.inner, "name", type(self.inner).__name__)
        return self.inner.submit(fn, *args, **kwargs)

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        try:
            if self.client is not None:
                # Dask's executor has no cancel_futures: closing the client cancels
                self.inner.shutdown(wait=wait and not cancel_futures)
            elif self.inner is not None:
                self.inner.shutdown(wait=wait, cancel_futures=cancel_futures)
        finally:
            if self.client is not None:
                self.client.close()


# Dask's address schemes with a host and port (distributed.comm: the registered backends)
SCHEMES = ("tcp", "tls", "ucx", "ws", "wss")
# a cluster inside this process (LocalCluster(processes=False): tests, embedding); its
# address names no port
IN_PROCESS = "inproc://"
_ADDRESS = re.compile(
    r"^(?:(?P<scheme>[a-z]+)://)?(?P<host>\[[0-9a-fA-F:.]+\]|[^\s:/\[\]]+):(?P<port>\d{1,5})/?$"
)


def usable_cpus() -> int:
    """The CPUs this process may run on (the affinity mask: a container's or taskset's
    limit), else the machine's count."""
    try:
        return len(os.sched_getaffinity(0)) or 1
    except (AttributeError, OSError):  # not on every platform
        return os.cpu_count() or 1


def pool_size(jobs: int | None) -> int:
    """Worker processes for ``--jobs``: one per usable CPU by default, and never more
    (the study's runs are CPU-bound: a worker more than the CPUs only adds a process's
    memory and start-up; with the fork start method the pool starts all of them at once)."""
    cpus = usable_cpus()
    return min(jobs, cpus) if jobs else cpus


def check_scheduler(address: str) -> str:
    """``address`` if it reads as a Dask scheduler address (``tcp://host:8786``, or
    ``host:8786``); InputError before any work otherwise (Dask itself says so only on the
    first sample, after the scenarios have run)."""
    if address.strip().startswith(IN_PROCESS):
        return address.strip()
    m = _ADDRESS.match(address.strip())
    scheme = (m.group("scheme") or "tcp") if m else ""
    if not m or scheme not in SCHEMES or not 0 < int(m.group("port")) < 65536:
        shown = address.strip()[:80] or "(empty)"
        raise InputError(
            f"--scheduler / BOPREPORT_SCHEDULER '{shown}' is not a Dask scheduler address: "
            "give tcp://host:port, e.g. tcp://10.0.0.5:8786 (unset BOPREPORT_SCHEDULER to "
            "run the study on this machine)"
        )
    return address.strip()


def study_executor(jobs: int | None, scheduler: str | None) -> LazyExecutor:
    """A process pool of ``jobs`` workers (at most one per usable CPU), or a Dask
    cluster's executor at ``scheduler`` (checked here, before any work)."""
    if scheduler is not None:
        scheduler = check_scheduler(scheduler)

    def pool() -> tuple[concurrent.futures.Executor, Any]:
        n = pool_size(jobs)
        ex = concurrent.futures.ProcessPoolExecutor(n, initializer=worker_init)
        capped = f" (--jobs {jobs} capped at the usable CPUs)" if jobs and jobs > n else ""
        ex.name = f"ProcessPoolExecutor, {n} processes{capped}"  # type: ignore[attr-defined]
        return ex, None

    def dask() -> tuple[concurrent.futures.Executor, Any]:
        try:
            from distributed import Client
        except ImportError:
            raise InputError(
                f"--scheduler {scheduler} needs Dask distributed: pip install 'bopreport[dask]'"
            ) from None
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise SimulationError(f"cannot reach the Dask scheduler {scheduler}: {exc}") from None
        ex = client.get_executor()
        ex.name = f"Dask distributed at {scheduler}"
        return ex, client

    return LazyExecutor(dask if scheduler else pool)
