"""Benchmark modules for ``make bench`` (each registers with ``analysis.bench.benchmark``)."""
