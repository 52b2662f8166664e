"""Every derivation notebook runs top to bottom, and its .ipynb matches its twin."""
from __future__ import annotations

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


@pytest.mark.notebook
@pytest.mark.parametrize("source", SOURCES, ids=lambda p: p.stem)
def test_notebook_executes(source):
    nb = execute(source)
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.get("output_type") == "error"]
    assert not errors
