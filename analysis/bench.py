"""``make bench``: benchmarks as ratios against a baseline measured in the same run.

A benchmark is a function registered with ``@benchmark("name")`` in a module of
:mod:`analysis.benchmarks`; it returns a dict with at least ``seconds`` and, when it
has one, ``baseline_seconds`` and ``ratio`` (baseline / measured: > 1 means faster than
the baseline).  Timings never appear in test assertions.

``--quick`` (``make bench QUICK=1``, run by CI) runs every benchmark on small sizes
(:func:`pick`) with one repetition: its figures mean little, but every benchmark's code
runs, so the script cannot rot between full runs.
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

__all__ = ["benchmark", "timed", "pick", "quick", "run", "main"]

_BENCHMARKS: dict[str, Callable[[], dict[str, Any]]] = {}
_QUICK = [False]


def quick() -> bool:
    """Whether this run is the quick one (``--quick``)."""
    return _QUICK[0]


def pick(full, small):
    """``small`` in a quick run, else ``full`` (a size, a count, a list of cases)."""
    return small if _QUICK[0] else full


def benchmark(name: str):
    """Register a benchmark function under ``name``."""
    def register(fn):
        _BENCHMARKS[name] = fn
        return fn
    return register


def timed(fn: Callable[[], Any], repeat: int = 3) -> tuple[float, Any]:
    """Best wall time of ``repeat`` calls (seconds) and the last result."""
    best, result = float("inf"), None
    for _ in range(1 if quick() else repeat):
        start = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - start)
    return best, result


def run(only: list[str] | None = None, fast: bool = False) -> dict[str, Any]:
    """Run the registered benchmarks (those whose name starts with one of ``only``).

    Parameters
    ----------
    only : list of str or None
        Name prefixes; None runs all.
    fast : bool
        The quick run (small sizes, one repetition).

    Returns
    -------
    dict
        ``{"machine": ..., "quick": bool, "benchmarks": {name: result}}``.
    """
    import vehicle_workbench.analysis.benchmarks as pkg

    for info in pkgutil.iter_modules(pkg.__path__):
        importlib.import_module(f"{pkg.__name__}.{info.name}")
    # under ``python -m`` this module is ``__main__``; the benchmarks registered into
    # the importable ``analysis.bench``
    module = importlib.import_module("vehicle_workbench.analysis.bench")
    registry = module._BENCHMARKS
    module._QUICK[0] = fast
    results = {}
    for name, fn in sorted(registry.items()):
        if only and not any(name.startswith(o) for o in only):
            continue
        results[name] = fn()
        print(f"{name}: " + ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                                      for k, v in results[name].items()))
    return {"machine": {"python": platform.python_version(), "processor": platform.machine(),
                        "cores": __import__("os").cpu_count()},
            "quick": fast, "benchmarks": results}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m vehicle_workbench.analysis.bench")
    parser.add_argument("--out", type=Path, default=Path("out/bench.json"))
    parser.add_argument("--only", action="append", help="benchmark name prefix")
    parser.add_argument("--quick", action="store_true",
                        help="small sizes, one repetition: checks every benchmark runs")
    args = parser.parse_args(argv)
    doc = run(args.only, fast=args.quick)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"written {args.out}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
