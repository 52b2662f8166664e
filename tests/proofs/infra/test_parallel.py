"""The executors of ``proofs.infra.parallel`` and a branch and bound that does not depend on
them."""
import dataclasses

import pytest
import sympy as sp

from vehicle_workbench.proofs.infra import parallel
from vehicle_workbench.proofs.intervals import _sign, certify_sign

x, y = sp.symbols("x y", real=True)
EXPR = sp.sin(3 * x) * sp.cos(2 * y) - x * y / 3 + sp.exp(x) / 10
BOX = [(-2, 2), (-2, 2)]


def _certificate(executor, **kw):
    cert = certify_sign(EXPR, (x, y), BOX, max_boxes=6000, executor=executor, **kw)
    return dataclasses.replace(cert, seconds=0.0)


@pytest.fixture(scope="module")
def serial_certificate():
    return _certificate(parallel.serial())


def test_map_keeps_order_on_every_executor():
    pool = parallel.processes(2)
    try:
        assert pool.map(abs, list(range(-200, 0))) == list(range(200, 0, -1))
    finally:
        pool.close()
    assert parallel.serial().map(abs, [-1, -2]) == [1, 2]
    parts = parallel.chunks(list(range(10)), pool)
    assert [k for part in parts for k in part] == list(range(10)) and len(parts) > 1


def test_local_and_context():
    assert repr(parallel.local(1)) == "serial()"
    assert parallel.local(None).workers >= 1
    with parallel.using(parallel.processes(3), close=True) as ex:
        assert parallel.current() is ex
    assert repr(parallel.current()) == "serial()"
    with pytest.raises(ValueError):
        parallel.processes(0)


def test_many_boxes_same_certificate_with_two_workers(serial_certificate):
    assert serial_certificate.boxes == 6000          # many boxes: batches go to the pool
    pool = parallel.processes(2)
    try:
        assert _certificate(pool) == serial_certificate
    finally:
        pool.close()


def test_workers_really_used(monkeypatch, serial_certificate):
    calls = []
    real = _sign._enclose_boxes

    def spy(task):
        calls.append(len(task[3]))
        return real(task)
    monkeypatch.setattr(_sign, "_enclose_boxes", spy)

    class Recording:                                  # in-process, but "two workers"
        workers = 2

        def map(self, fn, items, timeout=None):
            return [fn(item) for item in items]

        def close(self):
            pass
    assert _certificate(Recording()) == serial_certificate
    assert sum(calls) > 4000


def test_lost_tasks_are_recomputed(serial_certificate):
    class Lossy:                                      # every other task "times out"
        workers = 2

        def map(self, fn, items, timeout=None):
            return [fn(item) if k % 2 else None for k, item in enumerate(items)]

        def close(self):
            pass
    assert _certificate(Lossy()) == serial_certificate


def test_deadline_on_a_pool_does_not_hang():
    pool = parallel.processes(2)
    try:
        cert = certify_sign(EXPR, (x, y), BOX, max_boxes=10**6, min_width=1e-12,
                            time_limit=0.5, executor=pool)
    finally:
        pool.close()
    assert not cert.complete and cert.sign is None and cert.seconds < 30


def test_dask_local_cluster_same_certificate(serial_certificate):
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster:
        ex = parallel.dask(cluster.scheduler_address)
        try:
            assert _certificate(ex) == serial_certificate
        finally:
            ex.close()
