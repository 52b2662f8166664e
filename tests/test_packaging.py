"""Packaging: one top-level import name, the explicit package list against the folders,
and a ``requires-python`` that the code keeps."""
from __future__ import annotations

import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
SETUPTOOLS = PYPROJECT["tool"]["setuptools"]
NAMESPACE = "vehicle_workbench"


def folder_packages() -> set[str]:
    """Every folder of the three layers holding an ``__init__.py``, as an import name."""
    found = set()
    for layer in ("proofs", "sim", "analysis"):
        for init in (ROOT / layer).rglob("__init__.py"):
            parts = init.parent.relative_to(ROOT).parts
            found.add(".".join((NAMESPACE,) + parts))
    return found


def test_the_package_list_is_the_folder_tree():
    assert set(SETUPTOOLS["packages"]) == folder_packages()


def test_the_three_folders_map_under_one_name():
    assert SETUPTOOLS["package-dir"] == {f"{NAMESPACE}.{layer}": layer
                                         for layer in ("proofs", "sim", "analysis")}


def test_requires_python_is_what_the_code_needs():
    # tomllib (the SDC loader) is 3.11+; the lock pins packages that need 3.11
    assert PYPROJECT["project"]["requires-python"] == ">=3.11"
    assert sys.version_info >= (3, 11)


@pytest.mark.slow
def test_the_wheel_installs_one_top_level_name(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps",
                    "--no-build-isolation", "--wheel-dir", str(tmp_path), str(ROOT)],
                   check=True, capture_output=True)
    wheel, = tmp_path.glob("*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    top = {n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")}
    assert top == {NAMESPACE}
    assert f"{NAMESPACE}/analysis/sdc/examples/pendulum.sdc.toml" in names
    assert f"{NAMESPACE}/analysis/ledger/claims.schema.json" in names
    assert not any(n.startswith(f"{NAMESPACE}/__init__") for n in names)


def test_importing_the_sim_package_loads_no_sympy():
    # a fresh interpreter: this test process has sympy loaded already
    code = ("import sys, vehicle_workbench.sim, vehicle_workbench.sim.braking, "
            "vehicle_workbench.sim.yaw, vehicle_workbench.proofs, vehicle_workbench.analysis; "
            "print('sympy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "False"


def _layout_paths() -> set[str]:
    """The backticked paths of the README's layout table (``proofs/intervals/``, ...)."""
    import re

    text = (ROOT / "README.md").read_text()
    section = text.split("\n## Layout\n", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| `")]
    return {path for row in rows for path in re.findall(r"`([\w./*]+)`", row.split(" | ")[0])}


def test_the_readme_layout_table_is_the_folder_tree():
    listed = _layout_paths()
    subpackages = {".".join(p.split(".")[1:]).replace(".", "/") + "/"
                   for p in folder_packages() if p.count(".") == 2}
    assert subpackages <= listed, f"not in the README's layout: {sorted(subpackages - listed)}"
    for path in listed:
        if path.endswith("*.py"):
            assert list((ROOT / path[:-len("*.py")]).glob("*.py")), path
        else:
            assert (ROOT / path).is_dir(), f"the README's layout lists {path}, not in the tree"


def test_the_readme_states_the_claim_counts_and_option_defaults_the_tables_have():
    import re

    from vehicle_workbench.analysis.checks import CLAIMS, LEDGER
    from vehicle_workbench.proofs.options import OPTIONS

    text = " ".join((ROOT / "README.md").read_text().split())
    seed = sum(not c.added for c in CLAIMS.values())
    pending = sum(c not in LEDGER.registered() for c in CLAIMS)
    assert (f"{len(CLAIMS)} claims, {seed} stated by the seed and {len(CLAIMS) - seed} the "
            f"workbench adds, of which {pending} wait") in text
    stated = re.findall(r"`(\w+)\.(\w+) = ([^`]+)`", text)
    assert len(stated) >= 8
    for section, name, value in stated:
        assert str(OPTIONS[section][name].default) == value, (section, name, value)
