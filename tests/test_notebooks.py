"""Every derivation notebook runs top to bottom, and its .ipynb matches its twin."""
from __future__ import annotations

import ast

import pytest

from vehicle_workbench.analysis.notebooks import execute, in_sync, twins

pytest.importorskip("nbclient")
pytest.importorskip("jupytext")

SOURCES = twins()


def test_there_are_notebooks():
    assert any(p.stem == "beta_bound" for p in SOURCES)


@pytest.mark.parametrize("source", SOURCES, ids=lambda p: p.stem)
def test_ipynb_is_in_sync_with_its_twin(source):
    assert in_sync(source), f"run `make notebooks` to regenerate {source.stem}.ipynb"


def private_imports(text: str) -> list[str]:
    """The workbench's private modules and names a notebook's code imports."""
    found = []
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("vehicle_"):
            names = [node.module, *(f"{node.module}.{a.name}" for a in node.names)]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names if a.name.startswith("vehicle_")]
        else:
            continue
        found += [n for n in names if any(part.startswith("_") for part in n.split("."))]
    return found


@pytest.mark.parametrize("source", SOURCES, ids=lambda p: p.stem)
def test_a_notebook_uses_the_public_api_only(source):
    assert not private_imports(source.read_text()), private_imports(source.read_text())


def test_the_private_import_check_sees_each_form():
    assert private_imports("from vehicle_workbench.analysis.sdc._output import text\n")
    assert private_imports("from vehicle_workbench.analysis.sdc import _output\n")
    assert private_imports("import vehicle_workbench.analysis.sdc._output\n")
    assert not private_imports("from vehicle_workbench.analysis.sdc import check_sdc\n")


def named_claims(text: str) -> set[str]:
    """The claim ids a notebook's ``**Claims computed here**`` line names."""
    import re

    lines = text.split("\n")
    start = next(i for i, line in enumerate(lines) if "**Claims computed here**" in line)
    block = []
    for line in lines[start:]:
        block.append(line)
        if line.rstrip().endswith("."):
            break
    return set(re.findall(r"`(C[34]\.[\w.]+)`", " ".join(block)))


@pytest.mark.parametrize("source", SOURCES, ids=lambda p: p.stem)
def test_the_report_links_a_claim_to_a_notebook_only_if_the_notebook_names_it(source):
    from vehicle_workbench.analysis.checks import CLAIMS, LEDGER

    named = named_claims(source.read_text())
    linked = set(LEDGER.notebooks[source.stem][1])
    assert named == linked, (sorted(named - linked), sorted(linked - named))
    assert named <= set(CLAIMS)


@pytest.mark.notebook
@pytest.mark.parametrize("source", SOURCES, ids=lambda p: p.stem)
def test_notebook_executes(source):
    nb = execute(source)
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.get("output_type") == "error"]
    assert not errors
