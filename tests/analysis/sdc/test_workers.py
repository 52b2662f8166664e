"""``check-sdc --workers N`` and ``--scheduler ADDRESS`` give the same report (but seconds)."""
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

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
                           str(EXAMPLES / f"{name}.toml"), "--json", str(out), *options],
                          capture_output=True, text=True, timeout=600)
    return done.returncode, json.loads(out.read_text())


@pytest.mark.parametrize("name, code", [("pendulum", 0), ("braking_chord", 1)])
def test_one_or_two_workers_same_report(tmp_path, name, code):
    rc1, one = _check(tmp_path, name, "--workers", "1")
    rc2, two = _check(tmp_path, name, "--workers", "2")
    assert rc1 == rc2 == code
    assert _stripped(one) == _stripped(two)
    if code == 1:
        refuted = [p for p in one["properties"] if p["status"] == "refuted"]
        assert refuted and refuted[0]["counterexample"] == [
            p for p in two["properties"] if p["status"] == "refuted"][0]["counterexample"]


@pytest.mark.parametrize("value", ["0", "257", "two", "-1"])
def test_workers_validated(value):
    done = subprocess.run([WORKBENCH, "check-sdc",
                           str(EXAMPLES / "pendulum.toml"), "--workers", value],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "--workers" in done.stderr


def test_check_sdc_rejects_bad_workers_and_scheduler():
    from vehicle_workbench.analysis.sdc._checker import check_sdc
    from vehicle_workbench.analysis.sdc._loader import load_sdc
    from vehicle_workbench.proofs.errors import InvalidArgument

    model = load_sdc(EXAMPLES / "pendulum.toml")
    with pytest.raises(InvalidArgument, match="workers"):
        check_sdc(model, workers=0)
    with pytest.raises(InvalidArgument, match="scheduler"):
        check_sdc(model, scheduler="  ")


def test_dask_scheduler_same_verdict(tmp_path):
    from dask.distributed import LocalCluster

    rc1, one = _check(tmp_path, "pendulum", "--workers", "1")
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        rc, report = _check(tmp_path, "pendulum", "--scheduler", cluster.scheduler_address)
    assert rc == rc1 == 0
    assert _stripped(report) == _stripped(one)
