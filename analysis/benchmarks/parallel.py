"""Parallel branch and bound: the chapter-3 envelope certificate on 1 and 2 local workers
and on a Dask ``LocalCluster``, and ``check_sdc --scheduler`` on that cluster.

Each configuration runs in a fresh interpreter (the certificate and its slope zero set
are memoised per process), with ``OMP_NUM_THREADS=OPENBLAS_NUM_THREADS=1`` in its
environment and in that of its workers
(:data:`~vehicle_workbench.proofs.infra.parallel.WORKER_ENV`),
so that the workers do not oversubscribe the cores with BLAS threads.  Baseline, in the
same run: one worker (in process).  ``ratio`` = baseline / measured (the speedup).  Every
figure carries :func:`os.cpu_count`, :func:`os.getloadavg` before it and the BLAS
thread settings: on a loaded machine the speedup is bounded by the idle cores.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys

from vehicle_workbench.analysis.bench import benchmark, pick
from vehicle_workbench.proofs.infra.parallel import WORKER_ENV

_CHILD = rf"""
import json, sys, time
from vehicle_workbench.proofs.infra import parallel
from vehicle_workbench.proofs.braking.envelope import envelope_certificate
kind, arg, boxes = sys.argv[1], sys.argv[2], int(sys.argv[3])
if kind == "dask":
    from dask.distributed import LocalCluster
    cluster = LocalCluster(n_workers=int(arg), threads_per_worker=1, processes=True,
                           dashboard_address=None, env=dict({WORKER_ENV!r}))
    ex = parallel.dask(cluster.scheduler_address)
else:
    cluster, ex = None, parallel.local(int(arg))
start = time.perf_counter()
with parallel.using(ex, close=True):
    cert = envelope_certificate("lambda_v", "chord", boxes)
seconds = time.perf_counter() - start
if cluster is not None:
    cluster.close()
print(json.dumps({{"seconds": seconds, "fraction": cert.fraction, "boxes": cert.boxes,
                  "counterexamples": len(cert.counterexamples)}}))
"""


def _machine() -> dict:
    return {"cpu_count": os.cpu_count(), "loadavg": list(os.getloadavg()),
            "blas_threads": dict(WORKER_ENV)}


def _run(kind: str, arg: int, child: str = _CHILD, boxes: int | None = None) -> dict:
    """One configuration in a fresh interpreter (``child``'s code, default: the envelope
    certificate): its JSON line, with the machine's state before it."""
    before = _machine()
    env = {**os.environ, **WORKER_ENV}
    boxes = pick(20000, 500) if boxes is None else boxes
    done = subprocess.run([sys.executable, "-c", child, kind, str(arg), str(boxes)],
                          env=env, capture_output=True, text=True, timeout=1800, check=True)
    return {**json.loads(done.stdout.strip().splitlines()[-1]), **before}


def _compare(kind: str, arg: int) -> dict:
    one = _run("local", 1)
    other = _run(kind, arg)
    return {"seconds": other["seconds"], "baseline_seconds": one["seconds"],
            "ratio": one["seconds"] / other["seconds"],
            "same_result": all(one[k] == other[k] for k in ("fraction", "boxes",
                                                            "counterexamples")),
            "cpu_count": os.cpu_count(), "loadavg_baseline": one["loadavg"],
            "loadavg": other["loadavg"], "blas_threads": json.dumps(WORKER_ENV),
            "baseline": "envelope_certificate on 1 worker (in process)"}


@benchmark("parallel.envelope_2_workers")
def two_workers():
    return _compare("local", 2)


@benchmark("parallel.envelope_dask_local_cluster")
def dask_cluster():
    return _compare("dask", 2)


#: A model whose controllability search sends batches of boxes (the Kalman determinant
#: is the square of x1^2 - 2 x1 x2 + x2^2 + 1e-5, which intervals see only by splitting).
SEARCHED = """
states = ["x1", "x2"]
inputs = ["u"]
[model]
f = ["x2", "0"]
B = [["0"], ["x1**2 - 2*x1*x2 + x2**2 + 1e-5"]]
A = [["0", "1"], ["0", "0"]]
[domain]
x1 = [-2, 2]
x2 = [-2, 2]
"""

_CHECK_CHILD = rf"""
import json, sys, time
from vehicle_workbench.analysis.sdc._checker import check_sdc
from vehicle_workbench.analysis.sdc._loader import loads_sdc
from vehicle_workbench.analysis.sdc._output import as_json
kind, arg, boxes = sys.argv[1], sys.argv[2], int(sys.argv[3])
model = loads_sdc({SEARCHED!r})
cluster, tasks = None, None
if kind == "dask":
    from dask.distributed import LocalCluster
    from distributed.diagnostics.plugin import SchedulerPlugin
    class Finished(SchedulerPlugin):
        count = 0
        def transition(self, key, start, finish, *args, **kwargs):
            if finish == "memory":
                Finished.count += 1
    cluster = LocalCluster(n_workers=int(arg), threads_per_worker=1, processes=True,
                           dashboard_address=None, env=dict({WORKER_ENV!r}))
    cluster.scheduler.add_plugin(Finished())
    options = {{"scheduler": cluster.scheduler_address}}
else:
    options = {{"workers": int(arg)}}
start = time.perf_counter()
report = check_sdc(model, max_boxes=boxes, samples=8, **options)
seconds = time.perf_counter() - start
if cluster is not None:
    tasks = Finished.count
    cluster.close()
doc = as_json(report)
for p in doc["properties"]:
    p.pop("seconds", None)
doc.pop("seconds", None)
print(json.dumps({{"seconds": seconds, "report": json.dumps(doc, sort_keys=True),
                  "tasks": tasks}}))
"""


@benchmark("parallel.check_sdc_dask_local_cluster")
def check_sdc_cluster():
    one = _run("local", 1, _CHECK_CHILD, pick(20000, 2000))
    other = _run("dask", 2, _CHECK_CHILD, pick(20000, 2000))
    return {"seconds": other["seconds"], "baseline_seconds": one["seconds"],
            "ratio": one["seconds"] / other["seconds"],
            "same_result": one["report"] == other["report"],
            "tasks_on_the_cluster": other["tasks"],
            "cpu_count": os.cpu_count(), "loadavg_baseline": one["loadavg"],
            "loadavg": other["loadavg"], "blas_threads": json.dumps(WORKER_ENV),
            "baseline": "check_sdc with one worker (in process), same model and budget"}
