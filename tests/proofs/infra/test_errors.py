"""One error root: every exception class of the package derives from ``WorkbenchError``.

The rules, checked on the installed modules (``pkgutil`` walk, as in
``tests/test_doctests.py``) and on their source (``ast``, which also sees classes
defined inside functions):

* every exception class the package defines derives from
  :class:`~vehicle_workbench.proofs.infra.errors.WorkbenchError`;
* every public one is defined in ``proofs/infra/errors.py`` (other modules import it from
  there) and has a builtin mix-in (``ValueError``, ``RuntimeError``, ...) beside the
  root, so ``except ValueError`` keeps catching it;
* private control-flow exceptions (a leading underscore, e.g. a simulator's
  ``_Diverged``) may stay beside the code that raises and catches them, still under
  the root;
* ``proofs/infra/errors.py`` imports nothing of the project, so every layer may use it.
"""
from __future__ import annotations

import ast
import builtins
import importlib
import inspect
import pkgutil
from pathlib import Path

import pytest

from vehicle_workbench.proofs.infra import errors
from vehicle_workbench.proofs.infra.errors import WorkbenchError

LAYERS = ("vehicle_workbench.proofs", "vehicle_workbench.sim", "vehicle_workbench.analysis")
ERRORS = "vehicle_workbench.proofs.infra.errors"
BUILTIN_EXCEPTIONS = {name for name, obj in vars(builtins).items()
                      if isinstance(obj, type) and issubclass(obj, BaseException)}


def module_names() -> list[str]:
    names = []
    for layer in LAYERS:
        pkg = importlib.import_module(layer)
        names.append(layer)
        names += [m.name for m in pkgutil.walk_packages(pkg.__path__, layer + ".")]
    return sorted(names)


def exception_classes(module) -> list[type]:
    """Exception classes defined in ``module``, including those nested in its classes."""
    found, stack = [], [obj for obj in vars(module).values() if isinstance(obj, type)]
    while stack:
        cls = stack.pop()
        if cls.__module__ != module.__name__:
            continue
        if issubclass(cls, BaseException):
            found.append(cls)
        stack += [obj for obj in vars(cls).values() if isinstance(obj, type)]
    return found


def builtin_mixins(cls: type) -> list[type]:
    """The builtin exceptions ``cls`` derives from, other than Exception and BaseException."""
    return [base for base in cls.__mro__ if base.__module__ == "builtins"
            and issubclass(base, BaseException) and base not in (Exception, BaseException)]


def direct_builtin_bases(path: Path) -> list[tuple[str, str]]:
    """``(class, builtin base)`` for every class in a file (nested ones too) that names a
    builtin exception among its bases."""
    tree = ast.parse(path.read_text(), filename=str(path))
    return [(node.name, base.id) for node in ast.walk(tree) if isinstance(node, ast.ClassDef)
            for base in node.bases
            if isinstance(base, ast.Name) and base.id in BUILTIN_EXCEPTIONS]


MODULES = [importlib.import_module(name) for name in module_names()]
CLASSES = sorted({cls for module in MODULES for cls in exception_classes(module)},
                 key=lambda c: (c.__module__, c.__qualname__))
SOURCES = sorted({Path(m.__file__) for m in MODULES if m.__name__ != ERRORS})


def test_the_walk_finds_the_errors_and_a_private_one():
    names = {cls.__qualname__ for cls in CLASSES}
    assert {"WorkbenchError", "OptionError", "SDCFileError", "LedgerError",
            "RiccatiFailure", "IntegrationFailure", "_Diverged"} <= names


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: f"{c.__module__}.{c.__qualname__}")
def test_every_exception_derives_from_the_root(cls):
    if cls is errors.OutOfTime:  # the interrupt of proofs.infra.alarm: see its docstring
        assert not issubclass(cls, Exception)
        return
    assert issubclass(cls, WorkbenchError), f"{cls} does not derive from WorkbenchError"


@pytest.mark.parametrize("cls", [c for c in CLASSES if not c.__name__.startswith("_")],
                         ids=lambda c: c.__qualname__)
def test_every_public_exception_lives_in_errors_with_a_builtin_mixin(cls):
    assert cls.__module__ == ERRORS, f"{cls.__qualname__} is defined in {cls.__module__}"
    if cls not in (WorkbenchError, errors.OutOfTime):
        assert builtin_mixins(cls), f"{cls.__qualname__} has no builtin mix-in"
    assert inspect.getdoc(cls) and "Examples" in inspect.getdoc(cls)


def test_errors_lists_every_public_exception():
    public = {c.__name__ for c in CLASSES if not c.__name__.startswith("_")}
    assert set(errors.__all__) == public


def test_the_old_homes_still_export_them():
    from vehicle_workbench.analysis.ledger import LedgerError
    from vehicle_workbench.analysis.sdc._model import SDCFileError
    from vehicle_workbench.proofs.options import OptionError
    from vehicle_workbench.sim.solvers._dopri5 import IntegrationFailure
    from vehicle_workbench.sim.solvers._riccati import RiccatiFailure

    assert (LedgerError, SDCFileError, OptionError, IntegrationFailure, RiccatiFailure) == (
        errors.LedgerError, errors.SDCFileError, errors.OptionError,
        errors.IntegrationFailure, errors.RiccatiFailure)


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: p.name)
def test_no_module_derives_an_exception_from_a_builtin(path):
    # catches classes the runtime walk cannot see (defined inside a function)
    assert not direct_builtin_bases(path), f"{path}: {direct_builtin_bases(path)}"


def test_errors_imports_nothing_of_the_project():
    tree = ast.parse(Path(errors.__file__).read_text())
    imported = [node.module if isinstance(node, ast.ImportFrom) else alias.name
                for node in ast.walk(tree) if isinstance(node, (ast.Import, ast.ImportFrom))
                for alias in node.names]
    assert all(name == "__future__" for name in imported), imported


def test_the_checks_catch_a_planted_exception(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("class Oops(ValueError):\n    pass\n\n"
                   "def f():\n    class Inner(Exception):\n        pass\n")
    assert direct_builtin_bases(bad) == [("Oops", "ValueError"), ("Inner", "Exception")]

    class Planted(ValueError):
        pass
    assert not issubclass(Planted, WorkbenchError)
    assert builtin_mixins(Planted) == [ValueError]
    assert builtin_mixins(WorkbenchError) == []
