"""Every docstring example of the installed package runs and prints what it shows.

Doctests are collected here by walking the *installed* packages (``pkgutil``), not by
path: pytest's ``--doctest-modules`` would import each file a second time under another
name, and the ledger would then register every check twice.
"""
from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

LAYERS = ("vehicle_workbench.proofs", "vehicle_workbench.sim", "vehicle_workbench.analysis")
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def module_names() -> list[str]:
    """Every module of the three layers, by import name."""
    names = []
    for layer in LAYERS:
        pkg = importlib.import_module(layer)
        names.append(layer)
        names += [m.name for m in pkgutil.walk_packages(pkg.__path__, layer + ".")]
    return sorted(names)


def doctests() -> list[doctest.DocTest]:
    found = []
    finder = doctest.DocTestFinder()
    for name in module_names():
        module = importlib.import_module(name)
        found += [t for t in finder.find(module, name) if t.examples
                  and getattr(t, "filename", None) == module.__file__]
    return sorted(found, key=lambda t: t.name)


DOCTESTS = doctests()


def test_the_walk_finds_every_layer_and_examples():
    names = module_names()
    assert {n.split(".")[1] for n in names} == {"proofs", "sim", "analysis"}
    assert "vehicle_workbench.analysis.sdc._checker" in names
    assert len(DOCTESTS) >= 40


def test_each_module_is_imported_once():
    from vehicle_workbench.analysis.checks import LEDGER

    before = LEDGER.registered()
    for name in module_names():
        importlib.import_module(name)
    assert LEDGER.registered() == before


@pytest.mark.parametrize("test", DOCTESTS, ids=lambda t: t.name)
def test_docstring_example(test):
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    out: list[str] = []
    result = runner.run(test, out=out.append, clear_globs=True)
    assert result.failed == 0, "".join(out)
