"""``check-sdc --workers N`` and ``--scheduler ADDRESS`` give the same report (but seconds)."""
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

# the benchmark's model whose controllability search has batches of boxes to send
from vehicle_workbench.analysis.benchmarks.parallel import SEARCHED

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

WORKBENCH = str(Path(sys.executable).parent / "workbench")
EXAMPLES = Path(__file__).resolve().parents[3] / "analysis" / "sdc" / "examples"


def _stripped(report):
    """The report without what depends on the clock (seconds, rates)."""
    if isinstance(report, dict):
        return {k: _stripped(v) for k, v in report.items() if k != "seconds"}
    if isinstance(report, list):
        return [_stripped(v) for v in report]
    if isinstance(report, str):
        return re.sub(r"[\d.]+ boxes/s", "N boxes/s", report)
    return report


def _check(tmp_path, name, *options):
    out = tmp_path / f"{name}-{'-'.join(options).replace('/', '_').replace(':', '_')}.json"
    done = subprocess.run([WORKBENCH, "check-sdc",
                           str(EXAMPLES / f"{name}.sdc.toml"), "--json", str(out), *options],
                          capture_output=True, text=True, timeout=600)
    return done.returncode, json.loads(out.read_text())


@pytest.mark.parametrize("name, code", [("pendulum", 0), ("braking_chord", 1)])
def test_one_worker_gives_the_golden_report(tmp_path, name, code):
    # the golden file is the report with the default workers (one per core: two here)
    # and the default time limit (600 s), compared by test_golden; one worker under a
    # fifth of that limit must give it too, field by field (for braking_chord this is
    # also test_time_limit's check that an example keeps its verdict under 120 s)
    from golden_files import GOLDEN, differences, without_timings

    rc, one = _check(tmp_path, name, "--workers", "1", "--time-limit", "120")
    assert rc == code
    golden = json.loads((GOLDEN / f"{name}.sdc.json").read_text())
    assert (one.pop("time_limit"), golden.pop("time_limit")) == (120.0, 600.0)
    assert not differences(golden, without_timings(one))


@pytest.mark.parametrize("value", ["0", "257", "two", "-1"])
def test_workers_validated(value):
    done = subprocess.run([WORKBENCH, "check-sdc",
                           str(EXAMPLES / "pendulum.sdc.toml"), "--workers", value],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "--workers" in done.stderr


def test_check_sdc_rejects_bad_workers_and_scheduler():
    from vehicle_workbench.analysis.sdc._checker import check_sdc
    from vehicle_workbench.analysis.sdc._loader import load_sdc
    from vehicle_workbench.proofs.infra.errors import InvalidArgument

    model = load_sdc(EXAMPLES / "pendulum.sdc.toml")
    with pytest.raises(InvalidArgument, match="workers"):
        check_sdc(model, workers=0)
    with pytest.raises(InvalidArgument, match="scheduler"):
        check_sdc(model, scheduler="  ")




def _run_file(path, out, *options):
    done = subprocess.run([WORKBENCH, "check-sdc", str(path), "--json", str(out), *options],
                          capture_output=True, text=True, timeout=600)
    return done, json.loads(out.read_text()) if out.exists() else None


def test_the_scheduler_runs_the_branch_and_bound_with_the_same_report(tmp_path):
    from dask.distributed import LocalCluster
    from distributed.diagnostics.plugin import SchedulerPlugin

    class Finished(SchedulerPlugin):
        """Counts the tasks the scheduler saw finish."""

        def __init__(self):
            self.count = 0

        def transition(self, key, start, finish, *args, **kwargs):
            if finish == "memory":
                self.count += 1
    path = tmp_path / "searched.toml"
    path.write_text(SEARCHED)
    serial, one = _run_file(path, tmp_path / "one.json", "--workers", "1", "--max-boxes",
                            "3000")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        finished = Finished()
        cluster.scheduler.add_plugin(finished)
        remote, report = _run_file(path, tmp_path / "cluster.json", "--scheduler",
                                   cluster.scheduler_address, "--max-boxes", "3000")
    assert remote.returncode == serial.returncode == 3, (remote.stderr, serial.stderr)
    assert finished.count > 0  # the work reached the cluster
    assert _stripped(report) == _stripped(one)


@pytest.mark.parametrize("address", ["foo", "not a url at all", "tcp://127.0.0.1",
                                     "tcp://127.0.0.1:99999", "http://127.0.0.1:8786"])
def test_a_malformed_scheduler_address_is_a_usage_error(address):
    done = subprocess.run([WORKBENCH, "check-sdc", str(EXAMPLES / "pendulum.sdc.toml"),
                           "--scheduler", address], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2 and "--scheduler" in done.stderr
    assert done.stderr.count("\n") == 1 and not done.stdout


def test_an_unreachable_scheduler_is_exit_2_in_one_line():
    # nothing listens on port 1; the connection gives up after CONNECT_SECONDS
    done = subprocess.run([WORKBENCH, "check-sdc", str(EXAMPLES / "pendulum.sdc.toml"),
                           "--scheduler", "tcp://127.0.0.1:1"], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 2 and "cannot reach a Dask scheduler" in done.stderr
    assert done.stderr.count("\n") == 1 and not done.stdout
