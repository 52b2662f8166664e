r"""A hard time limit for one step of exact symbolic algebra, inside the calling process.

The workbench bounds its long computations cooperatively (a :class:`~.budget.Budget`
asked between steps), but a single sympy step (a determinant over a ring of
transcendental constants, a characteristic polynomial whose simplification asks for
minimal polynomials) can run for hours with no step in between.  :func:`interrupt_after`
stops such a step: it arms ``SIGALRM`` for ``seconds`` and raises :class:`OutOfTime`
from the signal handler, which Python delivers between two bytecodes of the pure-Python
sympy code.  :class:`OutOfTime` derives from :class:`BaseException`, so no library's
``except Exception`` turns it into a wrong value on the way up; the caller catches it
and treats the step as not done (for a check: ``unknown``, never a verdict).

A signal can arrive while the interpreter runs a callback whose exceptions it cannot
pass on (a garbage-collector or weak-reference callback, a ``__del__``): the
:class:`OutOfTime` raised there is "unraisable", printed and dropped.  The alarm repeats
every :data:`REPEAT` seconds past the deadline, so the next one stops the step; while a
block is armed, :data:`sys.unraisablehook` drops an unraisable :class:`OutOfTime`
(anything else goes to the hook that was there), so the dropped one is not reported as
an error of its own.

The alarm exists only on POSIX and only in the main thread; elsewhere
:func:`interrupt_after` is a no-op and says so (``armed`` is False), and a command-line
check is bounded by its own process's limit anyway.  Nested uses keep the earliest
deadline.

Examples
--------
>>> import time
>>> try:
...     with interrupt_after(0.05):
...         while True:
...             time.sleep(0.001)
... except OutOfTime:
...     print("stopped")
stopped
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
import time
from collections.abc import Iterator

from vehicle_workbench.proofs.infra.errors import OutOfTime

__all__ = ["OutOfTime", "interrupt_after", "can_interrupt"]

_DEADLINES: list[float] = []
#: seconds between two alarms once the deadline has passed
REPEAT = 0.05


def can_interrupt() -> bool:
    """Whether :func:`interrupt_after` can stop a step here (POSIX, main thread)."""
    return hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()


def _handler(signum, frame):
    # raise only inside an armed block (never in the clean-up after one), once its
    # deadline has passed
    if _DEADLINES and _ARMED[0] and time.monotonic() >= _DEADLINES[-1]:
        raise OutOfTime("a symbolic step ran past its time limit")


_ARMED = [False]


def _unraisable(previous):
    """A :data:`sys.unraisablehook` that drops an :class:`OutOfTime` (raised inside a
    callback that cannot pass it on; the repeating alarm raises it again) and hands
    anything else to ``previous``."""

    def hook(unraisable):
        if isinstance(unraisable.exc_value, OutOfTime):
            return
        previous(unraisable)

    return hook


@contextlib.contextmanager
def interrupt_after(seconds: float) -> Iterator[bool]:
    """Raise :class:`OutOfTime` in the block once ``seconds`` have passed.

    Parameters
    ----------
    seconds : float
        The block's limit (at least 1 ms).

    Yields
    ------
    bool
        Whether the alarm is armed (:func:`can_interrupt`).
    """
    if not can_interrupt():
        yield False
        return
    deadline = time.monotonic() + max(1e-3, float(seconds))
    if _DEADLINES:
        deadline = min(deadline, _DEADLINES[-1])
    previous = signal.signal(signal.SIGALRM, _handler)
    previous_hook = sys.unraisablehook
    ours = sys.unraisablehook = _unraisable(previous_hook)
    _DEADLINES.append(deadline)
    try:
        _ARMED[0] = True
        # repeating: should code between the signal and the caller swallow one
        # OutOfTime, the next tick raises it again
        signal.setitimer(signal.ITIMER_REAL, max(1e-3, deadline - time.monotonic()), REPEAT)
        yield True
    finally:
        _ARMED[0] = False
        signal.setitimer(signal.ITIMER_REAL, 0)
        _DEADLINES.pop()
        signal.signal(signal.SIGALRM, previous)
        if sys.unraisablehook is ours:  # unless someone replaced it meanwhile
            sys.unraisablehook = previous_hook
        if _DEADLINES:  # an outer block still runs: re-arm it for what is left of it
            _ARMED[0] = True
            signal.setitimer(
                signal.ITIMER_REAL, max(1e-3, _DEADLINES[-1] - time.monotonic()), REPEAT
            )
