"""Where study batches run: a local process pool or an existing Dask cluster.

Both are :class:`concurrent.futures.Executor` objects, so a study has one code path:
``executor.submit(run_batch, study, k)`` and collect the futures. Locally, the pool has one
process per core (``os.cpu_count()``) unless told otherwise; with a scheduler address the
batches go to a running Dask distributed cluster through ``Client(address).get_executor()``
(optional extra ``rh2-sim[cluster]``). An unreachable scheduler fails after
``connect_timeout_s`` with a :class:`~rh2_sim.errors.ConfigError` naming the address.

Local workers die with their parent: if the study's process is killed (even ``kill -9``,
which gives it no chance to shut the pool down), each worker exits within about
:data:`PARENT_POLL_S` instead of running on as an orphan (:func:`die_with_parent`). The
multiprocessing resource tracker then ends by itself, once the last process holding its
pipe is gone.
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import threading
import time
from collections.abc import Iterator
from concurrent.futures import Executor, ProcessPoolExecutor
from contextlib import contextmanager

from rh2_sim.errors import ConfigError

__all__ = ["open_executor", "die_with_parent", "DEFAULT_CONNECT_TIMEOUT_S", "PARENT_POLL_S"]

DEFAULT_CONNECT_TIMEOUT_S = 5.0
"""How long to wait for a Dask scheduler before giving up [s]."""

PARENT_POLL_S = 0.5
"""How often a local worker checks that its parent is still alive [s]."""

_PR_SET_PDEATHSIG = 1


def _watch_parent(parent_pid: int) -> None:
    while True:
        if os.getppid() != parent_pid:  # re-parented: the study's process is gone
            os._exit(1)
        time.sleep(PARENT_POLL_S)


def die_with_parent(parent_pid: int, pdeathsig: bool = True) -> None:
    """Worker initializer: end this process when ``parent_pid`` (its parent) dies.

    With ``pdeathsig`` (Linux) the kernel sends ``SIGKILL`` at once
    (``prctl(PR_SET_PDEATHSIG)``; it fires when the *thread* that started the worker ends,
    so the pool passes it only when opened from the main thread). Everywhere a daemon
    thread also polls ``os.getppid()`` every :data:`PARENT_POLL_S` seconds and exits when
    the process has been re-parented (which also covers a parent that died before the
    ``prctl`` call).
    """
    if pdeathsig:
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent_pid:
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent_pid,), name="rh2-sim-parent-watch",
                     daemon=True).start()


def _workers(workers: int | None) -> int:
    n = (os.cpu_count() or 1) if workers is None else workers
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ConfigError(f"workers = {workers!r} is invalid; allowed: an integer >= 1")
    return n


@contextmanager
def _dask_executor(address: str, timeout_s: float) -> Iterator[Executor]:
    try:
        from distributed import Client
    except ImportError as exc:
        raise ConfigError("--scheduler needs Dask distributed: pip install "
                          "'rh2-sim[cluster]'") from exc
    try:
        client = Client(address, timeout=f"{timeout_s}s", set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ConfigError(f"cannot reach the Dask scheduler at {address!r} within "
                          f"{timeout_s:g} s ({type(exc).__name__}: {exc}); is the cluster "
                          f"running and the address right (e.g. tcp://host:8786)?") from exc
    try:
        yield client.get_executor()
    finally:
        client.close()


@contextmanager
def open_executor(scheduler: str | None = None, workers: int | None = None, *,
                  connect_timeout_s: float = DEFAULT_CONNECT_TIMEOUT_S) -> Iterator[Executor]:
    """A ``concurrent.futures`` executor: Dask if ``scheduler`` is an address, else a local
    process pool of ``workers`` processes (default: all cores). Closed on exit; pending
    work is cancelled if the body raises (e.g. on Ctrl-C)."""
    if scheduler:
        with _dask_executor(scheduler, connect_timeout_s) as ex:
            yield ex
        return
    # spawn: workers start clean (no inherited MuJoCo or BLAS thread state)
    pool = ProcessPoolExecutor(_workers(workers), mp_context=multiprocessing.get_context("spawn"),
                               initializer=die_with_parent,
                               initargs=(os.getpid(),
                                         threading.current_thread() is threading.main_thread()))
    try:
        yield pool
    except BaseException:
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
