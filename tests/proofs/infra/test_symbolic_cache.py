"""The content-keyed, authenticated disk cache of the chapter-3 symbolic pipeline."""
from __future__ import annotations

import os
import pickle
import threading

import pytest

from vehicle_workbench.proofs.braking.controllability import chapter3_symbolic
from vehicle_workbench.proofs.infra.symbolic_cache import (
    _secret,
    _tag,
    cache_dir,
    cache_key,
    disk_cache,
    key_path,
)

OPTIONS = "vehicle_workbench.proofs.options"
FRICTION = "vehicle_workbench.proofs.braking.friction"


@pytest.fixture
def tmp_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    monkeypatch.delenv("VEHICLE_WORKBENCH_CACHE", raising=False)
    return tmp_path / "cache" / "vehicle-workbench"


def _counted():
    calls = []

    def square(x):
        calls.append(x)
        return {"square": x * x}
    return square, calls


def _entry(tmp_cache):
    entries = list(tmp_cache.glob("square-*.pickle"))
    assert len(entries) == 1
    return entries[0]


def _key(square, x):
    return cache_key(f"{square.__module__}.{square.__qualname__}",
                     (square.__module__, OPTIONS), (x,))


def test_entries_are_written_read_and_corrupt_ones_recomputed(tmp_cache):
    square, calls = _counted()
    assert cache_dir() == tmp_cache
    assert disk_cache(OPTIONS)(square)(4) == {"square": 16}
    entry = _entry(tmp_cache)
    assert calls == [4]
    assert disk_cache(OPTIONS)(square)(4) == {"square": 16}  # a fresh memo: read from disk
    assert calls == [4]
    entry.write_bytes(b"not a pickle")
    assert disk_cache(OPTIONS)(square)(4) == {"square": 16}
    assert calls == [4, 4]  # recomputed silently, and rewritten
    assert disk_cache(OPTIONS)(square)(4) == {"square": 16} and calls == [4, 4]


def test_the_secret_lives_outside_the_cache_and_is_private(tmp_cache):
    square, _ = _counted()
    disk_cache(OPTIONS)(square)(2)
    assert key_path().exists() and tmp_cache not in key_path().parents
    assert key_path().stat().st_mode & 0o077 == 0


class _Exploit:
    marker = None

    def __reduce__(self):
        return (open, (self.marker, "w"))


def test_a_crafted_pickle_never_runs(tmp_cache, tmp_path):
    square, calls = _counted()
    disk_cache(OPTIONS)(square)(5)
    entry = _entry(tmp_cache)
    marker = tmp_path / "pwned"
    _Exploit.marker = str(marker)
    entry.write_bytes(entry.read_bytes()[:32] + pickle.dumps(_Exploit()))  # old tag, new body
    assert disk_cache(OPTIONS)(square)(5) == {"square": 25}
    assert not marker.exists() and calls == [5, 5]


def test_an_altered_valid_entry_is_rejected(tmp_cache):
    square, calls = _counted()
    disk_cache(OPTIONS)(square)(6)
    entry = _entry(tmp_cache)
    data = entry.read_bytes()
    forged = pickle.dumps({"square": 0})
    entry.write_bytes(data[:32] + forged)  # a well-formed pickle of a wrong answer
    assert disk_cache(OPTIONS)(square)(6) == {"square": 36} and calls == [6, 6]


def test_an_entry_moved_from_another_key_is_rejected(tmp_cache):
    square, calls = _counted()
    disk_cache(OPTIONS)(square)(7)
    seven = _entry(tmp_cache)
    data = seven.read_bytes()
    seven.unlink()
    disk_cache(OPTIONS)(square)(8)
    eight = _entry(tmp_cache)
    eight.write_bytes(data)  # authentic, but for x = 7
    assert disk_cache(OPTIONS)(square)(8) == {"square": 64} and calls == [7, 8, 8]


def test_a_wrong_type_is_recomputed(tmp_cache):
    square, calls = _counted()
    disk_cache(OPTIONS, returns=dict)(square)(3)
    entry = _entry(tmp_cache)
    payload = pickle.dumps(["not", "a", "dict"])
    entry.write_bytes(_tag(_secret(), _key(square, 3), payload) + payload)  # authentic
    assert disk_cache(OPTIONS, returns=dict)(square)(3) == {"square": 9} and calls == [3, 3]


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this platform")
def test_a_fifo_entry_does_not_hang(tmp_cache):
    square, calls = _counted()
    disk_cache(OPTIONS)(square)(9)
    entry = _entry(tmp_cache)
    entry.unlink()
    os.mkfifo(entry)
    result = []
    worker = threading.Thread(target=lambda: result.append(disk_cache(OPTIONS)(square)(9)),
                              daemon=True)
    worker.start()
    worker.join(timeout=30)
    assert result == [{"square": 81}] and calls == [9, 9]


def test_the_cache_can_be_switched_off(tmp_cache, monkeypatch):
    monkeypatch.setenv("VEHICLE_WORKBENCH_CACHE", "off")
    square, calls = _counted()
    disk_cache(OPTIONS)(square)(3)
    assert calls == [3] and not tmp_cache.exists()


def test_key_depends_on_sources_arguments_and_name():
    base = cache_key("f", (OPTIONS,), (1,))
    assert base == cache_key("f", (OPTIONS,), (1,))
    assert base != cache_key("f", (OPTIONS, FRICTION), (1,))
    assert base != cache_key("f", (OPTIONS,), (2,))
    assert base != cache_key("g", (OPTIONS,), (1,))


def test_warm_results_equal_cold_ones(tmp_cache):
    cold = chapter3_symbolic.__wrapped__("v", "chord")
    warm = pickle.loads(pickle.dumps(cold))
    assert warm == cold
    assert warm.structure.det_M12 == cold.structure.det_M12
    assert warm.identity.residual == 0
