"""The architecture's rules, read from the source by ``ast``.

* Imports point ``proofs <- sim <- analysis``, never back.
* Generic engines (intervals, controllability certificates, solvers, LMIs, the SDC
  checker, the ledger) never import the thesis (``braking``, ``yaw``).
* Absolute imports only, no ``import *``.

Every name is compared after stripping the namespace prefix ````: a
comparison of unstripped names would silently check nothing, and
``test_the_checker_catches_an_upward_import`` plants an import of each kind to see it
caught.
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NAMESPACE = "vehicle_workbench"
LAYERS = {"proofs": 0, "sim": 1, "analysis": 2}
GENERIC = ("proofs.intervals", "proofs.controllability", "sim.solvers", "analysis.sdc",
           "analysis.lmi", "analysis.ledger")
THESIS = ("braking", "yaw")


def imported_modules(path: Path) -> set[str]:
    """Project modules a file imports, without the namespace prefix (``sim.yaw.run``)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module)
            names |= {f"{node.module}.{alias.name}" for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level > 0:
            raise AssertionError(f"{path}: relative import; use absolute imports")
    prefix = NAMESPACE + "."
    return {n[len(prefix):] for n in names if n.startswith(prefix)}


def module_of(path: Path) -> str:
    """``proofs/intervals/_sign.py`` -> ``proofs.intervals._sign``."""
    return ".".join(path.relative_to(ROOT).with_suffix("").parts)


def upward(path: Path) -> set[str]:
    layer = module_of(path).split(".")[0]
    return {m for m in imported_modules(path) if LAYERS[m.split(".")[0]] > LAYERS[layer]}


def thesis_imports(path: Path) -> set[str]:
    return {m for m in imported_modules(path)
            if len(m.split(".")) > 1 and m.split(".")[1] in THESIS}


MODULES = sorted(p for layer in LAYERS for p in (ROOT / layer).rglob("*.py"))
GENERIC_MODULES = [p for p in MODULES if module_of(p).startswith(GENERIC)]


def test_every_layer_and_every_generic_package_has_modules():
    assert {module_of(p).split(".")[0] for p in MODULES} == set(LAYERS)
    assert {g for g in GENERIC for p in GENERIC_MODULES if module_of(p).startswith(g)} \
        == set(GENERIC)


@pytest.mark.parametrize("path", MODULES, ids=module_of)
def test_imports_point_downwards(path):
    assert not upward(path), f"{module_of(path)} imports {sorted(upward(path))}"


@pytest.mark.parametrize("path", GENERIC_MODULES, ids=module_of)
def test_generic_engines_never_import_the_thesis(path):
    assert not thesis_imports(path), f"{module_of(path)} imports {sorted(thesis_imports(path))}"


def test_the_checker_catches_an_upward_import(tmp_path):
    bad = tmp_path / "proofs" / "intervals" / "bad.py"
    bad.parent.mkdir(parents=True)
    bad.write_text("from vehicle_workbench.analysis.ledger import check\n"
                   "import vehicle_workbench.sim.yaw.run\n"
                   "from vehicle_workbench.proofs import braking\n"
                   "import numpy\n")
    assert imported_modules(bad) == {"analysis.ledger", "analysis.ledger.check",
                                     "sim.yaw.run", "proofs", "proofs.braking"}
    layer_of = {m.split(".")[0] for m in imported_modules(bad)
                if LAYERS[m.split(".")[0]] > LAYERS["proofs"]}
    assert layer_of == {"analysis", "sim"}
    assert thesis_imports(bad) == {"sim.yaw.run", "proofs.braking"}


def test_no_star_imports():
    for path in MODULES:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                assert all(a.name != "*" for a in node.names), f"import * in {path}"
