"""However a ``check-sdc`` run is stopped, no process it started is left behind.

The run is a tree: the command, its check process, and that process's pool of branch
and bound workers (``--workers 2``).  Each way of stopping it -- Ctrl-C (SIGINT),
SIGTERM, SIGKILL of the command itself (a CI job's timeout, the out-of-memory killer)
and the time limit -- must end every process of the tree within seconds
(:func:`~vehicle_workbench.proofs.infra.parallel.die_with_parent`).  Processes are found
through ``/proc`` (Linux).
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from processes import AVAILABLE, default_sigint, descendants, left_after  # noqa: E402

pytestmark = pytest.mark.skipif(not AVAILABLE, reason="processes are listed through /proc")

#: A model whose controllability search keeps a pool of workers busy for minutes: the
#: Kalman determinant is the square of x1^2 - 2 x1 x2 + x2^2 + 1e-9, written so that
#: interval arithmetic cannot see that it is positive.
SLOW = """\
states = ["x1", "x2"]
inputs = ["u"]
[model]
f = ["x2", "0"]
B = [["0"], ["x1**2 - 2*x1*x2 + x2**2 + 1e-9"]]
A = [["0", "1"], ["0", "0"]]
[domain]
x1 = [-2, 2]
x2 = [-2, 2]
"""


def _start(tmp_path: Path, *extra: str) -> tuple[subprocess.Popen, list[int]]:
    path = tmp_path / "slow.toml"
    path.write_text(SLOW)
    proc = subprocess.Popen(
        [sys.executable, "-m", "vehicle_workbench.analysis.cli", "check-sdc", str(path),
         "--workers", "2", "--max-boxes", "10000000", *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=default_sigint)
    deadline = time.monotonic() + 120
    tree: list[int] = []
    while time.monotonic() < deadline and len(tree) < 3:  # check process + 2 workers
        time.sleep(0.2)
        tree = descendants(proc.pid)
        if proc.poll() is not None:
            break
    assert len(tree) >= 3, f"the pool did not start: {tree}, {proc.communicate()}"
    return proc, tree


@pytest.mark.parametrize(("signum", "code", "message"), [
    (signal.SIGINT, 130, "interrupted"),
    (signal.SIGTERM, 143, "terminated (SIGTERM)"),
    (signal.SIGKILL, -signal.SIGKILL, None),
])
def test_a_signal_to_the_command_ends_every_process_it_started(signum, code, message,
                                                               tmp_path):
    proc, tree = _start(tmp_path, "--time-limit", "300")
    os.kill(proc.pid, signum)
    try:
        out, err = proc.communicate(timeout=30)
    finally:
        left = left_after(tree)
    assert not left, f"still running after {signal.Signals(signum).name}: {left}"
    assert proc.returncode == code
    if message is not None:
        assert err.strip() == f"workbench check-sdc: {message}" and "Traceback" not in err


def test_the_time_limit_ends_every_process_it_started(tmp_path):
    proc, tree = _start(tmp_path, "--time-limit", "8")
    try:
        out, err = proc.communicate(timeout=60)
    finally:
        left = left_after(tree)
    assert not left, f"still running after the time limit: {left}"
    assert proc.returncode == 3 and "time limit" in out and not err
