"""``make bench``: benchmarks as ratios against a baseline measured in the same run.

A benchmark is a function registered with ``@benchmark("name")`` in a module of
:mod:`analysis.benchmarks`; it returns a dict with at least ``seconds`` and, when it
has one, ``baseline_seconds`` and ``ratio`` (baseline / measured: > 1 means faster than
the baseline).  Timings never appear in test assertions.
"""
from __future__ import annotations

import argparse
import importlib
import json
import pkgutil
import platform
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

__all__ = ["benchmark", "timed", "run", "main"]

_BENCHMARKS: dict[str, Callable[[], dict[str, Any]]] = {}


def benchmark(name: str):
    """Register a benchmark function under ``name``."""
    def register(fn):
        _BENCHMARKS[name] = fn
        return fn
    return register


def timed(fn: Callable[[], Any], repeat: int = 3) -> tuple[float, Any]:
    """Best wall time of ``repeat`` calls (seconds) and the last result."""
    best, result = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - start)
    return best, result


def run(only: list[str] | None = None) -> dict[str, Any]:
    import vehicle_workbench.analysis.benchmarks as pkg

    for info in pkgutil.iter_modules(pkg.__path__):
        importlib.import_module(f"{pkg.__name__}.{info.name}")
    # under ``python -m`` this module is ``__main__``; the benchmarks registered into
    # the importable ``analysis.bench``
    registry = importlib.import_module("vehicle_workbench.analysis.bench")._BENCHMARKS
    results = {}
    for name, fn in sorted(registry.items()):
        if only and not any(name.startswith(o) for o in only):
            continue
        results[name] = fn()
        print(f"{name}: " + ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                                      for k, v in results[name].items()))
    return {"machine": {"python": platform.python_version(), "processor": platform.machine(),
                        "cores": __import__("os").cpu_count()},
            "benchmarks": results}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m vehicle_workbench.analysis.bench")
    parser.add_argument("--out", type=Path, default=Path("out/bench.json"))
    parser.add_argument("--only", action="append", help="benchmark name prefix")
    args = parser.parse_args(argv)
    doc = run(args.only)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"written {args.out}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
