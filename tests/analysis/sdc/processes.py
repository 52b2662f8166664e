"""The processes a test started, through ``/proc`` (Linux): who descends from whom, who
is still alive.  Shared by the tests that stop runs (``test_no_orphans``) and the fuzzer
that stops them at random moments (``test_fuzz``)."""
from __future__ import annotations

import os
import signal
import time
from pathlib import Path

#: Whether processes can be listed here.
AVAILABLE = Path("/proc/self/stat").exists()


def _stat(pid: int) -> list[str] | None:
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return text.rsplit(")", 1)[1].split()


def descendants(root: int) -> list[int]:
    """Every process below ``root`` (children, grandchildren, ...)."""
    children: dict[int, list[int]] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            fields = _stat(int(entry))
            if fields is not None:
                children.setdefault(int(fields[1]), []).append(int(entry))
    found, todo = [], [root]
    while todo:
        for child in children.get(todo.pop(), []):
            found.append(child)
            todo.append(child)
    return found


def alive(pid: int) -> bool:
    """Whether ``pid`` runs (a zombie has ended: only its exit status is left)."""
    fields = _stat(pid)
    return fields is not None and fields[0] != "Z"


def left_after(pids: list[int], seconds: float = 15.0) -> list[int]:
    """The ``pids`` still alive after waiting up to ``seconds`` for them to end; those are
    then killed, so that the test leaves nothing behind either."""
    deadline = time.monotonic() + seconds
    left = [p for p in pids if alive(p)]
    while left and time.monotonic() < deadline:
        time.sleep(0.1)
        left = [p for p in pids if alive(p)]
    for pid in left:
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass
    return left


def default_sigint() -> None:
    """A ``preexec_fn``: SIGINT handled as in a terminal (a background shell ignores it)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


_PR_SET_CHILD_SUBREAPER = 36


class Watch:
    """Every process a run starts, while it runs and after it ends.

    The test process becomes a *subreaper* (``prctl(PR_SET_CHILD_SUBREAPER)``, Linux):
    a process whose parent ends is re-parented to it instead of to init, so an orphan
    stays among its descendants and can be found.  :meth:`poll` records the descendants
    seen; :meth:`orphans` waits for them to end and returns (and kills) those left.
    """

    def __init__(self):
        import ctypes

        self._libc = ctypes.CDLL(None, use_errno=True)
        self._before = set(descendants(os.getpid()))
        self.seen: set[int] = set()

    def __enter__(self):
        self._libc.prctl(_PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0)
        return self

    def poll(self) -> None:
        self.seen |= set(descendants(os.getpid())) - self._before

    def orphans(self, seconds: float = 15.0) -> list[int]:
        self.poll()
        return left_after(sorted(self.seen), seconds)

    def __exit__(self, *exc):
        self._libc.prctl(_PR_SET_CHILD_SUBREAPER, 0, 0, 0, 0)
        for pid in sorted(self.seen):  # reap the re-parented ones that ended
            try:
                os.waitpid(pid, os.WNOHANG)
            except ChildProcessError:
                pass
        return False
