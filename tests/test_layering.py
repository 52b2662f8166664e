"""The architecture's rules, read from the source by ``ast``.

* Imports point ``proofs <- sim <- analysis``, never back.
* Generic engines (intervals, controllability certificates, solvers, LMIs, the SDC
  checker, the ledger) never import the thesis: its models (``braking``, ``yaw``), its
  ledger checks and claims table (``analysis.checks``) or its option table
  (``proofs.options``).
* No module imports another subpackage's private module (``_name``): across
  subpackages, names come from the package's ``__init__``.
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
GENERIC = ("proofs.infra", "proofs.intervals", "proofs.controllability", "sim.solvers",
           "analysis.sdc",
           "analysis.lmi", "analysis.ledger")
#: Names (the part after the layer) that are the thesis's: its models, its ledger checks
#: and claims, its option table.
THESIS = ("braking", "yaw", "checks", "options")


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


def module_of(path: Path, root: Path = ROOT) -> str:
    """``proofs/intervals/_sign.py`` -> ``proofs.intervals._sign``."""
    return ".".join(path.relative_to(root).with_suffix("").parts)


def upward(path: Path) -> set[str]:
    layer = module_of(path).split(".")[0]
    return {m for m in imported_modules(path) if LAYERS[m.split(".")[0]] > LAYERS[layer]}


def thesis_imports(path: Path) -> set[str]:
    return {m for m in imported_modules(path)
            if len(m.split(".")) > 1 and m.split(".")[1] in THESIS}


def private_imports(path: Path, root: Path = ROOT) -> set[str]:
    """Private modules of another subpackage that a file imports (``proofs.intervals._sign``
    from ``analysis.sdc._properties``); its own package's private modules are its own."""
    me = module_of(path, root)
    package = me if path.name == "__init__.py" else me.rpartition(".")[0]
    found = set()
    for name in imported_modules(path):
        parts = name.split(".")
        private = next((i for i, part in enumerate(parts)
                        if part.startswith("_") and not part.startswith("__")), None)
        if private is None:
            continue
        owner = ".".join(parts[:private])
        if owner != package and not package.startswith(owner + "."):
            found.add(".".join(parts[:private + 1]))
    return found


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


@pytest.mark.parametrize("path", MODULES, ids=module_of)
def test_no_module_imports_another_subpackages_private_module(path):
    assert not private_imports(path), \
        f"{module_of(path)} imports {sorted(private_imports(path))}: import from the package"


#: One planted import of each thesis kind, in each import form the checker must see.
PLANTED_THESIS = {
    "import vehicle_workbench.proofs.braking.model\n": "proofs.braking.model",
    "from vehicle_workbench.sim import yaw\n": "sim.yaw",
    "from vehicle_workbench.analysis.checks import LEDGER\n": "analysis.checks",
    "from vehicle_workbench.analysis import checks\n": "analysis.checks",
    "import vehicle_workbench.proofs.options as options\n": "proofs.options",
    "from vehicle_workbench.proofs.options import OPTIONS\n": "proofs.options",
}


@pytest.mark.parametrize("package", GENERIC)
@pytest.mark.parametrize("line", PLANTED_THESIS, ids=lambda line: line.strip())
def test_a_planted_thesis_import_is_caught_in_each_generic_package(package, line, tmp_path):
    bad = tmp_path.joinpath(*package.split("."), "planted.py")
    bad.parent.mkdir(parents=True)
    bad.write_text("import numpy\n" + line)
    assert PLANTED_THESIS[line] in thesis_imports(bad)


def test_a_planted_private_import_is_caught_and_an_own_one_is_not(tmp_path):
    bad = tmp_path / "analysis" / "sdc" / "planted.py"
    bad.parent.mkdir(parents=True)
    bad.write_text("from vehicle_workbench.proofs.intervals._sign import certify_sign\n"
                   "import vehicle_workbench.analysis.ledger._report\n"
                   "from vehicle_workbench.analysis.sdc._model import sdc_model\n"
                   "from vehicle_workbench.proofs.intervals import certify_sign\n")
    assert private_imports(bad, tmp_path) == {"proofs.intervals._sign",
                                              "analysis.ledger._report"}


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
