"""``workbench falsify`` on the chapter-4 loop: campaigns, replays, bad input, Dask."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from vehicle_workbench.analysis import cli
from vehicle_workbench.analysis.yaw.falsify_loop import YawLoop

DATA = Path(__file__).parent / "data"
REQUIREMENTS = Path(cli.__file__).parent / "yaw" / "requirements"

SMALL = """\
system = "yaw"
horizon = 1.5

[requirement]
name = "small"
formula = "always[0,1.5] ((faulted >= 0.5) implies (abs(gamma - gamma_ref) <= 0.05))"

[space]
faults = [1, 1]
wheels = [1, 2]
onset = [0.2, 1.2]
factor = [0.0, 1.0]

[search]
budget = 12
seed = 3
batch = 6
"""


def _run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "vehicle_workbench.analysis.cli", "falsify",
                           *map(str, args)], capture_output=True, text=True, cwd=cwd,
                          timeout=600)


def test_the_committed_counterexample_replays_and_is_violated():
    proc = _run("--replay", DATA / "tracking_counterexample.toml")
    assert proc.returncode == 1, proc.stderr
    assert "tracking: VIOLATED, robustness -0.007" in proc.stdout
    assert "rtamt and the workbench agree" in proc.stdout


def test_a_road_below_the_seeds_spins_the_car_without_a_fault():
    """The committed counterexample of a campaign over road adhesion (no fault at all): the
    seed's bound max|beta| <= 0.3678 holds on the seed's road only."""
    proc = _run("--replay", DATA / "road_counterexample.toml")
    assert proc.returncode == 1, proc.stderr
    assert "wheels = []" in (DATA / "road_counterexample.toml").read_text()
    robustness = float(proc.stdout.split("robustness ")[1].split()[0])
    assert robustness < -0.1            # |beta| well past the bound: the car spins
    assert "rtamt and the workbench agree" in proc.stdout


def test_the_seeds_road_is_the_seeds_model_bit_for_bit():
    """road_adhesion = 1 takes the fused function the ledger's runs use, not the road's."""
    from vehicle_workbench.sim.yaw.closed_loop import simulate
    from vehicle_workbench.sim.yaw.config import YawConfig
    from vehicle_workbench.sim.yaw.scenarios import SCENARIOS

    config = YawConfig(controller="held", t_end=3.0)
    seed = simulate(SCENARIOS["one_fault"], config)
    loop = YawLoop(t_end=3.0)
    point = loop.point({"wheels": [4], "onset_T4": 2.5, "factor_T4": 0.0,
                        "road_adhesion": 1.0})
    assert simulate(loop.scenario(point), config).z.tobytes() == seed.z.tobytes()
    slippery = loop.point({"wheels": [4], "onset_T4": 2.5, "factor_T4": 0.0,
                           "road_adhesion": 0.9})
    assert simulate(loop.scenario(slippery), config).z.tobytes() != seed.z.tobytes()


def test_a_campaign_writes_its_outputs_and_a_found_scenario_replays(tmp_path):
    req = tmp_path / "small.toml"
    req.write_text(SMALL.replace("<= 0.05", "<= 0.001"))   # violated at once after a fault
    out = tmp_path / "out"
    proc = _run(req, "--out", out, "--workers", "1")
    assert proc.returncode == 1, proc.stderr
    assert "small: FALSIFIED" in proc.stdout
    d = json.loads((out / "campaign.json").read_text())
    assert d["counterexample"]["replayed_robustness"] < -d["counterexample"]["margin"]
    assert {"convergence.png", "best_run.png"} <= {p.name for p in (out / "figures").iterdir()}
    assert "falsified" in (out / "report.md").read_text()
    again = _run("--replay", out / "counterexample.toml")
    assert again.returncode == 1 and "VIOLATED" in again.stdout


def test_nothing_found_reports_the_bound(tmp_path):
    req = tmp_path / "small.toml"
    req.write_text(SMALL.replace("<= 0.05", "<= 5.0"))
    proc = _run(req, "--out", tmp_path / "out", "--search", "random", "--no-figures",
                "--workers", "1")
    assert proc.returncode == 0, proc.stderr
    d = json.loads((tmp_path / "out" / "campaign.json").read_text())
    assert d["counterexample"] is None and d["random_runs"] == 12
    assert d["violation_probability_bound"] == pytest.approx(1 - 0.05 ** (1 / 12))
    assert "P(violation) <= 0.2209 at 95 %" in proc.stdout


def test_a_dask_cluster_gives_the_campaign_of_one_worker(tmp_path):
    from dask.distributed import LocalCluster

    req = tmp_path / "small.toml"
    req.write_text(SMALL)
    one = _run(req, "--out", tmp_path / "one", "--workers", "1", "--no-figures")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        remote = _run(req, "--out", tmp_path / "dask", "--scheduler",
                      cluster.scheduler_address, "--no-figures")
    assert one.returncode == remote.returncode, (one.stderr, remote.stderr)
    assert ((tmp_path / "one" / "campaign.json").read_text()
            == (tmp_path / "dask" / "campaign.json").read_text())


def test_the_ledgers_requirements_files_parse():
    from vehicle_workbench.analysis.checks.falsify import requirement_file, tracking_limit

    assert requirement_file("beta_bound").formula == "always[0,10] (abs(beta) <= 0.3678)"
    assert f"<= {tracking_limit():.4g})" in requirement_file("tracking").formula


BAD = [
    ("", "system = \"yaw\" (the chapter-4 loop) is required"),
    ("system = 'yaw'\n[requirement]\nformula = 'always[0,1] (beta <= 1)'\n[spaces]\n",
     "unknown keys ['spaces']"),
    ("system = 'car'\n[requirement]\nformula = 'always[0,1] (beta <= 1)'\n", "unknown system"),
    ("system = 'yaw'\n[requirement]\nformula = 'always[0,1] (bta <= 1)'\n",
     "unknown signal 'bta'"),
    ("system = 'yaw'\n[requirement]\nformula = 'beta until gamma'\n", "Until is not supported"),
    ("system = 'yaw'\n[requirement]\nformula = 'always[0,11] (beta <= 1)'\n",
     "looks 11 s ahead"),
    ("system = 'yaw'\n[requirement]\nformula = 'always[0,1] (beta <= 1)'\n[space]\n"
     "onset = [5, 2]\n", "space.onset"),
    ("system = 'yaw'\n[requirement]\nformula = 'always[0,1] (beta <= 1)'\n[space]\n"
     "wheels = [5]\n", "space.wheels"),
    ("system = 'yaw'\n[requirement]\nformula = 'always[0,1] (beta <= 1)'\n[space]\n"
     "road_adhesion = [0, 1]\n", "space.road_adhesion"),
    ("system = 'yaw'\n[requirement]\nformula = 'always[0,1] (beta <= 1)'\n[space]\n"
     "kappa = [0, 1]\n", "space: unknown keys ['kappa']"),
    ("system = 'yaw'\n[requirement]\nformula = 'always[0,1] (beta <= 1)'\n[search]\n"
     "budget = 0\n", "search.budget"),
    ("system = 'yaw'\n[requirement]\nformula = '__import__(\"os\")'\n", "does not parse"),
    ("system = [\n", "not valid TOML"),
]


@pytest.mark.parametrize("text, message", BAD)
def test_a_bad_requirements_file_is_one_line_and_exit_2(tmp_path, capsys, text, message):
    path = tmp_path / "req.toml"
    path.write_text(text)
    assert cli.main(["falsify", str(path), "--no-figures"]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


@pytest.mark.parametrize("args, message", [
    (["--replay", "{tmp}/none.toml"], "cannot read it"),
    (["{tmp}"], "cannot read it"),
    (["--replay", "{req}"], "needs a [scenario] table"),
    ([], "give a requirements file or --replay"),
    (["{req}", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "exclude each other"),
    (["{req}", "--scheduler", "not an address"], "--scheduler"),
])
def test_bad_arguments_are_one_line_and_exit_2(tmp_path, capsys, args, message):
    req = tmp_path / "req.toml"
    req.write_text(SMALL)
    argv = [a.format(tmp=tmp_path, req=req) for a in args]
    assert cli.main(["falsify", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_a_scenario_file_is_checked_key_by_key(tmp_path, capsys):
    text = (DATA / "tracking_counterexample.toml").read_text()
    for bad, message in ((text.replace("factor_T2 =", "factor_T3 ="), "unknown keys"),
                         (text.replace("wheels = [2]", "wheels = [2, 2]"), "scenario.wheels"),
                         (text.replace("onset_T2 = 1.0", "onset_T2 = -1.0"), "scenario.onset_T2")):
        path = tmp_path / "s.toml"
        path.write_text(bad)
        assert cli.main(["falsify", "--replay", str(path)]) == 2
        assert message in capsys.readouterr().err
