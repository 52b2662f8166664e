"""The in-process hard limit on one symbolic step (proofs.infra.alarm)."""
import signal
import threading
import time

import pytest
import sympy as sp

from vehicle_workbench.proofs.infra.alarm import OutOfTime, can_interrupt, interrupt_after


def _sympy_for(seconds: float):
    """Pure-Python sympy work that ends by itself after ``seconds`` (a failing alarm
    fails the test instead of hanging the suite)."""
    x = sp.Symbol("x")
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        sp.expand((x + 1) ** 60 * (x - 3) ** 60)
        sp.cache.clear_cache()


def test_a_pure_python_sympy_step_is_stopped_at_its_limit():
    start = time.monotonic()
    with pytest.raises(OutOfTime):
        with interrupt_after(0.2):
            _sympy_for(20.0)
    assert time.monotonic() - start < 5


def test_an_interrupt_inside_a_callback_that_cannot_raise_is_dropped_quietly():
    """An OutOfTime the interpreter cannot pass on (here from a ``__del__``, as from a gc
    or weak-reference callback) reaches neither the previous unraisable hook nor the
    caller; the repeating alarm still stops the step; other unraisables go through."""
    import gc
    import sys

    seen = []
    previous = sys.unraisablehook
    mine = sys.unraisablehook = lambda u: seen.append(type(u.exc_value).__name__)

    class Raises:
        def __init__(self, exc):
            self.exc = exc

        def __del__(self):
            raise self.exc

    try:
        start = time.monotonic()
        with pytest.raises(OutOfTime):
            with interrupt_after(0.2):
                Raises(OutOfTime("in a finaliser"))
                gc.collect()
                Raises(ValueError("another"))
                gc.collect()
                _sympy_for(20.0)
        assert time.monotonic() - start < 5
    finally:
        hook, sys.unraisablehook = sys.unraisablehook, previous
    assert seen == ["ValueError"]
    assert hook is mine          # the hook in place before the block is back


def test_an_interrupt_a_library_swallows_is_raised_again():
    start = time.monotonic()
    swallowed = []
    with pytest.raises(OutOfTime):
        with interrupt_after(0.1):
            try:
                _sympy_for(20.0)
            except BaseException as exc:  # noqa: BLE001 - a library that swallows it
                swallowed.append(exc)
            _sympy_for(20.0)
    assert swallowed and time.monotonic() - start < 5


def test_out_of_time_is_not_an_exception_so_no_library_swallows_it():
    assert not issubclass(OutOfTime, Exception)
    caught = []
    with pytest.raises(OutOfTime):
        with interrupt_after(0.05):
            try:
                end = time.monotonic() + 20
                while time.monotonic() < end:
                    time.sleep(0.001)
            except Exception as exc:  # noqa: BLE001 - what a library's guard does
                caught.append(exc)
    assert caught == []


def test_a_block_that_ends_in_time_leaves_no_alarm_and_the_old_handler():
    before = signal.getsignal(signal.SIGALRM)
    with interrupt_after(5.0) as armed:
        assert armed
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)
    assert signal.getsignal(signal.SIGALRM) is before
    time.sleep(0.01)


def test_nested_blocks_keep_the_earliest_deadline_and_rearm_the_outer():
    with pytest.raises(OutOfTime):
        with interrupt_after(0.3):
            with interrupt_after(10.0):
                pass  # the inner block ends: the outer one is armed again
            assert signal.getitimer(signal.ITIMER_REAL)[0] > 0
            end = time.monotonic() + 20
            while time.monotonic() < end:
                time.sleep(0.001)


def test_outside_the_main_thread_it_is_a_no_op_and_says_so():
    seen = []

    def work():
        seen.append(can_interrupt())
        with interrupt_after(0.01) as armed:
            time.sleep(0.05)
            seen.append(armed)

    t = threading.Thread(target=work)
    t.start()
    t.join()
    assert seen == [False, False]
