"""The content-keyed disk cache of the chapter-3 symbolic pipeline."""
from __future__ import annotations

import pickle

import pytest

from vehicle_workbench.proofs.braking.controllability import chapter3_symbolic
from vehicle_workbench.proofs.symbolic_cache import cache_dir, cache_key, disk_cache


@pytest.fixture
def tmp_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.delenv("VEHICLE_WORKBENCH_CACHE", raising=False)
    return tmp_path / "vehicle-workbench"


def _counted():
    calls = []

    def square(x):
        calls.append(x)
        return {"square": x * x}
    return square, calls


def test_entries_are_written_read_and_corrupt_ones_recomputed(tmp_cache):
    square, calls = _counted()
    assert cache_dir() == tmp_cache
    assert disk_cache("vehicle_workbench.proofs.options")(square)(4) == {"square": 16}
    entries = list(tmp_cache.glob("square-*.pickle"))
    assert len(entries) == 1 and calls == [4]
    assert disk_cache("vehicle_workbench.proofs.options")(square)(4) == {"square": 16}  # a fresh process
    assert calls == [4]  # ... read it from disk
    entries[0].write_bytes(b"not a pickle")
    assert disk_cache("vehicle_workbench.proofs.options")(square)(4) == {"square": 16}
    assert calls == [4, 4]  # recomputed silently, and rewritten
    assert pickle.loads(entries[0].read_bytes()) == {"square": 16}


def test_the_cache_can_be_switched_off(tmp_cache, monkeypatch):
    monkeypatch.setenv("VEHICLE_WORKBENCH_CACHE", "off")
    square, calls = _counted()
    disk_cache("vehicle_workbench.proofs.options")(square)(3)
    assert calls == [3] and not tmp_cache.exists()


def test_key_depends_on_sources_arguments_and_name():
    base = cache_key("f", ("vehicle_workbench.proofs.options",), (1,))
    assert base == cache_key("f", ("vehicle_workbench.proofs.options",), (1,))
    assert base != cache_key("f", ("vehicle_workbench.proofs.options", "vehicle_workbench.proofs.braking.friction"), (1,))
    assert base != cache_key("f", ("vehicle_workbench.proofs.options",), (2,))
    assert base != cache_key("g", ("vehicle_workbench.proofs.options",), (1,))


def test_warm_results_equal_cold_ones(tmp_cache):
    cold = chapter3_symbolic.__wrapped__("v", "chord")
    warm = pickle.loads(pickle.dumps(cold))
    assert warm == cold
    assert warm.structure.det_M12 == cold.structure.det_M12
    assert warm.identity.residual == 0
