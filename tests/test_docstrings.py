"""The public surface of every generic engine is documented, and the documentation is tested.

In the manner of python-control's ``control/tests/docstrings_test.py``: for every name
in the ``__all__`` of a generic subpackage,

* a **function** has a numpydoc docstring whose ``Parameters`` section names every
  parameter of its signature as ``name : type`` (keyword-only ones too; ``*args`` and
  ``**kwargs`` as such, a type optional) and names nothing else, a ``Returns`` (or
  ``Yields``) section unless it is annotated ``-> None``, and an ``Examples`` section
  with a ``>>>`` line;
* a **class** has ``Parameters`` or ``Attributes`` entries (``name : type``) for each
  dataclass field and each parameter of its own constructor, an ``Examples`` section
  with a ``>>>`` line, and a docstring on each public method and property;
* **constants** (neither callable nor a class, or a typing alias) are exempt.

Sections are parsed here with a regular expression on numpydoc headers (a title line
underlined with dashes); the examples themselves are run by ``tests/test_doctests.py``.
``test_the_checker_catches_*`` plant undocumented parameters and the like to see that
the checker is not vacuous.
"""
from __future__ import annotations

import dataclasses
import functools
import importlib
import inspect
import re
import typing

import pytest

NAMESPACE = "vehicle_workbench"
PACKAGES = ("proofs.intervals", "proofs.controllability", "sim.solvers", "analysis.sdc",
            "analysis.lmi", "analysis.ledger")

#: A numpydoc section header: a capitalised title, then a line of at least three dashes.
SECTION = re.compile(r"^(?P<title>[A-Z][A-Za-z ]*?)[ \t]*\n-{3,}[ \t]*$", re.MULTILINE)
#: An entry line of Parameters/Attributes: ``names : type`` at the section's indentation.
ENTRY = re.compile(r"^(?P<names>[^\s:][^:]*?)\s*(?::(?P<type>.*))?$")


def sections(doc: str | None) -> dict[str, str]:
    """``{title: body}`` of a docstring's numpydoc sections (the body before the first
    header is ``""``, the summary)."""
    text = inspect.cleandoc(doc or "")
    found: dict[str, str] = {}
    marks = list(SECTION.finditer(text))
    found[""] = text[:marks[0].start()] if marks else text
    for mark, after in zip(marks, [*marks[1:], None], strict=False):
        end = after.start() if after is not None else len(text)
        found[mark["title"]] = text[mark.end():end].strip("\n")
    return found


def entries(body: str) -> dict[str, str]:
    """``{name: type}`` of the entries of a Parameters/Attributes section body.

    An entry is a line that starts at the section's left margin; ``a, b : int`` names
    two parameters.  A missing type is ``""``.
    """
    out = {}
    for line in body.splitlines():
        if not line.strip() or line[0].isspace():
            continue
        match = ENTRY.match(line)
        if match is None:
            continue
        kind = (match["type"] or "").strip()
        for name in match["names"].split(","):
            out[name.strip()] = kind
    return out


def signature_names(fn, skip_first: bool = False) -> list[str]:
    """Parameter names as a docstring writes them (``*args``, ``**kwargs``)."""
    params = list(inspect.signature(fn).parameters.values())
    if skip_first:
        params = params[1:]
    names = []
    for p in params:
        if p.kind is inspect.Parameter.VAR_POSITIONAL:
            names.append(f"*{p.name}")
        elif p.kind is inspect.Parameter.VAR_KEYWORD:
            names.append(f"**{p.name}")
        else:
            names.append(p.name)
    return names


def _has_examples(found: dict[str, str]) -> bool:
    return ">>>" in found.get("Examples", "")


def _documented(needed: list[str], documented: dict[str, str], section: str) -> list[str]:
    problems = []
    for name in needed:
        if name not in documented:
            problems.append(f"parameter {name!r} is not in {section}")
        elif not documented[name] and not name.startswith("*"):
            problems.append(f"{section} entry {name!r} has no type (write 'name : type')")
    return problems


def function_problems(fn) -> list[str]:
    """What is missing from a function's docstring (empty: nothing)."""
    doc = getattr(fn, "__doc__", None)
    if not doc:
        return ["no docstring"]
    found = sections(doc)
    try:
        needed = signature_names(fn)
        returns = inspect.signature(fn).return_annotation
    except (TypeError, ValueError) as exc:
        return [f"no signature: {exc}"]
    documented = entries(found.get("Parameters", ""))
    problems = []
    if needed and "Parameters" not in found:
        problems.append("no Parameters section")
    problems += _documented(needed, documented, "Parameters")
    problems += [f"Parameters names {name!r}, which is not a parameter"
                 for name in documented if name not in needed]
    if returns not in (None, "None") and not ({"Returns", "Yields"} & set(found)):
        problems.append("no Returns (or Yields) section, and not annotated -> None")
    if not _has_examples(found):
        problems.append("no Examples section with a >>> line")
    return problems


def _own_constructor(cls: type):
    """The ``__init__`` (else ``__new__``) that the class or a project base defines.

    A constructor inherited from outside the project (``object``, an exception, a sympy
    ``Function``) is not the class's to document.
    """
    for name in ("__init__", "__new__"):
        for klass in cls.__mro__:
            if name in vars(klass):
                if klass.__module__.startswith(NAMESPACE + "."):
                    return getattr(cls, name)
                break
    return None


def _project_classes(cls: type) -> list[type]:
    return [k for k in cls.__mro__ if k.__module__.startswith(NAMESPACE + ".")]


def class_problems(cls: type) -> list[str]:
    """What is missing from a class's docstring and its public members' docstrings."""
    doc = cls.__doc__
    if dataclasses.is_dataclass(cls) and doc and doc.startswith(cls.__name__ + "("):
        doc = None  # the signature dataclasses writes in place of a missing docstring
    if not doc:
        return ["no docstring"]
    found = sections(doc)
    needed: list[str] = []
    if dataclasses.is_dataclass(cls):
        needed += [f.name for f in dataclasses.fields(cls)]
    if issubclass(cls, tuple) and hasattr(cls, "_fields"):
        needed += [n for n in cls._fields if n not in needed]
    ctor = _own_constructor(cls)
    if ctor is not None:
        try:
            needed += [n for n in signature_names(ctor, skip_first=True) if n not in needed]
        except (TypeError, ValueError) as exc:
            return [f"no constructor signature: {exc}"]
    documented = {**entries(found.get("Attributes", "")), **entries(found.get("Parameters", ""))}
    problems = []
    if needed and not ({"Parameters", "Attributes"} & set(found)):
        problems.append("no Parameters or Attributes section")
    problems += _documented(needed, documented, "Parameters/Attributes")
    if not _has_examples(found):
        problems.append("no Examples section with a >>> line")
    for klass in _project_classes(cls):
        for name, member in vars(klass).items():
            if name.startswith("_"):
                continue
            if isinstance(member, (staticmethod, classmethod)):
                member = member.__func__
            elif isinstance(member, property):
                member = member.fget
            elif isinstance(member, functools.cached_property):
                member = member.func
            elif not (inspect.isfunction(member)
                      or callable(member) and hasattr(member, "__wrapped__")):
                continue  # a field default, a class constant or a nested class
            if not (getattr(member, "__doc__", None) or "").strip():
                problems.append(f"public member {klass.__name__}.{name} has no docstring")
    return problems


def is_constant(obj) -> bool:
    """Exempt: not callable, or a typing alias such as ``list[float]``."""
    return not callable(obj) or typing.get_origin(obj) is not None


def problems_of(obj) -> list[str]:
    if is_constant(obj):
        return []
    if isinstance(obj, type):
        return class_problems(obj)
    return function_problems(obj)


def public_names() -> list[tuple[str, str]]:
    out = []
    for package in PACKAGES:
        module = importlib.import_module(f"{NAMESPACE}.{package}")
        out += [(package, name) for name in module.__all__]
    return out


NAMES = public_names()


def test_every_package_has_a_public_surface():
    assert {package for package, _ in NAMES} == set(PACKAGES)
    for package in PACKAGES:
        module = importlib.import_module(f"{NAMESPACE}.{package}")
        assert len(set(module.__all__)) == len(module.__all__), f"{package}: duplicates"
        missing = [n for n in module.__all__ if not hasattr(module, n)]
        assert not missing, f"{package}.__all__ lists missing names {missing}"


@pytest.mark.parametrize(("package", "name"), NAMES, ids=[f"{p}.{n}" for p, n in NAMES])
def test_public_name_is_documented(package, name):
    obj = getattr(importlib.import_module(f"{NAMESPACE}.{package}"), name)
    problems = problems_of(obj)
    assert not problems, f"{package}.{name}: " + "; ".join(problems)


# -- the checker itself ---------------------------------------------------------------


def _documented_fn(x: float, *values: float, scale: float = 1.0, **options) -> float:
    """Scaled sum.

    Parameters
    ----------
    x : float
        First term.
    *values : float
        More terms.
    scale : float
        Factor.
    **options
        Ignored.

    Returns
    -------
    float
        ``scale * (x + sum(values))``.

    Examples
    --------
    >>> _documented_fn(1.0, 2.0)
    3.0
    """
    return scale * (x + sum(values))


def test_the_checker_catches_an_undocumented_parameter():
    def planted(a: int, b: int, *, c: int = 0) -> int:
        """Add.

        Parameters
        ----------
        a : int
            First.
        b :
            Second, with no type.

        Returns
        -------
        int

        Examples
        --------
        >>> planted(1, 2)
        3
        """
        return a + b + c
    problems = function_problems(planted)
    assert any("'c' is not in Parameters" in p for p in problems), problems
    assert any("'b' has no type" in p for p in problems), problems
    assert len(problems) == 2


def test_the_checker_catches_missing_sections_and_stale_names():
    def planted(a):
        """Nothing but a summary.

        Parameters
        ----------
        a : int
            First.
        gone : int
            No longer a parameter.
        """
    problems = function_problems(planted)
    assert any("Returns" in p for p in problems), problems
    assert any("Examples" in p for p in problems), problems
    assert any("'gone'" in p for p in problems), problems

    def returns_nothing(a: int) -> None:
        """Do nothing.

        Parameters
        ----------
        a : int
            Ignored.

        Examples
        --------
        >>> returns_nothing(1)
        """
    assert function_problems(returns_nothing) == []


def test_the_checker_passes_a_documented_function_with_star_arguments():
    # keyword-only and star parameters; ``**options`` needs no type
    assert function_problems(_documented_fn) == []


def test_the_checker_reads_classes():
    @dataclasses.dataclass
    class Planted:
        """A pair.

        Attributes
        ----------
        a : int
            First.

        Examples
        --------
        >>> Planted(1, 2).total()
        3
        """

        a: int
        b: int = 0

        def total(self) -> int:
            return self.a + self.b

    Planted.__module__ = NAMESPACE + ".planted"
    problems = class_problems(Planted)
    assert any("'b' is not in Parameters/Attributes" in p for p in problems), problems
    assert any("Planted.total has no docstring" in p for p in problems), problems
    assert len(problems) == 2


def test_sections_are_parsed_from_numpydoc_headers():
    found = sections(_documented_fn.__doc__)
    assert set(found) == {"", "Parameters", "Returns", "Examples"}
    assert entries(found["Parameters"]) == {"x": "float", "*values": "float", "scale": "float",
                                            "**options": ""}
    assert entries("f, b : sympy matrix\n    Two at once.") == {"f": "sympy matrix",
                                                               "b": "sympy matrix"}
    assert is_constant(3) and is_constant(list[float]) and not is_constant(len)
