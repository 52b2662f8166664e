"""``make bench``: what the pytest plugin costs a session that has no ``*.sdc.toml`` file.

A project of one trivial test, collected by a fresh ``python -m pytest`` process with
the plugin (the entry point pytest loads in every session of an environment where the
workbench is installed) and without it (``-p no:vehicle_workbench``, the baseline),
alternately, A B A B: whole processes, so that imports count.  ``extra_seconds`` is
the best with-plugin time less the best baseline time (the issue's bound: 0.2 s).
"""
from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

from vehicle_workbench.analysis.bench import benchmark, pick

__all__ = ["session_startup"]


def _session(folder: Path, *args: str) -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                    "--co", *args], cwd=folder, check=True, capture_output=True)
    return time.perf_counter() - start


@benchmark("plugin.session_startup")
def session_startup() -> dict:
    """Best time of a collecting pytest session with and without the plugin."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "test_one.py").write_text("def test_one():\n    pass\n")
        with_plugin, without = [], []
        for _ in range(pick(5, 1)):
            with_plugin.append(_session(folder))
            without.append(_session(folder, "-p", "no:vehicle_workbench"))
    seconds, baseline = min(with_plugin), min(without)
    return {"seconds": seconds, "baseline_seconds": baseline, "ratio": baseline / seconds,
            "extra_seconds": seconds - baseline, "target_extra_seconds": 0.2,
            "baseline": "the same session with -p no:vehicle_workbench"}
