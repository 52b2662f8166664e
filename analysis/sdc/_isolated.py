r"""Load and check in a child process: a hard deadline and a memory limit, whatever the file.

The checker's own time limit is cooperative: every step of :func:`check_sdc` looks at
its :class:`~vehicle_workbench.proofs.infra.budget.Budget` between units of work, and sympy's
rewriting is bounded before it starts (:mod:`proofs.infra.growth`).  A single unit can
still overrun it (one large Riccati or SDP solve, a loader step), and nothing
cooperative bounds memory.  :func:`run_isolated` gives the hard guarantee:

* the file is loaded and checked in a child process (:mod:`multiprocessing`: the
  ``fork`` start method on POSIX systems other than macOS while the parent has a single
  thread, ``spawn`` otherwise), whose address space is limited with
  ``resource.setrlimit(RLIMIT_AS, ...)`` (:func:`default_memory_limit` unless given);
* each :class:`~analysis.sdc._properties.PropertyResult` is sent to the parent through a
  pipe as soon as it is finished, and so are the progress callbacks;
* the parent waits until the time limit plus :data:`GRACE_SECONDS` (the child's own
  budget ends at the time limit, so normally it has finished by then) and kills the
  child if it has not;
* what did not finish reads ``unknown`` with reason ``time limit``, ``memory limit`` (a
  ``MemoryError`` in the child, or a ``SIGKILL`` that was not ours: the kernel's
  out-of-memory killer) or ``crash (SIGSEGV)`` and the like (C code whose allocation is
  refused may end so too); the verdict follows the statuses, so it is never ``pass``
  with a property unfinished, and an unexpected exception in the child is an internal
  error (:attr:`IsolatedRun.internal_error`, exit code 4) reported in one line.

The parent imports nothing heavy before it starts the child: this module's imports are
the standard library only, the checker is imported in the child (under ``fork``, what
the parent imported counts against the child's memory limit).  Which runner a check
takes is chosen in :func:`~analysis.sdc._runner.run_check`; this module is the isolated
one, and gives ``None`` where no child process can be started.

Examples
--------
>>> import sympy as sp
>>> from vehicle_workbench.analysis.sdc._model import sdc_model
>>> x, u = sp.symbols("x u", real=True)
>>> model = sdc_model("linear", [x], [u], f=[-x], B=[[1]], A=[[-1]], domain={x: (-1, 1)})
>>> from vehicle_workbench.analysis.sdc._request import CheckRequest
>>> outcome = run_isolated(model, CheckRequest(time_limit=60, samples=4, max_boxes=50))
>>> outcome.report.verdict, outcome.exit_code, outcome.stopped
('pass', 0, None)
"""

from __future__ import annotations

import dataclasses
import gc
import importlib
import multiprocessing
import os
import pickle
import signal
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

__all__ = [
    "GRACE_SECONDS",
    "MEMORY_LIMIT",
    "CheckRun",
    "Unloaded",
    "default_memory_limit",
    "run_isolated",
    "time_left",
]

#: Seconds the parent waits past the time limit before it kills the child: the child's
#: own budget ends at the limit, and this leaves it time to finish the unit of work it is
#: in and send its results.
GRACE_SECONDS = 2.0
#: The reason of a property the memory limit stopped (as ``time limit`` for the deadline).
MEMORY_LIMIT = "memory limit"
#: Default address-space limit of the child: at most this many megabytes...
DEFAULT_MEMORY_CAP_MB = 8 * 1024
#: ... and at most this share of the physical memory.
DEFAULT_MEMORY_SHARE = 0.75
#: Least interval (s) between two progress messages of one property (the terminal
#: redraws no faster; the pipe stays quiet).
PROGRESS_INTERVAL = 0.1
_POLL_SECONDS = 0.25
_RESERVE_BYTES = 4 << 20
_SPENT = 1e-9
_MB = 1 << 20


def default_memory_limit() -> int:
    """The child's default address-space limit, megabytes: min(8 GiB, 3/4 of the RAM).

    Returns
    -------
    int
        Megabytes (:math:`2^{20}` bytes); 8192 where the physical memory is not known.

    Examples
    --------
    >>> 0 < default_memory_limit() <= 8192
    True
    """
    try:
        ram = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):  # not POSIX: only the cap applies
        return DEFAULT_MEMORY_CAP_MB
    if ram <= 0:
        return DEFAULT_MEMORY_CAP_MB
    return int(min(DEFAULT_MEMORY_CAP_MB, DEFAULT_MEMORY_SHARE * ram / _MB))


@dataclass(frozen=True)
class Unloaded:
    """The model of a report whose file did not finish loading: its name, nothing else."""

    name: str
    states: tuple = ()
    inputs: tuple = ()
    names: tuple = ()
    domain: tuple = ()
    parameters: dict = field(default_factory=dict)
    n: int = 0
    m: int = 0


@dataclass(frozen=True)
class CheckRun:
    """What a runner gives back (:func:`~analysis.sdc._runner.run_check`): the report, or
    why there is none.

    Attributes
    ----------
    report : SDCReport or None
        The report (``None`` only with ``bad_input``).  Properties that did not finish
        are ``unknown`` with the reason; when the file did not finish loading, its
        ``model`` is a stand-in with the file's stem as name and no states.
    bad_input : str or None
        The loader's message when the file is not a valid model (exit code 2).
    internal_error : str or None
        One line when the check raised an unexpected exception (exit code 4).
    stopped : str or None
        Why the child did not finish: ``"time limit"``, ``"memory limit"`` or a crash;
        ``None`` when it did.
    error : SDCFileError or InvalidArgument or None
        With ``bad_input``: the error itself (its field or argument and message), to be
        raised again by a Python front end.

    Examples
    --------
    >>> CheckRun(None, "model.f[0]: bad", None, None).exit_code
    2
    """

    report: Any
    bad_input: str | None
    internal_error: str | None
    stopped: str | None
    error: Exception | None = None

    @property
    def exit_code(self) -> int:
        """2 bad input, 4 internal error, else the report's (0 pass, 1 fail, 3 unknown)."""
        if self.bad_input is not None:
            return 2
        if self.internal_error is not None:
            return 4
        return self.report.exit_code


def _context():
    """``fork`` where it is safe and cheap, else ``spawn`` (module docstring)."""
    methods = multiprocessing.get_all_start_methods()
    if "fork" in methods and sys.platform != "darwin" and threading.active_count() == 1:
        # a fork copies only the calling thread: with others running, a lock one of them
        # held would stay held in the child forever
        return multiprocessing.get_context("fork")
    return multiprocessing.get_context("spawn")


def _limit_address_space(megabytes: float | None) -> None:
    """``RLIMIT_AS`` of this process (the child), never above the hard limit."""
    if megabytes is None:
        return
    try:
        import resource
    except ImportError:  # no setrlimit here (Windows): the deadline still holds
        return
    want = int(megabytes * _MB)
    _, hard = resource.getrlimit(resource.RLIMIT_AS)
    if hard != resource.RLIM_INFINITY:
        want = min(want, hard)
    try:
        resource.setrlimit(resource.RLIMIT_AS, (want, hard))
    except (ValueError, OSError):  # some kernels (macOS) refuse RLIMIT_AS
        pass


def time_left(limit: float | None, start: float) -> float | None:
    """Seconds of ``limit`` left since ``start``; a spent limit is a tiny positive one (a
    time limit is positive), so that every step finds its budget expired at once."""
    if limit is None:
        return None
    return max(limit - (time.monotonic() - start), _SPENT)


def _send(conn, message: tuple) -> None:
    """Send, dropping what does not pickle from a result's ``extra``; never raise (and
    end the child at once when the parent has gone)."""
    try:
        conn.send(message)
        return
    except (pickle.PicklingError, TypeError, AttributeError, RecursionError):
        pass
    except OSError:  # the parent is gone: nobody reads the results, stop working
        os._exit(1)
    except (ValueError, MemoryError):  # a closed connection, or no memory left to send
        return
    if message[0] == "result":
        result = message[1]
        extra = {}
        for key, value in result.extra.items():
            try:
                pickle.dumps(value)
            except Exception:  # any pickling failure: leave that entry out
                continue
            extra[key] = value
        _send(conn, ("result", replace(result, extra=extra)))
    elif message[0] == "model":
        _send(conn, ("model", None))


def _child(conn, source, request, start: float, progress: bool, parent: int) -> None:
    """The child process: load (a path), check, stream every result to ``conn``."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    failure = None
    try:
        from vehicle_workbench.proofs.infra.parallel import die_with_parent

        die_with_parent(parent)  # a killed parent takes this process (and its pool) along
        _limit_address_space(request.memory_limit)
        # kept back so that, at the memory limit, there is room to report it
        reserve: bytearray | None = bytearray(_RESERVE_BYTES)
        # the checker is imported here, under the limits (module docstring)
        from vehicle_workbench.analysis.sdc._loader import load_sdc
        from vehicle_workbench.analysis.sdc._pipeline import pipeline
        from vehicle_workbench.proofs.infra.errors import InvalidArgument, SDCFileError

        if isinstance(source, (str, os.PathLike)):
            try:
                model = load_sdc(source)
            except (SDCFileError, InvalidArgument) as exc:
                _send(conn, ("bad-input", exc))
                return
        else:
            model = source
        _send(conn, ("model", model))
        last: dict[str, float] = {}

        def on_progress(name: str, boxes: int, fraction: float) -> None:
            now = time.monotonic()
            if now - last.get(name, -PROGRESS_INTERVAL) >= PROGRESS_INTERVAL:
                last[name] = now
                _send(conn, ("progress", name, boxes, fraction))

        try:
            pipeline(
                model,
                request.in_process().with_time_limit(time_left(request.time_limit, start)),
                on_progress if progress else None,
                lambda result: _send(conn, ("result", result)),
            )
        except (InvalidArgument, SDCFileError) as exc:  # a scheduler that does not answer
            _send(conn, ("bad-input", exc))
            return
        _send(conn, ("done",))
    except MemoryError:
        failure = ("memory", "MemoryError")
    except RecursionError:
        failure = ("crash", "recursion too deep (RecursionError)")
    except BaseException as exc:  # a bug: reported in one line by the parent, exit 4
        failure = ("error", (f"{type(exc).__name__}: {exc}".splitlines() or [""])[0][:500])
    # out of the handler, the failed computation's frames (and its memory) are released
    if failure is not None:
        reserve = None  # noqa: F841 - freed for the report
        gc.collect()
        _send(conn, failure)
    conn.close()


def _ended(exitcode: int | None, memory_limit: float | None) -> tuple[str, str]:
    """``(reason, detail)`` for a child that ended without finishing (not killed by us)."""
    if exitcode is not None and exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        if -exitcode == getattr(signal, "SIGKILL", None):  # not ours: the kernel's OOM killer
            return MEMORY_LIMIT, (
                f"the check process was killed ({name}), most likely for want of memory"
            )
        # C code whose allocation is refused under RLIMIT_AS often ends this way too
        return f"crash ({name})", (
            f"the check process was ended by {name} (a crash, "
            "or an allocation refused at the memory limit of "
            f"{memory_limit:g} MB)"
        )
    return f"crash (exit code {exitcode})", (
        f"the check process ended without a result (exit code {exitcode})"
    )


def run_isolated(
    source,
    request,
    *,
    on_progress: Callable[[str, int, float], None] | None = None,
    on_result: Callable[[Any], None] | None = None,
    start: float | None = None,
) -> CheckRun | None:
    """Load (for a path) and check a model in a child process (module docstring).

    Parameters
    ----------
    source : str, os.PathLike or SDCModel
        A model file (loaded in the child, so loading is under both limits) or a
        validated model.
    request : CheckRequest
        The options.  ``time_limit`` counts from ``start``, loading included; the child
        is killed :data:`GRACE_SECONDS` after it (``None``: no deadline).
        ``memory_limit`` is the child's address space in megabytes (what it inherits
        from the parent included, under ``fork``; ``None``:
        :func:`default_memory_limit`).  ``workers`` and ``scheduler`` say where the
        child runs the branch and bound (its worker processes end with it).
    on_progress : callable or None
        Called in this process as ``on_progress(property, boxes, certified_fraction)``
        (forwarded from the child, at most every :data:`PROGRESS_INTERVAL` s).
    on_result : callable or None
        Called in this process with each finished ``PropertyResult``.
    start : float or None
        The :func:`time.monotonic` reading the time limit counts from (the CLI passes
        its own start); ``None``: now.

    Returns
    -------
    CheckRun or None
        The report (with ``unknown (time limit)`` / ``unknown (memory limit)`` for what
        did not finish), or the bad-input message; ``None`` where no child process can
        be started (inside a daemon process).

    Examples
    --------
    >>> import sympy as sp
    >>> from vehicle_workbench.analysis.sdc._model import sdc_model
    >>> from vehicle_workbench.analysis.sdc._request import CheckRequest
    >>> x, u = sp.symbols("x u", real=True)
    >>> model = sdc_model("wrong", [x], [u], f=[-x], B=[[1]], A=[[-2]], domain={x: (-1, 1)})
    >>> run_isolated(model, CheckRequest(time_limit=60, samples=4, max_boxes=50)).exit_code
    1
    """
    start = time.monotonic() if start is None else start
    if request.memory_limit is None:
        request = dataclasses.replace(request, memory_limit=default_memory_limit())
    time_limit = request.time_limit
    ctx = _context()
    receiver, sender = ctx.Pipe(duplex=False)
    # not a daemon, so that the check may start worker processes of its own; it is
    # stopped in the ``finally`` below whatever happens here
    child = ctx.Process(
        target=_child,
        name="check-sdc",
        daemon=False,
        args=(sender, source, request, start, on_progress is not None, os.getpid()),
    )
    try:
        child.start()
    except (OSError, AssertionError):  # no child possible (inside a daemon process)
        receiver.close()
        sender.close()
        return None
    except BaseException:  # Ctrl-C while it started: it must not outlive this process
        if child.pid is not None and child.is_alive():
            child.kill()
            child.join()
        raise
    sender.close()  # the child holds the only writing end: its exit is our EOF
    hard = None if time_limit is None else start + time_limit + GRACE_SECONDS
    model, results = None, []
    outcome: tuple = ("crash",)
    said = False  # whether the loop ended by itself (not by Ctrl-C or an exception here)
    try:
        # the report is built here from what the child sends: import the output side now,
        # while the child works (after the start, so that the fork copied none of it).
        # Inside the try: a Ctrl-C during this import (sympy's, a second or more, since the
        # package imports nothing until used) must still stop the child, or the exit of
        # this process would wait for it
        importlib.import_module("vehicle_workbench.analysis.sdc._output")
        while True:
            wait = _POLL_SECONDS if hard is None else min(_POLL_SECONDS, hard - time.monotonic())
            if wait <= 0:
                outcome = ("time",)
                break
            if not receiver.poll(wait):
                if not child.is_alive() and not receiver.poll(0):
                    break
                continue
            try:
                message = receiver.recv()
            except (EOFError, OSError):  # the child is gone
                break
            kind = message[0]
            if kind == "model":
                model = message[1]
            elif kind == "progress":
                if on_progress is not None:
                    on_progress(*message[1:])
            elif kind == "result":
                results.append(message[1])
                if on_result is not None:
                    on_result(message[1])
            else:
                outcome = message
                break
        said = True
    finally:
        if said and outcome[0] != "time":
            child.join(timeout=1.0)  # it has said its last word and is exiting
        if child.is_alive():
            child.kill()
        child.join()
        receiver.close()
    if outcome[0] == "bad-input":
        return CheckRun(None, str(outcome[1]), None, None, error=outcome[1])
    return _assemble(source, model, results, outcome, child.exitcode, request, start)


def _assemble(
    source, model, results: list, outcome: tuple, exitcode: int | None, request, start: float
) -> CheckRun:
    """The report from what the child sent; what it did not send is ``unknown``."""
    from vehicle_workbench.analysis.sdc._properties import TIME_LIMIT
    from vehicle_workbench.analysis.sdc._report import build_report

    time_limit, memory_limit = request.time_limit, request.memory_limit
    kind = outcome[0]
    stopped = internal = None
    # "done": the child sent every result, unless sending one failed (_send drops it)
    what = "the check process finished but did not send this result"
    if kind == "time":
        stopped, what = (
            TIME_LIMIT,
            (f"not finished within the {time_limit:g} s limit (the check process was stopped)"),
        )
    elif kind == "memory":
        stopped, what = (
            MEMORY_LIMIT,
            (f"the check ran out of memory under the limit of {memory_limit:g} MB ({outcome[1]})"),
        )
    elif kind == "crash" and len(outcome) > 1:
        stopped, what = "crash", f"the check process stopped: {outcome[1]}"
    elif kind == "error":
        internal = outcome[1]
        stopped, what = "internal error", internal
    elif kind == "crash":
        stopped, what = _ended(exitcode, memory_limit)
    if model is None:
        name = Path(source).stem if isinstance(source, (str, os.PathLike)) else "sdc"
        model = Unloaded(name)
        if kind == "time":
            what = (
                f"the file did not finish loading within the {time_limit:g} s limit "
                "(the check process was stopped)"
            )
    report = build_report(
        model,
        results,
        lmi=request.lmi,
        seconds=time.monotonic() - start,
        time_limit=time_limit,
        reason="internal error" if stopped is None else stopped,  # None: "done", see above
        what=what,
    )
    return CheckRun(report, None, internal, None if kind == "done" else stopped)
