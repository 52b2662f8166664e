r"""Where the branch and bound evaluates its boxes: in process, in local processes or on Dask.

An :class:`Executor` has one operation, ``map(fn, items, timeout)``: the results of
``fn`` on ``items``, **in the order of the items**, or ``None`` for an item that did not
finish within ``timeout`` seconds.  Three kinds:

- :func:`serial`: in the calling process, one item after the other;
- :func:`processes`: a :class:`concurrent.futures.ProcessPoolExecutor` of ``n`` worker
  processes (``fork`` start method where available), started at the first ``map`` that
  has work for it and stopped by :meth:`Executor.close`;
- :func:`dask`: the workers of an existing Dask cluster (``dask.distributed.Client`` at
  the scheduler's address, imported only when used).

The branch and bound (:func:`~vehicle_workbench.proofs.intervals.certify_sign`, the
minor cover) takes its executor from the context (:func:`current`, set with
:func:`using`); the default is :func:`serial`.  Callers replay the results in item order,
so a computation gives the same result on every executor and any number of workers;
only its duration changes.  A batch of fewer than :data:`MIN_PARALLEL_ITEMS` boxes is
evaluated in process even with a pool (and a ``map`` of one item always is): below it,
sending the work costs more than it saves, and a small problem never starts the pool.

Worker processes get one BLAS/OpenMP thread each (``OMP_NUM_THREADS`` and
``OPENBLAS_NUM_THREADS`` set to ``1`` in their environment, :data:`WORKER_ENV`), so that
``n`` workers on ``n`` cores do not start ``n`` times as many BLAS threads.

Examples
--------
>>> with using(serial()) as ex:
...     ex.map(abs, [-1, 2, -3]), current() is ex
([1, 2, 3], True)
>>> pool = processes(2)
>>> pool.map(abs, list(range(-100, 0)))[:3]
[100, 99, 98]
>>> pool.close()
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import contextvars
import multiprocessing
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from typing import Any, Protocol

from vehicle_workbench.proofs.infra.errors import InvalidArgument

__all__ = [
    "Executor",
    "MIN_PARALLEL_ITEMS",
    "WORKER_ENV",
    "serial",
    "processes",
    "dask",
    "local",
    "current",
    "using",
    "chunks",
    "die_with_parent",
    "offloads",
    "CONNECT_SECONDS",
    "address_problem",
]

#: The branch and bound evaluates a batch of fewer boxes than this in process.
MIN_PARALLEL_ITEMS = 64
#: Seconds to reach a Dask scheduler before giving up (:func:`dask`).
CONNECT_SECONDS = 5.0
#: Environment of worker processes: one BLAS/OpenMP thread each.
WORKER_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


class Executor(Protocol):
    """What the branch and bound needs of an executor.

    Attributes
    ----------
    workers : int
        How many items it evaluates at once (for the size of the chunks sent).
    """

    workers: int

    def map(
        self, fn: Callable[[Any], Any], items: Sequence[Any], timeout: float | None = None
    ) -> list[Any]:
        """``[fn(item) for item in items]``, ``None`` for an item not done in ``timeout``."""

    def close(self) -> None:
        """Release the workers (a no-op for :func:`serial`)."""


class _Serial:
    workers = 1

    def map(self, fn, items, timeout=None):
        return [fn(item) for item in items]

    def close(self):
        pass

    def __repr__(self):
        return "serial()"


_PR_SET_PDEATHSIG = 1
_WATCH_SECONDS = 0.5


def die_with_parent(parent: int) -> None:
    """End this process (SIGKILL) as soon as its parent process ``parent`` ends.

    A worker process must never outlive the run it works for: when the parent is
    killed (SIGKILL from a CI job's timeout or the out-of-memory killer, or SIGINT and
    SIGTERM that stop it before it can stop its children), nothing else would stop this
    one, and it would run on at full CPU with nobody to report to.  On Linux the kernel
    does it (``prctl(PR_SET_PDEATHSIG, SIGKILL)``, through :mod:`ctypes`: the standard
    library has no binding); elsewhere a daemon thread polls :func:`os.getppid` every
    half second.  Called first thing in every child process the workbench starts (the
    check process of ``check-sdc``, the branch and bound's pool workers), so a chain of
    them ends together.

    Parameters
    ----------
    parent : int
        The pid of the parent, read by the parent before it started this process: if
        it has already ended (this process was re-parented), this one ends at once.

    Examples
    --------
    >>> die_with_parent(os.getppid())   # the parent is alive: nothing happens
    """
    if sys.platform.startswith("linux"):
        try:
            import ctypes
            import signal

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
            watch = False
        except (OSError, AttributeError):  # no prctl here: watch instead
            watch = True
    else:
        watch = True
    if os.getppid() != parent:  # the parent ended before the signal was armed
        os._exit(1)
    if watch:
        import threading
        import time

        def _watch():
            while os.getppid() == parent:
                time.sleep(_WATCH_SECONDS)
            os._exit(1)

        threading.Thread(target=_watch, name="die-with-parent", daemon=True).start()


def _init_worker(parent: int) -> None:
    die_with_parent(parent)
    os.environ.update(WORKER_ENV)


class _Processes:
    def __init__(self, n: int):
        self.workers = n
        self._pool: concurrent.futures.ProcessPoolExecutor | None = None

    def _start(self):
        if self._pool is None:
            methods = multiprocessing.get_all_start_methods()
            method = "fork" if "fork" in methods and sys.platform != "darwin" else "spawn"
            self._pool = concurrent.futures.ProcessPoolExecutor(
                self.workers,
                mp_context=multiprocessing.get_context(method),
                initializer=_init_worker,
                initargs=(os.getpid(),),
            )
        return self._pool

    def map(self, fn, items, timeout=None):
        if len(items) <= 1 or self.workers == 1:
            return [fn(item) for item in items]
        futures = [self._start().submit(fn, item) for item in items]
        done, _ = concurrent.futures.wait(futures, timeout=timeout)
        out = []
        for f in futures:
            if f in done:
                out.append(f.result())
            else:
                f.cancel()
                out.append(None)
        return out

    def close(self):
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def __repr__(self):
        return f"processes({self.workers})"


class _Dask:
    """The workers of a Dask cluster, connected at construction (so that a scheduler
    that cannot be reached is an error before any work, not a silent serial run)."""

    def __init__(self, address: str):
        from dask.distributed import Client

        self.address = address
        try:
            self._client = Client(address, set_as_default=False, timeout=f"{CONNECT_SECONDS}s")
            threads = [
                w.get("nthreads", 1) for w in self._client.scheduler_info()["workers"].values()
            ]
        except (OSError, TimeoutError, ValueError) as exc:
            raise InvalidArgument(
                "scheduler",
                f"cannot reach a Dask scheduler at "
                f"{address!r} within {CONNECT_SECONDS:g} s "
                f"({type(exc).__name__}: {str(exc)[:120]})",
            ) from None
        if not threads:
            self._client.close()
            raise InvalidArgument("scheduler", f"the Dask scheduler at {address!r} has no workers")
        self.workers = max(1, sum(threads))

    def map(self, fn, items, timeout=None):
        from dask.distributed import as_completed

        futures = self._client.map(fn, list(items), pure=False)
        try:
            for _ in as_completed(futures, timeout=timeout, loop=self._client.loop):
                pass
        except TimeoutError:
            pass
        out = [f.result() if f.status == "finished" else None for f in futures]
        self._client.cancel([f for f in futures if f.status != "finished"])
        return out

    def close(self):
        if self._client is not None:
            self._client.close()
            self._client = None

    def __repr__(self):
        return f"dask({self.address!r})"


def offloads(executor: Executor) -> bool:
    """Whether ``executor.map`` sends work away from this process: a pool of more than
    one process, or a Dask cluster (of any size: ``--scheduler`` means the cluster).

    Examples
    --------
    >>> offloads(serial()), offloads(processes(2))
    (False, True)
    """
    return executor.workers > 1 or isinstance(executor, _Dask)


def serial() -> Executor:
    """The executor that evaluates in the calling process.

    Returns
    -------
    Executor
        One worker, no processes.

    Examples
    --------
    >>> serial().map(str, [1, 2])
    ['1', '2']
    """
    return _Serial()


def processes(n: int) -> Executor:
    """A pool of ``n`` local worker processes, started when first needed.

    Parameters
    ----------
    n : int
        Number of processes (1: evaluate in process, no pool).

    Returns
    -------
    Executor
        Close it (:meth:`Executor.close`) when done.

    Examples
    --------
    >>> pool = processes(2)
    >>> pool.map(len, ["a", "bb"]), pool.workers
    ([1, 2], 2)
    >>> pool.close()
    """
    if n < 1:
        raise ValueError(f"processes needs at least 1 worker, got {n}")
    return _Processes(int(n))


def dask(address: str) -> Executor:
    """The workers of the Dask cluster whose scheduler is at ``address``.

    Parameters
    ----------
    address : str
        The scheduler's address, ``scheme://host:port`` (:func:`address_problem`), e.g.
        ``"tcp://127.0.0.1:8786"``; ``dask.distributed`` is imported and the client
        connected here, within :data:`CONNECT_SECONDS`.

    Returns
    -------
    Executor
        Its ``workers`` is the cluster's number of worker threads; close it to
        disconnect the client (the cluster stays up).

    Raises
    ------
    InvalidArgument
        Naming ``scheduler`` (exit code 2 of the command line): a malformed address,
        no scheduler there within :data:`CONNECT_SECONDS`, or a scheduler without
        workers.

    Examples
    --------
    >>> from dask.distributed import LocalCluster
    >>> with LocalCluster(n_workers=1, threads_per_worker=1, processes=False) as cluster:
    ...     ex = dask(cluster.scheduler_address)
    ...     out = ex.map(abs, [-1, -2])
    ...     ex.close()
    >>> out
    [1, 2]
    """
    problem = address_problem(address)
    if problem:
        raise InvalidArgument("scheduler", problem)
    return _Dask(address)


_SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")


def address_problem(address) -> str | None:
    """Why ``address`` is not a Dask scheduler address ``scheme://host:port``, or None.

    ``inproc://...`` (a cluster in this very process, ``LocalCluster(processes=False)``)
    is accepted as well.

    Checked before any connection (and by the command line's parser), so that ``foo``
    or ``"not a url at all"`` is a usage error at once instead of a connection attempt.

    Parameters
    ----------
    address : object
        The address given.

    Returns
    -------
    str or None
        The problem, or ``None`` for a well-formed address.

    Examples
    --------
    >>> address_problem("tcp://127.0.0.1:8786") is None
    True
    >>> address_problem("foo").endswith("got 'foo'")
    True
    """
    shown = repr(address) if len(repr(address)) <= 60 else repr(address)[:57] + "..."
    expected = (
        "expected a Dask scheduler address scheme://host:port (scheme "
        + ", ".join(_SCHEMES[:-1])
        + f" or {_SCHEMES[-1]}), got {shown}"
    )
    if (
        not isinstance(address, str)
        or not address.isprintable()
        or any(c.isspace() for c in address)
    ):
        return expected
    scheme, sep, rest = address.partition("://")
    if scheme == "inproc" and sep and rest:  # a cluster in this process (tests, notebooks)
        return None
    host, colon, port = rest.rpartition(":")
    if not sep or scheme not in _SCHEMES or not colon or not host or "/" in rest:
        return expected
    if not port.isdigit() or not 1 <= int(port) <= 65535:
        return f"the port of {shown} is not a number in 1..65535"
    return None


def local(workers: int | None = None, scheduler: str | None = None) -> Executor:
    """The executor for ``workers`` local processes or a Dask ``scheduler``.

    Parameters
    ----------
    workers : int or None
        Local worker processes; ``None``: :func:`os.cpu_count`; 1: :func:`serial`.
    scheduler : str or None
        A Dask scheduler's address; when given it is used and ``workers`` is ignored.

    Returns
    -------
    Executor
        The executor (close it when done).

    Examples
    --------
    >>> local(1), local(3)
    (serial(), processes(3))
    """
    if scheduler is not None:
        return dask(scheduler)
    n = (os.cpu_count() or 1) if workers is None else int(workers)
    return serial() if n <= 1 else processes(n)


_CURRENT: contextvars.ContextVar[Executor | None] = contextvars.ContextVar(
    "vehicle_workbench_executor", default=None
)


def current() -> Executor:
    """The executor of the context (:func:`using`), else a :func:`serial` one.

    Returns
    -------
    Executor
        Where the branch and bound evaluates its boxes now.

    Examples
    --------
    >>> current()
    serial()
    """
    ex = _CURRENT.get()
    return _Serial() if ex is None else ex


@contextlib.contextmanager
def using(executor: Executor, *, close: bool = False) -> Iterator[Executor]:
    """Make ``executor`` the :func:`current` one inside a ``with`` block.

    Parameters
    ----------
    executor : Executor
        The executor.
    close : bool
        Close it when the block ends.

    Yields
    ------
    Executor
        ``executor``.

    Examples
    --------
    >>> with using(processes(2), close=True) as ex:
    ...     current().workers
    2
    """
    token = _CURRENT.set(executor)
    try:
        yield executor
    finally:
        _CURRENT.reset(token)
        if close:
            executor.close()


def chunks(items: Sequence[Any], executor: Executor) -> list[Sequence[Any]]:
    """``items`` cut into consecutive runs, a few per worker (order kept).

    Parameters
    ----------
    items : sequence
        The items.
    executor : Executor
        Its ``workers`` sets the number of runs (four per worker).

    Returns
    -------
    list of sequence
        Consecutive slices whose concatenation is ``items``.

    Examples
    --------
    >>> [list(c) for c in chunks(range(5), serial())]
    [[0, 1, 2, 3, 4]]
    """
    n = 1 if executor.workers <= 1 else 4 * executor.workers
    size = max(1, -(-len(items) // n))
    return [items[k : k + size] for k in range(0, len(items), size)]
